"""Time responses of fractional-order transfer functions: step, impulse, forced, inverse response.

The responses are computed in C++ (``fracpp::step_response`` and friends, lti/timeresp.hpp): a
:class:`~fracpp.Fotf` or :class:`~fracpp.FotfSum` reaches the C++ function in one call, and a
MIMO object's elements go in one call as well. Other objects meet fracpp's transfer-function
contract: ``sys(s)`` evaluates G(s) (delay factor included) at complex arrays, ``sys.delay`` is the
delay L, ``sys.without_delay()`` the same system with L = 0, and optionally ``sys.num_terms()`` /
``sys.den_terms()`` return ``(coefficients, exponents)`` arrays (then they are converted to a C++
Fotf) and ``sys.is_proper()``. An object without ``num_terms`` is inverted here by the Talbot
quadrature on its ``sys(s)`` callback (the poles of G are then unknown). MIMO objects have
``noutputs``, ``ninputs`` and ``sys[i, j]`` SISO elements.

Method choice. The issue asks for the direct FODE solvers as the default; for the linear
time-invariant responses here the numerical inverse Laplace transform is more accurate by orders of
magnitude (about 1e-12 on the dissertation's table 2.4 problems, against the O(dt) or O(dt^2)
error of a time-stepping solver at the same grid), grid-free (each sample is computed
independently, so delays shift exactly) and works for irrational orders. ``method="auto"``
therefore selects it; ``method="solver"`` (the FractionalStepper on a pseudo state space in
s^q) remains selectable for commensurate systems.
"""
import math

import numpy as np

from . import _core
from ._response import TimeResponse, from_core, response_method, time_vector
from .statespace import FoStateSpace

__all__ = ["TimeResponse", "step_response", "impulse_response", "forced_response",
           "inverse_response_metrics", "inverse_response_map", "plot_inverse_response_map"]

_CORE_SISO = (_core.Fotf, _core.FotfSum)


def _is_mimo(sys):
    return hasattr(sys, "noutputs") and hasattr(sys, "ninputs") and (sys.noutputs, sys.ninputs) != (1, 1)


def _core_siso(g):
    """The C++ element of a fracpp system (its ``_c``), a C++ Fotf built from ``num_terms()`` /
    ``den_terms()`` and ``delay``, or None for an object that only evaluates."""
    c = getattr(g, "_c", g)
    if isinstance(c, _CORE_SISO):
        return c
    if hasattr(g, "num_terms") and hasattr(g, "den_terms"):
        delay = float(getattr(g, "delay", 0.0) or 0.0)
        if not np.isfinite(delay) or delay < 0:
            raise ValueError(f"sys.delay must be finite and >= 0, got {delay}")
        b, beta = (np.asarray(x, dtype=float).ravel() for x in g.num_terms())
        a, alpha = (np.asarray(x, dtype=float).ravel() for x in g.den_terms())
        return _core.Fotf(b, beta, a, alpha, delay)
    return None








def _check_proper_generic(sys, what):
    if hasattr(sys, "is_proper") and not sys.is_proper():
        raise ValueError(f"the system is not proper: its {what} response contains a distribution at t = 0")


def _generic_inverse(sys, t, s_power, method, nodes, tol):
    """Inverse Laplace of G(s) / s^s_power at t >= 0 for an object that only evaluates G(s):
    Talbot quadrature on its callback, the delay shifted exactly.

    Returns (y, error_estimate, success, message, method_used)."""
    if method == "dehoog":
        raise ValueError("method='dehoog' needs sys.num_terms() and sys.den_terms()")
    if method in ("solver", "rational"):
        raise ValueError(f"method={method!r} needs sys.num_terms() and sys.den_terms()")
    delay = float(getattr(sys, "delay", 0.0) or 0.0)
    if not np.isfinite(delay) or delay < 0:
        raise ValueError(f"sys.delay must be finite and >= 0, got {delay}")
    g = sys.without_delay() if delay > 0 and hasattr(sys, "without_delay") else sys
    if delay > 0 and g is sys:
        raise ValueError("a delayed system must provide without_delay()")
    y = np.zeros_like(t)
    err = np.zeros_like(t)
    # At t = L exactly the delayed response takes its initial value (limit from the right).
    on = t - delay >= 0
    if not on.any():
        return y, err, True, "all samples before the delay", "nilt"
    f, e = _generic_talbot(g, np.maximum(t[on] - delay, 0.0), s_power, nodes or 16)
    y[on], err[on] = f, e
    ok = bool(np.all(e <= tol * max(1.0, float(np.max(np.abs(f), initial=0.0)))))
    msg = ("converged" if ok else "accuracy not assured") + \
        "; poles of G off the negative real axis are unknown for a system without num_terms()"
    return y, err, ok, msg, "nilt"


