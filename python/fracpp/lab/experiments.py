"""Experiment templates on the Peltier board (or emulator): ambient/steady-state check, open-loop
step, stair and PRBS tests, and relay tests through the live device loop.

Every template records every sample through a :class:`~fracpp.lab.Historian` when ``out`` is
given, zeroes the outputs and disarms at the end (also on a fault or Ctrl-C), and returns an
:class:`ExperimentResult` with ``success`` and ``message``. A device fault during a run raises
``PeltierFaultError`` (with ``fault_bits``) after the data recorded so far is on disk.
"""
from __future__ import annotations

import contextlib
import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from ..identify.inputs import prbs
from .loop import LoopStats

__all__ = ["ExperimentResult", "OutputClippedWarning", "run_open_loop", "ambient_check",
           "step_test", "stair_test", "prbs_test", "prbs_sequence", "relay_test",
           "MIN_VERDICT_SAMPLES", "MAX_SAMPLES"]

#: Fewest samples per sensor on which :func:`ambient_check` gives a verdict (fewer: a failure).
MIN_VERDICT_SAMPLES = 10
#: Most rows (samples) an experiment may plan: beyond it a duration or period is a typo.
MAX_SAMPLES = 10_000_000


class OutputClippedWarning(UserWarning):
    """The device applied another value than the experiment asked for (an output limit, the slew
    limit, an interlock or an expired lease): the figures are computed with the applied value."""


def _finite(value, name, unit=""):
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number{unit and ' (' + unit + ')'}, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite{unit and ' (' + unit + ')'}, got {v}")
    return v


def _positive(value, name, unit="device s"):
    v = _finite(value, name, unit)
    if not v > 0:
        raise ValueError(f"{name} must be > 0 ({unit}), got {v:g}")
    return v


def _nonnegative(value, name, unit="device s"):
    v = _finite(value, name, unit)
    if v < 0:
        raise ValueError(f"{name} must be >= 0 ({unit}), got {v:g}")
    return v


def _rows(duration, period, name, minimum):
    """Samples of ``duration`` at ``period``: at least ``minimum`` and at most MAX_SAMPLES."""
    n = int(round(duration / period))
    if n < minimum:
        raise ValueError(f"{name} must be at least {minimum} period{'s' if minimum > 1 else ''} "
                         f"({minimum * period:g} device s at period {period:g}), got {duration:g}")
    if n > MAX_SAMPLES:
        raise ValueError(f"{name} / period must be <= {MAX_SAMPLES} samples, got {duration:g} / "
                         f"{period:g}")
    return n


def _channel_index(value, name="input"):
    if value not in (0, 1) or isinstance(value, bool):
        raise ValueError(f"{name} must be 0 or 1 (u1, u2), got {value!r}")
    return int(value)


def _counts(value, board, name):
    """A PWM value within the board's output limit (the device cannot apply more)."""
    v = _finite(value, name, "PWM counts")
    lim = int(getattr(board, "output_limit", 255))
    if abs(v) > lim:
        raise ValueError(f"{name} must be within the output limit [-{lim}, {lim}] PWM counts, "
                         f"got {v:g}")
    return v


def _warn_if_clipped(what, wanted, applied):
    """Warn (OutputClippedWarning) when the applied value differs from the rounded request."""
    if not np.isfinite(applied) or abs(applied - round(wanted)) > 0.5:
        warnings.warn(f"{what}: asked for {wanted:g} PWM counts, the device applied {applied:g} "
                      "(output limit, slew limit, interlock or expired lease); figures use the "
                      "applied value", OutputClippedWarning, stacklevel=3)


