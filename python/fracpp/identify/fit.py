"""Time-domain identification (dissertation section 3.3.1): order scanning and joint fits of
FO model structures to step or arbitrary-input data, ISE/IAE/ITAE criteria, NLopt or the
Lévy-flight PSO of section 6.1, and AIC (eq. 3.33) to compare structures.

Structures (the gain is always the first parameter):

- ``"fopdt"``: ``K exp(-L s) / (T s**alpha + 1)``, parameters ``K, T, alpha, L``;
- ``"inverse_response"``: ``K (-b s**beta + 1) / (a2 s**(2 alpha) + a1 s**alpha + 1)``
  (sections 2.3.4, 3.2.2), parameters ``K, b, beta, a2, a1, alpha``;
- ``"two_order"``: ``b0 exp(-L s) / (a2 s**alpha2 + a1 s**alpha1 + 1)``, parameters
  ``b0, a2, alpha2, a1, alpha1, L``.

Data are deviations from the initial steady state on a uniform grid; the input is held between
samples and is zero before ``t[0]`` (``u=None``: a unit step at ``t[0]``).
"""
import numpy as np

from .. import _core
from .._validate import vector
from ..lti import Fotf

__all__ = ["FitResult", "fit_model", "fit_fopdt", "fit_inverse_response", "fit_two_order",
           "compare_structures", "aic", "criterion_value", "model_step_response", "model_response",
           "structure_model", "parameter_names", "levy_pso", "PsoResult", "STRUCTURES"]

STRUCTURES = ("fopdt", "inverse_response", "two_order")




def _structure(structure):
    if structure not in STRUCTURES:
        raise ValueError(f"structure must be one of {STRUCTURES}, got {structure!r}")
    return structure


def parameter_names(structure):
    """Parameter names of a structure in the order of its parameter vector."""
    return list(_core.parameter_names(_structure(structure)))


def _param_vector(structure, params):
    names = parameter_names(structure)
    if isinstance(params, dict):
        missing = [n for n in names if n not in params]
        extra = [k for k in params if k not in names]
        if missing or extra:
            raise ValueError(f"params must have the keys {names} (missing {missing}, unknown {extra})")
        return np.array([float(params[n]) for n in names])
    return vector(params, "params", size=len(names), scalar=False)


def _partial(structure, value, name):
    """A dict of some parameters (or a full vector) -> vector with NaN for 'default'."""
    names = parameter_names(structure)
    if value is None:
        return np.empty(0)
    if isinstance(value, dict):
        unknown = [k for k in value if k not in names]
        if unknown:
            raise ValueError(f"{name} has unknown parameter(s) {unknown}; expected names in {names}")
        return np.array([float(value.get(n, np.nan)) for n in names])
    return vector(value, name, size=len(names), scalar=False)


def structure_model(structure, params):
    """The model as a :class:`fracpp.Fotf` (with its delay) from a parameter dict or vector.

    Raises ValueError when the parameters are not physically meaningful."""
    p = _param_vector(_structure(structure), params)
    why = _core.physical_violation(structure, p)
    if why:
        raise ValueError(why)
    if structure == "fopdt":
        K, T, alpha, L = p
        return Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=L)
    if structure == "inverse_response":
        K, b, beta, a2, a1, alpha = p
        return Fotf([-K * b, K], [beta, 0.0], [a2, a1, 1.0], [2 * alpha, alpha, 0.0])
    b0, a2, alpha2, a1, alpha1, L = p
    return Fotf([b0], [0.0], [a2, a1, 1.0], [alpha2, alpha1, 0.0], delay=L)


def model_step_response(structure, params, t):
    """Step response of a structure at times ``t`` from its closed form (Mittag-Leffler for
    fopdt and inverse_response, numerical inverse Laplace for two_order), point by point."""
    p = _param_vector(_structure(structure), params)
    return np.asarray(_core.model_step_response(structure, p, vector(t, "t", scalar=False)))


def _grid(t):
    t = vector(t, "t", scalar=False)
    if t.size < 2:
        raise ValueError("t must have at least 2 samples")
    with np.errstate(over="ignore", invalid="ignore"):   # times near 1e308: an inf step is refused below
        dt = (t[-1] - t[0]) / (t.size - 1)
        spread = np.max(np.abs(np.diff(t) - dt))
    if not np.isfinite(dt) or dt <= 0 or not spread <= 1e-6 * dt:
        raise ValueError("t must be increasing and uniformly spaced")
    return t, dt


def model_response(structure, params, t, u=None):
    """Response of a structure on the uniform grid ``t`` to the held input ``u`` (None: unit
    step at ``t[0]``), through the tabulated step response and an FFT convolution."""
    p = _param_vector(_structure(structure), params)
    t, dt = _grid(t)
    uu = np.empty(0) if u is None else vector(u, "u", size=t.size, scalar=False)
    return np.asarray(_core.model_response(structure, p, dt, t.size, uu))


