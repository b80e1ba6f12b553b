"""Section 5.6 of the dissertation reproduced and extended: FO MPC against an integer-order MPC
(the dissertation's "Matlab MPC" baseline) and decentralized PI on the Peltier platform.

The scenario (dissertation sec. 5.6): the platform's models eq. 5.13 (cooling, u > 0) and 5.14
(heating, u < 0), ``Ts = 0.2`` s, references ``[26, 29]`` degC from an ambient of 24 degC (so the
plate is heated: u < 0), ``u`` in ``[-255, 255]`` PWM counts. Controllers:

- FO MPC (``Np = 40``, ``Nu = 10``, ``W_y = diag(1, 0.5)``) on the switched model of 5.13/5.14;
- integer-order MPC (``Np = 30``, ``Nu = 20``) on FOPDT models with ``alpha = 1`` fitted to the
  step responses of eq. 5.14 (:func:`fit_integer_models`), one linear model as MATLAB's MPC has;
- decentralized PI (figure 5.8's baseline): SIMC on each diagonal heating element
  (:func:`decentralized_pi`).

All three follow one protocol, ``step(y, r) -> u`` on deviations from the temperatures at rest
(``reset()`` to start again; ``status`` with ``solve_time`` where the controller reports one), so
they run through one loop (:func:`run_study_loop`) against either platform:

- :class:`SimulatedPlatform`: the emulator's switched plant (``true_model()`` of the in-process
  emulator: 5.13, 5.14 and a hot-side element the models do not have, a real model mismatch),
  stepped by :class:`fracpp.FractionalStepper`, zone temperatures as the outputs;
- :class:`BoardPlatform`: the board or the emulator through the serial protocol (one
  ``SET_AND_READ`` per tick, every sample logged by the :class:`~fracpp.lab.Historian`, the data
  kept when a fault ends the run), sensors 0 and 3 (on the two Peltiers) as the outputs.

The output computed from the reading of tick ``k`` is applied from tick ``k + 1`` (one round trip
per tick, as :func:`fracpp.lab.run_controller`): the prediction models carry that sample of delay.

:func:`run_mpc_study` runs the comparison and writes the table (CSV and Markdown) and the figures
(outputs and inputs, as figures 5.37-5.40) to a folder.

>>> import fracpp.lab as lab
>>> study = lab.run_mpc_study("out/mpc", mode="simulation", duration=120)      # doctest: +SKIP
>>> print(study.table_markdown())                                          # doctest: +SKIP
"""
from __future__ import annotations

import csv
import math
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from ..control import FoPidBlock, Mpc, mpc_model, simc, switched_mpc_model
from ..identify import fit_fopdt, model_step_response
from ..lti import Fotf
from ..mimo import tf_matrix
from ..stepper import FractionalStepper, PseudoStateSpace
from ._peltier import PeltierEmulator
from .board import connect
from .control import loop_model
from .experiments import _readings_ok
from .historian import _slug

__all__ = ["TS", "AMBIENT_C", "REFERENCE_C", "U_LIMIT", "COOLING", "HEATING", "peltier_models",
           "step_metrics", "StepMetrics", "IntegerFit", "fit_integer_models", "DecentralizedPi",
           "decentralized_pi", "CondensedQp", "OsqpMpc", "SimulatedPlatform", "BoardPlatform",
           "StudyRun", "run_study_loop", "MpcStudy", "run_mpc_study", "study_controllers"]

#: Sampling time of section 5.6 (s).
TS = 0.2
#: Ambient temperature of the experiment (degC).
AMBIENT_C = 24.0
#: References of the left and right Peltier (degC).
REFERENCE_C = (26.0, 29.0)
#: Input limit (PWM counts).
U_LIMIT = 255.0
#: Sensors on the two Peltiers (the outputs y1, y2 on the board).
SENSORS = (0, 3)

#: Eq. 5.13 (cooling, u > 0): ``(K, T, alpha)`` of ``K / (T s^alpha + 1)``, [output][input].
COOLING = (((-0.018, 6.73, 0.9), (-0.008, 6.91, 0.9)),
           ((-0.008, 6.86, 0.9), (-0.019, 6.68, 0.9)))
#: Eq. 5.14 (heating, u < 0).
HEATING = (((-0.158, 15.7, 0.8), (-0.035, 15.9, 0.8)),
           ((-0.037, 15.8, 0.8), (-0.16, 16.0, 0.8)))


def _element_tf(K, T, alpha, delay=0.0):
    return Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=delay)


def peltier_models(delay=0.0):
    """Eqs. 5.13 and 5.14 as :class:`~fracpp.TfMatrix` (cooling, heating), each element with
    ``delay`` seconds of delay (the loop's sample of computation: ``delay=TS``)."""
    return tuple(tf_matrix([[_element_tf(*e, delay=delay) for e in row] for row in block])
                 for block in (COOLING, HEATING))


# --- metrics ---------------------------------------------------------------------------------

@dataclass
class StepMetrics:
    """Step-response figures of one output (:func:`step_metrics`).

    Attributes
    ----------
    iae : float
        ``integral |r - y| dt`` (trapezoidal rule on the samples), degC s.
    overshoot : float
        Largest excursion beyond the reference in the direction of the step, in % of the step.
    settling_time : float
        First sample after which ``|y - r|`` stays within ``band`` of the step; NaN if the last
        sample is outside.
    effort : float
        ``sum |u| dt`` of the input paired with the output (held input), counts s.
    peak_input : float
        ``max |u|``, counts.
    """

    iae: float
    overshoot: float
    settling_time: float
    effort: float
    peak_input: float


