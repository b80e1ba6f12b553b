"""Python API of the calculus area against closed forms, mpmath and integer-order tools."""
from math import gamma

import mpmath
import numpy as np
import pytest
from scipy.integrate import cumulative_trapezoid

import fracpp

H = 0.01
T = np.arange(501) * H  # dissertation table 2.5 grid: h = 0.01 on [0, 5]


def test_table25_half_derivative_of_3t():
    exact = 3 * gamma(2) / gamma(1.5) * np.sqrt(T)
    err = np.abs(fracpp.frac_derivative(3 * T, 0.5, H) - exact).sum()
    assert err <= 1e-10
    # The literal G-L sum reproduces the published glfdiff figure 1.82.
    gl = fracpp.frac_derivative(3 * T, 0.5, H, kind="grunwald-letnikov", method="gl")
    assert np.abs(gl - exact).sum() == pytest.approx(1.82, abs=0.01)


def test_table25_three_quarter_integral_of_sqrt():
    exact = gamma(1.5) / gamma(2.25) * T**1.25
    assert np.abs(fracpp.frac_integral(np.sqrt(T), 0.75, H) - exact).sum() <= 1e-6
    # Product integration (piecewise-linear, like FIT) lands on the published FIT figure 0.0743.
    pi = fracpp.frac_integral(np.sqrt(T), 0.75, H, method="product-integration")
    assert np.abs(pi - exact).sum() == pytest.approx(0.0743, abs=5e-4)


def _mp_rl(f, order, t):
    """mpmath's own Riemann-Liouville operator (differint) at 30 digits."""
    with mpmath.workdps(30):
        return float(mpmath.differint(f, t, order, 0))


@pytest.mark.parametrize("order", [-0.75, -0.3, 0.3, 0.8, 1.4])
def test_rl_operators_match_mpmath(order):
    f_np = lambda t: np.exp(-t) * np.cos(2 * t) + 1.0  # noqa: E731
    f_mp = lambda t: mpmath.exp(-t) * mpmath.cos(2 * t) + 1  # noqa: E731
    dt = 1e-3
    t = np.arange(2001) * dt
    if order < 0:
        r = fracpp.frac_integral(f_np(t), -order, dt)
    else:
        r = fracpp.frac_derivative(f_np(t), order, dt, kind="riemann-liouville")
    for k in (250, 1000, 2000):
        assert r[k] == pytest.approx(_mp_rl(f_mp, order, t[k]), rel=2e-5, abs=2e-5), k


def test_caputo_matches_mpmath_quadrature():
    # Caputo D^a sin t = 1/Gamma(1-a) int_0^t cos(s) (t-s)^-a ds
    a, dt = 0.4, 1e-3
    t = np.arange(1501) * dt
    r = fracpp.frac_derivative(np.sin(t), a, dt)  # default kind = caputo, y(0) from y[0]
    for k in (300, 1500):
        tk = mpmath.mpf(t[k])
        ref = mpmath.quad(lambda s: mpmath.cos(s) * (tk - s) ** (-a), [0, tk]) / mpmath.gamma(1 - a)
        assert r[k] == pytest.approx(float(ref), rel=1e-6)


def test_caputo_and_rl_differ_by_the_initial_value_term():
    a, dt = 0.6, 1e-3
    t = np.arange(1001) * dt
    y = 2.0 + np.sin(t)
    rl = fracpp.frac_derivative(y, a, dt, kind="riemann-liouville")
    diff = rl - fracpp.frac_derivative(y, a, dt)
    np.testing.assert_allclose(diff[1:], 2.0 * t[1:] ** -a / gamma(1 - a), rtol=1e-9)


def test_caputo_order_above_one_uses_initial_values():
    dt = 1e-3
    t = np.arange(1001) * dt
    y = 1 + 2 * t + t**3
    d = fracpp.frac_derivative(y, 1.5, dt, initial=[1.0, 2.0])
    np.testing.assert_allclose(d[200:], 6 * t[200:] ** 1.5 / gamma(2.5), rtol=1e-5)


