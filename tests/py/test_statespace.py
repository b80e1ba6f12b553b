"""Pseudo state space (fracpp.ss): references are closed forms, the dissertation's eq. 2.95,
mpmath series and quadrature, and python-control / scipy at alpha = 1."""
import math

import mpmath as mp
import numpy as np
import control
import pytest
import scipy.linalg

import fracpp

A95 = [[0.0, 1.0], [-0.1, -0.2]]
B95 = [0.0, 1.0]
C95 = [0.1, 0.3]


def rand_points(n=12, seed=0):
    rng = np.random.default_rng(seed)
    # right half plane and a bit beyond, avoiding the branch cut on the negative real axis
    return rng.uniform(0.05, 3, n) * np.exp(1j * rng.uniform(-2.5, 2.5, n))


def eq295_closed(s):
    sig = s ** 0.7
    return (3 * sig + 1) / (10 * sig ** 2 + 2 * sig + 1)


# --- construction and validation -----------------------------------------------------------------
def test_ss_shapes_and_attributes():
    sys = fracpp.ss(0.7, A95, B95, C95)
    assert (sys.nstates, sys.ninputs, sys.noutputs) == (2, 1, 1)
    assert sys.B.shape == (2, 1) and sys.C.shape == (1, 2) and sys.D.shape == (1, 1)
    assert sys.alpha == 0.7 and np.all(sys.D == 0)


@pytest.mark.parametrize("kwargs, name", [
    (dict(alpha=2.5), "alpha"), (dict(alpha=0.0), "alpha"), (dict(alpha="x"), "alpha"),
    (dict(A=[[1.0, 2.0, 3.0]]), "A"), (dict(B=[1.0, 2.0, 3.0]), "B"),
    (dict(C=[1.0, 2.0, 3.0]), "C"), (dict(D=[[1.0, 2.0]]), "D"), (dict(A=[[np.nan, 0], [0, 1]]), "A"),
])
def test_ss_validation_names_parameter(kwargs, name):
    args = dict(alpha=0.7, A=A95, B=B95, C=C95, D=None)
    args.update(kwargs)
    with pytest.raises(ValueError, match=name):
        fracpp.ss(args["alpha"], args["A"], args["B"], args["C"], args["D"])


# --- eq. 2.95 ------------------------------------------------------------------------------------
def test_eq295_to_tf_coefficients_and_values():
    G = fracpp.ss(0.7, A95, B95, C95).to_tf()
    assert isinstance(G, fracpp.Fotf)
    bc, be = G.num_terms()
    ac, ae = G.den_terms()
    scale = ac[0] / 10.0
    np.testing.assert_allclose(ae, [1.4, 0.7, 0.0], atol=1e-12)
    np.testing.assert_allclose(ac / scale, [10.0, 2.0, 1.0], rtol=1e-12)
    np.testing.assert_allclose(be, [0.7, 0.0], atol=1e-12)
    np.testing.assert_allclose(bc / scale, [3.0, 1.0], rtol=1e-12)
    s = rand_points()
    np.testing.assert_allclose(G(s), eq295_closed(s), rtol=1e-12)


def test_eq295_call_and_frequency_response():
    sys = fracpp.ss(0.7, A95, B95, C95)
    s = rand_points(seed=1)
    np.testing.assert_allclose(sys(s)[0, 0], eq295_closed(s), rtol=1e-12)
    assert sys(1.0 + 1j).shape == (1, 1)
    w = np.logspace(-2, 2, 9)
    np.testing.assert_allclose(sys.frequency_response(w)[0, 0], eq295_closed(1j * w), rtol=1e-12)


def test_tf2ss_of_eq295_is_the_dissertation_realisation():
    G = fracpp.Fotf([3.0, 1.0], [0.7, 0.0], [10.0, 2.0, 1.0], [1.4, 0.7, 0.0])
    sys = fracpp.tf2ss(G)
    assert sys.alpha == pytest.approx(0.7, abs=1e-12)
    np.testing.assert_allclose(sys.A, A95, atol=1e-14)
    np.testing.assert_allclose(sys.B, np.array([B95]).T, atol=1e-14)
    np.testing.assert_allclose(sys.C, [C95], atol=1e-14)
    np.testing.assert_allclose(sys.D, [[0.0]], atol=1e-14)
    assert fracpp.ss.from_tf(G).nstates == 2


