"""Nonlinear processes (dissertation section 3.4): stair experiments, the relative, absolute and
potential nonlinear gains (eqs. 3.79-3.83) as interpolating look-up tables, FO Hammerstein
models (static nonlinearity in front of an FO linear model) fitted to data, and the chuck-heater
reference process (eqs. 5.9-5.10)."""
import numpy as np

from .. import _core
from .._validate import vector
from ..lti import Fotf
from .inputs import gain_input

__all__ = ["NonlinearGains", "nonlinear_gains", "stair_levels", "StairExperiment", "stair_experiment",
           "HammersteinModel", "HammersteinFit", "fit_hammerstein", "ChuckHeater", "chuck_heater"]



class NonlinearGains:
    """Look-up tables of the nonlinear gains of a static map sampled at increasing inputs
    ``u_1 < ... < u_{N+1}`` with steady outputs ``T_i`` (``u_l, u_h, T_l, T_h`` the ends):

    - ``relative[i] = K_r(T_i) = (T_{i+1} - T_i) / (u_{i+1} - u_i)`` (eq. 3.79);
    - ``absolute[i] = K_a(u_i) = (T_i - T_l) / (u_i - u_l)`` (eq. 3.81);
    - ``potential[i] = K_p(T_i) = (T_h - T_i) / (u_h - u_i)`` (eq. 3.82);

    each with N + 1 entries aligned with ``u`` and ``y``; the end values follow eq. 3.83
    (``K_a(u_l) = K_r(T_l)``, ``K_p(T_h) = K_r(u_h)``; ``K_a(u_h) = K_p(T_l)`` holds by
    construction). Look-ups interpolate linearly and clamp at the ends.
    """

    def __init__(self, u, y):
        self._c = _core.NonlinearGains(vector(u, "u", scalar=False), vector(y, "y", scalar=False))

    u = property(lambda self: np.asarray(self._c.u))
    y = property(lambda self: np.asarray(self._c.y))
    relative = property(lambda self: np.asarray(self._c.relative))
    absolute = property(lambda self: np.asarray(self._c.absolute))
    potential = property(lambda self: np.asarray(self._c.potential))

    @staticmethod
    def _map(f, x):
        a = np.asarray(x, dtype=float)
        out = np.array([f(float(v)) for v in a.reshape(-1)])
        return out.reshape(a.shape) if a.ndim else float(out[0])

    def relative_gain(self, *, u=None, y=None):
        """K_r at input level(s) ``u`` or output level(s) ``y`` (exactly one of them)."""
        return self._lookup(u, y, self._c.relative_at_input, self._c.relative_at_output)

    def absolute_gain(self, u):
        """K_a at input level(s) ``u``."""
        return self._map(self._c.absolute_at_input, u)

    def potential_gain(self, *, u=None, y=None):
        """K_p at input level(s) ``u`` or output level(s) ``y`` (exactly one of them)."""
        return self._lookup(u, y, self._c.potential_at_input, self._c.potential_at_output)

    def _lookup(self, u, y, by_u, by_y):
        if (u is None) == (y is None):
            raise ValueError("give exactly one of u= or y=")
        return self._map(by_u, u) if u is not None else self._map(by_y, y)

    def static_output(self, u):
        """The static map from K_a: ``T_l + K_a(u) (u - u_l)`` (piecewise linear, clamped)."""
        a = np.asarray(u, dtype=float)
        out = np.asarray(self._c.static_output(np.ascontiguousarray(a.reshape(-1))))
        return out.reshape(a.shape) if a.ndim else float(out[0])

    def plot(self, ax=None):
        """The three gains versus the input (matplotlib), as in figure 5.31."""
        import matplotlib.pyplot as plt

        ax = ax or plt.gca()
        ax.plot(self.u, self.relative, "o-", label="$K_r$")
        ax.plot(self.u, self.absolute, "s-", label="$K_a$")
        ax.plot(self.u, self.potential, "^-", label="$K_p$")
        ax.set_xlabel("input")
        ax.set_ylabel("gain")
        ax.legend()
        return ax


def nonlinear_gains(u, y):
    """:class:`NonlinearGains` from steady-state levels (``u`` strictly increasing)."""
    return NonlinearGains(u, y)


def stair_levels(u, y, tail_fraction=0.2):
    """Steady-state levels of a piecewise-constant input record: one entry per run of equal
    inputs with the input level, the mean output over the last ``tail_fraction`` of the run and
    its drift (|slope| x tail length). Returns a dict of arrays ``u, y, drift, start, length``."""
    u = vector(u, "u", scalar=False)
    d = _core.stair_levels(u, vector(y, "y", size=u.size, scalar=False), float(tail_fraction))
    return {k: np.asarray(v) for k, v in d.items()}