def criterion_value(criterion, residual, dt):
    """ISE ``sum r^2 dt``, IAE ``sum |r| dt`` or ITAE ``sum t |r| dt`` (t from the first sample)."""
    return float(_core.criterion_value(str(criterion), vector(residual, "residual", scalar=False), float(dt)))


def aic(sse, n, k):
    """Akaike information criterion, eq. 3.33: ``AIC = 2k - 2 ln L`` with the Gaussian likelihood
    at its maximum over the noise variance, ``2k + n ln(2 pi SSE / n) + n``. Lower is better."""
    return float(_core.aic(float(sse), int(n), int(k)))


class FitResult:
    """Result of :func:`fit_model`.

    Attributes
    ----------
    success : bool
    message : str
        Why the fit failed (e.g. "rejected: T must be > 0, got -1"), or notes such as a
        parameter pinned at its bound.
    structure : str
    params : dict
        Parameter name -> value.
    param_vector : ndarray
    model : Fotf or None
        The identified model (with its delay); None when the fit failed.
    cost : float
        Criterion value at the parameters.
    criterion, method, optimizer : str
    sse, aic : float
        Sum of squared residuals and eq. 3.33.
    nfev : int
        Model evaluations.
    time : float
        Wall-clock seconds of the fit.
    fitted : ndarray
        Model output on the data grid.
    scan_orders, scan_costs : ndarray
        Order scanning only: the grid (one row per point) and the best criterion value there.
    """

    def __init__(self, d, criterion, method, optimizer):
        self.success = bool(d["success"])
        self.message = str(d["message"])
        self.structure = str(d["structure"])
        self.param_vector = np.asarray(d["params"], dtype=float)
        self.params = dict(zip(d["names"], (float(v) for v in self.param_vector)))
        self.cost = float(d["cost"])
        self.sse = float(d["sse"])
        self.aic = float(d["aic"]) if self.success else float("inf")
        self.nfev = int(d["nfev"])
        self.time = float(d["time"])
        self.fitted = np.asarray(d["fitted"], dtype=float)
        self.scan_orders = np.asarray(d["scan_orders"], dtype=float)
        self.scan_costs = np.asarray(d["scan_costs"], dtype=float)
        self.criterion, self.method, self.optimizer = criterion, method, optimizer
        self.model = structure_model(self.structure, self.param_vector) if self.success else None

    def __repr__(self):
        ps = ", ".join(f"{k}={v:.6g}" for k, v in self.params.items())
        return (f"FitResult(success={self.success}, structure={self.structure!r}, {ps}, "
                f"{self.criterion}={self.cost:.4g}, aic={self.aic:.6g}, nfev={self.nfev}, "
                f"time={self.time:.3g} s, message={self.message!r})")

    def plot(self, t, y, ax=None):
        """Data and fitted response (matplotlib)."""
        import matplotlib.pyplot as plt

        ax = ax or plt.gca()
        ax.plot(t, y, ".", ms=2, label="data")
        if self.success:
            ax.plot(t, self.fitted, label=f"{self.structure} fit")
        ax.set_xlabel("time")
        ax.legend()
        return ax


