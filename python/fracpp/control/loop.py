"""Closed-loop analysis of fractional-order loops with delay: ``feedback_loop(G, C)``.

Unity negative feedback ``u = C (r - y)``, ``y = G (u + d)``. With a delay in the loop the
closed loop is no finite transfer function, so everything is computed by evaluation in C++
(``fracpp::control::FeedbackLoop``): the sensitivities, Ms and Mt, the margins, the Nyquist
count of the closed-loop poles in Re s > 0 and the step responses (inverse Laplace transforms on
a vertical line, which tolerate the delay: delay-free closed-loop pieces shifted exactly by de
Hoog's method plus a Fourier-series remainder, see :meth:`FeedbackLoop.step_response`).

>>> import fracpp
>>> G = fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)")
>>> loop = fracpp.control.feedback_loop(G, fracpp.control.fopi(0.1, 0.05, 0.8))
>>> loop.stability().stable
True
>>> t, y = loop.step_response(60.0)
"""
import numbers

import numpy as np

from .. import _core
from .._validate import integer, real, vector
from ..approx import FrequencyResponse
from ..lti import StabilityMargins
from ..mimo import Decoupler, TfMatrix
from ..timeresp import _core_siso, _is_mimo, _system
from .pid import FoPid

__all__ = ["FeedbackLoop", "LoopStepResponse", "MimoFeedbackLoop", "MimoLoopStepResponse", "feedback_loop"]

_WHICH = ("L", "S", "T", "CS", "GS")
_SIGNALS = ("reference", "disturbance")


def _which(which):
    if which not in _WHICH:
        raise ValueError(f"which must be one of {_WHICH}, got {which!r}")
    return getattr(_core.LoopTransfer, which)


def _signal(signal):
    if signal not in _SIGNALS:
        raise ValueError(f"signal must be one of {_SIGNALS}, got {signal!r}")
    return getattr(_core.LoopSignal, signal)


def _plt():
    import matplotlib.pyplot as plt
    return plt


def _siso(x, name):
    try:
        c = _core_siso(_system(x))
    except ValueError:
        c = None
    if c is None:
        raise ValueError(f"{name} must be a SISO fracpp system (Fotf, FotfSum), a FoPid, a python-control "
                         f"TransferFunction, a string or a number, got {type(x).__name__}")
    return c


class LoopStepResponse:
    """A closed-loop step response: output ``y`` and controller output ``u``.

    Attributes
    ----------
    time, outputs, control : ndarray
        Times, y(t) and u(t) (C's output, before a load disturbance is added).
    output_error, control_error : ndarray
        Per-sample error estimates of the inversion.
    signal : str
        ``"reference"`` (set-point step) or ``"disturbance"`` (load step at the plant input).
    success : bool
        False when the loop is unstable or undecided (signals empty) or the error estimate
        exceeds the tolerance; ``message`` says why.

    Unpacks as ``t, y`` (python-control's convention).
    """

    def __init__(self, r, loop):
        self.time = np.asarray(r.time)
        self.outputs = np.asarray(r.output)
        self.control = np.asarray(r.control)
        self.output_error = np.asarray(r.output_error)
        self.control_error = np.asarray(r.control_error)
        self.signal = r.signal.name
        self.success = bool(r.success)
        self.message = r.message
        self._loop = loop

    def __iter__(self):
        return iter((self.time, self.outputs))

    def step_info(self, SettlingTimeThreshold=0.02, RiseTimeLimits=(0.1, 0.9)):
        """Step metrics (python-control's ``step_info`` fields plus ``iae``, ``ise``, ``itae``,
        ``itse`` of the error y_final - y and ``peak_control`` = max |u|) against the exact final
        value of the loop; a ``StepMetrics`` with read-only attributes."""
        if not self.success:
            raise ValueError(f"step_info needs a computed response: {self.message}")
        lo, hi = (real(v, "RiseTimeLimits", finite=True) for v in RiseTimeLimits)
        which = "T" if self.signal == "reference" else "GS"
        yfinal = self._loop._c.dc_gain(_which(which))
        return _core.step_metrics(self.time, self.outputs, self.control, yfinal,
                                  real(SettlingTimeThreshold, "SettlingTimeThreshold", finite=True), lo, hi)

    def plot(self, ax=None, **kwargs):
        """Plot y (top) and u (bottom) against time; returns the two axes."""
        if ax is None:
            _, ax = _plt().subplots(2, 1, sharex=True)
        ax_y, ax_u = ax
        label = kwargs.pop("label", self.signal)
        ax_y.plot(self.time, self.outputs, label=label, **kwargs)
        ax_u.plot(self.time, self.control, label=label, **kwargs)
        ax_y.set_ylabel("y")
        ax_u.set_ylabel("u")
        ax_u.set_xlabel("Time (s)")
        ax_y.set_title(f"Closed-loop {self.signal} step")
        for a in ax:
            a.grid(True, alpha=0.3)
        return ax_y, ax_u


