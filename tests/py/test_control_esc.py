"""Extremum seeking (fracpp.control.SlidingModeEsc, SinusoidalEsc, run_esc) and the plasma
impedance-matching case of dissertation sec. 5.7, against references written here: the L network
from circuit laws in numpy, scipy's minimize_scalar, and numpy loops of the documented equations."""
import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar
from scipy.special import gamma

import fracpp.control as fc

W = 2 * np.pi * 13.56e6
VS2 = 8 * 50.0 * 1000.0  # |V_s|^2 for 1000 W forward into 50 Ohm (eq. 5.25)


def numpy_network(c_pf, zp, inductance=528e-9, rs=50.0):
    """Shunt C across the source, series L toward the plasma: Kirchhoff for the input impedance,
    eq. 5.23 for the load power and eq. 5.26 for the reflection."""
    z_branch = zp + 1j * W * inductance
    z_c = 1.0 / (1j * W * c_pf * 1e-12)
    z_in = z_branch * z_c / (z_branch + z_c)
    i_source = np.sqrt(VS2) / (rs + z_in)
    v_in = i_source * z_in
    i_plasma = v_in / z_branch
    p_load = 0.5 * np.abs(i_plasma) ** 2 * zp.real  # dissipated in the plasma's resistance
    gam = (z_in - rs) / (z_in + rs)
    return z_in, p_load, gam


@pytest.mark.parametrize("c_pf, zp", [(705.0, 5 - 30j), (400.0, 5 - 30j), (900.0, 4.2 - 27j), (650.0, 6.5 - 33j)])
def test_load_power_and_reflection_match_circuit_laws(c_pf, zp):
    opts = fc.PlasmaCaseOptions()
    z_in, p, gam = numpy_network(c_pf, zp)
    assert fc.matching_input_impedance(opts, c_pf, zp) == pytest.approx(z_in, rel=1e-12)
    assert fc.matching_load_power(opts, c_pf, zp) == pytest.approx(p, rel=1e-12)
    assert fc.matching_reflection(opts, c_pf, zp) == pytest.approx(gam, rel=1e-12, abs=1e-14)


def test_optimum_capacitance_for_the_nominal_plasma_matches_scipy():
    opts = fc.PlasmaCaseOptions()
    zp0 = fc.plasma_impedance(opts, 110.0, 300.0, 45.0)
    assert zp0 == pytest.approx(5 - 30j, abs=1e-12)
    ref = minimize_scalar(lambda c: -numpy_network(c, zp0)[1], bounds=(300.0, 1200.0), method="bounded",
                          options={"xatol": 1e-8})
    best = fc.optimal_capacitance(opts, zp0)
    assert best.capacitance == pytest.approx(ref.x, abs=1e-3)
    assert best.power == pytest.approx(-ref.fun, rel=1e-10)


def test_plasma_impedance_is_the_lrc_model_of_eq_5_22():
    opts = fc.PlasmaCaseOptions()
    c0 = 500e-12
    branch = 1.0 / (1.0 / (5 - 30j) - 1j * W * c0)
    lp0, nu0 = branch.imag / W, branch.real / (branch.imag / W)
    t, p, g = 125.0, 320.0, 41.0
    density = ((t + 273.15) / 383.15) ** 2 * (g / 45.0)
    lp, nu = lp0 / density, nu0 * p / 300.0
    zp = 1.0 / (1j * W * c0 + 1.0 / (1j * W * lp + nu * lp))
    assert fc.plasma_impedance(opts, t, p, g) == pytest.approx(zp, rel=1e-12)


def test_power_sweep_rows_are_recipes():
    c = np.arange(300.0, 1200.0, 10.0)
    recipes = np.array([[110.0, 300.0, 45.0], [110.0, 330.0, 50.0]])
    p = fc.plasma_power_sweep(c, recipes)
    assert p.shape == (2, c.size)
    opts = fc.PlasmaCaseOptions()
    zp = fc.plasma_impedance(opts, 110.0, 330.0, 50.0)
    np.testing.assert_allclose(p[1], numpy_network(c, zp)[1], rtol=1e-12)
    with pytest.raises(ValueError, match="recipes"):
        fc.plasma_power_sweep(c, np.ones((2, 2)))


