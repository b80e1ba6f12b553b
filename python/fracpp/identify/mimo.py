"""MIMO identification channel by channel (issue 5; dissertation section 7.1, workflow step 4).

For an n x m process, every element ``P[i, j]`` (input j to output i) is identified by a SISO
experiment on input j with the other inputs held, fed back from output i; the elements are
assembled into a :class:`~fracpp.TfMatrix`, and the static and frequency-dependent RGA
(dissertation 4.2.5, eq. 4.23) with a suggested pairing are reported.

The default experiment is the relay route of section 3.3.3: a biased relay for the static gain K
(eq. 3.69), two relay tests (an ideal relay and the FO-integrator relay, or a relay with an
integer integrator) for two frequency points, and :func:`~fracpp.identify.fopdt_from_relays` for
T, alpha (eqs. 3.71-3.72) and L (eq. 3.68).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..lti import Fotf
from ..mimo import TfMatrix, rga, rga_pairing
from .fopdt import fopdt_from_relays
from .relay import Relay, relay_experiment

__all__ = ["identify_mimo", "MimoIdentification", "ElementIdentification", "relay_element",
           "relay_runs"]


@dataclass
class ElementIdentification:
    """One element ``P[output, input]`` of a MIMO identification.

    Attributes
    ----------
    output, input : int
        Indices into the process (sensor index on a board).
    success : bool
    message : str
    model : Fotf or None
        The identified element (FOPDT ``K e^{-Ls} / (T s^alpha + 1)`` for the relay route).
    experiments : list
        The experiment results it came from (relay results, ...).
    source : object
        The sample source used (a board's :class:`~fracpp.lab.Channel` keeps every sample;
        ``source.data()``), or the simulated element.
    path : pathlib.Path or None
        The CSV record of a board element.
    """

    output: int
    input: int
    success: bool
    message: str
    model: Fotf | None = None
    experiments: list = field(default_factory=list)
    source: object = None
    path: object = None

    @property
    def parameters(self):
        """``dict(K, T, alpha, L)`` of an FOPDT model ``K e^{-Ls}/(T s^alpha + 1)`` (else None)."""
        return fopdt_parameters(self.model)


def fopdt_parameters(model):
    """``dict(K, T, alpha, L)`` if ``model`` is ``K e^{-Ls}/(T s^alpha + 1)``, else None."""
    if model is None:
        return None
    nc, ne = model.num_terms()
    dc, de = model.den_terms()
    nc, ne, dc, de = map(np.asarray, (nc, ne, dc, de))
    if nc.size != 1 or abs(ne[0]) > 1e-12 or dc.size != 2:
        return None
    k0 = int(np.argmin(de))
    k1 = 1 - k0
    if abs(de[k0]) > 1e-12 or dc[k0] == 0:
        return None
    return {"K": float(nc[0] / dc[k0]), "T": float(dc[k1] / dc[k0]), "alpha": float(de[k1]),
            "L": float(model.delay)}


@dataclass
class MimoIdentification:
    """Result of :func:`identify_mimo`.

    Attributes
    ----------
    success : bool
        Every element identified and the RGA computed.
    message : str
    model : TfMatrix or None
        The identified matrix (None unless every element succeeded).
    elements : list of lists of ElementIdentification
        ``elements[i][j]`` for output ``outputs[i]`` and input ``inputs[j]``.
    inputs, outputs : list of int
        Which process inputs / outputs (sensor indices) the rows and columns are.
    static_rga : ndarray (n, m) or None
        Non-square when the selection is (the RGA of Chang and Yu, see :func:`fracpp.rga`).
    omega : ndarray or None
        Frequencies (rad/s) of ``rga``.
    frequency_rga : ndarray (n, m, len(omega)) complex, or None
    pairing : RgaPairing or None
        From the static RGA (``fracpp.rga_pairing``; a non-square selection keeps the outputs or
        inputs with the largest RGA row or column sums first).
    """

    success: bool
    message: str
    model: TfMatrix | None
    elements: list
    inputs: list
    outputs: list
    static_rga: np.ndarray | None = None
    omega: np.ndarray | None = None
    frequency_rga: np.ndarray | None = None
    pairing: object = None

    def table(self):
        """The identified parameters as a list of rows ``(output, input, K, T, alpha, L, msg)``."""
        rows = []
        for row in self.elements:
            for e in row:
                p = e.parameters or {}
                rows.append((e.output, e.input, p.get("K"), p.get("T"), p.get("alpha"),
                             p.get("L"), e.message))
        return rows


def _is_board(process):
    return hasattr(process, "channel") and callable(process.channel)


def relay_runs(source, amplitude=1.0, bias=None, hysteresis=0.0, alpha=None, u0=0.0,
               precondition=0.0, sign="auto", **options):
    """The three relay tests of :func:`relay_element` (biased, hysteresis or ideal, FO
    integrator), in that order, stopping at the first that fails.

    Returns ``(experiments, failure)``: the RelayResults run, and None or the failure message.
    """

    if not (math.isfinite(amplitude) and amplitude > 0):
        raise ValueError(f"amplitude must be > 0, got {amplitude}")
    bias = 0.5 * amplitude if bias is None else float(bias)
    alpha = 0.5 if alpha is None else float(alpha)
    live = not isinstance(source, Fotf)
    experiments = []
    runs = (("biased", Relay("biased", amplitude=amplitude, bias=bias, hysteresis=hysteresis)),
            (("hysteresis", Relay("hysteresis", amplitude=amplitude, hysteresis=hysteresis))
             if hysteresis > 0 else ("ideal", Relay("ideal", amplitude=amplitude))),
            ("fo_integrator", Relay("fo_integrator", amplitude=amplitude, alpha=alpha,
                                    hysteresis=hysteresis)))
    for what, relay in runs:
        if live and precondition > 0:
            for _ in range(int(math.ceil(precondition / source.dt))):
                source.step(u0)
        res = relay_experiment(source, relay, u0=u0, sign=sign, **options)
        experiments.append(res)
        if not res.success:
            return experiments, f"{what} relay: {res.message}"
    return experiments, None


def relay_element(source, amplitude=1.0, bias=None, hysteresis=0.0, alpha=None, u0=0.0,
                  precondition=0.0, refine=False, sign="auto", **options):
    """Identify one SISO element by the relay route of section 3.3.3.

    Runs, on ``source`` (a :class:`~fracpp.Fotf` or a live sample source, see
    :func:`fracpp.identify.relay_experiment`): a biased relay (bias ``bias``, default
    ``amplitude / 2``, so that ``|bias| < amplitude``) for K by eq. 3.69, a relay with
    hysteresis ``hysteresis`` for the first frequency point, and the FO-integrator relay
    ``1/s^alpha`` (``alpha`` default 0.5) for the second; then
    :func:`~fracpp.identify.fopdt_from_relays`.

    Parameters
    ----------
    u0 : float
        Input operating point (the relay output is added to it).
    precondition : float
        Live sources only: seconds at ``u0`` before each relay test, so that the test starts
        from (close to) a steady operating point.
    refine : bool
        Refine K, T, alpha, L on the recorded limit cycles (``fopdt_from_relays(refine=True)``).
    sign : 1, -1 or "auto"
        Gain direction (default: read from the first output change; a cooling channel is -1).
    **options
        Passed to every ``relay_experiment`` (``t_max``, ``dt`` for a simulated element,
        ``baseline_samples``, ``min_periods``, ...).

    Returns
    -------
    ElementIdentification (``output``/``input`` set by the caller)
    """

    experiments, failure = relay_runs(source, amplitude, bias, hysteresis, alpha, u0,
                                      precondition, sign, **options)
    if failure:
        return ElementIdentification(-1, -1, False, failure, None, experiments)
    fit = fopdt_from_relays(*experiments, refine=refine)
    if not fit.success:
        return ElementIdentification(-1, -1, False, f"FOPDT from relays: {fit.message}", None,
                                     experiments + [fit])
    return ElementIdentification(-1, -1, True, fit.message, fit.model, experiments + [fit])


def _default_omega(models):
    wc = []
    for g in models:
        p = fopdt_parameters(g)
        if p and p["T"] > 0 and p["alpha"] > 0:
            wc.append(p["T"] ** (-1.0 / p["alpha"]))
    if not wc:
        return np.logspace(-3, 2, 60)
    return np.logspace(math.log10(min(wc)) - 2, math.log10(max(wc)) + 2, 60)


def identify_mimo(process, experiment="relay", inputs=None, outputs=None, omega=None, hold=0.0,
                  dt=0.5, settle=0.0, out=None, progress=None, **options):
    """Identify an n x m process element by element; assemble the matrix; RGA and pairing.

    Parameters
    ----------
    process : TfMatrix or Board
        A simulated process (every element a :class:`~fracpp.Fotf`, simulated by the experiment
        in closed loop), or a connected :class:`fracpp.lab.Board` (each element through
        ``board.channel(input=j, output=i, hold=hold, period=dt)`` with the board armed; the
        outputs are zeroed and the board disarmed after every element).
    experiment : "relay" or callable
        ``"relay"``: :func:`relay_element` with ``**options`` (``amplitude``, ``bias``,
        ``hysteresis``, ``alpha``, and what ``relay_experiment`` accepts). A callable
        ``experiment(source, output, input) -> ElementIdentification``-like (``success``,
        ``message``, ``model``) for other routes.
    inputs, outputs : list of int, optional
        Which inputs / outputs to use (default: all of a TfMatrix; ``[0, 1]`` and ``[0, 1]``
        sensors for a board, i.e. the 2x2 platform).
    omega : array_like, optional
        Frequencies (rad/s) for the frequency-dependent RGA (default: two decades around the
        identified corner frequencies).
    hold : float or sequence
        Value(s) of the inputs not excited (board only; a simulated process is held at 0, which
        for a linear model is the same).
    dt : float
        Sample period: of the board channels (device s), or of the simulated experiments.
    settle : float
        Device seconds with the outputs off after each board element (lets the plate return
        towards its operating point).
    out : path, optional
        Board only: folder for one CSV record per element (every sample, with metadata).
    progress : callable(done, total, text), optional

    Returns
    -------
    MimoIdentification
        ``success=False`` with the failing elements named when any element fails; no exception
        for an experiment that does not work out.
    """
    board = _is_board(process)
    if board:
        ins = [0, 1] if inputs is None else [int(j) for j in inputs]
        outs = [0, 1] if outputs is None else [int(i) for i in outputs]
    else:
        if not isinstance(process, TfMatrix):
            raise ValueError("process must be a TfMatrix or a lab Board (with .channel), got "
                             f"{type(process).__name__}")
        ins = list(range(process.ninputs)) if inputs is None else [int(j) for j in inputs]
        outs = list(range(process.noutputs)) if outputs is None else [int(i) for i in outputs]
        for j in ins:
            if not 0 <= j < process.ninputs:
                raise ValueError(f"inputs: index {j} outside 0..{process.ninputs - 1}")
        for i in outs:
            if not 0 <= i < process.noutputs:
                raise ValueError(f"outputs: index {i} outside 0..{process.noutputs - 1}")
            for j in ins:
                if not isinstance(process[i, j], Fotf):
                    raise ValueError(f"element [{i}, {j}] must be a Fotf to be simulated, got "
                                     f"{type(process[i, j]).__name__}")
    if not ins or not outs:
        raise ValueError("inputs and outputs must not be empty")
    if experiment == "relay":
        def run(source, i, j):
            # a simulated element is sampled at dt; a board channel brings its own period
            return relay_element(source, **options) if board else \
                relay_element(source, dt=dt, **options)
    elif callable(experiment):
        if options:
            raise ValueError(f"options {sorted(options)} only apply to experiment='relay'")
        run = experiment
    else:
        raise ValueError(f"experiment must be 'relay' or a callable, got {experiment!r}")

    total = len(ins) * len(outs)
    elements = []
    done = 0
    for i in outs:
        row = []
        for j in ins:
            if progress is not None:
                progress(done, total, f"element y{i} <- u{j + 1}")
            path = None
            if board:
                hist = None
                if out is not None:
                    hist = process.historian(out, f"relay_y{i}_u{j + 1}", output=i, input=j,
                                             hold=hold, dt=dt, experiment=repr(experiment),
                                             options=repr(options))
                    path = hist.path
                try:
                    process.arm()
                    source = process.channel(input=j, output=i, hold=hold, period=dt,
                                             historian=hist)
                    res = run(source, i, j)
                finally:
                    process.safe()
                    if hist is not None:
                        hist.close()
                if settle > 0:
                    process.wait(settle)
            else:
                source = process[i, j]
                res = run(source, i, j)
            e = ElementIdentification(i, j, bool(res.success), str(res.message),
                                      getattr(res, "model", None),
                                      list(getattr(res, "experiments", [res])), source, path)
            row.append(e)
            done += 1
        elements.append(row)
    if progress is not None:
        progress(done, total, "done")

    failed = [f"P[y{e.output}, u{e.input + 1}]: {e.message}" for r in elements for e in r
              if not e.success or e.model is None]
    if failed:
        return MimoIdentification(False, f"{len(failed)} of {total} elements failed: "
                                  + "; ".join(failed), None, elements, ins, outs)
    model = TfMatrix([[e.model for e in r] for r in elements],
                     inputs=[f"u{j + 1}" for j in ins], outputs=[f"y{i}" for i in outs])
    w = _default_omega([e.model for r in elements for e in r]) if omega is None else \
        np.asarray(omega, dtype=float).reshape(-1)
    try:
        L0 = rga(model)
        Lw = rga(model, w)
        # a non-square process: the outputs (inputs) to pair are selected first
        pairing = rga_pairing(L0) if len(ins) == len(outs) else rga_pairing(model)
    except ValueError as err:
        return MimoIdentification(False, f"identified all elements, but the RGA failed: {err}",
                                  model, elements, ins, outs, omega=w)
    pairs = ", ".join(f"y{outs[p]}-u{ins[q] + 1}" for p, q in pairing.pairs)
    return MimoIdentification(True, f"identified {total} elements; pairing {pairs} "
                              f"({pairing.message})", model, elements, ins, outs, L0, w, Lw,
                              pairing)