@pytest.mark.parametrize("method,order", [("gl", 1), ("lubich1", 1), ("product-integration", 2),
                                          ("lubich2", 2)])
def test_observed_convergence_order_integral(method, order):
    f = lambda t: np.cos(t)  # noqa: E731
    ref = _mp_rl(mpmath.cos, -0.5, 1.0)
    errs = []
    for n in (400, 800):  # the Lubich methods reach their asymptotic order from above ~200 steps
        t = np.linspace(0.0, 1.0, n + 1)
        errs.append(abs(fracpp.frac_integral(f(t), 0.5, 1.0 / n, method=method)[-1] - ref))
    assert np.log2(errs[0] / errs[1]) == pytest.approx(order, abs=0.15)


def test_sqrt_start_keeps_order_two():
    # y = t^0.5 exp(-t): the starting weights restore order 2 for the derivative of order 0.3.
    ref = _mp_rl(lambda s: mpmath.sqrt(s) * mpmath.exp(-s), 0.3, 1.0)
    errs = []
    for n in (100, 200, 400):
        t = np.linspace(0.0, 1.0, n + 1)
        d = fracpp.frac_derivative(np.sqrt(t) * np.exp(-t), 0.3, 1.0 / n, kind="riemann-liouville")
        errs.append(abs(d[-1] - ref))
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all(np.abs(orders - 2) < 0.2), orders


def test_alpha_one_limits_match_numpy_scipy_and_control():
    import control
    dt = 0.05
    t = np.arange(201) * dt
    lin = 1.5 - 2.0 * t
    d = fracpp.frac_derivative(lin, 1.0, dt, kind="riemann-liouville")
    np.testing.assert_allclose(d[1:], np.gradient(lin, dt)[1:], atol=1e-11)
    rng = np.random.default_rng(1)
    y = rng.standard_normal(t.size)
    trap = cumulative_trapezoid(y, dx=dt, initial=0.0)
    np.testing.assert_allclose(fracpp.frac_integral(y, 1.0, dt, method="product-integration"),
                               trap, atol=1e-12)
    # python-control: the integrator 1/s driven by the piecewise-linear input.
    resp = control.forced_response(control.tf([1.0], [1.0, 0.0]), T=t, U=y)
    np.testing.assert_allclose(fracpp.frac_integral(y, 1.0, dt, method="product-integration"),
                               np.ravel(resp.outputs), atol=1e-10)
    np.testing.assert_allclose(fracpp.frac_integral(lin, 1.0, dt),
                               cumulative_trapezoid(lin, dx=dt, initial=0.0), atol=1e-11)


def test_short_memory_error_within_podlubny_bound():
    a, dt, L = 0.5, 0.01, 1.0
    t = np.arange(1001) * dt
    y = np.cos(3 * t)
    full = fracpp.frac_derivative(y, a, dt, kind="riemann-liouville")
    short = fracpp.frac_derivative(y, a, dt, kind="riemann-liouville", memory=L)
    gap = np.abs(full - short)
    assert gap.max() <= 1.0 * L**-a / abs(gamma(1 - a))
    assert gap[:101].max() < 1e-12 and gap.max() > 1e-4


def test_causal_convolution_matches_numpy():
    rng = np.random.default_rng(0)
    for n in (1, 50, 129, 5000):
        w, y = rng.standard_normal(n), rng.standard_normal(n)
        np.testing.assert_allclose(fracpp.causal_convolution(w, y), np.convolve(w, y)[:n],
                                   atol=1e-10)


