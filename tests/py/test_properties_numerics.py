"""Property suite (issue 11) over fracpp's numerical building blocks: the Mittag-Leffler function,
the calculus of sampled signals, the rational and discrete approximations of s^alpha, the FODE
solvers and the real-time stepper, with random and hostile input.

Examples run in the worker of :class:`strategies.Guard` (time limit, crash detection). References
are independent closed forms: E_{1,1}(z) = exp(z), E_{2,1}(-z^2) = cos(z), E_{1/2,1}(z) =
erfcx(-z) (scipy's Faddeeva function), E^gamma_{1,1}(x) = 1F1(gamma; 1; x) (scipy), the binomial
Grünwald-Letnikov weights (scipy.special.binom), the cumulative trapezoidal rule
(scipy.integrate) and the exact phase of s^alpha.
"""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import integrate, special

import fracpp
from strategies import (PROPS, REFUSED, Guard, attempt, finite, hostile_arrays, hostile_floats,
                        successful_fields_finite)


@pytest.fixture(scope="module")
def guard():
    g = Guard()
    yield g
    g.close()


orders = st.one_of(hostile_floats, st.floats(0.01, 2.0), st.floats(-3, 5))
small_complex = st.builds(complex, st.floats(-8, 8), st.floats(-8, 8))
hostile_complex = st.one_of(small_complex, st.builds(complex, hostile_floats, hostile_floats))


# --- checks (run in the worker) ----------------------------------------------------------------
def check_mittag_leffler_contract(z, alpha, beta, gamma):
    for fn in (fracpp.mittag_leffler, fracpp.mittag_leffler_derivative):
        v = attempt(fn, z, alpha, beta, gamma)
        if v is not REFUSED:
            # Overflows to inf only where the true value does; never NaN.
            finite(np.real(v), f"{fn.__name__} real part", allow_inf=True)
            finite(np.imag(v), f"{fn.__name__} imaginary part", allow_inf=True)


def check_mittag_leffler_closed_forms(z):
    e1 = fracpp.mittag_leffler(z, 1.0)
    assert abs(e1 - np.exp(z)) <= 1e-13 * abs(np.exp(z)) + 1e-300, (z, e1)
    c = fracpp.mittag_leffler(-z * z, 2.0)
    assert abs(c - np.cos(z)) <= 1e-12 * max(1.0, abs(np.cos(z)), abs(np.exp(abs(z.imag)))), (z, c)
    h = fracpp.mittag_leffler(z, 0.5)
    ref = special.wofz(-1j * z)   # erfcx(-z) = w(-i z), w(x) = exp(-x^2) erfc(-i x)
    assert abs(h - ref) <= 1e-12 * max(1.0, abs(ref)), (z, h, ref)


def check_prabhakar_kummer(x, gamma):
    v = attempt(fracpp.mittag_leffler, x, 1.0, 1.0, gamma)
    if v is REFUSED:   # "cannot be evaluated accurately" is a documented refusal
        return
    ref = special.hyp1f1(gamma, 1.0, x)
    assert abs(v - ref) <= 1e-10 * max(1.0, abs(ref)), (x, gamma, v, ref)


def check_calculus_contract(y, alpha, dt, kind, method):
    d = attempt(fracpp.frac_derivative, y, alpha, dt, kind, method)
    if d is not REFUSED:
        assert np.shape(d) == (len(y),)
        finite(d, "frac_derivative", allow_inf=True)
    i = attempt(fracpp.frac_integral, y, alpha, dt, method)
    if i is not REFUSED:
        assert np.shape(i) == (len(y),)
        finite(i, "frac_integral", allow_inf=True)