@dataclass
class ExperimentResult:
    """The record of one experiment.

    Attributes
    ----------
    name : str
    success : bool
    message : str
    time : ndarray (N,)
        Device seconds from the first sample.
    commanded, applied : ndarray (N, 2)
        Outputs the host asked for / the device applied (PWM counts).
    outputs : ndarray (N, 4)
        Object temperatures of the four sensors (degC).
    path : pathlib.Path or None
        The CSV record.
    loop : LoopStats or None
        Timing of the host loop.
    details : dict
        Template-specific figures (gains, drifts, the relay result, ...).
    """

    name: str
    success: bool
    message: str
    time: np.ndarray
    commanded: np.ndarray
    applied: np.ndarray
    outputs: np.ndarray
    path: object = None
    loop: LoopStats | None = None
    details: dict = field(default_factory=dict)

    def __iter__(self):
        return iter((self.time, self.outputs))

    def plot(self, ax=None, title=None):
        """Inputs (top) and the four temperatures (bottom); returns the two axes."""
        from .plotting import plot_record

        return plot_record(self.time, self.commanded, self.applied, self.outputs, ax=ax,
                           title=title or self.name)

    def save_png(self, path, title=None):
        """Write the figure as a PNG (matplotlib Agg; works headless). Returns the path."""
        from .plotting import save_figure

        axes = self.plot(title=title)
        return save_figure(axes[0].figure, path)


def _arrays(samples, commanded):
    if not samples:
        return np.zeros(0), np.zeros((0, 2)), np.zeros((0, 2)), np.zeros((0, 4))
    t0 = int(samples[0].device_time_ms)
    t = np.array([(int(s.device_time_ms) - t0) / 1000.0 for s in samples])
    applied = np.array([tuple(s.applied) for s in samples], dtype=float)
    y = np.array([np.asarray(s.object_c, dtype=float) for s in samples])
    return t, np.asarray(commanded, dtype=float).reshape(-1, 2), applied, y


@contextlib.contextmanager
def _recording(board, out, name, params):
    if out is None:
        yield None
        return
    with board.historian(out, name, template=name, **params) as h:
        yield h


