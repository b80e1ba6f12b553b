"""Ready studies on :func:`fracpp.sweep.map`: order-scanning maps, Monte Carlo identification,
robustness over perturbed plants and tuning grids (FO-PI/FO-PID, and MPC weights).

Each study builds its cases, evaluates them on a Dask cluster through :func:`fracpp.sweep.map`
(so ``client=``, ``address=``, ``chunk=``, ``progress=``, ``checkpoint=`` and ``processes=`` work
as there) and returns a result holding the :class:`~fracpp.sweep.SweepResult` (``.sweep``), its
table (``.table``, one row per case, failed cases with their message) and a ``.plot()``.

The functions evaluated on the workers take plain numbers (a plant as its ``K, T, alpha, L``, a
relay as its parameters), so a study runs unchanged on a remote cluster where fracpp is
installed. A checkpoint folder belongs to one study: its manifest names the cases, not the plant
or the controller, so give each study its own folder.

The studies are exported by :mod:`fracpp.sweep` too:

>>> import fracpp, fracpp.sweep
>>> res = fracpp.sweep.inverse_response_map(np.linspace(0.3, 1.0, 8), np.linspace(0.1, 1.8, 10),
...                                         progress=False)
>>> fig = res.plot()
"""
import functools
import math
from collections.abc import Mapping

import numpy as np

from ..control.mpc import Mpc
from ..control.mpc_model import switched_mpc_model
from ..control.pid import FoPid
from ..control.robustness import gain_robustness
from ..control.tuning import tune_fopi, tune_fopid
from ..identify.fopdt import fopdt_from_relays
from ..identify.mimo import fopdt_parameters
from ..identify.relay import Relay, relay_experiment
from ..lab.mpc_study import AMBIENT_C, REFERENCE_C, TS, U_LIMIT, SimulatedPlatform, peltier_models, run_study_loop
from ..lti import Fotf
from ._map import map as sweep_map
from ..timeresp import inverse_response_metrics, plot_inverse_response_map

__all__ = ["StudyResult", "InverseResponseMap", "inverse_response_map", "IdentificationMonteCarlo",
           "identification_monte_carlo", "RobustnessStudy", "robustness", "TuningGrid", "tuning_grid",
           "MpcTuningGrid", "mpc_tuning_grid"]

_FOPDT = ("K", "T", "alpha", "L")
_DISTRIBUTIONS = ("uniform", "normal")
_METRICS = ("stable", "overshoot", "settling_time", "iae", "phase_margin", "ms")


def _plt():
    import matplotlib.pyplot as plt
    return plt


class StudyResult:
    """The outcome of a ready study: its :class:`~fracpp.sweep.SweepResult` and what the study
    adds (its parameters, a plot).

    Attributes
    ----------
    sweep : SweepResult
        One row per case, in the order of the cases; failed cases have ``ok`` False and their
        ``error``.
    """

    def __init__(self, sweep):
        self.sweep = sweep

    @property
    def table(self):
        """The study's table (pandas DataFrame; a numpy record array without pandas)."""
        return self.sweep.table

    def to_numpy(self):
        """The table as a numpy record array."""
        return self.sweep.to_numpy()

    def _column(self, name):
        """Column ``name`` as a float array, NaN in failed cases."""
        rec = self.sweep.to_numpy()
        return np.array([np.nan if v is None else float(v) for v in rec[name]], dtype=float)

    def __len__(self):
        return len(self.sweep)

    def __repr__(self):
        return f"{type(self).__name__}({self.sweep!r})"


def _fopdt(plant, name="plant"):
    """``dict(K, T, alpha, L)`` of an FOPDT plant given as a Fotf ``K e^{-Ls}/(T s^alpha + 1)``
    or a mapping with those keys; ValueError otherwise."""
    if isinstance(plant, Fotf):
        p = fopdt_parameters(plant)
        if p is None:
            raise ValueError(f"{name} must be an FOPDT model K exp(-L s)/(T s^alpha + 1), got {plant!r}")
    elif isinstance(plant, Mapping):
        missing = [k for k in _FOPDT if k not in plant]
        if missing or len(plant) != 4:
            raise ValueError(f"{name} must have exactly the keys K, T, alpha, L, got {sorted(plant)}")
        p = {k: float(plant[k]) for k in _FOPDT}
    else:
        raise ValueError(f"{name} must be a fracpp.Fotf FOPDT model or a dict of K, T, alpha, L, "
                         f"got {type(plant).__name__}")
    if not all(math.isfinite(v) for v in p.values()):
        raise ValueError(f"{name}: K, T, alpha, L must be finite, got {p}")
    if p["K"] == 0 or not p["T"] > 0 or not 0 < p["alpha"] < 2 or p["L"] < 0:
        raise ValueError(f"{name} needs K != 0, T > 0, alpha in (0, 2) and L >= 0, got {p}")
    return p


def _plant_model(K, T, alpha, L):
    """The Fotf ``K e^{-Ls}/(T s^alpha + 1)``."""
    return Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=L)


def _times(timepts, name="timepts"):
    t = np.asarray(timepts, dtype=float)
    if t.ndim == 0:
        if not (math.isfinite(float(t)) and float(t) > 0):
            raise ValueError(f"{name} must be a final time > 0 or an increasing array, got {timepts!r}")
        return np.linspace(0.0, float(t), 500)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0) or t[0] < 0:
        raise ValueError(f"{name} must be a 1-D increasing array of times >= 0 with at least 2 points")
    return t


