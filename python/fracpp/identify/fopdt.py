"""FOPDT models ``K e^{-L s} / (T s^alpha + 1)`` from relay experiments (dissertation section
3.3.3): K from a biased relay (Shen's ratio, eq. 3.69), T and alpha from two or more frequency
points (eqs. 3.71-3.72, bracketed root finding), L from eq. 3.68, and an optional refinement that
fits all four parameters to the recorded limit cycles (NLopt BOBYQA)."""
import math

import numpy as np

from .. import _core
from ..lti import Fotf
from .relay import RelayResult

__all__ = ["FopdtResult", "fopdt_from_relays", "fopdt_from_points"]


class FopdtResult:
    """Identified ``K e^{-L s} / (T s^alpha + 1)``.

    Attributes
    ----------
    success : bool
    message : str
    K, T, alpha, L : float
    model : Fotf or None
        The model with its delay (None when the identification failed).
    omegas, points : ndarray
        The frequency points used (rad/s, complex G).
    delays : ndarray
        L from each point (eq. 3.68): their spread is a consistency check.
    residual : float
        rms relative misfit of the model at the points.
    refined : bool
    evaluations : int
        Cost evaluations of the refinement.
    initial : FopdtResult or None
        The unrefined estimate (when refined).
    shen_gain : float or None
        K from the biased experiments (eq. 3.69), if any.
    """

    def __init__(self, est, initial=None, shen_gain=None, message=None):
        self.success = bool(est.success)
        self.message = est.message if message is None else message
        self.K, self.T, self.alpha, self.L = est.K, est.T, est.alpha, est.L
        self.omegas = np.asarray(est.omegas, dtype=float)
        self.points = np.asarray(est.points, dtype=complex)
        self.delays = np.asarray(est.delays, dtype=float)
        self.residual = est.residual
        self.refined = bool(est.refined)
        self.evaluations = est.evaluations
        self.initial = initial
        self.shen_gain = shen_gain
        self.model = (Fotf([self.K], [0.0], [self.T, 1.0], [self.alpha, 0.0], delay=self.L)
                      if self.success else None)

    def frequency_response(self, omega):
        """The model's complex response at ``omega`` (rad/s)."""
        w = np.asarray(omega, dtype=float)
        return np.asarray(_core.fopdt_response(self.K, self.T, self.alpha, self.L, w.reshape(-1))).reshape(w.shape)

    def __repr__(self):
        if not self.success:
            return f"FopdtResult(success=False, message={self.message!r})"
        return (f"FopdtResult(K={self.K:.6g}, T={self.T:.6g}, alpha={self.alpha:.6g}, L={self.L:.6g}, "
                f"refined={self.refined})")


#: Largest change of a biased cycle's mean output across the analysed window, relative to the
#: mean, for which Shen's ratio is taken as converged (beyond it fopdt_from_relays warns).
SHEN_DRIFT_LIMIT = 0.02


def _relative_drift(r):
    """|mean_drift| / |mean(y)| of a biased relay result (inf when the mean is 0; NaN when the
    window has one period: then nothing is known)."""
    mean_y = abs(float(np.real(r.y_harmonics[0]))) if r.y_harmonics.size else 0.0
    return abs(r.mean_drift) / mean_y if mean_y > 0 else math.inf


def _failure(message):
    est = _core.FopdtEstimate()
    est.success = False
    est.message = message
    est.K = est.T = est.L = math.nan
    est.alpha = math.nan
    return FopdtResult(est)


def fopdt_from_points(K, omega, G, alpha=None):
    """T, alpha and L from frequency points ``G(j omega)`` and a known K (eqs. 3.67-3.72).

    Two points solve eqs. 3.71-3.72 exactly (bracketed root in alpha, Brent); more points minimise
    the spread of the per-point T. ``alpha`` fixes the order (``alpha=1``: the integer-order FOPDT
    of eqs. 3.42-3.44, one point suffices).
    """
    w = [float(x) for x in np.atleast_1d(omega)]
    g = [complex(x) for x in np.atleast_1d(G)]
    est = _core.fopdt_from_points(float(K), w, g, 0.0 if alpha is None else float(alpha))
    return FopdtResult(est)


