"""Time-domain identification: data come from routes independent of the fitting model's own
evaluation (fracpp.step_response = numerical inverse Laplace of the Fotf, mpmath series,
python-control in the integer-order limit)."""
import control
import mpmath
import numpy as np
import pytest

import fracpp
from fracpp import identify
from sigint import interrupted_after

PELTIER = dict(K=0.1584, T=15.79, alpha=0.8, L=0.86)


def peltier_data(seed=42, n=2000, dt=0.05, noise=0.01):
    t = np.arange(n) * dt
    G = fracpp.Fotf([PELTIER["K"]], [0.0], [PELTIER["T"], 1.0], [PELTIER["alpha"], 0.0], delay=PELTIER["L"])
    y = fracpp.step_response(G, t).outputs
    rng = np.random.default_rng(seed)
    return t, y + noise * PELTIER["K"] * rng.standard_normal(n)


@pytest.fixture(scope="module")
def peltier():
    return peltier_data()


def check_peltier(res, delay_tol=0.10):
    # Delay: ~3 % scatter over noise realisations at 1 % noise (see the C++ test of its mean).
    assert res.success, res.message
    p = res.params
    assert abs(p["alpha"] - 0.8) <= 0.02
    assert abs(p["K"] / PELTIER["K"] - 1) <= 0.02
    assert abs(p["T"] / PELTIER["T"] - 1) <= 0.02
    assert abs(p["L"] / PELTIER["L"] - 1) <= delay_tol


def test_step_response_matches_mpmath_series():
    mpmath.mp.dps = 30
    t = np.array([0.5, 0.9, 2.0, 7.5, 20.0, 60.0])
    s = identify.model_step_response("fopdt", PELTIER, t)
    for ti, si in zip(t, s):
        if ti <= PELTIER["L"]:
            assert si == 0.0
            continue
        z = -mpmath.mpf(ti - PELTIER["L"]) ** mpmath.mpf("0.8") / mpmath.mpf(PELTIER["T"])
        ml = mpmath.nsum(lambda k: z ** k / mpmath.gamma(mpmath.mpf("0.8") * k + 1), [0, mpmath.inf])
        assert si == pytest.approx(float(PELTIER["K"] * (1 - ml)), abs=1e-13)


def test_model_response_matches_step_response_of_fotf():
    t = np.arange(1500) * 0.05
    y = identify.model_response("fopdt", PELTIER, t)
    G = identify.structure_model("fopdt", PELTIER)
    assert isinstance(G, fracpp.Fotf) and G.delay == PELTIER["L"]
    np.testing.assert_allclose(y, fracpp.step_response(G, t).outputs, atol=1e-8)
    p = dict(K=1.0, b=1.5, beta=0.6, a2=2.0, a1=3.0, alpha=0.7)
    yi = identify.model_response("inverse_response", p, t)
    Gi = identify.structure_model("inverse_response", p)
    np.testing.assert_allclose(yi, fracpp.step_response(Gi, t).outputs, atol=1e-7)


@pytest.mark.parametrize("method", ["scan", "joint"])
def test_fit_fopdt_recovers_peltier_model(peltier, method):
    t, y = peltier
    res = identify.fit_fopdt(t, y, method=method)
    check_peltier(res)
    assert isinstance(res.model, fracpp.Fotf)
    assert res.model.delay == pytest.approx(res.params["L"])
    assert res.fitted.shape == t.shape
    if method == "scan":
        assert res.scan_orders.shape == (37, 1) and res.scan_costs.shape == (37,)
        assert res.scan_orders[np.argmin(res.scan_costs), 0] == pytest.approx(0.8, abs=0.051)
    assert "FitResult(success=True" in repr(res)


@pytest.mark.parametrize("optimizer", ["LN_SBPLX", "GN_CRS2_LM", "pso"])
def test_fit_fopdt_other_optimizers(peltier, optimizer):
    t, y = peltier
    res = identify.fit_fopdt(t, y, method="joint", optimizer=optimizer, max_evaluations=1500,
                             pso_options={"seed": 3})
    check_peltier(res)


def _peltier_step(K, T, alpha, L, t):
    G = fracpp.Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=L)
    return fracpp.step_response(G, t).outputs