def numpy_sinusoidal(h, dt, a, omega, omega_h, omega_l, k, u0, n):
    """The equations of SinusoidalEsc's documentation, written out."""
    ch, cl = 1 - np.exp(-omega_h * dt), 1 - np.exp(-omega_l * dt)
    w, zeta, theta, u = None, 0.0, u0, u0
    us, ys = [], []
    for i in range(n):
        y = h(u)
        us.append(u)
        ys.append(y)
        w = y if w is None else w
        eta = y - w
        w += ch * eta
        zeta += cl * (eta * np.sin(omega * i * dt) - zeta)
        theta += k * dt * zeta
        u = theta + a * np.sin(omega * (i + 1) * dt)
    return np.array(us), np.array(ys)


def test_sinusoidal_esc_on_a_quadratic_is_the_numpy_loop_and_finds_the_optimum():
    h = lambda u: 1.0 - (u - 2.0) ** 2  # noqa: E731
    par = dict(dt=0.01, a=0.1, omega=20.0, omega_h=1.0, omega_l=10.0, k=5.0, u0=0.0)
    esc = fc.SinusoidalEsc(**par)
    t, u, y = fc.run_esc(h, esc, 30.0)
    ref_u, ref_y = numpy_sinusoidal(h, n=3000, **par)
    np.testing.assert_allclose(u, ref_u, rtol=0, atol=1e-10)
    np.testing.assert_allclose(y, ref_y, rtol=0, atol=1e-10)
    np.testing.assert_allclose(t, np.arange(3000) * 0.01, rtol=1e-12)
    assert abs(esc.estimate - 2.0) < 0.01


def numpy_sliding_mode(h, dt, q, gamma0, gamma1, gamma2, k_r2, y_r0, k_min, alpha, alpha1, u0, n):
    """Eqs. 4.40-4.43 and 4.47 with I^(1-q) sgn(e) as the exact sum over held samples."""
    a = 1.0 - q
    signs = np.zeros(n)
    u, ynorm = u0, 0.0
    us = []
    for i in range(n):
        y = h(u)
        us.append(u)
        t = i * dt
        e = y - (k_r2 * t + y_r0)
        signs[i] = np.sign(e)
        j = np.arange(1, i + 1)
        frac = np.sum(signs[j] * ((t - (j - 1) * dt) ** a - (t - j * dt) ** a)) / gamma(a + 1)
        tau = gamma1 * e + gamma2 * frac
        ynorm = max(ynorm, abs(y))
        rho = (gamma1 * k_r2 + ynorm * np.exp(-alpha1 * t)) / k_min + alpha
        u = u + dt * rho * np.tanh(np.sin(np.pi * tau / gamma0))
    return np.array(us)


def test_sliding_mode_esc_is_the_numpy_loop_of_eqs_4_40_to_4_43():
    h = lambda u: 5.0 - (u - 3.0) ** 2  # noqa: E731
    par = dict(dt=0.01, q=0.6, gamma0=0.5, gamma1=1.0, gamma2=2.0, k_r2=1.0, y_r0=6.0, k_min=1.0, alpha=1.0,
               alpha1=1.0, u0=0.0)
    esc = fc.SlidingModeEsc(**par)
    r = fc.run_esc(h, esc, 10.0)
    ref = numpy_sliding_mode(h, n=1000, **par)
    # The compressed kernel (tol 1e-10) is the only difference; the switching amplifies it little
    # over 10 s.
    np.testing.assert_allclose(r.inputs, ref, rtol=0, atol=1e-6)


def test_sliding_mode_esc_finds_the_maximum_of_a_quadratic_map():
    for q in (0.5, 1.0):
        esc = fc.SlidingModeEsc(dt=1e-3, q=q, gamma0=0.5, gamma2=2.0, k_r2=1.0, y_r0=6.0)
        t, u, y = fc.run_esc(lambda u: 5.0 - (u - 3.0) ** 2, esc, 20.0)
        assert np.max(np.abs(u[t > 10.0] - 3.0)) < 0.5, q


