"""The real-time FO-PID block (``FoPidBlock``) and the time-domain simulation of its loop
(``simulate_loop``), both running sample by sample in C++ (``fracpp::control::FoPidBlock``,
``fracpp::control::simulate_loop``).
"""
import numpy as np

from .. import _core
from .._validate import choice, integer, real, vector
from ..lti import _as_fotf
from .pid import FoPid

__all__ = ["FoPidBlock", "LoopResponse", "simulate_loop"]

_REALIZATIONS = ("kernel", "oustaloup", "cfe")
_ANTIWINDUP = ("none", "back_calculation", "conditional")


def _controller(C):
    if isinstance(C, FoPid):
        return C._c
    if isinstance(C, _core.FoPid):
        return C
    raise ValueError(f"C must be an FoPid (fracpp.control.fopid, fopi, ...), got {type(C).__name__}")


def _options(dt, realization="kernel", u_min=-np.inf, u_max=np.inf, rate_limit=np.inf, antiwindup="none",
             tracking_gain=None, b=1.0, c=1.0, omega_b=1e-3, omega_h=None, order=5, tol=1e-8, window=8,
             horizon_steps=1e8, transfer_time=None):
    return _core.FoPidBlockOptions(
        dt=real(dt, "dt"), realization=choice(realization, _REALIZATIONS, "realization"),
        omega_b=real(omega_b, "omega_b"), omega_h=0.0 if omega_h is None else real(omega_h, "omega_h"),
        order=integer(order, "order"), tol=real(tol, "tol"), window=integer(window, "window"),
        horizon_steps=real(horizon_steps, "horizon_steps"), u_min=real(u_min, "u_min"),
        u_max=real(u_max, "u_max"), rate_limit=real(rate_limit, "rate_limit"),
        antiwindup=choice(antiwindup, _ANTIWINDUP, "antiwindup"),
        tracking_gain=0.0 if tracking_gain is None else real(tracking_gain, "tracking_gain"),
        b=real(b, "b"), c=real(c, "c"),
        transfer_time=0.0 if transfer_time is None else real(transfer_time, "transfer_time"))