def test_delay_scatter_is_at_the_cramer_rao_bound():
    # The issue asks for L within 2 % at 1 % noise. With 2000 samples of a step response the
    # Cramer-Rao bound of L itself is about 3.8 % (1 sigma) on this record (and above 2 % for
    # every record length from 20 to 200 s), so no unbiased estimator meets it realisation by
    # realisation. What can be asked, and is checked here: no bias beyond what 8 realisations
    # resolve (3 standard errors of the mean at the bound) and a scatter at the bound, with K, T
    # and alpha within target every time.
    # The bound is computed from fracpp.step_response (inverse Laplace), not the fit's model.
    n, dt, sigma = 2000, 0.05, 0.01 * PELTIER["K"]
    t = np.arange(n) * dt
    theta = np.array([PELTIER["K"], PELTIER["T"], PELTIER["alpha"], PELTIER["L"]])
    J = np.empty((n, 4))
    for i in range(4):
        h = 1e-4 * theta[i]
        e = np.zeros(4)
        e[i] = h
        J[:, i] = (_peltier_step(*(theta + e), t) - _peltier_step(*(theta - e), t)) / (2 * h)
    bound_L = sigma * np.sqrt(np.linalg.inv(J.T @ J)[3, 3])
    errors = []
    for seed in range(1, 9):
        t, y = peltier_data(seed=seed)
        res = identify.fit_fopdt(t, y, method="joint")
        check_peltier(res, delay_tol=np.inf)
        assert abs(res.params["L"] - PELTIER["L"]) <= 3.5 * bound_L, seed
        errors.append(res.params["L"] - PELTIER["L"])
    errors = np.asarray(errors)
    assert abs(errors.mean()) <= 3 * bound_L / np.sqrt(errors.size)
    assert np.sqrt(np.mean(errors ** 2)) <= 1.6 * bound_L


