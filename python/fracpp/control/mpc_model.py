"""Prediction models of the model predictive controller (``fracpp.control.Mpc``).

Every model the controller accepts becomes one discrete linear state sampled at ``Ts`` with the
inputs held over each sample,

    xi(k+1) = A xi(k) + B v(k),   y(k) = C xi(k) + D v(k),

where ``v = u`` (``input_map="linear"``) or ``v = [max(u, 0); min(u, 0)]`` (``"split_sign"``,
a model switched by the sign of each input, such as the Peltier platform's cooling and heating
models, dissertation eqs. 5.13 and 5.14).

>>> import numpy as np
>>> import fracpp
>>> P = fracpp.tf_matrix([["-0.018/(6.73s^0.9+1)", "-0.008/(6.91s^0.9+1)"],
...                       ["-0.008/(6.86s^0.9+1)", "-0.019/(6.68s^0.9+1)"]])
>>> model = fracpp.control.mpc_model(P, 0.2)          # exact FO predictor (kernel)
>>> y = model.simulate(np.full((2, 50), 100.0))        # (2, 50) outputs
"""
import numbers

import numpy as np

from .. import _core
from .._validate import control_ss_matrices, integer, matrix, real
from ..lti import Fotf, FotfSum
from ..mimo import TfMatrix
from ..statespace import FoStateSpace

__all__ = ["MpcModel", "mpc_model", "switched_mpc_model"]


class MpcModel:
    """A discrete prediction model ``xi+ = A xi + B v``, ``y = C xi + D v`` at ``Ts``.

    Build with :func:`mpc_model` or :func:`switched_mpc_model`, or directly from matrices.

    Parameters
    ----------
    A, B, C, D : array_like
        The discrete model; ``B`` and ``D`` have ``m`` columns (``input_map="linear"``) or ``2 m``
        (``"split_sign"``: the first ``m`` columns take ``max(u, 0)``, the last ``min(u, 0)``).
    Ts : float
        Sampling time (s), positive.
    input_map : {"linear", "split_sign"}
    description : str, optional

    Attributes
    ----------
    A, B, C, D : ndarray
    Ts : float
    input_map : str
    description : str
    n_states, n_inputs, n_outputs : int
        ``n_inputs`` counts the controller's inputs ``u`` (half of ``B``'s columns for split_sign).
    """

    def __init__(self, A, B, C, D, Ts, input_map="linear", description=""):
        A, B, C, D = (matrix(x, name) for x, name in ((A, "A"), (B, "B"), (C, "C"), (D, "D")))
        self._c = _core.MpcModel(A, B, C, D, real(Ts, "Ts"), str(input_map), str(description))

    @classmethod
    def _wrap(cls, c):
        self = cls.__new__(cls)
        self._c = c
        return self

    A = property(lambda self: self._c.A)
    B = property(lambda self: self._c.B)
    C = property(lambda self: self._c.C)
    D = property(lambda self: self._c.D)
    Ts = property(lambda self: self._c.Ts)
    input_map = property(lambda self: self._c.input_map)
    description = property(lambda self: self._c.description)
    n_states = property(lambda self: self._c.n_states)
    n_inputs = property(lambda self: self._c.n_inputs)
    n_outputs = property(lambda self: self._c.n_outputs)

    def simulate(self, u, x0=None):
        """Outputs for the held inputs ``u`` from the state ``x0`` (default: rest).

        Parameters
        ----------
        u : array_like, shape (n_inputs, N), or (N,) for one input
            Controller inputs, the input map applied.
        x0 : array_like, shape (n_states,), optional

        Returns
        -------
        ndarray, shape (n_outputs, N)
        """
        u = np.asarray(u, dtype=float)
        if u.ndim == 1 and self.n_inputs == 1:
            u = u.reshape(1, -1)
        if u.ndim != 2 or u.shape[0] != self.n_inputs:
            raise ValueError(f"u must have shape ({self.n_inputs}, N), got {u.shape}")
        x0 = np.zeros(0) if x0 is None else np.asarray(x0, dtype=float).ravel()
        return self._c.simulate(u, x0)

    def __repr__(self):
        return (f"MpcModel({self.n_states} states, {self.n_inputs} inputs, {self.n_outputs} outputs, "
                f"Ts={self.Ts}, input_map={self.input_map!r}: {self.description})")


