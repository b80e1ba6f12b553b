"""Experiment templates on the Peltier board (or emulator): ambient/steady-state check, open-loop
step, stair and PRBS tests, and relay tests through the live device loop.

Every template records every sample through a :class:`~fracpp.lab.Historian` when ``out`` is
given, zeroes the outputs and disarms at the end (also on a fault or Ctrl-C), and returns an
:class:`ExperimentResult` with ``success`` and ``message``. A device fault during a run raises
``PeltierFaultError`` (with ``fault_bits``) after the data recorded so far is on disk.
"""
from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import numpy as np

from ..identify.inputs import prbs
from .loop import LoopStats

__all__ = ["ExperimentResult", "run_open_loop", "ambient_check", "step_test", "stair_test",
           "prbs_test", "prbs_sequence", "relay_test"]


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
    u = np.asarray(inputs, dtype=float)
    if u.ndim != 2 or u.shape[1] != 2 or u.shape[0] < 1:
        raise ValueError(f"inputs must have shape (N >= 1, 2), got {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ValueError("inputs must be finite")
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
        tolerance by more than three standard errors of the fitted slope; ``details``:
        ``mean_c``, ``drift_c_per_min`` (with ``drift_se``), ``noise_c`` (residual std) per
        sensor, ``ambient_c`` (mean of the sensors' ambient readings).
    """
    n = max(int(round(duration / period)), 3)
    samples, cmd, stats, path = run_open_loop(board, np.zeros((n, 2)), period, name="ambient",
                                              out=out, arm=False, progress=progress,
                                              duration=duration, drift_tolerance=drift_tolerance)
    t, cmd, applied, y = _arrays(samples, cmd)
    # Samples whose sensor flag lacks "ok" (no reading yet, a failed read, stale) are left out
    # of that sensor's statistics; more than 5 % of them fails the check.
    good = np.array([[int(s.sensor_flags[i]) & 1 == 1 for i in range(4)] for s in samples])
    mean = np.full(4, np.nan)
    drift = np.full(4, np.nan)
    se = np.full(4, np.inf)
    noise = np.full(4, np.nan)
    for i in range(4):
        ti, yi = t[good[:, i]] / 60.0, y[good[:, i], i]
        if ti.size < 3:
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
    flags_bad = [i for i in range(4) if np.mean(~good[:, i]) > 0.05 or not np.isfinite(drift[i])]
    drifting = [i for i in range(4) if abs(drift[i]) > drift_tolerance + 3 * se[i]]
    ok = not drifting and not flags_bad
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
        msg = "not steady: " + "; ".join(parts)
    return ExperimentResult("ambient", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"mean_c": mean, "drift_c_per_min": drift, "drift_se": se,
                             "noise_c": noise,
                             "ambient_c": amb})


def _static_gains(t, u_in, y, t_step, amplitude):
    base = y[t < t_step].mean(axis=0) if np.any(t < t_step) else y[0]
    tail = y[t >= t[-1] - 0.1 * (t[-1] - t_step)].mean(axis=0)
    return base, (tail - base) / amplitude


def step_test(board, input=0, amplitude=80.0, duration=120.0, period=0.5, pre=10.0, hold=0.0,
              out=None, progress=None, live=None):
    """Open-loop step on one Peltier (the other held at ``hold``).

    ``pre`` device seconds at the held value, then ``amplitude`` counts for ``duration`` seconds.
    ``details['gain']``: the final change of every sensor per count (last 10 % of the step
    averaged against the baseline), a rough static gain, not a model fit.
    """
    if input not in (0, 1):
        raise ValueError(f"input must be 0 or 1, got {input!r}")
    n0 = max(int(round(pre / period)), 1)
    n1 = max(int(round(duration / period)), 2)
    u = np.zeros((n0 + n1, 2))
    u[:, 1 - input] = hold
    u[n0:, input] = amplitude
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"step_u{input + 1}", out=out, progress=progress, live=live,
        input=input, amplitude=amplitude, duration=duration, pre=pre, hold=hold)
    t, cmd, applied, y = _arrays(samples, cmd)
    t_step = t[n0] if t.size > n0 else t[-1]
    base, gain = _static_gains(t, cmd[:, input], y, t_step, amplitude if amplitude else 1.0)
    ok = t.size == n0 + n1 and np.all(np.isfinite(y))
    msg = (f"step of {amplitude:g} counts on u{input + 1}: final change "
           + ", ".join(f"{g * amplitude:+.2f}" for g in gain) + " degC")
    if not ok:
        msg = f"incomplete record ({t.size} of {n0 + n1} samples; {stats.missed} ticks skipped)"
    return ExperimentResult(f"step_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"t_step": t_step, "baseline_c": base, "gain": gain})


def stair_test(board, input=0, levels=(40, 80, 120, 80, 40, 0), dwell=60.0, period=0.5,
               hold=0.0, out=None, progress=None, live=None):
    """Stair input (section 3.4.2): each level of ``levels`` held for ``dwell`` device seconds.

    ``details['levels']`` and ``details['settled_c']``: the mean of every sensor over the last
    quarter of each stair, the raw material of the nonlinear gains of section 3.4.
    """
    levels = np.asarray(levels, dtype=float).reshape(-1)
    if levels.size < 1:
        raise ValueError("levels must not be empty")
    m = max(int(round(dwell / period)), 2)
    u = np.zeros((levels.size * m, 2))
    u[:, 1 - input] = hold
    u[:, input] = np.repeat(levels, m)
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"stair_u{input + 1}", out=out, progress=progress, live=live,
        input=input, levels=levels.tolist(), dwell=dwell, hold=hold)
    t, cmd, applied, y = _arrays(samples, cmd)
    settled = []
    for k in range(levels.size):
        seg = y[k * m + (3 * m) // 4:(k + 1) * m]
        settled.append(seg.mean(axis=0) if seg.size else np.full(4, np.nan))
    ok = t.size == u.shape[0]
    msg = f"{levels.size} stairs of {dwell:g} s" if ok else \
        f"incomplete record ({t.size} of {u.shape[0]} samples)"
    return ExperimentResult(f"stair_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"levels": levels, "settled_c": np.array(settled)})


def prbs_sequence(nbits=7, periods=1, seed=1):
    """A maximum-length binary sequence (+1/-1) of ``nbits`` (2..24): ``fracpp.identify.prbs``
    started at another point of its period (``seed``), length ``(2^nbits - 1) * periods``."""
    s = prbs(nbits, periods=periods)
    return np.roll(s, -(int(seed) % ((1 << int(nbits)) - 1)))


def prbs_test(board, input=0, amplitude=60.0, bias=0.0, bit_time=2.0, nbits=6, period=0.5,
              hold=0.0, seed=1, out=None, progress=None, live=None):
    """PRBS excitation ``bias +- amplitude`` on one input, one bit per ``bit_time`` device s."""
    bits = prbs_sequence(nbits, seed=seed)
    m = max(int(round(bit_time / period)), 1)
    u = np.zeros((bits.size * m, 2))
    u[:, 1 - input] = hold
    u[:, input] = bias + amplitude * np.repeat(bits, m)
    samples, cmd, stats, path = run_open_loop(
        board, u, period, name=f"prbs_u{input + 1}", out=out, progress=progress, live=live,
        input=input, amplitude=amplitude, bias=bias, bit_time=bit_time, nbits=nbits, seed=seed)
    t, cmd, applied, y = _arrays(samples, cmd)
    ok = t.size == u.shape[0]
    msg = f"PRBS of {bits.size} bits" if ok else f"incomplete record ({t.size} of {u.shape[0]})"
    return ExperimentResult(f"prbs_u{input + 1}", bool(ok), msg, t, cmd, applied, y, path, stats,
                            {"bits": bits})


def relay_test(board, relay, input=0, output=0, period=0.5, hold=0.0, out=None, name=None,
               **relay_options):
    """A relay-feedback experiment (:func:`fracpp.identify.relay_experiment`) through the live
    device loop on one input/output channel (the other input held at ``hold``).

    ``relay_options`` go to ``relay_experiment`` (time limit, periods, ...). The relay result is
    ``details['relay']``; ``success``/``message`` are its own.
    """
    from ..identify import relay_experiment

    name = name or f"relay_u{input + 1}_y{output}"
    try:
        with _recording(board, out, name, dict(input=input, output=output, period=period,
                                               hold=hold, relay=repr(relay),
                                               options=repr(relay_options))) as h:
            board.arm()
            ch = board.channel(input=input, output=output, hold=hold, period=period, historian=h)
            res = relay_experiment(ch, relay, **relay_options)
            path = None if h is None else h.path
    finally:
        board.safe()
    t, u, y = ch.data()
    applied = np.array([tuple(s.applied) for s in ch.samples], dtype=float).reshape(-1, 2)
    msg = res.message + (f" ({ch.overruns} host overruns)" if ch.overruns else "")
    return ExperimentResult(name, bool(res.success), msg, t, u, applied, y, path, None,
                            {"relay": res, "channel": (input, output), "overruns": ch.overruns})