def run_open_loop(board, inputs, period=0.5, name="open_loop", out=None, arm=True,
                  overrun="skip", progress=None, live=None, **params):
    """Apply an input sequence, one row per period, and record a sample at every tick.

    Parameters
    ----------
    board : Board
    inputs : array_like (N, 2)
        u1, u2 per period (PWM counts).
    period : float
        Device seconds per row.
    out : path, optional
        Folder for the CSV record.
    arm : bool
        Arm before the run (outputs stay 0 while disarmed).
    overrun : loop policy (see :class:`~fracpp.lab.RealTimeLoop`); rows of skipped ticks are
        not applied.
    progress : callable(k, N), optional
    live : :class:`~fracpp.lab.plotting.LivePlot`, optional

    Returns
    -------
    (samples, commanded, LoopStats, path)
    """
    period = _positive(period, "period")
    u = np.asarray(inputs, dtype=float)
    if u.ndim != 2 or u.shape[1] != 2 or u.shape[0] < 1:
        raise ValueError(f"inputs must have shape (N >= 1, 2), got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("inputs must be finite")
    lim = int(getattr(board, "output_limit", 255))
    if np.any(np.abs(u) > lim):
        raise ValueError(f"inputs must be within the output limit [-{lim}, {lim}] PWM counts, "
                         f"got {np.max(np.abs(u)):g}")
    lease = board.lease_for(period)
    samples, commanded = [], []
    loop = board.loop(period, overrun=overrun, ticks=u.shape[0])
    path = None
    try:
        with _recording(board, out, name, dict(period=period, rows=int(u.shape[0]), **params)) as h:
            path = None if h is None else h.path
            if arm:
                board.arm()
            for k in loop:
                s = board.set_and_read(u[k, 0], u[k, 1], lease)
                samples.append(s)
                commanded.append(u[k])
                if h is not None:
                    h.record(s, u_cmd=board._u(*u[k]), tag=name)
                if progress is not None:
                    progress(k + 1, u.shape[0])
                if live is not None:
                    live.update(s, u[k])
    finally:
        board.safe()
    return samples, np.asarray(commanded).reshape(-1, 2), loop.stats(), path


def ambient_check(board, duration=30.0, period=0.5, drift_tolerance=0.2, out=None,
                  progress=None):
    """Steady-state check with the outputs off: mean, drift and noise of every sensor.

    Parameters
    ----------
    duration, period : float
        Device seconds.
    drift_tolerance : float
        Largest acceptable drift (degC per minute, least-squares slope) for "steady".

    Returns
    -------
    ExperimentResult
        ``success`` when every sensor reads without error flags and no drift exceeds the
        tolerance by more than three standard errors of the fitted slope; a sensor with fewer
        than :data:`MIN_VERDICT_SAMPLES` good readings gives no verdict (a failure); ``details``:
        ``mean_c``, ``drift_c_per_min`` (with ``drift_se``), ``noise_c`` (residual std) per
        sensor, ``ambient_c`` (mean of the sensors' ambient readings).
    """
    period = _positive(period, "period")
    duration = _positive(duration, "duration")
    drift_tolerance = _positive(drift_tolerance, "drift_tolerance", "degC/min")
    n = _rows(duration, period, "duration", 1)
    samples, cmd, stats, path = run_open_loop(board, np.zeros((n, 2)), period, name="ambient",
                                              out=out, arm=False, progress=progress,
                                              duration=duration, drift_tolerance=drift_tolerance)
    t, cmd, applied, y = _arrays(samples, cmd)
    # Samples whose sensor flag lacks "ok" (no reading yet, a failed read, stale) are left out
    # of that sensor's statistics; more than 5 % of them fails the check.
    good = _readings_ok(samples)
    mean = np.full(4, np.nan)
    drift = np.full(4, np.nan)
    se = np.full(4, np.inf)
    noise = np.full(4, np.nan)
    n_good = good.sum(axis=0)
    for i in range(4):
        ti, yi = t[good[:, i]] / 60.0, y[good[:, i], i]
        if ti.size < max(MIN_VERDICT_SAMPLES, 3):
            continue
        A = np.column_stack([np.ones_like(ti), ti])
        coef, *_ = np.linalg.lstsq(A, yi, rcond=None)
        resid = yi - A @ coef
        mean[i], drift[i], noise[i] = yi.mean(), coef[1], resid.std()
        # standard error of the least-squares slope: a drift counts only when it exceeds the
        # tolerance by three of them (a short check on noisy sensors cannot tell more)
        sxx = float(np.sum((ti - ti.mean()) ** 2))
        se[i] = np.sqrt(np.sum(resid**2) / (ti.size - 2) / sxx) if sxx > 0 else np.inf
    amb = np.array([np.asarray(s.ambient_c, dtype=float) for s in samples]).mean(axis=0)
    few = [i for i in range(4) if n_good[i] < MIN_VERDICT_SAMPLES]
    flags_bad = [i for i in range(4) if i not in few
                 and (np.mean(~good[:, i]) > 0.05 or not np.isfinite(drift[i]))]
    drifting = [i for i in range(4) if abs(drift[i]) > drift_tolerance + 3 * se[i]]
    ok = not drifting and not flags_bad and not few
    if ok:
        msg = (f"steady: drift at most {np.max(np.abs(drift)):.3f} degC/min "
               f"(tolerance {drift_tolerance:g}), noise {np.max(noise):.3f} degC, "
               f"{int(np.sum(~good))} flagged readings left out")
    else:
        parts = []
        if drifting:
            parts.append("sensors " + ", ".join(f"{i} ({drift[i]:+.3f} +- {se[i]:.3f} degC/min)"
                                                for i in drifting)
                         + f" drift more than {drift_tolerance:g} degC/min")
        if flags_bad:
            parts.append(f"sensors {flags_bad} reported read errors or stale data in more than "
                         "5 % of the samples")
        if few:
            parts.append(f"too few samples for a verdict: sensors {few} have "
                         f"{', '.join(str(int(n_good[i])) for i in few)} good readings, at least "
                         f"{MIN_VERDICT_SAMPLES} are needed (duration >= "
                         f"{MIN_VERDICT_SAMPLES * period:g} device s at period {period:g})")
        msg = ("no verdict: " if few and not drifting and not flags_bad else "not steady: ") \
            + "; ".join(parts)
    return ExperimentResult("ambient", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"mean_c": mean, "drift_c_per_min": drift, "drift_se": se,
                             "noise_c": noise,
                             "ambient_c": amb})


def _masked_mean(y, rows, good):
    """Column means of ``y[rows]`` over the entries ``good`` marks (NaN for a column without)."""
    g = good[rows]
    n = g.sum(axis=0)
    total = np.where(g, y[rows], 0.0).sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(n > 0, total / np.maximum(n, 1), np.nan)