def test_weights_against_closed_forms():
    from scipy.special import binom
    j = np.arange(30)
    np.testing.assert_allclose(fracpp.grunwald_letnikov_weights(0.7, 30),
                               (-1.0) ** j * binom(0.7, j), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(fracpp.lubich_weights(1.0, 4, 2), [1.5, -2.0, 0.5, 0.0], atol=1e-15)
    np.testing.assert_allclose(fracpp.lubich_weights(0.7, 30, 1),
                               fracpp.grunwald_letnikov_weights(0.7, 30), rtol=1e-14)


def test_shapes_and_dtypes():
    out = fracpp.frac_integral([0, 1, 2, 3], 0.5, 1)  # ints in, float64 out
    assert out.dtype == np.float64 and out.shape == (4,)
    assert fracpp.frac_derivative(np.ones(1), 0.5, 0.1).shape == (1,)
    view = np.arange(20.0)[::2]  # non-contiguous input
    np.testing.assert_allclose(fracpp.frac_integral(view, 0.5, 0.1),
                               fracpp.frac_integral(view.copy(), 0.5, 0.1))


@pytest.mark.parametrize("call,match", [
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.0), r"dt must be > 0, got 0"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, float("inf")), r"dt must be finite"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.0, 0.1), r"alpha must be in \(0, 4\], got 0"),
    (lambda: fracpp.frac_derivative(np.ones(5), 2.5, 0.1, method="product-integration"),
     r"alpha must be in \(0, 2\), got 2.5"),
    (lambda: fracpp.frac_integral(np.ones(5), -0.5, 0.1), r"alpha must be in \(0, 10\]"),
    (lambda: fracpp.frac_integral(np.ones(5), float("nan"), 0.1), r"alpha must be finite"),
    (lambda: fracpp.frac_integral([], 0.5, 0.1), r"y must not be empty"),
    (lambda: fracpp.frac_integral([1.0, np.nan], 0.5, 0.1), r"y must be finite, element 1"),
    (lambda: fracpp.frac_integral(np.ones((3, 3)), 0.5, 0.1), r"y must be a 1-D array"),
    (lambda: fracpp.frac_integral(np.ones(3) + 1j, 0.5, 0.1), r"y must be real"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.1, kind="weyl"), r"kind must be one of"),
    (lambda: fracpp.frac_integral(np.ones(5), 0.5, 0.1, method="fft"), r"method must be one of"),
    (lambda: fracpp.frac_derivative(np.ones(5), 1.5, 0.1), r"initial must hold the 2 value"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.1, initial=[1.0, 2.0]),
     r"initial must hold the 1 value"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.1, kind="riemann-liouville", initial=[1.0]),
     r"initial is only used"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.1, memory=0.01), r"memory must be >= dt"),
    (lambda: fracpp.frac_derivative(np.ones(5), 0.5, 0.1, memory=-1),
     r"memory must be finite and > 0"),
    (lambda: fracpp.lubich_weights(0.5, 10, 9), r"bdf_order must be in \[1, 6\]"),
    (lambda: fracpp.lubich_weights(0.5, 0), r"n must be >= 1"),
    (lambda: fracpp.lubich_weights(0.5, 2.5), r"n must be an integer"),
    (lambda: fracpp.frac_integral(np.ones(5), "half", 0.1), r"alpha must be a real number"),
    (lambda: fracpp.frac_integral(np.ones(5), 0.5, None), r"dt must be a real number"),
])
def test_bad_input_raises_value_error_naming_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_long_signal_is_finite_and_accurate():
    n = 200_000
    dt = 5.0 / (n - 1)
    t = np.arange(n) * dt
    r = fracpp.frac_integral(np.sqrt(t), 0.75, dt)
    assert np.all(np.isfinite(r))
    np.testing.assert_allclose(r[1:], gamma(1.5) / gamma(2.25) * t[1:] ** 1.25, rtol=1e-9)


# Found by test_properties_numerics.py::test_grunwald_letnikov_weights_are_the_binomial_series:
# below order -170 1/Gamma(2 - order) underflowed and the weights came out 0, at -1000 NaN.
@pytest.mark.parametrize("order", [-170.0, -1000.0, -1e300])
def test_product_integration_weights_refuse_orders_below_minus_100(order):
    with pytest.raises(ValueError, match=r"order must be in \[-100, 2\)"):
        fracpp.product_integration_weights(order, 4)