def _loop_metrics(G, C, t, tol):
    """Stability, overshoot (%), 2 % settling time, IAE, phase margin (deg) and Ms of the unity
    feedback loop of ``G`` and ``C`` with a set-point step on the times ``t``: the figures of
    :func:`~fracpp.control.gain_robustness` at gain 1, and its message."""
    r = gain_robustness(G, C, gains=[1.0], timepts=t, tol=tol)
    out = {"stable": bool(r.stable[0])}
    out.update({k: float(getattr(r, k)[0]) for k in _METRICS[1:]})
    out["message"] = r.messages[0]
    return out


# inverse_response_map

def _inverse_response_case(alpha, beta, K, b, a2, a1, t):
    m = inverse_response_metrics(K, b, beta, a2, a1, alpha, t)
    return {"stable": m["stable"], "undershoot": float(m["undershoot"]), "overshoot": float(m["overshoot"]),
            "rise_time": float(m["rise_time"]), "settling_time": float(m["settling_time"]),
            "peak_time_undershoot": float(m["peak_time_undershoot"])}


class InverseResponseMap(StudyResult):
    """Undershoot, overshoot, rise and settling time of ``K (-b s^beta + 1) / (a2 s^(2 alpha) +
    a1 s^alpha + 1)`` over a grid of (alpha, beta): the order scanning of the dissertation's
    figures 2.16-2.19 (section 2.3.4, eqs. 2.83 and 2.85).

    Attributes
    ----------
    alphas, betas : ndarray
        The grid's axes (alpha varies slowest in the table).
    sweep : SweepResult
        Columns ``alpha, beta, stable, undershoot, overshoot, rise_time, settling_time,
        peak_time_undershoot, ok, error``; undershoot and overshoot are fractions of ``|K|``.
        Pairs with ``beta >= 2 alpha`` (not strictly proper) are failed rows with the reason.
    """

    def __init__(self, sweep, alphas, betas):
        super().__init__(sweep)
        self.alphas = alphas
        self.betas = betas

    def grid(self, name):
        """Column ``name`` as an array of shape ``(len(alphas), len(betas))`` (NaN where the case
        failed or the denominator is unstable)."""
        return self._column(name).reshape(self.alphas.size, self.betas.size)

    def to_dict(self):
        """The map in the form of :func:`fracpp.inverse_response_map` (``alphas``, ``betas`` and
        the 2-D arrays ``undershoot``, ``overshoot``, ``rise_time``, ``settling_time``)."""
        out = {k: self.grid(k) for k in ("undershoot", "overshoot", "rise_time", "settling_time")}
        out["alphas"], out["betas"] = self.alphas, self.betas
        return out

    def plot(self, axes=None):
        """Filled-contour heat maps of undershoot and overshoot versus (beta, alpha), as the
        dissertation's figure 2.16 (:func:`fracpp.plot_inverse_response_map`). Returns the figure."""
        axes = plot_inverse_response_map(self.to_dict(), axes)
        return axes[0].figure


def inverse_response_map(alphas, betas, K=1.0, b=1.0, a2=1.0, a1=1.0, t=None, **sweep_options):
    """Order scanning of the inverse response over (alpha, beta) at any resolution on Dask.

    One case per grid point evaluates :func:`fracpp.inverse_response_metrics` (the step response
    by the inverse Laplace transform in C++): the parallel form of
    :func:`fracpp.inverse_response_map`, for the dissertation's figures 2.16-2.19 at fine
    resolution.

    Parameters
    ----------
    alphas, betas : array_like
        Denominator order alpha (> 0) and numerator order beta (>= 0); pairs need
        ``beta < 2 alpha``, the others become failed rows.
    K, b, a2, a1 : float, optional
        The model's gain and coefficients (default the normalized model eq. 2.85).
    t : array_like, optional
        Times of the step responses (default 0..50 in 1001 points).
    **sweep_options
        ``client``, ``address``, ``chunk``, ``progress``, ``checkpoint``, ``processes`` of
        :func:`fracpp.sweep.map`.

    Returns
    -------
    InverseResponseMap

    Raises
    ------
    ValueError
        For empty or non-finite axes, K or a2 zero, invalid times or sweep options.

    Examples
    --------
    >>> m = inverse_response_map(np.linspace(0.3, 1.2, 46), np.linspace(0.0, 2.0, 51), progress=False)
    >>> m.grid("undershoot").shape
    (46, 51)
    """
    alphas = np.atleast_1d(np.asarray(alphas, dtype=float))
    betas = np.atleast_1d(np.asarray(betas, dtype=float))
    for name, axis in (("alphas", alphas), ("betas", betas)):
        if axis.ndim != 1 or axis.size == 0 or not np.all(np.isfinite(axis)):
            raise ValueError(f"{name} must be a non-empty 1-D array of finite orders")
    for name, v in (("K", K), ("b", b), ("a2", a2), ("a1", a1)):
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v}")
    if K == 0 or a2 == 0:
        raise ValueError(f"K and a2 must be non-zero, got K={K}, a2={a2}")
    t = np.linspace(0.0, 50.0, 1001) if t is None else _times(t, "t")
    fn = functools.partial(_inverse_response_case, K=float(K), b=float(b), a2=float(a2), a1=float(a1), t=t)
    res = sweep_map(fn, {"alpha": alphas, "beta": betas}, **sweep_options)
    return InverseResponseMap(res, alphas, betas)


# identification_monte_carlo

def _relay_spec(relay, name):
    if not isinstance(relay, Relay):
        raise ValueError(f"{name} must be a fracpp.identify.Relay, got {type(relay).__name__}")
    return {"kind": relay.kind, "amplitude": relay.amplitude, "hysteresis": relay.hysteresis,
            "delay": relay.delay, "integral_amplitude": relay.integral_amplitude, "bias": relay.bias,
            "alpha": relay.alpha}


