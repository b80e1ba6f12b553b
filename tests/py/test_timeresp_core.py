"""The responses as thin calls over the C++ engine: one crossing, bound results, one response class.
References are closed forms written out here with numpy and mpmath."""
import mpmath
import numpy as np
import pytest

import fracpp
from fracpp import _core


def lag_step(K, T, L, t):
    """Step response of K exp(-L s) / (T s + 1)."""
    return np.where(t >= L, K * (1 - np.exp(-(t - L) / T)), 0.0)


def lag_ramp(K, T, L, t):
    """Response of K exp(-L s) / (T s + 1) to u = t."""
    tau = np.maximum(t - L, 0.0)
    return np.where(t >= L, K * (tau - T + T * np.exp(-tau / T)), 0.0)


def test_fotf_and_matrix_reach_the_core_in_one_call(monkeypatch):
    calls = []
    original = _core.step_response

    def counting(*args, **kwargs):
        calls.append(args[0])
        return original(*args, **kwargs)

    monkeypatch.setattr(_core, "step_response", counting)
    t = np.linspace(0.0, 10.0, 101)
    r = fracpp.step_response(fracpp.tf("2*exp(-1.5*s)/(3*s + 1)"), t)
    assert len(calls) == 1 and isinstance(calls[0], _core.Fotf)
    np.testing.assert_allclose(r.outputs, lag_step(2.0, 3.0, 1.5, t), atol=1e-10, rtol=0)
    P = fracpp.tf_matrix([["2*exp(-1.5*s)/(3*s + 1)", "-exp(-0.5*s)/(s + 1)"],
                          ["0.5/(2*s + 1)", "4*exp(-2*s)/(5*s + 1)"]])
    r = fracpp.step_response(P, t)
    assert len(calls) == 2 and len(calls[1]) == 4
    assert r.outputs.shape == (2, 2, t.size) and r.success
    for (i, j), (K, T, L) in {(0, 0): (2, 3, 1.5), (0, 1): (-1, 1, 0.5), (1, 0): (0.5, 2, 0),
                              (1, 1): (4, 5, 2)}.items():
        np.testing.assert_allclose(r.outputs[i, j], lag_step(K, T, L, t), atol=1e-10, rtol=0)


def test_matrix_forced_ramp_matches_closed_form():
    P = fracpp.tf_matrix([["2*exp(-1.5*s)/(3*s + 1)", "-exp(-0.5*s)/(s + 1)"],
                          ["0.5/(2*s + 1)", "4*exp(-2*s)/(5*s + 1)"]])
    t = np.linspace(0.0, 10.0, 201)
    u = np.vstack([t, 0.5 * t])
    r = fracpp.forced_response(P, t, u)
    assert r.outputs.shape == (2, t.size) and r.error_estimate.shape == (2, t.size)
    np.testing.assert_allclose(r.outputs[0], lag_ramp(2, 3, 1.5, t) + 0.5 * lag_ramp(-1, 1, 0.5, t), atol=1e-8)
    np.testing.assert_allclose(r.outputs[1], lag_ramp(0.5, 2, 0, t) + 0.5 * lag_ramp(4, 5, 2, t), atol=1e-8)
    assert r.inputs is u
    with pytest.raises(ValueError, match="inputs must be finite"):
        fracpp.forced_response(P, t, np.full((2, t.size), np.nan))


def test_core_result_is_a_bound_read_only_class():
    g = fracpp.tf("1/(s^0.5 + 1)")
    r = _core.step_response(g._c, np.array([0.0, 1.0, 4.0]))
    assert isinstance(r, _core.TimeResponse) and r.kind == _core.ResponseKind.step
    assert (r.noutputs, r.ninputs, r.outputs.shape, r.method) == (1, 1, (1, 3), "nilt")
    with pytest.raises(AttributeError):
        r.success = False
    mpmath.mp.dps = 30
    exact = [0.0] + [float(1 - mpmath.exp(x) * mpmath.erfc(mpmath.sqrt(x))) for x in (1.0, 4.0)]
    np.testing.assert_allclose(r.outputs[0], exact, atol=1e-10)
    assert _core.step_response(g._c, np.array([0.0, 1.0]), "solver").error_estimate is None
    with pytest.raises(ValueError, match="sys must be a _core.Fotf or _core.FotfSum"):
        _core.step_response(3.0, np.array([1.0]))