class FeedbackLoop:
    """Unity negative feedback of a plant ``G`` and a controller ``C`` (build it with
    :func:`feedback_loop`). Evaluates ``L = C G``, ``S = 1/(1+L)``, ``T = L/(1+L)``,
    ``CS = C/(1+L)`` (reference to u) and ``GS = G/(1+L)`` (load disturbance to y) exactly,
    delay included."""

    def __init__(self, c):
        if not isinstance(c, _core.FeedbackLoop):
            raise TypeError("build a FeedbackLoop with fracpp.control.feedback_loop(G, C)")
        self._c = c
        self._ms = None
        self._mt = None

    delay = property(lambda self: self._c.delay, doc="Dead time of L (controller and plant delays added).")

    def _eval(self, which, s):
        a = np.asarray(s, dtype=complex)
        out = np.asarray(self._c.evaluate(_which(which), np.ascontiguousarray(a.reshape(-1))))
        return out.reshape(a.shape) if a.ndim else complex(out[0])

    def L(self, s):
        """Loop gain C(s) G(s) at complex points."""
        return self._eval("L", s)

    def S(self, s):
        """Sensitivity 1 / (1 + L(s))."""
        return self._eval("S", s)

    def T(self, s):
        """Complementary sensitivity L / (1 + L)."""
        return self._eval("T", s)

    def CS(self, s):
        """C / (1 + L): reference to controller output."""
        return self._eval("CS", s)

    def GS(self, s):
        """G / (1 + L): load disturbance at the plant input to output."""
        return self._eval("GS", s)

    def dcgain(self, which="T"):
        """The transfer's limit at s -> 0+ (exact with integral action)."""
        return self._c.dc_gain(_which(which))

    def frequency_response(self, omega, which="L"):
        """Magnitude, continuous phase (rad) and omega of ``which`` ("L", "S", "T", "CS", "GS")
        at increasing omega >= 0."""
        w = vector(omega, "omega")
        mag, phase = self._c.frequency_response(_which(which), w)
        return FrequencyResponse(np.asarray(mag), np.asarray(phase), w)

    def peak_sensitivity(self, omega_min=1e-4, omega_max=1e4, points_per_decade=100):
        """(Ms, omega) with Ms = sup |S(jw)| (omega = inf when approached at high frequency)."""
        p = self._c.peak_sensitivity(real(omega_min, "omega_min"), real(omega_max, "omega_max"),
                                     integer(points_per_decade, "points_per_decade", 2))
        return p.value, p.omega

    def peak_complementary(self, omega_min=1e-4, omega_max=1e4, points_per_decade=100):
        """(Mt, omega) with Mt = sup |T(jw)|."""
        p = self._c.peak_complementary(real(omega_min, "omega_min"), real(omega_max, "omega_max"),
                                       integer(points_per_decade, "points_per_decade", 2))
        return p.value, p.omega

    @property
    def Ms(self):
        """Maximum sensitivity sup |S(jw)| (default scan 1e-4 to 1e4 rad/s)."""
        if self._ms is None:
            self._ms = self.peak_sensitivity()
        return self._ms[0]

    @property
    def Mt(self):
        """Maximum complementary sensitivity sup |T(jw)|."""
        if self._mt is None:
            self._mt = self.peak_complementary()
        return self._mt[0]

    def margins(self, omega_min=1e-4, omega_max=1e4, points_per_decade=200):
        """Gain and phase margins of L (python-control's definitions); unpacks as
        ``gm, pm, sm, wpc, wgc, wms`` with sm = 1 / Ms; ``delay_margin`` is an attribute."""
        m = self._c.margins(real(omega_min, "omega_min"), real(omega_max, "omega_max"),
                            integer(points_per_decade, "points_per_decade", 2))
        ms, wms = self.peak_sensitivity(omega_min, omega_max)
        out = StabilityMargins(m.gain_margin, m.phase_margin_deg, 1.0 / ms, m.phase_crossover, m.gain_crossover,
                               wms, np.asarray(m.phase_crossovers), np.asarray(m.gain_crossovers))
        out.delay_margin = m.delay_margin
        return out

    def stability(self):
        """Nyquist count Z = N + P of the closed-loop poles in Re s > 0 (``LoopStability``:
        ``success``, ``stable``, ``closed_loop_rhp_poles``, ``open_loop_rhp_poles``,
        ``encirclements``, ``error``, ``min_return_difference``, ``omega_min``, ``omega_max``,
        ``message``). ValueError for an improper loop."""
        return self._c.stability()

    def _default_times(self):
        m = self._c.margins()
        wgc = m.gain_crossover
        horizon = 10.0 * (self.delay + 2 * np.pi / wgc) if np.isfinite(wgc) and wgc > 0 else 10.0 * (1 + self.delay)
        return np.linspace(0.0, horizon, 500)

    def step_response(self, timepts=None, signal="reference", nodes=0, tol=1e-6):
        """Closed-loop step response to a unit set point (``signal="reference"``) or a unit load
        disturbance at the plant input (``"disturbance"``).

        Parameters
        ----------
        timepts : array_like or float, optional
            Times >= 0, or a final time (500 points from 0); default ten times the delay plus a
            crossover period.
        nodes : int
            de Hoog terms of the delay-free pieces (0: default 24).
        tol : float
            success when the error estimate is <= tol * max(1, max |y|).

        Returns
        -------
        LoopStepResponse

        Notes
        -----
        With a delay ``Ld`` in the loop and a stable delay-free loop, ``1 / (1 + L)`` is split into
        delay-free closed-loop pieces shifted exactly by multiples of ``Ld`` (de Hoog) and a smooth
        remainder inverted by one Fourier series over the whole horizon (Dubner & Abate 1968,
        Durbin 1974), so the accuracy holds on long horizons (about 1e-7 at 440 s on the issue's
        12.8 e^{-s}/(16.7 s^0.5 + 1) with its FO-PI).
        """
        if timepts is None:
            t = self._default_times()
        else:
            t = np.asarray(timepts, dtype=float)
            if t.ndim == 0:
                t = np.linspace(0.0, real(float(t), "timepts"), 500)
            t = vector(t, "timepts")
        r = self._c.step_response(t, _signal(signal), integer(nodes, "nodes", 0), real(tol, "tol"))
        return LoopStepResponse(r, self)

    def step_info(self, timepts=None, signal="reference", **kwargs):
        """Step metrics of :meth:`step_response` (see :meth:`LoopStepResponse.step_info`)."""
        return self.step_response(timepts, signal).step_info(**kwargs)

    def _omega(self, omega):
        if omega is not None:
            return vector(omega, "omega")
        wgc = self._c.margins().gain_crossover
        centre = wgc if np.isfinite(wgc) and wgc > 0 else 1.0
        return np.logspace(np.log10(centre) - 3, np.log10(centre) + 2, 1000)

    def bode_plot(self, omega=None, which="L", ax=None, **kwargs):
        """Bode magnitude (dB) and continuous phase (deg) of ``which``; returns the two axes."""
        mag, phase, w = self.frequency_response(self._omega(omega), which)
        if ax is None:
            _, ax = _plt().subplots(2, 1, sharex=True)
        ax_mag, ax_phase = ax
        ax_mag.semilogx(w, 20 * np.log10(mag), **kwargs)
        ax_phase.semilogx(w, np.degrees(phase), **kwargs)
        ax_mag.set_ylabel("Magnitude (dB)")
        ax_phase.set_ylabel("Phase (deg)")
        ax_phase.set_xlabel("Frequency (rad/s)")
        ax_mag.set_title(f"Bode plot of {which}")
        for a in ax:
            a.grid(True, which="both", alpha=0.3)
        return ax_mag, ax_phase

    def nyquist_plot(self, omega=None, ax=None, window=None, **kwargs):
        """Nyquist curve of L (solid for w > 0, dashed mirror) with the point -1 and the Ms circle
        (centre -1, radius 1/Ms, which the curve touches); returns the axes.

        ``window``: half-width of the view around the origin (default: the whole curve, or
        ``2 + 1/Ms`` when integral action sends the curve to infinity at low frequency, so that
        the region around -1 stays visible).
        """
        w = self._omega(omega)
        g = self.L(1j * w)
        if ax is None:
            _, ax = _plt().subplots()
        (line,) = ax.plot(g.real, g.imag, **kwargs)
        ax.plot(g.real, -g.imag, "--", color=line.get_color())
        ax.plot([-1], [0], "r+", markersize=10)
        theta = np.linspace(0, 2 * np.pi, 361)
        ms = self.Ms
        ax.plot(-1 + np.cos(theta) / ms, np.sin(theta) / ms, ":", color="gray", label=f"Ms = {ms:.3g}")
        ax.set_xlabel("Re L(jw)")
        ax.set_ylabel("Im L(jw)")
        ax.legend(loc="best")
        ax.grid(True, alpha=0.3)
        if window is None and np.max(np.abs(g)) > 20.0:
            window = 2.0 + 1.0 / ms
        if window is not None:
            half = real(window, "window")
            if not half > 0:
                raise ValueError(f"window must be > 0, got {window}")
            ax.set_xlim(-half, half)
            ax.set_ylim(-half, half)
            ax.set_aspect("equal", adjustable="box")
        else:
            ax.set_aspect("equal", adjustable="datalim")
        return ax

    def step_plot(self, timepts=None, ax=None):
        """Set-point and load-disturbance steps (y top, u bottom) in one figure; returns the axes."""
        if ax is None:
            _, ax = _plt().subplots(2, 1, sharex=True)
        for signal in _SIGNALS:
            r = self.step_response(timepts, signal)
            if len(r.time) and len(r.outputs):
                # A response whose error estimate exceeds tol is drawn and says so in its label.
                r.plot(ax=ax, label=signal if r.success else f"{signal} (accuracy not assured)")
        ax[0].set_title("Closed-loop steps")
        ax[0].legend(loc="best")
        return ax


