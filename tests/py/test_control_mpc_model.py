"""fracpp.control.mpc_model against independent references: the Mittag-Leffler step response of
K / (T s^alpha + 1) summed with mpmath, Oustaloup's formula and scipy.signal.cont2discrete (zoh),
python-control for integer orders, closed-form FOPDT step responses, and the two halves of a
switched model run separately."""
import time

import control as ct
import mpmath
import numpy as np
import pytest
import scipy.signal as sig

import fracpp
from fracpp.control import MpcModel, mpc_model, switched_mpc_model

EQ_5_13 = [["-0.018/(6.73s^0.9+1)", "-0.008/(6.91s^0.9+1)"],
           ["-0.008/(6.86s^0.9+1)", "-0.019/(6.68s^0.9+1)"]]
EQ_5_14 = [["-0.158/(15.7s^0.8+1)", "-0.035/(15.9s^0.8+1)"],
           ["-0.037/(15.8s^0.8+1)", "-0.16/(16.0s^0.8+1)"]]
K_5_13 = np.array([[-0.018, -0.008], [-0.008, -0.019]])
T_5_13 = np.array([[6.73, 6.91], [6.86, 6.68]])


def ml_step(K, T, alpha, t):
    """K (1 - E_alpha(-t^alpha / T)), the series summed in 40 digits."""
    mpmath.mp.dps = 40
    out = []
    for tk in t:
        z = -mpmath.mpf(tk) ** alpha / T
        s, k = mpmath.mpf(0), 0
        while True:
            term = z ** k / mpmath.gamma(alpha * k + 1)
            s += term
            if k > 10 and abs(term) < mpmath.mpf(10) ** -30:
                break
            k += 1
        out.append(float(K * (1 - s)))
    return np.array(out)


def dlti_response(A, B, C, D, u):
    """x+ = A x + B u, y = C x + D u from rest, written here (u: m x N)."""
    x = np.zeros(A.shape[0])
    y = []
    for k in range(u.shape[1]):
        y.append(C @ x + D @ u[:, k])
        x = A @ x + B @ u[:, k]
    return np.array(y).T


def test_kernel_step_response_matches_mittag_leffler_on_eq_5_13():
    # Eq. 5.13 at Ts = 0.2, each of the four elements: a unit step in input j at output i.
    P = fracpp.tf_matrix(EQ_5_13)
    t = 0.2 * np.arange(41)
    errors = {}
    for substeps in (1, 4):
        m = mpc_model(P, 0.2, substeps=substeps)
        worst = 0.0
        for j in range(2):
            u = np.zeros((2, 41))
            u[j] = 1.0
            y = m.simulate(u)
            for i in range(2):
                ref = ml_step(K_5_13[i, j], T_5_13[i, j], 0.9, t)
                worst = max(worst, np.max(np.abs(y[i] - ref)) / abs(K_5_13[i, j]))
        errors[substeps] = worst
    # Measured: 1.7 % of the gain with one step per sample, 0.40 % with four (the default), at
    # the first sample; first order in dt = Ts / substeps (the product integration spreads the
    # held input's switch over the first step of the sample).
    assert errors[1] < 0.02
    assert errors[4] < 5e-3
    assert errors[4] < 0.3 * errors[1]


def test_pseudo_state_space_kernel_matches_mittag_leffler():
    # T D^0.9 x = -x + K u as a FoStateSpace: the same closed form as the element.
    K, T = -0.018, 6.73
    m = mpc_model(fracpp.ss(0.9, [[-1 / T]], [[K / T]], [[1.0]], [[0.0]]), 0.2)
    y = m.simulate(np.ones(41))[0]
    assert np.max(np.abs(y - ml_step(K, T, 0.9, 0.2 * np.arange(41)))) / abs(K) < 5e-3


def test_multi_order_pseudo_state_space_object():
    # Any object with A, B, C, D and one alpha per state: eq. 5.13's and 5.14's (0, 0) elements
    # side by side (orders 0.9 and 0.8), one input, their outputs summed.
    class Model:
        A = np.diag([-1 / 6.73, -1 / 15.7])
        B = np.array([[-0.018 / 6.73], [-0.158 / 15.7]])
        C = np.array([[1.0, 1.0]])
        D = np.zeros((1, 1))
        alpha = np.array([0.9, 0.8])

    t = 0.2 * np.arange(41)
    y = mpc_model(Model(), 0.2).simulate(np.ones(41))[0]
    ref = ml_step(-0.018, 6.73, 0.9, t) + ml_step(-0.158, 15.7, 0.8, t)
    assert np.max(np.abs(y - ref)) / 0.176 < 5e-3


def test_kernel_long_run_matches_mittag_leffler():
    # 2000 samples (400 s): the compressed memory keeps the slow Mittag-Leffler tail.
    m = mpc_model(fracpp.tf("-0.158/(15.7s^0.8+1)"), 0.2)
    y = m.simulate(np.ones(2000))[0]
    k = np.array([10, 100, 500, 1000, 1999])
    ref = ml_step(-0.158, 15.7, 0.8, 0.2 * k)
    assert np.max(np.abs(y[k] - ref)) / 0.158 < 2e-3