def test_fit_with_input_and_iae_criterion():
    # Integer-order limit against python-control: 2 / (3 s + 1) under a held input.
    t = np.arange(1200) * 0.05
    u = np.where((t // 6) % 2 == 0, 1.0, -0.5)
    # python-control interpolates the input linearly between samples: a zero-order hold is
    # approximated by simulating on a 10x finer grid with the input repeated.
    tf_ = np.arange(12000) * 0.005
    y = control.forced_response(control.tf([2.0], [3.0, 1.0]), tf_, np.repeat(u, 10)).outputs[::10]
    res = identify.fit_fopdt(t, y, u=u, method="joint", criterion="iae")
    assert res.success, res.message
    assert res.params["alpha"] == pytest.approx(1.0, abs=0.01)
    assert res.params["K"] == pytest.approx(2.0, rel=0.01)
    assert res.params["T"] == pytest.approx(3.0, rel=0.02)
    assert res.params["L"] == pytest.approx(0.0, abs=0.02)


def test_inverse_response_recovered_from_a_nearby_start():
    # Fractional orders (the integer-order case from the default start is a C++ test): from a
    # start 20-30 % off, the joint fit reaches the true valley. From the default start the
    # 6-parameter search can stall in another valley (a known weakness, see the report).
    p = dict(K=1.0, b=1.5, beta=0.6, a2=2.0, a1=3.0, alpha=0.7)
    t = np.arange(400) * 0.25
    y0 = fracpp.step_response(identify.structure_model("inverse_response", p), t).outputs
    y = y0 + 0.002 * np.random.default_rng(5).standard_normal(t.size)
    init = dict(K=1.2, b=1.2, beta=0.5, a2=2.6, a1=2.4, alpha=0.8)
    res = identify.fit_inverse_response(t, y, method="joint", initial=init, max_evaluations=1500)
    assert res.success, res.message
    assert res.params["K"] == pytest.approx(1.0, rel=0.02)
    assert res.params["b"] == pytest.approx(1.5, rel=0.05)
    assert res.params["alpha"] == pytest.approx(0.7, abs=0.03)
    assert res.params["beta"] == pytest.approx(0.6, abs=0.05)
    assert res.fitted.min() == pytest.approx(y0.min(), rel=0.05)  # the undershoot
    assert np.sqrt(res.sse / t.size) < 0.0022  # the noise level (0.002)
    assert np.max(np.abs(res.fitted - y0)) < 0.005


def test_aic_ranks_the_true_structure_first(peltier):
    t, y = peltier[0][::4], peltier[1][::4]  # 500 samples keep the two_order fit short
    ranked = identify.compare_structures(t, y, structures=("fopdt", "inverse_response"), method="joint")
    assert ranked[0].structure == "fopdt"
    p = dict(K=1.0, b=1.5, beta=0.6, a2=2.0, a1=3.0, alpha=0.7)
    ti = np.arange(400) * 0.25
    yi = fracpp.step_response(identify.structure_model("inverse_response", p), ti).outputs
    yi = yi + 0.002 * np.random.default_rng(6).standard_normal(ti.size)
    ranked = identify.compare_structures(ti, yi, structures=("fopdt", "inverse_response"), method="joint")
    assert ranked[0].structure == "inverse_response"
    assert ranked[1].aic - ranked[0].aic > 100


def test_aic_and_criteria_formulas():
    sse, n, k = 2.5, 100, 4
    assert identify.aic(sse, n, k) == pytest.approx(2 * k + n * np.log(2 * np.pi * sse / n) + n)
    r = np.array([1.0, -2.0, 0.5])
    assert identify.criterion_value("ise", r, 0.1) == pytest.approx(0.1 * 5.25)
    assert identify.criterion_value("iae", r, 0.1) == pytest.approx(0.1 * 3.5)
    assert identify.criterion_value("itae", r, 0.1) == pytest.approx(0.1 * (0.1 * 2 + 0.2 * 0.5))
    with pytest.raises(ValueError, match="sse"):
        identify.aic(0.0, 10, 2)


def test_levy_pso_minimises_a_shifted_sphere():
    res = identify.levy_pso(lambda x: float(np.sum((x - [1.0, -2.0]) ** 2)), [-5, -5], [5, 5], seed=4)
    assert res.success and res.fun < 1e-8
    np.testing.assert_allclose(res.x, [1.0, -2.0], atol=1e-4)
    with pytest.raises(ValueError, match="levy_index"):
        identify.levy_pso(lambda x: 0.0, [0.0], [1.0], levy_index=2.5)
    with pytest.raises(ValueError, match="unknown option"):
        identify.levy_pso(lambda x: 0.0, [0.0], [1.0], swarm=3)


def test_non_physical_fits_are_rejected_with_reason(peltier):
    t, y = peltier
    res = identify.fit_fopdt(t, y, method="joint", bounds={"T": (-10.0, -1.0)})
    assert not res.success and "T must be > 0" in res.message and res.model is None
    res = identify.fit_fopdt(t, y, method="joint", bounds={"alpha": (2.0, 3.0)})
    assert not res.success and "alpha must be in (0, 2)" in res.message
    with pytest.raises(ValueError, match="alpha"):
        identify.structure_model("fopdt", dict(K=1, T=1, alpha=2.5, L=0))


def test_bad_arguments(peltier):
    t, y = peltier
    with pytest.raises(ValueError, match="structure"):
        identify.fit_model("pid", t, y)
    with pytest.raises(ValueError, match="uniformly"):
        identify.fit_fopdt(np.r_[t[:-1], t[-1] + 1.0], y)
    with pytest.raises(ValueError, match="y must have"):
        identify.fit_fopdt(t, y[:-1])
    with pytest.raises(ValueError, match="optimizer"):
        identify.fit_fopdt(t, y, optimizer="LN_NOPE")
    with pytest.raises(ValueError, match="criterion"):
        identify.fit_fopdt(t, y, criterion="mse")
    with pytest.raises(ValueError, match="method"):
        identify.fit_fopdt(t, y, method="grid")
    with pytest.raises(ValueError, match="unknown parameter"):
        identify.fit_fopdt(t, y, bounds={"tau": (0, 1)})
    with pytest.raises(ValueError, match="finite"):
        identify.fit_fopdt(t, np.r_[y[:-1], np.nan])
    with pytest.raises(ValueError, match="keys"):
        identify.model_step_response("fopdt", dict(K=1, T=1), t)
    with pytest.raises(ValueError, match="order_grid"):
        identify.fit_fopdt(t, y, alpha_grid=np.ones((3, 2)))


# Found by test_properties_mimo.py::test_fit_model_refuses_or_returns_finite_parameters: times
# near 1e308 overflowed in the grid check and raised RuntimeWarning (an error under the suite's
# filterwarnings) instead of the ValueError for a non-uniform grid.
def test_fit_refuses_times_whose_steps_overflow():
    t = np.zeros(30)
    t[27], t[29] = 1.7976931345174884e308, 1e300
    with pytest.raises(ValueError, match="increasing and uniformly spaced"):
        identify.fit_fopdt(t, np.zeros(30))


# NLopt swallows exceptions thrown from its objective; the adapter stops the run and rethrows
# the interrupt. Each run below would take hours: 10^7 evaluations (or 10^6 PSO iterations) of
# a 20000-sample fit with no tolerance to stop at.
@pytest.mark.parametrize("optimizer,options", [("GN_CRS2_LM", {"max_evaluations": 10**7, "xtol_rel": 1e-15}),
                                               ("pso", {"pso_options": {"iterations": 10**6}})])
def test_ctrl_c_interrupts_a_long_fit(optimizer, options):
    rng = np.random.default_rng(5)
    t = np.arange(20000) * 0.01
    u = rng.standard_normal(t.size)
    y = rng.standard_normal(t.size)
    call = lambda: identify.fit_model("fopdt", t, y, u=u, method="joint", optimizer=optimizer,  # noqa: E731
                                      **options)
    assert interrupted_after(0.3, call) < 5.0
