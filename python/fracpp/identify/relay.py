"""Relay-feedback experiments (dissertation section 3.3.2): relay variants, the closed-loop
experiment on a simulated plant or a live sample source, and the exact-harmonic limit-cycle
analysis.

The loop runs in C++: a :class:`fracpp.Fotf` plant is simulated exactly (zero-order-held input,
superposition of its step response, any delay); a live source (any object with ``dt`` and
``step(u) -> float``) is called once per sample from the same C++ loop.
"""
import math

import numpy as np

from .. import _core
from ..lti import Fotf

__all__ = ["Relay", "RelayResult", "LimitCycle", "relay_experiment", "describing_function", "analyze_limit_cycle"]

_KINDS = ("ideal", "hysteresis", "delay", "integrator", "two_channel", "biased", "fo_integrator")


class Relay:
    """A relay element (dissertation section 3.3.2.2-3.3.2.3).

    Parameters
    ----------
    kind : str
        ``"ideal"`` (amplitude H), ``"hysteresis"`` (epsilon), ``"delay"`` (delay l in seconds),
        ``"integrator"`` (1/s in front), ``"two_channel"`` (``amplitude`` Hp and
        ``integral_amplitude`` Hi), ``"biased"`` (bias H0, ``|bias| < amplitude``) or
        ``"fo_integrator"`` (1/s**alpha in front, alpha in (0, 2)).
    amplitude, hysteresis, delay, integral_amplitude, bias, alpha : float
        ``hysteresis`` may be given for every kind (it keeps noisy loops from chattering).

    Raises
    ------
    ValueError
        Naming the invalid parameter.

    Examples
    --------
    >>> r = Relay("fo_integrator", amplitude=1.0, alpha=1.5)
    >>> block = r.block(dt=0.01)   # real-time block: u = block.update(error)
    """

    def __init__(self, kind="ideal", amplitude=1.0, hysteresis=0.0, delay=0.0, integral_amplitude=0.0,
                 bias=0.0, alpha=1.0):
        if kind not in _KINDS:
            raise ValueError(f"kind must be one of {', '.join(_KINDS)}; got {kind!r}")
        self._p = _core.RelayParameters(kind, float(amplitude), float(hysteresis), float(delay),
                                        float(integral_amplitude), float(bias), float(alpha))

    kind = property(lambda self: self._p.kind)
    amplitude = property(lambda self: self._p.amplitude)
    hysteresis = property(lambda self: self._p.hysteresis)
    delay = property(lambda self: self._p.delay)
    integral_amplitude = property(lambda self: self._p.integral_amplitude)
    bias = property(lambda self: self._p.bias)
    alpha = property(lambda self: self._p.alpha)

    def block(self, dt):
        """The relay as a real-time block at sample period ``dt``: ``u = block.update(error)``
        returns the output (deviation from the input bias) to hold until the next sample;
        ``block.switching_input`` is the (filtered) signal the relay switches on."""
        return _core.RelayBlock(self._p, float(dt))

    def describing_function(self, amplitude, omega):
        """Pseudo frequency response N(A, omega) (see :func:`describing_function`)."""
        return describing_function(self, amplitude, omega)

    def predicted_phase(self, amplitude, omega):
        """The process phase (rad, in (-2 pi, 0]) the describing function assigns to this relay's
        limit cycle: -pi, -pi + asin(eps/A), -pi + omega l, -pi/2, -pi + atan(Hi/Hp),
        -pi + alpha pi/2 (eqs. 3.40-3.61)."""
        return _core.relay_describing_function_phase(self._p, float(amplitude), float(omega))

    def __repr__(self):
        extra = {"hysteresis": self.hysteresis, "delay": self.delay, "integral_amplitude": self.integral_amplitude,
                 "bias": self.bias, "alpha": self.alpha if self.kind == "fo_integrator" else 0.0}
        args = ", ".join(f"{k}={v:g}" for k, v in extra.items() if v)
        return f"Relay({self.kind!r}, amplitude={self.amplitude:g}{', ' + args if args else ''})"


def describing_function(relay, amplitude, omega):
    """Pseudo frequency response N(A, omega) of a relay for an error ``A sin(omega t)``
    (dissertation eqs. 3.38, 3.45, 3.47, 3.49, 3.50, 3.54). The harmonic balance
    ``1 + N G(j omega) = 0`` gives the describing-function estimate ``-1/N`` of the process point.

    The delay relay uses the phase ``omega * delay`` (the dissertation writes ``e^{-j l}``).
    """
    if not isinstance(relay, Relay):
        raise ValueError("relay must be a fracpp.identify.Relay")
    return complex(_core.relay_describing_function(relay._p, float(amplitude), float(omega)))