def fit_model(structure, t, y, u=None, method="scan", criterion="ise", optimizer="LN_BOBYQA",
              bounds=None, initial=None, order_grid=None, polish=True, max_evaluations=0,
              xtol_rel=1e-7, pso_options=None):
    """Fit a model structure to time-domain data.

    Parameters
    ----------
    structure : {"fopdt", "inverse_response", "two_order"}
    t, y : array_like
        Uniform time grid and measured output (deviation from the initial steady state).
    u : array_like, optional
        Input samples held between samples (deviation; zero before ``t[0]``). None: unit step.
    method : {"scan", "joint"}
        "scan": the orders on ``order_grid``, the other parameters optimised at each point (then
        polished jointly when ``polish``); "joint": all parameters together.
    criterion : {"ise", "iae", "itae"}
        With "ise" the gain is solved by linear least squares at every evaluation.
    optimizer : str
        An NLopt derivative-free algorithm name ("LN_BOBYQA", "LN_NELDERMEAD", "LN_SBPLX",
        "GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "G_MLSL_LDS", ...) or "pso" (Lévy-flight PSO).
    bounds : dict, optional
        ``{name: (lower, upper)}`` for some parameters; the others keep data-derived defaults.
    initial : dict or array_like, optional
        Start values (some or all parameters).
    order_grid : array_like, optional
        Scan grid, one row per point, one column per order: fopdt ``alpha``; inverse_response
        ``(beta, alpha)``; two_order ``(alpha2, alpha1)``. A 1-D array is a single-order grid.
    max_evaluations : int
        Per optimisation (0: 400 local, 4000 global).
    pso_options : dict, optional
        Options of :func:`levy_pso` (particles, iterations, levy_index, levy_scale, seed, ...).

    Returns
    -------
    FitResult
        ``success=False`` with the reason when no physically meaningful fit exists within the
        bounds (e.g. bounds forcing ``T < 0``).

    Examples
    --------
    >>> t = np.arange(2000) * 0.05
    >>> res = fracpp.identify.fit_fopdt(t, y)            # doctest: +SKIP
    >>> res.params["alpha"], res.model                   # doctest: +SKIP
    """
    structure = _structure(structure)
    t, _ = _grid(t)
    y = vector(y, "y", size=t.size, scalar=False)
    uu = np.empty(0) if u is None else vector(u, "u", size=t.size, scalar=False)
    names = parameter_names(structure)
    lo = hi = np.empty(0)
    if bounds is not None:
        if not isinstance(bounds, dict):
            raise ValueError("bounds must be a dict {name: (lower, upper)}")
        unknown = [k for k in bounds if k not in names]
        if unknown:
            raise ValueError(f"bounds has unknown parameter(s) {unknown}; expected names in {names}")
        lo = np.array([float(bounds[n][0]) if n in bounds else np.nan for n in names])
        hi = np.array([float(bounds[n][1]) if n in bounds else np.nan for n in names])
    x0 = _partial(structure, initial, "initial")
    if order_grid is None:
        grid = np.empty((0, 0))
    else:
        grid = np.asarray(order_grid, dtype=float)
        if grid.ndim == 1:
            grid = grid.reshape(-1, 1)
        if grid.ndim != 2:
            raise ValueError(f"order_grid must be 1-D or 2-D, got shape {grid.shape}")
    d = _core.fit_model(structure, t, y, uu, str(method), str(criterion), str(optimizer), lo, hi, x0,
                        np.asfortranarray(grid), bool(polish), int(max_evaluations), float(xtol_rel),
                        dict(pso_options or {}))
    return FitResult(d, str(criterion).lower(), str(method), str(optimizer))


def fit_fopdt(t, y, u=None, method="scan", criterion="ise", optimizer="LN_BOBYQA", alpha_grid=None,
              **kwargs):
    """Fit ``K exp(-L s) / (T s**alpha + 1)``; see :func:`fit_model`. ``alpha_grid`` is the scan
    grid of alpha (default 0.1, 0.15, ..., 1.9)."""
    return fit_model("fopdt", t, y, u, method=method, criterion=criterion, optimizer=optimizer,
                     order_grid=alpha_grid, **kwargs)


def fit_inverse_response(t, y, u=None, **kwargs):
    """Fit ``K (-b s**beta + 1) / (a2 s**(2 alpha) + a1 s**alpha + 1)``; see :func:`fit_model`."""
    return fit_model("inverse_response", t, y, u, **kwargs)


def fit_two_order(t, y, u=None, **kwargs):
    """Fit ``b0 exp(-L s) / (a2 s**alpha2 + a1 s**alpha1 + 1)``; see :func:`fit_model`."""
    return fit_model("two_order", t, y, u, **kwargs)


def compare_structures(t, y, u=None, structures=STRUCTURES, **kwargs):
    """Fit several structures and rank them by AIC (eq. 3.33), best first.

    Returns a list of FitResult (failed fits last)."""
    results = [fit_model(s, t, y, u, **kwargs) for s in structures]
    return sorted(results, key=lambda r: (not r.success, r.aic))


class PsoResult:
    """Result of :func:`levy_pso` (scipy.optimize-like: ``x``, ``fun``, ``nfev``, ``nit``)."""

    def __init__(self, d):
        self.x = np.asarray(d["x"], dtype=float)
        self.fun = float(d["cost"])
        self.nfev = int(d["evaluations"])
        self.nit = int(d["iterations"])
        self.success = bool(d["success"])
        self.message = str(d["message"])

    def __repr__(self):
        return (f"PsoResult(success={self.success}, fun={self.fun:.6g}, x={self.x}, nfev={self.nfev}, "
                f"message={self.message!r})")


def levy_pso(cost, lower, upper, initial=None, **options):
    """Minimise ``cost(x)`` over a box with the Lévy-flight particle swarm (section 6.1).

    ``options``: particles (30), iterations (200), inertia (0.72), cognitive (1.49), social
    (1.49), levy_index (1.5; 2 = Gaussian), levy_scale (0.01 of the box width), ftol_rel, stall,
    seed. The cost is a Python callable (one call per particle and iteration)."""
    lo = vector(lower, "lower", scalar=False)
    hi = vector(upper, "upper", size=lo.size, scalar=False)
    x0 = np.empty(0) if initial is None else vector(initial, "initial", size=lo.size, scalar=False)
    return PsoResult(_core.levy_pso(lambda x: float(cost(np.array(x))), lo, hi, x0, dict(options)))
