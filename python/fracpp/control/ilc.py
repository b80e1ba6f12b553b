"""Fractional-order iterative learning control (dissertation sec. 4.5.3, eqs. 4.61-4.62), in C++
(``fracpp::control::Ilc``, ``ilc_convergence``, ``run_ilc``).

A batch process repeats a trial of ``N`` samples from the same initial state; between trials the
learning law

    u_{k+1} = Q[(1 - beta) u_k + beta u_0 + Gamma_p e~_k + Gamma_d D^alpha e~_k],
    e~_k(t) = e_k(t + shift dt),   e_k = y_d - y_k,

(P-type: ``d_gain=0``; D^alpha-type: ``p_gain=0``; Li, Chen & Ahn 2011, Chen & Moore 2001) makes the
next input from the last trial's error. D^alpha is the Gruenwald-Letnikov derivative of the
samples (eq. 2.8), ``shift`` the plant's dead time in samples, Q an optional zero-phase FIR filter,
beta a forgetting factor. Its convergence is checked from a model through the lifted system: with
``G`` the lower-triangular Toeplitz matrix of the plant's Markov parameters at ``dt``, the input
error contracts by ``M = Q((1 - beta) I - L G)`` per trial; ``||M||_2 < 1`` is monotone
convergence, and without Q the single eigenvalue ``(1 - beta) - l_0 h_shift`` is the sampled form
of the text's ``|1 - Gamma C B| < 1``.

:func:`run_ilc_study` runs the repeated thermal batch of a Peltier element (eq. 5.14, heating,
with a dead time) and writes the figure and table.

>>> import numpy as np, fracpp
>>> G = fracpp.tf("exp(-0.2 s)/(s + 1)")
>>> ilc = fracpp.control.Ilc(100, dt=0.1, p_gain=1.5, shift=2)
>>> fracpp.control.ilc_convergence(G, ilc).converges
True
>>> r = fracpp.control.run_ilc(G, np.sin(np.linspace(0, 3, 100)) ** 2, 20, ilc)
>>> bool(r.error_rms[-1] < 0.1 * r.error_rms[0])
True
"""
from __future__ import annotations

import math
import pathlib
from dataclasses import dataclass, field

import numpy as np

from .. import _core
from .._validate import integer, real, vector
from .block import _plant
from ..lti import Fotf

__all__ = ["Ilc", "IlcResult", "batch_markov_parameters", "ilc_convergence", "ilc_iteration_matrix",
           "run_ilc", "PELTIER_HEATING", "ilc_study_plant", "ilc_study_reference", "IlcStudy",
           "run_ilc_study"]


