"""Real-time stepping of fractional-order models: :class:`FractionalStepper` advances a model one
sample at a time (``step``) or over a block of input samples (``run``, the loop runs in C++),
with exact (``memory="full"``) or bounded (``memory="bounded"``) memory of the past.

Models are :class:`PseudoStateSpace` (linear, ``D^alpha x = A x + B u``, ``y = C x + D u``; any
object with attributes ``A, B, C, D, alpha`` is accepted) or :class:`CallableFodeModel` (a Python
right-hand side: the slow path, one Python call per evaluation).
"""
import numpy as np

from . import _core
from ._validate import matrix

__all__ = ["PseudoStateSpace", "CallableFodeModel", "FractionalStepper", "kernel_soe", "simulate_rational",
           "RationalResponse"]




def _orders(alpha, n_states):
    a = np.atleast_1d(np.asarray(alpha, dtype=float))
    if a.ndim != 1 or a.size not in (1, n_states):
        raise ValueError(f"alpha must be a scalar or have {n_states} entries, got shape {np.shape(alpha)}")
    if not np.all(np.isfinite(a)) or np.any(a <= 0) or np.any(a >= 2):
        raise ValueError(f"alpha must be in (0, 2), got {alpha}")
    return np.full(n_states, a[0]) if a.size == 1 else a


class PseudoStateSpace:
    """Linear pseudo state space ``D^alpha x = A x + B u``, ``y = C x + D u`` (Caputo).

    Parameters
    ----------
    A, B, C : array_like
        n x n, n x m and p x n matrices (1-D B is a column, 1-D C a row).
    D : array_like, optional
        p x m feedthrough, zero by default.
    alpha : float or array_like
        Commensurate order, or one order per state, each in (0, 2).

    Examples
    --------
    The dissertation's example (eq. 2.95):

    >>> sys = fracpp.PseudoStateSpace([[0, 1], [-0.1, -0.2]], [0, 1], [0.1, 0.3], alpha=0.7)
    """

    def __init__(self, A, B, C, D=None, alpha=0.5):
        self.A = matrix(A, "A")
        n = self.A.shape[0]
        if self.A.shape != (n, n):
            raise ValueError(f"A must be square, got shape {self.A.shape}")
        B = np.asarray(B, dtype=float)
        self.B = matrix(B.reshape(-1, 1) if B.ndim == 1 else B, "B", rows=n)
        self.C = matrix(C, "C", cols=n)
        self.D = (np.zeros((self.C.shape[0], self.B.shape[1])) if D is None
                  else matrix(D, "D", rows=self.C.shape[0], cols=self.B.shape[1]))
        self.alpha = _orders(alpha, n)

    @property
    def nstates(self):
        return self.A.shape[0]

    @property
    def ninputs(self):
        return self.B.shape[1]

    @property
    def noutputs(self):
        return self.C.shape[0]

    def __repr__(self):
        return (f"PseudoStateSpace(nstates={self.nstates}, ninputs={self.ninputs}, "
                f"noutputs={self.noutputs}, alpha={self.alpha.tolist()})")


class CallableFodeModel:
    """A nonlinear model ``D^alpha x = rhs(t, x, u)``, ``y = output(t, x, u)`` given by Python callables.

    Slow path: the stepper calls back into Python at every evaluation (several per step for the
    Newton iteration). For speed, write the model in C++ as a ``fracpp::FodeModel``.

    Parameters
    ----------
    rhs : callable ``rhs(t, x, u) -> array (n_states,)``
    n_states, n_inputs : int
    alpha : float or array_like, each in (0, 2)
    output : callable ``output(t, x, u) -> array (n_outputs,)``, optional (default ``y = x``)
    n_outputs : int, optional (needed with ``output``)
    jac : callable ``jac(t, x, u) -> array (n_states, n_states)``, optional (finite differences otherwise)
    """

    def __init__(self, rhs, n_states, n_inputs, alpha, output=None, n_outputs=None, jac=None):
        if not callable(rhs):
            raise ValueError("rhs must be callable")
        if output is not None and n_outputs is None:
            raise ValueError("n_outputs is needed when output is given")
        self.rhs, self.output, self.jac = rhs, output, jac
        self.nstates, self.ninputs = int(n_states), int(n_inputs)
        if self.nstates < 1 or self.ninputs < 0:
            raise ValueError("n_states must be >= 1 and n_inputs >= 0")
        self.noutputs = self.nstates if output is None else int(n_outputs)
        self.alpha = _orders(alpha, self.nstates)