def _variants(relays):
    """``{name: [relay spec, ...]}`` from a dict of Relay / list of Relay, or a list of them."""
    if isinstance(relays, Relay):
        relays = [relays]
    if isinstance(relays, Mapping):
        items = list(relays.items())
    elif isinstance(relays, (list, tuple)):
        items = [(f"variant {k}", v) for k, v in enumerate(relays)]
    else:
        raise ValueError(f"relays must be a dict {{name: Relay or list of Relay}} or a list, got "
                         f"{type(relays).__name__}")
    if not items:
        raise ValueError("relays must hold at least one relay variant")
    out = {}
    for name, variant in items:
        experiments = [variant] if isinstance(variant, Relay) else variant
        if not isinstance(experiments, (list, tuple)) or not experiments:
            raise ValueError(f"relays[{name!r}] must be a Relay or a non-empty list of Relay")
        out[str(name)] = [_relay_spec(r, f"relays[{name!r}]") for r in experiments]
    return out


def _identification_case(plant, variant, noise, replicate, rng, plants, variants, known_gain, alpha, refine,
                         dt, relay_options):
    truth = plants[plant]
    G = _plant_model(**truth)
    results = []
    for spec in variants[variant]:
        seed = int(rng.integers(0, 2 ** 31 - 1))
        results.append(relay_experiment(G, Relay(**spec), dt=dt, noise=noise, seed=seed, **relay_options))
    f = fopdt_from_relays(results, K=truth["K"] if known_gain else None, alpha=alpha, refine=refine)
    if not f.success:
        raise RuntimeError(f"identification failed: {f.message}")
    out = {k: float(getattr(f, k)) for k in _FOPDT}
    for k in _FOPDT:
        out[f"{k}_error"] = (out[k] - truth[k]) / truth[k] if truth[k] != 0 else out[k] - truth[k]
    out["residual"] = float(f.residual)
    out["noise_estimate"] = float(np.mean([r.noise_level for r in results]))
    return out


class IdentificationMonteCarlo(StudyResult):
    """Relay identification of FOPDT plants over noise levels x seeds x relay variants x plants.

    Attributes
    ----------
    plants : list of dict
        The true ``K, T, alpha, L`` of each plant (the ``plant`` column is its index).
    variants : list of str
        The relay variants' names (the ``variant`` column).
    noise_levels : ndarray
    identified : tuple of str
        The parameters the study identified (K is given when ``known_gain``, alpha when fixed).
    sweep : SweepResult
        Columns ``plant, variant, noise, replicate``, the identified ``K, T, alpha, L``, their
        relative errors ``K_error, ...`` (``(identified - true) / true``; the absolute error
        where the true value is 0, e.g. ``L``), the model's ``residual`` at its frequency points,
        ``noise_estimate`` (the relay analysis' estimate of the noise), ``ok`` and ``error`` (a
        relay that did not oscillate or an identification that failed, with the reason).
    """

    def __init__(self, sweep, plants, variants, noise_levels, identified):
        super().__init__(sweep)
        self.plants = plants
        self.variants = variants
        self.noise_levels = noise_levels
        self.identified = identified

    def plot(self, parameters=None):
        """Box plots of the identification errors (percent; L's absolute where the true L is 0)
        per noise level, one panel per parameter (default those identified), one box per relay
        variant and noise level. Returns the figure."""
        plt = _plt()
        parameters = self.identified if parameters is None else tuple(parameters)
        rec = self.sweep.to_numpy()
        fig, axes = plt.subplots(1, len(parameters), figsize=(3.2 * len(parameters), 3.6), squeeze=False)
        noise = np.array(rec["noise"], dtype=float)
        variant = np.array(rec["variant"], dtype=object)
        ok = np.array(rec["ok"], dtype=bool)
        nv = len(self.variants)
        width = 0.8 / nv
        for ax, p in zip(axes[0], parameters):
            err = 100.0 * self._column(f"{p}_error")
            for j, name in enumerate(self.variants):
                data = [err[ok & (variant == name) & (noise == lvl)] for lvl in self.noise_levels]
                pos = np.arange(len(self.noise_levels)) + (j - (nv - 1) / 2) * width
                keep = [k for k, d in enumerate(data) if d.size]
                if keep:
                    box = ax.boxplot([data[k] for k in keep], positions=pos[keep], widths=0.9 * width,
                                     patch_artist=True, manage_ticks=False)
                    for patch in box["boxes"]:
                        patch.set_facecolor(f"C{j}")
                        patch.set_alpha(0.6)
                ax.plot([], [], "s", color=f"C{j}", alpha=0.6, label=name)
            ax.axhline(0.0, color="gray", lw=0.8)
            ax.set_xticks(np.arange(len(self.noise_levels)))
            ax.set_xticklabels([f"{v:g}" for v in self.noise_levels])
            ax.set_xlabel("noise (std)")
            ax.set_title(f"{p} error (%)")
        axes[0][0].legend(fontsize="small")
        fig.tight_layout()
        return fig