class MimoLoopStepResponse:
    """Step-response matrix of a decentralized loop.

    Attributes
    ----------
    signal : str
        ``"reference"`` or ``"disturbance"``: what column j of the matrix is a unit step of.
    time : ndarray
    outputs : ndarray, shape (n, n, ntimes)
        ``outputs[i, j]``: output i for a unit step on reference j, or of load disturbance at plant
        input j (off-diagonal: interactions).
    inputs : ndarray, shape (n, n, ntimes)
        Plant inputs from the controllers (after the decoupler, before the disturbance is added),
        laid out as ``outputs``.
    output_error, input_error : ndarray
        de Hoog error estimates, shaped like the signals.
    success, message
        As :class:`LoopStepResponse`.

    Unpacks as ``t, y``.
    """

    def __init__(self, r, n):
        self.signal = r.signal.name
        self.time = np.asarray(r.time)
        shape = (n, n, self.time.size) if r.success or np.size(r.outputs) else (n, n, 0)
        self.outputs = np.asarray(r.outputs).reshape(shape)
        self.inputs = np.asarray(r.inputs).reshape(shape)
        self.output_error = np.asarray(r.output_error).reshape(shape)
        self.input_error = np.asarray(r.input_error).reshape(shape)
        self.success = bool(r.success)
        self.message = r.message

    def __iter__(self):
        return iter((self.time, self.outputs))

    def plot(self, ax=None, **kwargs):
        """An n x n grid of axes, panel (i, j) the response of output i to step j (reference j,
        or the load disturbance at plant input j)."""
        n = self.outputs.shape[0]
        if ax is None:
            _, ax = _plt().subplots(n, n, sharex=True, squeeze=False)
        for i in range(n):
            for j in range(n):
                a = ax[i][j]
                a.plot(self.time, self.outputs[i, j], **kwargs)
                src = f"r{j + 1}" if self.signal == "reference" else f"d{j + 1}"
                a.set_title(f"{src} -> y{i + 1}" + ("" if i == j else " (interaction)"), fontsize=9)
                a.grid(True, alpha=0.3)
        for j in range(n):
            ax[n - 1][j].set_xlabel("Time (s)")
        return ax


