"""identify_mimo: channel-by-channel identification of a simulated 2x2 FO process whose true
elements are known (the reference), its RGA against the 2x2 closed form
lambda11 = 1 / (1 - G12 G21 / (G11 G22)), and the failure reporting."""
import numpy as np
import pytest

import fracpp
from fracpp.identify import ElementIdentification, identify_mimo
from fracpp.identify.mimo import fopdt_parameters

# Example 1 of section 5.4.1 (the Peltier-like FO process) with dead times added.
TRUE = {(0, 0): (1.2, 2.0, 0.5, 0.6), (0, 1): (0.6, 3.0, 0.7, 1.0),
        (1, 0): (0.5, 1.0, 0.8, 0.8), (1, 1): (1.5, 3.0, 0.6, 0.5)}


def fopdt(K, T, alpha, L):
    return fracpp.Fotf([K], [0.0], [T, 1.0], [alpha, 0.0], delay=L)


P = fracpp.tf_matrix([[fopdt(*TRUE[0, 0]), fopdt(*TRUE[0, 1])],
                      [fopdt(*TRUE[1, 0]), fopdt(*TRUE[1, 1])]])


def lambda11(G):
    return 1.0 / (1.0 - G[0][1] * G[1][0] / (G[0][0] * G[1][1]))


def test_fopdt_parameters_read_back():
    assert fopdt_parameters(fopdt(1.2, 2.0, 0.5, 0.6)) == pytest.approx(
        {"K": 1.2, "T": 2.0, "alpha": 0.5, "L": 0.6})
    assert fopdt_parameters(fracpp.tf("1/(s^2+s+1)")) is None


def test_assembly_rga_and_pairing_from_element_results():
    seen = []

    def exact(source, i, j):
        seen.append((i, j))
        return ElementIdentification(i, j, True, "exact", source)

    r = identify_mimo(P, experiment=exact, omega=[0.01, 0.1, 1.0])
    assert r.success, r.message
    assert seen == [(0, 0), (0, 1), (1, 0), (1, 1)]  # one element (input, output pair) at a time
    K = [[TRUE[i, j][0] for j in range(2)] for i in range(2)]
    l11 = lambda11(K)
    assert r.static_rga == pytest.approx(np.array([[l11, 1 - l11], [1 - l11, l11]]), rel=1e-12)
    for k, w in enumerate([0.01, 0.1, 1.0]):
        G = [[P[i, j](1j * w) for j in range(2)] for i in range(2)]
        assert r.frequency_rga[0, 0, k] == pytest.approx(lambda11(G), rel=1e-10)
        assert r.frequency_rga[0, 1, k] == pytest.approx(1 - lambda11(G), rel=1e-10)
    # lambda11 = 1 / (1 - 0.3 / 1.8) = 1.2 > 0: diagonal pairing
    assert l11 == pytest.approx(1.2)
    assert r.pairing.pairs == [(0, 0), (1, 1)]
    assert [row[2:6] for row in r.table()][0] == pytest.approx(list(TRUE[0, 0]))


def test_a_failing_element_is_reported_not_raised():
    def flaky(source, i, j):
        if (i, j) == (1, 0):
            return ElementIdentification(i, j, False, "no sustained oscillation")
        return ElementIdentification(i, j, True, "ok", source)

    r = identify_mimo(P, experiment=flaky)
    assert not r.success and r.model is None
    assert "P[y1, u1]: no sustained oscillation" in r.message
    assert r.elements[0][0].success and not r.elements[1][0].success


def test_non_square_selection_gets_the_non_square_rga():
    r = identify_mimo(P, experiment=lambda s, i, j: ElementIdentification(i, j, True, "", s),
                      outputs=[0])
    assert r.success and r.model.shape == (1, 2)
    # one output, two inputs: G .* (G^+)^T with G^+ = G^T / |G|^2, so lambda_j = g_j^2 / |G|^2
    g = np.array([P[0, 0].dcgain(), P[0, 1].dcgain()]).reshape(1, 2)
    np.testing.assert_allclose(r.static_rga, g ** 2 / np.sum(g ** 2), rtol=1e-12)
    j = int(np.argmax(np.abs(g)))
    assert r.pairing.pairs == [(0, j)] and "inputs" in r.pairing.message


@pytest.mark.parametrize("kw, word", [(dict(inputs=[2]), "inputs"), (dict(outputs=[-1]), "outputs"),
                                      (dict(experiment="pso"), "experiment"),
                                      (dict(experiment=lambda s, i, j: None, amplitude=2), "options")])
def test_bad_arguments(kw, word):
    with pytest.raises(ValueError, match=word):
        identify_mimo(P, **kw)


def test_process_must_be_a_matrix_or_board():
    with pytest.raises(ValueError, match="process"):
        identify_mimo([[1.0]])


# A Peltier-like 2x2 FO process (the gains of eq. 5.13 scaled to 1/100 counts, negative: cooling)
# with dead times; identified by relay tests through identify_mimo's default route.
PELTIER = {(0, 0): (-1.8, 6.73, 0.9, 0.5), (0, 1): (-0.8, 6.91, 0.8, 0.8),
           (1, 0): (-0.7, 6.86, 0.7, 0.9), (1, 1): (-1.9, 6.68, 0.9, 0.6)}
P2 = fracpp.tf_matrix([[fopdt(*PELTIER[0, 0]), fopdt(*PELTIER[0, 1])],
                       [fopdt(*PELTIER[1, 0]), fopdt(*PELTIER[1, 1])]])


@pytest.fixture(scope="module")
def relay_identification():
    return identify_mimo(P2, amplitude=1.0, alpha=0.5, dt=0.02, t_max=3000, settle_periods=4,
                         min_periods=6, refine=True, omega=[0.05, 0.5, 2.0])


def test_relay_route_recovers_every_element(relay_identification):
    r = relay_identification
    assert r.success, r.message
    for row in r.elements:
        for e in row:
            K, T, alpha, L = PELTIER[e.output, e.input]
            p = e.parameters
            assert p["K"] == pytest.approx(K, rel=0.03), (e.output, e.input)
            assert p["T"] == pytest.approx(T, rel=0.03), (e.output, e.input)
            assert p["alpha"] == pytest.approx(alpha, abs=0.005), (e.output, e.input)
            assert p["L"] == pytest.approx(L, rel=0.005), (e.output, e.input)
            # biased relay (K), a relay and the FO-integrator relay (two frequency points)
            kinds = [x.relay.kind for x in e.experiments[:3]]
            assert kinds == ["biased", "ideal", "fo_integrator"]
            # the measured points are the true element's response there (exact harmonics)
            true = fopdt(K, T, alpha, L)
            for x in e.experiments[1:3]:
                g = true(1j * x.omega)
                assert abs(x.G) == pytest.approx(abs(g), rel=0.01)
                assert np.degrees(np.angle(x.G / g)) == pytest.approx(0.0, abs=1.0)


def test_relay_route_rga_against_the_true_elements(relay_identification):
    r = relay_identification
    K = [[PELTIER[i, j][0] for j in range(2)] for i in range(2)]
    assert r.static_rga[0, 0] == pytest.approx(lambda11(K), rel=0.03)
    for k, w in enumerate([0.05, 0.5, 2.0]):
        G = [[P2[i, j](1j * w) for j in range(2)] for i in range(2)]
        assert abs(r.frequency_rga[0, 0, k] - lambda11(G)) <= 0.03 * abs(lambda11(G))
    assert r.pairing.pairs == [(0, 0), (1, 1)]
