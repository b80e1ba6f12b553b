"""The ready studies of fracpp.sweep on a LocalCluster of 2 thread workers started and closed here,
against independent references: Mittag-Leffler series (mpmath) and scipy for the inverse-response
map, the true plants for the identification, a numpy Nyquist count and a simulation written here
for the robustness study, numpy Bode data for the tuning grid."""
import math

import distributed
import matplotlib.figure
import mpmath
import numpy as np
import pytest
import scipy.optimize
import scipy.signal
import scipy.special

import fracpp
import fracpp.sweep as sweep
import fracpp.sweep.studies as studies
from fracpp.control import fopi, tune_fopi
from fracpp.identify import Relay
from fracpp.lab import SimulatedPlatform
from mlref import mittag_leffler_series


@pytest.fixture(scope="module")
def client():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=":0") as cluster, distributed.Client(cluster) as c:
        yield c


def commensurate_step(num, den, q, t):
    """Step response of N(lam) / D(lam), lam = s^q (coefficients highest power first, simple roots,
    deg N < deg D): sum_k r_k t^q E_{q,q+1}(p_k t^q) over the roots p_k of D with residues
    r_k = N(p_k) / D'(p_k); the Mittag-Leffler function summed as its power series in mpmath
    (40 digits: the terms reach 1e13 for |z| = 5.5 at q = 0.5)."""
    roots = np.roots(den)
    dden = np.polyder(den)
    y = np.zeros(t.size)
    for p in roots:
        r = np.polyval(num, p) / np.polyval(dden, p)
        rp, pp = mpmath.mpc(r.real, r.imag), mpmath.mpc(p.real, p.imag)
        for i, ti in enumerate(t[1:], start=1):
            e = mittag_leffler_series(pp * mpmath.mpf(ti) ** q, q, q + 1)
            y[i] += float(mpmath.re(rp * mpmath.mpf(ti) ** q * e))
    return y


def test_inverse_response_map_matches_mittag_leffler_and_scipy_step_responses(client):
    t = np.linspace(0.0, 30.0, 121)
    res = sweep.inverse_response_map([0.5, 1.0], [0.5, 1.0], t=t, client=client, chunk=1, progress=False)
    df = res.table
    assert list(df.columns) == ["alpha", "beta", "stable", "undershoot", "overshoot", "rise_time", "settling_time",
                                "peak_time_undershoot", "ok", "error"]
    np.testing.assert_array_equal(df[["alpha", "beta"]].to_numpy(), [[0.5, 0.5], [0.5, 1.0], [1.0, 0.5], [1.0, 1.0]])
    # beta = 2 alpha is not strictly proper: a failed row with the reason, the others complete
    assert df["ok"].tolist() == [True, False, True, True]
    assert df["error"].iloc[1].startswith("ValueError: ") and "beta < 2 alpha" in df["error"].iloc[1]
    # G = (1 - s^beta) / (s^(2 alpha) + s^alpha + 1), commensurate in lam = s^0.5 or s
    refs = {(0.5, 0.5): commensurate_step([-1.0, 1.0], [1.0, 1.0, 1.0], 0.5, t),
            (1.0, 0.5): commensurate_step([-1.0, 1.0], [1.0, 0.0, 1.0, 0.0, 1.0], 0.5, t),
            (1.0, 1.0): scipy.signal.step(([-1.0, 1.0], [1.0, 1.0, 1.0]), T=t)[1]}
    for (alpha, beta), y in refs.items():
        row = df[(df["alpha"] == alpha) & (df["beta"] == beta)].iloc[0]
        assert row["stable"]
        assert row["undershoot"] == pytest.approx(max(0.0, -y.min()), abs=1e-6)
        assert row["overshoot"] == pytest.approx(max(0.0, y.max() - 1.0), abs=1e-6)
        assert row["peak_time_undershoot"] == t[np.argmin(y)]
    assert res.grid("undershoot").shape == (2, 2) and np.isnan(res.grid("undershoot")[0, 1])
    # the parallel map is the serial fracpp.inverse_response_map, bit for bit
    serial = fracpp.inverse_response_map([0.5, 1.0], [0.5, 1.0], t=t)
    for key in ("undershoot", "overshoot", "rise_time", "settling_time"):
        np.testing.assert_array_equal(res.grid(key), serial[key])
    assert isinstance(res.plot(), matplotlib.figure.Figure)