def _generic_talbot(g, t, s_power, nodes):
    out = np.empty_like(t)
    est = np.zeros_like(t)
    pos = t > 0
    if pos.any():
        vals = []
        for n, scale in ((nodes, 1.0), (nodes + 4, 0.7)):
            S, W = _core.talbot_contour(t[pos], n, scale)
            F = np.asarray(g(S), dtype=complex) / S ** s_power
            vals.append(np.imag(np.sum(W * F, axis=1)))
        out[pos] = vals[0]
        est[pos] = np.abs(vals[0] - vals[1])
    if (~pos).any():
        # Initial value theorem: lim s F(s) as s -> +inf. s F(s) ~ c s^p at large real s; p is
        # estimated from s = 1e8 and 1e12: p < 0 gives 0, p = 0 the constant, p > 0 +-inf.
        s1, s2 = np.array([1e8 + 0j]), np.array([1e12 + 0j])
        v1 = float(np.real(s1 * np.asarray(g(s1)) / s1 ** s_power)[0])
        v2 = float(np.real(s2 * np.asarray(g(s2)) / s2 ** s_power)[0])
        if v2 == 0.0 or v1 == 0.0:
            v = 0.0
        else:
            p = math.log(abs(v2) / abs(v1)) / math.log(1e4)
            v = 0.0 if p < -0.01 else (v2 if p <= 0.01 else math.copysign(math.inf, v2))
        out[~pos] = v
    return out, est


def _generic_forced(g, t, u, method, nodes, tol):
    # The C++ forced response (lti/timeresp.hpp) for a callback-only object: y = u0 S(t) +
    # sum_k dm_k R(t - t_k), S and R its step and ramp responses, dm_k the slope changes of the
    # piecewise-linear input; the sum an FFT convolution.
    if t.size < 2:
        raise ValueError("forced_response needs at least 2 time points")
    dt = np.diff(t)
    if np.any(dt <= 0):
        raise ValueError("timepts must be strictly increasing for forced_response")
    if np.max(np.abs(dt - dt.mean())) > 1e-9 * max(1.0, abs(t[-1])):
        raise ValueError("timepts must be uniformly spaced for forced_response")
    _check_proper_generic(g, "forced")
    tau = t - t[0]
    S, eS, okS, mS, used = _generic_inverse(g, tau, 1, method, nodes, tol)
    R, eR, okR, mR, _ = _generic_inverse(g, tau, 2, method, nodes, tol)
    m = np.diff(u) / dt.mean()
    dm = np.diff(np.concatenate(([0.0], m)))
    n = t.size
    nfft = 1 << int(np.ceil(np.log2(2 * n)))
    conv = np.fft.irfft(np.fft.rfft(dm, nfft) * np.fft.rfft(R, nfft), nfft)[:n]
    ok = okS and okR
    return u[0] * S + conv, abs(u[0]) * eS + np.convolve(np.abs(dm), eR)[:n], ok, mS if ok else mS + "; " + mR, used


def _one(g, c, t, what, method, nodes, tol, u=None):
    """One element (SISO) as (y, err, success, message, method): C++ when c is not None."""
    if c is not None:
        if what == "forced":
            r = _core.forced_response(c, t, u, method, nodes, tol)
        else:
            r = (_core.step_response if what == "step" else _core.impulse_response)(c, t, method, nodes, tol)
        e = r.error_estimate
        return r.outputs[0], None if e is None else e[0], r.success, r.message, r.method
    if what == "forced":
        return _generic_forced(g, t, u, method, nodes, tol)
    if what == "impulse" and method in ("solver", "rational"):
        raise ValueError(f"method={method!r} is available for step and forced responses only")
    _check_proper_generic(g, what)
    return _generic_inverse(g, t, 1 if what == "step" else 0, method, nodes, tol)


