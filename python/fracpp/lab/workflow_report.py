"""The section-7.1 workflow's report, built from the steps' results alone.

One function per part appends its sections to a :class:`~fracpp.lab.report.Report` and writes
its figures into the report folder, from that step's result object only, so a step run on its
own (on a board or a record) gives its part of the report:

- :func:`report_ambient` (``AmbientStep``), :func:`report_identification` and
  :func:`report_pairing` (``IdentificationStep``), :func:`report_validation`
  (``ValidationResult``), :func:`report_design` (``DesignResult``), :func:`report_runs`
  (``RunsResult``), :func:`report_link` (``LinkStep``).

Outputs and inputs are named 1-based everywhere in the report: sensors y1..y4, Peltiers u1, u2
(the Python API stays 0-based).
"""
from __future__ import annotations

import math
import pathlib
import re

import numpy as np

from .closed_loop import winner

__all__ = ["report_ambient", "report_identification", "report_pairing", "report_validation",
           "report_design", "report_runs", "report_link", "NEGATIVE_GAIN_NOTE", "prose",
           "metrics_rows", "metrics_markdown"]

#: Why the phases of the platform's elements start at -180 degrees.
NEGATIVE_GAIN_NOTE = (
    "Every element has a negative gain: a negative PWM count heats the plate (the heating branch "
    "of eq. 5.14), so K < 0 in degC per count. A negative gain contributes -180 degrees at every "
    "frequency, so the phases here start at -180 degrees at low frequency and the plate's lag "
    "and delay add to that: a measured phase of -240 degrees is a lag of 60 degrees. Phases are "
    "printed in (-360, 0], as `fracpp lab relay` prints them.")


def _plt():
    from .plotting import _plt as plt

    return plt()


def _save(fig, path):
    from .plotting import save_figure

    return save_figure(fig, path)


def _y(k):
    return f"y{int(k) + 1}"


def _u(j):
    return f"u{int(j) + 1}"


def _element_label(e):
    return f"{_y(e.output)} <- {_u(e.input)}"


def _dict_text(m):
    """``{'D11': 0.0534, 'D12': 0.0}`` as ``D11 0.0534, D12 0``."""
    items = re.findall(r"'([^']+)':\s*([-+0-9.eE]+)", m.group(0))
    return ", ".join(f"{k} {float(v):.3g}" for k, v in items)


def prose(text, zero_based_outputs=False):
    """A message of another module fit for the report's prose: dict reprs as ``key value``
    lists, long decimals to 4 significant digits; with ``zero_based_outputs`` (the messages of
    :func:`fracpp.identify.identify_mimo`, which name sensors from 0) outputs counted from 1
    ("y0" -> "y1")."""
    text = re.sub(r"\{'[^{}]*\}", _dict_text, str(text))
    text = re.sub(r"-?\d+\.\d{5,}(?:[eE][-+]?\d+)?", lambda m: f"{float(m.group(0)):.4g}", text)
    if zero_based_outputs:
        text = re.sub(r"\by(\d)\b", lambda m: f"y{int(m.group(1)) + 1}", text)
    return text


def _g(x, digits=4):
    """A number for prose: ``digits`` significant digits, '-' for None or NaN."""
    if x is None:
        return "-"
    x = float(x)
    return "-" if not math.isfinite(x) else f"{x:.{digits}g}"


# --- 1. ambient ------------------------------------------------------------------------------

def report_ambient(rep, step, out):
    """Section 1 from an ``AmbientStep``; returns the figures written."""
    amb = step.check
    fig = amb.save_png(pathlib.Path(out) / "ambient.png", title="ambient / steady-state check")
    rep.h2("1. Ambient / steady-state check")
    rep.p(f"{amb.message}. Board: firmware {step.firmware}, board id {step.board_id}, "
          f"{step.where}, device time factor x{step.speed:g}.")
    d = amb.details
    rep.table(["sensor", "mean (degC)", "drift (degC/min)", "noise (degC)"],
              [[_y(k), d["mean_c"][k], d["drift_c_per_min"][k], d["noise_c"][k]]
               for k in range(len(d["mean_c"]))])
    rep.image(fig, "Outputs off: the four object temperatures")
    return [fig]


# --- 2. identification -----------------------------------------------------------------------

