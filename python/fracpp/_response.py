"""The one time-response class of fracpp, at the bottom of the module chain (imports only numpy).

Used by :mod:`fracpp.timeresp` (transfer functions and matrices) and :mod:`fracpp.statespace`
(pseudo state space); ``StateSpaceResponse`` is the same class under its former name.
"""
import numpy as np

from . import _core

__all__ = ["TimeResponse", "StateSpaceResponse"]

METHODS = ("auto", "nilt", "dehoog", "solver", "rational")


def response_method(method):
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    return method


def time_vector(timepts):
    """Times as a float array (a scalar is a final time: 1001 points from 0); the values are
    validated in C++."""
    t = np.asarray(timepts, dtype=float)
    if t.ndim == 0:
        return _core.default_times(float(t))
    if t.ndim != 1:
        raise ValueError(f"timepts must be 1-D, got shape {t.shape}")
    return t


def _shape(y, r, mimo):
    """A C++ result's (traces, ntimes) array in the Python layout."""
    if y is None:
        return None
    if not mimo:
        return y.reshape(-1)
    if r.kind == _core.ResponseKind.forced:
        return y
    return y.reshape(r.noutputs, r.ninputs, -1)


def from_core(r, t, mimo, title, inputs=None):
    """The TimeResponse of a C++ response ``r`` (SISO outputs 1-D; MIMO step and impulse
    (noutputs, ninputs, ntimes), forced (noutputs, ntimes))."""
    return TimeResponse(t, _shape(r.outputs, r, mimo), inputs, r.success, r.message,
                        _shape(r.error_estimate, r, mimo), r.method, title)


class TimeResponse:
    """Result of a time response, shaped like python-control's ``TimeResponseData``.

    Attributes
    ----------
    time : ndarray, shape (ntimes,)
    outputs : ndarray
        SISO: (ntimes,). MIMO step/impulse: (noutputs, ninputs, ntimes). MIMO forced:
        (noutputs, ntimes).
    states : ndarray or None
        State trajectories where computed (pseudo state space responses), else None.
    inputs : ndarray or None
        The input samples (forced response), or None.
    success : bool
        False when the method's own error estimate exceeds its tolerance somewhere, or a solver
        failed.
    message : str
    error_estimate : ndarray or None
        Per-sample error estimate of the inverse Laplace methods (same shape as outputs).
    method : str
        The method actually used.
    title : str

    ``t``, ``y``, ``x`` are short names for ``time``, ``outputs``, ``states``;
    ``t, y = response`` unpacks time and outputs.
    """

    def __init__(self, time, outputs, inputs=None, success=True, message="", error_estimate=None,
                 method="", title="", states=None):
        self.time = time
        self.outputs = outputs
        self.states = states
        self.inputs = inputs
        self.success = bool(success)
        self.message = message
        self.error_estimate = error_estimate
        self.method = method
        self.title = title

    t = property(lambda self: self.time)
    y = property(lambda self: self.outputs)
    x = property(lambda self: self.states)

    def __iter__(self):
        return iter((self.time, self.outputs))

    def __repr__(self):
        return (f"TimeResponse(ntimes={np.size(self.time)}, outputs shape={np.shape(self.outputs)}, "
                f"method={self.method!r}, success={self.success})")

    def plot(self, ax=None, **kwargs):
        """Plot the outputs against time with matplotlib; returns the axes (an array of axes,
        one per output and input, for MIMO step and impulse responses)."""
        import matplotlib.pyplot as plt
        y = np.asarray(self.outputs)
        if y.ndim <= 2:
            if ax is None:
                _, ax = plt.subplots()
            traces = np.atleast_2d(y)
            for k, row in enumerate(traces):
                label = f"y{k}" if len(traces) > 1 else kwargs.get("label")
                ax.plot(self.time, row, **{**kwargs, "label": label})
            ax.set_xlabel("time")
            ax.set_ylabel("output")
            if self.title:
                ax.set_title(self.title)
            if len(traces) > 1:
                ax.legend()
            ax.grid(True)
            return ax
        no, ni = y.shape[:2]
        if ax is None:
            _, ax = plt.subplots(no, ni, squeeze=False, sharex=True)
        for i in range(no):
            for j in range(ni):
                ax[i, j].plot(self.time, y[i, j], **kwargs)
                ax[i, j].set_title(f"y{i} <- u{j}", fontsize="small")
                ax[i, j].grid(True)
        for j in range(ni):
            ax[-1, j].set_xlabel("time")
        return ax


StateSpaceResponse = TimeResponse