class StairExperiment:
    """Result of :func:`stair_experiment`: ``success``, ``message``, ``time``, ``inputs``,
    ``outputs`` (the record), ``levels`` (dict of per-level ``u, y, drift``) and ``gains``
    (:class:`NonlinearGains` or None)."""

    def __init__(self, success, message, time, inputs, outputs, levels, gains):
        self.success, self.message = success, message
        self.time, self.inputs, self.outputs = time, inputs, outputs
        self.levels, self.gains = levels, gains

    def __repr__(self):
        return f"StairExperiment(success={self.success}, levels={self.levels['u'].size}, message={self.message!r})"


def stair_experiment(source, u_low, u_high, n_steps, hold_time, kind="relative", tail_fraction=0.2,
                     settle_tol=0.02):
    """Run a stair-type experiment (figures 3.13-3.14) on a sample source and build the gains.

    Parameters
    ----------
    source : object
        Anything with ``dt`` and ``step(u) -> y`` (the identification sample-source contract),
        e.g. :func:`chuck_heater`. A ``run(u_array)`` method is used when present (one C++ loop).
    u_low, u_high, n_steps, hold_time :
        Levels ``u_low + i (u_high - u_low) / n_steps``, each held ``hold_time`` seconds.
    kind : {"relative", "absolute", "potential"}
        The input type of figure 3.13.
    settle_tol : float
        A level counts as settled when the output drift over the tail (|slope| x tail length)
        is below ``settle_tol`` times the output change into that level; otherwise ``success``
        is False (the data and gains are still returned, biased towards the previous level).
        ``levels["drift"]`` holds these relative drifts.
    """
    dt = float(getattr(source, "dt", float("nan")))
    if not np.isfinite(dt) or dt <= 0 or not callable(getattr(source, "step", None)):
        raise ValueError("source must have a float attribute dt > 0 and a method step(u)")
    hold = int(round(float(hold_time) / dt))
    if hold < 2:
        raise ValueError(f"hold_time must cover at least 2 samples of dt = {dt}, got {hold_time}")
    u = gain_input(kind, u_low, u_high, n_steps, hold)
    run = getattr(source, "run", None)
    if callable(run):
        y = np.asarray(run(u), dtype=float)
    else:
        y = np.array([float(source.step(float(v))) for v in u])
    t = dt * np.arange(1, u.size + 1)
    if not np.all(np.isfinite(y)):
        return StairExperiment(False, "the source returned non-finite outputs", t, u, y,
                               {"u": np.empty(0), "y": np.empty(0), "drift": np.empty(0)}, None)
    lv = stair_levels(u, y, tail_fraction)
    # Drift of every run relative to the output change that led into it (the first run: to
    # the output range).
    span = max(float(np.ptp(lv["y"])), np.finfo(float).tiny)
    change = np.abs(np.diff(lv["y"], prepend=lv["y"][0] - span))
    rel = lv["drift"] / np.maximum(change, 1e-12 * span)
    levels_u = np.unique(lv["u"])
    levels_y = np.array([lv["y"][lv["u"] == v].mean() for v in levels_u])
    drift = np.array([rel[lv["u"] == v].max() for v in levels_u])
    gains = NonlinearGains(levels_u, levels_y)
    bad = np.flatnonzero(drift > settle_tol)
    if bad.size:
        msg = (f"not settled at {bad.size} of {levels_u.size} levels (worst: the output still drifts by "
               f"{drift.max():.1%} of its last change at u = {levels_u[np.argmax(drift)]:.4g}); "
               "hold longer or fit a Hammerstein model to the record")
        return StairExperiment(False, msg, t, u, y, {"u": levels_u, "y": levels_y, "drift": drift}, gains)
    return StairExperiment(True, "settled at every level", t, u, y,
                           {"u": levels_u, "y": levels_y, "drift": drift}, gains)


class HammersteinModel:
    """FO Hammerstein model ``y = y_ss(u0) + G[y_ss(u) - y_ss(u0)]``: the static map ``y_ss``
    (piecewise linear through ``(u_nodes, y_nodes)``, i.e. the K_a table of eq. 3.81) in front of
    the unit-gain ``G(s) = exp(-L s) / (T s**alpha + 1)``; ``u0 = u[0]`` is the initial steady
    input."""

    def __init__(self, u_nodes, y_nodes, T, alpha, L=0.0):
        self.u_nodes = vector(u_nodes, "u_nodes", scalar=False)
        self.y_nodes = vector(y_nodes, "y_nodes", size=self.u_nodes.size, scalar=False)
        self.T, self.alpha, self.L = float(T), float(alpha), float(L)
        self.gains = NonlinearGains(self.u_nodes, self.y_nodes)

    @property
    def linear(self):
        """The linear part as a :class:`fracpp.Fotf`."""
        return Fotf([1.0], [0.0], [self.T, 1.0], [self.alpha, 0.0], delay=self.L)

    def static_output(self, u):
        return self.gains.static_output(u)

    def simulate(self, u, dt):
        """Response on the grid ``n dt`` to the held input ``u``."""
        return np.asarray(_core.hammerstein_simulate(self.u_nodes, self.y_nodes, self.T, self.alpha, self.L,
                                                     vector(u, "u", scalar=False), float(dt)))

    def __repr__(self):
        return (f"HammersteinModel(T={self.T:.6g}, alpha={self.alpha:.6g}, L={self.L:.6g}, "
                f"nodes={self.u_nodes.size})")