def identification_monte_carlo(plant, relays, noise_levels, seeds, seed=0, dt=0.01, known_gain=True, alpha=None,
                               refine=False, relay_options=None, **sweep_options):
    """Monte Carlo study of relay identification (dissertation sec. 3.3.3, tables 5.1-5.4 turned
    into error distributions).

    Every case runs the experiments of one relay variant on one plant with Gaussian measurement
    noise (:func:`fracpp.identify.relay_experiment`, the plant simulated exactly in C++) and
    combines them into ``K e^{-Ls}/(T s^alpha + 1)`` with
    :func:`fracpp.identify.fopdt_from_relays`.

    Parameters
    ----------
    plant : Fotf, dict or list of them
        The true FOPDT plant(s) ``K e^{-Ls}/(T s^alpha + 1)`` (a Fotf of that form or a dict of
        ``K, T, alpha, L``).
    relays : dict or list
        Relay variants: ``{name: Relay or [Relay, ...]}``; the experiments of one variant are
        combined into one model (two non-biased relays for T, alpha and L, or one with ``alpha``
        fixed; a biased relay for K when ``known_gain`` is False). A list gives the names
        ``"variant 0"``, ...
    noise_levels : array_like
        Standard deviations (>= 0) of the output noise.
    seeds : int
        Replications (noise realisations) per plant, variant and noise level.
    seed : int or sequence of int, optional
        Root seed: the noise seeds of case ``i`` come from ``SeedSequence(seed, spawn_key=(i,))``
        (:func:`fracpp.sweep.case_rng`), whatever the workers and the chunking.
    dt : float, optional
        Sample period of the experiments.
    known_gain : bool, optional
        True (default): K is the plant's (from a step test), T, alpha and L are identified; False:
        K from the variant's biased relay (Shen's ratio, eq. 3.69) or from ``refine``.
    alpha : float, optional
        Fix the order (1: the integer-order FOPDT).
    refine : bool, optional
        Refine the four parameters on the recorded limit cycles (see ``fopdt_from_relays``).
    relay_options : dict, optional
        Further keyword arguments of ``relay_experiment`` (``t_max``, ``min_periods``, ...).
    **sweep_options
        ``client``, ``address``, ``chunk``, ``progress``, ``checkpoint``, ``processes`` of
        :func:`fracpp.sweep.map`.

    Returns
    -------
    IdentificationMonteCarlo

    Raises
    ------
    ValueError
        For a plant that is no FOPDT, an empty or invalid relay variant, negative noise levels,
        ``seeds`` not a positive integer.

    Examples
    --------
    >>> from fracpp.identify import Relay
    >>> mc = identification_monte_carlo(
    ...     fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)"),
    ...     {"ideal + hyst": [Relay("ideal", hysteresis=0.05), Relay("hysteresis", hysteresis=0.1)]},
    ...     noise_levels=[0.0, 0.01], seeds=20, dt=0.002, progress=False)
    >>> fig = mc.plot()
    """
    plants = [_fopdt(p, f"plant[{k}]") for k, p in enumerate(plant)] if isinstance(plant, (list, tuple)) \
        else [_fopdt(plant)]
    if not plants:
        raise ValueError("plant must be a plant or a non-empty list of plants")
    variants = _variants(relays)
    levels = np.atleast_1d(np.asarray(noise_levels, dtype=float))
    if levels.ndim != 1 or levels.size == 0 or not np.all(np.isfinite(levels)) or np.any(levels < 0):
        raise ValueError(f"noise_levels must be a non-empty list of finite values >= 0, got {noise_levels!r}")
    if not isinstance(seeds, (int, np.integer)) or isinstance(seeds, bool) or seeds < 1:
        raise ValueError(f"seeds must be a positive integer (replications per case), got {seeds!r}")
    if not (isinstance(dt, (int, float)) and math.isfinite(dt) and dt > 0):
        raise ValueError(f"dt must be > 0, got {dt!r}")
    if alpha is not None and not 0 < alpha < 2:
        raise ValueError(f"alpha must be in (0, 2) or None, got {alpha!r}")
    options = {} if relay_options is None else dict(relay_options)
    for k in ("dt", "noise", "seed"):
        if k in options:
            raise ValueError(f"relay_options must not set {k!r}: the study sets it")
    fn = functools.partial(_identification_case, plants=plants, variants=variants, known_gain=bool(known_gain),
                           alpha=None if alpha is None else float(alpha), refine=bool(refine), dt=float(dt),
                           relay_options=options)
    cases = {"plant": list(range(len(plants))), "variant": list(variants), "noise": levels.tolist(),
             "replicate": list(range(int(seeds)))}
    res = sweep_map(fn, cases, seed=seed, **sweep_options)
    given = ("K",) * bool(known_gain) + ("alpha",) * (alpha is not None)
    identified = tuple(k for k in _FOPDT if k not in given)
    return IdentificationMonteCarlo(res, plants, list(variants), levels, identified)


# robustness

def _perturbations(perturbations, distribution):
    """``{name: (distribution, r)}`` in the order K, T, alpha, L."""
    if distribution not in _DISTRIBUTIONS:
        raise ValueError(f"distribution must be one of {_DISTRIBUTIONS}, got {distribution!r}")
    if not isinstance(perturbations, Mapping) or not perturbations:
        raise ValueError("perturbations must be a non-empty dict {parameter: relative range}")
    unknown = [k for k in perturbations if k not in _FOPDT]
    if unknown:
        raise ValueError(f"perturbations: parameters must be among K, T, alpha, L, got {unknown}")
    out = {}
    for name in _FOPDT:
        if name not in perturbations:
            continue
        spec = perturbations[name]
        kind, r = (spec if isinstance(spec, (tuple, list)) else (distribution, spec))
        if kind not in _DISTRIBUTIONS:
            raise ValueError(f"perturbations[{name!r}]: distribution must be one of {_DISTRIBUTIONS}, got {kind!r}")
        r = float(r)
        if not (math.isfinite(r) and r >= 0):
            raise ValueError(f"perturbations[{name!r}]: the relative range must be finite and >= 0, got {r}")
        out[name] = (kind, r)
    return out


