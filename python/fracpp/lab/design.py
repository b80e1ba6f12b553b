"""Controller design from the identified 2 x 2 model (dissertation section 7.1, the last step;
the controllers of sections 4.2, 5.4 and 5.6).

From the identified FOPDT elements ``K e^{-Ls} / (T s^alpha + 1)`` (heating branch, deviations
from rest, degC per PWM count), :func:`design_controllers` builds four controllers of the
study's ``step(y, r) -> u`` protocol (:func:`fracpp.lab.run_study_loop`):

- ``"fopi"``: decentralized FO-PI on the decoupled loops: a decoupler (the simplified one of
  eq. 4.14 when it is proper, eq. 4.16, else its static part ``D(0)``), realized as the C++
  real-time block :class:`fracpp.DecouplerFilter` at ``Ts``, and one FO-PI per loop tuned by
  :func:`fracpp.control.tune_decentralized` on the decoupled diagonal with the specifications
  ``omega_c``, phase margin and flat phase (eqs. 4.26-4.28);
- ``"pi"``: the integer baseline: SIMC PI (Skogestad 2003) on each diagonal element's
  ``alpha = 1`` FOPDT fit, no decoupler (figure 5.8's baseline);
- ``"mpc"``: the FO MPC of section 5.6 (``Np = 40``, ``Nu = 10``, ``W_y = diag(1, 0.5)``) on the
  identified FO model, exact kernel predictor (:func:`fracpp.control.mpc_model`) when the
  orders are commensurate, else Oustaloup's realization of each ``s^alpha`` (eq. 4.38);
- ``"impc"``: the integer-order MPC (``Np = 30``, ``Nu = 20``) on the ``alpha = 1`` fits
  (:func:`fracpp.lab.fit_integer_models`), one linear model as MATLAB's MPC of the dissertation.

Every element's loop sees the sampled loop's delay: 1.5 periods for the PI blocks
(:func:`fracpp.lab.loop_model`), one sample for the MPCs (their models hold the input over the
sample themselves), as in :func:`fracpp.lab.study_controllers`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..control import Mpc, fopdt, mpc_model, simc, tune_decentralized
from ..identify.mimo import fopdt_parameters
from ..lti import Fotf
from ..mimo import DecouplerFilter, decoupler as design_decoupler, tf_matrix
from .control import loop_model
from .mpc_study import TS, U_LIMIT, DecentralizedPi, fit_integer_models

__all__ = ["CONTROLLERS", "ControllerDesign", "DesignResult", "DecoupledController",
           "choose_decoupler", "design_controllers", "model_to_dict", "model_from_dict"]

#: The four controllers, in the order they run: key -> display name.
CONTROLLERS = {"fopi": "FO-PI (decoupled)", "pi": "PI (SIMC)", "mpc": "FO MPC",
               "impc": "integer MPC"}


class DecoupledController:
    """Controllers in front of a real-time decoupler: ``u = D(v)``, ``v = inner.step(y, r)``.

    Parameters
    ----------
    inner : object with ``step(y, r) -> v`` and ``reset()``
    block : DecouplerFilter
        The decoupler realized at the loop's sampling time (C++ block).
    """

    def __init__(self, inner, block):
        self.inner = inner
        self.block = block
        self.status = None

    def reset(self):
        self.inner.reset()
        self.block.reset()

    def step(self, y, r):
        """One sample: outputs and references (2,) in, plant inputs (2,) out."""
        return self.block.update(np.asarray(self.inner.step(y, r), dtype=float))


@dataclass
class ControllerDesign:
    """One designed controller.

    Attributes
    ----------
    key : str
        "fopi", "pi", "mpc" or "impc".
    name : str
        Display name.
    controller : object
        ``step(y, r) -> u`` and ``reset()`` on deviations from rest.
    parameters : list of (str, str)
        What it is, as (name, value) rows for the report.
    achieved : list of (str, str)
        Specifications reached, as (name, value) rows.
    """

    key: str
    name: str
    controller: object
    parameters: list = field(default_factory=list)
    achieved: list = field(default_factory=list)


@dataclass
class DesignResult:
    """The controllers designed from one identified model (:func:`design_controllers`).

    Attributes
    ----------
    success : bool
        Every controller was built and the FO-PI loops met their specifications.
    message : str
    model : TfMatrix
        The identified model designed on.
    Ts : float
    designs : dict key -> ControllerDesign
    decentralized : DecentralizedDesign
        The FO-PI design (its loops, decoupler and whole-loop analysis).
    decoupler : str
        "simplified" or "static" (which decoupler the FO-PI runs behind).
    integer_fit : IntegerFit
        The alpha = 1 fits of the two integer baselines.
    output_labels, input_labels : list of str
    """

    success: bool
    message: str
    model: object
    Ts: float
    designs: dict
    decentralized: object
    decoupler: str
    integer_fit: object
    output_labels: list
    input_labels: list


def _elements(model):
    """(K, T, alpha, L) per element of an FOPDT TfMatrix; ValueError for another shape."""
    rows = []
    for i in range(model.noutputs):
        row = []
        for j in range(model.ninputs):
            p = fopdt_parameters(model[i, j])
            if p is None:
                raise ValueError(f"model[{i}, {j}] must be an FOPDT K e^(-Ls)/(T s^alpha + 1)")
            row.append((p["K"], p["T"], p["alpha"], p["L"]))
        rows.append(row)
    return rows


def _with_delay(model, extra):
    return tf_matrix([[model[i, j].with_delay(model[i, j].delay + extra)
                       for j in range(model.ninputs)] for i in range(model.noutputs)])


def choose_decoupler(model):
    """The simplified decoupler of eq. 4.14 if proper (eq. 4.16), else its static part D(0)
    (proper always). Returns (name, Decoupler or 2-D list of numbers, note)."""
    try:
        d = design_decoupler(model, method="simplified")
        if d.proper and d.D is not None:
            return "simplified", d, "simplified decoupler (eq. 4.14), proper"
        why = d.message
    except ValueError as err:
        why = str(err)
    g = np.real(np.asarray(model.dcgain(), dtype=float))
    static = [[1.0, -g[0, 1] / g[0, 0]], [-g[1, 0] / g[1, 1], 1.0]]
    return "static", static, (f"static decoupler D(0) of eq. 4.14 (the dynamic one is not "
                              f"realizable: {why})")


def design_controllers(model, Ts=TS, omega_c=0.15, phase_margin=60.0, flat_phase=True,
                       tau_c=None, fo_horizons=(40, 10), int_horizons=(30, 20), wy=(1.0, 0.5),
                       wdu=1e-3, output_labels=("y1", "y2"), input_labels=("u1", "u2")):
    """Design the four controllers of the workflow from an identified 2 x 2 model.

    Parameters
    ----------
    model : TfMatrix
        2 x 2 FOPDT elements (deviations from rest, degC per count; negative gains: heating
        with u < 0).
    Ts : float
        The loop's sampling time (s).
    omega_c, phase_margin, flat_phase :
        The FO-PI specifications of each decoupled loop (rad/s, degrees, flat phase at
        ``omega_c``).
    tau_c : float, optional
        SIMC closed-loop time constant (s); default ``1 / omega_c``, the FO-PI's speed.
    fo_horizons, int_horizons : (Np, Nu)
    wy, wdu :
        MPC output and move weights (section 5.6's ``W_y``; a small move weight).
    output_labels, input_labels :
        1-based board names for the report.

    Returns
    -------
    DesignResult
        ValueError for a model that is not 2 x 2 FOPDT.
    """
    if model.shape != (2, 2):
        raise ValueError(f"model must be 2 x 2, got {model.shape}")
    Ts = float(Ts)
    el = _elements(model)
    out_l, in_l = list(output_labels), list(input_labels)
    tau_c = 1.0 / float(omega_c) if tau_c is None else float(tau_c)
    designs, notes = {}, []
    bounds = dict(u_min=-U_LIMIT, u_max=U_LIMIT)

    # FO-PI on the decoupled loops
    pi_loop = tf_matrix([[loop_model(model[i, j], Ts) for j in range(2)] for i in range(2)])
    dec_name, dec, dec_note = choose_decoupler(model)
    D = dec.D if dec_name == "simplified" else tf_matrix(dec)
    dd = tune_decentralized(pi_loop, D, omega_c=omega_c, phase_margin=phase_margin,
                            flat_phase=flat_phase, form="fopi")
    block = DecouplerFilter(dec, Ts, **({} if dec_name == "simplified" else
                                        dict(structure="series")),
                            lower=[-U_LIMIT] * 2, upper=[U_LIMIT] * 2)
    fopi = DecoupledController(DecentralizedPi(dd.controllers, Ts, **bounds), block)
    params = [("decoupler", dec_note + f"; realized at Ts {Ts:g} s, max relative error "
                                       f"{block.max_relative_error:.2g}")]
    achieved = []
    for k, (c, r) in enumerate(zip(dd.controllers, dd.loops)):
        params.append((f"loop {k + 1} ({out_l[k]} <- {in_l[k]})",
                       f"Kp {c.Kp:.4g}, Ki {c.Ki:.4g}, lambda {c.lam:.3g}"))
        for s in r.specs:
            achieved.append((f"loop {k + 1} {s.name}",
                             f"{s.achieved:.4g} (target {s.target:.4g}) {s.unit}".strip()))
        achieved.append((f"loop {k + 1} Ms", f"{r.ms:.3g}"))
    achieved.append(("interaction residue max |Q_ij|/|Q_jj|", f"{dd.interaction_residue:.3g}"))
    designs["fopi"] = ControllerDesign("fopi", CONTROLLERS["fopi"], fopi, params, achieved)
    if not dd.success:
        notes.append(f"FO-PI: {dd.message}")

    # the alpha = 1 fits of both integer baselines (the identified delay added afterwards: it
    # only shifts the step response)
    fit = fit_integer_models([[e[:3] for e in row] for row in el], dt=Ts)
    for i in range(2):
        for j in range(2):
            fit.params[i][j]["L"] += el[i][j][3]

    # SIMC PI on the diagonal fits, 1.5 samples of loop delay
    tunings = [simc(fopdt(fit.params[i][i]["K"], fit.params[i][i]["T"], 1.0,
                          fit.params[i][i]["L"] + 1.5 * Ts), tau_c=tau_c) for i in range(2)]
    pi = DecentralizedPi([t.controller for t in tunings], Ts, **bounds)
    params = [(f"loop {i + 1} ({out_l[i]} <- {in_l[i]})",
               f"Kp {t.controller.Kp:.4g}, Ki {t.controller.Ki:.4g} (SIMC, tau_c {tau_c:.3g} s "
               f"on K {t.model.gain:.3g}, T {t.model.time_constant:.3g} s, L "
               f"{t.model.delay:.3g} s)") for i, t in enumerate(tunings)]
    achieved = []
    for i, t in enumerate(tunings):
        res = _pi_margins(t.model.to_fotf(), t.controller)
        achieved += [(f"loop {i + 1} omega_c", f"{res[0]:.3g} rad/s"),
                     (f"loop {i + 1} phase margin", f"{res[1]:.3g} deg")]
    designs["pi"] = ControllerDesign("pi", CONTROLLERS["pi"], pi, params, achieved)

    # the MPCs: FO model with the kernel predictor (commensurate orders) or, for identified
    # orders that differ, Oustaloup's (eq. 4.38, the dissertation's route); integer fits by ZOH
    try:
        fo_model = mpc_model(_with_delay(model, Ts), Ts, method="kernel")
    except ValueError as err:
        if "commensurate" not in str(err):
            raise
        fo_model = mpc_model(_with_delay(model, Ts), Ts, method="oustaloup")
        notes_fo = ("the identified orders are not commensurate, which the exact kernel "
                    "predictor needs: Oustaloup's realization of each s^alpha (eq. 4.38)")
    else:
        notes_fo = "the exact kernel predictor"
    int_tf = tf_matrix([[Fotf([p["K"]], [0.0], [p["T"], 1.0], [1.0, 0.0], delay=p["L"] + Ts)
                         for p in row] for row in fit.params])
    int_model = mpc_model(int_tf, Ts, method="integer")
    for key, m, (Np, Nu) in (("mpc", fo_model, fo_horizons), ("impc", int_model, int_horizons)):
        ctrl = Mpc(m, Np, Nu, wy=wy, wdu=wdu, **bounds)
        params = [("horizons", f"Np {Np}, Nu {Nu} ({Np * Ts:g} s of prediction)"),
                  ("weights", f"W_y diag({wy[0]:g}, {wy[1]:g}), W_du {wdu:g}"),
                  ("input bounds", f"|u| <= {U_LIMIT:g} counts"),
                  ("model", f"{m.description} ({m.A.shape[0]} states)"
                            + (f"; {notes_fo}" if key == "mpc" else ""))]
        designs[key] = ControllerDesign(key, CONTROLLERS[key], ctrl, params,
                                        [("offset-free", "constant output disturbance estimate")])
    ok = bool(dd.success)
    msg = (("four controllers designed" if ok else "; ".join(notes))
           + f"; FO-PI behind the {dec_note}")
    return DesignResult(ok, msg, model, Ts, designs, dd, dec_name, fit, out_l, in_l)


def _pi_margins(G, C, omega=None):
    """Gain crossover (rad/s) and phase margin (deg) of ``C(jw) G(jw)`` on a grid (a PI on an
    integer FOPDT: one crossover)."""
    w = np.logspace(-4, 2, 6001) if omega is None else omega
    s = 1j * w
    L = (C.Kp + C.Ki / s**C.lam) * G(s)
    k = np.nonzero(np.diff(np.sign(np.abs(L) - 1.0)))[0]
    if k.size == 0:
        return math.nan, math.nan
    k = int(k[0])
    ph = np.unwrap(np.angle(L))
    pm = 180.0 + math.degrees(float(ph[k]))
    return float(w[k]), (pm + 180.0) % 360.0 - 180.0


def model_to_dict(model, output_labels=None, input_labels=None):
    """An FOPDT TfMatrix as plain data (JSON-ready): ``elements[i][j]`` with ``K`` (degC per
    count), ``T`` (s^alpha), ``alpha``, ``L`` (s), and the 1-based channel names."""
    el = _elements(model)
    return {"elements": [[dict(zip(("K", "T", "alpha", "L"), e)) for e in row] for row in el],
            "outputs": list(output_labels or [f"y{i + 1}" for i in range(model.noutputs)]),
            "inputs": list(input_labels or [f"u{j + 1}" for j in range(model.ninputs)])}


def model_from_dict(data):
    """The TfMatrix of :func:`model_to_dict`'s data; ValueError for another shape."""
    try:
        rows = [[Fotf([float(e["K"])], [0.0], [float(e["T"]), 1.0], [float(e["alpha"]), 0.0],
                      delay=float(e["L"])) for e in row] for row in data["elements"]]
        return tf_matrix(rows, inputs=list(data["inputs"]), outputs=list(data["outputs"]))
    except (KeyError, TypeError) as err:
        raise ValueError(f"a model must have 'elements' [[{{K, T, alpha, L}}]], 'outputs' and "
                         f"'inputs', got {err!r}") from None