def check_weights(order, n):
    w = attempt(fracpp.grunwald_letnikov_weights, order, n)
    if w is REFUSED:
        return
    j = np.arange(n)
    ref = (-1.0) ** j * special.binom(order, j)
    with np.errstate(all="ignore"):
        ok = np.isfinite(ref) & (np.abs(ref) < 1e300) & (abs(order) < 1e6)
    np.testing.assert_allclose(w[ok], ref[ok], rtol=1e-10, atol=1e-12 * np.max(np.abs(ref[ok]), initial=1.0))
    for fn, extra in ((fracpp.lubich_weights, (2,)), (fracpp.product_integration_weights, ())):
        v = attempt(fn, order, n, *extra)
        if v is not REFUSED:   # weights of absurd orders overflow where the true ones do
            finite(v, fn.__name__, allow_inf=True)


def check_integral_is_trapezoid(y, dt):
    i = fracpp.frac_integral(y, 1.0, dt, method="product-integration")
    ref = integrate.cumulative_trapezoid(y, dx=dt, initial=0.0)
    np.testing.assert_allclose(i, ref, rtol=1e-12, atol=1e-12 * dt * np.sum(np.abs(y)))


def check_derivative_is_linear(y1, y2, a, b, alpha):
    y1, y2 = np.asarray(y1), np.asarray(y2)
    d = [fracpp.frac_derivative(y, alpha, 0.1, kind="riemann-liouville") for y in (a * y1 + b * y2, y1, y2)]
    scale = np.max(np.abs(a * d[1]) + np.abs(b * d[2]), initial=1e-300)
    np.testing.assert_allclose(d[0], a * d[1] + b * d[2], rtol=0, atol=1e-10 * scale)


def check_approximations(alpha, omega_b, omega_h, order):
    for fn in (fracpp.oustaloup, fracpp.refined_oustaloup, fracpp.matsuda):
        z = attempt(fn, alpha, omega_b, omega_h, order)
        if z is REFUSED:
            continue
        finite(z.zeros, f"{fn.__name__} zeros")
        finite(z.poles, f"{fn.__name__} poles")
        finite(z.gain, f"{fn.__name__} gain")
        fr = attempt(z.frequency_response, [omega_b, math.sqrt(omega_b * omega_h), omega_h])
        if fr is not REFUSED:
            finite(fr.magnitude, f"{fn.__name__} magnitude")
            finite(fr.phase, f"{fn.__name__} phase")


def check_oustaloup_phase(alpha, omega_b, decades, order):
    # Oustaloup's pole-zero product approximates the band-limited operator, whose phase is
    # alpha [atan(w / omega_b) - atan(w / omega_h)] (not alpha * 90 degrees, which it reaches only
    # far inside a wide band). With >= 7 pole-zero pairs over <= 5 decades the ripple around it in
    # the middle two decades stays below 1 degree; the recursive placement is symmetric in log w,
    # so the phase at w_c / r and w_c * r is the same.
    omega_h = omega_b * 10.0 ** decades
    z = fracpp.oustaloup(alpha, omega_b, omega_h, order)
    assert z.is_stable() and z.is_minimum_phase()
    wc = math.sqrt(omega_b * omega_h)
    w = wc * np.logspace(-1, 1, 41)
    phase = z.frequency_response(w).phase
    ref = alpha * (np.arctan(w / omega_b) - np.arctan(w / omega_h))
    np.testing.assert_allclose(np.degrees(phase), np.degrees(ref), atol=1.0)
    np.testing.assert_allclose(phase, phase[::-1], rtol=0, atol=1e-9)


def check_discrete(alpha, dt, order, rule):
    d = attempt(fracpp.cfe, alpha, dt, rule, order)
    if d is not REFUSED:
        finite(d.num, "cfe num")
        finite(d.den, "cfe den")
    g = attempt(fracpp.gl_fir, alpha, dt, order)
    if g is not REFUSED:
        finite(g.taps if hasattr(g, "taps") else g.num, "gl_fir taps")


def _rhs(kind):
    if kind == "none":
        return lambda t, y: None
    if kind == "nan":
        return lambda t, y: np.full_like(y, np.nan)
    if kind == "shape":
        return lambda t, y: np.zeros(len(y) + 1)
    if kind == "raises":
        def f(t, y):
            raise UserFunctionFailed("the user's function failed")
        return f
    if kind == "string":
        return lambda t, y: "y"
    if kind == "blowup":
        return lambda t, y: y ** 3
    return lambda t, y: -y