def test_rational_method_tracks_the_closed_form():
    t = np.linspace(0.0, 5.0, 501)
    r = fracpp.step_response(fracpp.tf("1/(s^0.5 + 1)"), t, method="rational")
    assert r.method == "rational" and r.success, r.message
    mpmath.mp.dps = 30
    exact = [float(1 - mpmath.exp(x) * mpmath.erfc(mpmath.sqrt(x))) for x in t[100::100]]
    np.testing.assert_allclose(r.outputs[100::100], exact, atol=1e-2)


def test_one_response_class_for_transfer_functions_and_state_space():
    assert fracpp.StateSpaceResponse is fracpp.TimeResponse
    t = np.linspace(0.0, 3.0, 31)
    a = 0.6
    rs = fracpp.ss(a, [[-1.0]], [1.0], [1.0]).step_response(t)
    rt = fracpp.step_response(fracpp.tf("1/(s^0.6 + 1)"), t)
    assert type(rs) is type(rt) is fracpp.TimeResponse
    assert rs.x.shape == (1, 1, t.size) and rt.states is None and rs.t is rs.time and rs.y is rs.outputs
    mpmath.mp.dps = 30
    # 1 - E_a(-t^a), E_a by its power series at 30 digits (t^a <= 3^0.6 here)
    exact = [float(1 - mpmath.nsum(lambda k: (-mpmath.mpf(x) ** a) ** k / mpmath.gamma(a * k + 1), [0, mpmath.inf]))
             for x in t]
    np.testing.assert_allclose(rs.outputs, exact, atol=1e-9)
    np.testing.assert_allclose(rt.outputs, exact, atol=1e-9)


def test_from_tf_reduces_the_base_order_by_the_smallest_divisor():
    G = fracpp.tf("1/(s^5 + 1)")
    S = fracpp.tf2ss(G)
    assert S.alpha == pytest.approx(5 / 3, abs=1e-14) and S.nstates == 3
    s = np.array([0.3 + 0.1j, 1.2 - 2.0j, -0.7 + 1.5j])
    np.testing.assert_allclose(S(s)[0, 0], 1 / (s ** 5 + 1), rtol=1e-11)


class Lag:
    """K exp(-L s) / (T s + 1) that only evaluates (no num_terms): the callback path."""

    def __init__(self, K, T, L=0.0):
        self.K, self.T, self.delay = K, T, L

    def __call__(self, s):
        s = np.asarray(s, dtype=complex)
        return self.K / (self.T * s + 1) * np.exp(-self.delay * s)

    def without_delay(self):
        return Lag(self.K, self.T)


class Row:
    """A 1 x 2 MIMO object meeting the contract (noutputs, ninputs, sys[i, j])."""
    noutputs, ninputs = 1, 2

    def __init__(self, a, b):
        self.elements = (a, b)

    def __getitem__(self, ij):
        return self.elements[ij[1]]


def test_matrix_mixing_fracpp_and_callback_elements():
    t = np.linspace(0.0, 8.0, 81)
    sys = Row(fracpp.tf("2*exp(-1.5*s)/(3*s + 1)"), Lag(-1.0, 1.0, 0.5))
    r = fracpp.step_response(sys, t)
    assert r.outputs.shape == (1, 2, t.size)
    np.testing.assert_allclose(r.outputs[0, 0], lag_step(2, 3, 1.5, t), atol=1e-10)
    np.testing.assert_allclose(r.outputs[0, 1], lag_step(-1, 1, 0.5, t), atol=1e-8)
    f = fracpp.forced_response(sys, t, np.vstack([t, 0.5 * t]))
    assert f.outputs.shape == (1, t.size)
    np.testing.assert_allclose(f.outputs[0], lag_ramp(2, 3, 1.5, t) + 0.5 * lag_ramp(-1, 1, 0.5, t), atol=1e-7)