def _static_gains(t, y, t_step, good=None):
    """Baseline (before ``t_step``) and final change (the last 10 % of the step) of every column,
    over the readings ``good`` marks (all by default; NaN for a column without one)."""
    good = np.ones(y.shape, dtype=bool) if good is None else good
    before = t < t_step if np.any(t < t_step) else np.arange(t.size) == 0
    base = _masked_mean(y, before, good)
    tail = _masked_mean(y, t >= t[-1] - 0.1 * (t[-1] - t_step), good)
    return base, tail - base


def _readings_ok(samples):
    """(N, 4) mask of the readings whose sensor flag has "ok" (bit 0): not one that was never
    taken, failed or went stale (such a reading can hold -273.15 degC)."""
    return np.array([[int(s.sensor_flags[i]) & 1 == 1 for i in range(4)] for s in samples],
                    dtype=bool).reshape(-1, 4)


def step_test(board, input=0, amplitude=80.0, duration=120.0, period=0.5, pre=10.0, hold=0.0,
              out=None, progress=None, live=None):
    """Open-loop step on one Peltier (the other held at ``hold``).

    ``pre`` device seconds at the held value, then ``amplitude`` counts for ``duration`` seconds.
    ``details['gain']``: the final change of every sensor per applied count (last 10 % of the
    step averaged against the baseline, over the readings flagged "ok": one never taken, failed
    or stale is left out), a rough static gain, not a model fit;
    ``details['applied_amplitude']``: the step the device applied over that window (read back
    from every sample). When it differs from ``amplitude`` (the device clipped it, an
    interlock or an expired lease), an :class:`OutputClippedWarning` says so.

    Raises
    ------
    ValueError
        ``input`` not 0 or 1; ``period``, ``duration`` not > 0 (``duration`` at least 2 periods);
        ``pre`` < 0; ``amplitude`` 0 or outside the board's output limit; ``hold`` outside it.
    """
    input = _channel_index(input)
    period = _positive(period, "period")
    duration = _positive(duration, "duration")
    pre = _nonnegative(pre, "pre")
    amplitude = _counts(amplitude, board, "amplitude")
    if amplitude == 0:
        raise ValueError("amplitude must be nonzero (PWM counts): a gain per 0 counts is undefined")
    hold = _counts(hold, board, "hold")
    n0 = max(int(round(pre / period)), 1)
    n1 = _rows(duration, period, "duration", 2)
    u = np.zeros((n0 + n1, 2))
    u[:, 1 - input] = hold
    u[n0:, input] = amplitude
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"step_u{input + 1}", out=out, progress=progress, live=live,
        input=input, amplitude=amplitude, duration=duration, pre=pre, hold=hold)
    t, cmd, applied, y = _arrays(samples, cmd)
    t_step = t[n0] if t.size > n0 else t[-1]
    good = _readings_ok(samples) & np.isfinite(y)
    base, change = _static_gains(t, y, t_step, good)
    u_base, u_change = _static_gains(t, applied[:, [input]], t_step)
    applied_amp = float(u_change[0])
    complete = t.size == n0 + n1
    missing = [i for i in range(4) if not np.isfinite(change[i])]
    ok = complete and applied_amp != 0 and not missing
    gain = change / applied_amp if applied_amp != 0 else np.full(4, np.nan)
    msg = (f"step of {applied_amp:g} counts on u{input + 1}: final change "
           + ", ".join(f"{c:+.2f}" for c in change) + " degC")
    if not complete:
        msg = f"incomplete record ({t.size} of {n0 + n1} samples; {stats.missed} ticks skipped)"
    elif missing:
        msg = (f"sensors {missing} have no valid reading before the step or in its last 10 % "
               "(flags without 'ok': not read yet, read errors or stale)")
    elif applied_amp == 0:
        msg = (f"the device applied no step on u{input + 1} (asked for {amplitude:g} counts): "
               "no gain")
    else:
        _warn_if_clipped(f"step on u{input + 1}", amplitude, applied_amp)
        if abs(applied_amp - round(amplitude)) > 0.5:
            msg += f" (asked for {amplitude:g} counts; the device applied {applied_amp:g})"
    return ExperimentResult(f"step_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"t_step": t_step, "baseline_c": base, "gain": gain,
                             "applied_amplitude": applied_amp})


