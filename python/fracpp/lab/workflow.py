"""The identification workflow of dissertation section 7.1 on the 2x2 Peltier platform.

Steps (numbers of section 7.1): (1) an ambient/steady-state check; (4)-(5) biased-relay and relay
tests on every input/output pair (the FO-integrator relay included), FOPDT models of all four
elements (section 3.3.3), the static and frequency-dependent RGA with a pairing (4.2.5); then a
decoupler design (4.2, eq. 4.14 with the delays of eq. 4.20) with its properness verdict
(eq. 4.16). Everything runs through the serial protocol; the report goes to ``report.md`` and
``report.html`` with PNG figures.
"""
from __future__ import annotations

import pathlib
import time
from dataclasses import dataclass, field

import numpy as np

from ..identify import fit_fopdt, fopdt_from_relays
from ..identify.mimo import relay_runs
from .experiments import ambient_check
from .report import Report, phase_deg

__all__ = ["WorkflowResult", "platform_workflow", "true_elements", "sensed_response",
           "DEFAULT_RELAY"]

#: Relay settings on the Peltier platform (PWM counts, device s). The operating point u0 and
#: every relay level stay in the heating branch (u <= 0, eq. 5.14), where the emulated plate is
#: linear: the cooling branch adds the hot-side accumulation (a slow, quadratic element) that
#: drifts any mean value. The hysteresis is set per element from the measured static gain, at
#: least 0.25 degC so that the oscillation clears the limit-cycle analysis's 6-sigma noise floor
#: (sensor noise 0.03 degC).
DEFAULT_RELAY = dict(u0=-45.0, amplitude=30.0, bias=10.0, alpha=1.2, precondition=300.0,
                     t_max=800.0, hysteresis_fraction=0.15, refine=False)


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


