"""Fixed-step solvers for Caputo fractional differential equations.

``solve_fode`` integrates nonlinear systems D^alpha_i y_i = f_i(t, y) (commensurate or
multi-order, 0 < alpha_i < 2) in the spirit of :func:`scipy.integrate.solve_ivp`;
``solve_linear_fode`` is the all-C++ path for linear pseudo state space
D^alpha x = A x + B u, y = C x + D u; ``solve_multiterm`` handles linear multi-term equations
sum_k a_k D^{beta_k} y = f(t). The history sums use nested FFT blocks (Hairer, Lubich &
Schlichte 1985), so N steps cost O(N log^2 N).

Methods (Garrappa 2018, Mathematics 6(2):16):

``"pi-pc"``
    explicit product-integration predictor-corrector (Adams-Bashforth-Moulton, Diethelm, Ford
    & Freed 2002); order min(2, 1 + alpha); not for stiff problems.
``"pi-trapezoidal"`` (default)
    implicit product-integration trapezoidal rule with Newton iterations; order
    min(2, 1 + alpha); stiff problems.
``"flmm2"`` (alias ``"flmm2-bdf"``), ``"flmm2-trapezoidal"``
    Lubich's second-order fractional linear multistep method (BDF2 or trapezoidal generating
    function) with starting weights; implicit (Newton); order 2.
"""
from __future__ import annotations


import numpy as np

from . import _core
from ._core import FodeResult, LinearFodeResult, MultitermResult
from ._validate import real

__all__ = ["FodeResult", "LinearFodeResult", "MultitermResult", "linear_fode_exact",
           "solve_fode", "solve_linear_fode", "solve_multiterm"]

_METHODS = ("pi-pc", "pi-trapezoidal", "flmm2", "flmm2-bdf", "flmm2-trapezoidal")


def _t_span(t_span):
    try:
        t0, t_end = t_span
    except (TypeError, ValueError):
        raise ValueError(f"t_span must be a pair (t0, t_end), got {t_span!r}") from None
    t0, t_end = real(t0, "t_span[0]", finite=True), real(t_end, "t_span[1]", finite=True)
    if not t_end > t0:
        raise ValueError(f"t_span must be increasing (t_end > t0), got ({t0}, {t_end})")
    return t0, t_end


def _method(method):
    if method not in _METHODS:
        raise ValueError(f"method must be one of {', '.join(map(repr, _METHODS))}, "
                         f"got {method!r}")
    return method


