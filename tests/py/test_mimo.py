"""MIMO matrices, RGA and decouplers against closed forms, the dissertation's examples and
python-control (integer order)."""
import numpy as np
import pytest

import fracpp
from fracpp import tf, tf_matrix

# Wood-Berry column (integer order) and the dissertation's examples 1 and 2 (section 5.4.1)
from mimo_cases import EX1, EX1_F, EX2, EX2_F, WB


def points():
    """Complex test points in the right half plane and on the imaginary axis."""
    w = np.logspace(-3, 2, 40)
    return np.concatenate([1j * w, 0.3 * w + 1j * w, w + 0.2j])


def pmat(F, s):
    return np.array([[F[i][j](s) for j in range(2)] for i in range(2)]).transpose(2, 0, 1)


def test_shape_indexing_names_and_evaluation():
    P = tf_matrix(EX2, inputs=["u1", "u2"], outputs=["y1", "y2"])
    assert (P.noutputs, P.ninputs) == (2, 2)
    assert isinstance(P[0, 1], fracpp.Fotf) and P[0, 1].delay == 1.0
    assert P["y2", "u1"].delay == P[1, 0].delay == 1.0
    sub = P[:, 1]
    assert isinstance(sub, fracpp.TfMatrix) and sub.shape == (2, 1) and sub.input_names == ["u2"]
    s = points()
    np.testing.assert_allclose(P(s), pmat(EX2_F, s), rtol=1e-12)
    assert P(0.5 + 1j).shape == (2, 2)
    assert P(s.reshape(3, -1)).shape == (3, 40, 2, 2)
    mag, phase, w = P.frequency_response(np.logspace(-2, 1, 7))
    assert mag.shape == phase.shape == (2, 2, 7)
    np.testing.assert_allclose(mag[1, 1], np.abs(EX2_F[1][1](1j * w)), rtol=1e-12)
    assert "TfMatrix 2x2" in repr(P)


def test_rectangular_numbers_and_products_against_python_control():
    import control
    P = tf_matrix([[tf([1], [2, 1]), 3.0, tf([1, 2], [1, 3, 1])], [0, tf([4], [1, 5]), tf([1], [1, 0.5])]])
    assert (P.noutputs, P.ninputs) == (2, 3)
    Pc = control.tf([[[1], [3], [1, 2]], [[0], [4], [1]]], [[[2, 1], [1], [1, 3, 1]], [[1], [1, 5], [1, 0.5]]])
    s = np.array([0.1j, 1j, 2 + 3j, 10j])
    ours = P(s)
    for k, sk in enumerate(s):
        np.testing.assert_allclose(ours[k], Pc(sk), rtol=1e-12)
    Q = tf_matrix([[tf([1], [1, 1]), 0], [tf([2], [1, 2]), 1], [1, tf([1, 0], [1, 4])]])
    Qc = control.tf([[[1], [0]], [[2], [1]], [[1], [1, 0]]], [[[1, 1], [1]], [[1, 2], [1]], [[1], [1, 4]]])
    PQ = P @ Q
    assert PQ.shape == (2, 2)
    for sk in s:
        np.testing.assert_allclose(PQ(sk), (Pc * Qc)(sk), rtol=1e-11)
    np.testing.assert_allclose((P + P)(2j), 2 * Pc(2j), rtol=1e-12)
    np.testing.assert_allclose((tf([1], [1, 1]) * P)(2j), Pc(2j) / (2j + 1), rtol=1e-12)


def test_products_keep_delays_exactly():
    P = tf_matrix(EX2)
    s = points()
    np.testing.assert_allclose((P @ P)(s), pmat(EX2_F, s) @ pmat(EX2_F, s), rtol=1e-11)


def test_dimension_mismatch_errors():
    with pytest.raises(ValueError, match="dimension mismatch"):
        tf_matrix([[1, 2], [3]])
    A = tf_matrix([[1, 2, 3]])
    with pytest.raises(ValueError, match="dimension mismatch"):
        A @ A
    with pytest.raises(ValueError, match="dimension mismatch"):
        A + tf_matrix([[1, 2]])
    with pytest.raises(ValueError, match="square"):
        fracpp.decoupler(A)
    with pytest.raises(ValueError, match="unknown input name"):
        tf_matrix(EX1, inputs=["a", "b"])[0, "c"]
    with pytest.raises(ValueError, match="2 names"):
        tf_matrix(EX1, inputs=["a"])


