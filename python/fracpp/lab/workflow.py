"""The identification workflow of dissertation section 7.1 on the 2x2 Peltier platform.

Steps (numbers of section 7.1): (1) an ambient/steady-state check; (4)-(5) biased-relay and relay
tests on every input/output pair (the FO-integrator relay included), FOPDT models of all four
elements (section 3.3.3), the static and frequency-dependent RGA with a pairing (4.2.5); then a
decoupler design (4.2, eq. 4.14 with the delays of eq. 4.20) with its properness verdict
(eq. 4.16). Then the identified model is validated on a fresh record (fit percentage per
output), four controllers are designed from it (decoupled FO-PI, SIMC PI, FO MPC, integer MPC)
and run in closed loop on the platform at Ts = 0.2 s. Everything runs through the serial
protocol. Each step returns a result object (:attr:`WorkflowResult.steps`) and the report
(``report.md`` and a self-contained ``report.html``) is built from those alone
(:func:`build_report`, one function per part in :mod:`fracpp.lab.workflow_report`).
"""
from __future__ import annotations

import contextlib
import json
import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from ..identify import fit_fopdt, fopdt_from_relays
from ..identify.mimo import relay_runs
from ._peltier import PeltierError
from .closed_loop import Scenario, run_controllers
from .design import CONTROLLERS, choose_decoupler, design_controllers, model_to_dict
from .experiments import ambient_check
from .report import Report, phase_deg
from .validation import validate_model
from .workflow_report import (_step_horizon, prose, report_ambient, report_design,
                              report_identification, report_link, report_pairing, report_runs,
                              report_validation)

__all__ = ["WorkflowResult", "platform_workflow", "true_elements", "sensed_response",
           "DEFAULT_RELAY", "AmbientStep", "IdentificationStep", "LinkStep", "ambient_step",
           "identification_step", "build_report", "TITLE"]

#: Relay settings on the Peltier platform (PWM counts, device s). The operating point u0 and
#: every relay level stay in the heating branch (u <= 0, eq. 5.14), where the emulated plate is
#: linear: the cooling branch adds the hot-side accumulation (a slow, quadratic element) that
#: drifts any mean value. The hysteresis is set per element from the measured static gain, at
#: least 0.25 degC so that the oscillation clears the limit-cycle analysis's 6-sigma noise floor
#: (sensor noise 0.03 degC).
#: ``swing`` (degC): a weak element (a cross coupling, |K| a fifth of the diagonal's) gets the
#: relay amplitude that makes its output swing |K| amplitude about the diagonal elements' (4.7
#: degC at 30 counts): at 30 counts its cycles were 0.3 degC, its hysteresis clipped at the
#: 0.25 degC floor and its two points at low frequency, where |G| is close to K and eqs.
#: 3.71-3.72 are ill-conditioned (T off by 11-16 % in real-time runs).
DEFAULT_RELAY = dict(u0=-45.0, amplitude=30.0, bias=10.0, alpha=1.2, precondition=300.0,
                     t_max=800.0, hysteresis_fraction=0.15, refine=False, swing=4.0)


#: Refits of the step with the grid points inside host-late gaps refilled from the fit
#: (:func:`_fit_step`).
GAP_REFITS = 3


@dataclass
class PlatformElement:
    """A board element: the relay results plus the operating-point step that gave K."""

    output: int
    input: int
    success: bool
    message: str
    model: object = None
    experiments: list = field(default_factory=list)
    static_gain: float = float("nan")
    shen_gain: float = float("nan")
    hysteresis: float = float("nan")
    step_fit: object = None
    amplitude: float = float("nan")
    operating_point: float = float("nan")