class HammersteinFit:
    """Result of :func:`fit_hammerstein`: ``success``, ``message``, ``model``
    (:class:`HammersteinModel` or None), ``sse``, ``aic``, ``nfev``, ``time``, ``fitted``."""

    def __init__(self, d):
        self.success, self.message = bool(d["success"]), str(d["message"])
        self.model = (HammersteinModel(d["u_nodes"], d["y_nodes"], d["T"], d["alpha"], d["L"])
                      if self.success else None)
        self.sse, self.aic = float(d["sse"]), float(d["aic"])
        self.nfev, self.time = int(d["nfev"]), float(d["time"])
        self.fitted = np.asarray(d["fitted"])

    def __repr__(self):
        return f"HammersteinFit(success={self.success}, model={self.model!r}, sse={self.sse:.4g})"


def fit_hammerstein(t, u, y, u_nodes=None, alpha_grid=None, T_bounds=None, L_max=None, max_evaluations=300):
    """Fit an FO Hammerstein model to a record (uniform ``t``, input held between samples, the
    process at rest at ``u[0]`` before ``t[0]``).

    The node outputs of the static map enter linearly and are solved by least squares for every
    ``(T, alpha, L)``; those are found by an order scan (``alpha_grid``, default 0.1..1.9) with
    a local search at each order and a joint polish. ``u_nodes`` default: the distinct input
    levels (at most 40), otherwise 11 equally spaced nodes."""
    t = vector(t, "t", scalar=False)
    u = vector(u, "u", size=t.size, scalar=False)
    y = vector(y, "y", size=t.size, scalar=False)
    nodes = np.empty(0) if u_nodes is None else vector(u_nodes, "u_nodes", scalar=False)
    grid = np.empty(0) if alpha_grid is None else vector(alpha_grid, "alpha_grid", scalar=False)
    tmin, tmax = (0.0, 0.0) if T_bounds is None else (float(T_bounds[0]), float(T_bounds[1]))
    lmax = -1.0 if L_max is None else float(L_max)
    if L_max is not None and not lmax >= 0:
        raise ValueError(f"L_max must be >= 0, got {L_max}")
    return HammersteinFit(_core.fit_hammerstein(t, u, y, nodes, grid, tmin, tmax, lmax, int(max_evaluations)))


class ChuckHeater:
    """The chuck-heater process of eqs. 5.9-5.10,
    ``D^0.5 x = -x/21 + phi((-0.016 u + 3.6) u)/21``, ``y = x - 10``, as a sample source.

    ``phi`` is the saturation protection; the dissertation gives no limits, fracpp clips the
    heating power to ``power_limits`` (default ``(0, 200)``: the range of the quadratic over
    ``u`` in [0, 100] %, where it increases). ``step(u)`` holds ``u`` for ``dt`` and returns the
    output at the end; the process starts at the steady state of ``u0``. Simulated with
    :class:`fracpp.FractionalStepper` (bounded memory)."""

    def __init__(self, dt=1.0, u0=0.0, power_limits=(0.0, 200.0)):
        self._c = _core.ChuckHeater(float(dt), float(u0), float(power_limits[0]), float(power_limits[1]))

    dt = property(lambda self: self._c.dt)
    time = property(lambda self: self._c.time)
    output = property(lambda self: self._c.output)

    def step(self, u):
        return self._c.step(float(u))

    def run(self, u):
        """Outputs after each input sample (the loop runs in C++)."""
        return np.asarray(self._c.run(vector(u, "u", scalar=False)))

    def reset(self, u0=0.0):
        self._c.reset(float(u0))

    def power(self, u):
        """``phi((-0.016 u + 3.6) u)``."""
        return self._c.power(float(u))

    def static_output(self, u):
        """The true steady-state output ``phi((-0.016 u + 3.6) u) - 10``."""
        a = np.asarray(u, dtype=float)
        out = np.array([self._c.static_output(float(v)) for v in a.reshape(-1)])
        return out.reshape(a.shape) if a.ndim else float(out[0])


def chuck_heater(dt=1.0, u0=0.0, power_limits=(0.0, 200.0)):
    """The dissertation's chuck-heater reference process (:class:`ChuckHeater`)."""
    return ChuckHeater(dt, u0, power_limits)