def _robustness_case(plant, rng, nominal, perturbations, controller, t, tol):
    p = dict(nominal)
    for name, (kind, r) in perturbations.items():
        factor = 1.0 + r * (rng.uniform(-1.0, 1.0) if kind == "uniform" else rng.standard_normal())
        p[name] = nominal[name] * factor
    out = dict(p)
    out.update(_loop_metrics(_plant_model(**p), controller, t, tol))
    return out


class RobustnessStudy(StudyResult):
    """Closed-loop figures of one controller over perturbed plants.

    Attributes
    ----------
    nominal_plant : dict
        The nominal ``K, T, alpha, L``.
    nominal : dict
        The nominal loop's ``stable, overshoot, settling_time, iae, phase_margin, ms, message``.
    controller : FoPid
    time : ndarray
        The times of every case's set-point step.
    sweep : SweepResult
        Columns ``plant`` (the case number), the perturbed ``K, T, alpha, L``, ``stable``,
        ``overshoot`` (%), ``settling_time``, ``iae``, ``phase_margin`` (deg), ``ms``, ``message``
        (the step response's or the stability verdict's), ``ok``, ``error`` (a drawn plant that is
        not valid, e.g. alpha outside (0, 2)). The step figures are NaN for an unstable loop.
    """

    def __init__(self, sweep, nominal_plant, nominal, controller, time):
        super().__init__(sweep)
        self.nominal_plant = nominal_plant
        self.nominal = nominal
        self.controller = controller
        self.time = time

    @property
    def stable_fraction(self):
        """Fraction of the valid cases whose closed loop is stable."""
        rec = self.sweep.to_numpy()
        ok = np.array(rec["ok"], dtype=bool)
        stable = np.array([bool(v) for v in rec["stable"][ok]], dtype=bool)
        return float(stable.mean()) if stable.size else math.nan

    def plot(self, metrics=("overshoot", "iae", "settling_time", "phase_margin")):
        """Histograms of closed-loop figures over the stable perturbed plants, the nominal loop's
        value marked by a vertical line. Returns the figure."""
        plt = _plt()
        fig, axes = plt.subplots(1, len(metrics), figsize=(3.2 * len(metrics), 3.4), squeeze=False)
        labels = {"overshoot": "overshoot (%)", "iae": "IAE", "settling_time": "settling time (s)",
                  "phase_margin": "phase margin (deg)", "ms": "Ms"}
        for ax, m in zip(axes[0], metrics):
            v = self._column(m)
            v = v[np.isfinite(v)]
            if v.size:
                ax.hist(v, bins=max(5, min(40, int(np.sqrt(v.size)) + 1)), color="C0", alpha=0.7)
            nominal = self.nominal.get(m, math.nan)
            if np.isfinite(nominal):
                ax.axvline(nominal, color="C3", lw=1.5, label="nominal")
            ax.set_xlabel(labels.get(m, m))
        axes[0][0].set_ylabel("plants")
        axes[0][0].legend(fontsize="small")
        fig.suptitle(f"{len(self)} perturbed plants, {100 * self.stable_fraction:.1f} % stable")
        fig.tight_layout()
        return fig


def robustness(controller, plant, perturbations, n, seed=0, distribution="uniform", timepts=None, tol=1e-3,
               **sweep_options):
    """Closed-loop stability, IAE, overshoot and settling of ``controller`` on ``n`` perturbed
    plants ``K e^{-Ls}/(T s^alpha + 1)``.

    Each case draws its plant from its own generator (:func:`fracpp.sweep.case_rng`): every
    parameter in ``perturbations`` is multiplied by ``1 + r U(-1, 1)`` (uniform) or ``1 + r N(0, 1)``
    (normal), the parameters drawn in the order K, T, alpha, L. The loop is analysed exactly as
    :func:`fracpp.control.gain_robustness` does (Nyquist count, margins, the set-point step by
    de Hoog's inversion with the delay expansion).

    Parameters
    ----------
    controller : FoPid
        The controller (e.g. from :func:`fracpp.control.tune_fopi`).
    plant : Fotf or dict
        The nominal FOPDT plant.
    perturbations : dict
        ``{parameter: r}`` (relative half-range for uniform, relative standard deviation for
        normal) or ``{parameter: ("uniform" | "normal", r)}``; parameters among K, T, alpha, L.
    n : int
        Number of perturbed plants.
    seed : int or sequence of int, optional
        Root seed of the draws.
    distribution : {"uniform", "normal"}
        For the entries given as a number.
    timepts : array_like or float, optional
        Times of the set-point steps, the same for every plant; default those
        :func:`~fracpp.control.gain_robustness` picks for the nominal loop.
    tol : float, optional
        Accepted error estimate of the step responses (relative to max |y|); above it the step
        figures are NaN.
    **sweep_options
        ``client``, ``address``, ``chunk``, ``progress``, ``checkpoint``, ``processes`` of
        :func:`fracpp.sweep.map`. ``processes`` defaults to True here: the loop analysis holds the
        GIL (unlike the inverse-Laplace and relay computations), so a local cluster of threads
        would not scale.

    Returns
    -------
    RobustnessStudy

    Raises
    ------
    ValueError
        For a controller that is no FoPid, a plant that is no FOPDT, unknown parameters or
        negative ranges, ``n`` not a positive integer.

    Examples
    --------
    >>> from fracpp.control import fopi
    >>> r = robustness(fopi(0.307467, 0.21825, 0.947867), fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)"),
    ...                {"K": 0.2, "T": 0.2, "alpha": 0.1, "L": 0.5}, n=200, progress=False)
    >>> fig = r.plot()
    """
    if not isinstance(controller, FoPid):
        raise ValueError(f"controller must be a fracpp.control.FoPid, got {type(controller).__name__}")
    nominal_plant = _fopdt(plant)
    spec = _perturbations(perturbations, distribution)
    if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    G0 = _plant_model(**nominal_plant)
    if timepts is None:
        t = gain_robustness(G0, controller, gains=[1.0], tol=tol).time
    else:
        t = _times(timepts)
    nominal = _loop_metrics(G0, controller, t, tol)
    fn = functools.partial(_robustness_case, nominal=nominal_plant, perturbations=spec, controller=controller,
                           t=t, tol=float(tol))
    sweep_options.setdefault("processes", True)
    res = sweep_map(fn, {"plant": list(range(int(n)))}, seed=seed, **sweep_options)
    return RobustnessStudy(res, nominal_plant, nominal, controller, t)


