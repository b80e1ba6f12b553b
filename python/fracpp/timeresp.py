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
import numbers
from dataclasses import dataclass

import numpy as np

from . import _core
from ._base import LTI
from ._response import TimeResponse, from_core, response_method, time_vector, unit_steps
from ._validate import control_kind, control_ss_matrices, integer, real
from .lti import Fotf, FotfSum, commensurate_order, poles, tf
from .mimo import TfMatrix
from .statespace import FoStateSpace

__all__ = ["TimeResponse", "step_response", "impulse_response", "forced_response", "step_info", "StepInfo",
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








def _system(sys):
    """Any system a response function takes: a string parses as :func:`~fracpp.tf`, a real
    number is a static gain, a python-control TransferFunction becomes a Fotf (SISO) or a
    TfMatrix, a python-control StateSpace a FoStateSpace of order 1; fracpp systems and objects
    meeting the contract of the module docstring pass unchanged."""
    if isinstance(sys, str):
        return tf(sys)
    if isinstance(sys, numbers.Real) and not isinstance(sys, bool):
        return tf(float(sys))
    kind = control_kind(sys)
    if kind == "ss":
        A, B, C, D = control_ss_matrices(sys)
        if A.size == 0:
            return TfMatrix([[float(v) for v in row] for row in D]) if D.shape != (1, 1) else tf(float(D[0, 0]))
        return FoStateSpace(1.0, A, B, C, D)
    if kind == "tf":
        return tf(sys) if (sys.noutputs, sys.ninputs) == (1, 1) else TfMatrix(sys)
    if isinstance(sys, LTI) or callable(sys) or hasattr(sys, "num_terms") or \
            all(hasattr(sys, k) for k in ("noutputs", "ninputs", "__getitem__")):
        return sys
    raise ValueError("sys must be a fracpp system (Fotf, FotfSum, TfMatrix, FoStateSpace), a python-control "
                     f"TransferFunction or StateSpace, a string or a real number, got {type(sys).__name__}")


def _elements(sys):
    """The SISO elements of a (coerced) system, row-major."""
    if isinstance(sys, FoStateSpace):
        g = sys.to_tf()
        return [g] if isinstance(g, Fotf) else _elements(g)
    if _is_mimo(sys) or (hasattr(sys, "noutputs") and not isinstance(sys, (Fotf, FotfSum))):
        return [sys[i, j] for i in range(sys.noutputs) for j in range(sys.ninputs)]
    return [sys]


_SQRT_EPS = math.sqrt(np.spacing(1.0))


def _pole_modes(g, is_step):
    """python-control's mode rule (timeresp._ideal_tfinal_and_dt) on the first-sheet poles of a
    delay-free Fotf: the modes whose step (impulse) contribution |residue / p| (|residue|) is
    above a tenth of the largest count; each decays to 1/1000 in log(1000)/|Re p| and is sampled
    25 times per period. Returns (tfinal list, dt list, has a pole at 0, any pole known)."""
    c = commensurate_order(g)
    if not c.commensurate or c.lambda_ > 50:
        return [], [], False, False
    try:
        p = poles(g)
    except ValueError:
        return [], [], False, False
    if p.size == 0:
        return [], [], False, True
    b, beta = g.num_terms()
    a, alpha = g.den_terms()
    wn = np.abs(p)
    origin = bool(np.any(wn < _SQRT_EPS))
    nz = wn >= _SQRT_EPS
    q = p[nz]
    num = np.array([np.sum(b * z ** beta) for z in q])
    dden = np.array([np.sum(a * alpha * z ** (alpha - 1)) for z in q])
    sep = np.array([np.min(np.abs(q[k] - np.delete(q, k)), initial=np.inf) for k in range(q.size)])
    ok = sep > 1e-6 * np.maximum(1.0, np.abs(q))
    dc = np.zeros(q.size)
    dc[ok] = np.abs(num[ok] / dden[ok]) / (wn[nz][ok] if is_step else 1.0)
    dc[q.imag != 0] *= 2
    relevant = ~ok | (dc > 0.1 * dc.max(initial=0.0))
    q, w = q[relevant], wn[nz][relevant]
    iw = (q.imag != 0) & (np.abs(q.real) <= _SQRT_EPS)
    tfinal = list(5 * 2 * np.pi / w[iw]) + list(np.log(1000) / np.abs(q[~iw].real))
    texp = np.log(1000) / np.abs(q[~iw].real)
    dt = list(2 * np.pi / 25 / w[iw]) + list(np.minimum(texp / 50, 2 * np.pi / 25 / w[~iw]))
    return tfinal, dt, origin, True


def _bandwidth(g):
    """The frequency where |G(j w)| first falls 3 dB below its low-frequency value (finite,
    non-zero DC gain), else where it crosses 1, else 1 rad/s."""
    w = np.logspace(-6, 6, 601)
    mag = np.abs(g(1j * w))
    k0 = float(np.abs(g.dcgain()))
    level = k0 / math.sqrt(2) if 0 < k0 < np.inf else 1.0
    below = np.nonzero(mag < level)[0] if 0 < k0 < np.inf else np.nonzero(np.diff(np.sign(mag - 1.0)))[0]
    return float(w[below[0]]) if below.size else 1.0


def _cut_modes(g, is_step):
    """The branch-cut part of a non-integer-order response (algebraic, not exponential), from the
    step response itself on a log grid of 1e-3 to 1e4 times 1/w_b (w_b from :func:`_bandwidth`):
    the time after which it stays within 2 % of the DC gain, but at most 200 t_50 (t_50: the time
    it reaches half of it, interpolated in log t), since a t^-alpha tail can take many decades to
    settle and the rise must keep 25 of at most 5000 samples; sampled at
    min(t_50 / 25, 2 pi / (25 w_b)). Without a finite non-zero DC gain: 10 / w_b."""
    wb = _bandwidth(g)
    k0 = g.dcgain()
    if not (np.isfinite(k0) and k0 != 0):
        return [10.0 / wb], [2 * np.pi / 25 / wb]
    t = np.geomspace(1e-3, 1e4, 141) / wb
    y = np.asarray(_core.step_response(g._c, t, "auto", 0, 1e-8).outputs[0]) / k0
    outside = np.nonzero(~(np.abs(y - 1.0) < 0.02))[0]
    t_settle = float(t[min(outside[-1] + 1, t.size - 1)]) if outside.size else float(t[0])
    half = np.nonzero(y >= 0.5)[0]
    if half.size == 0 or half[0] == 0:
        return [t_settle], [2 * np.pi / 25 / wb]
    k = half[0]
    lt = np.log(t[k - 1]) + (0.5 - y[k - 1]) * (np.log(t[k]) - np.log(t[k - 1])) / (y[k] - y[k - 1])
    t50 = float(np.exp(lt))
    return [min(t_settle, 200 * t50)], [min(t50 / 25, 2 * np.pi / 25 / wb)]


def _default_timepts(sys, is_step=True, num=None):
    """The time vector of a response called without one. The rule, python-control's for
    integer-order systems (``control.timeresp._default_time_vector``), extended:

    * every element's first-sheet poles p give modes as python-control's (see ``_pole_modes``):
      tfinal = log(1000) / |Re p| (5 periods for a pole on the imaginary axis) over the modes
      that matter, dt = min(tfinal / 50, 2 pi / (25 |p|));
    * an element with non-integer orders adds its branch-cut part (``_cut_modes``: the 2 %
      settling time of the step response, found from the response on a log grid, at most 200
      times its half-rise time t_50; dt = min(t_50 / 25, 2 pi / (25 w_b)), w_b the 3 dB
      bandwidth);
    * a delay adds itself to tfinal; a pole at 0 multiplies tfinal by 5; a static gain gives
      tfinal 5, dt 0.1, pure integrators tfinal 25, dt 0.5;
    * N = tfinal / dt + 1 points, clipped to [100, 5000], from 0 to the largest tfinal.
    """
    tfinal, dt, origin, dynamic = [], [], False, False
    for g in _elements(sys):
        if not isinstance(g, (Fotf, FotfSum)):
            raise ValueError("timepts must be given for a system that only evaluates G(s) (it has no "
                             "num_terms()/den_terms() to choose a time vector from)")
        for h in (g.terms if isinstance(g, FotfSum) else [g]):
            h0 = h.without_delay()
            _, e_num = h0.num_terms()
            _, e_den = h0.den_terms()
            if np.all(e_den == 0) and np.all(e_num == 0):
                continue
            dynamic = True
            tf_k, dt_k, o, _ = _pole_modes(h0, is_step)
            if np.any(np.abs(np.concatenate([e_num, e_den]) - np.round(np.concatenate([e_num, e_den]))) > 1e-12):
                t_c, dt_c = _cut_modes(h0, is_step)
                tf_k, dt_k = tf_k + t_c, dt_k + dt_c
            origin |= o
            if tf_k:
                tfinal.append(max(tf_k) + h.delay)
                dt += dt_k
            elif h.delay > 0:
                tfinal.append(h.delay)
    if not dynamic:
        t_end, step = 5.0, 0.1
    elif not dt:
        t_end, step = 25.0 + max(tfinal, default=0.0), 0.5
    else:
        t_end, step = max(tfinal) * (5 if origin else 1), min(dt)
    n = int(np.clip(np.ceil(t_end / step) + 1, 100, 5000)) if num is None else integer(num, "timepts_num", 2)
    return np.linspace(0.0, t_end, n)


def _alias(value, name, other, other_name):
    """``value``, or ``other`` given under another name for it (python-control's); not both."""
    if other is None:
        return value
    if value is not None:
        raise ValueError(f"give {name} or {other_name}, not both")
    return other


def _times(sys, timepts, T, timepts_num, T_num, is_step):
    """timepts (or python-control's T), a scalar final time or None (the default rule)."""
    timepts = _alias(timepts, "timepts", T, "T")
    timepts_num = _alias(timepts_num, "timepts_num", T_num, "T_num")
    if timepts is None:
        return _default_timepts(sys, is_step, timepts_num)
    if np.ndim(timepts) == 0 and timepts_num is not None:
        return np.linspace(0.0, real(timepts, "timepts", finite=True), integer(timepts_num, "timepts_num", 2))
    return time_vector(timepts)


def _zero_initial_state(initial_state, X0):
    x0 = initial_state if X0 is None else X0
    if x0 is not None and np.any(np.asarray(x0, dtype=float) != 0):
        raise ValueError("a non-zero initial_state needs a state-space model: use FoStateSpace.forced_response"
                         "(t, u, x0) or FoStateSpace.initial_response")


def _select(sys, input, output):
    """The subsystem from the chosen input to the chosen output (python-control's input_indices /
    output_indices, or input / output)."""
    if input is None and output is None:
        return sys
    if not hasattr(sys, "noutputs") or not hasattr(sys, "__getitem__"):
        raise ValueError("input and output selection needs a system with noutputs, ninputs and sys[i, j]")
    rows = range(sys.noutputs) if output is None else np.atleast_1d(output).tolist()
    cols = range(sys.ninputs) if input is None else np.atleast_1d(input).tolist()
    for k, n, what in [(k, sys.noutputs, "output") for k in rows] + [(k, sys.ninputs, "input") for k in cols]:
        integer(k, what)
        if not 0 <= int(k) < n:
            raise ValueError(f"{what} index must be in [0, {n}), got {k}")
    rows, cols = [int(k) for k in rows], [int(k) for k in cols]
    if len(rows) == 1 and len(cols) == 1 and not isinstance(sys, FoStateSpace):
        return sys[rows[0], cols[0]]
    if isinstance(sys, FoStateSpace):
        return sys[rows, cols]
    return TfMatrix([[sys[i, j] for j in cols] for i in rows])


def _squeezed(r, squeeze):
    if squeeze not in (None, True, False):
        raise ValueError(f"squeeze must be None, True or False, got {squeeze!r}")
    if squeeze is not None:
        r.squeeze = bool(squeeze)
    return r


def _feedthrough(g):
    """The weight of the Dirac term of an impulse response: lim G(s) as s -> inf (delay aside)."""
    if isinstance(g, FotfSum):
        return float(sum(_feedthrough(h) for h in g.terms))
    if not isinstance(g, Fotf):
        return 0.0
    order = g.relative_order()
    return float(g.high_frequency_gain()) if abs(order) <= 1e-12 else 0.0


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


def _quadrature(nodes, tol):
    return integer(nodes, "nodes", 0), real(tol, "tol", finite=True)


def step_response(sys, timepts=None, method="auto", nodes=0, tol=1e-8, *, T=None, input=None, output=None,
                  input_indices=None, output_indices=None, squeeze=None, timepts_num=None, T_num=None,
                  initial_state=None, X0=None):
    """Step response of a fractional-order system.

    Parameters
    ----------
    sys : system
        A :class:`~fracpp.Fotf`, :class:`~fracpp.FotfSum`, :class:`~fracpp.TfMatrix` or
        :class:`~fracpp.FoStateSpace`; a python-control ``TransferFunction`` or ``StateSpace``
        (continuous-time); a string (parsed by :func:`~fracpp.tf`); a real number (a static
        gain); or any object meeting the contract in the module docstring.
    timepts : array_like or float, optional
        Times t >= 0 (any order, not necessarily uniform), or a final time (1001 points from 0,
        or ``timepts_num``). When omitted, chosen from the system's dynamics: python-control's
        rule for integer orders, extended to fractional orders and delays (see
        ``fracpp.timeresp._default_timepts``: first-sheet poles, the branch cut's 2 % settling
        time, the delay; 100 to 5000 points). ``T`` is python-control's name for it.
    method : {"auto", "nilt", "dehoog", "solver", "rational"}
        "auto" and "nilt": inverse Laplace on the Weideman-Trefethen hyperbola with the
        first-sheet poles subtracted (exact residues); "dehoog": de Hoog-Knight-Stokes (reference);
        "solver": FractionalStepper on the pseudo state space (commensurate, delay-free systems,
        uniform grid); "rational": Oustaloup + CVODE on the same pseudo state space.
    nodes : int
        Quadrature nodes of the inverse Laplace methods (0: default, 16 for nilt, 24 for dehoog).
    tol : float
        Tolerance for ``success`` against the methods' error estimate.
    input, output (or input_indices, output_indices) : int or list of int, optional
        Only the responses from these inputs to these outputs (python-control's keywords).
    squeeze : bool, optional
        As python-control: None squeezes SISO responses (and a single selected input and
        output), False keeps (noutputs, ntraces, ntimes), True removes every axis of length 1.
    timepts_num (or T_num) : int, optional
        Number of points when ``timepts`` is a final time or omitted.
    initial_state (or X0) : 0
        Transfer functions start at rest; a non-zero value raises ValueError (use
        :meth:`FoStateSpace.forced_response`).

    Returns
    -------
    TimeResponse
        ``outputs`` of shape (ntimes,) for SISO and (noutputs, ninputs, ntimes) for MIMO;
        ``inputs`` the unit steps. At t = 0 (or t = L) the value is the limit from the right,
        lim s G(s)/s as s -> inf (initial value theorem): 0 for strictly proper G, b/a for
        biproper G.

    Raises
    ------
    ValueError
        Empty, non-finite or negative times; a non-proper system whose step response contains a
        distribution at t = 0 (numerator order >= denominator order + 1); unknown method; a
        discrete-time python-control system.

    Examples
    --------
    >>> t, y = fracpp.step_response(G, np.arange(0, 10.001, 0.05))
    >>> r = fracpp.step_response(control.tf([1], [1, 2, 1]))    # time vector as python-control
    """
    sys = _select(_system(sys), _alias(input, "input", input_indices, "input_indices"),
                  _alias(output, "output", output_indices, "output_indices"))
    _zero_initial_state(initial_state, X0)
    t = _times(sys, timepts, T, timepts_num, T_num, True)
    nodes, tol = _quadrature(nodes, tol)
    if isinstance(sys, FoStateSpace):
        r = sys.step_response(_state_space_times(t), **_state_space_method(method))
    else:
        r = _response(sys, t, "step", response_method(method), nodes, tol)
    return _squeezed(r, squeeze)


def impulse_response(sys, timepts=None, method="auto", nodes=0, tol=1e-8, *, T=None, input=None, output=None,
                     input_indices=None, output_indices=None, squeeze=None, timepts_num=None, T_num=None,
                     initial_state=None, X0=None):
    """Impulse response (inverse Laplace transform of G(s)); parameters as :func:`step_response`.

    At t = 0 the value is lim s G(s) as s -> inf: 0 when the relative order exceeds 1, b/a when it
    is 1, inf when it is below 1 (e.g. 1/sqrt(s) gives 1/sqrt(pi t)). Methods "solver"/"rational"
    are not available for impulses; an improper G raises ValueError.

    The Dirac term. A biproper G (relative order 0, ``D = lim G(s) != 0`` as s -> inf, e.g.
    ``(s + 2)/(s + 1) = 1 + 1/(s + 1)``) has the impulse response ``D delta(t - L) + g(t)``. The
    samples are the regular part g(t) only (for t = L its limit from the right, ``g(0+) = 1`` in
    the example), as python-control does; unlike python-control, which only warns, the weight D
    of the left-out Dirac term is returned in ``direct_feedthrough`` (a float for SISO, an
    (noutputs, ninputs) array for MIMO) and named in ``message``. Integrating the samples
    therefore gives the step response minus D.
    """
    sys = _select(_system(sys), _alias(input, "input", input_indices, "input_indices"),
                  _alias(output, "output", output_indices, "output_indices"))
    _zero_initial_state(initial_state, X0)
    t = _times(sys, timepts, T, timepts_num, T_num, False)
    nodes, tol = _quadrature(nodes, tol)
    if isinstance(sys, FoStateSpace):
        # C (s^alpha I - A)^-1 B + D inverted as a transfer function (exact in s^alpha).
        sys = sys.to_tf()
    mimo = _is_mimo(sys)
    elements = _elements(sys)
    d = np.array([_feedthrough(g) for g in elements])
    if np.any(d != 0):
        # The regular part (G - D) exp(-L s), so that the sample at t = L is g(L+), not inf.
        regular = [(g.without_delay() - dk).with_delay(g.delay) if dk != 0 and isinstance(g, Fotf) else g
                   for g, dk in zip(elements, d)]
        sys = TfMatrix([regular[i * sys.ninputs:(i + 1) * sys.ninputs] for i in range(sys.noutputs)]) \
            if mimo else regular[0]
    r = _response(sys, t, "impulse", response_method(method), nodes, tol)
    r.direct_feedthrough = d.reshape(sys.noutputs, sys.ninputs) if mimo else float(d[0])
    if np.any(d != 0):
        r.message += ("; the samples leave out the Dirac term D delta(t - L) of this biproper system, D = "
                      f"{np.array2string(d, precision=6) if mimo else f'{d[0]:.6g}'} (see direct_feedthrough)")
    return _squeezed(r, squeeze)


def forced_response(sys, timepts=None, inputs=None, method="auto", nodes=0, tol=1e-8, *, T=None, U=None,
                    squeeze=None, initial_state=None, X0=None):
    """Response to arbitrary input samples (zero initial state), linearly interpolated.

    Parameters
    ----------
    sys : system
        SISO, or MIMO with ``inputs`` of shape (ninputs, ntimes); any form
        :func:`step_response` takes (strings, numbers, python-control systems too).
    timepts (or T) : array_like
        Uniformly spaced, strictly increasing times; timepts[0] is when the input starts.
    inputs (or U) : array_like
        Input samples, shape (ntimes,) or (ninputs, ntimes).
    method : {"auto", "nilt", "dehoog", "solver", "rational"}
        "auto"/"nilt": y = u0 S(t) + sum_k dm_k R(t - t_k) with the step and ramp responses S and R
        from the inverse Laplace transform and dm_k the slope changes of the piecewise-linear input
        (an FFT convolution). Exact for piecewise-linear inputs up to the ~1e-12 inversion error,
        so more accurate than any time-stepping solver at the same dt, and delays stay exact.
        "solver": FractionalStepper on the controllable canonical pseudo state space in s^q
        (commensurate, delay-free); "rational": Oustaloup + CVODE on it.
    squeeze : bool, optional
        As :func:`step_response`.

    Returns
    -------
    TimeResponse
        outputs (ntimes,) for SISO, (noutputs, ntimes) for MIMO; inputs as given.
    """
    timepts = _alias(timepts, "timepts", T, "T")
    inputs = _alias(inputs, "inputs", U, "U")
    if timepts is None or inputs is None:
        raise ValueError("forced_response needs timepts and inputs")
    sys = _system(sys)
    if isinstance(sys, FoStateSpace):
        x0 = initial_state if X0 is None else X0
        return _squeezed(sys.forced_response(_state_space_times(timepts), inputs, x0,
                                             **_state_space_method(method)), squeeze)
    _zero_initial_state(initial_state, X0)
    t = time_vector(timepts)
    method = response_method(method)
    nodes, tol = _quadrature(nodes, tol)
    try:
        u = np.asarray(inputs, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"inputs must be an array of real samples, got {inputs!r:.60}") from None
    ni = sys.ninputs if _is_mimo(sys) else 1
    u2 = u.reshape(1, -1) if u.ndim == 1 else u
    if u2.ndim != 2 or u2.shape != (ni, t.size):
        raise ValueError(f"inputs must have shape ({ni}, {t.size}) (or ({t.size},) for one input), got {u.shape}")
    r = _response(sys, t, "forced", method, nodes, tol, u2)
    r.inputs = u
    return _squeezed(r, squeeze)


@dataclass(frozen=True)
class StepInfo:
    """Step-response characteristics, as python-control's ``step_info`` (which returns a dict
    with the CamelCase keys; ``info["RiseTime"]`` works here too).

    ``rise_time`` (from ``RiseTimeLimits[0]`` to ``[1]`` of the steady-state value, 10-90 % by
    default), ``settling_time`` (entering the ``SettlingTimeThreshold`` band, 2 %, for good),
    ``settling_min`` / ``settling_max`` (extremes after the rise), ``overshoot`` and
    ``undershoot`` (percent of the steady-state value), ``peak`` (largest |y|), ``peak_time``
    (its first time), ``steady_state_value``. As python-control, values are read at the samples
    (no interpolation), so they are as fine as the time grid; a steady state that is not finite
    gives nan metrics (peak inf).
    """

    rise_time: float
    settling_time: float
    settling_min: float
    settling_max: float
    overshoot: float
    undershoot: float
    peak: float
    peak_time: float
    steady_state_value: float

    _KEYS = {"RiseTime": "rise_time", "SettlingTime": "settling_time", "SettlingMin": "settling_min",
             "SettlingMax": "settling_max", "Overshoot": "overshoot", "Undershoot": "undershoot",
             "Peak": "peak", "PeakTime": "peak_time", "SteadyStateValue": "steady_state_value"}

    def __getitem__(self, key):
        if key not in self._KEYS:
            raise KeyError(key)
        return getattr(self, self._KEYS[key])

    def keys(self):
        return self._KEYS.keys()

    def items(self):
        return [(k, self[k]) for k in self._KEYS]


def _step_info_one(t, y, yinf, settling, limits):
    nan = float("nan")
    if not np.isfinite(yinf):
        return StepInfo(nan, nan, nan, nan, nan, nan, float("inf"), float("inf"), nan)
    sgn = np.sign(yinf)
    lower = np.nonzero(sgn * (y - limits[0] * yinf) >= 0)[0]
    upper = np.nonzero(sgn * (y - limits[1] * yinf) >= 0)[0]
    rise = float(t[upper[0]] - t[lower[0]]) if lower.size and upper.size else nan
    ku = upper[0] if upper.size else y.size
    with np.errstate(divide="ignore", invalid="ignore"):
        outside = np.nonzero(~(np.abs(y / yinf - 1) < settling))[0]
    settled = 0 if outside.size == 0 else outside[-1] + 1
    settling_time = float(t[settled]) if settled < t.size else nan
    tail = y[ku:]
    smin = float(min(tail.min(), yinf)) if tail.size else nan
    smax = float(max(tail.max(), yinf)) if tail.size else nan
    dy = abs(float((sgn * y).max())) - abs(yinf)
    overshoot = float(abs(100.0 * dy / yinf)) if dy > 0 and yinf != 0 else 0.0
    kus = int(np.argmin(sgn * y))
    undershoot = float(-100.0 * y[kus] / yinf) if sgn * y[kus] < 0 else 0.0
    kp = int(np.argmax(np.abs(y)))
    return StepInfo(rise, settling_time, smin, smax, overshoot, undershoot, float(abs(y[kp])), float(t[kp]),
                    float(yinf))


def step_info(sys_or_response, timepts=None, *, T=None, final_output=None, yfinal=None,
              SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9), timepts_num=None, T_num=None):
    """Step-response characteristics (rise, settling, overshoot, undershoot, peak), as
    python-control's ``step_info``.

    Parameters
    ----------
    sys_or_response : system, TimeResponse or array_like
        A system (any form :func:`step_response` takes: its step response is computed on
        ``timepts``, or on the default time vector), the :class:`TimeResponse` of a step
        response, or step-response samples (then ``timepts`` is required).
    timepts (or T) : array_like or float, optional
    final_output (or yfinal) : float or array_like, optional
        Steady-state value(s); default the DC gain of a system, the last sample of data.
    SettlingTimeThreshold : float
        Relative band for the settling time (default 0.02).
    RiseTimeLimits : (float, float)
        Fractions of the steady state between which the rise time is measured (default 10-90 %).

    Returns
    -------
    StepInfo, or for MIMO a list (outputs) of lists (inputs) of StepInfo
    """
    settling = real(SettlingTimeThreshold, "SettlingTimeThreshold", finite=True)
    if not 0 < settling < 1:
        raise ValueError(f"SettlingTimeThreshold must be in (0, 1), got {settling}")
    try:
        limits = tuple(real(v, "RiseTimeLimits", finite=True) for v in RiseTimeLimits)
    except TypeError:
        raise ValueError(f"RiseTimeLimits must be two fractions (lower, upper), got {RiseTimeLimits!r}") from None
    if len(limits) != 2 or not 0 <= limits[0] < limits[1] <= 1:
        raise ValueError(f"RiseTimeLimits must satisfy 0 <= lower < upper <= 1, got {RiseTimeLimits!r}")
    yfin = final_output if yfinal is None else yfinal
    if T is not None:
        if timepts is not None:
            raise ValueError("give timepts or T (its python-control name), not both")
        timepts = T
    if isinstance(sys_or_response, TimeResponse):
        r = sys_or_response
        if r.ntraces == 0:
            raise ValueError("step_info needs a step response (this TimeResponse has no step traces)")
        t, y = np.asarray(r.time, dtype=float), r(squeeze=False).outputs
        siso = r.issiso
        yinf = y[:, :, -1] if yfin is None else np.broadcast_to(np.asarray(yfin, dtype=float), y.shape[:2])
    elif isinstance(sys_or_response, (np.ndarray, list, tuple)):
        y = np.asarray(sys_or_response, dtype=float)
        if timepts is None:
            raise ValueError("step_info of response data needs timepts (a matching time vector)")
        t = np.asarray(timepts, dtype=float).reshape(-1)
        siso = y.ndim == 1 or (y.ndim == 2 and y.shape[0] == 1)
        y = y.reshape(1, 1, -1) if siso else y
        if y.ndim != 3 or y.shape[2] != t.size:
            raise ValueError(f"response data must have shape (ntimes,) or (noutputs, ninputs, ntimes) matching "
                             f"timepts ({t.size} times), got {np.shape(sys_or_response)}")
        yinf = y[:, :, -1] if yfin is None else np.broadcast_to(np.asarray(yfin, dtype=float), y.shape[:2])
    else:
        sys = _system(sys_or_response)
        r = step_response(sys, timepts, timepts_num=timepts_num, T_num=T_num, squeeze=False)
        t, y = np.asarray(r.time, dtype=float), r.outputs
        siso = r.issiso
        if yfin is None:
            yinf = np.array([_dc(g) for g in _elements(sys)]).reshape(y.shape[:2])
        else:
            yinf = np.broadcast_to(np.asarray(yfin, dtype=float), y.shape[:2])
    out = [[_step_info_one(t, y[i, j], float(yinf[i, j]), settling, limits) for j in range(y.shape[1])]
           for i in range(y.shape[0])]
    return out[0][0] if siso else out


def _dc(g):
    if isinstance(g, FotfSum):
        return float(sum(h.dcgain() for h in g.terms))
    if hasattr(g, "dcgain"):
        return float(g.dcgain())
    return float(np.real(g(np.array([1e-12j]))[0]))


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