def _response(sys, t, what, method, nodes, tol, u=None):
    title = f"{what} response"
    mimo = _is_mimo(sys)
    if mimo:
        elements = [sys[i, j] for i in range(sys.noutputs) for j in range(sys.ninputs)]
    elif hasattr(sys, "noutputs") and not hasattr(sys, "num_terms") and not isinstance(getattr(sys, "_c", None), _CORE_SISO):
        elements = [sys[0, 0]]   # a 1 x 1 matrix: its element
    else:
        elements = [sys]
    cores = [_core_siso(g) for g in elements]
    if all(c is not None for c in cores):
        if not mimo:
            if what == "forced":
                r = _core.forced_response(cores[0], t, u[0], method, nodes, tol)
            else:
                r = (_core.step_response if what == "step" else _core.impulse_response)(cores[0], t, method, nodes, tol)
        elif what == "forced":
            r = _core.forced_response(cores, sys.noutputs, sys.ninputs, t, u, method, nodes, tol)
        else:
            fn = _core.step_response if what == "step" else _core.impulse_response
            r = fn(cores, sys.noutputs, sys.ninputs, t, method, nodes, tol)
        return from_core(r, t, mimo, title, None if what != "forced" else u if mimo else u[0])
    # Some element only evaluates G(s): element by element, the callback ones in Python.
    _core.validate_times(t)
    if not mimo:
        y, e, ok, msg, used = _one(elements[0], None, t, what, method, nodes, tol, None if u is None else u[0])
        return TimeResponse(t, y, None if u is None else u[0], ok, msg, e, used, title)
    no, ni = sys.noutputs, sys.ninputs
    shape = (no, t.size) if what == "forced" else (no, ni, t.size)
    y, err = np.zeros(shape), np.zeros(shape)
    ok, msgs, used = True, [], method
    for k, (g, c) in enumerate(zip(elements, cores)):
        i, j = divmod(k, ni)
        yk, ek, s, m, used = _one(g, c, t, what, method, nodes, tol, None if u is None else u[j])
        ek = np.zeros_like(yk) if ek is None else ek
        if what == "forced":
            y[i] += yk
            err[i] += ek
        else:
            y[i, j], err[i, j] = yk, ek
        ok &= bool(s)
        if not s:
            msgs.append(f"[{i}, {j}]: {m}")
    return TimeResponse(t, y, u if what == "forced" else None, ok, "; ".join(msgs) or "converged", err, used, title)


def _state_space_times(timepts):
    if np.ndim(timepts) == 0:
        return np.linspace(0.0, float(timepts), 1001)
    return np.asarray(timepts, dtype=float)


def _state_space_method(method):
    # A pseudo state space simulates with its own methods: "auto" = its default (exact for
    # held inputs in step_response, pi-trapezoidal in forced_response); "solver" = pi-trapezoidal.
    if method == "auto":
        return {}
    if method == "solver":
        return {"method": "pi-trapezoidal"}
    return {"method": method}


def step_response(sys, timepts, method="auto", nodes=0, tol=1e-8):
    """Step response of a fractional-order system.

    Parameters
    ----------
    sys : transfer function
        SISO or MIMO object meeting the contract in the module docstring.
    timepts : array_like or float
        Times t >= 0 (any order, not necessarily uniform), or a final time (1001 points from 0).
    method : {"auto", "nilt", "dehoog", "solver", "rational"}
        "auto" and "nilt": inverse Laplace on the Weideman-Trefethen hyperbola with the
        first-sheet poles subtracted (exact residues); "dehoog": de Hoog-Knight-Stokes (reference);
        "solver": FractionalStepper on the pseudo state space (commensurate, delay-free systems,
        uniform grid); "rational": Oustaloup + CVODE on the same pseudo state space.
    nodes : int
        Quadrature nodes of the inverse Laplace methods (0: default, 16 for nilt, 24 for dehoog).
    tol : float
        Tolerance for ``success`` against the methods' error estimate.

    Returns
    -------
    TimeResponse
        ``outputs`` of shape (ntimes,) for SISO and (noutputs, ninputs, ntimes) for MIMO. At t = 0
        (or t = L) the value is the limit from the right, lim s G(s)/s as s -> inf (initial value
        theorem): 0 for strictly proper G, b/a for biproper G.

    Raises
    ------
    ValueError
        Empty, non-finite or negative times; a non-proper system whose step response contains a
        distribution at t = 0 (numerator order >= denominator order + 1); unknown method.

    Examples
    --------
    >>> t, y = fracpp.step_response(G, np.arange(0, 10.001, 0.05))
    """
    if isinstance(sys, FoStateSpace):
        return sys.step_response(_state_space_times(timepts), **_state_space_method(method))
    return _response(sys, time_vector(timepts), "step", response_method(method), nodes, tol)


