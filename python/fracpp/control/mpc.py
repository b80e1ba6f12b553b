"""Fractional-order model predictive control (dissertation sec. 4.3): ``Mpc``, a thin layer over
the C++ controller ``fracpp::control::Mpc`` (condensed cost of eq. 4.36 with input and move
weights, constraints of eq. 4.37, NLopt with analytic gradients, a real-time ``step``).
"""
import numpy as np

from .. import _core
from .._validate import choice, integer, matrix, real, vector

__all__ = ["Mpc", "MpcSolveStatus", "MpcStatus"]

MpcSolveStatus = _core.MpcSolveStatus
MpcStatus = _core.MpcStatus

_INPUT_MAPS = ("linear", "split_sign")
_DISTURBANCES = ("constant_output", "none")
_BOUND_SOLVERS = ("lbfgs", "ccsaq")
_SOLVERS = ("auto", "active_set", "nlopt")


def _model_arrays(model):
    """A, B, C, D, Ts, input_map of any object with those attributes (an ``MpcModel``)."""
    try:
        A, B, C, D, Ts = (getattr(model, k) for k in ("A", "B", "C", "D", "Ts"))
    except AttributeError as e:
        raise ValueError(f"model must have attributes A, B, C, D, Ts (and input_map), {e}") from None
    input_map = getattr(model, "input_map", "linear")
    input_map = getattr(input_map, "name", input_map)  # a bound enum or a string
    return (matrix(A, "model.A"), matrix(B, "model.B"), matrix(C, "model.C"), matrix(D, "model.D"),
            real(Ts, "model.Ts"), choice(str(input_map), _INPUT_MAPS, "model.input_map"))


def _per_channel(value, n, name, default):
    """``value`` (None, a scalar or n values) as n floats; None gives ``default`` (an empty array
    lets C++ apply its own default)."""
    if value is None:
        return np.array([]) if default is None else np.full(n, float(default))
    a = vector(value, name)
    if a.size == 1:
        a = np.full(n, a[0])
    if a.size != n:
        raise ValueError(f"{name} must be a scalar or have {n} entries, got {a.size}")
    return a


