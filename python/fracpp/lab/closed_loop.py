"""Closed-loop runs of the designed controllers on the Peltier platform (dissertation section
5.6's scenario, extended by a set-point change and a load disturbance).

Every controller runs through the serial protocol at ``Ts = 0.2`` s in the one 2 x 2 loop of
the study (:func:`fracpp.lab.run_study_loop` on a :class:`~fracpp.lab.BoardPlatform`, every
sample in the :class:`~fracpp.lab.Historian`): from rest, set-point steps to
``[26, 29]`` degC (section 5.6's references), then a set-point change, then a load
disturbance, and the outputs off for ``rest`` device seconds between controllers so that the
plate relaxes back towards ambient before the next one.

The load disturbance is an input load: ``load`` PWM counts added at the plant's input to what
the controller asks for (a change of the heat pumped by a Peltier, as a fan on its plate would
make), which the controller does not see; the emulator itself has no such knob (its faults,
``fracpp.lab.emulator.FAULT_KEYS``, are link and sensor faults), and this one works on a real
board the same way.
"""
from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import numpy as np

from .design import CONTROLLERS
from .mpc_study import (REFERENCE_C, SENSORS, TS, U_LIMIT, BoardPlatform, _moving_average,
                        run_study_loop, step_metrics)

__all__ = ["Scenario", "SegmentMetrics", "ClosedLoopRun", "RunsResult", "run_closed_loop",
           "run_controllers", "winner"]


@dataclass
class Scenario:
    """The closed-loop test: a step, a set-point change and a load disturbance.

    Attributes
    ----------
    reference : (float, float)
        First set points (degC), from rest.
    change_at : float
        Seconds after the start when the set points become ``change_to`` (``inf``: never).
    change_to : (float, float)
    load_at : float
        Seconds after the start when the input load ``load`` starts, held to the end
        (``inf``: never).
    load : (float, float)
        PWM counts added to u1, u2 (> 0: less heating in the heating branch).
    duration : float
        Seconds of control.
    baseline : float
        Seconds at rest before (the rest temperatures).
    rest : float
        Seconds with the outputs off after the run (the plate relaxes).
    """

    reference: tuple = REFERENCE_C
    change_at: float = 120.0
    change_to: tuple = (28.0, 27.0)
    load_at: float = 240.0
    load: tuple = (30.0, 0.0)
    duration: float = 360.0
    baseline: float = 4.0
    rest: float = 400.0

    def __post_init__(self):
        if not (self.duration > 0 and 0 < self.change_at <= self.load_at):
            raise ValueError(f"the scenario needs duration > 0 and 0 < change_at <= load_at "
                             f"(inf: never), got {self.duration}, {self.change_at}, "
                             f"{self.load_at}")
        if self.baseline <= 0 or self.rest < 0:
            raise ValueError(f"baseline must be > 0 and rest >= 0, got {self.baseline}, "
                             f"{self.rest}")

    def reference_at(self, t):
        """The set points (2,) at ``t`` s after the start."""
        return np.asarray(self.change_to if t >= self.change_at else self.reference, dtype=float)

    def load_at_time(self, t):
        """The input load (2,) at ``t`` s after the start (counts)."""
        return np.asarray(self.load if t >= self.load_at else (0.0, 0.0), dtype=float)

    def segments(self):
        """(name, start, end) of the phases within the duration: "step", then "set-point
        change" and "load" when they happen."""
        end = float(self.duration)
        segs = [("step", 0.0, min(self.change_at, end))]
        if self.change_at < end:
            segs.append(("set-point change", float(self.change_at), min(self.load_at, end)))
        if self.load_at < end:
            segs.append(("load", float(self.load_at), end))
        return segs


@dataclass
class SegmentMetrics:
    """Figures of one loop over one phase of the scenario.

    ``iae`` degC s; ``overshoot`` % of the step and ``settling_time`` s (2 % of the step,
    :func:`fracpp.lab.step_metrics`) for the set-point phases, NaN for the load phase;
    ``peak_deviation`` degC, the largest ``|y - r|`` after the phase's first 2 s (the load
    phase's dip); ``final_error`` degC, mean ``y - r`` over the phase's last 10 s.
    """

    iae: float
    overshoot: float
    settling_time: float
    peak_deviation: float
    final_error: float