class Ilc:
    """Real-time iterative learning control block for trials of ``n_samples`` samples at ``dt``.

    ``update(e_k)`` returns the next trial's input from the error of the trial just run (with
    :attr:`input`); construction allocates, ``update`` does not (in C++).

    Parameters
    ----------
    n_samples : int
        Trial length N, >= 1.
    dt : float
        Sampling time, > 0.
    p_gain, d_gain : float
        Gamma_p (P part) and Gamma_d (D^alpha part); not both 0. Their sign must be that of the
        plant's gain for convergence.
    alpha : float
        Order of the Gruenwald-Letnikov derivative, in (0, 2].
    shift : int
        Dead time of the plant in samples, in [0, N - 1]: the update of u(t) uses e(t + shift dt).
    forgetting : float
        beta in [0, 1): forgetting towards the first trial's input.
    q_filter : array_like, optional
        Half of a zero-phase FIR Q filter: ``q[0] > 0`` for lag 0, ``q[j] >= 0`` for lags +-j;
        each row normalised to unit sum.
    u_min, u_max : float
        Input limits (the update is projected onto them).
    divergence_ratio : float
        A trial whose RMS error exceeds this times the first trial's is reported as diverging.
    """

    def __init__(self, n_samples, dt, p_gain=0.0, d_gain=0.0, alpha=1.0, shift=0, forgetting=0.0,
                 q_filter=None, u_min=-np.inf, u_max=np.inf, divergence_ratio=1e3):
        q = np.zeros(0) if q_filter is None else vector(q_filter, "q_filter")
        self._options = _core.IlcOptions(
            p_gain=real(p_gain, "p_gain"), d_gain=real(d_gain, "d_gain"), alpha=real(alpha, "alpha"),
            shift=integer(shift, "shift"), forgetting=real(forgetting, "forgetting"), q_filter=q,
            u_min=real(u_min, "u_min"), u_max=real(u_max, "u_max"),
            divergence_ratio=real(divergence_ratio, "divergence_ratio"))
        self._c = _core.Ilc(integer(n_samples, "n_samples"), real(dt, "dt"), self._options)

    def update(self, error):
        """The next trial's input (N samples) from the last trial's error ``y_d - y``."""
        return self._c.update(vector(error, "error", size=self.n_samples))

    def reset(self, u0=None):
        """Back to the first trial, with input ``u0`` (default zeros)."""
        if u0 is None:
            self._c.reset()
        else:
            self._c.reset(vector(u0, "u0", size=self.n_samples))

    @property
    def input(self):
        """The input of the next trial."""
        return self._c.input

    @property
    def learning_weights(self):
        """``l_j``: the update adds ``sum_j l_j e~(i - j)``; ``Gamma_p delta + Gamma_d dt^-alpha g_j``
        with ``g_j = (-1)^j binom(alpha, j)``."""
        return self._c.learning_weights

    @property
    def status(self):
        """:class:`IlcStatus` after the last update (trials, errors, diverged, saturated)."""
        return self._c.status

    @property
    def message(self):
        return self._c.message

    @property
    def n_samples(self):
        return self._c.n_samples

    @property
    def dt(self):
        return self._c.dt

    @property
    def options(self):
        return self._options


def batch_markov_parameters(plant, dt, n_samples):
    """Markov parameters ``h_0..h_{N-1}`` of a Fotf plant's batch trial: its response from rest to a
    unit pulse at sample 0 (FractionalStepper on the commensurate realization, the input piecewise
    linear and 0 one sample before the trial, the delay a whole number of samples), so a trial is
    exactly ``y = G u`` with ``G = toeplitz(h)`` lower triangular.

    Raises ValueError for an unstable plant, a delay that is not whole samples, or an improper or
    incommensurate plant."""
    return _core.batch_markov_parameters(_plant(plant, "plant"), real(dt, "dt"), integer(n_samples, "n_samples"))


def _markov(plant, ilc):
    if not isinstance(ilc, Ilc):
        raise ValueError(f"ilc must be a fracpp.control.Ilc, got {type(ilc).__name__}")
    if isinstance(plant, (str, Fotf, _core.Fotf)):
        return batch_markov_parameters(plant, ilc.dt, ilc.n_samples)
    return vector(plant, "markov", size=ilc.n_samples, finite=True)


def ilc_iteration_matrix(plant, ilc):
    """The lifted iteration matrix ``M = Q((1 - beta) I - L G_s)`` on the first ``N - shift``
    samples, ``G_s[i, j] = h[i + shift - j]``; ``plant`` is a Fotf or its N Markov parameters."""
    return _core.ilc_iteration_matrix(_markov(plant, ilc), ilc.dt, ilc.options)