def test_static_rga_wood_berry():
    P = tf_matrix(WB)
    g11, g12, g21, g22 = 12.8, -18.9, 6.6, -19.4
    lam11 = 1.0 / (1.0 - g12 * g21 / (g11 * g22))
    L = fracpp.rga(P)
    assert round(lam11, 4) == 2.0094  # the published value
    np.testing.assert_allclose(L, [[lam11, 1 - lam11], [1 - lam11, lam11]], rtol=1e-12)
    pairing = fracpp.rga_pairing(P)
    assert pairing.pairs == [(0, 0), (1, 1)] and pairing.all_positive


def test_frequency_rga_closed_form_and_properties():
    P = tf_matrix(EX2)
    w = np.logspace(-3, 1, 30)
    L = fracpp.rga(P, omega=w)
    assert L.shape == (2, 2, 30)
    G = pmat(EX2_F, 1j * w)
    lam = 1.0 / (1.0 - G[:, 0, 1] * G[:, 1, 0] / (G[:, 0, 0] * G[:, 1, 1]))
    np.testing.assert_allclose(L[0, 0], lam, rtol=1e-12)
    np.testing.assert_allclose(L.sum(axis=0), 1.0, atol=1e-12)  # rows and columns sum to 1
    np.testing.assert_allclose(L.sum(axis=1), 1.0, atol=1e-12)
    # as omega -> 0 it tends to the static RGA (the DC gains are Wood-Berry's; s^0.5 converges slowly)
    np.testing.assert_allclose(fracpp.rga(P, omega=[1e-10])[0, 0, 0], 2.0094, atol=1e-3)


def test_non_square_rga_and_output_selection():
    # 3 outputs, 2 inputs (a plate with more sensors than heaters): Lambda = G .* (G^+)^T with
    # G^+ = (G^T G)^-1 G^T (Chang and Yu 1990). Each column sums to 1 (G^+ G = I); the row sums
    # are the diagonal of the projection G G^+, in [0, 1], summing to the rank 2.
    K = np.array([[2.0, 0.3], [0.1, 1.5], [0.2, 0.25]])
    pinv = np.linalg.solve(K.T @ K, K.T)
    L = fracpp.rga(K)
    np.testing.assert_allclose(L, K * pinv.T, rtol=1e-12)
    np.testing.assert_allclose(L.sum(axis=0), 1.0, atol=1e-12)
    rows = L.sum(axis=1)
    np.testing.assert_allclose(rows, np.diag(K @ pinv), atol=1e-12)
    assert np.all((rows >= 0) & (rows <= 1)) and rows.sum() == pytest.approx(2.0, abs=1e-12)
    # on a system: outputs 0 and 1 carry the gains; they are kept, then paired on their own RGA
    P = tf_matrix([[f"{K[i, 0]}/(3s^0.7+1)", f"{K[i, 1]}/(2s^0.9+1)"] for i in range(3)])
    np.testing.assert_allclose(fracpp.rga(P), L, rtol=1e-12)
    pairing = fracpp.rga_pairing(P)
    assert pairing.pairs == [(0, 0), (1, 1)] and pairing.all_positive
    assert "outputs 0" in pairing.message and "1 (" in pairing.message
    sub = K[:2]
    assert pairing.lambdas[0] == pytest.approx((sub * np.linalg.inv(sub).T)[0, 0], rel=1e-12)
    Lw = fracpp.rga(P, omega=[0.1, 1.0])
    assert Lw.shape == (3, 2, 2)
    np.testing.assert_allclose(Lw.sum(axis=0), 1.0, atol=1e-12)
    with pytest.raises(ValueError, match="rank-deficient"):
        fracpp.rga(np.array([[1.0, 2.0], [2.0, 4.0], [3.0, 6.0]]))
    with pytest.raises(ValueError, match="pass the system"):
        fracpp.rga_pairing(L)


def test_rga_3x3_and_pairing_rule():
    # permutation matrix plus coupling: the RGA is a permutation-dominated matrix
    K = np.array([[0.1, 1.0, 0.0], [0.0, 0.2, 2.0], [3.0, 0.0, 0.1]])
    L = fracpp.rga(K)
    np.testing.assert_allclose(L, K * np.linalg.inv(K).T, rtol=1e-12)
    assert fracpp.rga_pairing(L).pairs == [(0, 1), (1, 2), (2, 0)]
    with pytest.raises(ValueError, match="singular"):
        fracpp.rga(tf_matrix([[1, 2], [2, 4]]))
    P = tf_matrix([["1/(s+1)", "2/(2s^0.5+1)"], ["2/(s+1)", "4/(3s^0.5+1)"]])  # DC gains rank 1
    with pytest.raises(ValueError, match="singular"):
        fracpp.rga(P)
    with pytest.raises(ValueError, match="singular"):
        fracpp.decoupler(P, "ideal")
    with pytest.raises(ValueError, match="singular"):
        fracpp.simplified_decoupler(tf_matrix([["1/(s+1)", "2/(2s^0.5+1)", 0], ["2/(s+1)", "4/(3s^0.5+1)", 0],
                                               [0, 0, "1/(s+1)"]]))


