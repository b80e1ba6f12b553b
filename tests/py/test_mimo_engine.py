"""The C++ mimo engine through fracpp: bound result classes, the refused non-causal inverted
decoupler, singular processes, shape validation; references are numpy / python-control."""
import numpy as np
import pytest

import fracpp
from fracpp import _core, tf_matrix

EX2 = [["12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"],
       ["6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"]]


def fo(K, T, a, L=0.0):
    return lambda s: K * np.exp(-L * s) / (T * s ** a + 1.0)


EX2_F = [[fo(12.8, 16.7, 0.5, 3), fo(-18.9, 21, 0.5, 1)], [fo(6.6, 10.9, 0.5, 1), fo(-19.4, 14.4, 0.5, 7)]]


def test_integer_order_evaluation_matches_python_control_at_1000_points():
    import control
    w = np.logspace(-3, 2, 1000)
    P = tf_matrix([["12.8/(16.7s+1)", "-18.9/(21s+1)"], ["6.6/(10.9s+1)", "-19.4/(14.4s+1)"]])
    Pc = control.tf([[[12.8], [-18.9]], [[6.6], [-19.4]]], [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]])
    ours = P(1j * w)
    assert ours.shape == (1000, 2, 2) and ours.flags.c_contiguous
    np.testing.assert_allclose(ours, np.moveaxis(Pc(1j * w), -1, 0), rtol=1e-13)
    np.testing.assert_allclose(P(0.0), [[12.8, -18.9], [6.6, -19.4]], rtol=1e-15)


def test_results_are_bound_classes():
    P = tf_matrix(EX2)
    assert isinstance(P._c, _core.TfMatrix)
    pairing = fracpp.rga_pairing(P)
    assert isinstance(pairing, fracpp.RgaPairing) and isinstance(pairing, _core.RgaPairing)
    with pytest.raises(AttributeError):
        pairing.score = 0.0  # read-only
    res = fracpp.decoupler(P, "simplified")
    assert isinstance(res._c, _core.Decoupler)
    assert res.method == "simplified" and res._c.method == _core.DecouplerMethod.simplified
    assert [m.name for m in _core.DecouplerMethod.__members__.values()] == ["ideal", "simplified", "inverted"]
    assert isinstance(res.D, fracpp.TfMatrix) and isinstance(res.D[0, 0], fracpp.Fotf)
    # a product of differently delayed elements is an exact FotfSum element, wrapped in Python
    assert isinstance((P @ P)[0, 0], fracpp.FotfSum)


def test_noncausal_inverted_decoupler_is_refused_with_the_interaction_it_leaves():
    res = fracpp.decoupler(tf_matrix(EX2), "inverted")
    assert res.proper and not res.causal and not res.exact
    assert res.D is None and res.decoupled is None
    assert "method='simplified'" in res.message and "figure 4.4" in res.message
    # independent: u = r + Fb u with Fb12 = -P12/P11, Fb21 = -P21/P22 without their (negative)
    # delays, as eq. 4.20's v() leaves them; solved per point with numpy
    w = np.logspace(-3, 2, 1000)
    s = 1j * w
    fb = np.zeros((w.size, 2, 2), complex)
    fb[:, 0, 1] = -fo(-18.9, 21, 0.5)(s) / fo(12.8, 16.7, 0.5)(s)
    fb[:, 1, 0] = -fo(6.6, 10.9, 0.5)(s) / fo(-19.4, 14.4, 0.5)(s)
    D = np.linalg.solve(np.eye(2) - fb, np.broadcast_to(np.eye(2), fb.shape))
    np.testing.assert_allclose(res(s), D, rtol=1e-12)
    Pn = np.array([[EX2_F[i][j](s) for j in range(2)] for i in range(2)]).transpose(2, 0, 1)
    PD = Pn @ D
    off = max(np.max(np.abs(PD[:, 0, 1])), np.max(np.abs(PD[:, 1, 0])))
    assert off > 1.0
    assert f"P(jw) D(jw)| = {off:.3g}" in res.message
    # the simplified decoupler it points to decouples the same process exactly
    simple = fracpp.decoupler(tf_matrix(EX2), "simplified")
    PDs = Pn @ simple(s)
    assert np.max(np.abs(PDs[:, 0, 1])) <= 1e-12 * np.max(np.abs(Pn))


def test_singular_process_is_reported():
    P = tf_matrix([["1/(s^0.5+1)", "2/(s^0.5+1)"], ["3/(2s^0.7+1)", "6/(2s^0.7+1)"]])
    s = 1j * np.logspace(-2, 2, 9)
    a, b = 1 / (s ** 0.5 + 1), 1 / (2 * s ** 0.7 + 1)
    Pn = np.array([[a, 2 * a], [3 * b, 6 * b]]).transpose(2, 0, 1)
    assert np.max(np.abs(np.linalg.det(Pn))) < 1e-12  # rank one at every s
    for method in ("simplified", "inverted"):
        res = fracpp.decoupler(P, method)
        assert not (res.proper or res.causal or res.exact)
        assert res.D is None and "singular" in res.message
        with pytest.raises(ValueError, match="no decoupler"):
            res(1j)


def test_names_and_shapes_are_validated():
    with pytest.raises(ValueError, match="inputs names must be unique, got \\['a', 'a'\\]"):
        tf_matrix([[1, 2]], inputs=["a", "a"])
    with pytest.raises(ValueError, match="outputs must have 1 names, got 0"):
        tf_matrix([[1, 2]], outputs=[])
    with pytest.raises(ValueError, match="1-D"):
        tf_matrix([[1]])._c.evaluate(np.ones((2, 2), complex))
    with pytest.raises(ValueError, match="omega must be a non-empty"):
        fracpp.rga(tf_matrix(EX2), omega=[])
    with pytest.raises(ValueError, match="method must be 'ideal', 'simplified' or 'inverted', got 'best'"):
        fracpp.decoupler(tf_matrix(EX2), "best")
    P = tf_matrix(EX2, inputs=["u1", "u2"], outputs=["y1", "y2"])
    assert P[["y2", "y1"], "u1"].output_names == ["y2", "y1"]