class RelayResult:
    """Outcome of :func:`relay_experiment`.

    Attributes
    ----------
    success : bool
    message : str
        Why the experiment failed (no oscillation, saturation, chattering, time limit, source
        failure) or a summary.
    t, u, y : ndarray
        Records: time (``k dt``, or a live source's ``time`` from its first sample), input
        deviation from ``u0`` (held on [t_k, t_k+1)) and output
        deviation from ``reference`` (measured at t_k). Also ``time``, ``inputs``, ``outputs``.
    period, omega, amplitude : float
        Oscillation period, frequency and mean output half peak-to-peak over the analysed window.
    G : complex
        Y1 / U1 over whole periods: the process frequency response at ``omega``.
    frequency_point : (float, complex)
        ``(omega, G)``.
    phase : float
        Phase of G in (-2 pi, 0] (rad).
    df_estimate : complex
        The describing-function estimate of the same point, ``-1/N(amplitude, omega)``.
    df_phase : float
        The phase the dissertation assigns to the variant (rad).
    dc_gain : float
        Mean(y) / mean(u) over whole periods (Shen's ratio, eq. 3.69; meaningful for the biased
        relay).
    mean_drift : float
        Mean(y) over the window's last period minus over its first (NaN for one period). Around
        a fractional-order plant the mean settles like a power of time: a drift that is not
        small against mean(y) means Shen's ratio has not converged.
    distortion, u_distortion : float
        Harmonic distortion of y and u (sqrt(sum_k>=2 |c_k|^2) / |c_1|).
    n_periods : int
        Whole periods in the analysis window.
    noise_level : float
        Robust estimate of the output noise standard deviation.
    harmonic_omega, u_harmonics, y_harmonics : ndarray
        k omega and the complex Fourier coefficients (k = 0 is the mean).
    cycle_periods, cycle_amplitudes : ndarray
        Every detected cycle of the record.
    overruns : int
        Samples a live source with an ``overruns`` count (a board :class:`~fracpp.lab.Channel`)
        took off its nominal period during the run. The record and its analysis are on the
        source's own sample times (``source.time``, the device clock) when it has them, so a late
        or missed period does not bend the result; the count says how regular the loop was.
    """

    def __init__(self, raw, relay):
        self.relay = relay
        self.overruns = 0
        self.success = bool(raw["success"])
        self.message = raw["message"]
        self.dt = raw["dt"]
        self.u0 = raw["u0"]
        self.reference = raw["reference"]
        self.sign = raw["sign"]
        self.t = np.asarray(raw["t"])
        self.u = np.asarray(raw["u"])
        self.y = np.asarray(raw["y"])
        self.n_switches = raw["n_switches"]
        c = raw["cycle"]
        self._cycle = c
        ok = self.success
        nan = math.nan
        self.period = c.period if ok else nan
        self.omega = c.omega if ok else nan
        self.amplitude = c.amplitude if ok else nan
        self.u_amplitude = c.u_amplitude if ok else nan
        self.G = complex(c.g) if ok else complex(nan, nan)
        self.frequency_point = (self.omega, self.G)
        self.phase = float(np.angle(self.G)) if ok else nan
        if ok and self.phase > 0:
            self.phase -= 2 * math.pi
        self.df_estimate = complex(raw["df_estimate"]) if ok else complex(nan, nan)
        self.df_phase = raw["df_phase"] if ok else nan
        self.dc_gain = raw["shen_gain"] if ok else nan
        self.distortion = c.distortion if ok else nan
        self.u_distortion = c.u_distortion if ok else nan
        self.n_periods = c.n_periods
        self.noise_level = c.noise_level
        self.mean_drift = c.mean_drift if ok else nan
        self.u_harmonics = np.asarray(c.u_harmonics)
        self.y_harmonics = np.asarray(c.y_harmonics)
        self.harmonic_omega = np.arange(self.u_harmonics.size) * (c.omega if ok else nan)
        self.cycle_periods = np.asarray(c.cycle_periods)
        self.cycle_amplitudes = np.asarray(c.cycle_amplitudes)
        self.window = (c.t_start, c.t_end) if ok else (nan, nan)

    time = property(lambda self: self.t)
    inputs = property(lambda self: self.u)
    outputs = property(lambda self: self.y)

    def __iter__(self):
        return iter((self.t, self.y))

    def __repr__(self):
        if not self.success:
            return f"RelayResult({self.relay!r}, success=False, message={self.message!r})"
        return (f"RelayResult({self.relay!r}, period={self.period:.6g}, omega={self.omega:.6g}, "
                f"|G|={abs(self.G):.6g}, phase={math.degrees(self.phase):.3f} deg, n_periods={self.n_periods})")

    def plot(self, ax=None):
        """Plot u and y with the analysis window shaded; returns the axes."""
        import matplotlib.pyplot as plt
        if ax is None:
            _, ax = plt.subplots()
        ax.step(self.t, self.u, where="post", label="u - u0")
        ax.plot(self.t, self.y, label="y - reference")
        if self.success:
            ax.axvspan(*self.window, alpha=0.15, label="analysis window")
        ax.set_xlabel("time (s)")
        ax.legend()
        return ax