def ilc_convergence(plant, ilc):
    """Convergence of ``ilc`` on ``plant`` predicted from the lifted system.

    Parameters
    ----------
    plant : Fotf or array_like
        The plant (its batch Markov parameters at ``ilc.dt`` are computed) or ``h_0..h_{N-1}``.
    ilc : Ilc

    Returns
    -------
    IlcConvergence
        ``first_markov`` (h_shift), ``scalar_factor`` (``|(1 - beta) - l_0 h_shift|``, the spectral
        radius when the lifted map is triangular), ``contraction`` (``||M||_2``, a bound on the
        per-trial ratio), ``triangular``, ``converges``, ``monotone``, ``message``; for a Fotf
        plant also the text's continuous-time ``|1 - Gamma_d C B|`` (``text_factor``, where
        ``text_applies``: a D^alpha part of the plant's commensurate order, relative degree one).
    """
    if isinstance(plant, (str, Fotf, _core.Fotf)):
        if not isinstance(ilc, Ilc):
            raise ValueError(f"ilc must be a fracpp.control.Ilc, got {type(ilc).__name__}")
        return _core.ilc_convergence(_plant(plant, "plant"), ilc.n_samples, ilc.dt, ilc.options)
    return _core.ilc_convergence(_markov(plant, ilc), ilc.dt, ilc.options)


class IlcResult:
    """Per-trial record of :func:`run_ilc`: row ``k`` of ``inputs``, ``outputs``, ``errors`` is trial
    ``k``; ``error_rms`` and ``error_max`` per trial; ``success``/``message`` (a diverging run or a
    non-finite process output stops it, keeping the trials run); ``convergence`` the prediction
    (None when the plant was a callable)."""

    def __init__(self, run, convergence=None):
        self._r = run
        self.convergence = convergence

    time = property(lambda self: self._r.time)
    reference = property(lambda self: self._r.reference)
    inputs = property(lambda self: self._r.inputs)
    outputs = property(lambda self: self._r.outputs)
    errors = property(lambda self: self._r.errors)
    error_rms = property(lambda self: self._r.error_rms)
    error_max = property(lambda self: self._r.error_max)
    trials = property(lambda self: self._r.trials)
    status = property(lambda self: self._r.status)
    success = property(lambda self: self._r.success)
    message = property(lambda self: self._r.message)

    @property
    def ratios(self):
        """Measured per-trial contraction ``error_rms[k + 1] / error_rms[k]``."""
        e = self.error_rms
        return e[1:] / np.where(e[:-1] > 0, e[:-1], np.nan)

    def plot(self, ax=None, trials=None):
        """RMS error per trial (semilog, left) and the outputs of some trials against the reference
        (right); returns the two axes."""
        import matplotlib.pyplot as plt

        if ax is None:
            _, ax = plt.subplots(1, 2, figsize=(10, 3.8))
        a_e, a_y = ax
        k = np.arange(self.trials)
        a_e.semilogy(k, self.error_rms, "o-", ms=3, label="RMS error")
        if self.convergence is not None and self.trials:
            a_e.semilogy(k, self.error_rms[0] * self.convergence.contraction ** k, "--",
                         label=r"$\|M\|_2^k$ bound")
        a_e.set_xlabel("trial")
        a_e.set_ylabel("RMS tracking error")
        a_e.grid(True, which="both", alpha=0.3)
        a_e.legend(fontsize=8)
        shown = trials if trials is not None else sorted({0, 1, min(5, self.trials - 1), self.trials - 1})
        a_y.plot(self.time, self.reference, "k--", lw=1.5, label="reference")
        for j in shown:
            if 0 <= j < self.trials:
                a_y.plot(self.time, self.outputs[j], lw=1, label=f"trial {j}")
        a_y.set_xlabel("Time (s)")
        a_y.set_ylabel("y")
        a_y.grid(True, alpha=0.3)
        a_y.legend(fontsize=8)
        return a_e, a_y