INTEGER_PLANT = {"K": 12.8, "T": 16.7, "alpha": 1.0, "L": 1.0}
DELAY_FREE = {"K": 1.0, "T": 1.0, "alpha": 0.5, "L": 0.0}  # phase above -90 deg: no limit cycle


def test_identification_monte_carlo_against_the_true_plant(client):
    relays = {"hyst": Relay("hysteresis", hysteresis=0.1)}
    root = 51
    mc = sweep.identification_monte_carlo([fracpp.tf("12.8*exp(-s)/(16.7*s + 1)"), DELAY_FREE], relays,
                                          noise_levels=[0.0, 0.02], seeds=2, seed=root, alpha=1.0,
                                          relay_options={"t_max": 300.0}, client=client, chunk=1,
                                          progress=False)
    df = mc.table
    assert list(df.columns) == ["plant", "variant", "noise", "replicate", "K", "T", "alpha", "L", "K_error",
                                "T_error", "alpha_error", "L_error", "residual", "noise_estimate", "ok", "error"]
    assert len(df) == 8 and mc.plants[0] == INTEGER_PLANT
    good, bad = df[df["plant"] == 0], df[df["plant"] == 1]
    # the delay-free plant's relay never oscillates: failed rows with the reason, the others complete
    assert good["ok"].all() and not bad["ok"].any()
    assert all(e.startswith("RuntimeError: identification failed") for e in bad["error"])
    assert bad["T"].isna().all()
    # integer-order FOPDT from one point with the true K (eqs. 3.43-3.44): within 3 % of the plant
    assert (good["K"] == 12.8).all() and (good["alpha"] == 1.0).all()
    np.testing.assert_allclose(good["T"], 16.7, rtol=0.03)
    np.testing.assert_allclose(good["L"], 1.0, rtol=0.03)
    np.testing.assert_allclose(good["T_error"], (good["T"] - 16.7) / 16.7, rtol=1e-12)
    np.testing.assert_allclose(good["L_error"], good["L"] - 1.0, rtol=1e-12)
    quiet, noisy = good[good["noise"] == 0.0], good[good["noise"] == 0.02]
    assert quiet["T"].nunique() == 1 and noisy["T"].nunique() == 2
    np.testing.assert_allclose(noisy["noise_estimate"], 0.02, rtol=0.15)
    # case 2 (plant 0, noise 0.02, replicate 0) serially, its noise seed drawn from the root seed here
    rng = np.random.default_rng(np.random.SeedSequence(root).spawn(8)[2])
    r = fracpp.identify.relay_experiment(fracpp.tf("12.8*exp(-s)/(16.7*s + 1)"), Relay("hysteresis", hysteresis=0.1),
                                         dt=0.01, noise=0.02, seed=int(rng.integers(0, 2 ** 31 - 1)), t_max=300.0)
    f = fracpp.identify.fopdt_from_relays(r, K=12.8, alpha=1.0)
    assert df.loc[2, "T"] == f.T and df.loc[2, "L"] == f.L
    assert mc.identified == ("T", "L")
    assert isinstance(mc.plot(), matplotlib.figure.Figure)


NOMINAL = {"K": 1.0, "T": 10.0, "alpha": 1.0, "L": 2.0}


def loop_response(p, C, w):
    return (C.Kp + C.Ki / (1j * w)) * p["K"] * np.exp(-1j * w * p["L"]) / (1j * w * p["T"] + 1)