@pytest.mark.parametrize("G", [
    fracpp.Fotf([1.0, 2.0], [0.5, 0.0], [1.0, 3.0, 2.0, 1.0], [1.5, 1.0, 0.5, 0.0]),
    fracpp.Fotf([2.0, -1.0, 0.5], [1.2, 0.4, 0.0], [1.0, 0.3, 0.8], [1.2, 0.8, 0.0]),  # biproper
    fracpp.Fotf([1.0], [0.0], [1.0, 1.0], [1.0 / 3.0, 0.0]),
])
def test_tf_ss_tf_round_trip(G):
    sys = fracpp.tf2ss(G)
    s = rand_points(seed=2)
    np.testing.assert_allclose(sys(s)[0, 0], G(s), rtol=1e-10)
    np.testing.assert_allclose(sys.to_tf()(s), G(s), rtol=1e-10)


def test_tf2ss_base_order_is_the_gcd_of_exponents():
    sys = fracpp.tf2ss(fracpp.Fotf([1.0], [0.0], [1.0, 1.0], [1.4, 0.0]))
    assert sys.alpha == pytest.approx(1.4, abs=1e-12) and sys.nstates == 1
    sys = fracpp.tf2ss(fracpp.Fotf([1.0], [0.0], [1.0, 0.0, 1.0], [2.0, 1.0, 0.0]))  # 1 / (s^2 + 1)
    assert sys.alpha == pytest.approx(1.0, abs=1e-12) and sys.nstates == 2


def test_tf2ss_rejects_delay_and_improper():
    with pytest.raises(ValueError, match="delay"):
        fracpp.tf2ss(fracpp.Fotf([1.0], [0.0], [1.0, 1.0], [0.5, 0.0], delay=1.0))
    with pytest.raises(ValueError, match="proper"):
        fracpp.tf2ss(fracpp.Fotf([1.0, 1.0], [1.0, 0.0], [1.0, 1.0], [0.5, 0.0]))


def test_mimo_to_tf_entries():
    A = [[-1.0, 0.5, 0.0], [0.0, -2.0, 1.0], [0.2, 0.0, -0.5]]
    B = [[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]
    C = [[1.0, 0.0, 1.0], [0.0, 2.0, 0.0]]
    D = [[0.0, 0.5], [0.0, 0.0]]
    sys = fracpp.ss(0.6, A, B, C, D)
    rows = sys.to_tf()
    s = rand_points(seed=3)
    An, Bn, Cn, Dn = map(np.array, (A, B, C, D))
    for i in range(2):
        for j in range(2):
            g = rows[i][j] if isinstance(rows, list) else rows[i, j]
            ref = [Cn[i] @ np.linalg.solve(z ** 0.6 * np.eye(3) - An, Bn[:, j]) + Dn[i, j] for z in s]
            np.testing.assert_allclose(g(s), ref, rtol=1e-10)
            np.testing.assert_allclose(sys[i, j].to_tf()(s), ref, rtol=1e-10)


# --- alpha = 1 against python-control -----------------------------------------------------------------

A1 = np.array([[-1.0, 2.0, 0.0], [-0.5, -0.3, 1.0], [0.0, 0.4, -2.0]])
B1 = np.array([[1.0], [0.0], [0.5]])
C1 = np.array([[0.0, 1.0, 1.0]])
D1 = np.array([[0.2]])


def test_alpha1_against_python_control():
    sys = fracpp.ss(1.0, A1, B1, C1, D1)
    ref = control.ss(A1, B1, C1, D1)
    reft = control.ss2tf(ref)
    s = rand_points(seed=4)
    np.testing.assert_allclose(sys.to_tf()(s), [complex(reft(z)) for z in s], rtol=1e-10)
    np.testing.assert_allclose(sys.controllability_matrix(), control.ctrb(A1, B1), rtol=1e-14)
    np.testing.assert_allclose(sys.observability_matrix(), control.obsv(A1, C1), rtol=1e-14)
    t = np.linspace(0, 8, 81)
    r = control.step_response(ref, t)
    tt, y = sys.step_response(t)
    np.testing.assert_allclose(y, np.squeeze(r.outputs), atol=1e-9)
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(control.poles(ref)), atol=1e-10)