class MimoFeedbackLoop:
    """Decentralized control of a square process: controller k on error ``r_k - y_k``, the
    decoupler ``D`` (identity if absent) from the controller outputs to the plant inputs, so
    ``L = P D K`` with ``K = diag(C_1, ..., C_n)``. Build it with :func:`feedback_loop`."""

    def __init__(self, c):
        if not isinstance(c, _core.MimoFeedbackLoop):
            raise TypeError("build a MimoFeedbackLoop with fracpp.control.feedback_loop(P, [C1, C2, ...])")
        self._c = c

    size = property(lambda self: self._c.size, doc="Number of loops n.")

    def _eval(self, which, s):
        a = np.asarray(s, dtype=complex)
        n = self.size
        out = self._c.evaluate_points(_which(which), np.ascontiguousarray(a.reshape(-1)))
        return out.reshape(a.shape + (n, n))

    def L(self, s):
        """L(s) = P D K, shape ``s.shape + (n, n)``."""
        return self._eval("L", s)

    def S(self, s):
        """S(s) = (I + L)^-1."""
        return self._eval("S", s)

    def T(self, s):
        """T(s) = (I + L)^-1 L (references to outputs)."""
        return self._eval("T", s)

    def stability(self):
        """Generalized Nyquist count on det(I + L) (``LoopStability``, as
        :meth:`FeedbackLoop.stability`)."""
        return self._c.stability()

    def step_response(self, timepts, nodes=0, tol=1e-6, *, signal="reference"):
        """Every unit step to every output and plant input (:class:`MimoLoopStepResponse`).

        Parameters
        ----------
        timepts : array_like or float
            Times >= 0, or a final time (500 points from 0).
        nodes : int
            de Hoog terms (0: default 24).
        tol : float
            success when the error estimate is <= tol * max(1, max |signal|).
        signal : {"reference", "disturbance"}
            Column j is a unit step on reference j (outputs ``T / s``, plant inputs
            ``D K S / s``) or a unit load disturbance added at plant input j (outputs
            ``S P / s``, plant inputs ``-D K S P / s``), as :meth:`FeedbackLoop.step_response`.

        Examples
        --------
        >>> P = fracpp.TfMatrix([["exp(-s)/(s + 1)", "0"], ["0.2/(s + 1)", "exp(-s)/(s + 1)"]])
        >>> pi = fracpp.control.fopi(0.5, 0.4, 1.0)
        >>> loop = fracpp.control.feedback_loop(P, [pi, pi])
        >>> r = loop.step_response(np.linspace(0, 30, 61), signal="disturbance")
        >>> r.outputs.shape
        (2, 2, 61)
        """
        t = np.asarray(timepts, dtype=float)
        if t.ndim == 0:
            t = np.linspace(0.0, real(float(t), "timepts"), 500)
        t = vector(t, "timepts")
        r = self._c.step_response(t, _signal(signal), integer(nodes, "nodes", 0), real(tol, "tol"))
        return MimoLoopStepResponse(r, self.size)


