"""fracpp.solve_fode / solve_linear_fode / solve_multiterm against closed forms, mpmath and
python-control (alpha = 1)."""
import doctest
import math

import mpmath
import numpy as np
import pytest

import fracpp
import fracpp.solvers

METHODS = ["pi-pc", "pi-trapezoidal", "flmm2", "flmm2-trapezoidal"]


def ml_mp(alpha, beta, z, dps=60, terms=600):
    """Mittag-Leffler E_{alpha,beta}(z) by its power series at high precision."""
    with mpmath.workdps(dps):
        z = mpmath.mpf(z)
        s = mpmath.mpf(0)
        for k in range(terms):
            s += z ** k / mpmath.gamma(alpha * k + beta)
        return float(s)


def test_docstring_examples():
    assert doctest.testmod(fracpp.solvers, raise_on_error=False).failed == 0


@pytest.mark.parametrize("method", METHODS)
def test_relaxation_published_values(method):
    r = fracpp.solve_fode(lambda t, y: -10.0 * y, (0.0, 5.0), [1.0], 0.8, 1 / 400,
                          method=method)
    assert r.success, r.message
    assert r.y.shape == (1, r.t.size) and r.t[-1] == pytest.approx(5.0)
    assert r.y[0, 400] == pytest.approx(0.024902819761976537, abs=3e-5)
    assert r.y[0, -1] == pytest.approx(0.0062249229867453567, abs=3e-6)
    # Independent reference: mpmath series of E_0.8(-10 t^0.8) at t = 0.5.
    assert r.y[0, 200] == pytest.approx(ml_mp(0.8, 1.0, -10 * 0.5 ** 0.8), abs=3e-5)


@pytest.mark.parametrize("method", ["pi-trapezoidal", "flmm2"])
def test_order_above_one_published_values(method):
    r = fracpp.solve_fode(lambda t, y: 1.0 - y, (0.0, 20.0), [[0.0, 0.0]], 1.8, 1 / 100,
                          method=method)
    assert r.success, r.message
    assert r.y[0, 500] == pytest.approx(0.90947621519843272, abs=1e-4)
    assert r.y[0, -1] == pytest.approx(0.97793201545338404, abs=1e-4)


def test_jacobian_is_used_and_args_are_passed():
    calls = {"jac": 0}

    def fun(t, y, k):
        return -k * y

    def jac(t, y, k):
        calls["jac"] += 1
        return [[-k]]

    a = fracpp.solve_fode(fun, (0, 1), [1.0], 0.8, 0.01, jac=jac, args=(10.0,))
    b = fracpp.solve_fode(fun, (0, 1), [1.0], 0.8, 0.01, args=(10.0,))
    assert a.success and b.success
    assert a.njev == calls["jac"] > 0 and b.njev == 0
    assert a.nfev < b.nfev
    np.testing.assert_allclose(a.y, b.y, atol=1e-9)


def xue_bai(t, y):
    p = max(0.0, (y[1] - 0.5) * (y[2] - 0.3))
    return [(p ** (1 / 6) + math.sqrt(t)) / math.sqrt(math.pi),
            math.gamma(2.2) * (y[0] - 1.0),
            math.gamma(2.8) / math.gamma(2.2) * (y[1] - 0.5)]


@pytest.mark.parametrize("method,tol", [("pi-pc", 1e-2), ("pi-trapezoidal", 1e-3),
                                        ("flmm2", 3e-5)])
def test_multi_order_xue_bai(method, tol):
    r = fracpp.solve_fode(xue_bai, (0, 1), [1.0, 0.5, 0.3], [0.5, 0.2, 0.6], 1 / 256,
                          method=method)
    assert r.success, r.message
    t = r.t
    exact = np.vstack([t + 1, t ** 1.2 + 0.5, t ** 1.8 + 0.3])
    assert np.max(np.abs(r.y - exact)) < tol


@pytest.mark.parametrize("method,order", [("pi-trapezoidal", 2.0), ("flmm2", 2.0),
                                          ("pi-pc", 1.5)])
def test_convergence_order_dff(method, order):
    a = 0.5

    def f(t, y):
        return (40320 / math.gamma(9 - a) * t ** (8 - a)
                - 3 * math.gamma(5 + a / 2) / math.gamma(5 - a / 2) * t ** (4 - a / 2)
                + 9 / 4 * math.gamma(a + 1) + (1.5 * t ** (a / 2) - t ** 4) ** 3
                - abs(y[0]) ** 1.5)

    exact = 1 - 3 + 9 / 4
    errs = [abs(fracpp.solve_fode(f, (0, 1), [0.0], a, dt, method=method).y[0, -1] - exact)
            for dt in (1 / 160, 1 / 320)]
    observed = math.log2(errs[0] / errs[1])
    assert observed == pytest.approx(order, abs=0.35)


