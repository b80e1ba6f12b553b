"""Fractional derivatives and integrals of uniformly sampled signals.

Signals are samples ``y[k] = y(k * dt)``, ``k = 0 .. N-1``, with the lower terminal at
``t = 0``. All work (FFT convolutions, weights, starting corrections) runs in C++; the
functions here validate arguments and convert arrays.
"""
from __future__ import annotations

import math

import numpy as np

from . import _core
from ._validate import choice, integer, real, vector

__all__ = [
    "frac_derivative",
    "frac_integral",
    "causal_convolution",
    "grunwald_letnikov_weights",
    "lubich_weights",
    "product_integration_weights",
]

KINDS = ("caputo", "riemann-liouville", "grunwald-letnikov")
METHODS = ("lubich2", "lubich1", "product-integration", "gl")




def _memory(memory, dt):
    if memory is None:
        return math.inf
    memory = real(memory, "memory")
    if not math.isfinite(memory) or memory <= 0:
        raise ValueError(f"memory must be finite and > 0 (or None), got {memory}")
    return memory


def frac_derivative(y, alpha, dt, kind="caputo", method="lubich2", initial=None, memory=None):
    r"""Fractional derivative of order ``alpha`` of a signal sampled at ``t_k = k dt``.

    Parameters
    ----------
    y : array_like, shape (N,)
        Samples ``y(t_k)``, finite reals.
    alpha : float
        Order, in (0, 4] (in (0, 2) for ``method="product-integration"``).
    dt : float
        Sampling step, > 0.
    kind : {"caputo", "riemann-liouville", "grunwald-letnikov"}, default "caputo"
        ``"caputo"`` (the default, as used with physical initial conditions in FO models and
        controllers) is the Riemann-Liouville derivative of ``y`` minus its Taylor polynomial
        :math:`\sum_{k<m} y^{(k)}(0) t^k / k!`, ``m = ceil(alpha)``.
        ``"grunwald-letnikov"`` is the same operator as ``"riemann-liouville"`` for the
        signals considered here; use ``method="gl"`` for the literal G-L sum.
    method : {"lubich2", "lubich1", "product-integration", "gl"}, default "lubich2"
        ``"lubich2"``: Lubich's BDF2 fractional linear multistep method with starting weights
        (order 2, exact for ``c0 + c1 t^0.5 + c2 t + c3 t^1.5``), the most accurate overall
        (for smooth signals and integrals, ``"product-integration"`` has a ~3x smaller error
        constant at the same order 2, but loses order with ``sqrt(t)``-type starts).
        ``"lubich1"``: backward-Euler (G-L) weights with starting weights, order 1.
        ``"product-integration"``: exact derivative of the piecewise-linear interpolant
        (L1 scheme, order 2 - alpha for 0 < alpha < 1).
        ``"gl"``: the Grünwald-Letnikov sum, order 1.
    initial : array_like, optional
        Caputo only: ``y(0), y'(0), ..., y^{(m-1)}(0)``. May be omitted for ``alpha <= 1``
        (then ``y(0) = y[0]``); required above 1.
    memory : float, optional
        Short-memory window length L (time units, >= dt): only the last L of history is used.
        For ``|y| <= M`` the truncation error is at most ``M L**-alpha / |Gamma(1-alpha)|``
        (Podlubny's short-memory principle). ``None`` (default) keeps the full memory.

    Returns
    -------
    numpy.ndarray, shape (N,), float64
        The derivative at every ``t_k``. At ``t = 0`` a Riemann-Liouville derivative is
        singular unless ``y(0) = 0``; ``result[0]`` is then the finite value of the discrete
        formula.

    Raises
    ------
    ValueError
        On empty or non-finite ``y``, ``dt <= 0``, ``alpha`` out of range, an unknown ``kind``
        or ``method``, or an ``initial`` of the wrong length; the message names the parameter.

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> t = np.arange(501) * 0.01
    >>> d = fracpp.frac_derivative(3 * t, 0.5, 0.01)
    >>> bool(np.allclose(d, 3 / np.sqrt(np.pi / 4) * np.sqrt(t)))
    True
    """
    y = vector(y, "y", scalar=False)
    kind = choice(kind, KINDS, "kind")
    method = choice(method, METHODS, "method")
    if initial is None:
        init = np.empty(0)
    else:
        if kind != "caputo":
            raise ValueError(f"initial is only used with kind='caputo', got kind={kind!r}")
        init = vector(initial, "initial")
    return _core.frac_derivative(y, real(alpha, "alpha"), real(dt, "dt"), kind, method, init,
                                 _memory(memory, dt))