def nyquist_phase_margin(p, C):
    """Phase margin (deg) of the PI loop with K e^{-Ls}/(Ts + 1): |L(j w)| strictly decreases, so
    the crossover is unique, and with the phase unwrapped from w -> 0 (-90 deg, the integrator)
    the Nyquist count of the closed-loop poles in Re s > 0 is zero iff the margin is positive."""
    wc = scipy.optimize.brentq(lambda w: abs(loop_response(p, C, w)) - 1.0, 1e-6, 1e3, xtol=1e-14)
    w = np.geomspace(1e-6, wc, 200001)
    phase = np.unwrap(np.angle(loop_response(p, C, w)))
    return 180.0 + math.degrees(phase[-1])


def simulate_pi_loop(p, C, t_end, h):
    """Set-point step of the PI loop with K e^{-Ls}/(Ts + 1) by Heun's method on a grid with L a
    multiple of h (the delayed input from the stored history)."""
    n = int(round(t_end / h))
    d = int(round(p["L"] / h))
    x, z = 0.0, 0.0
    y, u = np.zeros(n + 1), np.zeros(n + 1)
    u[0] = C.Kp
    for k in range(n):
        ud0 = u[k - d] if k >= d else 0.0
        ud1 = u[k + 1 - d] if k + 1 >= d else 0.0
        f0x, f0z = (p["K"] * ud0 - x) / p["T"], 1.0 - x
        xp, zp = x + h * f0x, z + h * f0z
        f1x, f1z = (p["K"] * ud1 - xp) / p["T"], 1.0 - xp
        x, z = x + 0.5 * h * (f0x + f1x), z + 0.5 * h * (f0z + f1z)
        y[k + 1] = x
        u[k + 1] = C.Kp * (1.0 - x) + C.Ki * z
    return np.arange(n + 1) * h, y


def test_robustness_verdicts_against_nyquist_and_metrics_against_a_simulation(client):
    C = tune_fopi(fracpp.tf("exp(-2*s)/(10*s + 1)"), omega_c=0.4, phase_margin=20.0, lam=1.0,
                  flat_phase=False).controller
    study = sweep.robustness(C, NOMINAL, {"K": 0.6, "L": 0.8}, n=10, seed=4, client=client, chunk=3,
                             progress=False)
    df = study.table
    assert list(df.columns) == ["plant", "K", "T", "alpha", "L", "stable", "overshoot", "settling_time", "iae",
                                "phase_margin", "ms", "message", "ok", "error"]
    assert df["ok"].all() and len(df) == 10
    # the draws: 1 + 0.6 U(-1, 1) on K, then 1 + 0.8 U(-1, 1) on L, from each case's own generator
    for i in range(10):
        rng = np.random.default_rng(np.random.SeedSequence(4, spawn_key=(i,)))
        assert df.loc[i, "K"] == 1.0 * (1.0 + 0.6 * rng.uniform(-1.0, 1.0))
        assert df.loc[i, "L"] == 2.0 * (1.0 + 0.8 * rng.uniform(-1.0, 1.0))
    assert (df["T"] == 10.0).all() and (df["alpha"] == 1.0).all()
    pm = np.array([nyquist_phase_margin(dict(row), C) for _, row in df[["K", "T", "alpha", "L"]].iterrows()])
    assert np.all(np.abs(pm) > 5.0)  # no marginal case: the verdicts are clear-cut
    np.testing.assert_array_equal(df["stable"].to_numpy(dtype=bool), pm > 0)
    assert 0 < (pm > 0).sum() < 10
    np.testing.assert_allclose(df["phase_margin"], pm, atol=1e-3)
    assert df.loc[pm < 0, ["overshoot", "iae"]].isna().all().all()
    # the nominal loop and one stable perturbed loop against the simulation written here
    i = int(np.flatnonzero(pm > 0)[0])
    for p, row in ((NOMINAL, study.nominal), (dict(df.loc[i, ["K", "T", "alpha", "L"]]), df.loc[i])):
        h = p["L"] / round(p["L"] / 2e-3)
        ts, y = simulate_pi_loop(p, C, study.time[-1], h)
        e = np.abs(1.0 - np.interp(study.time, ts, y))
        iae = float(np.sum(0.5 * (e[1:] + e[:-1]) * np.diff(study.time)))
        assert row["iae"] == pytest.approx(iae, rel=2e-3)
        assert row["overshoot"] == pytest.approx(100.0 * max(0.0, y.max() - 1.0), abs=0.05)
    assert study.nominal["stable"] and 0.0 < study.stable_fraction < 1.0
    assert isinstance(study.plot(), matplotlib.figure.Figure)