def test_stiff_problem_implicit_stable_explicit_reports_divergence():
    def f(t, y):
        return -1000.0 * (y - math.cos(t))

    ref = fracpp.solve_fode(f, (0, 10), [1.0], 0.6, 1e-3)
    for method in ("pi-trapezoidal", "flmm2"):
        r = fracpp.solve_fode(f, (0, 10), [1.0], 0.6, 0.1, method=method)
        assert r.success, r.message
        assert abs(r.y[0, -1] - ref.y[0, -1]) < 1e-3
    pc = fracpp.solve_fode(f, (0, 10), [1.0], 0.6, 0.1, method="pi-pc")
    assert not pc.success
    assert "step" in pc.message and "diverged" in pc.message
    assert pc.y.shape == (1, pc.t.size) and np.all(np.isfinite(pc.y))


def test_newton_limit_and_exceptions_from_fun():
    r = fracpp.solve_fode(lambda t, y: -1e8 * np.cbrt(y), (0, 1), [1.0], 0.5, 0.1,
                          newton_max_iterations=5)
    assert not r.success and "Newton" in r.message

    def boom(t, y):
        raise RuntimeError("boom")

    with pytest.raises(RuntimeError, match="boom"):
        fracpp.solve_fode(boom, (0, 1), [1.0], 0.5, 0.1)


@pytest.mark.parametrize("kwargs,match", [
    (dict(dt=0.0), "dt"),
    (dict(dt=-0.1), "dt"),
    (dict(t_span=(1.0, 0.0)), "t_span"),
    (dict(alpha=2.5), "alpha"),
    (dict(alpha=0.0), "alpha"),
    (dict(y0=[[1.0, 2.0, 3.0]]), "y0"),
    (dict(y0=[np.nan]), "y0"),
    (dict(method="rk4"), "method"),
    (dict(alpha=1.5), "y0"),
    (dict(alpha=[0.5, 0.5]), "alpha"),
])
def test_bad_arguments_raise_value_error(kwargs, match):
    args = dict(fun=lambda t, y: -y, t_span=(0.0, 1.0), y0=[1.0], alpha=0.5, dt=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        fracpp.solve_fode(**args)


def test_fun_returning_wrong_size_raises():
    with pytest.raises(ValueError, match="fun must return"):
        fracpp.solve_fode(lambda t, y: [1.0, 2.0], (0, 1), [1.0], 0.5, 0.1)


A295 = [[0, 1], [-0.1, -0.2]]
B295 = [[0], [1]]
C295 = [[0.1, 0.3]]


def step_295_mp(t, alpha=0.7):
    """Step response of (3 s^a + 1)/(10 s^2a + 2 s^a + 1) through the matrix Mittag-Leffler
    series C t^a E_{a,a+1}(A t^a) B at high precision."""
    with mpmath.workdps(40):
        A = mpmath.matrix(A295)
        term = mpmath.matrix(B295)
        x = mpmath.matrix(2, 1)
        for k in range(300):
            e = alpha * (k + 1)
            x += term * (mpmath.mpf(t) ** e / mpmath.gamma(e + 1))
            term = A * term
        return float((mpmath.matrix(C295) * x)[0])


@pytest.mark.parametrize("method", ["pi-trapezoidal", "flmm2", "pi-pc"])
def test_linear_dissertation_example_step(method):
    t = np.linspace(0, 10, 2001)
    r = fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7, t, u=1.0, method=method)
    assert r.success, r.message
    assert r.y.shape == (1, t.size) and r.x.shape == (2, t.size)
    for tk in (2.0, 5.0, 10.0):
        assert r.y[0, int(round(tk / 0.005))] == pytest.approx(step_295_mp(tk), abs=2e-5)
    tt, yy = r
    assert np.shares_memory(tt, r.t) and np.shares_memory(yy, r.y)  # views of the result, not copies


def test_linear_integer_order_matches_python_control():
    import control
    t = np.linspace(0, 10, 1001)
    u = np.sin(t)
    r = fracpp.solve_linear_fode(A295, B295, C295, [[0]], 1.0, t, u=u, x0=[1.0, 0.0])
    sys = control.ss(np.array(A295, float), np.array(B295, float), np.array(C295, float), 0)
    ref = control.forced_response(sys, t, u, X0=[1.0, 0.0])
    np.testing.assert_allclose(r.y[0], ref.outputs, atol=2e-4)