def fopdt_from_relays(*results, K=None, alpha=None, refine=False, n_harmonics=1, use_dc=False,
                      max_evaluations=4000, refine_K=True):
    """Combine relay experiments into an FOPDT model ``K e^{-L s} / (T s^alpha + 1)``.

    Parameters
    ----------
    *results : RelayResult
        Successful experiments (or one list of them). Biased-relay experiments give K (Shen's
        ratio, eq. 3.69); the others the frequency points.
    K : float, optional
        Static gain, if known; overrides Shen's ratio.
    alpha : float, optional
        Fix the order (1: integer-order FOPDT).
    refine : bool
        Fit K, T, alpha, L to the recorded limit cycles: the model's periodic steady-state
        response to each recorded input, through its harmonics, against the recorded output's
        (NLopt BOBYQA, bounded). K is then free, so a poor static-gain estimate is corrected.
    n_harmonics : int
        Harmonics of each cycle used by the refinement (1: the fundamentals, the most accurately
        measured).
    refine_K : bool
        With ``refine``: also fit K (default). False keeps the given ``K`` (from a step test,
        say), when the limit cycles condition it poorly.
    use_dc : bool
        Also fit the biased cycles' mean values (y0 = K u0). Off by default: the mean of a limit
        cycle around a fractional-order plant settles only as a power of time.

    Returns
    -------
    FopdtResult
        ``success=False`` with the reason when the data cannot give a physical model.
    """
    if len(results) == 1 and isinstance(results[0], (list, tuple)):
        results = tuple(results[0])
    if not results:
        raise ValueError("results must hold at least one RelayResult")
    for r in results:
        if not isinstance(r, RelayResult):
            raise ValueError("results must be RelayResult objects from relay_experiment")
    failed = [r for r in results if not r.success]
    if failed:
        return _failure(f"{len(failed)} experiment(s) did not succeed: {failed[0].message}")
    biased = [r for r in results if r.relay.kind == "biased"]
    others = [r for r in results if r.relay.kind != "biased"]
    shen = float(np.mean([r.dc_gain for r in biased])) if biased else None
    warning = ""
    if K is None and shen is not None:
        K = shen
        drift = max(_relative_drift(r) for r in biased)
        if math.isnan(drift):
            warning = ("; K from Shen's ratio (eq. 3.69) over single-period windows: its "
                       "convergence is unchecked")
        elif drift > SHEN_DRIFT_LIMIT:
            warning = (f"; K from Shen's ratio (eq. 3.69) is unreliable: the biased cycles' mean "
                       f"output still moved by {100 * drift:.2g} % of itself across the analysed "
                       "window (the mean around an FO plant settles like a power of time); pass "
                       "K from a step, or refine=True")
    fixed = 0.0 if alpha is None else float(alpha)
    need = 1 if fixed else 2
    if len(others) < need:
        return _failure(f"need {need} non-biased experiment(s) for the frequency points, got {len(others)}")
    if K is None and refine and not refine_K:
        raise ValueError("refine_K=False needs K (given, or from a biased relay)")
    if K is None:
        if not refine:
            return _failure("K unknown: add a biased-relay experiment, pass K, or use refine=True")
        K = 1.5 * max(abs(r.G) for r in others) * (1 if others[0].sign > 0 else -1)
    w = [r.omega for r in others]
    g = [r.G for r in others]
    est = _core.fopdt_from_points(float(K), w, g, fixed)
    first = FopdtResult(est, shen_gain=shen, message=est.message + warning)
    if not refine:
        return first
    start = est
    if not est.success:
        # a rough start is enough for the bounded refinement
        start = _core.FopdtEstimate()
        start.K = float(K)
        start.T = 1.0 / min(w)
        start.alpha = fixed if fixed else 1.0
        start.L = 0.0
    cycles = [r._cycle for r in results]
    flags = [r.relay.kind == "biased" for r in results]
    ref = _core.refine_fopdt(start, cycles, flags, fixed, int(max_evaluations), int(n_harmonics),
                             bool(use_dc), fixed_K=not refine_K)
    return FopdtResult(ref, initial=first, shen_gain=shen)