def test_sliding_mode_esc_reaches_the_optimum_from_either_side():
    # The known maximum of h is at u = 3; starts 3 below and 3 above it. The sliding manifolds
    # tau = l gamma0 that attract depend on sgn(h'), so both sides must reach and stay.
    h = lambda u: 5.0 - (u - 3.0) ** 2  # noqa: E731
    for q in (0.5, 1.0):
        for u0 in (0.0, 6.0):
            esc = fc.SlidingModeEsc(dt=1e-3, q=q, gamma0=0.5, gamma2=2.0, k_r2=1.0, y_r0=6.0, u0=u0)
            t, u, y = fc.run_esc(h, esc, 20.0)
            assert abs(u[0] - 3.0) == 3.0
            assert np.max(np.abs(u[t > 12.0] - 3.0)) < 0.5, (q, u0)
            assert np.max(5.0 - y[t > 12.0]) < 0.25, (q, u0)


def test_live_source_with_dt_and_step():
    class Source:
        dt = 0.01

        def __init__(self):
            self.calls = 0

        def step(self, u):
            self.calls += 1
            return 1.0 - (u - 2.0) ** 2

    src = Source()
    esc = fc.SinusoidalEsc(dt=0.01, a=0.1, omega=20.0, omega_h=1.0, omega_l=10.0, k=5.0)
    r = fc.run_esc(src, esc, 5.0)
    assert r.success and src.calls == 500 and r.time.size == 500
    with pytest.raises(ValueError, match="dt"):
        fc.run_esc(src, fc.SinusoidalEsc(dt=0.02), 1.0)


def test_nan_process_gives_success_false():
    calls = []

    def h(u):
        calls.append(u)
        return math.nan if len(calls) > 20 else -u * u

    r = fc.run_esc(h, fc.SlidingModeEsc(dt=0.01, y_r0=1.0), 100.0)
    assert not r.success
    assert "not finite" in r.message
    assert r.outputs.size == 20 and len(calls) == 21


def test_bad_input_raises_value_error_naming_the_parameter():
    with pytest.raises(ValueError, match="q must be in"):
        fc.SlidingModeEsc(dt=0.01, q=0.0)
    with pytest.raises(ValueError, match="q must be in"):
        fc.SlidingModeEsc(dt=0.01, q=1.1)
    with pytest.raises(ValueError, match="gamma1"):
        fc.SlidingModeEsc(dt=0.01, gamma1=0.0)
    with pytest.raises(ValueError, match="k_min"):
        fc.SlidingModeEsc(dt=0.01, k_min=-1.0)
    with pytest.raises(ValueError, match="omega"):
        fc.SinusoidalEsc(dt=0.01, omega=400.0)
    with pytest.raises(ValueError, match="actuator_den"):
        fc.PlasmaCaseOptions(actuator_num=[0.0, 0.04, 0.0288], actuator_den=[1.0, -1.48, 1.2])
    with pytest.raises(ValueError, match="esc"):
        fc.run_esc(lambda u: u, "not a block", 1.0)


def test_plasma_closed_loop_result_is_consistent():
    opts = fc.PlasmaCaseOptions(seed=3)
    esc = fc.SlidingModeEsc(dt=opts.dt, y_r0=1100.0, u0=opts.c_initial, u_min=opts.c_min, u_max=opts.c_max)
    r = fc.run_plasma_esc(esc, 2.0, opts)
    assert r.success and r.time.size == 200
    np.testing.assert_allclose(r.load_power + r.reflected_power, 1000.0, rtol=1e-12)
    assert np.all(r.optimum_power >= r.load_power - 1e-9)
    # The live-source path gives the same samples as the one-crossing run.
    case = fc.PlasmaMatchingCase(opts)
    esc2 = fc.SlidingModeEsc(dt=opts.dt, y_r0=1100.0, u0=opts.c_initial, u_min=opts.c_min, u_max=opts.c_max)
    live = fc.run_esc(case, esc2, 2.0)
    np.testing.assert_allclose(live.outputs, r.load_power, rtol=1e-13)