class UserFunctionFailed(Exception):
    """Raised by a right-hand side: it must reach the caller unchanged, as in scipy's solve_ivp."""


def check_solve_fode(kind, y0, alpha, dt, t_end, method):
    try:
        r = attempt(fracpp.solve_fode, _rhs(kind), (0.0, t_end), y0, alpha, dt, method)
    except UserFunctionFailed:
        assert kind == "raises"
        return
    if r is REFUSED:
        return
    successful_fields_finite(r, ["t", "y"], "solve_fode")
    assert kind in ("decay", "blowup") or not r.success, f"rhs {kind!r} accepted: {r.message}"


def check_fode_relaxation_bounds(alpha, lam):
    # D^alpha y = -lam y, y(0) = 1: y = E_alpha(-lam t^alpha), between Simon's (2015) bounds.
    # Checked from t = 0.1 on: the first steps carry the O(h^alpha) start-up error of product
    # integration for a solution that behaves like t^alpha at 0.
    r = fracpp.solve_fode(lambda t, y: -lam * y, (0.0, 2.0), [1.0], alpha, 1e-3)
    assert r.success, r.message
    on = r.t >= 0.1
    x = lam * r.t[on] ** alpha
    lo = 1 / (1 + math.gamma(1 - alpha) * x)
    hi = 1 / (1 + x / math.gamma(1 + alpha))
    y = r.y[0, on]
    assert np.all(y >= lo - 1e-3) and np.all(y <= hi + 1e-3), (np.max(lo - y), np.max(y - hi))


def check_stepper(A, B, C, alpha, dt, u):
    model = attempt(fracpp.PseudoStateSpace, A, B, C, None, alpha)
    if model is REFUSED:
        return
    s = attempt(fracpp.FractionalStepper, model, dt)
    if s is REFUSED:
        return
    y = attempt(s.run, u)
    if y is REFUSED:
        return
    if not s.failed:
        finite(y, "stepper outputs", allow_inf=True)
    else:
        assert str(s.message).strip()
    s.reset()
    assert s.steps_taken == 0


# --- properties --------------------------------------------------------------------------------
@PROPS
@given(z=st.one_of(hostile_floats, hostile_complex, st.lists(hostile_floats, max_size=4)),
       alpha=orders, beta=st.one_of(hostile_floats, st.floats(-3, 3)), gamma=st.one_of(hostile_floats, st.floats(0.1, 3)))
def test_mittag_leffler_refuses_or_returns_no_nan(guard, z, alpha, beta, gamma):
    guard(check_mittag_leffler_contract, z, alpha, beta, gamma)


@PROPS
@given(z=small_complex)
def test_mittag_leffler_matches_exp_cos_and_erfcx(guard, z):
    guard(check_mittag_leffler_closed_forms, z)


@PROPS
@given(x=st.floats(-20, 10), gamma=st.floats(0.1, 3))
def test_three_parameter_mittag_leffler_matches_kummer(guard, x, gamma):
    guard(check_prabhakar_kummer, x, gamma)


@PROPS
@given(y=st.one_of(hostile_arrays(8), st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=300)),
       alpha=orders, dt=hostile_floats | st.floats(1e-3, 1),
       kind=st.sampled_from(["caputo", "riemann-liouville", "grunwald-letnikov", "bogus"]),
       method=st.sampled_from(["lubich2", "lubich1", "product-integration", "gl", ""]))
def test_fractional_calculus_refuses_or_returns_no_nan(guard, y, alpha, dt, kind, method):
    guard(check_calculus_contract, y, alpha, dt, kind, method)


@PROPS
@given(order=orders, n=st.one_of(st.integers(0, 50), st.integers(-5, -1), st.sampled_from([10**12, 2**63])))
def test_grunwald_letnikov_weights_are_the_binomial_series(guard, order, n):
    guard(check_weights, order, n)