def _fit_step(source, ys, times, t_start, u0, applied=None, expired=None):
    """FOPDT fit (:func:`fracpp.identify.fit_fopdt`) of the step from rest to ``u0``: the output
    deviations ``ys`` at the source's sample times (device clock, resampled onto the nominal
    grid) or, without them, at ``k dt``. Returns the FitResult, per PWM count.

    ``applied``, ``expired``: the input the device reported at each sample and its
    lease_expired flag (``Sample.applied``, ``Sample.lease_expired``). Where the input was not
    ``u0`` (a lease that ran out while the host was late, an interlock) the data is not a step,
    and the fit takes the input the device applied: each sample's value back to the one before,
    except that after an expired lease ``u0`` held until the lease (``source.lease_ms``, set
    with the command just after the sample before) ran out."""

    n = len(ys)
    dt = float(source.dt)
    if t_start is not None and None not in times:
        t_rel = np.asarray(times, dtype=float) - float(t_start)
    else:
        t_rel = dt * np.arange(1, n + 1)
    t_u = dt * np.arange(n + 1)
    y_u = np.interp(t_u, np.r_[0.0, t_rel], np.r_[0.0, np.asarray(ys, dtype=float)])
    u = None
    if applied is not None and np.any(np.asarray(applied) != round(u0)):
        # u[i] holds over [t_u[i], t_u[i + 1]): the value of the first sample after its middle
        mid = t_u[:-1] + 0.5 * dt
        k = np.minimum(np.searchsorted(t_rel, mid), n - 1)
        u = np.asarray(applied, dtype=float)[k]
        lease = getattr(source, "lease_ms", None)
        if expired is not None and lease is not None:
            held = np.asarray(expired, dtype=bool)[k] & (mid < np.r_[0.0, t_rel][k] + lease / 1e3)
            u[held] = u0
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
                     refine=False):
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
    # the relays follow at once (in real time a pause would let the lease lapse and the plate
    # drift); the hysteresis needs only a rough K, the step is fitted afterwards
    eps = float(np.clip(hysteresis_fraction * abs(K_tail) * amplitude, 0.25, 1.0))
    experiments, failure = relay_runs(source, amplitude, bias, eps, alpha, u0, sign="auto",
                                      t_max=t_max)
    if failure:
        return PlatformElement(output, input, False, failure, None, experiments, K_tail,
                               float("nan"), eps)
    step = _fit_step(source, ys - y0, times, t_start, u0, applied, expired)
    off = 0 if applied is None else int(np.count_nonzero(applied != round(u0)))
    off_note = (f"; the device applied another input than u0 at {off} of the step's {n1} "
                "samples (a lease that ran out or an interlock): fitted with the applied input"
                if off else "")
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
                           experiments + [fit, step], K, shen, eps, step)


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
class WorkflowResult:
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
                        outputs=[f"y{k}" for k in outputs])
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
                row = [f"y{e.output} <- u{e.input + 1}", x.relay.kind, x.omega, abs(g),
                       phase_deg(g)]
                if truth is not None:
                    gt = (sensed_response(truth[a, b], sensor, x.omega) if sensor
                          else truth[a, b](1j * x.omega))
                    row += [abs(gt), phase_deg(gt)]
                rows.append(row)
    return rows


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _element_figure(e, path):
    plt = _plt()
    t, u, y = e.source.data()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(7, 4.5), sharex=True)
    a1.plot(t, u[:, e.input], lw=1)
    a1.set(ylabel=f"u{e.input + 1} (counts)",
           title=f"relay tests on y{e.output} <- u{e.input + 1}: "
                 + ("ok" if e.success else "FAILED"))
    a2.plot(t, y[:, e.output], lw=1)
    a2.set(xlabel="device time (s)", ylabel=f"sensor {e.output} (degC)")
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _step_figure(ident, truth, path, horizon):
    from ..timeresp import step_response

    plt = _plt()
    n, m = len(ident.outputs), len(ident.inputs)
    t = np.linspace(0.0, horizon, 400)
    fig, axes = plt.subplots(n, m, figsize=(4 * m, 3 * n), squeeze=False)
    for a in range(n):
        for b in range(m):
            ax = axes[a][b]
            e = ident.elements[a][b]
            if truth is not None:
                ax.plot(t, step_response(truth[a, b], t).outputs.reshape(-1), "k", lw=2,
                        label="emulator true_model()")
            if e.model is not None:
                ax.plot(t, step_response(e.model, t).outputs.reshape(-1), "--",
                        label="identified FOPDT")
            ax.set(title=f"y{e.output} <- u{e.input + 1}", xlabel="t (s)",
                   ylabel="degC per count")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _rga_figure(ident, truth, path):
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.5))
    w = ident.omega
    ax.semilogx(w, np.abs(ident.frequency_rga[0, 0]), label="|lambda11(jw)| identified")
    if truth is not None:
        from ..mimo import rga

        try:
            ax.semilogx(w, np.abs(rga(truth, w)[0, 0]), "k--", label="|lambda11(jw)| true")
        except ValueError:
            pass
    ax.set(xlabel="omega (rad/s)", ylabel="|lambda11|", title="frequency-dependent RGA")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path


def _step_fit_of(e):
    """The element's step fit (the last experiment of platform_element), or None."""
    from ..identify.fit import FitResult

    x = e.experiments[-1] if e.experiments else None
    return x if isinstance(x, FitResult) and x.success else None


def _params_rows(ident, truth):
    from ..identify.mimo import fopdt_parameters

    rows = []
    for a, r in enumerate(ident.elements):
        for b, e in enumerate(r):
            p = e.parameters or {}
            tp = fopdt_parameters(truth[a, b]) if truth is not None else None
            tp = tp or {}
            sf = _step_fit_of(e)
            sp = sf.params if sf is not None else {}
            rows.append([f"y{e.output} <- u{e.input + 1}", p.get("K"), tp.get("K"), p.get("T"),
                         sp.get("T"), tp.get("T"), p.get("alpha"), sp.get("alpha"),
                         tp.get("alpha"), p.get("L"), tp.get("L"),
                         "ok" if e.success else e.message])
    return rows