def stair_test(board, input=0, levels=(40, 80, 120, 80, 40, 0), dwell=60.0, period=0.5,
               hold=0.0, out=None, progress=None, live=None):
    """Stair input (section 3.4.2): each level of ``levels`` held for ``dwell`` device seconds.

    ``details['levels']`` and ``details['settled_c']``: the mean of every sensor over the last
    quarter of each stair, the raw material of the nonlinear gains of section 3.4;
    ``details['applied_levels']``: what the device applied there (an
    :class:`OutputClippedWarning` when it differs from the level). ValueError for a ``period``
    or ``dwell`` not > 0 (``dwell`` at least 2 periods), levels or ``hold`` outside the output
    limit.
    """
    input = _channel_index(input)
    period = _positive(period, "period")
    dwell = _positive(dwell, "dwell")
    hold = _counts(hold, board, "hold")
    levels = np.asarray(levels, dtype=float).reshape(-1)
    if levels.size < 1:
        raise ValueError("levels must not be empty")
    for v in levels:
        _counts(v, board, "levels")
    m = _rows(dwell, period, "dwell", 2)
    if levels.size * m > MAX_SAMPLES:
        raise ValueError(f"len(levels) * dwell / period must be <= {MAX_SAMPLES} samples")
    u = np.zeros((levels.size * m, 2))
    u[:, 1 - input] = hold
    u[:, input] = np.repeat(levels, m)
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"stair_u{input + 1}", out=out, progress=progress, live=live,
        input=input, levels=levels.tolist(), dwell=dwell, hold=hold)
    t, cmd, applied, y = _arrays(samples, cmd)
    settled, applied_levels = [], []
    for k in range(levels.size):
        sl = slice(k * m + (3 * m) // 4, (k + 1) * m)
        seg = y[sl]
        settled.append(seg.mean(axis=0) if seg.size else np.full(4, np.nan))
        applied_levels.append(applied[sl, input].mean() if seg.size else np.nan)
        if seg.size:
            _warn_if_clipped(f"stair {k + 1} on u{input + 1}", levels[k], applied_levels[-1])
    ok = t.size == u.shape[0]
    msg = f"{levels.size} stairs of {dwell:g} s" if ok else \
        f"incomplete record ({t.size} of {u.shape[0]} samples)"
    return ExperimentResult(f"stair_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"levels": levels, "applied_levels": np.array(applied_levels),
                             "settled_c": np.array(settled)})


def prbs_sequence(nbits=7, periods=1, seed=1):
    """A maximum-length binary sequence (+1/-1) of ``nbits`` (2..24): ``fracpp.identify.prbs``
    started at another point of its period (``seed``), length ``(2^nbits - 1) * periods``."""
    s = prbs(nbits, periods=periods)
    return np.roll(s, -(int(seed) % ((1 << int(nbits)) - 1)))