class Mpc:
    """Model predictive controller on a discrete prediction model (dissertation sec. 4.3).

    Minimizes, at each sample, the condensed cost (eq. 4.36 plus input and move weights)
    ``sum_{j=1..Np} |y(k+j) - r(k+j)|^2_Wy + sum_{j=0..Np-1} |u(k+j) - u_target|^2_Wu
    + sum_{j=0..Nu-1} |du(k+j)|^2_Wdu + sum_{j,i} (slack_weight eps_i(k+j)^2
    + slack_linear_weight eps_i(k+j))`` under the
    constraints of eq. 4.37: input and input-rate bounds (hard; the first move is counted from the
    last applied input), output bounds soft (one slack ``eps_i(k+j) >= 0`` per bounded output and
    sample, squared in the cost, so the problem is never infeasible; a binding bound is exceeded
    by about its multiplier / (2 slack_weight)). Moves are blocked after ``Nu``.

    Parameters
    ----------
    model : object
        Anything with numpy attributes ``A, B, C, D, Ts`` and ``input_map`` (``"linear"`` or
        ``"split_sign"``: B's first m columns take max(u, 0), the last m min(u, 0)), such as
        :class:`fracpp.control.MpcModel`. ``y(k) = C x(k) + D v``, ``x(k+1) = A x(k) + B v``.
    Np, Nu : int
        Prediction and control horizons, ``1 <= Nu <= Np``.
    wy, wu, wdu : float or array_like, optional
        Diagonal weights per output / input (scalars broadcast). Defaults: wy 1, wu 0, wdu 0.1.
        The Hessian must be positive definite (wdu > 0 makes it so).
    u_target : array_like, optional
        Input target of ``wu`` (default 0).
    u_min, u_max, du_min, du_max, y_min, y_max : float or array_like, optional
        Bounds per channel (None or +-inf: none). ``du_min < 0 < du_max``.
    slack_weight : float
        Penalty of the squared output slacks.
    slack_linear_weight : float
        Penalty of the output slacks themselves (default 0): above the multipliers of the binding
        output bounds it makes the penalty exact (no bound exceeded when it can be met). Solved
        exactly by ``solver="active_set"``.
    disturbance : {"constant_output", "none"}
        ``"constant_output"``: ``d = y_measured - y_model`` held over the horizon (offset-free
        tracking under constant disturbances and model errors for stable plants).
    time_budget : float
        Seconds per step for the solver (NLopt maxtime, the QP's time limit); inf: none.
    max_iterations : int
        Objective evaluations per step (NLopt maxeval), or active-set changes of the QP.
    bound_solver : {"lbfgs", "ccsaq"}
        NLopt algorithm when only input bounds apply (SLSQP is used with rate or output bounds).
    solver : {"auto", "active_set", "nlopt"}
        ``"active_set"``: the condensed QP solved exactly by the Goldfarb-Idnani dual active-set
        method (C++ ``DenseQp``; the soft output bounds as slack variables), linear models only;
        ``"nlopt"``: NLopt as above; ``"auto"``: active_set for linear models, nlopt for
        ``split_sign``.
    tolerance : float
        Relative tolerance of the solver.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> model = SimpleNamespace(A=[[0.9]], B=[[0.1]], C=[[1.0]], D=[[0.0]], Ts=1.0, input_map="linear")
    >>> mpc = Mpc(model, Np=20, Nu=3, u_min=-1, u_max=1)
    >>> u = mpc.step([0.0], [1.0])
    """

    def __init__(self, model, Np, Nu, *, wy=None, wu=None, wdu=None, u_target=None, u_min=None,
                 u_max=None, du_min=None, du_max=None, y_min=None, y_max=None, slack_weight=1e4,
                 disturbance="constant_output", time_budget=np.inf, max_iterations=2000,
                 bound_solver="lbfgs", tolerance=1e-12, solver="auto", slack_linear_weight=0.0):
        A, B, C, D, Ts, input_map = _model_arrays(model)
        ny = C.shape[0]
        m = B.shape[1] // 2 if input_map == "split_sign" else B.shape[1]
        self._model = (A, B, C, D, Ts, input_map)
        self._c = _core.Mpc(
            A, B, C, D, Ts, input_map, Np=integer(Np, "Np"), Nu=integer(Nu, "Nu"),
            wy=_per_channel(wy, ny, "wy", None), wu=_per_channel(wu, m, "wu", None),
            wdu=_per_channel(wdu, m, "wdu", None), u_target=_per_channel(u_target, m, "u_target", None),
            u_min=_per_channel(u_min, m, "u_min", None), u_max=_per_channel(u_max, m, "u_max", None),
            du_min=_per_channel(du_min, m, "du_min", None), du_max=_per_channel(du_max, m, "du_max", None),
            y_min=_per_channel(y_min, ny, "y_min", None), y_max=_per_channel(y_max, ny, "y_max", None),
            slack_weight=real(slack_weight, "slack_weight"),
            disturbance=choice(disturbance, _DISTURBANCES, "disturbance"),
            bound_solver=choice(bound_solver, _BOUND_SOLVERS, "bound_solver"),
            time_budget=real(time_budget, "time_budget"),
            max_iterations=integer(max_iterations, "max_iterations"), tolerance=real(tolerance, "tolerance"),
            solver=choice(solver, _SOLVERS, "solver"),
            slack_linear_weight=real(slack_linear_weight, "slack_linear_weight"))
        self.Np, self.Nu = int(Np), int(Nu)

    @property
    def ninputs(self):
        """Number of controller inputs m."""
        return self._c.n_inputs

    @property
    def noutputs(self):
        """Number of outputs ny."""
        return self._c.n_outputs

    def step(self, y, r):
        """One sample: measured outputs ``y`` (ny) and reference ``r`` (ny values held over the
        horizon, or an (ny, Np) preview whose column j-1 is r(k+j)); returns u(k) (m,)."""
        y = vector(y, "y", size=self.noutputs)
        r = np.asarray(r, dtype=float)
        if r.ndim <= 1:
            r = vector(r, "r", size=self.noutputs).reshape(-1, 1)
        elif r.shape not in ((self.noutputs, 1), (self.noutputs, self.Np)):
            raise ValueError(f"r must have {self.noutputs} values or shape ({self.noutputs}, {self.Np}), "
                             f"got shape {r.shape}")
        return self._c.step(y, np.asfortranarray(r))

    @property
    def status(self):
        """:class:`MpcStatus` of the last step: success, status, iterations (objective
        evaluations), cost, constraint_violation, output_violation, solve_time, message."""
        return self._c.status

    def reset(self, x0=None, u0=None):
        """Back to the initial state: model state ``x0`` (default zeros) and last input ``u0``
        (default zeros projected on the bounds)."""
        self._c.reset(np.array([]) if x0 is None else vector(x0, "x0"),
                      np.array([]) if u0 is None else vector(u0, "u0"))

    def predicted_outputs(self):
        """Outputs y(k+1..k+Np) of the last step's plan, shape (ny, Np)."""
        return self._c.predicted_outputs()

    def planned_inputs(self):
        """Inputs u(k..k+Np-1) of the last step's plan, shape (m, Np) (blocked after Nu)."""
        return self._c.planned_inputs()

    @property
    def state(self):
        """Model state used by the next step."""
        return self._c.state

    @property
    def last_input(self):
        """Last applied input u(k-1) (m,)."""
        return self._c.last_input

    @property
    def disturbance(self):
        """Last output-disturbance estimate (ny,)."""
        return self._c.disturbance

    def simulate(self, plant, reference, steps=None, *, x0=None, disturbance=None):
        """Closed loop on a discrete ``plant`` (same attributes as the model, same ``Ts``), in C++:
        ``y(k) = C x(k) + D v(u(k-1)) + disturbance``, ``u(k) = step(y(k), r(k))``,
        ``x(k+1) = A x(k) + B v(u(k))``.

        Parameters
        ----------
        plant : object
            Plant with A, B, C, D (and input_map).
        reference : array_like
            ny values (held) or (ny, steps).
        steps : int, optional
            Number of samples (required for a held reference).
        x0 : array_like, optional
            Initial plant state (zeros).
        disturbance : array_like, optional
            Output disturbance added to the measurement, ny values or (ny, steps).

        Returns
        -------
        y : ndarray (ny, steps)
        u : ndarray (m, steps)
        """
        A, B, C, D, _, input_map = _model_arrays(plant)
        r = np.asarray(reference, dtype=float)
        if r.ndim <= 1:
            steps = integer(steps, "steps", minimum=1)
            r = np.tile(vector(r, "reference", size=self.noutputs).reshape(-1, 1), (1, steps))
        d = np.zeros((self.noutputs, 1)) if disturbance is None else np.asarray(disturbance, dtype=float)
        if d.ndim <= 1:
            d = vector(d, "disturbance", size=self.noutputs).reshape(-1, 1)
        x0 = np.zeros(A.shape[0]) if x0 is None else vector(x0, "x0")
        y, u = self._c.run_plant(A, B, C, D, input_map, x0, np.asfortranarray(r), np.asfortranarray(d))
        return y, u
