"""fracpp.control's iterative learning control against independent references: scipy's Tustin
discretization and its impulse response for an integer-order plant, a product-integration
simulation of the fractional plant written here, Gruenwald-Letnikov binomials from scipy and
mpmath, and the lifted error recursion computed with numpy matrix powers."""
import math

import mpmath
import numpy as np
import pytest
from scipy import linalg, signal, special

import fracpp
from fracpp.control import (Ilc, batch_markov_parameters, ilc_convergence, ilc_iteration_matrix,
                            ilc_study_plant, ilc_study_reference, run_ilc, run_ilc_study)

DT = 0.1
N = 60
DELAY = 2


def tustin_markov(num, den, dt, n, delay):
    """Impulse response of the Tustin discretization (scipy), delayed by `delay` samples."""
    bd, ad, _ = signal.cont2discrete((num, den), dt, method="bilinear")
    pulse = np.zeros(n)
    pulse[0] = 1.0
    h = signal.lfilter(np.ravel(bd), ad, pulse)
    return np.concatenate([np.zeros(delay), h[: n - delay]])


def tustin_process(num, den, dt, delay):
    """A batch process simulated here: the Tustin filter from rest on the delayed input."""
    bd, ad, _ = signal.cont2discrete((num, den), dt, method="bilinear")

    def process(u):
        ud = np.concatenate([np.zeros(delay), u[: u.size - delay]])
        return signal.lfilter(np.ravel(bd), ad, ud)
    return process


def gl_weights(alpha, n):
    return np.array([(-1) ** j * special.binom(alpha, j) for j in range(n)])


def lifted(h, weights, shift):
    m = h.size - shift
    G = np.zeros((m, m))
    for i in range(m):
        for j in range(m):
            if i + shift - j >= 0:
                G[i, j] = h[i + shift - j]
    L = np.tril(linalg.toeplitz(weights[:m]))
    return np.eye(m) - L @ G


def fo_pulse_response(K, T, alpha, dt, n, delay):
    """Pulse response of K/(T s^alpha + 1) by the fractional trapezoidal rule (Diethelm, Ford & Freed
    2002, eq. 3.3) written out here: D^alpha x = (K u - x)/T from rest, the input 0 one sample before
    the pulse (grid index 0) and the pulse at index 1 + delay."""
    steps = n + 1
    u = np.zeros(steps)
    u[1 + delay] = 1.0
    x = np.zeros(steps)
    f = np.zeros(steps)
    c = dt ** alpha / math.gamma(alpha + 2)
    p = alpha + 1
    for k in range(1, steps):
        j = np.arange(1, k)
        a = (k - j + 1) ** p - 2 * (k - j) ** p + (k - j - 1) ** p
        a0 = (k - 1) ** p - (k - alpha - 1) * k ** alpha
        hist = a0 * f[0] + a @ f[1:k]
        # x_k = c (hist + f_k), f_k = (K u_k - x_k)/T
        x[k] = c * (hist + K * u[k] / T) / (1 + c / T)
        f[k] = (K * u[k] - x[k]) / T
    return x[1:]


def test_markov_parameters_of_integer_plant_are_scipy_tustin():
    h = batch_markov_parameters(fracpp.tf("exp(-0.2 s)/(s + 1)"), DT, N)
    np.testing.assert_allclose(h, tustin_markov([1.0], [1.0, 1.0], DT, N, DELAY), rtol=0, atol=1e-10)


def test_markov_parameters_of_fractional_plant_match_product_integration():
    K, T, alpha = -0.158, 15.7, 0.8
    h = batch_markov_parameters(ilc_study_plant(0.2, 2), 0.2, 150)
    ref = fo_pulse_response(K, T, alpha, 0.2, 150, 2)
    assert np.max(np.abs(h - ref)) < 1e-9 * np.max(np.abs(ref))


@pytest.mark.parametrize("alpha", [0.3, 0.8, 1.0, 1.5])
def test_d_alpha_weights_are_grunwald_letnikov_binomials(alpha):
    ilc = Ilc(25, 0.05, d_gain=2.0, alpha=alpha)
    ref = 2.0 * 0.05 ** -alpha * gl_weights(alpha, 25)
    np.testing.assert_allclose(ilc.learning_weights, ref, rtol=1e-12, atol=1e-12)
    mp = [2.0 * 0.05 ** -alpha * float((-1) ** j * mpmath.binomial(alpha, j)) for j in range(25)]
    np.testing.assert_allclose(ilc.learning_weights, mp, rtol=1e-12, atol=1e-12)