def _options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order):
    if method not in ("kernel", "oustaloup", "integer"):
        raise ValueError(f"method must be 'kernel', 'oustaloup' or 'integer', got {method!r}")
    return dict(method=method, tol=real(tol, "tol"), window=integer(window, "window"),
                horizon_steps=real(horizon_steps, "horizon_steps"), substeps=integer(substeps, "substeps"),
                omega_b=real(omega_b, "omega_b"), omega_h=real(omega_h, "omega_h"), order=integer(order, "order"))


def _python_control_ss(sys):
    names = {c.__name__ for c in type(sys).__mro__ if c.__module__.split(".")[0] == "control"}
    return "StateSpace" in names


def _as_tf_matrix(sys, name):
    if isinstance(sys, TfMatrix):
        return sys
    if isinstance(sys, (Fotf, FotfSum, str, numbers.Real)):
        return TfMatrix([[sys]])
    raise ValueError(f"{name} must be a TfMatrix or a SISO Fotf, got {type(sys).__name__}")


def mpc_model(sys, Ts=None, method="kernel", *, tol=1e-8, window=8, horizon_steps=1e5, substeps=4,
              omega_b=1e-3, omega_h=0.0, order=5, continuous=False):
    """The prediction model of ``sys`` sampled at ``Ts`` for :class:`~fracpp.control.Mpc`.

    Parameters
    ----------
    sys : TfMatrix, Fotf, FotfSum, FoStateSpace, python-control StateSpace, (A, B, C, D) or MpcModel
        A TfMatrix or SISO element (own orders and delays per element) is realized element by
        element as ``method`` says. A :class:`~fracpp.FoStateSpace`, or any object with ``A, B, C,
        D`` and ``alpha`` (one order, or one per state, as :class:`~fracpp.FractionalStepper`
        takes), is predicted exactly (kernel; with alpha = 1 and ``method="integer"`` by exact ZOH). A discrete python-control
        StateSpace is taken as it is (its ``dt`` is ``Ts``), a continuous one is discretized by
        exact zero-order hold. An ``(A, B, C, D)`` tuple is discrete at ``Ts``, or continuous
        (exact ZOH) with ``continuous=True``.
    Ts : float
        Sampling time (s); optional only for a discrete python-control system.
    method : {"kernel", "oustaloup", "integer"}
        ``"kernel"``: the exact FO predictor, the real-time stepper's bounded-memory step (local
        window plus exponential modes) composed over ``substeps`` steps per sample, equal to a
        :class:`~fracpp.FractionalStepper` with the same options to rounding and to the full-memory
        solution within ``tol``. ``"oustaloup"``: each ``s^alpha`` by Oustaloup on the band
        ``[omega_b, omega_h]`` (widened by 10 at each edge; ``omega_h=0`` selects ``0.1 pi / Ts``)
        with ``order`` N, the rational model by exact ZOH (dissertation eq. 4.38).
        ``"integer"``: integer orders only (e.g. FOPDT baselines), exact ZOH.
    tol, window, horizon_steps, substeps
        Kernel predictor: compression tolerance, exact-weight window, the age (in stepper steps of
        ``Ts / substeps``) up to which the compression holds ``tol`` (1e5 by default; the stepper's
        own default of 1e8 costs 13 more modes per state at tol = 1e-8), stepper steps per sample (4 by
        default: the product integration spreads each switch of the held input over one step, an
        error first order in ``Ts / substeps``; for eq. 5.13's element at ``Ts = 0.2`` the step
        response is within 1.7 % of the gain with 1 substep, 0.40 % with 4).
    omega_b, omega_h, order
        Oustaloup band (rad/s) and order.
    continuous : bool
        For an ``(A, B, C, D)`` tuple: continuous-time, discretized by exact ZOH.

    Returns
    -------
    MpcModel

    Notes
    -----
    Delays become delay lines of the past input samples in the state. A fractional part of a
    sample is exact for held inputs with "oustaloup" and "integer" (the ZOH integral is split where
    the delayed input switches); with "kernel" each stepper step takes the mean of the delayed held
    input over the step.
    """
    opts = _options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order)
    if isinstance(sys, MpcModel):
        return sys
    if Ts is not None:
        Ts = real(Ts, "Ts")
    if _python_control_ss(sys):
        A, B, C, D = control_ss_matrices(sys)
        dt = getattr(sys, "dt", 0)
        if dt is None or dt is False or dt == 0:
            if Ts is None:
                raise ValueError("Ts is required to discretize a continuous-time system")
            return MpcModel._wrap(_core.mpc_model_from_state_space(A, B, C, D, Ts, True))
        if dt is not True:
            if Ts is not None and not np.isclose(Ts, dt, rtol=1e-12, atol=0.0):
                raise ValueError(f"Ts ({Ts}) differs from the discrete system's dt ({dt})")
            Ts = float(dt)
        if Ts is None:
            raise ValueError("Ts is required: the system's dt is unspecified (True)")
        return MpcModel._wrap(_core.mpc_model_from_state_space(A, B, C, D, Ts, False))
    if Ts is None:
        raise ValueError("Ts is required")
    if isinstance(sys, tuple) and len(sys) == 4:
        A, B, C, D = (matrix(x, name) for x, name in zip(sys, "ABCD"))
        return MpcModel._wrap(_core.mpc_model_from_state_space(A, B, C, D, Ts, bool(continuous)))
    if isinstance(sys, FoStateSpace) or all(hasattr(sys, k) for k in ("A", "B", "C", "D", "alpha")):
        A, B, C, D = (matrix(getattr(sys, k), k) for k in "ABCD")
        alpha = np.atleast_1d(np.asarray(sys.alpha, dtype=float)).ravel()
        if method == "integer":
            if not np.all(alpha == 1.0):
                raise ValueError(f"method 'integer' needs alpha = 1, got alpha = {sys.alpha}")
            return MpcModel._wrap(_core.mpc_model_from_state_space(A, B, C, D, Ts, True))
        if method != "kernel":
            raise ValueError(f"a pseudo state space is predicted by method 'kernel' (or 'integer' for alpha = 1), "
                             f"got {method!r}")
        return MpcModel._wrap(_core.mpc_model_from_fode(A, B, C, D, alpha, Ts, opts["tol"], opts["window"],
                                                        opts["horizon_steps"], opts["substeps"]))
    if isinstance(sys, Fotf):
        return MpcModel._wrap(_core.mpc_model_from_fotf(sys._c, Ts, **opts))
    if isinstance(sys, (TfMatrix, FotfSum)):
        return MpcModel._wrap(_core.mpc_model_from_tf_matrix(_as_tf_matrix(sys, "sys")._c, Ts, **opts))
    raise ValueError("sys must be a TfMatrix, Fotf, FotfSum, FoStateSpace, python-control StateSpace, "
                     f"(A, B, C, D) tuple or MpcModel, got {type(sys).__name__}")


def switched_mpc_model(positive, negative, Ts, method="kernel", *, tol=1e-8, window=8, horizon_steps=1e5,
                       substeps=4, omega_b=1e-3, omega_h=0.0, order=5):
    """A model switched by the sign of each input (``input_map="split_sign"``).

    ``v = [max(u, 0); min(u, 0)]``: ``positive`` (n x m) is driven by ``max(u, 0)``, ``negative``
    (n x m) by ``min(u, 0)``, and their outputs add. For the Peltier platform positive ``u`` is
    cooling (dissertation eq. 5.13) and negative ``u`` heating (eq. 5.14), as its plant is driven.

    Parameters
    ----------
    positive, negative : TfMatrix or SISO Fotf
    Ts : float
    method, tol, window, horizon_steps, substeps, omega_b, omega_h, order
        As in :func:`mpc_model`.

    Returns
    -------
    MpcModel
    """
    opts = _options(method, tol, window, horizon_steps, substeps, omega_b, omega_h, order)
    p = _as_tf_matrix(positive, "positive")
    n = _as_tf_matrix(negative, "negative")
    return MpcModel._wrap(_core.mpc_model_switched(p._c, n._c, real(Ts, "Ts"), **opts))