class FoPidBlock:
    """Real-time discrete FO-PID block for sampling time ``dt``.

    ``u = Kp (b r - y) + I^lam[Ki (r - y) + aw] + Kd D^mu/(Tf s + 1)[c r - y]``, then output limits
    and a slew limit. Construction allocates; :meth:`update` does not.

    Parameters
    ----------
    C : FoPid
        The controller (parallel form; a power form only with a whole power).
    dt : float
        Sampling time, > 0.
    realization : {"kernel", "oustaloup", "cfe"}
        "kernel": product integration of the samples' piecewise-linear interpolant with the old
        history compressed into exponential modes (exact to ``tol``, no band); "oustaloup" / "cfe":
        second-order sections of the approximations of each fractional power on
        ``[omega_b, omega_h]`` (``omega_h`` defaults to a tenth of Nyquist) of ``order``.
    u_min, u_max : float
        Output limits (u_min < u_max).
    rate_limit : float
        Maximum ``|du/dt|`` (> 0).
    antiwindup : {"none", "back_calculation", "conditional"}
        Back-calculation feeds ``tracking_gain * (u_applied - u_unsat)`` of the previous sample into
        the integrator's input; conditional integration holds that input at 0 while the output would
        saturate and the error pushes it further. The fractional integrator's memory keeps moving
        its output in both cases.
    tracking_gain : float, optional
        Kt > 0 of back-calculation and manual tracking; default ``|Ki/Kp|``.
    b, c : float
        Set-point weights of P and D, in [0, 1] (defaults 1 and 1: the block equals C(s) acting
        on the error; ``c=0`` avoids the derivative kick).
    tol, window, horizon_steps : optional
        Kernel compression tolerance, exact-weight window and horizon in samples.
    transfer_time : float, optional
        Decay time of the bumpless-transfer bias after :meth:`set_auto` (default 10 dt).

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> block = fracpp.control.FoPidBlock(fracpp.control.fopi(1.0, 0.5, 0.7), dt=0.01)
    >>> u = block.run(np.ones(100), np.zeros(100))      # open loop, e = unit step
    """

    def __init__(self, C, dt, realization="kernel", u_min=-np.inf, u_max=np.inf, rate_limit=np.inf,
                 antiwindup="none", tracking_gain=None, b=1.0, c=1.0, omega_b=1e-3, omega_h=None, order=5,
                 tol=1e-8, window=8, horizon_steps=1e8, transfer_time=None):
        options = _options(dt, realization, u_min, u_max, rate_limit, antiwindup, tracking_gain, b, c, omega_b,
                           omega_h, order, tol, window, horizon_steps, transfer_time)
        self._b = _core.FoPidBlock(_controller(C), options)

    def update(self, r, y):
        """One sample: reference ``r`` and measurement ``y`` in, the applied output out."""
        return self._b.update(real(r, "r"), real(y, "y"))

    def preview(self, r, y):
        """The output :meth:`update` would give for ``r`` and ``y``, leaving the block unchanged."""
        return self._b.preview(real(r, "r"), real(y, "y"))

    def run(self, r, y):
        """:meth:`update` over whole arrays (equal lengths; a scalar is repeated), in C++."""
        y = vector(y, "y")
        r = vector(r, "r")
        if r.size == 1 and y.size > 1:
            r = np.full(y.size, r[0])
        if y.size == 1 and r.size > 1:
            y = np.full(r.size, y[0])
        return np.asarray(self._b.run(r, y))

    def reset(self):
        """Back to rest (zero memory, automatic mode, previous output 0)."""
        self._b.reset()

    def set_manual(self, u):
        """Manual mode with output ``u``; the integrator tracks it."""
        self._b.set_manual(real(u, "u"))

    def set_auto(self):
        """Back to automatic mode without a jump of the output."""
        self._b.set_auto()

    status = property(lambda self: self._b.status, doc="FoPidBlockStatus of the last sample.")
    output = property(lambda self: self._b.output, doc="The last applied output.")
    dt = property(lambda self: self._b.dt, doc="Sampling time.")
    n_modes = property(lambda self: self._b.n_modes, doc="Exponential modes (kernel) or sections.")
    memory_bytes = property(lambda self: self._b.memory_bytes, doc="Bytes of per-sample state.")
    tracking_gain = property(lambda self: self._b.tracking_gain, doc="Kt in use.")

    def frequency_response(self, omega):
        """``H(exp(j omega dt))`` of the linear block (e -> u, no limits), complex array."""
        return np.asarray(self._b.frequency_response(vector(omega, "omega", finite=True)))

    def realization_error(self, omega):
        """RealizationReport: the block's ``H(exp(j w dt))`` against ``C(j w)`` over ``omega``
        (``relative_error``, ``max_relative_error``, ``n_modes``, ``memory_bytes``, ``kernel_error``)."""
        return self._b.realization_error(vector(omega, "omega", finite=True))


class LoopResponse:
    """Result of :func:`simulate_loop`: ``t``, ``y``, ``u``, ``e``, ``reference``, ``disturbance``,
    ``status`` (the block's), ``success``, ``message``. Unpacks as ``t, y``; python-control names
    ``time``, ``outputs``, ``inputs`` (= u) also work."""

    def __init__(self, r):
        self._r = r
        self.t = np.asarray(r.t)
        self.y = np.asarray(r.y)
        self.u = np.asarray(r.u)
        self.e = np.asarray(r.e)
        self.reference = np.asarray(r.reference)
        self.disturbance = np.asarray(r.disturbance)

    status = property(lambda self: self._r.status)
    success = property(lambda self: self._r.success)
    message = property(lambda self: self._r.message)
    delay_samples = property(lambda self: self._r.delay_samples)
    fractional_delay = property(lambda self: self._r.fractional_delay)
    time = property(lambda self: self.t)
    outputs = property(lambda self: self.y)
    inputs = property(lambda self: self.u)

    def __iter__(self):
        return iter((self.t, self.y))

    def plot(self, axes=None):
        """Output with reference (top) and control signal (bottom); returns the two axes."""
        import matplotlib.pyplot as plt
        if axes is None:
            _, axes = plt.subplots(2, 1, sharex=True)
        top, bottom = axes
        top.plot(self.t, self.reference, "k--", lw=0.8, label="r")
        top.plot(self.t, self.y, label="y")
        top.set_ylabel("y")
        top.legend(loc="best")
        bottom.plot(self.t, self.u, label="u")
        if np.any(self.disturbance):
            bottom.plot(self.t, self.disturbance, ":", label="d")
            bottom.legend(loc="best")
        bottom.set_ylabel("u")
        bottom.set_xlabel("t")
        return axes


