"""Special functions: the Mittag-Leffler function, its derivative and its matrix version.

The element-wise work is done in C++ (``fracpp._core``); this module broadcasts the arguments
with numpy, hands flat arrays to the core and restores the broadcast shape.
"""
import numpy as np

from . import _core

__all__ = ["mittag_leffler", "mittag_leffler_derivative", "mittag_leffler_matrix"]


def _prepare(z, alpha, beta, gamma):
    arrays = []
    for name, value in (("z", z), ("alpha", alpha), ("beta", beta), ("gamma", gamma)):
        arr = np.asarray(value)
        if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number)
                                       or arr.dtype == np.bool_):
            raise ValueError(f"{name} must be numeric, got dtype {arr.dtype}")
        if name != "z" and np.iscomplexobj(arr):
            raise ValueError(f"{name} must be real, got a complex value")
        arrays.append(arr)
    try:
        zb, ab, bb, gb = np.broadcast_arrays(*arrays)
    except ValueError:
        shapes = ", ".join(f"{n}{a.shape}" for n, a in zip(("z", "alpha", "beta", "gamma"), arrays))
        raise ValueError(f"z, alpha, beta and gamma must broadcast together, got {shapes}") from None
    shape = zb.shape
    flat = [np.ascontiguousarray(x).reshape(-1) for x in (zb, ab, bb, gb)]
    return shape, flat


def _evaluate(z, alpha, beta, gamma, real_fn, complex_fn):
    shape, (zf, af, bf, gf) = _prepare(z, alpha, beta, gamma)
    af, bf, gf = (x.astype(np.float64) for x in (af, bf, gf))
    if np.iscomplexobj(zf):
        out = complex_fn(zf.astype(np.complex128), af, bf, gf)
    else:
        out = real_fn(zf.astype(np.float64), af, bf, gf)
    out = np.asarray(out).reshape(shape)
    return out[()] if shape == () else out


def mittag_leffler(z, alpha, beta=1.0, gamma=1.0):
    r"""Mittag-Leffler function :math:`E^{\gamma}_{\alpha,\beta}(z)`.

    .. math:: E^{\gamma}_{\alpha,\beta}(z) = \sum_{k=0}^\infty
              \frac{(\gamma)_k\, z^k}{k!\,\Gamma(\alpha k + \beta)}

    One-parameter (``beta = gamma = 1``), two-parameter (``gamma = 1``) and three-parameter
    (Prabhakar) forms. Computed in C++ by the power series, the asymptotic expansion, or
    Garrappa's optimal parabolic contour inversion of the Laplace transform (Garrappa 2015,
    SIAM J. Numer. Anal. 53(3)).

    Parameters
    ----------
    z : array_like, real or complex
        Argument(s); must be finite.
    alpha : array_like
        In (0, 2].
    beta : array_like, optional
        Any finite real value (e.g. ``beta = 0`` gives :math:`E_{1,0}(z) = z e^z`).
    gamma : array_like, optional
        Positive.

    Returns
    -------
    float, complex or ndarray
        Broadcast shape of the inputs; real (float64) for real ``z`` (the function is real on the
        real axis), complex128 for complex ``z``. Scalars in give a scalar out. Overflows to
        ``inf`` only where the true value does.

    Raises
    ------
    ValueError
        Naming the offending parameter, e.g. ``alpha must be in (0, 2], got 2.5``.

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> float(fracpp.mittag_leffler(1.0, 1.0))  # e
    2.718281828459045
    >>> y = fracpp.mittag_leffler(-np.linspace(0, 5, 6) ** 0.5, 0.5)  # relaxation curve
    >>> fracpp.mittag_leffler(-4.0, 2.0)  # cos(2)
    -0.4161468365471424
    """
    return _evaluate(z, alpha, beta, gamma, _core.mittag_leffler_real,
                     _core.mittag_leffler_complex)


def mittag_leffler_derivative(z, alpha, beta=1.0, gamma=1.0):
    r"""Derivative in z of the Mittag-Leffler function.

    .. math:: \frac{d}{dz} E^{\gamma}_{\alpha,\beta}(z) = \gamma\, E^{\gamma+1}_{\alpha,\alpha+\beta}(z)

    For ``gamma == 1`` and larger ``|z|`` it is computed as
    :math:`(E_{\alpha,\beta-1}(z) - (\beta-1) E_{\alpha,\beta}(z)) / (\alpha z)`.
    Arguments, broadcasting, dtypes and errors as for :func:`mittag_leffler`.

    Examples
    --------
    >>> import fracpp
    >>> float(fracpp.mittag_leffler_derivative(0.5, 1.0))  # exp(0.5)
    1.6487212707001282
    """
    return _evaluate(z, alpha, beta, gamma, _core.mittag_leffler_derivative_real,
                     _core.mittag_leffler_derivative_complex)


def mittag_leffler_matrix(A, alpha, beta=1.0):
    r"""Matrix Mittag-Leffler function :math:`E_{\alpha,\beta}(A)` of a square matrix.

    Schur-Parlett algorithm with the derivatives of the scalar function (Garrappa & Popolizio
    2018), accurate for non-normal matrices. ``E_{alpha,1}(A t**alpha)`` is the state transition
    matrix of the pseudo state space model :math:`D^\alpha x = A x`.

    Parameters
    ----------
    A : array_like, shape (n, n), real or complex
    alpha : float
        In (0, 2].
    beta : float, optional

    Returns
    -------
    ndarray, shape (n, n)
        float64 for real ``A``, complex128 for complex ``A``.

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> E = fracpp.mittag_leffler_matrix(np.array([[-1.0, 1.0], [0.0, -1.0]]), 1.0)
    >>> np.allclose(E, np.exp(-1) * np.array([[1.0, 1.0], [0.0, 1.0]]))
    True
    """
    a = np.asarray(A)
    if a.dtype == object or not np.issubdtype(a.dtype, np.number):
        raise ValueError(f"A must be numeric, got dtype {a.dtype}")
    if a.ndim != 2 or a.shape[0] != a.shape[1]:
        raise ValueError(f"A must be a square 2-D array, got shape {a.shape}")
    if a.size == 0:
        raise ValueError("A must not be empty")
    if not np.all(np.isfinite(a)):
        raise ValueError("A must be finite")
    for name, v in (("alpha", alpha), ("beta", beta)):
        if np.ndim(v) != 0 or np.iscomplexobj(v):
            raise ValueError(f"{name} must be a real scalar, got {v!r}")
    if np.iscomplexobj(a):
        return _core.mittag_leffler_matrix_complex(a.astype(np.complex128), float(alpha),
                                                   float(beta))
    return _core.mittag_leffler_matrix_real(a.astype(np.float64), float(alpha), float(beta))