def check_decoupled(result, F, expected_diag, s, rtol=1e-12):
    PD = pmat(F, s) @ result(s)
    scale = np.abs(pmat(F, s)).max(axis=(1, 2))
    assert np.max(np.abs(PD[:, 0, 1]) / scale) <= rtol
    assert np.max(np.abs(PD[:, 1, 0]) / scale) <= rtol
    np.testing.assert_allclose(PD[:, 0, 0], expected_diag[0](s), rtol=1e3 * rtol)
    np.testing.assert_allclose(PD[:, 1, 1], expected_diag[1](s), rtol=1e3 * rtol)
    np.testing.assert_allclose(result.decoupled(s)[:, 0, 0], expected_diag[0](s), rtol=1e3 * rtol)


@pytest.mark.parametrize("F,spec", [(EX1_F, EX1), (EX2_F, EX2)])
def test_simplified_decoupler_eq_4_14_and_4_20(F, spec):
    P = tf_matrix(spec)
    res = fracpp.decoupler(P, "simplified")
    assert res.proper  # example 1: 0.5 <= 0.7 and 0.6 <= 0.8; example 2: equal orders
    s = points()
    L = [[0, 0], [0, 0]] if F is EX1_F else [[3, 1], [1, 7]]
    v = lambda x: x if x > 0 else 0.0  # eq. 4.21
    d11 = lambda s: np.exp(-v(L[1][1] - L[1][0]) * s)
    d22 = lambda s: np.exp(-v(L[0][0] - L[0][1]) * s)
    g11 = lambda s: (F[0][0](s) - F[0][1](s) * F[1][0](s) / F[1][1](s)) * d11(s)  # eq. 4.15
    g22 = lambda s: (F[1][1](s) - F[0][1](s) * F[1][0](s) / F[0][0](s)) * d22(s)
    check_decoupled(res, F, (g11, g22), s)
    assert res.causal == (F is EX1_F)  # example 2 has L12 < L11 and L21 < L22
    if F is EX2_F:
        assert res.artificial_delays == {"D11": 6.0, "D12": 0.0, "D21": 0.0, "D22": 2.0}


def test_ideal_decoupler_eq_4_11():
    P = tf_matrix(EX1)
    res = fracpp.decoupler(P, "ideal")
    assert res.proper
    s = points()
    check_decoupled(res, EX1_F, (EX1_F[0][0], EX1_F[1][1]), s, rtol=1e-10)
    # closed form of eq. 4.11 for D11
    det = EX1_F[0][0](s) * EX1_F[1][1](s) - EX1_F[0][1](s) * EX1_F[1][0](s)
    np.testing.assert_allclose(res.D[0, 0](s), EX1_F[0][0](s) * EX1_F[1][1](s) / det, rtol=1e-9)
    # custom target: both loops 1/(s^0.5+1)
    t = tf("1/(s^0.5+1)")
    res2 = fracpp.decoupler(P, "ideal", target=(t, t))
    f = lambda s: 1 / (s ** 0.5 + 1)
    check_decoupled(res2, EX1_F, (f, f), s, rtol=1e-10)


def test_ideal_decoupler_with_mixed_delays_is_reported():
    res = fracpp.decoupler(tf_matrix(EX2), "ideal")
    assert not res.proper and res.D is None and "quasi-polynomial" in res.message


def test_inverted_decoupler_gives_diag_p11_p22():
    res = fracpp.decoupler(tf_matrix(EX1), "inverted")
    assert res.proper and res.causal and res.exact
    s = points()
    check_decoupled(res, EX1_F, (EX1_F[0][0], EX1_F[1][1]), s)
    # the equivalent series decoupler as Fotf elements agrees with the loop evaluation
    np.testing.assert_allclose(res.D(s), res(s), rtol=1e-10)


def test_inverted_decoupler_noncausal_flags_approximation():
    res = fracpp.decoupler(tf_matrix(EX2), "inverted")
    assert res.proper and not res.causal and not res.exact and "approximately" in res.message
    s = points()
    PD = pmat(EX2_F, s) @ res(s)
    assert np.max(np.abs(PD[:, 0, 1])) > 1e-3  # really not diagonal: the flag is honest


