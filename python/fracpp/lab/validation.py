"""Validation of an identified MIMO model on a fresh record (dissertation section 7.1, the step
between identification and design).

The identified model (deviations from rest, degC per PWM count) is driven by the inputs the
device applied during a fresh experiment, and its outputs are compared with the measured ones
by the system-identification fit percentage (Ljung's ``compare``)::

    fit = 100 (1 - ||y - y_hat|| / ||y - mean(y)||)

per output: 100 is a perfect prediction, 0 no better than the record's mean, negative worse.
:func:`validate_model` runs the experiment on a board (two independent PRBS around the
operating point of the identification, both inputs at once) and :func:`validate_record`
computes the result from any record, so a record taken earlier can be validated offline.

>>> import fracpp.lab as lab                                                   # doctest: +SKIP
>>> with lab.connect("emulator", lockstep=True, in_process=True) as board:    # doctest: +SKIP
...     v = lab.validate_model(board, workflow_result.identification.model)
>>> v.fit                                                                       # doctest: +SKIP
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .experiments import _arrays, _positive, _readings_ok, prbs_sequence, run_open_loop

__all__ = ["ValidationResult", "fit_percent", "validation_inputs", "validate_record",
           "validate_model"]


def fit_percent(y, y_hat):
    """The fit percentage ``100 (1 - ||y - y_hat|| / ||y - mean(y)||)`` per output.

    Parameters
    ----------
    y, y_hat : array_like (N,) or (N, p)
        Measured and predicted outputs, one column per output.

    Returns
    -------
    ndarray (p,)
        NaN for an output that is constant over the record (the measure is undefined).
    """
    y = np.asarray(y, dtype=float)
    y_hat = np.asarray(y_hat, dtype=float)
    if y.ndim == 1:
        y, y_hat = y[:, None], y_hat.reshape(-1, 1)
    if y.shape != y_hat.shape or y.ndim != 2 or y.shape[0] < 2:
        raise ValueError(f"y and y_hat must have one shape (N >= 2, p), got {y.shape} and "
                         f"{y_hat.shape}")
    spread = np.linalg.norm(y - y.mean(axis=0), axis=0)
    err = np.linalg.norm(y - y_hat, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(spread > 0, 100.0 * (1.0 - err / spread), np.nan)


@dataclass
class ValidationResult:
    """An identified model against a fresh record (:func:`validate_record`).

    Attributes
    ----------
    success : bool
        The record was complete and the prediction computed.
    message : str
    time : ndarray (N,)
        Device seconds from the first input sample.
    inputs : ndarray (N, m)
        The inputs the device applied, held from each sample to the next (PWM counts).
    measured, predicted : ndarray (N, p)
        Measured outputs and the model's prediction (degC, absolute: rest plus deviation).
    rest_c : ndarray (p,)
        The outputs at rest before the record (the model's zero).
    fit : ndarray (p,)
        :func:`fit_percent` per output.
    output_labels, input_labels : list of str
        1-based names of the board's channels ("y1", "y4", "u1", "u2").
    path : pathlib.Path or None
        The CSV record.
    """

    success: bool
    message: str
    time: np.ndarray
    inputs: np.ndarray
    measured: np.ndarray
    predicted: np.ndarray
    rest_c: np.ndarray
    fit: np.ndarray
    output_labels: list
    input_labels: list
    path: object = None


def validation_inputs(duration=300.0, period=0.5, u0=-45.0, amplitude=20.0, bit_time=10.0,
                      nbits=5, seeds=(1, 9)):
    """Two PRBS ``u0 +- amplitude`` (one per input, different phases of the sequence ``seeds``),
    one bit per ``bit_time`` device s, ``duration`` s long, as rows of (N, 2) PWM counts."""
    period = _positive(period, "period")
    duration = _positive(duration, "duration")
    bit_time = _positive(bit_time, "bit_time")
    n = int(round(duration / period))
    m = max(int(round(bit_time / period)), 1)
    u = np.empty((n, 2))
    for j, seed in enumerate(seeds):
        bits = np.repeat(prbs_sequence(nbits, periods=1 + n // (m * ((1 << nbits) - 1)),
                                       seed=seed), m)
        u[:, j] = u0 + amplitude * bits[:n]
    return u


def _predict(model, t, u_held, substeps=5):
    """The model's outputs at times ``t`` for inputs ``u_held`` (N, m) held over each interval
    (a grid ``substeps`` times finer, the input constant on it)."""
    from ..timeresp import forced_response

    dt = float(np.median(np.diff(t))) / substeps
    tf = t[0] + dt * np.arange(int(round((t[-1] - t[0]) / dt)) + 1)
    k = np.clip(np.searchsorted(t, tf + 1e-9 * dt, side="right") - 1, 0, t.size - 1)
    r = forced_response(model, tf - tf[0], u_held[k].T)
    y = np.asarray(r.outputs, dtype=float).reshape(model.noutputs, -1)
    return np.stack([np.interp(t, tf, y[i]) for i in range(y.shape[0])], axis=1)


def validate_record(model, time, inputs, outputs, rest_c, output_labels=None,
                    input_labels=None, path=None):
    """Validate ``model`` on a record: predicted against measured outputs, fit per output.

    Parameters
    ----------
    model : TfMatrix
        The identified p x m model of deviations from rest.
    time : array_like (N,)
        Sample times (s), increasing (the device clock: gaps where a host loop dropped ticks
        are fine).
    inputs : array_like (N, m)
        Applied inputs, each held until the next sample.
    outputs : array_like (N, p)
        Measured outputs (absolute).
    rest_c : array_like (p,)
        Outputs at rest (the model's zero).

    Returns
    -------
    ValidationResult
    """
    t = np.asarray(time, dtype=float).reshape(-1)
    u = np.asarray(inputs, dtype=float)
    y = np.asarray(outputs, dtype=float)
    rest = np.asarray(rest_c, dtype=float).reshape(-1)
    p, m = model.noutputs, model.ninputs
    if u.shape != (t.size, m) or y.shape != (t.size, p) or rest.shape != (p,):
        raise ValueError(f"inputs must be ({t.size}, {m}), outputs ({t.size}, {p}) and rest_c "
                         f"({p},), got {u.shape}, {y.shape} and {rest.shape}")
    if t.size < 10 or np.any(np.diff(t) <= 0):
        raise ValueError("time must be increasing with at least 10 samples")
    out_l = list(output_labels or [f"y{i + 1}" for i in range(p)])
    in_l = list(input_labels or [f"u{j + 1}" for j in range(m)])
    pred = rest + _predict(model, t - t[0], u)
    fit = fit_percent(y, pred)
    msg = "fit " + ", ".join(f"{name} {f:.1f} %" for name, f in zip(out_l, fit))
    return ValidationResult(bool(np.all(np.isfinite(fit))), msg, t - t[0], u, y, pred, rest,
                            fit, out_l, in_l, path)


def validate_model(board, model, inputs=(0, 1), outputs=(0, 3), period=0.5, rest=10.0,
                   duration=300.0, u0=-45.0, amplitude=20.0, bit_time=10.0, out=None,
                   progress=None):
    """Run a fresh two-input PRBS on the board and validate ``model`` on it.

    The plate should be at rest (outputs off long enough, as after the identification's settle);
    ``rest`` device s with the outputs off give the rest temperatures, then both inputs follow
    :func:`validation_inputs` (around the identification's operating point ``u0``, in the heating
    branch where the model holds). A reading flagged not ok is replaced by the previous good one.

    Parameters
    ----------
    board : Board
    model : TfMatrix
        The identified model (rows ``outputs``, columns ``inputs``).
    inputs, outputs : sequences of int
        Peltiers and sensors (0-based, as the Python API).
    period, rest, duration, u0, amplitude, bit_time : float
        Sample period, rest before the PRBS, PRBS length (device s) and levels (PWM counts).
    out : path, optional
        Folder for the CSV record.
    progress : callable(k, N), optional

    Returns
    -------
    ValidationResult
    """
    inputs, outputs = list(inputs), list(outputs)
    if model.noutputs != len(outputs) or model.ninputs != len(inputs):
        raise ValueError(f"model must be {len(outputs)} x {len(inputs)} for outputs {outputs} "
                         f"and inputs {inputs}, got {model.noutputs} x {model.ninputs}")
    n0 = max(int(round(rest / period)), 2)
    prbs = validation_inputs(duration, period, u0, amplitude, bit_time)
    u = np.zeros((n0 + prbs.shape[0], 2))
    u[n0:, inputs] = prbs[:, :len(inputs)]
    samples, cmd, stats, path = run_open_loop(board, u, period, name="validation", out=out,
                                              progress=progress)
    t, cmd, applied, y = _arrays(samples, cmd)
    labels = dict(output_labels=[f"y{k + 1}" for k in outputs],
                  input_labels=[f"u{j + 1}" for j in inputs])
    # ticks the host loop dropped (overrun "skip") leave gaps; the samples taken carry the
    # device clock and the inputs applied, which is all the prediction needs. The rest is the
    # samples before the PRBS's first tick on the device clock.
    n0 = int(np.count_nonzero(t < (n0 - 0.5) * period))
    if n0 < 2 or t.size - n0 < 10:
        n = t.size
        return ValidationResult(False, f"incomplete record ({t.size} of {u.shape[0]} samples)",
                                t, applied[:, inputs], y[:, outputs],
                                np.full((n, len(outputs)), np.nan), np.full(len(outputs), np.nan),
                                np.full(len(outputs), np.nan), path=path, **labels)
    ok = _readings_ok(samples)
    for k in range(y.shape[1]):
        for i in range(1, y.shape[0]):
            if not ok[i][k]:
                y[i, k] = y[i - 1, k]
    rest_c = y[:n0][:, outputs].mean(axis=0)
    res = validate_record(model, t[n0:], applied[n0:][:, inputs], y[n0:][:, outputs], rest_c,
                          path=path, **labels)
    res.message = (f"{res.message} on a fresh {duration:g} s two-input PRBS u0 {u0:g} +- "
                   f"{amplitude:g} counts, {bit_time:g} s bits, {stats.missed} missed ticks "
                   f"({t.size} of {u.shape[0]} samples)")
    return res