def run_ilc(plant, reference, trials, ilc, noise_std=0.0, seed=0, u0=None):
    """Runs ``trials`` trials of iterative learning control on a batch process.

    Parameters
    ----------
    plant : Fotf or callable
        A stable Fotf whose delay is a whole number of samples (simulated from rest each trial by
        FractionalStepper, in C++), or any batch process ``plant(u) -> y`` (N samples in and out,
        the same initial state every call).
    reference : array_like
        The desired output y_d, N = ``ilc.n_samples`` samples.
    trials : int
        Number of trials, >= 1.
    ilc : Ilc
        The learning law (its options; the object itself is not advanced).
    noise_std : float
        Standard deviation of white Gaussian measurement noise on y (seeded by ``seed``).
    u0 : array_like, optional
        Input of the first trial (default zeros).

    Returns
    -------
    IlcResult
    """
    if not isinstance(ilc, Ilc):
        raise ValueError(f"ilc must be a fracpp.control.Ilc, got {type(ilc).__name__}")
    r = vector(reference, "reference", size=ilc.n_samples, finite=True)
    u0 = np.zeros(0) if u0 is None else vector(u0, "u0", size=ilc.n_samples, finite=True)
    seed = integer(seed, "seed", minimum=0)
    conv = None
    if isinstance(plant, (str, Fotf, _core.Fotf)):
        plant = _plant(plant, "plant")
        conv = ilc_convergence(plant, ilc)
    elif not callable(plant):
        raise ValueError(f"plant must be a Fotf or a callable u -> y, got {type(plant).__name__}")
    run = _core.run_ilc(plant, r, integer(trials, "trials", minimum=1), ilc.dt, ilc.options,
                        real(noise_std, "noise_std"), seed, u0)
    return IlcResult(run, conv)


# --- the repeated thermal batch of a Peltier element -----------------------------------------

#: Eq. 5.14, heating of zone 1 by input 1: ``(K, T, alpha)`` of ``K / (T s^alpha + 1)`` (degC per
#: PWM count; the same element as ``fracpp.lab.mpc_study.HEATING[0][0]``).
PELTIER_HEATING = (-0.158, 15.7, 0.8)
#: Ambient temperature of the study's plots (degC; section 5.6's experiment).
AMBIENT = 24.0


def ilc_study_plant(dt=0.2, delay_samples=2):
    """``-0.158 e^{-L s} / (15.7 s^0.8 + 1)`` (eq. 5.14) with ``L = delay_samples * dt``."""
    K, T, alpha = PELTIER_HEATING
    return Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=integer(delay_samples, "delay_samples", 0) * real(dt, "dt"))


def ilc_study_reference(dt=0.2, duration=60.0, rise=6.0, start=2.0, ramp=30.0):
    """A ramp-and-hold temperature rise over ambient (degC): 0 until ``start``, a raised-cosine ramp
    to ``rise`` over ``ramp`` seconds, then held until ``duration``."""
    t = np.arange(int(round(duration / dt))) * dt
    x = np.clip((t - start) / ramp, 0.0, 1.0)
    return t, rise * 0.5 * (1.0 - np.cos(np.pi * x))


@dataclass
class IlcStudy:
    """Result of :func:`run_ilc_study`: one row per learning law (``rows``: dicts of the table's
    columns), the runs by name and the files written."""

    rows: list
    runs: dict
    files: list = field(default_factory=list)

    def table_markdown(self):
        cols = list(self.rows[0].keys())
        lines = ["| " + " | ".join(cols) + " |", "|" + "|".join("---" for _ in cols) + "|"]
        for row in self.rows:
            lines.append("| " + " | ".join(_cell(row[c]) for c in cols) + " |")
        return "\n".join(lines)


def _cell(v):
    if isinstance(v, float):
        return "nan" if math.isnan(v) else f"{v:.4g}"
    return str(v)


def _predicted_rms(M, e0_learnable, shift, e0_full, trials):
    """RMS error per trial of the lifted model: the learnable samples follow M^k, the first
    ``shift`` samples keep trial 0's error."""
    n = e0_full.size
    head = float(np.sum(e0_full[:shift] ** 2))
    out, e = [], e0_learnable.copy()
    for _ in range(trials):
        out.append(math.sqrt((head + float(e @ e)) / n))
        e = M @ e
    return np.array(out)