def test_improper_simplified_decoupler_is_explained():
    # alpha11 = 0.9 > alpha12 = 0.5 violates eq. 4.16
    P = tf_matrix([["1/(s^0.9+1)", "0.5/(s^0.5+1)"], ["0.3/(s^0.8+1)", "1/(s^0.6+1)"]])
    res = fracpp.decoupler(P, "simplified")
    assert not res.proper and "D12" in res.message and "4.16" in res.message
    assert fracpp.decoupler(P, "inverted").proper is False


RING_K = np.array([[1.0, 0.112, 0.0, 0.210], [0.153, 1.0, 0.101, 0.0],
                   [0.0, 0.149, 1.0, 0.136], [0.123, 0.0, 0.120, 1.0]])
RING_T = np.array([[2, 2.8, 1, 2.4], [2.6, 1.8, 3, 1], [1, 2.4, 2.2, 2.8], [3, 1, 2.6, 2.0]])
RING_A = np.array([[0.6, 0.6, 1, 0.6], [0.6, 0.6, 0.6, 1], [1, 0.6, 0.6, 0.6], [0.6, 1, 0.6, 0.6]])


def test_nxn_simplified_decoupler_ring_heater():
    # structure of eq. 5.5 with the gains of eq. 5.7 (K_cpb, zeros where it is 0.00x) and
    # documented time constants/orders (the text gives no element parameters). Time constants
    # stay near 1: lti drops terms below 1e-14 of the largest coefficient (see report)
    n = 4
    P = tf_matrix([[0.0 if RING_K[i, j] == 0 else fracpp.Fotf([RING_K[i, j]], [0], [RING_T[i, j], 1],
                                                                 [RING_A[i, j], 0]) for j in range(n)]
                   for i in range(n)])
    res = fracpp.simplified_decoupler(P)
    assert res.proper and res.exact, res.message
    s = np.concatenate([1j * np.logspace(-2, 1, 15), 0.5 + 1j * np.logspace(-2, 1, 15)])
    Pn = np.zeros((s.size, n, n), complex)
    for i in range(n):
        for j in range(n):
            if RING_K[i, j]:
                Pn[:, i, j] = RING_K[i, j] / (RING_T[i, j] * s ** RING_A[i, j] + 1)
    D = res(s)
    np.testing.assert_allclose(np.diagonal(D, axis1=1, axis2=2), 1.0, rtol=0, atol=0)
    PD = Pn @ D
    Pinv = np.linalg.inv(Pn)
    expected = 1.0 / np.diagonal(Pinv, axis1=1, axis2=2)  # diag(1 / (P^-1)_jj)
    off = PD - np.einsum("kj,ij->kij", expected, np.eye(n))
    assert np.max(np.abs(off)) <= 1e-10
    np.testing.assert_allclose(np.diagonal(PD, axis1=1, axis2=2), expected, rtol=1e-9)
    # 2x2 case reduces to eq. 4.14
    res2 = fracpp.simplified_decoupler(tf_matrix(EX1))
    s2 = points()
    np.testing.assert_allclose(res2.D[0, 1](s2), -EX1_F[0][1](s2) / EX1_F[0][0](s2), rtol=1e-10)
    np.testing.assert_allclose(res2.D[1, 0](s2), -EX1_F[1][0](s2) / EX1_F[1][1](s2), rtol=1e-10)


def test_realize_decoupler_element_as_filter():
    res = fracpp.decoupler(tf_matrix(EX1), "simplified")
    d12 = res.D[0, 1]  # -(0.6/1.2) (2 s^0.5 + 1) / (3 s^0.7 + 1), biproper
    r = fracpp.realize_filter(d12, dt=0.01, omega_b=1e-3, omega_h=30.0, order=6)
    assert r.relative_error.shape == r.omega.shape
    assert r.max_relative_error < 0.03, r.max_relative_error
    # independent check: the SOS cascade's own response against the closed form of D12
    w = np.logspace(-2, 1, 25)
    mag, phase, _ = r.filter.frequency_response(w, 0.01)
    exact = -0.5 * (2 * (1j * w) ** 0.5 + 1) / (3 * (1j * w) ** 0.7 + 1)  # -P12/P11
    np.testing.assert_allclose(mag * np.exp(1j * phase), exact, rtol=0.03)
    y = r.filter.process(np.ones(1000))
    assert np.all(np.isfinite(y))
    with pytest.raises(ValueError, match="improper"):
        fracpp.realize_filter(tf("s^0.5+1"), dt=0.01)