class FractionalStepper:
    """Advance a fractional-order model one sample at a time.

    The k-th call to :meth:`step` (k = 0, 1, ...) takes the input u(t_k), t_k = k dt, and returns the
    output y(t_k); the first call returns the output at the initial state. The scheme is the
    implicit fractional trapezoidal rule (product integration, piecewise-linear right-hand side).
    With ``memory="bounded"`` the history older than ``window`` steps is compressed into a fixed set
    of exponential modes (sum-of-exponentials kernel approximation with relative accuracy ``tol``),
    so the cost per step and the memory do not grow; ``memory="full"`` keeps the whole history
    (cost per step grows with the number of steps: the reference).

    Parameters
    ----------
    model : PseudoStateSpace, CallableFodeModel or an object with ``A, B, C, D, alpha``
    dt : float
        Sampling period, > 0.
    memory : {"bounded", "full"}
    tol : float
        Relative accuracy of the kernel compression, in [1e-14, 1e-2] (bounded memory).
    window : int
        Steps treated with exact weights before the compressed history.
    horizon_steps : float
        The compression holds ``tol`` for times up to ``horizon_steps * dt``.
    max_iterations, newton_tol :
        Newton iteration limits for nonlinear models.

    A step whose state is not finite or whose Newton iteration fails raises RuntimeError naming the
    step; the stepper then refuses to step until :meth:`reset`.

    Examples
    --------
    >>> sys = fracpp.PseudoStateSpace([[-1.0]], [1.0], [1.0], alpha=0.5)
    >>> stepper = fracpp.FractionalStepper(sys, dt=0.01)
    >>> y0 = stepper.step(1.0)          # output at t = 0
    >>> y = stepper.run(np.ones(1000))  # the next 1000 samples, looped in C++
    """

    def __init__(self, model, dt, memory="bounded", tol=1e-8, window=8, horizon_steps=1e8,
                 max_iterations=50, newton_tol=1e-12):
        opts = (float(dt), str(memory), float(tol), int(window), float(horizon_steps),
                int(max_iterations), float(newton_tol))
        if isinstance(model, CallableFodeModel):
            self._s = _core._FractionalStepper(model.rhs, model.nstates, model.ninputs, model.alpha,
                                               model.output, model.noutputs, model.jac, *opts)
        elif all(hasattr(model, k) for k in ("A", "B", "C", "alpha")):
            if not isinstance(model, PseudoStateSpace):
                model = PseudoStateSpace(model.A, model.B, model.C, getattr(model, "D", None), model.alpha)
            self._s = _core._FractionalStepper(model.A, model.B, model.C, model.D, model.alpha, *opts)
        else:
            raise ValueError("model must be a PseudoStateSpace, a CallableFodeModel or have A, B, C, D, alpha")
        self.model = model

    @property
    def dt(self):
        return self._s.dt

    @property
    def memory(self):
        return "bounded" if self._s.n_modes > 0 else "full"

    @property
    def n_modes(self):
        """Number of exponential modes (all states; 0 for full memory)."""
        return self._s.n_modes

    @property
    def memory_bytes(self):
        """Bytes of history kept (constant for bounded memory)."""
        return self._s.memory_bytes

    @property
    def steps_taken(self):
        return self._s.steps_taken

    @property
    def failed(self):
        return self._s.failed

    @property
    def message(self):
        return self._s.message

    def _input(self, u):
        u = np.atleast_1d(np.asarray(u, dtype=float))
        if u.ndim != 1 or u.size != self._s.n_inputs:
            raise ValueError(f"u must have {self._s.n_inputs} elements, got shape {u.shape}")
        return u

    def step(self, u):
        """Take u(t_k) (scalar or array of n_inputs), return y(t_k) as an array of n_outputs."""
        return self._s.step(self._input(u))

    def run(self, u_samples):
        """Run over input samples, shape (n_inputs, n_steps) (1-D for one input); returns outputs of
        shape (n_outputs, n_steps) (1-D when the input was 1-D and there is one output). Continues
        from the current state."""
        u = np.asarray(u_samples, dtype=float)
        squeeze = u.ndim == 1
        if squeeze:
            u = u.reshape(1, -1)
        if u.ndim != 2 or u.shape[0] != self._s.n_inputs:
            raise ValueError(f"u_samples must have shape ({self._s.n_inputs}, n_steps), got {np.shape(u_samples)}")
        if not np.all(np.isfinite(u)):
            raise ValueError("u_samples must be finite")
        y = self._s.run(u)
        return y[0] if squeeze and y.shape[0] == 1 else y

    def reset(self, x0=None, dx0=None):
        """Back to t = 0 with state x0 (zero by default); dx0 is x'(0) for states of order above 1."""
        n = self._s.n_states
        if x0 is None and dx0 is None:
            self._s.reset()
            return
        x0 = np.zeros(n) if x0 is None else np.atleast_1d(np.asarray(x0, dtype=float))
        dx0 = np.zeros(n) if dx0 is None else np.atleast_1d(np.asarray(dx0, dtype=float))
        if x0.shape != (n,):
            raise ValueError(f"x0 must have {n} elements, got shape {x0.shape}")
        if dx0.shape != (n,):
            raise ValueError(f"dx0 must have {n} elements, got shape {dx0.shape}")
        self._s.reset(x0, dx0)

    def state(self):
        """x(t_k) after the last step."""
        return self._s.state()

    def time_per_step(self, n_steps=100000):
        """Seconds per step, measured over n_steps steps run in C++ (advances the stepper)."""
        return self._s._time_per_step(int(n_steps))

    def __repr__(self):
        return (f"FractionalStepper(dt={self.dt}, memory={self.memory!r}, n_modes={self.n_modes}, "
                f"steps_taken={self.steps_taken})")