def solve_fode(fun, t_span, y0, alpha, dt, method="pi-trapezoidal", jac=None, args=(),
               corrector_iterations=1, newton_max_iterations=30, newton_tol=1e-11):
    """Solve a Caputo initial value problem on a fixed grid.

    D^alpha_i y_i(t) = fun(t, y, *args)_i with y_i^(k)(t0) = y0[i, k], k < ceil(alpha_i).

    Parameters
    ----------
    fun : callable
        ``fun(t, y, *args) -> array_like, shape (n,)`` with ``y`` of shape (n,).
    t_span : (float, float)
        ``(t0, t_end)`` with ``t_end > t0``.
    y0 : array_like, shape (n,) or (n, ceil(max alpha))
        Initial values; column k is the k-th derivative at t0 (needed when an order exceeds 1;
        states of order <= 1 ignore it).
    alpha : float or array_like, shape (n,)
        Caputo order(s), each in (0, 2).
    dt : float
        Step; the grid uses h = (t_end - t0) / ceil((t_end - t0) / dt) <= dt, ending at t_end.
    method : {"pi-trapezoidal", "pi-pc", "flmm2", "flmm2-trapezoidal"}
        See the module docstring; "pi-trapezoidal" (implicit, stiff-capable) by default.
    jac : callable, optional
        ``jac(t, y, *args) -> array_like, shape (n, n)``, df/dy for the Newton iterations of
        the implicit methods; finite differences when None.
    args : tuple
        Extra arguments of ``fun`` and ``jac``.
    corrector_iterations : int
        Corrector evaluations of "pi-pc" (1 = PECE).
    newton_max_iterations : int
        Newton iterations per step before the solve stops with ``success=False``.
    newton_tol : float
        Newton stops when ``max|dy| <= newton_tol * (1 + max|y|)``.

    Returns
    -------
    FodeResult
        ``.t`` (n_times,), ``.y`` (n, n_times), ``.success``, ``.message``, ``.nfev``, Newton
        statistics. A failed solve (Newton not converging, non-finite or diverging values)
        returns the steps done with ``success=False`` and a message naming the step.

    Raises
    ------
    ValueError
        On wrong shapes, non-finite values, alpha outside (0, 2), dt <= 0, reversed t_span or
        an unknown method.

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> r = fracpp.solve_fode(lambda t, y: -10 * y, (0, 1), [1.0], 0.8, 1e-3)
    >>> r.success, round(float(r.y[0, -1]), 5)
    (True, 0.0249)
    """
    if not callable(fun):
        raise ValueError("fun must be callable")
    if jac is not None and not callable(jac):
        raise ValueError("jac must be callable or None")
    if not isinstance(args, tuple):
        args = (args,)
    t0, t_end = _t_span(t_span)
    dt = real(dt, "dt", finite=True)
    _method(method)
    try:
        y0 = np.asarray(y0, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"y0 must be an array of real initial values, got {y0!r:.60}") from None
    if y0.ndim == 0:
        y0 = y0.reshape(1, 1)
    elif y0.ndim == 1:
        y0 = y0.reshape(-1, 1)
    elif y0.ndim != 2:
        raise ValueError(f"y0 must have shape (n,) or (n, ceil(max alpha)), got {y0.shape}")
    if y0.size == 0:
        raise ValueError(f"y0 must hold at least one initial value, got shape {y0.shape}")
    try:
        alpha = np.atleast_1d(np.asarray(alpha, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"alpha must be a real order in (0, 2) or an array of them, got {alpha!r:.60}") from None
    if alpha.ndim != 1:
        raise ValueError(f"alpha must be a scalar or a 1-D array, got shape {alpha.shape}")
    if y0.shape[1] == 1 and np.all(np.isfinite(alpha)) and alpha.max() > 1 and alpha.max() < 2:
        raise ValueError("y0 must have shape (n, 2) when an order exceeds 1 "
                         "(column 1 holds the initial derivatives)")
    _check_rhs(fun, t0, y0[:, 0], args)
    return _core._solve_fode(fun, jac, tuple(args), t0, t_end, y0, alpha, dt, method,
                             int(corrector_iterations), int(newton_max_iterations), float(newton_tol))


def _check_rhs(fun, t0, y0, args):
    """One call of ``fun(t0, y0, *args)`` before the solve, so that a function returning None
    or something that is not n real numbers is named as such (the solver would only see
    non-finite values)."""
    n = y0.size
    out = fun(t0, y0.copy(), *args)
    if out is None:
        raise ValueError(f"fun returned None at t = {t0:g} (a missing return statement?); it must return "
                         f"a float array of shape ({n},), one derivative per state")
    try:
        a = np.asarray(out, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"fun must return a float array of shape ({n},), got {type(out).__name__} "
                         f"{out!r:.60}") from None
    if a.size != n:
        raise ValueError(f"fun must return {n} values (one per state), got shape {a.shape}")


def _system_call(A, B, C, D, alpha, t, u, x0, extra=None):
    """Lets the linear solvers take ``(sys, t, u, x0, ...)`` with a PseudoStateSpace-like
    ``sys`` (attributes A, B, C, D, alpha) as well as the explicit matrices."""
    if hasattr(A, "A") and hasattr(A, "alpha"):
        sys = A
        t = B if B is not None else t
        u = C if C is not None else u
        x0 = D if D is not None else x0
        extra = alpha if alpha is not None else extra
        D_ = getattr(sys, "D", None)
        if D_ is None:
            D_ = np.zeros((np.atleast_2d(sys.C).shape[0], np.atleast_2d(sys.B).shape[-1]))
        A, B, C, D, alpha = sys.A, sys.B, sys.C, D_, sys.alpha
    if t is None or alpha is None or B is None or C is None or D is None:
        raise ValueError("give A, B, C, D, alpha and t, or a PseudoStateSpace and t")
    return A, B, C, D, alpha, t, u, x0, extra


def _linear_args(A, B, C, D, t, u, x0, uniform):
    mats = []
    for name, m in (("A", A), ("B", B), ("C", C), ("D", D)):
        m = np.asarray(m, dtype=float)
        if m.ndim == 1 and name == "B":
            m = m.reshape(-1, 1)
        if m.ndim == 1 and name == "C":
            m = m.reshape(1, -1)
        if m.ndim == 0:
            m = m.reshape(1, 1)
        if m.ndim != 2:
            raise ValueError(f"{name} must be a 2-D array, got shape {m.shape}")
        mats.append(m)
    A, B, C, D = mats
    t = np.asarray(t, dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError("t must be a 1-D array of at least 2 points")
    if not np.all(np.isfinite(t)):
        raise ValueError("t must be finite")
    dt = (t[-1] - t[0]) / (t.size - 1)
    if not dt > 0 or np.any(np.diff(t) <= 0):
        raise ValueError("t must be increasing")
    if uniform and np.max(np.abs(np.diff(t) - dt)) > 1e-9 * max(1.0, abs(t[-1])):
        raise ValueError("t must be uniformly spaced")
    n_in = B.shape[1]
    if u is None:
        u = np.zeros((0, 0))
    else:
        u = np.asarray(u, dtype=float)
        if u.ndim == 0:
            u = np.full((n_in, t.size), float(u))
        elif u.ndim == 1:
            if n_in != 1:
                raise ValueError(f"u must have shape ({n_in}, {t.size}), got {u.shape}")
            u = u.reshape(1, -1)
        if u.shape != (n_in, t.size):
            raise ValueError(f"u must have shape ({n_in}, {t.size}), got {u.shape}")
    if x0 is None:
        x0 = np.zeros((0, 0))
    else:
        x0 = np.asarray(x0, dtype=float)
        if x0.ndim == 1:
            x0 = x0.reshape(-1, 1)
    return A, B, C, D, t, u, x0, dt


def solve_linear_fode(A, B=None, C=None, D=None, alpha=None, t=None, u=None, x0=None,
                      method="pi-trapezoidal"):
    """Forced response of the linear pseudo state space D^alpha x = A x + B u, y = C x + D u.

    Runs entirely in C++: the implicit step is one solve with (I - h^alpha w_0 A), factorised
    once (no Newton, no Python callbacks).

    Parameters
    ----------
    A, B, C, D : array_like
        (n, n), (n, m), (p, n), (p, m) matrices. Alternatively pass a
        :class:`~fracpp.PseudoStateSpace` (or any object with ``A, B, C, D, alpha``) first and
        then ``t, u, x0, method``: ``solve_linear_fode(sys, t, u=1.0)``.
    alpha : float or array_like, shape (n,)
        Commensurate order, or one per state, in (0, 2).
    t : array_like, shape (n_times,)
        Uniform, increasing time grid.
    u : float or array_like, shape (m, n_times) or (n_times,) when m = 1, optional
        Input samples on ``t`` (a scalar is a constant input); zero when None.
    x0 : array_like, shape (n,) or (n, ceil(max alpha)), optional
        Initial state (and derivatives for orders above 1); zero when None.
    method : str
        As in :func:`solve_fode`.

    Returns
    -------
    LinearFodeResult
        ``.t``, ``.x`` (n, n_times), ``.y`` (p, n_times), ``.success``, ``.message``.

    Examples
    --------
    Unit-step response of the dissertation's example (eq. 2.95):

    >>> import numpy as np, fracpp
    >>> A = [[0, 1], [-0.1, -0.2]]; B = [[0], [1]]; C = [[0.1, 0.3]]; D = [[0]]
    >>> r = fracpp.solve_linear_fode(A, B, C, D, 0.7, np.linspace(0, 10, 1001), u=1.0)
    >>> r.y.shape
    (1, 1001)
    """
    A, B, C, D, alpha, t, u, x0, m = _system_call(A, B, C, D, alpha, t, u, x0, method)
    method = m if m is not None else method
    A, B, C, D, t, u, x0, dt = _linear_args(A, B, C, D, t, u, x0, uniform=True)
    alpha = np.atleast_1d(np.asarray(alpha, dtype=float))
    return _core._solve_linear_fode(A, B, C, D, alpha, float(t[0]), float(dt), t.size, u, x0,
                                    _method(method))


def linear_fode_exact(A, B=None, C=None, D=None, alpha=None, t=None, u=None, x0=None):
    """Exact response of D^alpha x = A x + B u, y = C x + D u to a held (piecewise-constant)
    input, through the matrix Mittag-Leffler function.

    With u(t) = u[:, k] on [t_k, t_{k+1}) and time measured from t[0]:
    x(t) = E_a(A t^a) x0 + [a > 1] t E_{a,2}(A t^a) x0'
    + sum_{t_k <= t} (t - t_k)^a E_{a,a+1}(A (t - t_k)^a) B (u_k - u_{k-1}).
    One matrix function per output time and input jump: meant for step-like inputs and as a
    reference for :func:`solve_linear_fode` (which interpolates the input linearly).

    Parameters
    ----------
    A, B, C, D : array_like
        State-space matrices, or a PseudoStateSpace first, as in :func:`solve_linear_fode`.
    alpha : float
        Commensurate order in (0, 2).
    t : array_like, shape (n_times,)
        Increasing times (need not be uniform).
    u : float or array_like, shape (m, n_times) or (n_times,), optional
        Held input samples (a scalar: a step at t[0]); zero when None.
    x0 : array_like, shape (n,) or (n, ceil(alpha)), optional
        Initial state (and derivative for alpha > 1); zero when None.

    Returns
    -------
    LinearFodeResult

    Examples
    --------
    >>> import fracpp
    >>> r = fracpp.linear_fode_exact([[-10.0]], [[0.0]], [[1.0]], [[0.0]], 0.8, [0.0, 1.0],
    ...                              x0=[1.0])
    >>> round(float(r.y[0, 1]), 12)
    0.024902819762
    """
    A, B, C, D, alpha, t, u, x0, _ = _system_call(A, B, C, D, alpha, t, u, x0)
    A, B, C, D, t, u, x0, _ = _linear_args(A, B, C, D, t, u, x0, uniform=False)
    alpha = np.atleast_1d(np.asarray(alpha, dtype=float))
    return _core._linear_fode_exact(A, B, C, D, alpha, t, u, x0)


def solve_multiterm(coeffs, orders, rhs, t_span, initial, dt):
    """Solve the linear multi-term equation sum_k coeffs[k] D^{orders[k]} y(t) = rhs(t).

    Caputo derivatives; the Volterra form is discretised by product-integration trapezoidal
    rules (second order for smooth solutions), all in C++.

    Parameters
    ----------
    coeffs, orders : array_like, shape (K,)
        Coefficients a_k and distinct orders beta_k >= 0 (0 is the y term; integers are
        ordinary derivatives). The highest order needs a non-zero coefficient.
    rhs : callable or float
        ``rhs(t)`` evaluated on the whole grid at once (vectorised), or a constant.
    t_span : (float, float)
        ``(t0, t_end)``.
    initial : array_like
        y^(j)(t0) for j < ceil(max order).
    dt : float
        Step, as in :func:`solve_fode`.

    Returns
    -------
    MultitermResult
        ``.t``, ``.y`` (1-D), ``.success``, ``.message``.

    Examples
    --------
    Bagley-Torvik, y'' + D^1.5 y + y = 1 + t, y(0) = y'(0) = 1 (exact y = 1 + t):

    >>> import fracpp
    >>> r = fracpp.solve_multiterm([1, 1, 1], [2, 1.5, 0], lambda t: 1 + t, (0, 1), [1, 1], 0.01)
    >>> bool(abs(r.y[-1] - 2) < 1e-9)
    True
    """
    t0, t_end = _t_span(t_span)
    dt = real(dt, "dt", finite=True)
    t = np.asarray(_core._fode_grid(t0, t_end, dt))
    f = rhs(t) if callable(rhs) else rhs
    f = np.broadcast_to(np.asarray(f, dtype=float), t.shape).copy()
    h = (t_end - t0) / (t.size - 1)
    coeffs = np.atleast_1d(np.asarray(coeffs, dtype=float))
    orders = np.atleast_1d(np.asarray(orders, dtype=float))
    initial = np.atleast_1d(np.asarray(initial, dtype=float))
    if coeffs.ndim != 1 or orders.ndim != 1 or initial.ndim != 1:
        raise ValueError("coeffs, orders and initial must be 1-D")
    return _core._solve_multiterm(coeffs, orders, f, t0, h, initial)