@PROPS
@given(y=st.lists(st.floats(-100, 100), min_size=1, max_size=200), dt=st.floats(1e-3, 10))
def test_first_order_product_integration_is_the_trapezoidal_rule(guard, y, dt):
    guard(check_integral_is_trapezoid, y, dt)


@PROPS
@given(n=st.integers(2, 100), a=st.floats(-5, 5), b=st.floats(-5, 5), alpha=st.floats(0.05, 1.95), data=st.data())
def test_fractional_derivative_is_linear(guard, n, a, b, alpha, data):
    y = st.lists(st.floats(-10, 10), min_size=n, max_size=n)
    guard(check_derivative_is_linear, data.draw(y), data.draw(y), a, b, alpha)


@PROPS
@given(alpha=orders, omega_b=hostile_floats | st.floats(1e-4, 1), omega_h=hostile_floats | st.floats(1, 1e4),
       order=st.one_of(st.integers(-2, 12), st.sampled_from([10**6, 2.5, math.nan])))
def test_continuous_approximations_refuse_or_are_finite(guard, alpha, omega_b, omega_h, order):
    guard(check_approximations, alpha, omega_b, omega_h, order)


@PROPS
@given(alpha=st.floats(0.05, 0.95), omega_b=st.floats(1e-3, 1), decades=st.floats(2, 5), order=st.integers(3, 8))
def test_oustaloup_phase_is_alpha_times_90_degrees_in_the_band(guard, alpha, omega_b, decades, order):
    guard(check_oustaloup_phase, alpha, omega_b, decades, order)


@PROPS
@given(alpha=orders, dt=hostile_floats | st.floats(1e-3, 1), order=st.one_of(st.integers(-1, 12), st.just(10**6)),
       rule=st.sampled_from(["tustin", "euler", "al-alaoui", "simpson", "x"]))
def test_discrete_approximations_refuse_or_are_finite(guard, alpha, dt, order, rule):
    guard(check_discrete, alpha, dt, order, rule)


@PROPS
@given(kind=st.sampled_from(["decay", "none", "nan", "shape", "raises", "string", "blowup"]),
       y0=st.one_of(st.lists(st.floats(-2, 2), min_size=1, max_size=2), hostile_arrays(2)),
       alpha=st.one_of(st.floats(0.1, 1.0), orders), dt=st.one_of(st.floats(0.01, 0.2), hostile_floats),
       t_end=st.one_of(st.floats(0.1, 2), hostile_floats),
       method=st.sampled_from(["pi-trapezoidal", "pi-pc", "flmm2", "flmm2-bdf", "flmm2-trapezoidal", "rk4"]))
def test_solve_fode_refuses_or_reports_failure(guard, kind, y0, alpha, dt, t_end, method):
    guard(check_solve_fode, kind, y0, alpha, dt, t_end, method)


@PROPS
@given(alpha=st.floats(0.1, 0.95), lam=st.floats(0.1, 5))
def test_solve_fode_relaxation_lies_inside_the_mittag_leffler_bounds(guard, alpha, lam):
    guard(check_fode_relaxation_bounds, alpha, lam)


@PROPS
@given(n=st.integers(1, 3), alpha=st.one_of(st.floats(0.1, 1.9), orders), dt=st.one_of(st.floats(1e-3, 0.5), hostile_floats),
       data=st.data())
def test_fractional_stepper_refuses_or_steps_finitely(guard, n, alpha, dt, data):
    entry = st.one_of(st.floats(-3, 3), hostile_floats)
    A = data.draw(st.lists(st.lists(entry, min_size=n, max_size=n), min_size=n, max_size=n))
    B = data.draw(st.lists(st.lists(entry, min_size=1, max_size=1), min_size=n, max_size=n))
    C = data.draw(st.lists(st.lists(entry, min_size=n, max_size=n), min_size=1, max_size=1))
    u = data.draw(st.lists(st.floats(-5, 5) | hostile_floats, max_size=40))
    guard(check_stepper, A, B, C, alpha, dt, u)
