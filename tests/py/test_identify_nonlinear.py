"""Nonlinear processes: gains of a quadratic map against their closed forms, eq. 3.83, PRBS
properties, the chuck heater against the erfc closed form, Hammerstein fits."""
import numpy as np
import pytest
from scipy.special import erfcx

from fracpp import identify

C0, C1, C2 = -10.0, 3.6, -0.016  # the chuck heater's static map: y = (-0.016 u + 3.6) u - 10


def quad(u):
    return C0 + C1 * u + C2 * u ** 2


def test_quadratic_map_gains_match_closed_forms():
    u = np.linspace(0.0, 100.0, 11)
    g = identify.nonlinear_gains(u, quad(u))
    ul, uh = u[0], u[-1]
    np.testing.assert_allclose(g.relative[:-1], C1 + C2 * (u[:-1] + u[1:]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(g.absolute[1:], C1 + C2 * (u[1:] + ul), rtol=0, atol=1e-12)
    np.testing.assert_allclose(g.potential[:-1], C1 + C2 * (u[:-1] + uh), rtol=0, atol=1e-12)
    # eq. 3.83
    assert g.absolute[0] == g.relative[0]
    assert g.potential[-1] == g.relative[-1]
    assert g.absolute[-1] == pytest.approx(g.potential[0], abs=1e-14)
    # Look-ups by input and by output.
    assert g.absolute_gain(15.0) == pytest.approx(0.5 * (g.absolute[1] + g.absolute[2]))
    assert g.relative_gain(y=quad(30.0)) == pytest.approx(g.relative[3])
    assert g.potential_gain(u=[10.0, 20.0]) == pytest.approx(g.potential[1:3])
    assert g.static_output(35.0) == pytest.approx(0.5 * (quad(30.0) + quad(40.0)))
    with pytest.raises(ValueError, match="exactly one"):
        g.relative_gain(u=1.0, y=2.0)
    # The limits in eq. 3.83 with the derivative T'(u) = C1 + 2 C2 u as the step shrinks.
    uf = np.linspace(0.0, 100.0, 2001)
    gf = identify.nonlinear_gains(uf, quad(uf))
    assert gf.absolute[1] == pytest.approx(C1 + 2 * C2 * ul, abs=1e-3)
    assert gf.relative[-2] == pytest.approx(C1 + 2 * C2 * uh, abs=1e-3)
    with pytest.raises(ValueError, match="increasing"):
        identify.nonlinear_gains([0.0, 0.0, 1.0], [1.0, 2.0, 3.0])


def test_non_monotone_outputs_need_input_lookup():
    g = identify.nonlinear_gains([0.0, 1.0, 2.0], [0.0, 1.0, 0.5])
    with pytest.raises(ValueError, match="monotone"):
        g.relative_gain(y=0.7)
    # K_r(u_i) is the slope of the segment starting at u_i; the last entry repeats (eq. 3.83).
    assert g.relative_gain(u=0.5) == pytest.approx(0.5 * (1.0 + -0.5))
    assert g.relative_gain(u=1.5) == pytest.approx(-0.5)


@pytest.mark.parametrize("n_bits", [3, 5, 7, 10])
def test_prbs_is_maximal_length(n_bits):
    N = 2 ** n_bits - 1
    s = identify.prbs(n_bits, periods=3)
    assert s.size == 3 * N
    np.testing.assert_array_equal(s[:N], s[N:2 * N])
    assert np.sum(s[:N] > 0) == 2 ** (n_bits - 1)
    # Circular autocorrelation N at lag 0, -1 at every other lag; no shorter period.
    x = s[:N]
    r = np.array([np.dot(x, np.roll(x, k)) for k in range(N)])
    assert r[0] == N and np.all(r[1:] == -1)
    held = identify.prbs(n_bits, hold=4, amplitude=2.0, offset=50.0)
    np.testing.assert_array_equal(held, 50.0 + 2.0 * np.repeat(x, 4))


def test_input_types_of_figure_3_13():
    np.testing.assert_array_equal(identify.stair_input(0, 30, 3, 2), [0, 0, 10, 10, 20, 20, 30, 30])
    d = identify.figure_3_13_inputs(0.0, 30.0, 3, 1)
    np.testing.assert_array_equal(d["relative"], [0, 10, 20, 30])
    np.testing.assert_array_equal(d["absolute"], [0, 10, 0, 20, 0, 30, 0])
    np.testing.assert_array_equal(d["potential"], [0, 30, 10, 30, 20, 30])
    with pytest.raises(ValueError, match="kind"):
        identify.gain_input("slope", 0, 1, 2, 1)
    with pytest.raises(ValueError, match="hold"):
        identify.stair_input(0, 1, 2, 0)
    with pytest.raises(ValueError, match="n_bits"):
        identify.prbs(30)


def test_chuck_heater_matches_erfc_closed_form():
    # Step 0 -> u from rest: x = P (1 - E_{1/2}(-sqrt(t)/21)), E_{1/2}(-z) = erfcx(z).
    h = identify.chuck_heater(dt=2.0)
    assert h.output == -10.0
    u = 60.0
    P = (-0.016 * u + 3.6) * u
    y = h.run(np.full(3000, u))
    t = 2.0 * np.arange(1, 3001)
    ref = P * (1 - erfcx(np.sqrt(t) / 21.0)) - 10.0
    assert np.max(np.abs(y - ref)) < 0.005 * P
    assert h.time == pytest.approx(6000.0)
    assert h.static_output(u) == pytest.approx(quad(u))
    assert h.power(150.0) == pytest.approx(180.0)
    assert identify.chuck_heater(power_limits=(0.0, 100.0)).power(60.0) == 100.0
    h.reset(50.0)
    assert h.output == pytest.approx(quad(50.0))
    assert h.step(50.0) == pytest.approx(quad(50.0))  # starts at the steady state of u0


def test_stair_experiment_reports_unsettled_levels():
    h = identify.chuck_heater(dt=5.0)
    res = identify.stair_experiment(h, 0.0, 100.0, 5, hold_time=1000.0)
    # D^0.5 settles like t^-1/2: 1000 s per level is far from steady state.
    assert not res.success and "not settled" in res.message
    assert res.levels["u"].size == 6 and res.gains is not None
    # A static process (y = quad(u) at once) settles immediately.

    class Static:
        dt = 1.0

        def step(self, u):
            return quad(u)

    res = identify.stair_experiment(Static(), 0.0, 100.0, 4, hold_time=5.0, kind="absolute")
    assert res.success, res.message
    np.testing.assert_allclose(res.levels["y"], quad(np.linspace(0, 100, 5)))
    np.testing.assert_allclose(res.gains.absolute[1:], C1 + C2 * np.linspace(25, 100, 4))
    with pytest.raises(ValueError, match="dt"):
        identify.stair_experiment(object(), 0, 1, 2, 1.0)


def test_hammerstein_fit_recovers_the_chuck_heater():
    dt = 10.0
    u = identify.stair_input(0.0, 100.0, 5, 250)  # 6 levels, 2500 s each (unsettled)
    h = identify.chuck_heater(dt=dt)
    y = np.r_[h.output, h.run(u[:-1])]  # y[n] at t_n; u[n] held on [t_n, t_n+1)
    t = dt * np.arange(u.size)
    fit = identify.fit_hammerstein(t, u, y, alpha_grid=np.arange(0.3, 0.95, 0.1))
    assert fit.success, fit.message
    m = fit.model
    assert m.alpha == pytest.approx(0.5, abs=0.02)
    assert m.T == pytest.approx(21.0, rel=0.05)
    # The static map at the nodes is the true one although no level settled.
    np.testing.assert_allclose(m.y_nodes, quad(m.u_nodes), atol=0.01 * 200)
    np.testing.assert_allclose(m.gains.absolute[1:], C1 + C2 * m.u_nodes[1:], atol=0.02)
    # Validation on a different input: a PRBS around mid range.
    uv = identify.prbs(5, hold=30, amplitude=20.0, offset=50.0)
    hv = identify.chuck_heater(dt=dt, u0=uv[0])
    yv = np.r_[hv.output, hv.run(uv[:-1])]
    ym = m.simulate(uv, dt)
    assert np.max(np.abs(ym - yv)) < 0.02 * np.ptp(yv) + 0.5
    assert "HammersteinModel" in repr(m)


def test_hammerstein_bad_arguments():
    t = np.arange(50.0)
    with pytest.raises(ValueError, match="uniformly"):
        identify.fit_hammerstein(np.r_[t[:-1], 60.0], np.zeros(50), np.zeros(50))
    with pytest.raises(ValueError, match="distinct"):
        identify.fit_hammerstein(t, np.zeros(50), np.zeros(50))
    with pytest.raises(ValueError, match="L_max"):
        identify.fit_hammerstein(t, np.arange(50.0) % 2, np.zeros(50), L_max=-1.0)