def learning_law(kind):
    """The P law (gain 1.5) or the D^0.5 law (gain 1) with the delay shift, and its learning
    weights written here: a 1.5 at lag 0, or the Grunwald-Letnikov weights of order 0.5 / DT^0.5."""
    if kind == "p":
        w = np.zeros(N)
        w[0] = 1.5
        return Ilc(N, DT, p_gain=1.5, shift=DELAY), w
    return Ilc(N, DT, d_gain=1.0, alpha=0.5, shift=DELAY), DT ** -0.5 * gl_weights(0.5, N)


@pytest.mark.parametrize("kind", ["p", "d_alpha"])
def test_lifted_contraction_factor_matches_numpy(kind):
    G = fracpp.tf("exp(-0.2 s)/(s + 1)")
    h = tustin_markov([1.0], [1.0, 1.0], DT, N, DELAY)
    ilc, w = learning_law(kind)
    M = lifted(h, w, DELAY)
    np.testing.assert_allclose(ilc_iteration_matrix(G, ilc), M, atol=1e-10)
    c = ilc_convergence(G, ilc)
    assert c.contraction == pytest.approx(np.linalg.norm(M, 2), abs=1e-9)
    assert c.scalar_factor == pytest.approx(abs(1 - w[0] * h[DELAY]), abs=1e-10)
    assert c.triangular and c.converges
    # the same from the Markov parameters themselves
    assert ilc_convergence(h, ilc).contraction == pytest.approx(np.linalg.norm(M, 2), abs=1e-12)


@pytest.mark.parametrize("kind", ["p", "d_alpha"])
def test_error_recursion_is_the_lifted_matrix_power(kind):
    # e~_k = (I - L G)^k e~_0 exactly, on a process simulated here by scipy and on the Fotf.
    t = np.arange(N) * DT
    r = np.where(np.arange(N) < DELAY, 0.0, 1.0 - np.cos(0.15 * (np.arange(N) - DELAY)))
    h = tustin_markov([1.0], [1.0, 1.0], DT, N, DELAY)
    ilc, w = learning_law(kind)
    M = lifted(h, w, DELAY)
    process = tustin_process([1.0], [1.0, 1.0], DT, DELAY)
    for plant, tol in ((process, 1e-12), (fracpp.tf("exp(-0.2 s)/(s + 1)"), 1e-8)):
        res = run_ilc(plant, r, 10, ilc)
        assert res.success, res.message
        assert res.errors.shape == (10, N) and res.time == pytest.approx(t)
        for k in range(10):
            expected = np.linalg.matrix_power(M, k) @ r[DELAY:]
            np.testing.assert_allclose(res.errors[k, DELAY:], expected, atol=tol)
        bound = np.linalg.norm(M, 2)
        norms = np.linalg.norm(res.errors[:, DELAY:], axis=1)
        assert np.all(norms[1:] <= bound * norms[:-1] * (1 + 1e-9))


def test_one_sample_gain_process_contracts_at_exactly_the_predicted_rate():
    b, gamma = 0.8, 0.9

    def process(u):
        return np.concatenate([[0.0], b * u[:-1]])
    r = np.sin(np.linspace(0, 2, 20))
    ilc = Ilc(20, 0.1, p_gain=gamma, shift=1)
    h = np.zeros(20)
    h[1] = b
    c = ilc_convergence(h, ilc)
    res = run_ilc(process, r, 8, ilc)
    np.testing.assert_allclose(res.ratios[1:], abs(1 - gamma * b), rtol=1e-10)  # trial 0 has e(0) too
    np.testing.assert_allclose(np.linalg.norm(res.errors[1:, 1:], axis=1) / np.linalg.norm(res.errors[:-1, 1:], axis=1),
                               c.contraction, rtol=1e-12)
    assert c.contraction == pytest.approx(abs(1 - gamma * b), abs=1e-14)