def _plant(G, name="G"):
    """The core Fotf of a plant given as anything :func:`fracpp.lti._as_fotf` takes (or a core
    Fotf already)."""
    return G if isinstance(G, _core.Fotf) else _as_fotf(G, name)._c


def _signal(value, n, name):
    a = vector(value, name, finite=True)
    if a.size == 1:
        return np.full(n, a[0])
    if a.size != n:
        raise ValueError(f"{name} must be a scalar or have len(t) = {n} entries, got {a.size}")
    return a


def simulate_loop(G, C, t, reference=1.0, disturbance=0.0, memory="bounded", plant_tol=1e-10, plant_window=16,
                  delay_order=3, **block_options):
    """Time-domain simulation of the unity-feedback loop r -> FoPidBlock -> u (+ d) -> G -> y.

    The plant's delay-free part is stepped by FractionalStepper (implicit fractional trapezoidal
    rule), its delay is a delay line of whole samples (plus a Lagrange FIR for a fractional part);
    second order in dt for smooth signals (an FO plant's t^alpha start after each step lowers it
    to O(dt^(1+alpha)) at fixed times). Without a whole sample of delay (also ``L = 0``) the
    algebraic loop of each sample is solved exactly.

    Parameters
    ----------
    G : Fotf or str
        Proper commensurate plant, with or without delay.
    C : FoPid
        The controller.
    t : array_like
        Uniform time grid starting at 0; ``dt = t[1] - t[0]``.
    reference, disturbance : float or array_like
        Set point and load disturbance at the plant input (scalars: steps at t = 0).
    memory : {"bounded", "full"}
        The plant stepper's memory.
    plant_tol, plant_window, delay_order
        The plant stepper's kernel tolerance and window, the Lagrange FIR order.
    **block_options
        Options of :class:`FoPidBlock` (realization, u_min, u_max, rate_limit, antiwindup, ...).

    Returns
    -------
    LoopResponse
        Unpacks as ``t, y``; also ``u``, ``e``, ``status``, ``success``, ``message``, ``plot()``.

    Examples
    --------
    >>> import numpy as np, fracpp
    >>> G = fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)")
    >>> t, y = fracpp.control.simulate_loop(G, fracpp.control.fopi(0.1, 0.05, 0.9), np.arange(0, 50, 0.01))
    """
    t = vector(t, "t", finite=True)
    if t.size < 2:
        raise ValueError(f"t must have at least 2 samples, got {t.size}")
    dt = t[1] - t[0]
    if not dt > 0 or t[0] != 0.0 or np.max(np.abs(np.diff(t) - dt)) > 1e-9 * max(1.0, abs(t[-1])):
        raise ValueError("t must be a uniform increasing grid starting at 0")
    if "dt" in block_options:
        raise ValueError("dt comes from t; do not pass it")
    options = _options(dt, **block_options)
    r = _core.simulate_loop(_plant(G), _controller(C), options, _signal(reference, t.size, "reference"),
                            _signal(disturbance, t.size, "disturbance"),
                            choice(memory, ("bounded", "full"), "memory"), real(plant_tol, "plant_tol"),
                            integer(plant_window, "plant_window"), integer(delay_order, "delay_order"))
    return LoopResponse(r)