def _limits(limits, name):
    if limits is None:
        return -math.inf, math.inf
    lo, hi = (float(v) for v in limits)
    if not lo < hi:
        raise ValueError(f"{name} must be (low, high) with low < high, got {limits!r}")
    return lo, hi


def relay_experiment(source, relay, dt=None, t_max=1000.0, min_periods=4, settle_periods=2, rtol=5e-3,
                     n_harmonics=15, max_periods=200, u0=0.0, reference=None, sign=1, baseline_samples=None,
                     noise=0.0, seed=0, y_limits=None, u_limits=None, max_switches=20000, auto_threshold=0.0,
                     min_samples_per_period=16):
    """Run a relay-feedback experiment until the oscillation is sustained (or ``t_max``).

    Parameters
    ----------
    source : Fotf or object
        A SISO :class:`fracpp.Fotf` (possibly with delay), simulated exactly from rest, or a live
        source with a float ``dt`` and ``step(u) -> float`` (applies ``u`` for one sample and
        returns the output at its end), driven one call per sample.
    relay : Relay
    dt : float
        Sample period for a Fotf source (a live source brings its own ``dt``).
    t_max : float
        Time limit (s).
    min_periods, settle_periods : int
        Whole periods analysed, and cycles discarded at the start.
    rtol : float
        Agreement of period, amplitude and mean between the analysed cycles (widened by noise).
    u0 : float
        Input bias (the operating point).
    reference : float, optional
        Output operating point; default 0 for a Fotf (at rest), the mean of the baseline samples
        for a live source.
    sign : {1, -1, "auto"}
        Gain direction: the error is ``sign * (reference - y)``. ``"auto"`` reads it from the first
        output change after the relay starts (use it for processes of unknown sign, e.g. a
        cooling channel).
    baseline_samples : int, optional
        Samples at ``u0`` before the relay starts (default 1 for a Fotf, 10 for a live source).
    noise, seed : float, int
        Gaussian measurement noise (standard deviation) added to a simulated plant.
    y_limits, u_limits : (float, float), optional
        Leaving the output limits, or relay levels outside the input limits, ends the experiment
        with ``success=False`` ("saturation").
    max_switches : int
        More relay switches end the experiment ("chattering").
    min_samples_per_period : int
        Fewest samples per period of the limit cycle (>= 4). A sampled relay switches only on
        the sample grid: a cycle of a few samples is set by the sampling (at 2 dt whatever the
        plant) and its harmonics are not the plant's. Fewer samples end the experiment with
        ``success=False``, the reason and the ``dt`` to use. The error of ``G`` from the
        sampled output falls like 1/N^1.5 for the sqrt(t) onset of a half-order plant with delay
        (the README plant: 7 % at N = 16 samples per period, 4 % at 20, 1 % at 50) and faster
        for a smooth output (under 3 % at 16); the default 16 leaves the emulated Peltier
        plate's relays at a 0.5 s period (20-22 samples) their margin.

    Returns
    -------
    RelayResult
        Never raises for an experiment that fails; raises ValueError for invalid arguments.

    Examples
    --------
    >>> import fracpp
    >>> from fracpp.identify import Relay, relay_experiment
    >>> G = fracpp.tf("12.8*exp(-s)/(16.7*s + 1)")
    >>> r = relay_experiment(G, Relay("ideal"), dt=0.01)
    >>> r.success, round(r.period, 2)
    (True, 3.92)
    """
    if not isinstance(relay, Relay):
        raise ValueError("relay must be a fracpp.identify.Relay")
    if sign == "auto":
        sign_code = 0
    elif sign in (1, -1):
        sign_code = int(sign)
    else:
        raise ValueError(f"sign must be 1, -1 or 'auto', got {sign!r}")
    y_min, y_max = _limits(y_limits, "y_limits")
    u_min, u_max = _limits(u_limits, "u_limits")
    common = dict(t_max=float(t_max), u0=float(u0), sign=sign_code, auto_threshold=float(auto_threshold),
                  y_min=y_min, y_max=y_max, u_min=u_min, u_max=u_max, max_switches=int(max_switches),
                  min_periods=int(min_periods), settle_periods=int(settle_periods), rtol=float(rtol),
                  n_harmonics=int(n_harmonics), max_periods=int(max_periods),
                  min_samples_per_period=int(min_samples_per_period))
    if isinstance(source, Fotf):
        if dt is None:
            raise ValueError("dt must be given for a simulated (Fotf) source")
        raw = _core.relay_experiment_fotf(
            source._c, float(dt), float(noise), int(seed), relay._p,
            reference=0.0 if reference is None else float(reference),
            baseline_samples=1 if baseline_samples is None else int(baseline_samples), **common)
        return RelayResult(raw, relay)
    if hasattr(source, "step") and hasattr(source, "dt"):
        sdt = float(source.dt)
        if dt is not None and not math.isclose(float(dt), sdt, rel_tol=1e-9):
            raise ValueError(f"dt ({dt}) differs from the source's dt ({sdt})")
        if noise:
            raise ValueError("noise applies to simulated plants only; a live source has its own")
        before = getattr(source, "overruns", None)
        raw = _core.relay_experiment_source(
            source, sdt, relay._p, reference=math.nan if reference is None else float(reference),
            baseline_samples=10 if baseline_samples is None else int(baseline_samples), **common)
        res = RelayResult(raw, relay)
        if before is not None:
            res.overruns = int(source.overruns) - int(before)
        return res
    raise ValueError("source must be a SISO fracpp.Fotf or an object with dt and step(u)")


