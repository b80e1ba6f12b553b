"""A real-time loop on a monotonic clock with an explicit overrun policy.

The loop targets a period ``T`` of *device* time. Against the emulator running ``speed`` times
faster than the wall clock, a tick lasts ``T / speed`` wall seconds; against a board ``speed`` is 1.

Tick ``k`` is due at ``start + k T / speed`` (an absolute grid, so waiting does not accumulate
drift). A tick is *overrun* when it starts a whole wall period or more after it was due, i.e. the
body of the previous tick (or the host) made the loop miss at least one deadline. What happens
then is the policy:

``"skip"``
    Drop the missed ticks: run the latest grid point already due at once, and count the ones
    before it in ``stats.missed``. Right for control loops (a stale control move is
    worse than none).
``"catch-up"``
    Run every missed tick immediately, back to back, until the loop is on the grid again. Right
    for sampling schedules where every index must be visited.
``"raise"``
    Raise :class:`LoopOverrunError` at the first overrun.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

__all__ = ["RealTimeLoop", "LoopStats", "LoopOverrunError", "OVERRUN_POLICIES"]

OVERRUN_POLICIES = ("skip", "catch-up", "raise")


class LoopOverrunError(RuntimeError):
    """A real-time loop with ``overrun="raise"`` missed a deadline."""

    def __init__(self, tick, lateness):
        super().__init__(f"real-time loop overrun at tick {tick}: started {lateness * 1e3:.3f} ms "
                         "(wall) after its deadline, more than one period")
        self.tick = tick
        self.lateness = lateness


@dataclass
class LoopStats:
    """What a loop actually did, in *device* seconds (wall seconds times ``speed``).

    Attributes
    ----------
    period : float
        Target period (device s).
    ticks : int
        Ticks run (bodies executed).
    missed : int
        Grid points dropped by the ``"skip"`` policy.
    overruns : int
        Ticks that started one period or more after their deadline.
    mean_period, std_period, min_period, max_period : float
        Statistics of the intervals between consecutive tick starts.
    jitter_rms, jitter_max : float
        RMS and maximum of the lateness (start minus deadline) of the ticks.
    speed : float
        Device-to-wall time factor.
    """

    period: float
    speed: float
    ticks: int
    missed: int
    overruns: int
    mean_period: float
    std_period: float
    min_period: float
    max_period: float
    jitter_rms: float
    jitter_max: float

    def summary(self):
        return (f"{self.ticks} ticks at T = {self.period * 1e3:.3g} ms (speed x{self.speed:g}): "
                f"period {self.mean_period * 1e3:.4g} +- {self.std_period * 1e3:.3g} ms "
                f"[{self.min_period * 1e3:.4g}, {self.max_period * 1e3:.4g}], jitter rms "
                f"{self.jitter_rms * 1e3:.3g} ms max {self.jitter_max * 1e3:.3g} ms, "
                f"{self.overruns} overruns, {self.missed} missed")


class RealTimeLoop:
    """Iterate at a fixed period of device time.

    Parameters
    ----------
    period : float
        Target period in device seconds (> 0).
    speed : float
        Device-to-wall factor: wall period = ``period / speed`` (> 0; 1 for a board).
    overrun : {"skip", "catch-up", "raise"}
    ticks : int, optional
        Stop after this many ticks (grid indices, missed ones included); unbounded if None.
    clock, sleep : callables
        ``time.monotonic`` and ``time.sleep`` by default (injectable for tests).

    Examples
    --------
    >>> loop = RealTimeLoop(0.05, ticks=20)
    >>> for k in loop:
    ...     pass                      # work of tick k
    >>> loop.stats().ticks
    20

    Iterating yields the grid index ``k`` of each tick (``k * period`` is its nominal device time
    from the start; with ``"skip"`` some indices are left out).
    """

    def __init__(self, period, speed=1.0, overrun="skip", ticks=None, clock=time.monotonic,
                 sleep=time.sleep):
        period = float(period)
        speed = float(speed)
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period must be a finite number > 0 (s), got {period}")
        if not (math.isfinite(speed) and speed > 0):
            raise ValueError(f"speed must be a finite factor > 0, got {speed}")
        if overrun not in OVERRUN_POLICIES:
            raise ValueError(f"overrun must be one of {OVERRUN_POLICIES}, got {overrun!r}")
        if ticks is not None and int(ticks) < 0:
            raise ValueError(f"ticks must be >= 0, got {ticks}")
        self.period = period
        self.speed = speed
        self.wall_period = period / speed
        self.overrun = overrun
        self.ticks = None if ticks is None else int(ticks)
        self._clock = clock
        self._sleep = sleep
        self._starts = []
        self._lateness = []
        self._missed = 0
        self._overruns = 0
        self._stopped = False
        self.start_time = None

    def stop(self):
        """End the iteration after the current tick."""
        self._stopped = True

    def __iter__(self):
        clock, sleep, Tw = self._clock, self._sleep, self.wall_period
        self.start_time = t0 = clock()
        k = 0
        while not self._stopped and (self.ticks is None or k < self.ticks):
            due = t0 + k * Tw
            now = clock()
            if now < due:
                sleep(due - now)
                now = clock()
            late = now - due
            if late >= Tw:
                self._overruns += 1
                if self.overrun == "raise":
                    raise LoopOverrunError(k, late)
                if self.overrun == "skip":
                    # run the latest grid point already due; the ones before it are dropped
                    skip = int(late // Tw)
                    if self.ticks is not None:
                        skip = min(skip, self.ticks - k)
                    self._missed += skip
                    k += skip
                    if self.ticks is not None and k >= self.ticks:
                        break
                    due = t0 + k * Tw
                    if now < due:
                        sleep(due - now)
                        now = clock()
                    late = now - due
            self._starts.append(now)
            self._lateness.append(late)
            yield k
            k += 1

    def stats(self):
        """:class:`LoopStats` of the ticks run so far, in device seconds."""
        F = self.speed
        starts = np.asarray(self._starts)
        d = np.diff(starts) * F if starts.size > 1 else np.array([])
        late = np.asarray(self._lateness) * F
        nan = float("nan")
        return LoopStats(
            period=self.period, speed=F, ticks=int(starts.size), missed=self._missed,
            overruns=self._overruns,
            mean_period=float(d.mean()) if d.size else nan,
            std_period=float(d.std()) if d.size else nan,
            min_period=float(d.min()) if d.size else nan,
            max_period=float(d.max()) if d.size else nan,
            jitter_rms=float(np.sqrt(np.mean(late**2))) if late.size else nan,
            jitter_max=float(late.max()) if late.size else nan)