def prbs_test(board, input=0, amplitude=60.0, bias=0.0, bit_time=2.0, nbits=6, period=0.5,
              hold=0.0, seed=1, out=None, progress=None, live=None):
    """PRBS excitation ``bias +- amplitude`` on one input, one bit per ``bit_time`` device s.

    ValueError for a ``period`` or ``bit_time`` not > 0 (``bit_time`` at least one period),
    ``amplitude`` not > 0, ``bias +- amplitude`` or ``hold`` outside the output limit; an
    :class:`OutputClippedWarning` when the device applied other levels.
    """
    input = _channel_index(input)
    period = _positive(period, "period")
    bit_time = _positive(bit_time, "bit_time")
    amplitude = _positive(amplitude, "amplitude", "PWM counts")
    bias = _finite(bias, "bias", "PWM counts")
    _counts(bias + amplitude, board, "bias + amplitude")
    _counts(bias - amplitude, board, "bias - amplitude")
    hold = _counts(hold, board, "hold")
    bits = prbs_sequence(nbits, seed=seed)
    m = _rows(bit_time, period, "bit_time", 1)
    if bits.size * m > MAX_SAMPLES:
        raise ValueError(f"the PRBS must be <= {MAX_SAMPLES} samples, got {bits.size * m}")
    u = np.zeros((bits.size * m, 2))
    u[:, 1 - input] = hold
    u[:, input] = bias + amplitude * np.repeat(bits, m)
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"prbs_u{input + 1}", out=out, progress=progress, live=live,
        input=input, amplitude=amplitude, bias=bias, bit_time=bit_time, nbits=nbits, seed=seed)
    t, cmd, applied, y = _arrays(samples, cmd)
    ok = t.size == u.shape[0]
    for level in (bias + amplitude, bias - amplitude):
        at = np.round(cmd[:, input]) == round(level)
        if np.any(at):
            _warn_if_clipped(f"PRBS level on u{input + 1}", level, float(np.median(applied[at, input])))
    msg = f"PRBS of {bits.size} bits" if ok else f"incomplete record ({t.size} of {u.shape[0]})"
    return ExperimentResult(f"prbs_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"bits": bits})


class _WatchedChannel:
    """A channel as a relay source that reports every sample to ``progress(t, t_max, text)``."""

    def __init__(self, channel, progress, t_max):
        self._ch = channel
        self._progress = progress
        self._t_max = t_max
        self._switches = 0
        self._last_u = None

    dt = property(lambda self: self._ch.dt)
    time = property(lambda self: self._ch.time)
    overruns = property(lambda self: self._ch.overruns)

    def step(self, u):
        y = self._ch.step(u)
        if self._last_u is not None and u != self._last_u:
            self._switches += 1
        self._last_u = u
        self._progress(min(self._ch.time, self._t_max), self._t_max,
                       f"t {self._ch.time:.0f} of {self._t_max:g} device s, {self._switches} switches, "
                       f"y {y:.2f} degC")
        return y


def relay_test(board, relay, input=0, output=0, period=0.5, hold=0.0, out=None, name=None,
               progress=None, **relay_options):
    """A relay-feedback experiment (:func:`fracpp.identify.relay_experiment`) through the live
    device loop on one input/output channel (the other input held at ``hold``).

    ``relay_options`` go to ``relay_experiment`` (time limit, periods, ...). The relay result is
    ``details['relay']``; ``success``/``message`` are its own. ``progress(t, t_max, text)``, if
    given, is called after every sample (device seconds, the time limit, switches and output)
    and once with ``t = t_max`` at the end (the relay usually stops before the limit). ValueError for a ``period`` not
    > 0 or relay levels (``u0 + bias +- (amplitude + integral_amplitude)``) or ``hold`` outside
    the board's output limit (the device would clip them and the relay's harmonics would be
    computed for levels it never applied).
    """
    from ..identify import relay_experiment

    input = _channel_index(input)
    period = _positive(period, "period")
    hold = _counts(hold, board, "hold")
    if "t_max" in relay_options:
        _positive(relay_options["t_max"], "t_max")
    u0 = _finite(relay_options.get("u0", 0.0), "u0", "PWM counts")
    swing = float(relay.amplitude) + float(relay.integral_amplitude)
    for level in (u0 + relay.bias + swing, u0 + relay.bias - swing):
        _counts(level, board, "relay level u0 + bias +- (amplitude + integral_amplitude)")
    name = name or f"relay_u{input + 1}_y{output}"
    try:
        with _recording(board, out, name, dict(input=input, output=output, period=period,
                                               hold=hold, relay=repr(relay),
                                               options=repr(relay_options))) as h:
            board.arm()
            ch = board.channel(input=input, output=output, hold=hold, period=period, historian=h)
            t_max = float(relay_options.get("t_max", 1000.0))
            source = ch if progress is None else _WatchedChannel(ch, progress, t_max)
            res = relay_experiment(source, relay, **relay_options)
            path = None if h is None else h.path
    finally:
        board.safe()
    if progress is not None:
        progress(t_max, t_max, "done")
    t, u, y = ch.data()
    applied = np.array([tuple(s.applied) for s in ch.samples], dtype=float).reshape(-1, 2)
    msg = res.message + (f" ({ch.overruns} host overruns)" if ch.overruns else "")
    return ExperimentResult(name, bool(res.success), msg, t, u, applied, y, path, None,
                            {"relay": res, "channel": (input, output), "overruns": ch.overruns})