def platform_workflow(board, out, inputs=(0, 1), outputs=(0, 3), period=0.5,
                      ambient_duration=30.0, settle=1200.0, relay=None, progress=None,
                      title="fracpp: section-7.1 identification workflow on the Peltier platform"):
    """Run the section-7.1 workflow on a connected board/emulator and write the report.

    Parameters
    ----------
    board : Board
    out : path
        Report folder (``report.md``, ``report.html``, figures, ``records/`` CSVs).
    inputs, outputs : sequences
        The Peltiers (0, 1) and sensors (default 0 and 3, the sensors on the two Peltiers).
    period : float
        Sample period of the relay loops (device s).
    settle : float
        Device seconds with the outputs off between elements. Every element's step starts from
        rest: the plate's FO memory relaxes like t^-alpha, and after 300 s the residue of a
        diagonal element's experiment still biases the next off-diagonal K by 11-12 % on the
        emulated plate; after 1200 s by under 2 %.
    relay : dict, optional
        Options of :func:`fracpp.identify.mimo.relay_element` (default :data:`DEFAULT_RELAY`).

    Returns
    -------
    WorkflowResult
    """
    from .. import decoupler
    from ..identify import identify_mimo

    out = pathlib.Path(out)
    records = out / "records"
    out.mkdir(parents=True, exist_ok=True)
    t_wall = time.monotonic()
    s0 = board.sample()
    say = progress or (lambda *a: None)
    rep = Report(title)
    figures = []

    say("ambient check")
    amb = ambient_check(board, duration=ambient_duration, period=period, out=records)
    figures.append(amb.save_png(out / "ambient.png", title="ambient / steady-state check"))
    rep.h2("1. Ambient / steady-state check")
    rep.p(f"{amb.message}. Board: firmware {board.info.get('firmware')}, board id "
          f"{board.info.get('board_id')}, {board.metadata()['emulator'] or board.port}, "
          f"device time factor x{board.speed:g}.")
    rep.table(["sensor", "mean (degC)", "drift (degC/min)", "noise (degC)"],
              [[k, amb.details["mean_c"][k], amb.details["drift_c_per_min"][k],
                amb.details["noise_c"][k]] for k in range(4)])
    rep.image(figures[-1], "Outputs off: the four object temperatures")

    opts = dict(DEFAULT_RELAY if relay is None else relay)
    say("relay identification")

    def element(source, i, j):
        return platform_element(source, i, j, **opts)

    ident = identify_mimo(board, experiment=element, inputs=list(inputs), outputs=list(outputs),
                          dt=period, settle=settle, out=records,
                          progress=lambda d, n, txt: say(f"element {min(d + 1, n)}/{n}: {txt}"))
    truth = true_elements(board.true_model(), outputs, inputs, direction="heating")
    rep.h2("2. Relay tests and FOPDT models of the elements")
    rep.p("Each element y_i <- u_j, from rest: an FOPDT fitted to the step to the operating "
          "point u0 gives the static gain K (the step's end alone is short of the steady state "
          "by the FO tail); a biased relay (Shen's ratio, eq. 3.69, reported beside it), a relay "
          "with hysteresis and the FO-integrator relay 1/s^alpha give two frequency points (exact "
          "first harmonics over whole periods); T and alpha from eqs. 3.71-3.72 and L from eq. "
          f"3.68. Settings: {opts}; sample period {period:g} s. The true elements are the "
          "emulator's heating-branch models (eq. 5.14, true_model()['heating']); the sensor's "
          "filter and read latency appear in the identified L. " + ident.message)
    rep.table(["element", "K", "K true", "T", "T (step fit)", "T true", "alpha",
               "alpha (step fit)", "alpha true", "L", "L true", "status"],
              _params_rows(ident, truth))
    rep.p("T and alpha of the model come from the relay points (eqs. 3.71-3.72, the "
          "dissertation's route); the step fit that gave K has its own, shown beside them as a "
          "cross-check. On a weak element whose two relay frequencies are close, they can differ.")
    sensor = (board.true_model() or {}).get("sensor")
    rep.p("Measured frequency points (exact first harmonics) next to the true element there"
          + (f", as the sensor sees it (its filter 1/({sensor['filter_tau_s']:g} s + 1) and read "
             f"latency {sensor['latency_s']:g} s)" if sensor else "")
          + "; phases in degrees in (-360, 0], as `fracpp lab relay` prints them.")
    rep.table(["element", "relay", "omega (rad/s)", "|G|", "arg G (deg)", "|G| true",
               "arg G true (deg)"], _points_rows(ident, truth, sensor))
    for row in ident.elements:
        for e in row:
            if e.source is not None and hasattr(e.source, "data"):
                figures.append(_element_figure(e, out / f"relay_y{e.output}_u{e.input + 1}.png"))
                rep.image(figures[-1], f"Relay tests on y{e.output} <- u{e.input + 1}")
    decs = {}
    if ident.model is not None:
        horizon = 60.0
        figures.append(_step_figure(ident, truth, out / "elements_step.png", horizon))
        rep.image(figures[-1], "Step responses: identified FOPDT elements against the "
                  "emulator's true linear elements")
    if ident.static_rga is not None:
        rep.h2("3. Relative gain array and pairing")
        rep.table(["", *[f"u{j + 1}" for j in ident.inputs]],
                  [[f"y{i}", *ident.static_rga[a]] for a, i in enumerate(ident.outputs)])
        if truth is not None:
            from ..mimo import rga

            try:
                rep.p("Static RGA of the true elements: lambda11 = "
                      f"{float(rga(truth)[0, 0]):.4g} (identified {ident.static_rga[0, 0]:.4g}).")
            except ValueError as err:
                rep.p(f"Static RGA of the true elements: {err}")
        rep.p(f"Pairing: {ident.pairing.pairs} ({ident.pairing.message}).")
        figures.append(_rga_figure(ident, truth, out / "rga.png"))
        rep.image(figures[-1], "Frequency-dependent RGA lambda11(jw)")
    if ident.model is not None and ident.model.shape == (2, 2):
        rep.h2("4. Decoupler design")
        rows = []
        for method in ("simplified", "inverted"):
            try:
                d = decoupler(ident.model, method=method)
                decs[method] = d
                rows.append([method, "proper" if d.proper else "IMPROPER",
                             "causal" if d.causal else "artificial delays (eq. 4.20)", d.message])
            except ValueError as err:
                rows.append([method, "-", "-", str(err)])
        if truth is not None and truth.shape == (2, 2):
            for method in ("simplified", "inverted"):
                try:
                    d = decoupler(truth, method=method)
                    rows.append([f"{method} (true elements)", "proper" if d.proper else "IMPROPER",
                                 "causal" if d.causal else "artificial delays", d.message])
                except ValueError as err:
                    rows.append([f"{method} (true elements)", "-", "-", str(err)])
        rep.table(["method", "properness (eq. 4.16)", "causality", "message"], rows)
        rep.p("Eq. 4.16 needs the relative order of -P12/P11 and -P21/P22 to be >= 0: identified "
              "orders that differ by a few thousandths already make the decoupler improper, "
              "where the true elements (equal orders) give a proper one.")
        if "simplified" in decs and decs["simplified"].D is not None:
            rep.code(repr(decs["simplified"].D))
    s1 = board.sample()
    dev = (int(s1.device_time_ms) - int(s0.device_time_ms)) / 1000.0
    wall = time.monotonic() - t_wall
    st = board.stats()
    rep.h2("5. Link")
    rep.p(f"{dev:.0f} s of device time in {wall:.1f} s wall. Link counters: "
          + ", ".join(f"{k} {st[k]}" for k in ("frames_sent", "frames_received", "crc_errors",
                                              "retries", "timeouts") if k in st)
          + (f"; SET_AND_READ latency median {st['latency_median_ms']:.3f} ms, p99 "
             f"{st['latency_p99_ms']:.3f} ms" if "latency_median_ms" in st else "") + ".")
    md, ht = rep.write(out)
    ok = bool(amb.success and ident.success)
    msg = ident.message if amb.success else f"{amb.message}; {ident.message}"
    return WorkflowResult(ok, msg, amb, ident, decs, truth, md, ht, figures, wall, dev)