def _is_matrix(G):
    if isinstance(G, (TfMatrix, list, tuple)):
        return True
    if isinstance(G, (str, numbers.Real)):
        return False
    try:
        return _is_mimo(_system(G))
    except ValueError:
        return False


def _matrix(x, name):
    if isinstance(x, Decoupler):
        if x.D is None:
            raise ValueError(f"{name} has no series decoupler D ({x.message})")
        x = x.D
    try:
        return x if isinstance(x, TfMatrix) else TfMatrix(x)
    except ValueError as err:
        raise ValueError(f"{name} must be a TfMatrix, a Decoupler or a nested list of elements: {err}") from None


def feedback_loop(G, C=1.0, decoupler=None):
    """Unity negative feedback loop of a plant ``G`` and a controller ``C``.

    Parameters
    ----------
    G : system
        The plant: a Fotf (delay allowed) or FotfSum, a SISO python-control TransferFunction, a
        string for :func:`~fracpp.tf`, or a number. A square :class:`~fracpp.TfMatrix` (or a
        MIMO python-control TransferFunction) gives a decentralized loop.
    C : FoPid or system, or a list of them for a MIMO plant
        An FO-PID of any form (the power forms too, which are no transfer functions) or any
        system ``G`` may be; for a MIMO plant one controller per loop (controller k closes the
        loop from output k to the k-th decoupler input).
    decoupler : Decoupler, TfMatrix or nested list, optional
        MIMO only: the series decoupler D (e.g. ``fracpp.decoupler(P)``), identity if omitted.

    Returns
    -------
    FeedbackLoop or MimoFeedbackLoop

    Examples
    --------
    >>> loop = feedback_loop("exp(-s)/s", 0.5)
    >>> loop.stability().stable
    True
    """
    if _is_matrix(G):
        P = _matrix(G, "G")
        if isinstance(C, (FoPid, str)) or not hasattr(C, "__len__"):
            raise ValueError(f"C must be a list of {P.noutputs} controllers for a {P.noutputs} x {P.ninputs} plant")
        cs = [c._c if isinstance(c, FoPid) else _siso(c, f"C[{k}]") for k, c in enumerate(C)]
        D = None if decoupler is None else _matrix(decoupler, "decoupler")._c
        return MimoFeedbackLoop(_core.MimoFeedbackLoop(P._c, cs, D))
    if decoupler is not None:
        raise ValueError("decoupler applies to a MIMO plant only")
    plant = _siso(G, "G")
    if isinstance(C, FoPid):
        return FeedbackLoop(_core.FeedbackLoop(plant, C._c))
    return FeedbackLoop(_core.FeedbackLoop(plant, _siso(C, "C")))