FO_PLANT = {"K": 12.8, "T": 16.7, "alpha": 0.5, "L": 1.0}


def test_tuning_grid_phase_margins_against_numpy_bode_data(client):
    grid = sweep.tuning_grid(FO_PLANT, [0.2, 0.3], [50.0, 60.0], client=client, chunk=1, progress=False)
    df = grid.table
    assert df[["omega_c", "phase_margin"]].to_numpy().tolist() == [[0.2, 50.0], [0.2, 60.0], [0.3, 50.0],
                                                                   [0.3, 60.0]]
    assert df["ok"].all() and df["success"].all()

    def L(row, w):
        s = 1j * w
        return (row["Kp"] + row["Ki"] * s ** -row["lam"]) * 12.8 * np.exp(-s) / (16.7 * s ** 0.5 + 1)

    for _, row in df.iterrows():
        wc = scipy.optimize.brentq(lambda w: abs(L(row, w)) - 1.0, 0.3 * row["omega_c"], 3 * row["omega_c"],
                                   xtol=1e-14)
        pm = 180.0 + math.degrees(np.angle(L(row, wc)))
        assert wc == pytest.approx(row["omega_c"], rel=1e-6)
        assert pm == pytest.approx(row["phase_margin"], abs=1e-4)
        assert row["achieved_phase_margin"] == pytest.approx(pm, abs=1e-4)
        assert row["achieved_omega_c"] == pytest.approx(wc, rel=1e-6)
        # flat phase: d arg L / d ln w = 0 at the crossover (central difference)
        dphase = np.angle(L(row, wc * 1.0001) / L(row, wc / 1.0001)) / (2 * math.log(1.0001))
        assert abs(dphase) < 1e-4
        assert row["stable"] and row["iae"] > 0
    # a larger phase margin at the same crossover: less overshoot
    assert (df["overshoot"].iloc[[1, 3]].to_numpy() < df["overshoot"].iloc[[0, 2]].to_numpy()).all()
    assert grid.grid("iae").shape == (2, 2)
    assert isinstance(grid.plot("overshoot"), matplotlib.figure.Figure)