def _relay_text(opts):
    return (f"operating point u0 {opts['u0']:g} counts, step to it {opts['precondition']:g} s; "
            f"relay amplitude {opts['amplitude']:g} counts, bias {opts['bias']:g} counts, "
            f"FO-integrator order {opts['alpha']:g}, hysteresis {opts['hysteresis_fraction']:g} "
            f"|K| amplitude (at least 0.25 degC), at most {opts['t_max']:g} s per relay"
            + (f"; an element whose |K| amplitude is below {opts['swing']:g} degC (a weak "
               f"coupling) gets the amplitude that reaches it, around a lower operating point "
               f"(the table's amplitude and operating point)" if opts.get("swing") else ""))


def _relay_segments(e, n):
    """(label, first, last sample) of the step and of the three relays in a channel's record of
    ``n`` samples: the relays' sample counts from their results, the step before them."""
    from ..identify.relay import RelayResult

    relays = [x for x in e.experiments if isinstance(x, RelayResult)]
    lens = [len(x.t) for x in relays]
    start = max(n - sum(lens), 0)
    segs = [("step(s) to the operating point", 0, start)]
    names = {"biased": "biased", "hysteresis": "hysteresis", "fo_integrator": "FO integrator",
             "ideal": "ideal relay", "integrator": "integrator"}
    for x, m in zip(relays, lens):
        segs.append((names.get(x.relay.kind, x.relay.kind), start, min(start + m, n)))
        start += m
    return segs