def kernel_soe(alpha, t_min, t_max, tol=1e-8):
    """Sum-of-exponentials approximation ``t^power * sum(w * exp(-s t))`` of t^(alpha-1)/Gamma(alpha)
    on [t_min, t_max] with relative error at most tol. Returns ``(s, w, power, measured_error)``."""
    return _core.fractional_kernel_soe(float(alpha), float(t_min), float(t_max), float(tol))


class RationalResponse:
    """Result of :func:`simulate_rational`: ``time``, ``outputs`` (1-D for one input and one output,
    else (n_outputs, n_times)), ``states`` (n_states, n_times), ``success``, ``message``, the band and
    order used (``omega_b``, ``omega_h``, ``order``), ``n_ode_states`` and CVODE's ``n_steps`` and
    ``n_rhs_evals``. Unpacks as ``t, y = response``."""

    def __init__(self, raw, squeeze):
        self.time = raw["t"]
        self.outputs = raw["y"][0] if squeeze else raw["y"]
        self.states = raw["x"]
        for key in ("success", "message", "omega_b", "omega_h", "order", "n_ode_states", "n_steps",
                    "n_rhs_evals"):
            setattr(self, key, raw[key])

    def __iter__(self):
        return iter((self.time, self.outputs))

    def __repr__(self):
        return (f"RationalResponse(success={self.success}, n_times={self.time.size}, order={self.order}, "
                f"band=[{self.omega_b:.3g}, {self.omega_h:.3g}], n_steps={self.n_steps})")