def test_rank_tests():
    assert fracpp.ss(0.7, A95, B95, C95).is_controllable()
    assert fracpp.ss(0.7, A95, B95, C95).is_observable()
    # diagonal with an input that misses state 2, and an output that misses state 1
    sys = fracpp.ss(0.5, np.diag([-1.0, -2.0]), [1.0, 0.0], [0.0, 1.0])
    assert not sys.is_controllable() and not sys.is_observable()


# --- stability (Matignon) with hand-derived answers --------------------------------------------------
def rot(theta):
    # real 2x2 block with eigenvalues exp(+-i theta)
    return np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])


def blockdiag(*blocks):
    return scipy.linalg.block_diag(*blocks)


@pytest.mark.parametrize("theta, alpha, stable", [
    (0.6 * np.pi, 1.0, True),    # |arg| = 108 deg > 90
    (0.6 * np.pi, 1.1, True),    # > 99
    (0.6 * np.pi, 1.3, False),   # < 117
    (0.3 * np.pi, 0.5, True),    # 54 > 45
    (0.3 * np.pi, 0.7, False),   # 54 < 63
])
def test_matignon(theta, alpha, stable):
    A = blockdiag([[-1.0]], rot(theta))
    sys = fracpp.ss(alpha, A, np.ones(3), np.ones(3))
    assert sys.is_stable() is stable
    assert sys.stability_margin() == pytest.approx(np.degrees(theta) - 90 * alpha, abs=1e-9)


def test_unstable_real_and_zero_eigenvalues():
    assert not fracpp.ss(0.5, [[0.5]], [1.0], [1.0]).is_stable()
    assert not fracpp.ss(0.5, [[0.0]], [1.0], [1.0]).is_stable()
    assert fracpp.ss(1.9, [[-3.0]], [1.0], [1.0]).is_stable()


def test_poles_first_sheet():
    # eigenvalues exp(+-0.6 i pi): for alpha = 1.5, s^1.5 = exp(0.6 i pi) has two first-sheet
    # solutions, s = exp(0.4 i pi) and exp(-(1.4/1.5) i pi) (1.5 arg s = 0.6 pi - 2 pi), and
    # likewise for the conjugate; for alpha = 0.5 none
    sys = fracpp.ss(1.5, rot(0.6 * np.pi), [1.0, 0.0], [1.0, 0.0])
    a = np.array([0.4, -1.4 / 1.5]) * np.pi
    np.testing.assert_allclose(np.sort_complex(sys.poles()),
                               np.sort_complex(np.exp(1j * np.concatenate([a, -a]))), atol=1e-12)
    for s in sys.poles():
        assert min(abs(s ** 1.5 - np.exp(0.6j * np.pi)), abs(s ** 1.5 - np.exp(-0.6j * np.pi))) < 1e-12
    assert fracpp.ss(0.5, rot(0.6 * np.pi), [1.0, 0.0], [1.0, 0.0]).poles().size == 0
    np.testing.assert_allclose(fracpp.ss(0.5, [[-4.0]], [1.0], [1.0]).poles(), [], atol=0)
    np.testing.assert_allclose(fracpp.ss(0.5, [[4.0]], [1.0], [1.0]).poles(), [16.0], rtol=1e-14)