# tuning_grid

def _tuning_case(omega_c, phase_margin, plant, controller, flat_phase, t, tol):
    G = _plant_model(**plant)
    tune = tune_fopi if controller == "fopi" else tune_fopid
    r = tune(G, omega_c=omega_c, phase_margin=phase_margin, flat_phase=flat_phase)
    C = r.controller
    out = {"success": r.success, "tuning_message": r.message, "Kp": C.Kp, "Ki": C.Ki, "lam": C.lam}
    if controller == "fopid":
        out.update(Kd=C.Kd, mu=C.mu)
    for s in r.specs:
        out[f"achieved_{s.name}"] = float(s.achieved)
    out["ms"] = r.ms
    out.update({k: v for k, v in _loop_metrics(G, C, t, tol).items() if k not in ("phase_margin", "ms")})
    return out


class TuningGrid(StudyResult):
    """FO-PI / FO-PID tunings over a grid of crossover frequency x phase margin.

    Attributes
    ----------
    omega_c, phase_margin : ndarray
        The grid's axes (omega_c varies slowest in the table).
    plant : dict
        The plant's ``K, T, alpha, L``.
    time : ndarray
        The times of every loop's set-point step.
    sweep : SweepResult
        Columns ``omega_c, phase_margin``, the tuning's ``success`` and ``tuning_message``, the
        gains ``Kp, Ki, lam`` (and ``Kd, mu``), the achieved specifications
        ``achieved_omega_c``, ``achieved_phase_margin`` (deg), ``achieved_flat_phase`` (rad), the
        ``ms`` of the tuned loop, and its closed-loop ``stable``, ``overshoot`` (%),
        ``settling_time``, ``iae`` and ``message``.
    """

    def __init__(self, sweep, omega_c, phase_margin, plant, time):
        super().__init__(sweep)
        self.omega_c = omega_c
        self.phase_margin = phase_margin
        self.plant = plant
        self.time = time

    def grid(self, name):
        """Column ``name`` as an array of shape ``(len(omega_c), len(phase_margin))`` (NaN where
        the case failed)."""
        return self._column(name).reshape(self.omega_c.size, self.phase_margin.size)

    def plot(self, column="iae", ax=None):
        """Heat map of ``column`` over (phase margin, omega_c); grid points whose tuning missed its
        specifications are crossed. Returns the figure."""
        return _heat_map(self, column, self.phase_margin, self.omega_c, "phase margin (deg)", "omega_c (rad/s)",
                         f"{column} of the tuned loop", "specifications missed", ax,
                         logy=_log_axis(self.omega_c))


def _log_axis(x):
    """Whether the grid points x span more than a decade of positive values (a log axis)."""
    return x.size > 1 and bool(np.all(x > 0)) and x.max() / x.min() > 10


def _edges(x, log=False):
    """Cell edges around the grid points x (for pcolormesh; geometric midpoints on a log axis)."""
    if log:
        return np.exp(_edges(np.log(x)))
    if x.size == 1:
        return np.array([x[0] - 0.5, x[0] + 0.5]) if x[0] == 0 else x[0] * np.array([0.9, 1.1])
    mid = 0.5 * (x[1:] + x[:-1])
    return np.concatenate([[x[0] - (mid[0] - x[0])], mid, [x[-1] + (x[-1] - mid[-1])]])


def _heat_map(study, column, x, y, xlabel, ylabel, title, missed_label, ax, logx=False, logy=False):
    """Heat map of ``study.grid(column)`` (shape ``(y.size, x.size)``) over (x, y), the grid points
    whose ``success`` is not True crossed, on log axes where asked. Returns the figure."""
    plt = _plt()
    if ax is None:
        _, ax = plt.subplots()
    z = np.ma.masked_invalid(study.grid(column))
    mesh = ax.pcolormesh(_edges(x, logx), _edges(y, logy), z, shading="flat")
    ax.figure.colorbar(mesh, ax=ax, label=column)
    missed = ~np.array([bool(v) if v is not None and not (isinstance(v, float) and math.isnan(v)) else False
                        for v in study.sweep.to_numpy()["success"]]).reshape(z.shape)
    X, Y = np.meshgrid(x, y)
    ax.plot(X[missed], Y[missed], "kx", label=missed_label)
    if logx:
        ax.set_xscale("log")
    if logy:
        ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    if missed.any():
        ax.legend(fontsize="small")
    return ax.figure