def test_linear_bad_arguments():
    t = np.linspace(0, 1, 11)
    with pytest.raises(ValueError, match="u"):
        fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7, t, u=np.ones(5))
    with pytest.raises(ValueError, match="uniform"):
        fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7, t ** 2)
    with pytest.raises(ValueError, match="alpha"):
        fracpp.solve_linear_fode(A295, B295, C295, [[0]], 2.0, t)
    with pytest.raises(ValueError, match="B"):
        fracpp.solve_linear_fode(A295, [[0], [1], [2]], C295, [[0]], 0.7, t)


def test_multiterm_bagley_torvik_and_third_order():
    r = fracpp.solve_multiterm([1, 1, 1], [2, 1.5, 0], lambda t: 1 + t, (0, 5), [1, 1], 0.01)
    assert r.success
    np.testing.assert_allclose(r.y, 1 + r.t, atol=1e-9)

    errs = []
    for dt in (1 / 50, 1 / 100):
        r = fracpp.solve_multiterm([1, 1, 1, 4, 1, 4], [3, 2.5, 2, 1, 0.5, 0],
                                   lambda t: 6 * np.cos(t), (0, 5), [1, 1, -1], dt)
        errs.append(np.max(np.abs(r.y - np.sqrt(2) * np.sin(r.t + np.pi / 4))))
    assert errs[1] < 1e-3
    assert math.log2(errs[0] / errs[1]) == pytest.approx(2.0, abs=0.3)


def test_multiterm_bad_arguments():
    with pytest.raises(ValueError, match="initial"):
        fracpp.solve_multiterm([1, 1], [2, 0], 1.0, (0, 1), [0], 0.1)
    with pytest.raises(ValueError, match="distinct"):
        fracpp.solve_multiterm([1, 1], [1, 1], 1.0, (0, 1), [0], 0.1)
    with pytest.raises(ValueError, match="t_span"):
        fracpp.solve_multiterm([1, 1], [1, 0], 1.0, (1, 0), [0], 0.1)


def test_linear_fode_exact_matches_mpmath_and_the_solver():
    t = np.linspace(0, 10, 101)
    ex = fracpp.linear_fode_exact(A295, B295, C295, [[0]], 0.7, t, u=1.0)
    assert ex.success
    for k in (20, 50, 100):
        assert ex.y[0, k] == pytest.approx(step_295_mp(t[k]), abs=1e-12)
    num = fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7, np.linspace(0, 10, 2001),
                                   u=1.0, method="flmm2")
    np.testing.assert_allclose(num.y[0, ::20], ex.y[0], atol=1e-5)
    with pytest.raises(ValueError, match="commensurate"):
        fracpp.linear_fode_exact(A295, B295, C295, [[0]], [0.5, 0.7], t)


def test_stiff_linear_system_fast_path():
    # Eigenvalues -1 and -1e5: the implicit fast path is stable at dt = 0.05, the explicit one
    # reports divergence.
    A = [[-1.0, 0.0], [1.0, -1e5]]
    B = [[1.0], [0.0]]
    C = [[0.0, 1e5]]
    t = np.linspace(0, 5, 101)
    ex = fracpp.linear_fode_exact(A, B, C, [[0]], 0.6, t, u=1.0)
    for method in ("pi-trapezoidal", "flmm2"):
        r = fracpp.solve_linear_fode(A, B, C, [[0]], 0.6, t, u=1.0, method=method)
        assert r.success, r.message
        assert np.max(np.abs(r.y - ex.y)) < 5e-3  # y ~ 0.8
    pc = fracpp.solve_linear_fode(A, B, C, [[0]], 0.6, t, u=1.0, method="pi-pc")
    assert not pc.success and "diverged" in pc.message


def test_linear_solvers_accept_a_pseudo_state_space():
    sys = fracpp.PseudoStateSpace(A295, [0, 1], [0.1, 0.3], alpha=0.7)
    t = np.linspace(0, 10, 501)
    a = fracpp.solve_linear_fode(sys, t, u=1.0, method="flmm2")
    b = fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7, t, u=1.0, method="flmm2")
    np.testing.assert_array_equal(a.y, b.y)
    c = fracpp.solve_linear_fode(sys, t, 1.0, None, "flmm2")
    np.testing.assert_array_equal(c.y, b.y)
    ex = fracpp.linear_fode_exact(sys, t[::50], u=1.0)
    np.testing.assert_allclose(ex.y[0], b.y[0, ::50], atol=1e-5)
    with pytest.raises(ValueError, match="PseudoStateSpace"):
        fracpp.solve_linear_fode(A295, B295, C295, [[0]], 0.7)