@dataclass
class ClosedLoopRun:
    """One controller's run (:func:`run_closed_loop`).

    Attributes
    ----------
    key, name : str
    success : bool
        The run completed (no fault, no exception).
    message : str
    run : StudyRun
        Time, references, outputs, inputs, solve times (the study loop's record).
    segments : dict str -> list of SegmentMetrics
        ``segments[phase][loop]``, phases named as :meth:`Scenario.segments`.
    iae : ndarray (2,)
        IAE per loop over the whole run (degC s).
    peak_input : float
        ``max |u|`` applied (counts).
    saturated_time : ndarray (2,)
        Seconds at the output limit per input.
    missed, overruns : int
        Deadline misses of the host loop (ticks dropped / late by a period or more).
    jitter_rms, jitter_max : float
        Lateness of the ticks (s, device time).
    solve_median, solve_max : float
        Controller solve time per step (s; NaN for controllers that report none).
    path : pathlib.Path or None
        The Historian's CSV.
    """

    key: str
    name: str
    success: bool
    message: str
    run: object
    segments: dict = field(default_factory=dict)
    iae: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    peak_input: float = math.nan
    saturated_time: np.ndarray = field(default_factory=lambda: np.full(2, np.nan))
    missed: int = 0
    overruns: int = 0
    jitter_rms: float = math.nan
    jitter_max: float = math.nan
    solve_median: float = math.nan
    solve_max: float = math.nan
    path: object = None


@dataclass
class RunsResult:
    """All controllers' runs (:func:`run_controllers`), the scenario, and where they ran (the
    emulator's command or the port, and the device time factor)."""

    success: bool
    message: str
    scenario: Scenario
    runs: list
    output_labels: list
    input_labels: list
    where: str = ""


class _TickPlatform(BoardPlatform):
    """:class:`BoardPlatform` that reports every ``every`` ticks to ``progress(k)``."""

    def __init__(self, *args, progress=None, every=250, live=None, **kwargs):
        super().__init__(*args, **kwargs)
        self._progress = progress
        self._every = int(every)
        self._k = 0
        self._live = live

    def exchange(self, u):
        self._k += 1
        if self._progress is not None and self._k % self._every == 0:
            self._progress(self._k)
        out = super().exchange(u)
        if self._live is not None:
            self._live.update(self.samples[-1], u)
        return out


def _segment_metrics(t, y, r, y_start, load, period):
    # samples without a good reading (NaN) are left out, not taken as a temperature
    on = (t >= 0) & np.isfinite(y)
    t, y, r = t[on], y[on], r[on]
    if t.size < 2:
        return SegmentMetrics(math.nan, math.nan, math.nan, math.nan, math.nan)
    iae = float(np.sum(np.abs(y - r)) * period)
    after = t >= t[0] + 2.0
    peak = float(np.max(np.abs(y[after] - r[after]))) if np.any(after) else math.nan
    last = t >= t[-1] - 10.0
    final = float(np.mean(y[last] - r[last]))
    if load or r[0] == y_start:
        return SegmentMetrics(iae, math.nan, math.nan, peak, final)
    m = step_metrics(t - t[0], y, float(r[0]), float(y_start))
    return SegmentMetrics(iae, m.overshoot, m.settling_time, peak, final)


def _analyse(run, scenario, period, smooth=2.0):
    """Segment metrics, IAE, saturation and solve statistics of a StudyRun."""
    t = run.time
    on = t >= 0
    width = int(round(smooth / period))
    y = np.stack([_moving_average(run.outputs[:, i], width) for i in range(2)], axis=1)
    segs = {}
    for name, a, b in scenario.segments():
        sl = (t >= a) & (t < b)
        row = []
        for i in range(2):
            if np.count_nonzero(sl) < 10:
                row.append(SegmentMetrics(*(math.nan,) * 5))
                continue
            y_start = float(run.baseline_c[i] if name == "step" else scenario.reference[i])
            row.append(_segment_metrics(t[sl] - a, y[sl, i], run.reference[sl, i], y_start,
                                        name == "load", period))
        segs[name] = row
    err = np.abs(y[on] - run.reference[on])
    iae = np.sum(err, axis=0) * period
    u = np.abs(run.inputs[on])
    sat = np.sum(u >= U_LIMIT - 0.5, axis=0) * period
    med, _, mx = run.solve_stats()
    return segs, iae, float(np.max(u)) if u.size else math.nan, sat, med, mx


def run_closed_loop(board, design, scenario=None, period=TS, sensors=SENSORS, out=None,
                    progress=None, live=None):
    """Run one designed controller on the board through the scenario.

    Parameters
    ----------
    board : Board
    design : ControllerDesign
        From :func:`fracpp.lab.design_controllers`.
    scenario : Scenario, optional
    period : float
        The loop's sampling time (device s); the design's ``Ts``.
    sensors : (int, int)
        The outputs (0-based sensor indices; default 0 and 3, on the two Peltiers).
    out : path, optional
        Folder for the Historian's CSV (every sample, kept when a fault ends the run).
    progress : callable(str), optional
    live : :class:`~fracpp.lab.LivePlot`, optional
        Updated with every sample.

    Returns
    -------
    ClosedLoopRun
    """
    scenario = Scenario() if scenario is None else scenario
    say = progress or (lambda text: None)
    n_total = int(round((scenario.baseline + scenario.duration) / period))

    def tick(k):
        say(f"controller {design.name}: {k * period:.0f} of {n_total * period:.0f} s")

    rec = (contextlib.nullcontext(None) if out is None else
           board.historian(out, f"closed_loop_{design.key}", controller=design.name,
                           reference=list(scenario.reference), period=period))
    with rec as h:
        platform = _TickPlatform(board, period, historian=h, sensors=sensors, progress=tick,
                                 every=max(int(round(60.0 / period)), 1), live=live)
        run = run_study_loop(platform, design.controller, design.name,
                             reference=scenario.reference_at, duration=scenario.duration,
                             baseline=scenario.baseline, period=period,
                             load=scenario.load_at_time)
        path = None if h is None else h.path
    st = platform.loop.stats()
    res = ClosedLoopRun(design.key, design.name, bool(run.success), run.message, run,
                        missed=int(st.missed), overruns=int(st.overruns),
                        jitter_rms=float(st.jitter_rms), jitter_max=float(st.jitter_max),
                        path=path)
    if np.count_nonzero(run.time >= 0) >= 10:
        (res.segments, res.iae, res.peak_input, res.saturated_time, res.solve_median,
         res.solve_max) = _analyse(run, scenario, period)
    return res