def _fit_step(source, ys, times, t_start, u0, applied=None, expired=None):
    """FOPDT fit (:func:`fracpp.identify.fit_fopdt`) of the step from rest to ``u0``: the output
    deviations ``ys`` at the source's sample times (device clock, resampled onto the nominal
    grid) or, without them, at ``k dt``. Returns the FitResult, per PWM count.

    ``u0`` may also be the commanded input of each sample (a staircase from rest, e.g. a second
    step to a new operating point); the fit is then per count of its first level.

    ``applied``, ``expired``: the input the device reported at each sample and its
    lease_expired flag (``Sample.applied``, ``Sample.lease_expired``). Where the input was not
    the commanded one (a lease that ran out while the host was late, an interlock) the fit
    takes the input the device applied: each sample's value back to the one before, except
    that after an expired lease the command held until the lease (``source.lease_ms``, set
    with the command just after the sample before) ran out."""

    n = len(ys)
    dt = float(source.dt)
    cmd = np.broadcast_to(np.asarray(u0, dtype=float), (n,))
    u0 = float(cmd[0])
    staircase = bool(np.any(cmd != u0))
    if t_start is not None and None not in times:
        t_rel = np.asarray(times, dtype=float) - float(t_start)
    else:
        t_rel = dt * np.arange(1, n + 1)
    t_u = dt * np.arange(n + 1)
    y_u = np.interp(t_u, np.r_[0.0, t_rel], np.r_[0.0, np.asarray(ys, dtype=float)])
    u = None
    # u[i] holds over [t_u[i], t_u[i + 1]): the value of the first sample after its middle
    mid = t_u[:-1] + 0.5 * dt
    k = np.minimum(np.searchsorted(t_rel, mid), n - 1)
    if applied is not None and np.any(np.asarray(applied) != np.round(cmd)):
        u = np.asarray(applied, dtype=float)[k]
        lease = getattr(source, "lease_ms", None)
        if expired is not None and lease is not None:
            held = np.asarray(expired, dtype=bool)[k] & (mid < np.r_[0.0, t_rel][k] + lease / 1e3)
            u[held] = cmd[k][held]
        u = np.r_[u, u[-1]] / u0
    elif staircase:
        u = cmd[k]
        u = np.r_[u, u[-1]] / u0
    fit = fit_fopdt(t_u, y_u / u0, u)
    # grid points inside a gap of more than two periods (a late host) carry no measurement,
    # only the straight line between the samples around it: they are refilled with the fitted
    # response and the fit repeated (all parameters at once, from the last fit), so that at
    # the fixed point they add nothing to the ISE
    edges = np.r_[0.0, t_rel]
    wide = np.flatnonzero(np.diff(edges) > 2.0 * dt)
    inside = np.zeros(t_u.size, dtype=bool)
    for i in wide:
        inside |= (t_u > edges[i] + 0.5 * dt) & (t_u < edges[i + 1] - 0.5 * dt)
    for _ in range(GAP_REFITS if inside.any() else 0):
        if not fit.success:
            break
        y_u[inside] = u0 * np.asarray(fit.fitted, dtype=float)[inside]
        start = {k: float(fit.params[k]) for k in ("K", "T", "alpha", "L")}
        refit = fit_fopdt(t_u, y_u / u0, u, method="joint", initial=start)
        if not refit.success:
            break
        fit = refit
    return fit