def run_ilc_study(out="out/ilc", trials=40, dt=0.2, delay_samples=2, noise_std=0.02, seed=1):
    """The repeated thermal batch: ILC on a Peltier element's heating model (eq. 5.14) with a dead
    time of ``delay_samples`` samples, tracking a ramp-and-hold rise (:func:`ilc_study_reference`),
    the plant reset to rest before each trial, inputs limited to the PWM range [-255, 255].

    Laws: P-type (``Gamma_p = 1/K``, deadbeat at DC), D^alpha-type with the plant's order
    (``Gamma_d = T/K``: the text's continuous-time condition ``1 - Gamma_d C B = 0``, C B = K/T),
    PD^alpha-type, the D^alpha law with measurement noise (with and without a Q filter), and two
    P-type gains without input limits: ``1/h_s`` (the scalar condition met with factor 0, but
    ``||M||_2 >> 1``: transient growth) and the wrong sign (diverges). A run stops when its RMS
    error exceeds 100 times the first trial's. For each: the predicted ``|(1 - beta) - l_0 h_s|`` and
    ``||M||_2``, the lifted model's error prediction against the trials, and the measured per-trial
    ratio.

    Writes ``ilc_errors.png`` (RMS error per trial, semilog, with the lifted prediction; measured
    ratios against the predicted bound; outputs and inputs per trial), ``ilc_table.md`` and
    ``ilc_table.csv`` under ``out``. Returns an :class:`IlcStudy`.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    K, T, alpha = PELTIER_HEATING
    plant = ilc_study_plant(dt, delay_samples)
    t, r = ilc_study_reference(dt)
    n = t.size
    limits = dict(u_min=-255.0, u_max=255.0, shift=delay_samples, divergence_ratio=100.0)
    h = batch_markov_parameters(plant, dt, n)
    unlimited = dict(shift=delay_samples, divergence_ratio=100.0)
    laws = [
        ("P", dict(p_gain=1.0 / K), limits, 0.0),
        ("D^0.8", dict(d_gain=T / K, alpha=alpha), limits, 0.0),
        ("PD^0.8", dict(p_gain=1.0 / K, d_gain=T / K, alpha=alpha), limits, 0.0),
        ("D^0.8 + noise", dict(d_gain=T / K, alpha=alpha), limits, noise_std),
        ("D^0.8 + noise + Q", dict(d_gain=T / K, alpha=alpha, q_filter=[0.4, 0.2, 0.1]), limits, noise_std),
        ("P deadbeat (1/h_s), no limits", dict(p_gain=1.0 / h[delay_samples]), unlimited, 0.0),
        ("P wrong sign (-1/K), no limits", dict(p_gain=-1.0 / K), unlimited, 0.0),
    ]
    rows, runs = [], {}
    for name, opts, bounds, noise in laws:
        ilc = Ilc(n, dt, **opts, **bounds)
        res = run_ilc(plant, r, trials, ilc, noise_std=noise, seed=seed)
        conv = res.convergence
        M = ilc_iteration_matrix(h, ilc)
        e0 = res.errors[0]
        pred = _predicted_rms(M, e0[delay_samples:], delay_samples, e0, res.trials)
        ratios = res.ratios
        sat = bool(np.any(np.abs(res.inputs) >= 255.0))
        runs[name] = (res, pred)
        rows.append({
            "law": name,
            "Gamma_p": opts.get("p_gain", 0.0),
            "Gamma_d": opts.get("d_gain", 0.0),
            "noise (degC)": noise,
            "text abs(1 - Gamma_d CB)": conv.text_factor if conv.text_applies else float("nan"),
            "sampled abs(1 - l0 h_s)": conv.scalar_factor,
            "norm2(M)": conv.contraction,
            "predicted": ("diverges" if not conv.converges else
                          "converges, monotone" if conv.monotone else "converges, not monotone"),
            "median ratio (trials 1-10)": float(np.nanmedian(ratios[:10])) if ratios.size else float("nan"),
            "max ratio": float(np.nanmax(ratios)) if ratios.size else float("nan"),
            "RMS trial 0": float(res.error_rms[0]),
            "RMS last": float(res.error_rms[-1]),
            "max abs(e) last": float(res.error_max[-1]),
            "trials run": int(res.trials),
            "max rel. dev. from lifted (noise-free)": (float(np.max(np.abs(res.error_rms - pred) / pred))
                                                     if noise == 0.0 and not sat else float("nan")),
            "status": "ok" if res.success else "stopped: diverging",
        })

    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    a_e, a_q, a_y, a_u = axes.ravel()
    for name, (res, pred) in runs.items():
        k = np.arange(res.trials)
        line, = a_e.semilogy(k, res.error_rms, "o-", ms=3, label=name)
        if "noise" not in name:
            a_e.semilogy(k, pred, ":", color=line.get_color(), lw=1)
        if res.trials > 1:
            a_q.plot(k[1:], res.ratios, "o-", ms=3, color=line.get_color(), label=name)
            a_q.axhline(res.convergence.contraction, color=line.get_color(), ls="--", lw=0.8)
    a_e.set_xlabel("trial")
    a_e.set_ylabel("RMS tracking error (degC)")
    a_e.set_title("ILC on eq. 5.14 with dead time: error per trial (dotted: lifted model)")
    a_e.set_ylim(top=1e4)
    a_e.grid(True, which="both", alpha=0.3)
    a_e.legend(fontsize=7)
    a_q.set_xlabel("trial")
    a_q.set_ylabel("RMS ratio trial k / trial k-1")
    a_q.set_title(r"measured ratio; dashed: predicted bound $\|M\|_2$")
    a_q.set_ylim(0.0, 2.0)
    a_q.grid(True, alpha=0.3)
    res = runs["D^0.8"][0]
    a_y.plot(t, AMBIENT + r, "k--", lw=1.5, label="reference")
    for j in sorted({j for j in (0, 1, 2, 5, res.trials - 1) if j < res.trials}):
        a_y.plot(t, AMBIENT + res.outputs[j], lw=1, label=f"trial {j}")
        a_u.plot(t, res.inputs[j], lw=1, label=f"trial {j}")
    a_y.set_xlabel("Time (s)")
    a_y.set_ylabel("temperature (degC)")
    a_y.set_title(r"D$^{0.8}$-type ILC: plate temperature per trial")
    a_y.grid(True, alpha=0.3)
    a_y.legend(fontsize=7)
    a_u.set_xlabel("Time (s)")
    a_u.set_ylabel("u (PWM counts; < 0 heats)")
    a_u.set_title("input per trial")
    a_u.grid(True, alpha=0.3)
    fig.tight_layout()
    files = [folder / "ilc_errors.png"]
    fig.savefig(files[0], dpi=120)
    plt.close(fig)

    study = IlcStudy(rows, runs, files)
    note = (f"\nPlant: {K} e^(-{delay_samples * dt:g} s) / ({T} s^{alpha} + 1) (eq. 5.14, heating), "
            f"dt = {dt} s, N = {n} samples, {trials} trials, reference: {r[-1]:g} degC rise "
            f"(ambient {AMBIENT} degC), u in [-255, 255]. Predicted: sampled |1 - l0 h_s| (spectral "
            "radius of the lifted map without Q) and ||M||_2 (bound on the per-trial ratio); the "
            "text's continuous condition |1 - Gamma_d C B| < 1 (C B = K/T here; nan: does not apply).\n")
    md = folder / "ilc_table.md"
    md.write_text(study.table_markdown() + "\n" + note)
    csv = folder / "ilc_table.csv"
    cols = list(rows[0].keys())
    csv.write_text("\n".join([",".join(cols)] + [",".join(_cell(row[c]) for c in cols) for row in rows]) + "\n")
    study.files += [md, csv]
    return study