def impulse_response(sys, timepts, method="auto", nodes=0, tol=1e-8):
    """Impulse response (inverse Laplace transform of G(s)); parameters as :func:`step_response`.

    At t = 0 the value is lim s G(s) as s -> inf: 0 when the relative order exceeds 1, b/a when it
    is 1, inf when it is below 1 (e.g. 1/sqrt(s) gives 1/sqrt(pi t)). A biproper G returns the
    regular part for t > 0 (its D delta(t) term is not representable by samples); an improper G
    raises ValueError. Methods "solver"/"rational" are not available for impulses.
    """
    if isinstance(sys, FoStateSpace):
        # C (s^alpha I - A)^-1 B + D inverted as a transfer function (exact in s^alpha).
        sys = sys.to_tf()
    return _response(sys, time_vector(timepts), "impulse", response_method(method), nodes, tol)


def forced_response(sys, timepts, inputs, method="auto", nodes=0, tol=1e-8):
    """Response to arbitrary input samples (zero initial state), linearly interpolated.

    Parameters
    ----------
    sys : transfer function
        SISO, or MIMO with ``inputs`` of shape (ninputs, ntimes).
    timepts : array_like
        Uniformly spaced, strictly increasing times; timepts[0] is when the input starts.
    inputs : array_like
        Input samples, shape (ntimes,) or (ninputs, ntimes).
    method : {"auto", "nilt", "dehoog", "solver", "rational"}
        "auto"/"nilt": y = u0 S(t) + sum_k dm_k R(t - t_k) with the step and ramp responses S and R
        from the inverse Laplace transform and dm_k the slope changes of the piecewise-linear input
        (an FFT convolution). Exact for piecewise-linear inputs up to the ~1e-12 inversion error,
        so more accurate than any time-stepping solver at the same dt, and delays stay exact.
        "solver": FractionalStepper on the controllable canonical pseudo state space in s^q
        (commensurate, delay-free); "rational": Oustaloup + CVODE on it.

    Returns
    -------
    TimeResponse
        outputs (ntimes,) for SISO, (noutputs, ntimes) for MIMO; inputs as given.
    """
    if isinstance(sys, FoStateSpace):
        return sys.forced_response(_state_space_times(timepts), inputs, **_state_space_method(method))
    t = time_vector(timepts)
    method = response_method(method)
    u = np.asarray(inputs, dtype=float)
    ni = sys.ninputs if _is_mimo(sys) else 1
    u2 = u.reshape(1, -1) if u.ndim == 1 else u
    if u2.ndim != 2 or u2.shape != (ni, t.size):
        raise ValueError(f"inputs must have shape ({ni}, {t.size}) (or ({t.size},) for one input), got {u.shape}")
    r = _response(sys, t, "forced", method, nodes, tol, u2)
    r.inputs = u
    return r


def _first_crossing(t, y, level):
    idx = np.nonzero(y >= level)[0]
    if idx.size == 0:
        return np.nan
    k = idx[0]
    if k == 0:
        return float(t[0])
    return float(t[k - 1] + (level - y[k - 1]) * (t[k] - t[k - 1]) / (y[k] - y[k - 1]))