# --- Gramians -------------------------------------------------------------------------------------
def test_gramians_nilpotent_closed_form():
    a, T = 0.6, 2.0
    sys = fracpp.ss(a, [[0.0, 1.0], [0.0, 0.0]], [0.0, 1.0], [1.0, 0.0])
    G = math.gamma
    Wc = np.array([[T ** (3 * a) / (3 * a * G(2 * a) ** 2), T ** (2 * a) / (2 * a * G(a) * G(2 * a))],
                   [T ** (2 * a) / (2 * a * G(a) * G(2 * a)), T ** a / (a * G(a) ** 2)]])
    np.testing.assert_allclose(sys.controllability_gramian(T), Wc, rtol=1e-10)
    Wo = np.array([[T, T ** (a + 1) / ((a + 1) * G(1 + a))],
                   [T ** (a + 1) / ((a + 1) * G(1 + a)), T ** (2 * a + 1) / ((2 * a + 1) * G(1 + a) ** 2)]])
    np.testing.assert_allclose(sys.observability_gramian(T), Wo, rtol=1e-10)


def _ml(z, a, b):
    return mp.nsum(lambda k: z ** k / mp.gamma(a * k + b), [0, mp.inf])


def test_scalar_gramian_against_mpmath_quadrature():
    a, lam, T = 0.7, -1.3, 1.5
    mp.mp.dps = 20
    ref_c = mp.quad(lambda t: t ** (a - 1) * _ml(lam * t ** a, a, a) ** 2, [0, T])
    ref_o = mp.quad(lambda t: _ml(lam * t ** a, a, 1) ** 2, [0, T])
    sys = fracpp.ss(a, [[lam]], [1.0], [1.0])
    assert sys.controllability_gramian(T)[0, 0] == pytest.approx(float(ref_c), rel=1e-9)
    assert sys.observability_gramian(T)[0, 0] == pytest.approx(float(ref_o), rel=1e-9)


def test_gramians_alpha1_match_lyapunov():
    sys = fracpp.ss(1.0, A1, B1, C1)
    Wc = scipy.linalg.solve_continuous_lyapunov(A1, -B1 @ B1.T)
    Wo = scipy.linalg.solve_continuous_lyapunov(A1.T, -C1.T @ C1)
    np.testing.assert_allclose(sys.controllability_gramian(60.0), Wc, rtol=1e-8, atol=1e-12)
    np.testing.assert_allclose(sys.observability_gramian(60.0), Wo, rtol=1e-8, atol=1e-12)


def test_fractional_gramian_symmetric_positive():
    sys = fracpp.ss(0.7, A95, B95, C95)
    for W in (sys.controllability_gramian(5.0), sys.observability_gramian(5.0)):
        np.testing.assert_allclose(W, W.T, atol=0)
        assert np.linalg.eigvalsh(W).min() > 0
    # uncontrollable direction: Gramian singular
    Wc = fracpp.ss(0.5, np.diag([-1.0, -2.0]), [1.0, 0.0], [1.0, 1.0]).controllability_gramian(3.0)
    assert abs(np.linalg.det(Wc)) < 1e-14 and Wc[0, 0] > 0


# --- simulation ------------------------------------------------------------------------------------
def step95_mpmath(t):
    """y(t) = C t^a E_{a,a+1}(A t^a) B = sum_k C A^k B t^(a(k+1)) / Gamma(a(k+1)+1)."""
    mp.mp.dps = 30
    a = mp.mpf("0.7")
    A = mp.matrix([[0, 1], [mp.mpf("-0.1"), mp.mpf("-0.2")]])
    B = mp.matrix([[0], [1]])
    C = mp.matrix([[mp.mpf("0.1"), mp.mpf("0.3")]])
    out = []
    for tv in t:
        tv = mp.mpf(tv)
        acc, v, k = mp.mpf(0), B, 0
        while True:
            term = (C * v)[0] * tv ** (a * (k + 1)) / mp.gamma(a * (k + 1) + 1)
            acc += term
            if k > 10 and abs(term) < mp.mpf("1e-25"):
                break
            v, k = A * v, k + 1
        out.append(float(acc))
    return np.array(out)