@pytest.mark.parametrize("call, match", [
    (lambda: sweep.inverse_response_map([], [0.5]), "alphas"),
    (lambda: sweep.inverse_response_map([0.5], [0.5], K=0.0), "K and a2"),
    (lambda: sweep.identification_monte_carlo("1/(s+1)", [Relay()], [0.0], 1), "plant"),
    (lambda: sweep.identification_monte_carlo(INTEGER_PLANT, [], [0.0], 1), "relays"),
    (lambda: sweep.identification_monte_carlo(INTEGER_PLANT, [Relay()], [-0.1], 1), "noise_levels"),
    (lambda: sweep.identification_monte_carlo(INTEGER_PLANT, [Relay()], [0.0], 0), "seeds"),
    (lambda: sweep.identification_monte_carlo(INTEGER_PLANT, [Relay()], [0.0], 1, relay_options={"dt": 1}),
     "relay_options"),
    (lambda: sweep.robustness(3.0, NOMINAL, {"K": 0.1}, 5), "controller"),
    (lambda: sweep.robustness(fopi(1, 1, 1), NOMINAL, {"gain": 0.1}, 5), "perturbations"),
    (lambda: sweep.robustness(fopi(1, 1, 1), NOMINAL, {"K": -0.1}, 5), "perturbations"),
    (lambda: sweep.robustness(fopi(1, 1, 1), NOMINAL, {"K": ("beta", 0.1)}, 5), "distribution"),
    (lambda: sweep.robustness(fopi(1, 1, 1), NOMINAL, {"K": 0.1}, 0), "n must"),
    (lambda: sweep.robustness(fopi(1, 1, 1), dict(NOMINAL, alpha=2.5), {"K": 0.1}, 5), "alpha in"),
    (lambda: sweep.tuning_grid(FO_PLANT, [0.0], [50.0]), "omega_c"),
    (lambda: sweep.tuning_grid(FO_PLANT, [0.2], [180.0]), "phase_margin"),
    (lambda: sweep.tuning_grid(FO_PLANT, [0.2], [50.0], controller="pid"), "controller"),
    (lambda: sweep.tuning_grid(FO_PLANT, [0.2], [50.0], tol=0.0), "tol"),
    (lambda: studies.mpc_tuning_grid([0.0], [1e-3]), "wy"),
    (lambda: studies.mpc_tuning_grid([1.0], [-1e-3]), "wdu"),
    (lambda: studies.mpc_tuning_grid([1.0], [1e-3], output_weights=(1.0,)), "output_weights"),
    (lambda: studies.mpc_tuning_grid([1.0], [1e-3], horizons=(5, 6)), "horizons"),
    (lambda: studies.mpc_tuning_grid([1.0], [1e-3], method="tustin"), "method"),
    (lambda: studies.mpc_tuning_grid([1.0], [1e-3], reference=(24.0, 29.0)), "reference"),
    (lambda: studies.mpc_tuning_grid([1.0], [1e-3], duration=1.0), "duration"),
])
def test_bad_input_raises_value_error_naming_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_fracpp_sweep_exports_every_study():
    assert all(getattr(sweep, name) is getattr(studies, name) for name in studies.__all__)
    assert {"tuning_grid", "mpc_tuning_grid"} <= set(dir(sweep))
    with pytest.raises(AttributeError):
        sweep.no_such_study  # noqa: B018


def mittag_leffler_neg(alpha, beta, x):
    """E_{alpha,beta}(-x) for 0 <= x <= 6 by its power series in float64 (terms below 1e3 for
    alpha >= 0.8, so the sum is exact to about 1e-13)."""
    k = np.arange(300)
    x = np.asarray(x, dtype=float)[..., None]
    with np.errstate(divide="ignore", invalid="ignore"):
        terms = np.where(k == 0, 1.0 / scipy.special.gamma(beta),
                         np.exp(k * np.log(x) - scipy.special.gammaln(alpha * k + beta)))
    return np.sum(np.where(k % 2 == 0, terms, -terms), axis=-1)


def switched_plant_outputs(true_model, period, inputs, ambient):
    """Outputs at the ticks of the emulator's switched plant under inputs set at each tick (tick 0
    at rest), by superposition over the changes of the drives max(u, 0), min(u, 0),
    max(u, 0)^2 / 255. Each change is a ramp over the plant's step h (the stepper interpolates its
    input linearly between its samples): the response (S(t) - S(t - h)) / h, with
    S(t) = K t (1 - E_{alpha,2}(-t^alpha / T)) the integral of the element's step response
    K (1 - E_alpha(-t^alpha / T)) (the Mittag-Leffler closed forms)."""
    n, h = inputs.shape[0], true_model["dt"]
    drives = {"cooling": np.maximum(inputs, 0.0), "heating": np.minimum(inputs, 0.0),
              "hot_side": np.maximum(inputs, 0.0) ** 2 / 255.0}
    tau = period * np.arange(n)
    lag = tau[:, None] - tau[None, :]
    y = np.full((n, 2), float(ambient))
    for key, v in drives.items():
        dv = np.diff(np.vstack([np.zeros(2), v]), axis=0)
        for i in range(2):
            for j in range(2):
                e = true_model[key][i][j]

                def ramp_integral(t):
                    t = np.maximum(t, 0.0)
                    x = t ** e["alpha"] / e["time_constant"]
                    return np.where(t > 0, e["gain"] * t * (1.0 - mittag_leffler_neg(e["alpha"], 2.0, x)), 0.0)

                y[:, i] += ((ramp_integral(lag) - ramp_integral(lag - h)) / h) @ dv[:, j]
    return y