def frac_integral(y, alpha, dt, method="lubich2", memory=None):
    r"""Riemann-Liouville fractional integral of order ``alpha`` of samples at ``t_k = k dt``.

    :math:`I^\alpha y(t) = \frac{1}{\Gamma(\alpha)} \int_0^t (t-\tau)^{\alpha-1} y(\tau)\,d\tau`.

    Parameters
    ----------
    y : array_like, shape (N,)
        Samples ``y(t_k)``, finite reals.
    alpha : float
        Order, in (0, 10].
    dt : float
        Sampling step, > 0.
    method : {"lubich2", "lubich1", "product-integration", "gl"}, default "lubich2"
        See :func:`frac_derivative`. ``"product-integration"`` integrates the piecewise-linear
        interpolant exactly (order 2; for ``alpha = 1`` it is the cumulative trapezoidal rule).
    memory : float, optional
        Short-memory window length (time units, >= dt). For integrals the neglected tail is
        up to ``M (t**alpha - L**alpha) / Gamma(alpha+1)``, so use it with care.

    Returns
    -------
    numpy.ndarray, shape (N,), float64
        The integral at every ``t_k`` (``result[0] = 0`` except for ``method="gl"``).

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> t = np.arange(501) * 0.01
    >>> r = fracpp.frac_integral(np.sqrt(t), 0.75, 0.01)
    >>> from math import gamma
    >>> bool(np.allclose(r, gamma(1.5) / gamma(2.25) * t**1.25))
    True
    """
    y = vector(y, "y", scalar=False)
    method = choice(method, METHODS, "method")
    return _core.frac_integral(y, real(alpha, "alpha"), real(dt, "dt"), method,
                               _memory(memory, dt))


def causal_convolution(w, y):
    r"""Causal convolution :math:`c_n = \sum_{k=0}^{n} w_{n-k} y_k`, ``n = 0 .. len(y)-1``.

    Zero-padded FFT (no wrap-around) above 128 samples, direct sum below. ``w`` shorter than
    ``y`` acts as a finite memory (missing weights are 0).

    Examples
    --------
    >>> import fracpp
    >>> fracpp.causal_convolution([1.0, 1.0], [1.0, 2.0, 3.0]).tolist()
    [1.0, 3.0, 5.0]
    """
    return _core.causal_convolution(vector(w, "w", scalar=False), vector(y, "y", scalar=False))


def grunwald_letnikov_weights(order, n):
    """The first ``n`` Grünwald-Letnikov weights ``(-1)**j * binom(order, j)``.

    Examples
    --------
    >>> import fracpp
    >>> fracpp.grunwald_letnikov_weights(2.0, 4).tolist()
    [1.0, -2.0, 1.0, 0.0]
    """
    return _core.grunwald_letnikov_weights(real(order, "order"), integer(n, "n"))


def lubich_weights(order, n, bdf_order=2):
    """The first ``n`` Taylor coefficients of ``delta(z)**order``, ``delta`` the generating
    polynomial of BDF ``bdf_order`` (1..6): Lubich's convolution-quadrature weights.
    ``order < 0`` gives integral weights. Computed by J.C.P. Miller's recurrence.
    """
    return _core.lubich_weights(real(order, "order"), integer(n, "n"),
                                integer(bdf_order, "bdf_order"))


def product_integration_weights(order, n):
    """Weights of the operator of order ``order`` (< 2; negative: integral) applied exactly to
    the piecewise-linear interpolant (lags 0 .. n-1, without the boundary term at t = 0)."""
    return _core.product_integration_weights(real(order, "order"), integer(n, "n"))