def test_nxn_exact_flag_is_honest_for_wide_coefficient_ranges():
    # time constants ~10 make the multiplied-out polynomials span many decades; whatever the
    # algebra achieves, `exact` must agree with an independent numerical inversion
    T = np.array([[10, 14, 1, 12], [13, 9, 15, 1], [1, 12, 11, 14], [15, 1, 13, 10.0]])
    n = 4
    P = tf_matrix([[0.0 if RING_K[i, j] == 0 else fracpp.Fotf([RING_K[i, j]], [0], [T[i, j], 1],
                                                                 [RING_A[i, j], 0]) for j in range(n)]
                   for i in range(n)])
    res = fracpp.simplified_decoupler(P)
    s = 1j * np.logspace(-3, 3, 13)
    Pn = np.zeros((s.size, n, n), complex)
    for i in range(n):
        for j in range(n):
            if RING_K[i, j]:
                Pn[:, i, j] = RING_K[i, j] / (T[i, j] * s ** RING_A[i, j] + 1)
    Pi = np.linalg.inv(Pn)
    Dref = Pi / np.diagonal(Pi, axis1=1, axis2=2)[:, None, :]
    dev = np.max(np.abs(res(s) - Dref)) / max(1.0, np.max(np.abs(Dref)))
    assert res.exact == (dev <= 1e-8)
    if not res.exact:
        assert "deviate" in res.message


def test_decoupled_step_responses_through_step_response():
    import scipy.special as scipy_special
    t = np.linspace(0.5, 20, 12)
    P = tf_matrix(EX1)
    res = fracpp.decoupler(P, "inverted")
    r = fracpp.step_response(P @ res.D, t)
    y = np.asarray(r.outputs)
    assert y.shape == (2, 2, t.size)
    # P D = diag(P11, P22); P11 = 1.2/(2 s^0.5 + 1) steps to 1.2 (1 - E_1/2(-sqrt(t)/2)) and
    # E_1/2(-x) = exp(x^2) erfc(x)
    np.testing.assert_allclose(y[0, 0], 1.2 * (1 - scipy_special.erfcx(np.sqrt(t) / 2)), atol=1e-6)
    assert np.max(np.abs(y[0, 1])) < 1e-6 and np.max(np.abs(y[1, 0])) < 1e-6
    # with delays (example 2, simplified, eq. 4.20): the interaction stays zero in time too
    P2 = tf_matrix(EX2)
    t2 = np.linspace(0.5, 30, 8)
    r2 = (P2 @ fracpp.decoupler(P2, "simplified").D).step_response(t2)
    y2 = np.asarray(r2.outputs)
    assert r2.success, r2.message
    # decoupled loops: nothing before the shortest delay (1), bounded by the loop's DC gain
    # of eq. 4.15, 12.8 - 18.9 * 6.6 / 19.4 (the half-order approach to it is monotone)
    assert np.all(y2[:, :, t2 < 1] == 0)
    assert np.all(np.abs(y2[0, 0]) < 12.8 - 18.9 * 6.6 / 19.4 + 1)
    assert np.max(np.abs(y2[0, 1])) < 1e-6 * np.max(np.abs(y2[0, 0]))
    assert np.max(np.abs(y2[1, 0])) < 1e-6 * np.max(np.abs(y2[1, 1]))


def test_rga_plot_renders_the_wood_berry_rga(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    import fracpp.plot

    P = fracpp.tf_matrix([[fracpp.tf("12.8*exp(-s)/(16.7*s+1)"), fracpp.tf("-18.9*exp(-3*s)/(21*s+1)")],
                          [fracpp.tf("6.6*exp(-7*s)/(10.9*s+1)"), fracpp.tf("-19.4*exp(-3*s)/(14.4*s+1)")]])
    ax = fracpp.plot.rga_plot(P, np.logspace(-3, 0, 50))
    # At low frequency |lambda_11| tends to the static value 1/(1 - g12 g21/(g11 g22)).
    g11, g12, g21, g22 = 12.8, -18.9, 6.6, -19.4
    assert abs(ax.lines[0].get_ydata()[0] - 1 / (1 - g12 * g21 / (g11 * g22))) < 1e-3
    path = tmp_path / "rga.png"
    ax.figure.savefig(path)
    plt.close(ax.figure)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# Found by test_properties_mimo.py::test_rga_of_a_numeric_matrix_is_g_times_inverse_transpose:
# the RGA of [[nan]] was [[nan]] (no error), and a NaN elsewhere was called "singular".
@pytest.mark.parametrize("K", [[[np.nan]], [[1.0, 2.0], [np.inf, 4.0]], [[1, 2, 3], [4, 5, 6], [7, 8, np.nan]]])
def test_rga_of_a_non_finite_gain_matrix_is_a_value_error(K):
    with pytest.raises(ValueError, match="finite"):
        fracpp.rga(K)