def test_step_response_eq295_against_mpmath():
    sys = fracpp.ss(0.7, A95, B95, C95)
    t = np.linspace(0, 6, 31)
    ref = step95_mpmath(t)
    r = sys.step_response(t)
    tt, y = r
    assert y.shape == t.shape and r.states.shape == (2, 1, t.size)
    np.testing.assert_allclose(y, ref, atol=1e-9)
    t2 = np.linspace(0, 6, 601)
    y2 = sys.step_response(t2, method="pi-trapezoidal").outputs
    np.testing.assert_allclose(y2[::20], ref, atol=2e-3)


def test_forced_and_initial_response():
    sys = fracpp.ss(0.7, A95, B95, C95)
    t = np.linspace(0, 6, 601)
    ref = step95_mpmath(t[::100])
    r = sys.forced_response(t, np.ones_like(t))
    assert r.outputs.shape == t.shape
    np.testing.assert_allclose(r.outputs[::100], ref, atol=2e-3)
    # initial response of a scalar system: x0 E_a(lam t^a)
    a, lam = 0.6, -0.8
    t3 = np.linspace(0, 3, 7)
    y0 = fracpp.ss(a, [[lam]], [1.0], [1.0]).initial_response(t3, [2.0]).outputs
    mp.mp.dps = 20
    np.testing.assert_allclose(y0, [2 * float(_ml(lam * mp.mpf(tv) ** a, a, 1)) for tv in t3], rtol=1e-10)


def test_mimo_step_response_shape_and_stepper_accepts_model():
    sys = fracpp.ss(0.6, -np.eye(3), np.ones((3, 2)), np.ones((2, 3)))
    r = sys.step_response(np.linspace(0, 1, 5))
    assert r.outputs.shape == (2, 2, 5)
    # the model is accepted by the solvers directly
    res = fracpp.solve_linear_fode(sys, np.linspace(0, 1, 11), u=1.0)
    assert res.y.shape == (2, 11)
    # and by the real-time stepper: a unit step of eq. 2.95 tracks the mpmath reference
    sys95 = fracpp.ss(0.7, A95, B95, C95)
    stepper = fracpp.FractionalStepper(sys95, 0.01, memory="full")
    y = stepper.run(np.ones(601))
    np.testing.assert_allclose(y[::100], step95_mpmath(np.arange(0, 601, 100) * 0.01), atol=5e-3)


def test_response_plot_renders():
    import matplotlib
    matplotlib.use("Agg")
    sys = fracpp.ss(0.7, A95, B95, C95)
    ax = sys.step_response(np.linspace(0, 2, 11)).plot(label="eq. 2.95")
    assert len(ax.lines) == 1 and ax.lines[0].get_label() == "eq. 2.95"


def test_mimo_tf_matrix_realizes_on_a_common_base_order():
    # Elements of orders 0.5, 1, 1.5 and a static gain share the base order 0.5; the realization
    # must reproduce each element, written out here with numpy on the principal branch.
    P = fracpp.tf_matrix([[fracpp.tf("1/(s^0.5+1)"), fracpp.tf("2/(3*s+1)")],
                          [fracpp.tf("(s^0.5+2)/(s^1.5+s+1)"), 0.5]])
    S = fracpp.tf2ss(P)
    assert S.alpha == 0.5 and (S.noutputs, S.ninputs) == (2, 2)
    rng = np.random.default_rng(7)
    for s in rng.uniform(0.1, 5, 6) * np.exp(1j * rng.uniform(-2.5, 2.5, 6)):
        expected = np.array([[1 / (s**0.5 + 1), 2 / (3 * s + 1)],
                             [(s**0.5 + 2) / (s**1.5 + s + 1), 0.5]])
        np.testing.assert_allclose(S(s), expected, rtol=1e-12, atol=1e-14)
    with pytest.raises(ValueError, match="no delay"):
        fracpp.tf2ss(fracpp.tf_matrix([[fracpp.tf("exp(-s)/(s+1)")]]))