def _element_figure(e, path):
    plt = _plt()
    t, u, y = e.source.data()
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 4.8), sharex=True)
    a1.plot(t, u[:, e.input], lw=1)
    a1.set(ylabel=f"{_u(e.input)} (counts)",
           title=f"relay tests on {_element_label(e)}: " + ("ok" if e.success else "FAILED"))
    a2.plot(t, y[:, e.output], lw=1)
    a2.set(xlabel="device time (s)", ylabel=f"{_y(e.output)} (degC)")
    if t.size:
        for k, (label, lo, hi) in enumerate(_relay_segments(e, t.size)):
            if hi <= lo:
                continue
            for a in (a1, a2):
                a.axvspan(t[lo], t[hi - 1], color=f"C{k}", alpha=0.08)
            a2.text(0.5 * (t[lo] + t[hi - 1]), 0.04 + 0.09 * (k % 2), label,
                    transform=a2.get_xaxis_transform(), ha="center", va="bottom", fontsize=7,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    for a in (a1, a2):
        a.grid(True, alpha=0.3)
    return _save(fig, path)


def _step_horizon(ident):
    """Long enough to show the steady state: 10 time scales T^(1/alpha) of the slowest element
    (at least 120 s, at most 1200 s)."""
    scales = []
    for row in ident.elements:
        for e in row:
            p = e.parameters
            if p:
                scales.append(p["T"] ** (1.0 / p["alpha"]) + p["L"])
    return float(np.clip(10.0 * max(scales, default=12.0), 120.0, 1200.0))


def _step_figure(ident, truth, path, horizon):
    from ..timeresp import step_response

    plt = _plt()
    n, m = len(ident.outputs), len(ident.inputs)
    t = np.linspace(0.0, horizon, 600)
    fig, axes = plt.subplots(n, m, figsize=(4 * m, 3 * n), squeeze=False)
    for a in range(n):
        for b in range(m):
            ax = axes[a][b]
            e = ident.elements[a][b]
            if truth is not None:
                ax.plot(t, step_response(truth[a, b], t).outputs.reshape(-1), "k", lw=2,
                        label="emulator's true element")
            if e.model is not None:
                ax.plot(t, step_response(e.model, t).outputs.reshape(-1), "--",
                        label="identified FOPDT")
            ax.set(title=_element_label(e), xlabel="t (s)", ylabel="degC per count")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
    fig.tight_layout()
    return _save(fig, path)


def _nyquist_figure(step, path):
    plt = _plt()
    curves = step.nyquist
    n = len(curves)
    cols = min(n, 2)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.5 * cols, 4 * rows), squeeze=False)
    for k, c in enumerate(curves):
        ax = axes[k // cols][k % cols]
        if c["true"] is not None:
            ax.plot(c["true"].real, c["true"].imag, "k", lw=2, label="true element (as sensed)")
        if c["identified"] is not None:
            ax.plot(c["identified"].real, c["identified"].imag, "--", label="identified FOPDT")
        for kind, g in c["points"]:
            name = {"fo_integrator": "FO-integrator"}.get(kind, kind)
            ax.plot(g.real, g.imag, "o", ms=6, label=f"measured: {name} relay")
        ax.axhline(0, color="0.6", lw=0.6)
        ax.axvline(0, color="0.6", lw=0.6)
        ax.set(title=c["label"], xlabel="Re G (degC/count)", ylabel="Im G (degC/count)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=7)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].set_visible(False)
    fig.tight_layout()
    return _save(fig, path)


def _params_rows(ident, truth):
    from ..identify.fit import FitResult
    from ..identify.mimo import fopdt_parameters
    from ..identify.relay import RelayResult

    rows = []
    for a, r in enumerate(ident.elements):
        for b, e in enumerate(r):
            p = e.parameters or {}
            tp = (fopdt_parameters(truth[a, b]) if truth is not None else None) or {}
            x = e.experiments[-1] if e.experiments else None
            sp = x.params if isinstance(x, FitResult) and x.success else {}
            relay = next((r for r in e.experiments if isinstance(r, RelayResult)), None)
            setting = (f"{relay.relay.amplitude:g} around {relay.u0:g}" if relay is not None
                       else "-")
            rows.append([_element_label(e), _g(p.get("K")), _g(tp.get("K")), _g(p.get("T"), 3),
                         _g(sp.get("T"), 3), _g(tp.get("T"), 3), _g(p.get("alpha"), 3),
                         _g(sp.get("alpha"), 3), _g(tp.get("alpha"), 3), _g(p.get("L"), 3),
                         _g(tp.get("L"), 3), setting, "ok" if e.success else e.message])
    return rows


def report_identification(rep, step, out):
    """Section 2 from an ``IdentificationStep``; returns the figures written."""
    out = pathlib.Path(out)
    ident, truth = step.identification, step.truth
    figures = []
    rep.h2("2. Relay tests and FOPDT models of the elements")
    rep.p("Each element yi <- uj, from rest: an FOPDT fitted to the step to the operating point "
          "u0 gives the static gain K (the step's end alone is short of the steady state by the "
          "FO tail); a biased relay (Shen's ratio, eq. 3.69, reported beside it), a relay with "
          "hysteresis and the FO-integrator relay 1/s^alpha give two frequency points (exact "
          "first harmonics over whole periods); T and alpha from eqs. 3.71-3.72 and L from eq. "
          f"3.68. Settings: {_relay_text(step.relay)}; sample period {step.period:g} s. The true "
          "elements are the emulator's heating-branch models (eq. 5.14); the sensor's filter and "
          "read latency appear in the identified L. "
          + prose(ident.message, zero_based_outputs=True).rstrip(".") + ".")
    rep.table(["element", "K (degC/count)", "K true", "T (s^alpha)", "T step fit (s^alpha)",
               "T true (s^alpha)", "alpha", "alpha step fit", "alpha true", "L (s)",
               "L true (s)", "relay amplitude (counts)", "status"], _params_rows(ident, truth))
    rep.p("T and alpha of the model come from the relay points (eqs. 3.71-3.72, the "
          "dissertation's route); the step fit that gave K has its own, shown beside them as a "
          "cross-check. On a weak element whose two relay frequencies are close, they can differ.")
    s = step.sensor
    rep.p("Measured frequency points (exact first harmonics) next to the true element there"
          + (f", as the sensor sees it (its filter 1/({s['filter_tau_s']:g} s + 1) and read "
             f"latency {s['latency_s']:g} s)" if s else "") + ". " + NEGATIVE_GAIN_NOTE)
    rep.table(["element", "relay", "omega (rad/s)", "|G| (degC/count)", "arg G (deg)",
               "|G| true", "arg G true (deg)"],
              [[r[0], {"fo_integrator": "FO integrator"}.get(r[1], r[1]),
                *[_g(v) for v in r[2:]]] for r in step.points])
    if step.nyquist:
        figures.append(_nyquist_figure(step, out / "nyquist.png"))
        rep.image(figures[-1], "Nyquist plots: measured relay points, the identified FOPDT and "
                  "the true element as the sensor sees it")
    for row in ident.elements:
        for e in row:
            if e.source is not None and hasattr(e.source, "data"):
                figures.append(_element_figure(e, out / f"relay_{_y(e.output)}_{_u(e.input)}.png"))
                rep.image(figures[-1], f"The experiments on {_element_label(e)}: the step to "
                          "u0 (and to the relays' lower operating point for a weak element), "
                          "then the biased, hysteresis and FO-integrator relays (shaded)")
    if ident.model is not None:
        horizon = _step_horizon(ident)
        figures.append(_step_figure(ident, truth, out / "elements_step.png", horizon))
        rep.image(figures[-1], f"Unit-step responses over {horizon:.0f} s: identified FOPDT "
                  "elements against the emulator's true linear elements")
    return figures


# --- 3. pairing and decoupler ----------------------------------------------------------------

def _decoupled_figure(d, path):
    plt = _plt()
    n = d["P"].shape[0]
    fig, axes = plt.subplots(n, n, figsize=(4 * n, 3 * n), squeeze=False, sharex=True)
    for i in range(n):
        for j in range(n):
            ax = axes[i][j]
            ax.plot(d["time"], d["P"][i, j], "0.5", lw=1.2, label="P (no decoupler)")
            ax.plot(d["time"], d["Q"][i, j], "C0", lw=1.8, label=f"P D ({d['name']})")
            ax.set(title=f"{d['outputs'][i]} <- v{j + 1}", ylabel="degC per count")
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7)
        axes[n - 1][i].set_xlabel("t (s)")
    fig.tight_layout()
    return _save(fig, path)


def report_pairing(rep, step, out):
    """Section 3 (RGA, pairing, decoupler verdict with the decoupled step responses) from an
    ``IdentificationStep``; returns the figures written."""
    out = pathlib.Path(out)
    ident = step.identification
    figures = []
    if ident.static_rga is None:
        return figures
    rep.h2("3. Relative gain array, pairing and decoupler")
    rep.table(["", *[_u(j) for j in ident.inputs]],
              [[_y(i), *[_g(v) for v in ident.static_rga[a]]] for a, i in enumerate(ident.outputs)])
    if step.true_rga is not None:
        rep.p(f"Static RGA of the true elements: lambda11 = {_g(step.true_rga)} (identified "
              f"{_g(ident.static_rga[0, 0])}).")
    pairs = ", ".join(f"{_y(ident.outputs[i])} with {_u(ident.inputs[j])}"
                      for i, j in ident.pairing.pairs)
    rep.p(f"Pairing: {pairs} ({ident.pairing.message}).")
    if ident.omega is not None:
        plt = _plt()
        fig, ax = plt.subplots(figsize=(6, 3.5))
        ax.semilogx(ident.omega, np.abs(ident.frequency_rga[0, 0]), label="identified")
        if step.true_frequency_rga is not None:
            ax.semilogx(ident.omega, np.abs(step.true_frequency_rga), "k--", label="true")
        ax.set(xlabel="omega (rad/s)", ylabel="|lambda11(j omega)|",
               title="frequency-dependent RGA")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        figures.append(_save(fig, out / "rga.png"))
        rep.image(figures[-1], "Frequency-dependent RGA lambda11(j omega)")
    if step.decouplers:
        rows = [[name, v["proper"], v["causal"], prose(v["message"])] for name, v in
                step.decouplers.items()]
        rep.table(["decoupler", "properness (eq. 4.16)", "causality", "message"], rows)
        rep.p("Eq. 4.16 needs the relative order of -P12/P11 and -P21/P22 to be >= 0: identified "
              "orders that differ by a few thousandths can make the simplified decoupler "
              "improper, where the true elements (equal orders) give a proper one.")
    d = step.decoupled
    if d is not None:
        rep.p(f"The decoupler the FO-PI runs behind: {prose(d['note'])}"
              + (", proper always" if d["name"] == "static" else "") + ". Its elements:")
        rep.table(["", "v1", "v2"], [[_u(ident.inputs[i]), *d["elements"][i]] for i in range(2)])
        figures.append(_decoupled_figure(d, out / "decoupled_step.png"))
        rep.image(figures[-1], "Open-loop unit-step responses of the process P and of the "
                  "decoupled process P D: the off-diagonal responses of P D are what the "
                  "decoupler leaves")
    return figures


# --- 4. validation ---------------------------------------------------------------------------

def report_validation(rep, val, out):
    """Section 4 from a ``ValidationResult``; returns the figures written."""
    rep.h2("4. Validation on a fresh record")
    rep.p("The identified model driven by the inputs the device applied during a fresh "
          "experiment (not used for the identification), against the measured outputs; fit = "
          "100 (1 - ||y - y_hat|| / ||y - mean(y)||) per output (100: perfect, 0: no better "
          f"than the mean). {val.message}.")
    rep.table(["output", "fit (%)", "rms error (degC)", "rest (degC)"],
              [[name, _g(val.fit[i], 3),
                _g(np.sqrt(np.mean((val.measured[:, i] - val.predicted[:, i]) ** 2)), 3),
                _g(val.rest_c[i])] for i, name in enumerate(val.output_labels)])
    plt = _plt()
    p = len(val.output_labels)
    fig, axes = plt.subplots(p + 1, 1, figsize=(8, 2.4 * (p + 1)), sharex=True)
    for i in range(p):
        axes[i].plot(val.time, val.measured[:, i], lw=1, label="measured")
        axes[i].plot(val.time, val.predicted[:, i], "--", lw=1.4, label="identified model")
        axes[i].set(ylabel=f"{val.output_labels[i]} (degC)",
                    title=f"{val.output_labels[i]}: fit {_g(val.fit[i], 3)} %")
        axes[i].legend(fontsize=7)
    for j, name in enumerate(val.input_labels):
        axes[p].step(val.time, val.inputs[:, j], where="post", lw=1, label=name)
    axes[p].set(ylabel="counts", xlabel="device time (s)")
    axes[p].legend(fontsize=7)
    for a in axes:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    f = _save(fig, pathlib.Path(out) / "validation.png")
    rep.image(f, "Validation: measured and predicted outputs, and the inputs applied")
    return [f]


# --- 5. design -------------------------------------------------------------------------------

def report_design(rep, design, out):
    """Section 5 from a ``DesignResult``; returns the figures written."""
    rep.h2("5. Controller design from the identified model")
    rep.p(f"Ts {design.Ts:g} s. {prose(design.message)}.")
    for d in design.designs.values():
        rep.table([f"{d.name}", "parameters"], [[a, prose(b)] for a, b in d.parameters])
        if d.achieved:
            rep.table([f"{d.name}: achieved", "value"], [list(r) for r in d.achieved])
    figures = []
    dd = design.decentralized
    if dd is not None and dd.loop is not None:
        try:
            ax = dd.plot()
            figures.append(_save(ax[0][0].figure, pathlib.Path(out) / "design_fopi_step.png"))
            rep.image(figures[-1], "FO-PI design: the predicted closed-loop step matrix on the "
                      "identified model with the decoupler")
        except ValueError as err:
            rep.p(f"The FO-PI loop's step matrix could not be computed: {err}.")
    return figures


# --- 6. closed-loop runs ---------------------------------------------------------------------

METRICS_HEADER = ["controller", "loop", "IAE (degC s)", "overshoot (%)", "settling 2 % (s)",
                  "settling after change (s)", "load peak dev. (degC)", "peak abs(u) (counts)",
                  "time at saturation (s)", "deadline misses", "jitter rms (ms)",
                  "solve median / max (ms)"]


def metrics_rows(runs):
    """The metrics table's rows (strings), one per controller and loop."""
    rows = []
    def seg(r, phase, i, what):
        row = r.segments.get(phase)
        return "-" if row is None else _g(getattr(row[i], what), 3)

    for r in runs.runs:
        for i, name in enumerate(runs.output_labels):
            solve = ("-" if not math.isfinite(r.solve_median) else
                     f"{1e3 * r.solve_median:.2f} / {1e3 * r.solve_max:.2f}")
            rows.append([r.name, name, _g(r.iae[i], 4), seg(r, "step", i, "overshoot"),
                         seg(r, "step", i, "settling_time"),
                         seg(r, "set-point change", i, "settling_time"),
                         seg(r, "load", i, "peak_deviation"),
                         _g(r.peak_input, 4), _g(r.saturated_time[i], 3),
                         str(r.missed + r.overruns),
                         "-" if not math.isfinite(r.jitter_rms) else f"{1e3 * r.jitter_rms:.2f}",
                         solve])
    return rows


def metrics_markdown(runs):
    """The metrics table as Markdown."""
    lines = ["| " + " | ".join(METRICS_HEADER) + " |", "|" + "---|" * len(METRICS_HEADER)]
    lines += ["| " + " | ".join(row) + " |" for row in metrics_rows(runs)]
    return "\n".join(lines)


def _runs_figure(runs, path):
    plt = _plt()
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharex=True)
    for k, r in enumerate(runs.runs):
        run = r.run
        for i in range(2):
            axes[0, i].plot(run.time, run.outputs[:, i], lw=1.1, color=f"C{k}", label=r.name)
            axes[1, i].step(run.time, run.inputs[:, i], where="post", lw=0.9, color=f"C{k}",
                            label=r.name)
    if runs.runs:
        run = runs.runs[0].run
        for i in range(2):
            axes[0, i].plot(run.time, run.reference[:, i], "k--", lw=1, label="reference")
    sc = runs.scenario
    for i in range(2):
        axes[0, i].set(title=f"output {runs.output_labels[i]}", ylabel="degC")
        axes[1, i].set(title=f"input {runs.input_labels[i]}", ylabel="PWM counts",
                       xlabel="time (s)")
        for a in axes[:, i]:
            for _, start, _ in sc.segments()[1:]:
                a.axvline(start, color="0.5", lw=0.7, ls=":")
            a.grid(True, alpha=0.3)
        axes[0, i].legend(fontsize=7)
    fig.suptitle("closed loop on the platform: set-point steps, a set-point change, a load "
                 "disturbance")
    fig.tight_layout()
    return _save(fig, path)