def simulate_rational(model, t, u=None, x0=None, dx0=None, omega_b=None, omega_h=None, order=None,
                      method="oustaloup", rtol=1e-8, atol=1e-10, max_steps=200000):
    """Simulate a linear pseudo state space through rational approximation and SUNDIALS CVODE.

    Each fractional integrator 1/s^alpha_i is replaced by an Oustaloup (``method="oustaloup"``) or
    refined Oustaloup (``"refined"``) realization over [omega_b, omega_h] with 2N+1 pole/zero pairs,
    and the integer-order ODE is integrated by CVODE (BDF, adaptive step, dense output at ``t``), the
    route of RIOTS-based FO control (dissertation sec. 4.3). The input is linearly interpolated.

    Defaults: omega_b = 1e-4 / T, omega_h = 100 / dt_min, N = ceil(log10(omega_h/omega_b)/2) + 2.
    Not accurate outside the band: below omega_b the approximation has a finite DC gain, so the late
    response (t >> 1/omega_b) and the steady state of slow or integrating plants are wrong (e.g.
    D^0.5 x = -0.01 x + u settles at 1/(0.01 + 1/G(0)), not 100); above omega_h the first samples are.

    Parameters
    ----------
    model : PseudoStateSpace (or an object with A, B, C, D, alpha), or CallableFodeModel (nonlinear:
        the algebraic loop through the realization's feedthrough is solved by Newton's method at
        every CVODE evaluation; slow path, Python calls per evaluation)
    t : array_like, strictly increasing output times; t[0] is the initial time
    u : array_like, (n_inputs, n_times) or 1-D for one input; zero if omitted
    x0, dx0 : initial state (and derivative, used for orders above 1), zero by default
    rtol, atol : CVODE tolerances

    Returns
    -------
    RationalResponse (``success`` False with a ``message`` if CVODE failed).
    """
    callable_model = isinstance(model, CallableFodeModel)
    if not callable_model and not isinstance(model, PseudoStateSpace):
        if not all(hasattr(model, k) for k in ("A", "B", "C", "alpha")):
            raise ValueError("model must be a PseudoStateSpace, a CallableFodeModel or have A, B, C, D, alpha")
        model = PseudoStateSpace(model.A, model.B, model.C, getattr(model, "D", None), model.alpha)
    t = np.asarray(t, dtype=float)
    if t.ndim != 1:
        raise ValueError(f"t must be 1-D, got shape {t.shape}")
    if u is None:
        u = np.zeros((model.ninputs, t.size))
    u = np.asarray(u, dtype=float)
    if u.ndim == 1:
        u = u.reshape(1, -1)
    if u.shape != (model.ninputs, t.size):
        raise ValueError(f"u must have shape ({model.ninputs}, {t.size}), got {u.shape}")
    n = model.nstates
    x0 = np.zeros(n) if x0 is None else np.atleast_1d(np.asarray(x0, dtype=float))
    dx0 = np.zeros(n) if dx0 is None else np.atleast_1d(np.asarray(dx0, dtype=float))
    for name, value in (("omega_b", omega_b), ("omega_h", omega_h)):
        if value is not None and not (np.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be > 0, got {value}")
    if order is not None and not (1 <= int(order) <= 50):
        raise ValueError(f"order must be in [1, 50], got {order}")
    opts = (0.0 if omega_b is None else float(omega_b), 0.0 if omega_h is None else float(omega_h),
            0 if order is None else int(order), str(method), float(rtol), float(atol), int(max_steps))
    if callable_model:
        raw = _core.simulate_rational_callable(model.rhs, model.nstates, model.ninputs, model.alpha, model.output,
                                               model.noutputs, model.jac, t, u, x0, dx0, *opts)
    else:
        raw = _core.simulate_rational(model.A, model.B, model.C, model.D, model.alpha, t, u, x0, dx0, *opts)
    return RationalResponse(raw, squeeze=model.ninputs == 1 and model.noutputs == 1)