def test_kernel_models_of_the_platform_state_dimension_and_time(capsys):
    t0 = time.perf_counter()
    cool = mpc_model(fracpp.tf_matrix(EQ_5_13), 0.2)
    t1 = time.perf_counter()
    sw = switched_mpc_model(fracpp.tf_matrix(EQ_5_13), fracpp.tf_matrix(EQ_5_14), 0.2)
    t2 = time.perf_counter()
    with capsys.disabled():
        print(f"\neq. 5.13 kernel: {cool.n_states} states, {1e3 * (t1 - t0):.1f} ms; "
              f"switched 5.13/5.14: {sw.n_states} states, {1e3 * (t2 - t1):.1f} ms")
    assert (cool.n_inputs, cool.n_outputs, cool.input_map) == (2, 2, "linear")
    assert (sw.n_inputs, sw.n_outputs, sw.input_map) == (2, 2, "split_sign")
    assert sw.B.shape == (sw.n_states, 4) and sw.D.shape == (2, 4)


def test_switched_model_equals_the_two_models_on_max_and_min():
    pos, neg = fracpp.tf_matrix(EQ_5_13), fracpp.tf_matrix(EQ_5_14)
    sw = switched_mpc_model(pos, neg, 0.2)
    rng = np.random.default_rng(4)
    u = np.repeat(rng.uniform(-255, 255, (2, 30)), 5, axis=1)
    ref = mpc_model(pos, 0.2).simulate(np.maximum(u, 0)) + mpc_model(neg, 0.2).simulate(np.minimum(u, 0))
    np.testing.assert_allclose(sw.simulate(u), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    # Heating (u < 0) warms: the heating gains are negative per count of negative u.
    assert sw.simulate(np.full((2, 50), -100.0))[:, -1].min() > 0


def oustaloup_zpk(alpha, wb, wh, N):
    """Oustaloup et al. 2000 (FOMCON convention), from the published formula."""
    mu = wh / wb
    k = np.arange(-N, N + 1)
    wz = wb * mu ** ((k + N + (1 - alpha) / 2) / (2 * N + 1))
    wp = wb * mu ** ((k + N + (1 + alpha) / 2) / (2 * N + 1))
    return -wz, -wp, wh ** alpha


def test_oustaloup_model_is_the_zoh_of_the_rational_element():
    K, T, alpha, Ts, N = -0.018, 6.73, 0.9, 0.2, 4
    m = mpc_model(fracpp.tf("-0.018/(6.73s^0.9+1)"), Ts, method="oustaloup", omega_b=1e-2, omega_h=1.0, order=N)
    # The same rational model: s^0.9 by Oustaloup on the widened band [1e-3, 10].
    z, p, g = oustaloup_zpk(alpha, 1e-3, 10.0, N)
    num = K * np.poly(p)
    den = T * g * np.poly(z) + np.poly(p)
    Ad, Bd, Cd, Dd, _ = sig.cont2discrete(sig.tf2ss(num, den), Ts, method="zoh")
    u = np.ones((1, 200))
    u[0, 60:] = -0.5
    np.testing.assert_allclose(m.simulate(u), dlti_response(Ad, Bd, Cd, Dd, u), rtol=0, atol=1e-9 * abs(K))
    # DC gain and frequency response against the continuous element, within the band error.
    dc = (m.C @ np.linalg.solve(np.eye(m.n_states) - m.A, m.B) + m.D).item()
    assert abs(dc - K) < abs(K) * 2 * T * g * np.prod(z / p).real
    w = np.logspace(-2, -1, 5)
    H = np.array([(m.C @ np.linalg.solve(np.exp(1j * wk * Ts) * np.eye(m.n_states) - m.A, m.B) + m.D).item()
                  for wk in w])
    G = K / (T * (1j * w) ** alpha + 1)
    # ZOH adds the half-sample lag exp(-j w Ts / 2) (to O((w Ts)^2)); Oustaloup N = 4 on this band
    # is within ~1 % in magnitude.
    np.testing.assert_allclose(H * np.exp(1j * w * Ts / 2), G, rtol=2e-2)


@pytest.mark.parametrize("delay", [0.0, 0.6, 0.75, 1.33])
def test_integer_fopdt_is_exact_zoh(delay):
    K, T, Ts = 2.5, 3.0, 0.3
    m = mpc_model(fracpp.tf(f"2.5*exp(-{delay}*s)/(3s+1)"), Ts, method="integer")
    t = Ts * np.arange(80)
    y = m.simulate(np.ones(80))[0]
    ref = np.where(t > delay, K * (1 - np.exp(-(t - delay) / T)), 0.0)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12)
    if delay in (0.0, 0.6):
        # python-control: ZOH of the delay-free part times z^-M.
        d = ct.c2d(ct.tf([K], [T, 1]), Ts, "zoh") * ct.tf([1], [1] + [0] * round(delay / Ts), Ts)
        _, yc = ct.forced_response(d, t, np.ones(80))
        np.testing.assert_allclose(y, yc, rtol=0, atol=1e-12)