def report_runs(rep, runs, out):
    """Section 6 (the closed-loop runs, metrics, verdict) from a ``RunsResult``; returns the
    figures written."""
    sc = runs.scenario
    rep.h2("6. Closed-loop runs on the platform")
    load = ", ".join(f"{v:+g} counts on {runs.input_labels[j]}" for j, v in enumerate(sc.load)
                     if v != 0)
    rep.p("Through the serial protocol at the design's sampling time"
          + (f" ({runs.where})" if runs.where else "") + ". From rest, set points "
          f"{sc.reference[0]:g} / {sc.reference[1]:g} degC ({runs.output_labels[0]} / "
          f"{runs.output_labels[1]}, section 5.6's references), at {sc.change_at:g} s a change "
          f"to {sc.change_to[0]:g} / {sc.change_to[1]:g} degC, at {sc.load_at:g} s an input "
          f"load of {load or 'nothing'} (less heat pumped, as a fan on the plate; the "
          f"controller does not see it), {sc.duration:g} s per controller, then the outputs off "
          f"for {sc.rest:g} s before the next. {runs.message}.")
    figures = [_runs_figure(runs, pathlib.Path(out) / "closed_loop.png")]
    rep.image(figures[-1], "Outputs (references dashed) and inputs of every controller on "
              "shared axes; dotted: the set-point change and the load")
    rep.p("Metrics on a 2 s centred moving average of the readings. IAE over the whole run; "
          "overshoot and settling time (to 2 % of the step) on the first step; settling after "
          "the set-point change; the largest deviation after the load; time at saturation per "
          "input (u1 for the first loop's row, u2 for the second's); deadline misses are the "
          "host loop's dropped and late ticks; solve time per step for the MPCs.")
    rep.table(METRICS_HEADER, metrics_rows(runs))
    for r in runs.runs:
        rep.p(prose(r.message) + ".")
    key, text = winner(runs.runs)
    rep.h2("7. Verdict")
    rep.p(text)
    return figures


def report_link(rep, link):
    """The link section from a ``LinkStep``."""
    st = link.stats
    rep.h2("Link")
    counters = ", ".join(f"{k.replace('_', ' ')} {st[k]}" for k in
                         ("frames_sent", "frames_received", "crc_errors", "retries", "timeouts")
                         if k in st)
    if link.lockstep:
        errors = ", ".join(f"{k.replace('_', ' ')} {st[k]}" for k in
                           ("crc_errors", "retries", "timeouts") if k in st)
        rep.p(f"{link.device_seconds:.0f} s of device time, the emulator in lockstep with the "
              f"host (the host's wall time, frame counts and link latencies are left out here, "
              f"so that the report is the same on every machine but for the MPC solve times). "
              f"Link errors: {errors}.")
        return []
    rep.p(f"{link.device_seconds:.0f} s of device time in {link.wall_seconds:.1f} s wall. Link "
          f"counters: {counters}"
          + (f"; SET_AND_READ latency median {st['latency_median_ms']:.3f} ms, p99 "
             f"{st['latency_p99_ms']:.3f} ms" if "latency_median_ms" in st else "") + ".")
    return []