def step_metrics(t, y, reference, y0, u=None, band=0.02):
    """IAE, overshoot, settling time and control effort of a set-point step response.

    IAE, overshoot and settling time are those of the control area's step metrics
    (python-control's ``step_info`` conventions, ``fracpp.control.FeedbackLoop``'s step
    response) applied to the step of ``y - y0`` towards ``reference - y0``; the effort is
    added here.

    Parameters
    ----------
    t : array_like (N,)
        Increasing times from the step (s).
    y : array_like (N,)
        Output.
    reference, y0 : float
        The reference and the value before the step.
    u : array_like (N,), optional
        Input held from each sample to the next (effort and peak); NaN figures without it.
    band : float
        Settling band as a fraction of the step (0.02: 2 %).

    Returns
    -------
    StepMetrics
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.size < 2 or y.shape != t.shape:
        raise ValueError(f"t and y must be 1-D of one length >= 2, got {t.shape} and {y.shape}")
    step = float(reference) - float(y0)
    if step == 0 or not math.isfinite(step):
        raise ValueError(f"reference - y0 must be finite and non-zero, got {step}")
    if not 0 < band < 1:
        raise ValueError(f"band must be in (0, 1), got {band}")
    if u is not None:
        u = np.asarray(u, dtype=float)
        if u.shape != t.shape:
            raise ValueError(f"u must have the shape of t {t.shape}, got {u.shape}")
    m = _core.step_metrics(t, y - float(y0), np.zeros(0) if u is None else u, step, band)
    if u is None:
        effort = peak = math.nan
    else:
        effort = float(np.sum(np.abs(u[:-1]) * np.diff(t)))
        peak = float(m.peak_control)
    return StepMetrics(float(m.iae), float(m.overshoot), float(m.settling_time), effort, peak)


# --- the integer-order baseline's models -----------------------------------------------------

@dataclass
class IntegerFit:
    """FOPDT models with ``alpha = 1`` fitted to the step responses of FO elements
    (:func:`fit_integer_models`).

    Attributes
    ----------
    model : TfMatrix
        ``K exp(-L s) / (T s + 1)`` per element (no loop delay added).
    params : list of list of dict
        ``K``, ``T``, ``L`` per element, [output][input].
    rms_error : ndarray (2, 2)
        RMS of the fit's residual on the fitted grid, relative to ``|K|`` of the FO element.
    horizon, dt : float
        The fitted grid ``0, dt, ..., horizon``.
    source : tuple
        The FO elements ``(K, T, alpha)`` that were fitted.
    """

    model: object
    params: list
    rms_error: np.ndarray
    horizon: float
    dt: float
    source: tuple


def fit_integer_models(elements=HEATING, horizon=150.0, dt=TS):
    """Fit ``K exp(-L s) / (T s + 1)`` to the unit-step response of each element
    ``K / (T s^alpha + 1)`` of a 2 x 2 model (eq. 5.14 by default).

    The step response of the FO element is its Mittag-Leffler closed form
    ``K (1 - E_alpha(-t^alpha / T))`` on ``0, dt, ..., horizon``
    (:func:`fracpp.identify.model_step_response`); the fit is
    :func:`fracpp.identify.fit_fopdt`'s ISE fit with the order held at 1 (scan grid ``[1]``,
    no joint polish of the order), i.e. a least-squares fit of ``K, T, L``. The FO response's
    fast start and slow tail cannot both be matched by a first-order lag: that is the integer
    baseline's model error.

    Returns
    -------
    IntegerFit
    """
    horizon = float(horizon)
    dt = float(dt)
    if not (dt > 0 and horizon > 10 * dt):
        raise ValueError(f"dt must be > 0 and horizon > 10 dt, got dt {dt} and horizon {horizon}")
    t = dt * np.arange(int(round(horizon / dt)) + 1)
    params, rms, rows = [], np.zeros((2, 2)), []
    for i in range(2):
        prow, mrow = [], []
        for j in range(2):
            K, T, alpha = elements[i][j]
            y = model_step_response("fopdt", {"K": K, "T": T, "alpha": alpha, "L": 0.0}, t)
            fit = fit_fopdt(t, y, alpha_grid=[1.0], polish=False)
            if not fit.success:
                raise RuntimeError(f"the FOPDT fit of element [{i}][{j}] failed: {fit.message}")
            p = {k: float(fit.params[k]) for k in ("K", "T", "L")}
            prow.append(p)
            rms[i, j] = float(np.sqrt(np.mean((np.asarray(fit.fitted) - y) ** 2)) / abs(K))
            mrow.append(_element_tf(p["K"], p["T"], 1.0, p["L"]))
        params.append(prow)
        rows.append(mrow)
    return IntegerFit(tf_matrix(rows), params, rms, horizon, dt, tuple(map(tuple, elements)))


# --- controllers -----------------------------------------------------------------------------

class DecentralizedPi:
    """Two real-time PI blocks, ``u_i`` from ``y_i`` (figure 5.8's baseline), with the
    ``step(y, r) -> u`` protocol of the study.

    Parameters
    ----------
    controllers : sequence of two FoPid
    dt : float
    u_min, u_max : float
        Output limits of each block (back-calculation anti-windup).
    """

    def __init__(self, controllers, dt=TS, u_min=-U_LIMIT, u_max=U_LIMIT):
        self.controllers = list(controllers)
        if len(self.controllers) != 2:
            raise ValueError(f"controllers must be two FoPid, got {len(self.controllers)}")
        self.dt = float(dt)
        self._blocks = [FoPidBlock(c, self.dt, u_min=u_min, u_max=u_max,
                                   antiwindup="back_calculation") for c in self.controllers]
        self.status = None

    def step(self, y, r):
        """One sample: measured outputs and references (2,) in, inputs (2,) out."""
        y = np.asarray(y, dtype=float).reshape(2)
        r = np.asarray(r, dtype=float).reshape(2)
        return np.array([b.update(r[i], y[i]) for i, b in enumerate(self._blocks)])

    def reset(self):
        for b in self._blocks:
            b.reset()


def decentralized_pi(dt=TS, tau_c=3.0, elements=HEATING):
    """SIMC PI (Skogestad 2003) on each diagonal element of eq. 5.14 (the heating branch the
    experiment runs on) with the loop's delay of 1.5 samples (:func:`fracpp.lab.loop_model`),
    applied to its integer FOPDT (:func:`fracpp.control.integer_fopdt`).

    Parameters
    ----------
    dt : float
        Sampling time (s).
    tau_c : float
        SIMC closed-loop time constant (s).

    Returns
    -------
    DecentralizedPi
    """
    tunings = [simc(loop_model(_element_tf(*elements[i][i]), dt), tau_c=tau_c) for i in range(2)]
    pi = DecentralizedPi([r.controller for r in tunings], dt)
    pi.tunings = tunings
    pi.description = ("SIMC PI on the diagonal heating elements (eq. 5.14) with 1.5 samples of loop "
                      f"delay, tau_c {tau_c:g} s: " + "; ".join(
                          f"u{i + 1}: Kp {t.controller.Kp:.4g}, Ki {t.controller.Ki:.4g}"
                          for i, t in enumerate(tunings)))
    return pi


@dataclass
class QpStatus:
    """Status of one :class:`OsqpMpc` step (the fields of ``fracpp.control.Mpc``'s status)."""

    success: bool
    status: str
    iterations: int
    cost: float
    constraint_violation: float
    solve_time: float
    message: str


class CondensedQp:
    """The condensed MPC problem of a linear discrete model, in numpy (the conventions of
    ``fracpp.control.Mpc``, control/mpc.hpp).

    Model ``x(k+1) = A x(k) + B u(k)``, ``y(k) = C x(k) + D u(k)``; moves ``U = [u_0; ...;
    u_{Nu-1}]``, held after ``Nu`` (``u_j = u_{Nu-1}`` for ``j >= Nu``). Cost (eq. 4.36 with input
    and move weights)::

        J = sum_{j=1}^{Np} (y_j + d - r)' Wy (y_j + d - r) + sum_{j=0}^{Np-1} u_j' Wu u_j
            + sum_{j=0}^{Nu-1} (u_j - u_{j-1})' Wdu (u_j - u_{j-1}),

    ``u_{-1}`` the input applied last and ``d`` the output disturbance estimate. ``J = U' P U +
    2 q' U + c`` with the Hessian ``P`` fixed and ``q`` affine in ``(x, d, r, u_{-1})``.
    """

    def __init__(self, model, Np, Nu, wy, wu, wdu):
        A, B, C = (np.asarray(getattr(model, k), dtype=float) for k in ("A", "B", "C"))
        D = np.asarray(getattr(model, "D", np.zeros((C.shape[0], B.shape[1]))), dtype=float)
        if getattr(model, "input_map", "linear") != "linear":
            raise ValueError("CondensedQp needs a model with input_map 'linear'")
        Np, Nu = int(Np), int(Nu)
        if not 1 <= Nu <= Np:
            raise ValueError(f"Nu must be in 1..Np, got Nu {Nu}, Np {Np}")
        n, m, p = A.shape[0], B.shape[1], C.shape[0]
        self.A, self.B, self.C, self.D, self.Np, self.Nu = A, B, C, D, Np, Nu
        self.n, self.m, self.p = n, m, p
        self.Wy = np.diag(np.broadcast_to(np.asarray(wy, dtype=float), (p,)))
        self.Wu = np.diag(np.broadcast_to(np.asarray(wu, dtype=float), (m,)))
        self.Wdu = np.diag(np.broadcast_to(np.asarray(wdu, dtype=float), (m,)))
        # y_j = C A^j x + sum_{i<j} C A^{j-1-i} B u_i + D u_j, u_i = U block min(i, Nu-1)
        Phi = np.zeros((Np * p, n))
        Gam = np.zeros((Np * p, Nu * m))
        Mk, Ak = [], np.eye(n)
        for k in range(Np):
            Mk.append(C @ Ak @ B)
            Ak = A @ Ak
        Ak = np.eye(n)
        for j in range(1, Np + 1):
            Ak = A @ Ak
            rows = slice((j - 1) * p, j * p)
            Phi[rows] = C @ Ak
            for i in range(j):
                b = min(i, Nu - 1)
                Gam[rows, b * m:(b + 1) * m] += Mk[j - 1 - i]
            b = min(j, Nu - 1)
            Gam[rows, b * m:(b + 1) * m] += D
        self.Phi, self.Gamma = Phi, Gam
        Wy_all = np.kron(np.eye(Np), self.Wy)
        S = np.eye(Nu * m) - np.kron(np.eye(Nu, k=-1), np.eye(m))   # moves: S U - E u_prev
        E = np.zeros((Nu * m, m))
        E[:m] = np.eye(m)
        self.S, self.E = S, E
        Wdu_all = np.kron(np.eye(Nu), self.Wdu)
        mult = np.ones(Nu)
        mult[-1] = Np - Nu + 1                                       # u_{Nu-1} held to Np-1
        Wu_all = np.kron(np.diag(mult), self.Wu)
        self.Wy_all, self.Wdu_all, self.Wu_all = Wy_all, Wdu_all, Wu_all
        self.P = Gam.T @ Wy_all @ Gam + Wu_all + S.T @ Wdu_all @ S
        self.P = 0.5 * (self.P + self.P.T)

    def offset(self, x, d, r):
        """Predicted tracking errors at ``U = 0``: ``Phi x + d - r`` stacked over the horizon."""
        r = np.broadcast_to(np.asarray(r, dtype=float), (self.Np, self.p)).reshape(-1)
        return self.Phi @ x + np.tile(d, self.Np) - r

    def linear_term(self, x, d, r, u_prev):
        """``q`` of ``J = U' P U + 2 q' U + c``."""
        return (self.Gamma.T @ self.Wy_all @ self.offset(x, d, r)
                - self.S.T @ self.Wdu_all @ (self.E @ u_prev))

    def cost(self, U, x, d, r, u_prev):
        """``J`` of the moves ``U`` (Nu m,), evaluated term by term."""
        e = self.offset(x, d, r) + self.Gamma @ U
        du = self.S @ U - self.E @ u_prev
        return float(e @ self.Wy_all @ e + U @ self.Wu_all @ U + du @ self.Wdu_all @ du)


class OsqpMpc:
    """The condensed QP of :class:`CondensedQp` solved by OSQP at every step, with a constant
    output disturbance estimate (offset-free): the benchmark's OSQP peer of
    ``fracpp.control.Mpc`` (and a controller of the study's protocol for linear models).

    The model state is propagated open loop with the applied inputs; ``d = y - C x - D u_prev``
    (the input held until the measurement), as ``fracpp.control.Mpc`` does.

    Parameters
    ----------
    model : object with numpy ``A, B, C, D``, ``Ts``, ``input_map = "linear"``
    Np, Nu : int
    wy, wu, wdu : float or array_like
        Diagonal weights.
    u_min, u_max, du_min, du_max : float or array_like
        Input and move bounds per channel.
    eps : float
        OSQP's absolute and relative tolerance.
    polishing : bool
    warm_start : bool
        Warm start OSQP from its previous solution.
    """

    def __init__(self, model, Np, Nu, wy=1.0, wu=0.0, wdu=0.0, u_min=-np.inf, u_max=np.inf,
                 du_min=-np.inf, du_max=np.inf, eps=1e-6, polishing=False, warm_start=True):
        import osqp
        from scipy import sparse

        self.qp = qp = CondensedQp(model, Np, Nu, wy, wu, wdu)
        m, Nu = qp.m, qp.Nu
        self.Ts = float(getattr(model, "Ts", TS))
        self.u_min = np.broadcast_to(np.asarray(u_min, dtype=float), (m,)).copy()
        self.u_max = np.broadcast_to(np.asarray(u_max, dtype=float), (m,)).copy()
        self.du_min = np.broadcast_to(np.asarray(du_min, dtype=float), (m,)).copy()
        self.du_max = np.broadcast_to(np.asarray(du_max, dtype=float), (m,)).copy()
        self._rate = bool(np.any(np.isfinite(self.du_min)) or np.any(np.isfinite(self.du_max)))
        rows = [np.eye(Nu * m)] + ([qp.S] if self._rate else [])
        self._Acon = sparse.csc_matrix(np.vstack(rows))
        self._solver = osqp.OSQP()
        big = 1e20
        lo, hi = self._bounds(np.zeros(m))
        self._solver.setup(P=sparse.csc_matrix(np.triu(2 * qp.P)), q=np.zeros(Nu * m),
                           A=self._Acon, l=np.maximum(lo, -big), u=np.minimum(hi, big),
                           eps_abs=eps, eps_rel=eps, polishing=polishing, warm_starting=warm_start,
                           verbose=False, max_iter=20000)
        self.reset()

    def _bounds(self, u_prev):
        Nu = self.qp.Nu
        lo = [np.tile(self.u_min, Nu)]
        hi = [np.tile(self.u_max, Nu)]
        if self._rate:
            lo.append(np.tile(self.du_min, Nu) + self.qp.E @ u_prev)
            hi.append(np.tile(self.du_max, Nu) + self.qp.E @ u_prev)
        return np.concatenate(lo), np.concatenate(hi)

    def reset(self):
        """Back to rest: model state 0, previous input 0, no disturbance estimate."""
        self.x = np.zeros(self.qp.n)
        self.u_prev = np.zeros(self.qp.m)
        self.d = np.zeros(self.qp.p)
        self.plan = np.zeros(self.qp.Nu * self.qp.m)
        self.status = None

    def step(self, y, r):
        """Measured outputs (p,) and references (p,) (or (Np, p): a preview) in, input (m,) out."""
        qp = self.qp
        y = np.asarray(y, dtype=float).reshape(qp.p)
        self.d = y - qp.C @ self.x - qp.D @ self.u_prev
        q = qp.linear_term(self.x, self.d, r, self.u_prev)
        lo, hi = self._bounds(self.u_prev)
        self._solver.update(q=2 * q, l=np.maximum(lo, -1e20), u=np.minimum(hi, 1e20))
        t0 = time.perf_counter()
        res = self._solver.solve(raise_error=False)
        elapsed = time.perf_counter() - t0
        ok = res.info.status_val in (1, 2) and np.all(np.isfinite(res.x))
        U = res.x if ok else np.clip(np.roll(self.plan, -qp.m), np.tile(self.u_min, qp.Nu),
                                     np.tile(self.u_max, qp.Nu))
        self.plan = U
        u = np.clip(U[:qp.m], self.u_min, self.u_max)
        AU = self._Acon @ U
        viol = float(max(0.0, np.max(lo - AU), np.max(AU - hi)))
        self.status = QpStatus(bool(ok), str(res.info.status), int(res.info.iter),
                               qp.cost(U, self.x, self.d, r, self.u_prev), viol, elapsed,
                               str(res.info.status))
        self.x = qp.A @ self.x + qp.B @ u
        self.u_prev = u
        return u


# --- platforms -------------------------------------------------------------------------------

class SimulatedPlatform:
    """The emulator's switched plant, simulated: ``true_model()`` of an in-process emulator
    (eq. 5.13 on ``max(u, 0)``, 5.14 on ``min(u, 0)``, the hot side on ``max(u, 0)^2 / 255``)
    as a 12-state pseudo state space stepped by :class:`fracpp.FractionalStepper` at the plant's
    step; the outputs are the two zone temperatures (no sensor filter, latency or noise).

    ``exchange(u)`` has ``SET_AND_READ``'s meaning: it advances the plant one period with the
    input set before, sets ``u`` and returns the outputs now.
    """

    name = "simulation"

    def __init__(self, ambient_c=AMBIENT_C, period=TS, true_model=None):
        if true_model is None:
            emu = PeltierEmulator(speed=1.0, ambient_c=float(ambient_c), noise=False)
            true_model = emu.true_model()
        self.true_model = true_model
        self.ambient_c = float(ambient_c)
        self.period = float(period)
        dt = float(true_model["dt"])
        self.substeps = int(round(self.period / dt))
        if self.substeps < 1 or abs(self.substeps * dt - self.period) > 1e-9 * self.period:
            raise ValueError(f"period must be a multiple of the plant's step {dt}, got {period}")
        A = np.zeros((12, 12))
        B = np.zeros((12, 6))
        C = np.zeros((2, 12))
        alpha = np.zeros(12)
        for blk, key in enumerate(("cooling", "heating", "hot_side")):
            for i in range(2):
                for j in range(2):
                    s = 4 * blk + 2 * i + j
                    e = true_model[key][i][j]
                    A[s, s] = -1.0 / e["time_constant"]
                    B[s, 2 * blk + j] = e["gain"] / e["time_constant"]
                    C[i, s] = 1.0
                    alpha[s] = e["alpha"]
        self.model = PseudoStateSpace(A, B, C, alpha=alpha)
        self._stepper = FractionalStepper(self.model, dt, tol=1e-8, window=16)
        self.reset()

    @staticmethod
    def drive(u):
        """The plant's inputs for outputs ``u`` (counts): cooling, heating, hot-side drives."""
        u = np.clip(np.asarray(u, dtype=float), -U_LIMIT, U_LIMIT)
        cool = np.maximum(u, 0.0)
        return np.concatenate([cool, np.minimum(u, 0.0), cool * cool / U_LIMIT])

    def reset(self):
        self._stepper.reset()
        self._v = np.zeros(6)
        self._y = self._stepper.step(self._v)
        self._started = False
        self.time = 0.0

    def exchange(self, u):
        """Advance one period (if not the first call), set ``u``, return ``(y (2,), u applied)``."""
        if self._started:
            block = np.repeat(self._v.reshape(-1, 1), self.substeps, axis=1)
            self._y = self._stepper.run(block)[:, -1]
            self.time += self.period
        self._started = True
        u = np.clip(np.round(np.asarray(u, dtype=float)), -U_LIMIT, U_LIMIT)
        self._v = self.drive(u)
        return self.ambient_c + self._y, u

    def ticks(self, n):
        return range(n)

    def close(self):
        pass


class BoardPlatform:
    """The board or its emulator through the serial protocol: ``exchange(u)`` is one
    ``SET_AND_READ``; the outputs are the object temperatures of sensors 0 and 3 (a reading
    flagged not ok is replaced by the previous good one). Every sample goes to ``historian``.
    ``name`` labels the runs ("emulator", or "board" for the hardware).
    """

    def __init__(self, board, period=TS, historian=None, sensors=SENSORS, name="emulator"):
        self.name = str(name)
        self.board = board
        self.period = float(period)
        self.historian = historian
        self.sensors = tuple(sensors)
        self.lease = board.lease_for(self.period)
        self.samples = []
        self.bad_readings = 0
        self._y = np.full(2, np.nan)
        self.tag = ""
        board.arm()

    def exchange(self, u):
        s = self.board.set_and_read(float(u[0]), float(u[1]), self.lease)
        self.samples.append(s)
        if self.historian is not None:
            self.historian.record(s, u_cmd=self.board._u(*u), tag=self.tag)
        ok = _readings_ok([s])[0]
        y = np.asarray(s.object_c, dtype=float)
        for i, k in enumerate(self.sensors):
            if ok[k]:
                self._y[i] = y[k]
            else:
                self.bad_readings += 1
        return self._y.copy(), np.asarray(s.applied, dtype=float)

    def ticks(self, n):
        self.loop = self.board.loop(self.period, overrun="skip", ticks=n)
        return self.loop

    def loop_text(self):
        """Timing of the host loop and the readings replaced (for the run's message)."""
        st = self.loop.stats()
        return f"; {st.missed} missed ticks, {self.bad_readings} bad readings"

    def close(self):
        self.board.safe()


# --- the loop --------------------------------------------------------------------------------

@dataclass
class StudyRun:
    """One closed-loop run of the study (:func:`run_study_loop`).

    Attributes
    ----------
    name : str
        The controller's name.
    platform : str
        "simulation" or "emulator".
    success : bool
    message : str
    time : ndarray (N,)
        Seconds from the controller's first tick (baseline ticks at negative times).
    reference, outputs : ndarray (N, 2)
        References and outputs (degC).
    inputs : ndarray (N, 2)
        Inputs applied at each tick (counts).
    solve_time : ndarray (N,)
        The controller's reported solve time per tick (s; NaN where none).
    baseline_c : ndarray (2,)
        Outputs at rest (mean over the baseline).
    metrics : list of StepMetrics
        Per output, from the controller's first tick.
    error : Exception or None
        What ended the run early (the data so far is kept).
    """

    name: str
    platform: str
    success: bool
    message: str
    time: np.ndarray
    reference: np.ndarray
    outputs: np.ndarray
    inputs: np.ndarray
    solve_time: np.ndarray
    baseline_c: np.ndarray
    metrics: list = field(default_factory=list)
    error: Exception | None = None
    status_counts: dict = field(default_factory=dict)

    def solve_stats(self):
        """Median, 95th percentile and max of the reported solve times (s); NaN if none."""
        st = self.solve_time[np.isfinite(self.solve_time)]
        if st.size == 0:
            return math.nan, math.nan, math.nan
        return float(np.median(st)), float(np.percentile(st, 95)), float(np.max(st))


def _moving_average(y, width):
    """Centred moving average over ``width`` samples (fewer at the ends) of the finite samples:
    a missing reading (NaN, e.g. before a sensor's first good one) is left out of its windows
    instead of poisoning the running sum; NaN where a window holds no finite sample."""
    if width <= 1:
        return y
    good = np.isfinite(y)
    c = np.concatenate([[0.0], np.cumsum(np.where(good, y, 0.0))])
    n = np.concatenate([[0], np.cumsum(good)])
    k = np.arange(y.size)
    lo = np.maximum(k - width // 2, 0)
    hi = np.minimum(k - width // 2 + width, y.size)
    count = n[hi] - n[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(count > 0, (c[hi] - c[lo]) / np.maximum(count, 1), np.nan)


def run_study_loop(platform, controller, name, reference=REFERENCE_C, duration=150.0,
                   baseline=2.0, period=TS, smooth=0.0, load=None):
    """Run ``controller`` (``step(y, r) -> u``, on deviations from rest) on ``platform``.

    ``baseline`` seconds at rest give the outputs at rest ``y0``; then at every tick the
    platform's ``exchange`` applies the input computed at the previous tick and returns the
    outputs, and ``controller.step(y - y0, r - y0)`` computes the next input. A fault or a broken
    link ends the run with the data so far; the platform is made safe at the end.

    ``smooth`` (s): the metrics are taken on a centred moving average of the outputs over that
    long (sensor noise of 0.03 degC is near the 2 % band of the 2 degC step), the records keep
    the raw readings.

    ``reference`` is two temperatures, or a schedule ``reference(t) -> (2,)`` of the seconds
    since the controller's first tick (then no metrics here: a schedule has several steps).
    ``load(t) -> (2,)``, optional: a load disturbance, PWM counts added at the plant's input to
    what the controller asked for (the controller does not see it; the records show the sum).

    Returns
    -------
    StudyRun
    """
    period = float(period)
    n0 = max(1, int(round(baseline / period)))
    n1 = int(round(duration / period))
    if n1 < 2:
        raise ValueError(f"duration must be at least 2 periods, got {duration}")
    schedule = reference if callable(reference) else None
    ref = np.asarray(reference(0.0) if schedule else reference, dtype=float).reshape(2)
    controller.reset()
    ks, ys, us, rs, st, statuses = [], [], [], [], [], {}
    u = np.zeros(2)
    y0 = None
    error = None
    try:
        for k in platform.ticks(n0 + n1):
            platform.tag = "baseline" if k < n0 else name
            d = np.zeros(2) if load is None or k <= n0 else np.asarray(load((k - n0) * period))
            y, applied = platform.exchange(np.clip(u + d, -U_LIMIT, U_LIMIT))
            ks.append(k)
            ys.append(y)
            us.append(applied)
            if k < n0:
                rs.append(np.full(2, np.nan))
                st.append(math.nan)
                continue
            if y0 is None:
                base = np.array(ys[:-1])
                y0 = np.nanmean(base, axis=0) if base.size else y
            if schedule is not None:
                ref = np.asarray(schedule((k - n0) * period), dtype=float).reshape(2)
            rs.append(ref)
            u = np.asarray(controller.step(y - y0, ref - y0), dtype=float)
            s = getattr(controller, "status", None)
            st.append(float(getattr(s, "solve_time", math.nan)) if s is not None else math.nan)
            if s is not None:
                code = getattr(s, "status", "")
                key = str(getattr(code, "name", code))
                statuses[key] = statuses.get(key, 0) + 1
    except Exception as exc:  # noqa: BLE001 - a fault mid-run: the data so far is the result
        error = exc
    finally:
        platform.close()
    ks = np.asarray(ks)
    t = (ks - n0) * period
    ys = np.asarray(ys, dtype=float).reshape(-1, 2)
    us = np.asarray(us, dtype=float).reshape(-1, 2)
    rs = np.asarray(rs, dtype=float).reshape(-1, 2)
    y0 = np.full(2, np.nan) if y0 is None else y0
    run = StudyRun(name, platform.name, error is None, "", t, rs, ys, us, np.asarray(st), y0,
                   error=error, status_counts=statuses)
    on = t >= 0
    if error is None and schedule is None and np.count_nonzero(on) >= 2:
        # the input applied over [t_k, t_{k+1}) is the one of tick k + 1's record
        u_held = np.vstack([us[on][1:], us[on][-1:]])
        width = int(round(smooth / period))
        run.metrics = [step_metrics(t[on], _moving_average(ys[on, i], width), ref[i], y0[i],
                                    u_held[:, i]) for i in range(2)]
    loop_text = getattr(platform, "loop_text", None)
    run.message = (f"{name} on the {platform.name}: {int(np.count_nonzero(on))} ticks at {period:g} s"
                   + ("" if loop_text is None else loop_text())
                   + ("" if error is None else f"; stopped by {type(error).__name__}: {error}"))
    return run


# --- the study -------------------------------------------------------------------------------

def study_controllers(Ts=TS, wy=(1.0, 0.5), wdu=1e-3, fo_horizons=(40, 10), int_horizons=(30, 20),
                      extended=False, **mpc_options):
    """The three controllers of section 5.6 (dict name -> controller).

    - "FO MPC": ``fracpp.control.Mpc`` (``Np, Nu = fo_horizons``) on
      ``switched_mpc_model(5.13, 5.14)`` (the exact kernel predictor), each element with the loop's
      sample of delay;
    - "integer MPC": ``Mpc`` (``int_horizons``) on the alpha = 1 FOPDT fits of eq. 5.14
      (:func:`fit_integer_models`; ``method="integer"``, exact ZOH) with that delay added: one
      linear model, as MATLAB's MPC of the dissertation;
    - "decentralized PI": :func:`decentralized_pi`;
    - with ``extended``, "FO MPC (Oustaloup)": the FO MPC on the dissertation's route, each
      ``s^alpha`` by Oustaloup (eq. 4.38) instead of the exact predictor.

    The MPCs: ``W_y = diag(wy)``, move weight ``wdu`` (the dissertation gives only ``W_y``; a
    small move weight keeps the problem strictly convex while tracking dominates), ``|u| <= 255``,
    offset-free by the constant output disturbance estimate; ``mpc_options`` go to ``Mpc``.
    """
    bounds = dict(u_min=-U_LIMIT, u_max=U_LIMIT)
    fit = fit_integer_models(HEATING, dt=Ts)
    cooling, heating = peltier_models(delay=Ts)
    fo_model = switched_mpc_model(cooling, heating, Ts, method="kernel")
    integer = tf_matrix([[_element_tf(p["K"], p["T"], 1.0, p["L"] + Ts) for p in row]
                         for row in fit.params])
    int_model = mpc_model(integer, Ts, method="integer")

    def make(model, Np, Nu):
        return Mpc(model, Np, Nu, wy=wy, wdu=wdu, **bounds, **mpc_options)

    ctrls = {"FO MPC": make(fo_model, *fo_horizons), "integer MPC": make(int_model, *int_horizons),
             "decentralized PI": decentralized_pi(Ts)}
    described = [("FO MPC", fo_model, fo_horizons), ("integer MPC", int_model, int_horizons)]
    if extended:
        oust_model = switched_mpc_model(cooling, heating, Ts, method="oustaloup")
        ctrls["FO MPC (Oustaloup)"] = make(oust_model, *fo_horizons)
        described.append(("FO MPC (Oustaloup)", oust_model, fo_horizons))
    for name, model, (Np, Nu) in described:
        ctrls[name].description = (f"fracpp.control.Mpc, Np {Np}, Nu {Nu}, W_y diag{tuple(wy)}, W_du {wdu:g}, "
                                   f"|u| <= {U_LIMIT:g}; model: {model.description} "
                                   f"({model.A.shape[0]} states)")
    ctrls["integer MPC"].fit = fit
    return ctrls


def _setup_markdown(controllers):
    """What each controller is, and the integer FOPDT fits (the baseline's models)."""
    lines = ["# Section 5.6 study: controllers", ""]
    for name, c in controllers.items():
        lines.append(f"- **{name}**: {getattr(c, 'description', type(c).__name__)}")
    for name, c in controllers.items():
        fit = getattr(c, "fit", None)
        if fit is None:
            continue
        lines += ["", f"## {name}: FOPDT models with alpha = 1", "",
                  f"Least-squares (ISE) fits of K exp(-L s)/(T s + 1) to the unit-step responses of "
                  f"the FO elements (Mittag-Leffler closed form) on 0..{fit.horizon:g} s at "
                  f"{fit.dt:g} s (fracpp.identify.fit_fopdt, order held at 1).", "",
                  "| element | FO K | FO T | FO alpha | K | T (s) | L (s) | rms error / abs(K) |",
                  "|---|---|---|---|---|---|---|---|"]
        for i in range(2):
            for j in range(2):
                K, T, a = fit.source[i][j]
                p = fit.params[i][j]
                lines.append(f"| y{i + 1} <- u{j + 1} | {K:g} | {T:g} | {a:g} | {p['K']:.4g} | "
                             f"{p['T']:.4g} | {p['L']:.3g} | {fit.rms_error[i, j]:.3g} |")
    return "\n".join(lines) + "\n"


@dataclass
class MpcStudy:
    """The comparison's runs and the files written (:func:`run_mpc_study`)."""

    runs: list
    mode: str
    files: list
    folder: object

    def table_rows(self):
        """One row per controller and output: IAE, overshoot, settling time, effort, peak input,
        solve time median/p95/max (ms)."""
        rows = []
        for run in self.runs:
            med, p95, mx = run.solve_stats()
            for i, m in enumerate(run.metrics or [None, None]):
                vals = ([math.nan] * 5 if m is None else
                        [m.iae, m.overshoot, m.settling_time, m.effort, m.peak_input])
                rows.append([run.name, f"y{i + 1}", *vals, med * 1e3, p95 * 1e3, mx * 1e3])
        return rows

    HEADER = ["controller", "output", "IAE (degC s)", "overshoot (%)", "settling 2% (s)",
              "effort (counts s)", "peak |u| (counts)", "solve median (ms)", "solve p95 (ms)",
              "solve max (ms)"]

    def table_markdown(self):
        lines = ["| " + " | ".join(self.HEADER) + " |", "|" + "---|" * len(self.HEADER)]
        for row in self.table_rows():
            cells = row[:2] + [("-" if not math.isfinite(v) else f"{v:.4g}") for v in row[2:]]
            lines.append("| " + " | ".join(cells) + " |")
        return "\n".join(lines)


def _file_stem(name):
    """A controller's name as a file name stem ("FO MPC (Oustaloup)" -> "fo_mpc_oustaloup")."""
    words = "".join(c if c.isalnum() else " " for c in str(name).lower()).split()
    return _slug("_".join(words))


def _plot_runs(runs, folder, mode):
    from .plotting import _plt, save_figure

    plt = _plt()
    files = []
    for run in runs:
        slug = _file_stem(run.name)
        fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        for i, ax in enumerate(axes):
            ax.plot(run.time, run.outputs[:, i], lw=1.2, label=f"y{i + 1}")
            ax.plot(run.time, run.reference[:, i], "k--", lw=1, label=f"r{i + 1}")
            ax.set(ylabel="degC")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[0].set_title(f"outputs under {run.name} ({mode})")
        axes[1].set_xlabel("time (s)")
        files.append(save_figure(fig, pathlib.Path(folder) / f"{mode}_{slug}_outputs.png"))
        fig, axes = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
        for i, ax in enumerate(axes):
            ax.step(run.time, run.inputs[:, i], where="post", lw=1.2, label=f"u{i + 1}")
            ax.set(ylabel="PWM counts", ylim=(-270, 270))
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=8)
        axes[0].set_title(f"inputs under {run.name} ({mode})")
        axes[1].set_xlabel("time (s)")
        files.append(save_figure(fig, pathlib.Path(folder) / f"{mode}_{slug}_inputs.png"))
    fig, axes = plt.subplots(2, 2, figsize=(11, 6), sharex=True)
    for run in runs:
        for i in range(2):
            axes[0, i].plot(run.time, run.outputs[:, i], lw=1.2, label=run.name)
            axes[1, i].step(run.time, run.inputs[:, i], where="post", lw=1.0, label=run.name)
    for i in range(2):
        if runs:
            axes[0, i].plot(runs[0].time, runs[0].reference[:, i], "k--", lw=1, label="reference")
        axes[0, i].set(title=f"y{i + 1}", ylabel="degC")
        axes[1, i].set(title=f"u{i + 1}", ylabel="PWM counts", xlabel="time (s)")
        for a in axes[:, i]:
            a.grid(True, alpha=0.3)
            a.legend(fontsize=7)
    fig.suptitle(f"section 5.6 comparison ({mode})")
    files.append(save_figure(fig, pathlib.Path(folder) / f"{mode}_comparison.png"))
    return files


def _write_run_csv(run, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time", "r1", "r2", "y1", "y2", "u1", "u2", "solve_time"])
        for k in range(run.time.size):
            w.writerow([f"{run.time[k]:.3f}", *(f"{v:.4f}" for v in run.reference[k]),
                        *(f"{v:.4f}" for v in run.outputs[k]), *(f"{v:.0f}" for v in run.inputs[k]),
                        f"{run.solve_time[k]:.6g}"])
    return pathlib.Path(path)


def run_mpc_study(out, mode="simulation", duration=150.0, baseline=2.0, controllers=None, speed=1.0,
                  lockstep=False, seed=0, noise=True, plots=True, extended=False, timeout=0.1,
                  retries=5, smooth=2.0):
    """Run the section-5.6 comparison and write its table and figures to ``out``.

    Parameters
    ----------
    out : path
        Output folder (created): ``<mode>_table.csv``, ``<mode>_table.md``, one CSV per run,
        ``<mode>_<controller>_outputs.png`` / ``_inputs.png`` (as figures 5.37-5.40) and, in
        emulator mode, the Historian's record of every sample.
    mode : {"simulation", "emulator"}
        The simulated switched plant, or the emulator through the serial protocol on a
        pseudo-terminal (in this process, ambient 24 degC).
    duration, baseline : float
        Seconds of control per controller, and at rest before it.
    controllers : dict name -> controller, optional
        Default :func:`study_controllers` (``extended``: with the Oustaloup FO MPC).
    speed, lockstep, seed, noise :
        Emulator options (:func:`fracpp.lab.connect`): real time is ``speed=1``; ``lockstep``
        runs as fast as the host can (tests).
    smooth : float
        Emulator mode: the metrics are taken on a centred moving average of the readings over
        ``smooth`` seconds (:func:`run_study_loop`); the simulation has no noise and none.
    timeout, retries :
        Serial link: seconds per attempt and attempts after the first (more than the board's
        defaults: on a loaded host the emulator's thread can be late by a few hundred ms).
    plots : bool

    Returns
    -------
    MpcStudy
    """
    if mode not in ("simulation", "emulator"):
        raise ValueError(f"mode must be 'simulation' or 'emulator', got {mode!r}")
    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    controllers = study_controllers(extended=extended) if controllers is None else dict(controllers)
    runs, files = [], []
    for name, ctrl in controllers.items():
        if mode == "simulation":
            platform = SimulatedPlatform()
            runs.append(run_study_loop(platform, ctrl, name, duration=duration, baseline=baseline))
        else:
            with connect("emulator", speed=speed, in_process=True, lockstep=lockstep,
                         ambient_c=AMBIENT_C, seed=seed, noise=noise, timeout=timeout,
                         retries=retries) as board:
                slug = _file_stem(name)
                with board.historian(folder, f"emulator_{slug}", controller=name,
                                     reference=list(REFERENCE_C), period=TS) as h:
                    platform = BoardPlatform(board, historian=h)
                    runs.append(run_study_loop(platform, ctrl, name, duration=duration,
                                               baseline=baseline, smooth=smooth))
                    files.append(h.path)
    for run in runs:
        files.append(_write_run_csv(run, folder / f"{mode}_{_file_stem(run.name)}.csv"))
    study = MpcStudy(runs, mode, files, folder)
    with open(folder / f"{mode}_table.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(MpcStudy.HEADER)
        for row in study.table_rows():
            w.writerow(row[:2] + [f"{v:.6g}" for v in row[2:]])
    files.append(folder / f"{mode}_table.csv")
    note = ("" if mode == "simulation" or smooth <= 0 else
            f"\nMetrics on a {smooth:g} s centred moving average of the readings (raw in the CSVs).\n")
    (folder / f"{mode}_table.md").write_text(study.table_markdown() + "\n" + note)
    files.append(folder / f"{mode}_table.md")
    (folder / f"{mode}_setup.md").write_text(_setup_markdown(controllers))
    files.append(folder / f"{mode}_setup.md")
    if plots:
        files += _plot_runs(runs, folder, mode)
    return study