def test_fractional_plant_trials_follow_the_predicted_contraction():
    plant = ilc_study_plant(0.2, 2)
    t, r = ilc_study_reference(0.2)
    K, T, alpha = -0.158, 15.7, 0.8
    ilc = Ilc(t.size, 0.2, d_gain=T / K, alpha=alpha, shift=2)
    h = fo_pulse_response(K, T, alpha, 0.2, t.size, 2)
    w = T / K * 0.2 ** -alpha * gl_weights(alpha, t.size)
    M = lifted(h, w, 2)
    res = run_ilc(plant, r, 15, ilc)
    assert res.success
    e = r[2:].copy()
    for k in range(15):
        np.testing.assert_allclose(res.errors[k, 2:], e, atol=1e-8 * np.max(np.abs(r)))
        e = M @ e
    c = res.convergence
    assert c.converges and c.scalar_factor == pytest.approx(abs(1 - w[0] * h[2]), rel=1e-9)
    assert res.error_rms[-1] < 0.05 * res.error_rms[0]


def test_divergent_gain_is_predicted_and_stopped_with_a_status():
    G = fracpp.tf("exp(-0.1 s)/(s + 1)")
    ilc = Ilc(50, DT, p_gain=60.0, shift=1)
    c = ilc_convergence(G, ilc)
    assert not c.converges and c.scalar_factor > 1
    res = run_ilc(G, np.ones(50), 500, ilc)
    assert not res.success and res.status.diverged
    assert res.trials < 500 and np.all(np.isfinite(res.errors))
    assert "diverges" in res.message


def test_non_finite_process_output_is_a_status():
    res = run_ilc(lambda u: np.full(u.size, np.nan), np.ones(10), 5, Ilc(10, 0.1, p_gain=0.5))
    assert not res.success and res.trials == 0
    assert "not finite" in res.message


def test_noise_is_seeded():
    plant = ilc_study_plant(0.2, 2)
    t, r = ilc_study_reference(0.2, duration=20.0)
    ilc = Ilc(t.size, 0.2, p_gain=-6.0, shift=2)
    a = run_ilc(plant, r, 4, ilc, noise_std=0.05, seed=3)
    b = run_ilc(plant, r, 4, ilc, noise_std=0.05, seed=3)
    c = run_ilc(plant, r, 4, ilc, noise_std=0.05, seed=4)
    np.testing.assert_array_equal(a.errors, b.errors)
    assert np.max(np.abs(a.errors - c.errors)) > 1e-3