def platform_element(source, output, input, u0=-45.0, amplitude=30.0, bias=10.0, alpha=1.2,
                     precondition=300.0, t_max=800.0, hysteresis_fraction=0.15, baseline=2.0,
                     refine=False, swing=None, u_min=-250.0):
    """One element on the board: K from the step to the operating point, then a biased relay,
    a relay with hysteresis and the FO-integrator relay around it, and the FOPDT of eqs.
    3.71-3.72 / 3.68 (section 3.3.3).

    The plate starts at rest (outputs off). ``baseline`` s at u = 0, then ``precondition`` s at
    ``u0``: K is the gain of an FOPDT fitted to that step (:func:`fracpp.identify.fit_fopdt`,
    eq. 3.33's ISE). The step's last tenth alone, ``(y(u0) - y(0)) / u0``, falls short of the
    steady state by the FO tail (1 - E_alpha(-t^alpha / T) approaches 1 like t^-alpha: 5 % short
    after 300 s on the emulated plate); it is the fallback when the fit fails, and reported.
    Shen's ratio of the biased relay (eq. 3.69) is reported next to it: around a process that
    the relay holds at its reference with a short delay, mean(u) over a cycle is close to zero
    and the ratio is ill-conditioned, so the step's K is the one used. With ``refine`` the
    model is then fitted to the recorded limit cycles (K free, started from the step's K); off
    by default: with the two relay frequencies close together it is poorly conditioned on this
    plant. The FO-integrator relay's alpha = 1.2 puts its point at about a third of the first
    relay's frequency.

    ``swing`` (degC, None: off): when the step shows ``|K| amplitude`` below it (a weak cross
    coupling), the relays run with the amplitude ``swing / |K|`` instead, at most what fits
    above ``u_min`` with the relays' top level ``u0 + bias + amplitude`` kept (the heating
    branch's edge). They then run around the operating point ``top - bias - amplitude``, after
    another ``precondition`` s step to it; K comes from the fit of both steps together.
    """

    n0 = max(int(round(baseline / source.dt)), 2)
    y0 = float(np.mean([source.step(0.0) for _ in range(n0)]))
    t_start = getattr(source, "time", None)
    n1 = max(int(round(precondition / source.dt)), 10)
    ys, times = np.empty(n1), []
    before = len(getattr(source, "samples", ()))
    for k in range(n1):
        ys[k] = source.step(u0)
        times.append(getattr(source, "time", None))
    applied, expired = _applied(source, before, n1)
    K_tail = (float(np.mean(ys[-max(n1 // 10, 1):])) - y0) / u0
    cmd = np.full(n1, float(u0))
    u_op, amp = float(u0), float(amplitude)
    if swing is not None and abs(K_tail) * amplitude < swing:
        top = u0 + bias + amplitude
        # whole counts: the device applies integers
        amp = float(max(amplitude, np.floor(min(swing / max(abs(K_tail), 1e-12),
                                                (top - bias - u_min) / 2))))
        u_op = top - bias - amp
    if u_op != u0:
        n2 = max(int(round(precondition / source.dt)), 10)
        ys2 = np.empty(n2)
        for k in range(n2):
            ys2[k] = source.step(u_op)
            times.append(getattr(source, "time", None))
        ys = np.r_[ys, ys2]
        cmd = np.r_[cmd, np.full(n2, u_op)]
        applied, expired = _applied(source, before, n1 + n2)
    # the relays follow at once (in real time a pause would let the lease lapse and the plate
    # drift); the hysteresis needs only a rough K, the step is fitted afterwards
    eps = float(np.clip(hysteresis_fraction * abs(K_tail) * amp, 0.25, 1.0))
    experiments, failure = relay_runs(source, amp, bias, eps, alpha, u_op, sign="auto",
                                      t_max=t_max)
    if failure:
        return PlatformElement(output, input, False, failure, None, experiments, K_tail,
                               float("nan"), eps, amplitude=amp, operating_point=u_op)
    step = _fit_step(source, ys - y0, times, t_start, cmd, applied, expired)
    off = 0 if applied is None else int(np.count_nonzero(applied != np.round(cmd)))
    off_note = (f"; the device applied another input than commanded at {off} of the step's "
                f"{cmd.size} samples (a lease that ran out or an interlock): fitted with the "
                "applied input" if off else "")
    if u_op != u0:
        off_note += (f"; relay amplitude {amp:.4g} around {u_op:.4g} (|K| times {amplitude:g} "
                     f"counts was {abs(K_tail) * amplitude:.2g} degC, below the swing "
                     f"{swing:g}), K fitted to both steps")
    if t_start is not None and None not in times:
        gap = float(np.max(np.diff(np.r_[float(t_start), np.asarray(times, dtype=float)])))
        if gap > 2.0 * source.dt:
            # a late host: the data is interpolated across the gap (the device clock is right)
            off_note += (f"; the host was late, samples up to {gap:.3g} s apart (device clock) "
                         f"instead of {source.dt:g} s")
    if step.success:
        K = float(step.params["K"])
        k_note = (f"K {K:.4g} from the FOPDT fit of the step to u0 = {u0:g} (its T "
                  f"{step.params['T']:.3g}, alpha {step.params['alpha']:.3g}, L "
                  f"{step.params['L']:.3g}; the step's last tenth gives {K_tail:.4g}{off_note})")
    else:
        K = K_tail
        k_note = (f"K {K:.4g} from the last tenth of the step to u0 = {u0:g} (the step fit "
                  f"failed: {step.message}{off_note})")
    fit = fopdt_from_relays(*experiments, K=K, refine=refine)
    note = ""
    if not fit.success and not refine:
        # e.g. a slightly negative L from eq. 3.68 on a weak, noisy element: fit T, alpha, L to
        # the recorded limit cycles instead (bounded, L >= 0) with the step's K, which the
        # weak cycles of an off-diagonal element condition poorly (freed, it drifted 38 % off)
        note = f" (direct solution failed: {fit.message}; refined on the limit cycles, K held)"
        fit = fopdt_from_relays(*experiments, K=K, refine=True, refine_K=False)
    shen = float(experiments[0].dc_gain)
    msg = f"{fit.message}{note}; {k_note}; Shen's ratio {shen:.3g}; hysteresis {eps:.3g} degC"
    return PlatformElement(output, input, bool(fit.success), msg, fit.model,
                           experiments + [fit, step], K, shen, eps, step, amp, u_op)


def _applied(source, first, n):
    """``(applied, lease_expired)`` of a board channel's samples ``first .. first + n - 1``
    (``Sample.applied`` of its input, ``Sample.lease_expired``), or ``(None, None)`` for a
    source that keeps no samples."""
    samples = getattr(source, "samples", None)
    if samples is None or len(samples) != first + n or not hasattr(source, "input"):
        return None, None
    step = samples[first:]
    return (np.array([float(s.applied[source.input]) for s in step]),
            np.array([bool(s.lease_expired) for s in step]))


@dataclass
class AmbientStep:
    """Workflow step 1: the ambient check and the board it ran on.

    Attributes
    ----------
    check : ExperimentResult
        :func:`fracpp.lab.ambient_check`'s result.
    firmware, board_id, where : str
        The board's firmware and id, and the emulator's command line or the port.
    speed : float
        Device time factor.
    """

    check: object
    firmware: str
    board_id: str
    where: str
    speed: float

    @property
    def success(self):
        return bool(self.check.success)


@dataclass
class IdentificationStep:
    """Workflow step 2: the elements, the RGA and pairing, and the decoupler verdict.

    Attributes
    ----------
    identification : MimoIdentification
    truth : TfMatrix or None
        The emulator's true heating-branch elements (:func:`true_elements`).
    sensor : dict or None
        The emulated sensor's filter and latency (``true_model()['sensor']``).
    relay : dict
        The relay settings used.
    period : float
        Sample period of the relay loops (device s).
    points : list
        The measured frequency points next to the true element (:func:`_points_rows`).
    nyquist : list of dict
        Per element: ``label``, ``omega``, ``identified`` and ``true`` (sensed) responses on
        ``omega`` and the measured ``points`` ``(kind, G)``.
    true_rga : float or None
        lambda11 of the true elements.
    true_frequency_rga : ndarray or None
        |lambda11(j omega)| of the true elements on the identification's omega.
    decouplers : dict
        Verdict per design ("simplified", "inverted", and on the true elements): ``proper``,
        ``causal``, ``message`` as text.
    decoupler_designs : dict
        The Decoupler objects designed on the identified model (method -> Decoupler).
    decoupled : dict or None
        The decoupler the controllers use: ``name``, ``note``, ``elements`` (text), and unit-step
        responses ``time``, ``P`` and ``Q = P D`` (n, n, N).
    """

    identification: object
    truth: object
    sensor: object
    relay: dict
    period: float
    points: list = field(default_factory=list)
    nyquist: list = field(default_factory=list)
    true_rga: object = None
    true_frequency_rga: object = None
    decouplers: dict = field(default_factory=dict)
    decoupled: object = None
    decoupler_designs: dict = field(default_factory=dict)

    @property
    def success(self):
        return bool(self.identification.success)


@dataclass
class LinkStep:
    """The link's counters over the workflow: device and wall seconds, ``board.stats()``, and
    whether the emulator ran in lockstep (then the report leaves the host's timings out)."""

    device_seconds: float
    wall_seconds: float
    stats: dict
    lockstep: bool = False


@dataclass
class WorkflowResult:
    """The whole workflow (:func:`platform_workflow`): one result per step, and the report.

    Attributes
    ----------
    success : bool
        Every step that ran succeeded.
    message : str
    ambient : ExperimentResult
        The ambient check (``steps['ambient'].check``).
    identification : MimoIdentification
    decouplers : dict
        The Decoupler objects designed on the identified model (method -> Decoupler).
    true_model : TfMatrix or None
    report_md, report_html : pathlib.Path or None
    figures : list of pathlib.Path
    wall_seconds, device_seconds : float
    steps : dict
        ``ambient`` (AmbientStep), ``identification`` (IdentificationStep), ``validation``
        (ValidationResult), ``design`` (DesignResult), ``runs`` (RunsResult), ``link``
        (LinkStep): those that ran.
    """

    success: bool
    message: str
    ambient: object
    identification: object
    decouplers: dict
    true_model: object
    report_md: pathlib.Path | None
    report_html: pathlib.Path | None
    figures: list = field(default_factory=list)
    wall_seconds: float = 0.0
    device_seconds: float = 0.0
    steps: dict = field(default_factory=dict)

    @property
    def validation(self):
        return self.steps.get("validation")

    @property
    def design(self):
        return self.steps.get("design")

    @property
    def runs(self):
        return self.steps.get("runs")


def true_elements(true_model, outputs, inputs, direction="heating"):
    """The emulator's linear element models (one input direction) as a TfMatrix, or None.

    ``true_model`` is the dict of ``PeltierEmulator.true_model()``: zone elements per direction
    and the sensors' zone mix; a sensor is mapped to the zone it sees alone (sensors 0 and 3 sit
    on the two Peltiers). None when a sensor sees a mix of zones or the dict has another shape.
    """
    from ..lti import Fotf
    from ..mimo import TfMatrix

    if not true_model:
        return None
    try:
        table = true_model[direction]
        mix = true_model["sensor_mix"]
        rows = []
        for k in outputs:
            weights = [float(w) for w in mix[k]]
            if sorted(weights) != [0.0, 1.0]:
                return None
            zone = weights.index(1.0)
            row = []
            for j in inputs:
                e = table[zone][j]
                K, T, a = float(e["gain"]), float(e["time_constant"]), float(e["alpha"])
                row.append(Fotf([K], [0.0], [T, 1.0], [a, 0.0]))
            rows.append(row)
        return TfMatrix(rows, inputs=[f"u{j + 1}" for j in inputs],
                        outputs=[f"y{k + 1}" for k in outputs])
    except (KeyError, IndexError, TypeError, ValueError):
        return None


def sensed_response(element, sensor, omega):
    """``element(j omega)`` as the emulated sensor reads it: times its first-order filter and its
    read latency, ``1/(tau s + 1) e^{-l s}`` (``sensor`` is ``true_model()['sensor']``)."""
    s = 1j * np.asarray(omega, dtype=float)
    return element(s) * np.exp(-sensor["latency_s"] * s) / (sensor["filter_tau_s"] * s + 1)


def _points_rows(ident, truth, sensor=None):
    """Relay points next to the true element there, as the sensor sees it when ``sensor``
    (``true_model()['sensor']``) is known: times 1/(tau s + 1) e^{-latency s}."""
    rows = []
    for a, r in enumerate(ident.elements):
        for b, e in enumerate(r):
            for x in e.experiments[:3]:
                if not getattr(x, "success", False) or x.relay.kind == "biased":
                    continue
                g = x.G
                row = [f"y{e.output + 1} <- u{e.input + 1}", x.relay.kind, x.omega, abs(g),
                       phase_deg(g)]
                if truth is not None:
                    gt = (sensed_response(truth[a, b], sensor, x.omega) if sensor
                          else truth[a, b](1j * x.omega))
                    row += [abs(gt), phase_deg(gt)]
                rows.append(row)
    return rows


def ambient_step(board, duration=30.0, period=0.5, out=None):
    """Workflow step 1 on a board: :func:`fracpp.lab.ambient_check` (records under ``out``)."""
    amb = ambient_check(board, duration=duration, period=period, out=out)
    return AmbientStep(amb, str(board.info.get("firmware")), str(board.info.get("board_id")),
                       str(board.metadata()["emulator"] or board.port), float(board.speed))


def _nyquist_curves(ident, truth, sensor):
    curves = []
    omega = np.logspace(-3, 0.5, 300)
    for a, row in enumerate(ident.elements):
        for b, e in enumerate(row):
            pts = [(x.relay.kind, complex(x.G)) for x in e.experiments[:3]
                   if getattr(x, "success", False) and x.relay.kind != "biased"]
            true = None
            if truth is not None:
                true = (sensed_response(truth[a, b], sensor, omega) if sensor
                        else truth[a, b](1j * omega))
            curves.append(dict(label=f"y{e.output + 1} <- u{e.input + 1}", omega=omega,
                               identified=None if e.model is None else e.model(1j * omega),
                               true=None if true is None else np.asarray(true), points=pts))
    return curves


def _decoupler_verdict(model, truth):
    from .. import decoupler

    verdict, designs = {}, {}
    for label, P in (("", model), (" (true elements)", truth)):
        if P is None or P.shape != (2, 2):
            continue
        for method in ("simplified", "inverted"):
            try:
                d = decoupler(P, method=method)
                if not label:
                    designs[method] = d
                verdict[method + label] = dict(
                    proper="proper" if d.proper else "IMPROPER",
                    causal="causal" if d.causal else "artificial delays (eq. 4.20)",
                    message=d.message)
            except ValueError as err:
                verdict[method + label] = dict(proper="-", causal="-", message=str(err))
    return verdict, designs


def _decoupled_responses(model, horizon, output_labels):
    from ..mimo import tf_matrix
    from ..timeresp import step_response

    name, dec, note = choose_decoupler(model)
    D = dec.D if name == "simplified" else tf_matrix(dec)
    t = np.linspace(0.0, horizon, 400)
    Q = model @ D

    def steps(G):
        return np.array([[step_response(G[i, j], t).outputs.reshape(-1) for j in range(2)]
                         for i in range(2)])

    def describe(e):
        d0 = f"D(0) = {complex(e(1e-9j)).real:.3g}"
        if name == "static":
            return d0
        parts = [d0] + ([f"delay {e.delay:.3g} s"] if e.delay > 0 else [])
        if abs(complex(e(1j)) * np.exp(1j * e.delay) - complex(e(1e-9j))) > 1e-9:
            parts.append("dynamic (a ratio of FO lags)")
        return ", ".join(parts)

    text = [[describe(D[i, j]) for j in range(2)] for i in range(2)]
    return dict(name=name, note=note, elements=text, time=t, P=steps(model), Q=steps(Q),
                outputs=list(output_labels))


def identification_step(board, inputs=(0, 1), outputs=(0, 3), period=0.5, settle=1200.0,
                        relay=None, out=None, progress=None):
    """Workflow step 2 on a board: every element by :func:`platform_element` (relays, step fit),
    the static and frequency RGA, the pairing, the decoupler verdict.

    Returns
    -------
    IdentificationStep
    """
    from ..identify import identify_mimo
    from ..mimo import rga

    say = progress or (lambda text: None)
    opts = dict(DEFAULT_RELAY if relay is None else relay)

    def element(source, i, j):
        return platform_element(source, i, j, **opts)

    def label(d, n):
        # identify_mimo runs the elements row by row; its own text counts outputs from 0
        if d >= n:
            return "done"
        return f"y{outputs[d // len(inputs)] + 1} <- u{inputs[d % len(inputs)] + 1}"

    ident = identify_mimo(board, experiment=element, inputs=list(inputs), outputs=list(outputs),
                          dt=period, settle=settle, out=out,
                          progress=lambda d, n, txt: say(f"element {min(d + 1, n)}/{n}: "
                                                         f"{label(d, n)}"))
    tm = board.true_model() or {}
    truth = true_elements(tm, outputs, inputs, direction="heating")
    sensor = tm.get("sensor")
    step = IdentificationStep(ident, truth, sensor, opts, float(period),
                              _points_rows(ident, truth, sensor), _nyquist_curves(ident, truth,
                                                                                  sensor))
    if truth is not None and ident.static_rga is not None:
        try:
            step.true_rga = float(np.real(rga(truth)[0, 0]))
            if ident.omega is not None:
                step.true_frequency_rga = np.abs(rga(truth, ident.omega)[0, 0])
        except ValueError:
            step.true_rga = None
    if ident.model is not None and ident.model.shape == (2, 2):
        step.decouplers, step.decoupler_designs = _decoupler_verdict(ident.model, truth)
        step.decoupled = _decoupled_responses(ident.model, _step_horizon(ident),
                                              [f"y{k + 1}" for k in outputs])
    return step


def build_report(steps, out, title=None):
    """The report of the steps that ran (``steps``: the dict of :attr:`WorkflowResult.steps`),
    built from their results alone; writes ``report.md``, ``report.html`` and the figures
    into ``out``. Returns ``(report.md, report.html, figures)``."""
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rep = Report(title or TITLE)
    figures = []
    parts = [("ambient", report_ambient), ("identification", report_identification),
             ("identification", report_pairing), ("validation", report_validation),
             ("design", report_design), ("runs", report_runs)]
    for key, part in parts:
        if steps.get(key) is not None:
            figures += part(rep, steps[key], out)
    if steps.get("link") is not None:
        report_link(rep, steps["link"])
    md, ht = rep.write(out)
    return md, ht, figures


#: Title of the workflow's report.
TITLE = "fracpp: the section-7.1 workflow on the Peltier platform, from experiment to control"


class _Progress:
    """Progress lines: phase, text, device time elapsed and remaining (the plan of the phases
    still to come, plus what is left of the current one's, at least nothing)."""

    def __init__(self, board, plan, say):
        self.board, self.plan, self.say = board, dict(plan), say
        self.t0 = board.clock()
        self.w0 = time.monotonic()
        self.banked = 0.0
        self.phase = ""
        self.phase_start = 0.0

    def device(self):
        return self.banked + (self.board.clock() - self.t0) * self.board.speed

    def use(self, board):
        """Count device time on ``board`` from now on."""
        if board is not self.board:
            self.banked = self.device()
            self.board, self.t0 = board, board.clock()

    def enter(self, phase):
        self.phase, self.phase_start = phase, self.device()

    def remaining(self):
        names = list(self.plan)
        later = names[names.index(self.phase) + 1:] if self.phase in names else []
        now = max(self.plan.get(self.phase, 0.0) - (self.device() - self.phase_start), 0.0)
        return now + sum(self.plan[k] for k in later)

    def __call__(self, text):
        if self.say is None:
            return
        self.say(f"[{self.phase}] {text} (device {self.device():.0f} s, about "
                 f"{self.remaining():.0f} s left; wall {time.monotonic() - self.w0:.0f} s)")


def _plan(n_elements, opts, settle, ambient, validate, scenario, n_controllers, n_weak=0):
    """Planned device seconds per phase: every element's step, three relays at their typical
    length on the emulated plate (half of t_max each) and the settles, and the second step of
    the ``n_weak`` elements expected to need a larger relay amplitude (``swing``); the
    validation; the runs with their rests."""
    weak = n_weak * opts["precondition"] if opts.get("swing") else 0.0
    return {"ambient": float(ambient),
            "identification": n_elements * (opts["precondition"] + 1.5 * opts["t_max"] + settle)
            + weak,
            "validation": (settle + 320.0) if validate else 0.0, "design": 0.0,
            "control": n_controllers * (scenario.rest + scenario.duration + scenario.baseline),
            "report": 0.0}


def platform_workflow(board, out, inputs=(0, 1), outputs=(0, 3), period=0.5,
                      ambient_duration=30.0, settle=1200.0, relay=None, progress=None,
                      title=TITLE, validate=True, control=True, scenario=None,
                      controllers=tuple(CONTROLLERS), design_options=None,
                      validation_options=None, control_board=None):
    """Run the section-7.1 workflow on a connected board/emulator and write the report.

    Steps, each with its result (:attr:`WorkflowResult.steps`): (1) ambient check; (2) relay
    identification of every element, RGA, pairing, decoupler verdict; (3) validation of the
    identified model on a fresh two-input PRBS (:func:`fracpp.lab.validate_model`); (4) the
    controllers designed from the identified model (:func:`fracpp.lab.design_controllers`);
    (5) the closed-loop runs of every controller (:func:`fracpp.lab.run_controllers`); then
    the report, built from those results alone (:func:`build_report`). Steps 3-5 need a 2 x 2
    identification (steps 4-5 also ``control``).

    Parameters
    ----------
    board : Board
    out : path
        Report folder (``report.md``, ``report.html``, figures, ``records/`` CSVs).
    inputs, outputs : sequences
        The Peltiers (0, 1) and sensors (default 0 and 3, the sensors on the two Peltiers;
        0-based here, y1 and y4 in the report).
    period : float
        Sample period of the relay loops and the validation (device s).
    settle : float
        Device seconds with the outputs off between elements, and before the validation. Every
        element's step starts from rest: the plate's FO memory relaxes like t^-alpha, and after
        300 s the residue of a diagonal element's experiment still biases the next off-diagonal
        K by 11-12 % on the emulated plate; after 1200 s by under 2 %.
    relay : dict, optional
        Options of :func:`platform_element` (default :data:`DEFAULT_RELAY`).
    progress : callable(str), optional
        Progress lines (phase, element or controller, device time elapsed and remaining).
    validate, control : bool
        Run the validation / the design and the closed-loop runs.
    scenario : Scenario, optional
        The closed-loop scenario (:class:`fracpp.lab.Scenario`).
    controllers : sequence of str
        Which of "fopi", "pi", "mpc", "impc" run.
    design_options, validation_options : dict, optional
        Passed to :func:`fracpp.lab.design_controllers` / :func:`fracpp.lab.validate_model`.
    control_board : Board, optional
        Where the closed-loop runs go (default ``board``): e.g. the emulator again at a time
        factor that leaves a controller its solve time within a tick's wall time. Another
        board is taken to be at rest (no rest before its first run).

    Returns
    -------
    WorkflowResult
    """
    out = pathlib.Path(out)
    records = out / "records"
    out.mkdir(parents=True, exist_ok=True)
    t_wall = time.monotonic()
    scenario = Scenario() if scenario is None else scenario
    opts = dict(DEFAULT_RELAY if relay is None else relay)
    square = len(inputs) == len(outputs) == 2
    plan = _plan(len(inputs) * len(outputs), opts, settle, ambient_duration, validate and square,
                 scenario, len(controllers) if control and square else 0,
                 # the couplings off the pairing's diagonal are the weak ones on this plate
                 n_weak=len(inputs) * len(outputs) - min(len(inputs), len(outputs)))
    say = _Progress(board, plan, progress)
    steps = {}

    notes = []

    def run_steps():
        say.enter("ambient")
        say("ambient check")
        steps["ambient"] = amb = ambient_step(board, ambient_duration, period, records)
        say.enter("identification")
        say("relay identification")
        idstep = identification_step(board, inputs, outputs, period, settle, opts, records,
                                     say)
        steps["identification"] = idstep
        ident = idstep.identification
        labels = dict(output_labels=[f"y{k + 1}" for k in outputs],
                      input_labels=[f"u{j + 1}" for j in inputs])
        ok = amb.success and ident.success
        if not amb.success:
            notes.append(amb.check.message)
        notes.append(prose(ident.message, zero_based_outputs=True))
        if validate and ident.model is not None and square:
            say.enter("validation")
            say(f"outputs off for {settle:g} s, then a fresh two-input PRBS")
            board.safe()
            board.wait(settle)
            val = validate_model(board, ident.model, inputs, outputs, period, out=records,
                                 **dict(validation_options or {}))
            steps["validation"] = val
            notes.append(f"validation: {val.message}")
            ok = ok and val.success
        if ident.model is not None and square:
            (out / "identified_model.json").write_text(json.dumps(
                model_to_dict(ident.model, **labels), indent=1) + "\n")
        if control and ident.model is not None and square:
            say.enter("design")
            say("controllers from the identified model")
            design = design_controllers(ident.model, **labels, **dict(design_options or {}))
            steps["design"] = design
            notes.append(f"design: {prose(design.message)}")
            say.enter("control")
            cboard = board if control_board is None else control_board
            say.use(cboard)
            if cboard is board:
                say(f"outputs off for {scenario.rest:g} s before the first run")
                board.safe()
                board.wait(scenario.rest)
            runs = run_controllers(cboard, design, scenario, keys=controllers, sensors=outputs,
                                   out=records, progress=say)
            steps["runs"] = runs
            notes.append(runs.message)
            ok = ok and runs.success
        return ok

    try:
        ok = run_steps()
    except PeltierError as err:
        # a device fault or a broken link: the report of the steps before it, and every sample
        # measured is in records/
        ok = False
        notes.append(f"stopped by {type(err).__name__} in the {say.phase} phase: {err}")
        with contextlib.suppress(PeltierError):
            board.safe()
    dev = say.device()
    wall = time.monotonic() - t_wall
    steps["link"] = LinkStep(dev, wall, board.stats(),
                             bool(getattr(board.emulator, "lockstep", False)))
    say.enter("report")
    say("writing the report")
    md, ht, figures = build_report(steps, out, title)
    amb, idstep = steps.get("ambient"), steps.get("identification")
    return WorkflowResult(bool(ok), "; ".join(notes), amb and amb.check,
                          idstep and idstep.identification,
                          idstep.decoupler_designs if idstep else {}, idstep and idstep.truth, md,
                          ht, figures, wall, dev, steps)
