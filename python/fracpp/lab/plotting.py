"""Figures of lab records: headless PNGs (matplotlib Agg) and a throttled live plot for Jupyter."""
from __future__ import annotations

import pathlib
import time

import numpy as np

__all__ = ["plot_record", "save_figure", "LivePlot"]


def _plt():
    import matplotlib.pyplot as plt  # headless: matplotlib falls back to Agg without a display

    return plt


def _in_notebook():
    try:
        from IPython import get_ipython
    except ImportError:
        return False
    ip = get_ipython()
    return ip is not None and "IPKernelApp" in getattr(ip, "config", {})


def plot_record(t, commanded, applied, outputs, ax=None, title=None):
    """Inputs (top: commanded dashed, applied solid) and the four temperatures (bottom)."""
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    a_u, a_y = ax
    commanded = np.asarray(commanded).reshape(-1, 2)
    applied = np.asarray(applied).reshape(-1, 2)
    for j in range(2):
        line, = a_u.plot(t, applied[:, j], label=f"u{j + 1} applied")
        a_u.plot(t, commanded[:, j], "--", color=line.get_color(), alpha=0.6)
    a_u.set(ylabel="PWM (counts)")
    a_u.legend(fontsize=8, loc="best")
    y = np.asarray(outputs).reshape(len(t), -1)
    for i in range(y.shape[1]):
        a_y.plot(t, y[:, i], label=f"sensor {i}")
    a_y.set(xlabel="device time (s)", ylabel="object temperature (degC)")
    a_y.legend(fontsize=8, loc="best")
    for a in ax:
        a.grid(True, alpha=0.3)
    if title:
        a_u.set_title(title)
    return ax


def save_figure(fig, path, dpi=110):
    """Save and close ``fig``; returns the path."""
    plt = _plt()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
    plt.close(fig)
    return path


class LivePlot:
    """A live plot of the temperatures, redrawn at most every ``min_interval`` wall seconds.

    In Jupyter it updates one output cell (``IPython.display``); elsewhere it keeps the figure
    up to date off-screen (``save(path)`` writes it). Pass it as ``live=`` to an experiment.
    """

    def __init__(self, min_interval=1.0, window=None, sensors=(0, 1, 2, 3)):
        plt = _plt()
        self.min_interval = float(min_interval)
        self.window = window
        self.sensors = tuple(sensors)
        self.fig, (self.ax_u, self.ax_y) = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
        self._t, self._u, self._y = [], [], []
        self._last = -np.inf
        self.redraws = 0
        self._handle = None

    def update(self, sample, u):
        """Add one sample (and the commanded ``u``); redraw if the throttle allows."""
        self._t.append(int(sample.device_time_ms) / 1000.0)
        self._u.append(np.asarray(u, dtype=float).reshape(2))
        self._y.append(np.asarray(sample.object_c, dtype=float))
        now = time.monotonic()
        if now - self._last >= self.min_interval:
            self._last = now
            self.redraw()

    def redraw(self):
        if not self._t:
            return
        t = np.asarray(self._t) - self._t[0]
        u = np.asarray(self._u)
        y = np.asarray(self._y)
        if self.window is not None:
            keep = t >= t[-1] - self.window
            t, u, y = t[keep], u[keep], y[keep]
        self.ax_u.cla()
        self.ax_y.cla()
        self.ax_u.plot(t, u)
        self.ax_u.set(ylabel="PWM (counts)")
        for i in self.sensors:
            self.ax_y.plot(t, y[:, i], label=f"sensor {i}")
        self.ax_y.set(xlabel="device time (s)", ylabel="degC")
        self.ax_y.legend(fontsize=8)
        self.redraws += 1
        if _in_notebook():
            from IPython.display import display

            if self._handle is None:
                self._handle = display(self.fig, display_id=True)
            else:
                self._handle.update(self.fig)
        else:
            self.fig.canvas.draw_idle()

    def save(self, path):
        self.redraw()
        return save_figure(self.fig, path)