def test_static_delayed_gain_and_fotf_sum_elements():
    # P = [2 e^{-0.3 s}, 1/(s+1) + 0.5 e^{-0.45 s}/(2 s + 1)]: a delayed static gain and a FotfSum
    # of differently delayed terms, exact ZOH against the closed forms at Ts = 0.2.
    g = fracpp.tf("1/(s+1)") + fracpp.tf("0.5*exp(-0.45*s)/(2s+1)")
    assert isinstance(g, fracpp.FotfSum)
    P = fracpp.tf_matrix([[fracpp.tf("2*exp(-0.3*s)"), g]])
    m = mpc_model(P, 0.2, method="integer")
    t = 0.2 * np.arange(40)
    y = m.simulate(np.vstack([np.ones(40), np.zeros(40)]))[0]
    np.testing.assert_allclose(y, np.where(t > 0.3, 2.0, 0.0), rtol=0, atol=1e-12)
    y = m.simulate(np.vstack([np.zeros(40), np.ones(40)]))[0]
    ref = (1 - np.exp(-t)) + np.where(t > 0.45, 0.5 * (1 - np.exp(-(t - 0.45) / 2)), 0.0)
    np.testing.assert_allclose(y, ref, rtol=0, atol=1e-12)


def test_state_space_inputs():
    A = np.array([[-1.0, 0.5], [0.0, -2.0]])
    B = np.array([[1.0], [1.0]])
    C = np.array([[1.0, 0.0]])
    D = np.zeros((1, 1))
    Ts = 0.1
    sysc = ct.ss(A, B, C, D)
    sysd = ct.c2d(sysc, Ts, "zoh")
    u = np.sin(0.3 * np.arange(50))
    ref = ct.forced_response(sysd, np.arange(50) * Ts, u).outputs
    for m in (mpc_model(sysc, Ts), mpc_model(sysd), mpc_model((A, B, C, D), Ts, continuous=True),
              mpc_model((sysd.A, sysd.B, sysd.C, sysd.D), Ts)):
        assert isinstance(m, MpcModel) and m.Ts == pytest.approx(Ts)
        np.testing.assert_allclose(m.simulate(u)[0], ref, rtol=0, atol=1e-12)
    # A pseudo state space of order 1 by exact ZOH equals the same.
    fo = fracpp.ss(1.0, A, B, C, D)
    np.testing.assert_allclose(mpc_model(fo, Ts, method="integer").simulate(u)[0], ref, rtol=0, atol=1e-12)
    # The kernel predictor of the same alpha = 1 model converges to the exact ZOH, first order in
    # Ts / substeps: each switch of the held input is spread over one step, about a lag of half a
    # step, so the error is near max|dy/dt| dt / 2 (dt = Ts / 4: 0.0139 here, measured 0.0136).
    e4, e8 = (np.max(np.abs(mpc_model(fo, Ts, substeps=s).simulate(u)[0] - ref)) for s in (4, 8))
    assert e4 < 2 * np.max(np.abs(np.diff(ref))) / Ts * (Ts / 4) / 2
    assert e8 < 0.6 * e4
    # MpcModel from matrices.
    direct = MpcModel(sysd.A, sysd.B, sysd.C, sysd.D, Ts, description="by hand")
    np.testing.assert_allclose(direct.simulate(u)[0], ref, rtol=0, atol=1e-12)


def test_bad_input_names_the_parameter():
    P = fracpp.tf_matrix(EQ_5_13)
    with pytest.raises(ValueError, match="Ts"):
        mpc_model(P, 0.0)
    with pytest.raises(ValueError, match="Ts"):
        mpc_model(P, -0.2)
    with pytest.raises(ValueError, match="exponent 0.9"):
        mpc_model(P, 0.2, method="integer")
    with pytest.raises(ValueError, match="improper"):
        mpc_model(fracpp.tf("(s^2+1)/(s+1)"), 0.2)
    with pytest.raises(ValueError, match="method"):
        mpc_model(P, 0.2, method="pade")
    with pytest.raises(ValueError, match="substeps"):
        mpc_model(P, 0.2, substeps=0)
    with pytest.raises(ValueError, match="same shape"):
        switched_mpc_model(P, P[0:1, 0:2], 0.2)
    with pytest.raises(ValueError, match="D"):
        mpc_model((np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((2, 1))), 0.1)
    with pytest.raises(ValueError, match="B"):
        MpcModel(np.eye(2), np.ones((3, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0.1)
    with pytest.raises(ValueError, match="input_map"):
        MpcModel(np.eye(2), np.ones((2, 1)), np.ones((1, 2)), np.zeros((1, 1)), 0.1, input_map="sign")
    m = mpc_model(P, 0.2)
    with pytest.raises(ValueError, match="u must have shape"):
        m.simulate(np.ones((3, 5)))
    with pytest.raises(ValueError, match="x0"):
        m.simulate(np.ones((2, 5)), x0=np.zeros(3))