def tuning_grid(plant, omega_c, phase_margin, controller="fopi", flat_phase=True, timepts=None, tol=1e-3,
                **sweep_options):
    """FO-PI or FO-PID tuning (Monje et al. 2008, dissertation sec. 4.5) over a grid of gain
    crossover frequency x phase margin, with the achieved specifications and the closed-loop
    figures of every tuned loop.

    Parameters
    ----------
    plant : Fotf or dict
        The FOPDT plant ``K e^{-Ls}/(T s^alpha + 1)``.
    omega_c : array_like
        Gain crossover frequencies (rad/s, > 0).
    phase_margin : array_like
        Phase margins (degrees, in (0, 180)).
    controller : {"fopi", "fopid"}
        :func:`~fracpp.control.tune_fopi` or :func:`~fracpp.control.tune_fopid`.
    flat_phase : bool
        Ask for the flat phase at omega_c (iso-damping).
    timepts : array_like or float, optional
        Times of the set-point steps, the same for every loop; default 1000 points up to three
        periods of the lowest crossover after the delay.
    tol : float, optional
        Accepted error estimate of the step responses; above it the step figures are NaN.
    **sweep_options
        ``client``, ``address``, ``chunk``, ``progress``, ``checkpoint``, ``processes`` of
        :func:`fracpp.sweep.map`; ``processes`` defaults to True, as in :func:`robustness`.

    Returns
    -------
    TuningGrid

    Raises
    ------
    ValueError
        For a plant that is no FOPDT, non-positive crossovers, phase margins outside (0, 180), an
        unknown controller, ``tol`` <= 0.

    Examples
    --------
    >>> g = tuning_grid(fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)"), np.geomspace(0.05, 0.5, 6),
    ...                 [40, 50, 60, 70], progress=False)
    >>> fig = g.plot("overshoot")
    """
    p = _fopdt(plant)
    if controller not in ("fopi", "fopid"):
        raise ValueError(f"controller must be 'fopi' or 'fopid', got {controller!r}")
    wc = np.atleast_1d(np.asarray(omega_c, dtype=float))
    pm = np.atleast_1d(np.asarray(phase_margin, dtype=float))
    if wc.ndim != 1 or wc.size == 0 or not np.all(np.isfinite(wc)) or np.any(wc <= 0):
        raise ValueError(f"omega_c must be a non-empty list of finite frequencies > 0, got {omega_c!r}")
    if pm.ndim != 1 or pm.size == 0 or not np.all((pm > 0) & (pm < 180)):
        raise ValueError(f"phase_margin must be a non-empty list of degrees in (0, 180), got {phase_margin!r}")
    if not (isinstance(tol, (int, float)) and tol > 0):
        raise ValueError(f"tol must be > 0, got {tol!r}")
    if timepts is None:
        t = np.linspace(0.0, 3.0 * (p["L"] + 2.0 * math.pi / float(wc.min())), 1000)
    else:
        t = _times(timepts)
    fn = functools.partial(_tuning_case, plant=p, controller=controller, flat_phase=bool(flat_phase), t=t,
                           tol=float(tol))
    sweep_options.setdefault("processes", True)
    res = sweep_map(fn, {"omega_c": wc, "phase_margin": pm}, **sweep_options)
    return TuningGrid(res, wc, pm, p, t)


# mpc_tuning_grid

_MPC_METHODS = ("kernel", "oustaloup")


def _mpc_run(wy, wdu, output_weights, horizons, method, reference, duration):
    """One closed-loop run of section 5.6's FO MPC with ``W_y = wy diag(output_weights)`` and move
    weight ``wdu`` on the simulated platform (:func:`fracpp.lab.run_study_loop`)."""
    cooling, heating = peltier_models(delay=TS)
    model = switched_mpc_model(cooling, heating, TS, method=method)
    controller = Mpc(model, *horizons, wy=wy * np.asarray(output_weights), wdu=wdu, u_min=-U_LIMIT, u_max=U_LIMIT)
    return run_study_loop(SimulatedPlatform(), controller, "FO MPC", reference=reference, duration=duration)


def _mpc_case(wy, wdu, output_weights, horizons, method, reference, duration):
    run = _mpc_run(wy, wdu, output_weights, horizons, method, reference, duration)
    solves = ", ".join(f"{n} {k}" for k, n in sorted(run.status_counts.items()))
    out = {}
    for name in ("iae", "overshoot", "settling_time"):
        for i in range(2):
            out[f"{name}_y{i + 1}"] = float(getattr(run.metrics[i], name)) if run.metrics else math.nan
    out["iae"] = out["iae_y1"] + out["iae_y2"]
    for i in range(2):
        out[f"peak_u{i + 1}"] = float(run.metrics[i].peak_input) if run.metrics else math.nan
    out["solve_time_median"] = run.solve_stats()[0]
    out["success"] = bool(run.success and set(run.status_counts) <= {"converged"})
    out["message"] = f"{run.message}; solves: {solves or 'none'}"
    return out


class MpcTuningGrid(StudyResult):
    """Closed-loop runs of section 5.6's FO MPC over a grid of output weight x move weight.

    Attributes
    ----------
    wy, wdu : ndarray
        The grid's axes (wy varies slowest in the table): ``W_y = wy diag(output_weights)``,
        ``W_du = wdu I``.
    output_weights : ndarray (2,)
    horizons : tuple of int
        ``(Np, Nu)``.
    method : str
        The prediction model's realization (:func:`fracpp.control.switched_mpc_model`).
    reference : ndarray (2,)
        The references (degC).
    duration : float
        Seconds of control per run.
    sweep : SweepResult
        Columns ``wy, wdu``, per output ``iae_y1, iae_y2`` (degC s), ``overshoot_y1, overshoot_y2``
        (% of the step), ``settling_time_y1, settling_time_y2`` (2 % band, s; NaN if not settled),
        ``iae`` (their sum), ``peak_u1, peak_u2`` (max |u|, counts), ``solve_time_median`` (s, the
        controller's reported solve time: wall clock, so not reproducible), ``success`` (the run
        completed and every solve converged), ``message`` (the run's, with the solves' status
        counts), ``ok``, ``error``.
    """

    def __init__(self, sweep, wy, wdu, output_weights, horizons, method, reference, duration):
        super().__init__(sweep)
        self.wy = wy
        self.wdu = wdu
        self.output_weights = output_weights
        self.horizons = horizons
        self.method = method
        self.reference = reference
        self.duration = duration

    def grid(self, name):
        """Column ``name`` as an array of shape ``(len(wy), len(wdu))`` (NaN where the case
        failed)."""
        return self._column(name).reshape(self.wy.size, self.wdu.size)

    def run(self, wy, wdu):
        """The closed-loop run of one grid point again, in this process, with its arrays
        (:class:`fracpp.lab.StudyRun`: time, reference, outputs, inputs, solve times)."""
        return _mpc_run(float(wy), float(wdu), self.output_weights, self.horizons, self.method, self.reference,
                        self.duration)

    def plot(self, column="iae", ax=None):
        """Heat map of ``column`` over (move weight, output weight), log axes where an axis spans
        more than a decade; grid points whose run failed or had a solve not converged are
        crossed. Returns the figure."""
        return _heat_map(self, column, self.wdu, self.wy, "move weight wdu", "output weight wy",
                         f"{column} under FO MPC (Np, Nu = {self.horizons})", "solve not converged", ax,
                         logx=_log_axis(self.wdu), logy=_log_axis(self.wy))