class LimitCycle:
    """Result of :func:`analyze_limit_cycle`: ``success``, ``message``, ``period``, ``omega``,
    ``n_periods``, ``window``, ``amplitude``, ``u_amplitude``, ``G`` (Y1 / U1), ``u_harmonics``,
    ``y_harmonics``, ``distortion``, ``u_distortion``, ``noise_level``, ``mean_drift``,
    ``cycle_periods``, ``cycle_amplitudes`` (see :class:`RelayResult`)."""

    def __init__(self, c):
        self._cycle = c
        self.success = bool(c.success)
        self.message = c.message
        for name in ("period", "omega", "n_periods", "amplitude", "u_amplitude", "distortion", "u_distortion",
                     "noise_level", "mean_drift"):
            setattr(self, name, getattr(c, name))
        self.window = (c.t_start, c.t_end)
        self.G = complex(c.g) if self.success else complex(math.nan, math.nan)
        self.u_harmonics = np.asarray(c.u_harmonics)
        self.y_harmonics = np.asarray(c.y_harmonics)
        self.cycle_periods = np.asarray(c.cycle_periods)
        self.cycle_amplitudes = np.asarray(c.cycle_amplitudes)

    def __repr__(self):
        if not self.success:
            return f"LimitCycle(success=False, message={self.message!r})"
        return f"LimitCycle(period={self.period:.6g}, |G|={abs(self.G):.6g}, n_periods={self.n_periods})"


def analyze_limit_cycle(u, y, dt=None, min_periods=4, settle_periods=2, rtol=5e-3, n_harmonics=15,
                        max_periods=200, t=None):
    """Limit-cycle analysis of recorded samples (e.g. a relay test logged elsewhere).

    ``u[k]`` is the input held on ``[k dt, (k+1) dt)``, ``y[k]`` the output measured at ``k dt``;
    or, with ``t`` (strictly increasing sampling instants, e.g. a device's timestamps of a loop
    that ran late) instead of ``dt``, held on ``[t[k], t[k+1])`` and measured at ``t[k]``.
    Detects the sustained oscillation (cycles from the output's upward centre crossings; the most
    recent cycles whose periods, amplitudes and means agree within ``rtol``), then the harmonics
    over those whole periods: ``G = Y1 / U1``. Returns a :class:`LimitCycle` (``success=False``
    with the reason when there is no sustained oscillation).
    """
    u = np.ascontiguousarray(u, dtype=float).reshape(-1)
    y = np.ascontiguousarray(y, dtype=float).reshape(-1)
    if u.shape != y.shape:
        raise ValueError(f"u and y must have the same length, got {u.size} and {y.size}")
    if (dt is None) == (t is None):
        raise ValueError("give exactly one of dt (uniform samples) and t (sampling instants)")
    opts = (int(min_periods), int(settle_periods), float(rtol), int(n_harmonics), int(max_periods))
    if t is None:
        return LimitCycle(_core.analyze_limit_cycle(float(dt), u, y, *opts))
    t = np.ascontiguousarray(t, dtype=float).reshape(-1)
    if t.shape != y.shape:
        raise ValueError(f"t and y must have the same length, got {t.size} and {y.size}")
    return LimitCycle(_core.analyze_limit_cycle_at(t, u, y, *opts))