def run_controllers(board, design, scenario=None, keys=tuple(CONTROLLERS), period=None,
                    sensors=SENSORS, out=None, progress=None):
    """Run every designed controller in turn, the outputs off for ``scenario.rest`` device
    seconds after each (the plate relaxes towards ambient before the next one).

    Parameters
    ----------
    board : Board
    design : DesignResult
    scenario : Scenario, optional
    keys : sequence of str
        Which controllers ("fopi", "pi", "mpc", "impc"), in this order.
    period : float, optional
        Default the design's ``Ts``.

    Returns
    -------
    RunsResult
    """
    scenario = Scenario() if scenario is None else scenario
    period = float(design.Ts if period is None else period)
    say = progress or (lambda text: None)
    unknown = [k for k in keys if k not in design.designs]
    if unknown:
        raise ValueError(f"keys must be among {list(design.designs)}, got {unknown}")
    runs = []
    for n, key in enumerate(keys):
        say(f"controller {n + 1}/{len(keys)}: {design.designs[key].name}")
        runs.append(run_closed_loop(board, design.designs[key], scenario, period, sensors, out,
                                    progress))
        if scenario.rest > 0:
            say(f"outputs off for {scenario.rest:g} s (the plate relaxes)")
            board.safe()
            board.wait(scenario.rest)
    ok = all(r.success for r in runs)
    failed = [r.name for r in runs if not r.success]
    msg = (f"{len(runs)} closed-loop runs at Ts {period:g} s" if ok else
           f"runs that did not complete: {', '.join(failed)}")
    where = f"{board.metadata()['emulator'] or board.port}, device time factor x{board.speed:g}"
    return RunsResult(ok, msg, scenario, runs, [f"y{k + 1}" for k in sensors],
                      ["u1", "u2"], where)


def winner(runs, tolerance=0.2):
    """The controller that wins the comparison, and why, from the metrics alone.

    A run qualifies when it completed and every loop ended each set-point phase within
    ``tolerance`` degC of its reference (``final_error``); among those, the lowest total IAE
    (both loops, whole run) wins. Returns ``(key or None, text)``.
    """
    qualified, out = [], []
    for r in runs:
        if not r.success or not r.segments:
            out.append(f"{r.name} did not complete")
            continue
        errs = [abs(m.final_error) for name, row in r.segments.items() if name != "load"
                for m in row]
        if not all(e <= tolerance for e in errs):
            out.append(f"{r.name} did not reach its set points (final error up to "
                       f"{max(errs):.2f} degC)")
            continue
        qualified.append(r)
    if not qualified:
        return None, "No controller reached its set points: " + "; ".join(out) + "."
    qualified.sort(key=lambda r: float(np.sum(r.iae)))
    best = qualified[0]
    text = (f"{best.name} wins: the lowest total IAE, {np.sum(best.iae):.1f} degC s over both "
            f"loops")
    if len(qualified) > 1:
        nxt = qualified[1]
        text += (f", {100 * (1 - np.sum(best.iae) / np.sum(nxt.iae)):.0f} % below the next, "
                 f"{nxt.name} ({np.sum(nxt.iae):.1f} degC s)")
    first = best.segments["step"]
    os1 = max(m.overshoot for m in first)
    ts1 = max(m.settling_time for m in first)
    text += f". On the first step its largest overshoot is {os1:.1f} % and " + (
        f"both loops settle to 2 % within {ts1:.0f} s" if math.isfinite(ts1) else
        "a loop does not settle to 2 % within the phase")
    if "load" in best.segments:
        dip = max(m.peak_deviation for m in best.segments["load"])
        text += f"; after the load its largest deviation is {dip:.2f} degC"
    if math.isfinite(best.solve_max):
        text += f"; its solve time per step is at most {1e3 * best.solve_max:.1f} ms"
    text += "."
    if out:
        text += " Not ranked: " + "; ".join(out) + "."
    return best.key, text