def mpc_tuning_grid(wy, wdu, output_weights=(1.0, 0.5), horizons=(40, 10), method="kernel", reference=REFERENCE_C,
                    duration=150.0, **sweep_options):
    """Section 5.6's FO MPC on the Peltier platform over a grid of output weight x move weight,
    one closed-loop simulation per grid point.

    The controller is :class:`fracpp.control.Mpc` on the switched model of eqs. 5.13 (cooling) and
    5.14 (heating) with the loop's sample of delay (the "FO MPC" of
    :func:`fracpp.lab.study_controllers`), ``|u| <= 255``, ``W_y = wy diag(output_weights)``
    and ``W_du = wdu I``; each run is :func:`fracpp.lab.run_study_loop` on a
    :class:`fracpp.lab.SimulatedPlatform` (the emulator's switched plant with its hot side) from
    rest at 24 degC to ``reference``, the figures those of :func:`fracpp.lab.step_metrics`.

    Parameters
    ----------
    wy : array_like
        Output-weight scales (> 0).
    wdu : array_like
        Move weights (>= 0).
    output_weights : array_like (2,)
        Relative weights of y1, y2 (> 0; default the dissertation's ``diag(1, 0.5)``).
    horizons : (int, int)
        Prediction and control horizons ``(Np, Nu)``, ``1 <= Nu <= Np`` (default sec. 5.6's).
    method : {"kernel", "oustaloup"}
        The prediction model's realization (:func:`fracpp.control.switched_mpc_model`).
    reference : array_like (2,)
        References of y1, y2 (degC, finite, not the ambient 24 degC).
    duration : float
        Seconds of control per run (at least 10 samples).
    **sweep_options
        ``client``, ``address``, ``chunk``, ``progress``, ``checkpoint``, ``processes`` of
        :func:`fracpp.sweep.map`; ``processes`` defaults to True, as in :func:`robustness` (the
        loop steps the controller from Python).

    Returns
    -------
    MpcTuningGrid

    Raises
    ------
    ValueError
        For empty or non-finite axes, ``wy`` <= 0, ``wdu`` < 0, output weights that are not two
        positive numbers, horizons outside ``1 <= Nu <= Np``, an unknown method, a reference that
        is not two temperatures away from the ambient, a duration under 10 samples.

    Examples
    --------
    >>> g = mpc_tuning_grid(np.geomspace(0.1, 10, 5), np.geomspace(1e-4, 1e-1, 4), duration=60,
    ...                     progress=False)
    >>> fig = g.plot("iae")
    """
    axes = {}
    for name, values, low in (("wy", wy, 0.0), ("wdu", wdu, None)):
        a = np.atleast_1d(np.asarray(values, dtype=float))
        if a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)) or np.any(a < 0 if low is None else a <= 0):
            raise ValueError(f"{name} must be a non-empty list of finite weights "
                             f"{'>= 0' if low is None else '> 0'}, got {values!r}")
        axes[name] = a
    ow = np.asarray(output_weights, dtype=float)
    if ow.shape != (2,) or not np.all(np.isfinite(ow)) or np.any(ow <= 0):
        raise ValueError(f"output_weights must be two finite weights > 0, got {output_weights!r}")
    h = tuple(horizons) if isinstance(horizons, (tuple, list)) else ()
    if (len(h) != 2 or not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in h)
            or not 1 <= h[1] <= h[0]):
        raise ValueError(f"horizons must be two integers (Np, Nu) with 1 <= Nu <= Np, got {horizons!r}")
    if method not in _MPC_METHODS:
        raise ValueError(f"method must be one of {_MPC_METHODS}, got {method!r}")
    ref = np.asarray(reference, dtype=float)
    if ref.shape != (2,) or not np.all(np.isfinite(ref)) or np.any(ref == AMBIENT_C):
        raise ValueError(f"reference must be two finite temperatures (degC) other than the ambient "
                         f"{AMBIENT_C:g}, got {reference!r}")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration >= 10 * TS):
        raise ValueError(f"duration must be at least 10 samples ({10 * TS:g} s), got {duration!r}")
    horizons = (int(h[0]), int(h[1]))
    fn = functools.partial(_mpc_case, output_weights=ow, horizons=horizons, method=method, reference=ref,
                           duration=float(duration))
    sweep_options.setdefault("processes", True)
    res = sweep_map(fn, axes, **sweep_options)
    return MpcTuningGrid(res, axes["wy"], axes["wdu"], ow, horizons, method, ref, float(duration))