def test_block_update_and_reset():
    ilc = Ilc(5, 0.1, p_gain=2.0, u_max=1.5)
    u = ilc.update(np.ones(5))
    np.testing.assert_array_equal(u, np.full(5, 1.5))
    np.testing.assert_array_equal(ilc.input, u)
    assert ilc.status.trials == 1 and ilc.status.saturated
    ilc.reset(np.arange(5.0))
    np.testing.assert_array_equal(ilc.input, np.arange(5.0))
    assert ilc.status.trials == 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(n_samples=10, dt=0.1, d_gain=1.0, alpha=0.0), r"alpha must be in \(0, 2\]"),
    (dict(n_samples=10, dt=0.1, d_gain=1.0, alpha=2.5), r"alpha must be in \(0, 2\]"),
    (dict(n_samples=0, dt=0.1, p_gain=1.0), "n_samples must be >= 1"),
    (dict(n_samples=10, dt=-0.1, p_gain=1.0), "dt must be > 0"),
    (dict(n_samples=10, dt=0.1), "p_gain and d_gain must not both be 0"),
    (dict(n_samples=10, dt=0.1, p_gain=1.0, shift=10), r"shift must be in \[0, 9\]"),
    (dict(n_samples=10, dt=0.1, p_gain=1.0, forgetting=1.0), "forgetting"),
    (dict(n_samples=10, dt=0.1, p_gain=1.0, q_filter=[0.0, 1.0]), r"q_filter\[0\] must be > 0"),
    (dict(n_samples=10, dt=0.1, p_gain=1.0, u_min=1.0, u_max=0.0), "u_min must be < u_max"),
])
def test_bad_options_name_the_parameter(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Ilc(**kwargs)


def test_bad_input_names_the_parameter():
    ilc = Ilc(10, 0.1, p_gain=1.0)
    with pytest.raises(ValueError, match="e_k must be finite, element 3"):
        ilc.update(np.where(np.arange(10) == 3, np.nan, 0.0))
    with pytest.raises(ValueError, match="error must have 10 entries"):
        ilc.update(np.zeros(9))
    with pytest.raises(ValueError, match="plant must be stable"):
        ilc_convergence(fracpp.tf("1/(s - 1)"), ilc)
    with pytest.raises(ValueError, match="whole number of samples"):
        run_ilc(fracpp.tf("exp(-0.15 s)/(s + 1)"), np.ones(10), 3, ilc)
    with pytest.raises(ValueError, match="trials must be an integer >= 1"):
        run_ilc(fracpp.tf("1/(s + 1)"), np.ones(10), 0, ilc)
    with pytest.raises(ValueError, match="reference must have 10 entries"):
        run_ilc(fracpp.tf("1/(s + 1)"), np.ones(9), 3, ilc)
    with pytest.raises(ValueError, match="plant must be a Fotf or a callable"):
        run_ilc(3.0, np.ones(10), 3, ilc)
    with pytest.raises(ValueError, match="plant\\(u\\) must return 10 samples"):
        run_ilc(lambda u: np.zeros(3), np.ones(10), 3, ilc)


def test_study_writes_figure_and_table(tmp_path):
    study = run_ilc_study(tmp_path, trials=20)
    names = {p.name for p in study.files}
    assert {"ilc_errors.png", "ilc_table.md", "ilc_table.csv"} <= names
    for p in study.files:
        assert p.stat().st_size > 0
    text = (tmp_path / "ilc_table.md").read_text()
    assert text.startswith("| law |")
    rows = {row["law"]: row for row in study.rows}
    for name in ("P", "D^0.8", "PD^0.8"):
        row = rows[name]
        assert row["predicted"] == "converges, monotone" and row["status"] == "ok"
        assert row["max ratio"] <= row["norm2(M)"] * (1 + 1e-9)
        assert row["max rel. dev. from lifted (noise-free)"] < 1e-6
        assert row["RMS last"] < row["RMS trial 0"]
    deadbeat = rows["P deadbeat (1/h_s), no limits"]
    assert deadbeat["sampled abs(1 - l0 h_s)"] < 1e-9 and deadbeat["norm2(M)"] > 1
    assert deadbeat["predicted"] == "converges, not monotone" and deadbeat["status"].startswith("stopped")
    wrong = rows["P wrong sign (-1/K), no limits"]
    assert wrong["predicted"] == "diverges" and wrong["status"].startswith("stopped")


def test_docstring_example_runs():
    import doctest

    import fracpp.control.ilc as module
    failures, tried = doctest.testmod(module, globs={"fracpp": fracpp, "np": np})
    assert tried >= 5 and failures == 0


def test_cli_ilc_study_passes_its_options(tmp_path, capsys, monkeypatch):
    # the study itself is test_study_writes_figure_and_table; here the command's wiring
    import fracpp.control
    from fracpp.cli import main

    calls = []

    class Study:
        files = [tmp_path / "ilc_table.md"]

        def table_markdown(self):
            return "| law |"

    def fake(out, trials):
        calls.append((out, trials))
        return Study()
    monkeypatch.setattr(fracpp.control, "run_ilc_study", fake)
    assert main(["ilc-study", "--out", str(tmp_path), "--trials", "7"]) == 0
    assert calls == [(str(tmp_path), 7)]
    assert "| law |" in capsys.readouterr().out
    with pytest.raises(SystemExit) as exc:
        main(["ilc-study", "--trials", "0"])
    assert exc.value.code == 2


def test_text_condition_of_the_fractional_plant_is_one_minus_gamma_cb():
    K, T, alpha = -0.158, 15.7, 0.8
    c = ilc_convergence(ilc_study_plant(0.2, 2), Ilc(100, 0.2, d_gain=-40.0, alpha=alpha, shift=2))
    assert c.text_applies and c.text_factor == pytest.approx(abs(1 + 40.0 * K / T), abs=1e-12)
    assert not ilc_convergence(ilc_study_plant(0.2, 2), Ilc(100, 0.2, p_gain=-3.0, shift=2)).text_applies