def test_mpc_tuning_grid_serial_identity_iae_plant_and_the_move_weight_limit(client):
    wy, wdu = [0.5, 2.0], [1e-3, 1e9]
    grid = studies.mpc_tuning_grid(wy, wdu, horizons=(10, 3), duration=20.0, client=client, chunk=1,
                                   progress=False)
    df = grid.table
    assert list(df.columns) == ["wy", "wdu", "iae_y1", "iae_y2", "overshoot_y1", "overshoot_y2", "settling_time_y1",
                                "settling_time_y2", "iae", "peak_u1", "peak_u2", "solve_time_median", "success",
                                "message", "ok", "error"]
    np.testing.assert_array_equal(df[["wy", "wdu"]].to_numpy(), [[0.5, 1e-3], [0.5, 1e9], [2.0, 1e-3], [2.0, 1e9]])
    assert df["ok"].all() and df["success"].all()
    assert all("solves: 100 converged" in m for m in df["message"])
    assert grid.grid("iae").shape == (2, 2)
    ref = np.array([26.0, 29.0])
    true_model = SimulatedPlatform().true_model
    for _, row in df.iterrows():
        run = grid.run(row["wy"], row["wdu"])
        on = run.time >= 0
        t, y, u = run.time[on], run.outputs[on], run.inputs[on]
        # the cluster's row is the serial run of the same case, bit for bit (the solve time is wall clock)
        m = [fracpp.lab.step_metrics(t, y[:, i], ref[i], 24.0, np.vstack([u[1:], u[-1:]])[:, i]) for i in range(2)]
        for i in range(2):
            assert row[f"iae_y{i + 1}"] == m[i].iae and row[f"peak_u{i + 1}"] == m[i].peak_input
            assert row[f"overshoot_y{i + 1}"] == m[i].overshoot
            assert row[f"settling_time_y{i + 1}"] == m[i].settling_time or (
                math.isnan(row[f"settling_time_y{i + 1}"]) and math.isnan(m[i].settling_time))
            # IAE: the trapezoid of |r - y| on the run's samples
            err = np.abs(ref[i] - y[:, i])
            assert row[f"iae_y{i + 1}"] == pytest.approx(np.sum(0.5 * (err[1:] + err[:-1]) * np.diff(t)), rel=1e-12)
        assert row["iae"] == row["iae_y1"] + row["iae_y2"]
        if row["wdu"] == 1e9:
            # a prohibitive move weight: no count ever applied, the outputs at rest, IAE = |r - 24| over
            # the 100 samples' 19.8 s
            assert np.all(run.inputs == 0) and np.all(run.outputs == 24.0)
            assert row["peak_u1"] == 0 and row["peak_u2"] == 0
            assert row["iae_y1"] == pytest.approx(2.0 * 19.8, rel=1e-12)
            assert row["iae_y2"] == pytest.approx(5.0 * 19.8, rel=1e-12)
        else:
            # the outputs: the switched plant's closed form under the run's inputs
            np.testing.assert_allclose(run.outputs, switched_plant_outputs(true_model, 0.2, run.inputs, 24.0),
                                       atol=1e-5)
            assert row["peak_u2"] > 100 and row["iae_y2"] < 0.5 * 5.0 * 19.8
    # with no input weight only wdu / wy matters (the QP's cost scaled by 4, exactly in floating
    # point, has the same minimizer): wy 2, wdu 4e-3 is the run of wy 0.5, wdu 1e-3
    scaled = grid.run(2.0, 4e-3)
    same = grid.run(0.5, 1e-3)
    np.testing.assert_allclose(scaled.outputs, same.outputs, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(scaled.inputs, same.inputs)
    assert isinstance(grid.plot("iae_y2"), matplotlib.figure.Figure)