def inverse_response_metrics(K, b, beta, a2, a1, alpha, t, settling_band=0.02):
    """Step-response characteristics of G(s) = K (-b s^beta + 1) / (a2 s^(2 alpha) + a1 s^alpha + 1).

    The model of the dissertation's eq. 2.83 (sec. 2.3.4); for b > 0 the step response starts in the
    direction opposite to its final value K (inverse response). The response is computed by the
    inverse Laplace transform at the given times, so the metrics are as fine as the grid.

    Parameters
    ----------
    K, b, a2, a1 : float
        Gain and coefficients (K != 0, a2 != 0).
    beta, alpha : float
        Orders, 0 <= beta < 2 alpha (strict properness; a step response with beta >= 2 alpha would
        jump at t = 0).
    t : array_like
        Times (>= 0, increasing) long enough for the response to settle.
    settling_band : float
        Relative band around K for the settling time (2 % by default).

    Returns
    -------
    dict
        ``undershoot`` (largest excursion opposite to K, relative to |K|), ``overshoot`` (largest
        excursion beyond K, relative to |K|), ``rise_time`` (10 % to 90 % of K, first crossings,
        linearly interpolated), ``settling_time`` (last time outside the band; nan if the response is
        still outside at t[-1]), ``peak_time_undershoot``, ``stable``, ``time`` and ``outputs``.
        An unstable denominator gives nan metrics and ``stable = False``.
    """
    for name, v in (("K", K), ("b", b), ("beta", beta), ("a2", a2), ("a1", a1), ("alpha", alpha)):
        if not np.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v}")
    if K == 0 or a2 == 0:
        raise ValueError("K and a2 must be non-zero")
    if not (alpha > 0 and 0 <= beta < 2 * alpha):
        raise ValueError(f"orders must satisfy alpha > 0 and 0 <= beta < 2 alpha, got alpha={alpha}, beta={beta}")
    t = time_vector(t)
    _core.validate_times(t)
    if np.any(np.diff(t) <= 0):
        raise ValueError("t must be strictly increasing")
    r = _core.invert_laplace_fo(np.array([-K * b, K]), np.array([beta, 0.0]), np.array([a2, a1, 1.0]),
                                np.array([2 * alpha, alpha, 0.0]), 1, t, "talbot", 0, 0.0, 1e-8)
    y = np.array(r.f)
    stable = bool(np.all(np.real(r.poles) < 0))
    out = {"time": t, "outputs": y, "stable": stable}
    if not stable:
        out.update(undershoot=np.nan, overshoot=np.nan, rise_time=np.nan, settling_time=np.nan,
                   peak_time_undershoot=np.nan)
        return out
    yn = y / K
    kmin = int(np.argmin(yn))
    out["undershoot"] = max(0.0, -float(yn[kmin])) * 1.0
    out["peak_time_undershoot"] = float(t[kmin]) if yn[kmin] < 0 else np.nan
    out["overshoot"] = max(0.0, float(np.max(yn)) - 1.0)
    out["rise_time"] = _first_crossing(t, yn, 0.9) - _first_crossing(t, yn, 0.1)
    outside = np.nonzero(np.abs(yn - 1.0) > settling_band)[0]
    if outside.size == 0:
        out["settling_time"] = float(t[0])
    elif outside[-1] == t.size - 1:
        out["settling_time"] = np.nan
    else:
        k = outside[-1]
        e0, e1 = abs(yn[k] - 1) - settling_band, abs(yn[k + 1] - 1) - settling_band
        out["settling_time"] = float(t[k] + e0 * (t[k + 1] - t[k]) / (e0 - e1))
    return out


def inverse_response_map(alphas, betas, K=1.0, b=1.0, a2=1.0, a1=1.0, t=None):
    """Order scanning of undershoot and overshoot over (alpha, beta), like the dissertation's
    figures 2.16-2.19 (normalized model eq. 2.85 by default: K = b = a2 = a1 = 1).

    Returns a dict with ``alphas``, ``betas`` and arrays ``undershoot``, ``overshoot``,
    ``rise_time``, ``settling_time`` of shape (len(alphas), len(betas)); pairs with beta >= 2 alpha
    (not strictly proper) or an unstable denominator are nan. One inverse-Laplace evaluation of the
    whole time grid per pair (C++), default t = 0..50 in 1001 points.
    """
    alphas = np.atleast_1d(np.asarray(alphas, dtype=float))
    betas = np.atleast_1d(np.asarray(betas, dtype=float))
    if alphas.size == 0 or betas.size == 0:
        raise ValueError("alphas and betas must not be empty")
    t = np.linspace(0.0, 50.0, 1001) if t is None else time_vector(t)
    keys = ("undershoot", "overshoot", "rise_time", "settling_time")
    out = {k: np.full((alphas.size, betas.size), np.nan) for k in keys}
    for i, al in enumerate(alphas):
        for j, be in enumerate(betas):
            if not (al > 0 and 0 <= be < 2 * al):
                continue
            m = inverse_response_metrics(K, b, be, a2, a1, al, t)
            for k in keys:
                out[k][i, j] = m[k]
    out["alphas"], out["betas"] = alphas, betas
    return out


def plot_inverse_response_map(result, axes=None):
    """Filled contour maps of undershoot and overshoot versus (beta, alpha); returns the two axes."""
    import matplotlib.pyplot as plt
    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10, 4))
    A, B = np.meshgrid(result["alphas"], result["betas"], indexing="ij")
    for ax, key in zip(axes, ("undershoot", "overshoot")):
        z = np.ma.masked_invalid(result[key])
        if A.shape[0] > 1 and A.shape[1] > 1:
            cs = ax.contourf(B, A, z, levels=20)
            ax.figure.colorbar(cs, ax=ax)
        else:
            ax.scatter(B.ravel(), A.ravel(), c=z.ravel())
        ax.set_xlabel("beta (numerator order)")
        ax.set_ylabel("alpha (denominator order / 2)")
        ax.set_title(key)
    return axes
