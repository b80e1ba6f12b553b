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
    try:
        t = np.asarray(timepts, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"timepts must be an array of real times or a final time, got {timepts!r:.60}") from None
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


def unit_steps(ninputs, ntimes, siso):
    """The inputs of a step response as python-control stores them: (ninputs, ntraces, ntimes)
    with ``u[j, j] = 1`` (trace j steps input j), (ntimes,) for SISO."""
    u = np.zeros((ninputs, ninputs, ntimes))
    for j in range(ninputs):
        u[j, j] = 1.0
    return u.reshape(-1) if siso else u


def from_core(r, t, mimo, title, inputs=None, direct_feedthrough=None):
    """The TimeResponse of a C++ response ``r`` (SISO outputs 1-D; MIMO step and impulse
    (noutputs, ninputs, ntimes), forced (noutputs, ntimes))."""
    forced = r.kind == _core.ResponseKind.forced
    if r.kind == _core.ResponseKind.step and inputs is None:
        inputs = unit_steps(r.ninputs, np.size(t), not mimo)
    return TimeResponse(t, _shape(r.outputs, r, mimo), inputs, r.success, r.message,
                        _shape(r.error_estimate, r, mimo), r.method, title,
                        ntraces=0 if forced else r.ninputs, issiso=not mimo,
                        direct_feedthrough=direct_feedthrough)


class TimeResponse:
    """Result of a time response, shaped like python-control's ``TimeResponseData``.

    Attributes
    ----------
    time : ndarray, shape (ntimes,)
    outputs : ndarray
        SISO: (ntimes,). MIMO step/impulse: (noutputs, ninputs, ntimes). MIMO forced:
        (noutputs, ntimes). With ``squeeze=False`` always the full python-control shape,
        (noutputs, ntraces, ntimes) for step and impulse responses (one trace per input) and
        (noutputs, ntimes) for forced responses; ``squeeze=True`` removes every axis of length 1.
    states : ndarray or None
        State trajectories where computed (pseudo state space responses), else None.
    inputs : ndarray or None
        The input samples: of a forced response as given, of a step response the unit steps
        ((ninputs, ntraces, ntimes) before squeezing, as python-control); None for an impulse
        response (a Dirac impulse has no samples).
    success : bool
        False when the method's own error estimate exceeds its tolerance somewhere, or a solver
        failed.
    message : str
    error_estimate : ndarray or None
        Per-sample error estimate of the inverse Laplace methods (same shape as outputs).
    method : str
        The method actually used.
    title : str
    squeeze : bool or None
        How ``outputs``, ``inputs`` and ``states`` are shaped (None: squeeze SISO responses only).
    direct_feedthrough : ndarray or None
        Impulse responses: the weight ``D = lim G(s), s -> inf`` of the Dirac term ``D delta(t)``
        that the samples leave out (scalar-shaped for SISO, (noutputs, ninputs) for MIMO);
        None for the other responses.
    ntraces : int
        Number of traces (step/impulse: one per input; forced: 0, a single trace).

    ``t``, ``y``, ``x``, ``u`` are short names for ``time``, ``outputs``, ``states``, ``inputs``;
    ``t, y = response`` unpacks time and outputs; ``response(squeeze=False)`` is a copy with
    another squeeze setting; :meth:`to_pandas` gives a data frame.
    """

    def __init__(self, time, outputs, inputs=None, success=True, message="", error_estimate=None,
                 method="", title="", states=None, *, ntraces=None, squeeze=None, issiso=None,
                 direct_feedthrough=None):
        self.time = time
        y = None if outputs is None else np.asarray(outputs)
        if ntraces is None:
            ntraces = y.shape[1] if y is not None and y.ndim == 3 else 0
        self.ntraces = int(ntraces)
        if issiso is None:
            issiso = y is None or y.ndim == 1
        self.issiso = bool(issiso)
        self._y, self._u, self._x, self._e = outputs, inputs, states, error_estimate
        if squeeze not in (None, True, False):
            raise ValueError(f"squeeze must be None, True or False, got {squeeze!r}")
        self.squeeze = squeeze
        self.success = bool(success)
        self.message = message
        self.method = method
        self.title = title
        self.direct_feedthrough = direct_feedthrough

    def _full(self, a):
        # The python-control layout: (n, ntraces, ntimes) with traces, (n, ntimes) without.
        if a is None:
            return None
        a = np.asarray(a)
        nt = np.size(self.time)
        if self.ntraces and a.ndim < 3:
            return a.reshape(-1, self.ntraces, nt)
        return a.reshape(1, nt) if a.ndim == 1 else a

    def _view(self, a):
        # squeeze None: the arrays as computed (SISO squeezed, MIMO full); False: full; True: squeezed.
        if a is None or self.squeeze is None:
            return a
        full = self._full(a)
        return np.squeeze(full) if self.squeeze else full

    def _viewed(attr):
        """A property showing the stored array ``attr`` through ``squeeze`` (settable as stored)."""
        return property(lambda self: self._view(getattr(self, attr)),
                        lambda self, value: setattr(self, attr, value))

    outputs = _viewed("_y")
    inputs = _viewed("_u")
    states = _viewed("_x")
    error_estimate = property(lambda self: self._view(self._e))
    del _viewed

    noutputs = property(lambda self: 0 if self._y is None else self._full(self._y).shape[0])
    ninputs = property(lambda self: 0 if self._u is None else self._full(self._u).shape[0])
    nstates = property(lambda self: 0 if self._x is None else self._full(self._x).shape[0])
    t = property(lambda self: self.time)
    y = property(lambda self: self.outputs)
    x = property(lambda self: self.states)
    u = property(lambda self: self.inputs)

    def __call__(self, *, squeeze=None):
        """A copy of this response with another ``squeeze`` setting (as python-control)."""
        import copy
        r = copy.copy(self)
        if squeeze not in (None, True, False):
            raise ValueError(f"squeeze must be None, True or False, got {squeeze!r}")
        r.squeeze = squeeze
        return r

    def __iter__(self):
        return iter((self.time, self.outputs))

    def __repr__(self):
        return (f"TimeResponse(ntimes={np.size(self.time)}, outputs shape={np.shape(self.outputs)}, "
                f"method={self.method!r}, success={self.success})")

    def to_pandas(self):
        """The response as a pandas ``DataFrame``: columns ``time``, ``trace`` (responses with
        several traces, labelled ``"From u[j]"``), ``u[j]``, ``y[i]`` and ``x[k]`` (as
        python-control's ``TimeResponseData.to_pandas``: traces stacked one after the other)."""
        import pandas
        nt = np.size(self.time)
        reps = max(self.ntraces, 1)
        data = {"time": np.tile(np.asarray(self.time, dtype=float), reps)}
        if self.ntraces:
            data["trace"] = np.repeat([f"From u[{j}]" for j in range(self.ntraces)], nt)
        for prefix, a in (("u", self._full(self._u)), ("y", self._full(self._y)), ("x", self._full(self._x))):
            if a is not None and a.size:
                for i in range(a.shape[0]):
                    data[f"{prefix}[{i}]"] = np.asarray(a[i], dtype=float).reshape(-1)
        return pandas.DataFrame(data)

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
