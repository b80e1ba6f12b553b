"""fracpp.special against mpmath references computed here, plus the Python API contract."""
import math

import mpmath as mp
import numpy as np
import pytest
import scipy.linalg

import fracpp


def ref_series(z, a, b=1.0, g=1.0):
    """E^g_{a,b}(z) by its power series in mpmath, at the exact double values of the arguments.

    The terms grow to about exp(|z|^(1/a)) before they cancel (and the value can be as small
    as exp(-|z|^(1/a))), so the precision is raised accordingly and the sum is recomputed with
    20 more digits to check it.
    """
    grow = abs(complex(z)) ** (1.0 / a)
    out = []
    for dps in (int(35 + 2 * grow / 2.3), int(55 + 2 * grow / 2.3)):
        with mp.workdps(dps):
            zz, aa, bb, gg = mp.mpmathify(z), mp.mpf(a), mp.mpf(b), mp.mpf(g)
            s, c, zk, k, small = mp.mpf(0), mp.mpf(1), mp.mpf(1), 0, 0
            eps = mp.mpf(10) ** (-dps)
            while small < 3:
                t = c * mp.rgamma(aa * k + bb) * zk
                s += t
                small = small + 1 if (aa * k + bb > 2 and abs(t) <= eps * abs(s)) else 0
                k += 1
                c *= (gg + k - 1) / k
                zk *= zz
            out.append(s)
    assert abs(out[0] - out[1]) <= mp.mpf(10) ** -25 * abs(out[1])
    return complex(out[1])


def rel(v, r):
    return abs(complex(v) - r) / abs(r)


ALPHAS = [0.25, 0.5, 0.8, 1.0, 1.4, 2.0]
BETAS = [0.2, 1.0, 2.3, 5.0]
Z_REAL = [-40.0, -12.0, -3.0, -0.7, 0.6, 2.5, 9.0, 30.0]
Z_COMPLEX = [complex(m * np.cos(t), m * np.sin(t)) for m in (1.5, 8.0, 25.0)
             for t in (0.2, 1.3, 2.2, 3.0)]


def grid_points(zs):
    for a in ALPHAS:
        for b in BETAS:
            for z in zs:
                if abs(z) ** (1 / a) <= 100:  # the series reference stays cheap
                    yield z, a, b


@pytest.mark.parametrize("zs", [Z_REAL, Z_COMPLEX], ids=["real", "complex"])
def test_grid_matches_mpmath(zs):
    worst = 0.0
    for z, a, b in grid_points(zs):
        v = fracpp.mittag_leffler(z, a, b)
        r = ref_series(z, a, b)
        e = rel(v, r)
        worst = max(worst, e)
        assert e <= 1e-13, (z, a, b, v, r, e)
    assert worst > 0.0  # the comparison really ran on inexact values


@pytest.mark.parametrize("z, a, b", [(-1e4, 0.5, 1.0), (-2500.0, 0.5, 1.0), (-900.0, 0.5, 1.0)])
def test_large_negative_one_half_against_erfc(z, a, b):
    # E_{1/2}(z) = exp(z^2) erfc(-z), evaluated by mpmath at 40 digits (no overflow there).
    with mp.workdps(40):
        r = complex(mp.exp(mp.mpf(z) ** 2) * mp.erfc(-mp.mpf(z)))
    assert rel(fracpp.mittag_leffler(z, a, b), r) <= 1e-14


@pytest.mark.parametrize("z, a, b", [(-1e4, 0.3, 1.0), (-1e4, 0.9, 2.0), (-1e4, 1.5, 0.5),
                                     (-1e4, 1.9, 1.0), (-300.0, 0.3, 1.0), (-300.0, 0.9, 2.0),
                                     (-3000.0, 1.99, 4.0)])
def test_large_negative_against_asymptotic_in_mpmath(z, a, b):
    # Residues of the main-sheet poles minus sum_k z^-k / Gamma(b - a k) (Podlubny 1999,
    # Thm 1.3-1.4) at 40 digits, summed to its smallest term; |z|^(1/a) >= 55 here, so the
    # remainder is below exp(-55) against values of order 1/|z|.
    with mp.workdps(40):
        zz, aa, bb = mp.mpf(z), mp.mpf(a), mp.mpf(b)
        rz = abs(zz) ** (1 / aa)
        val = mp.mpf(0)
        for j in (-1, 0, 1):
            th = (mp.pi + 2 * mp.pi * j) / aa
            if -mp.pi < th < mp.pi:
                s = rz * mp.exp(1j * th)
                val += mp.exp(s) * s ** (1 - bb) / aa
        prev = mp.inf
        for k in range(1, 400):
            env = mp.gamma(aa * k + 1 - bb) * abs(zz) ** (-k) if aa * k + 1 > bb else 1
            if env > prev and aa * k > bb + 1:
                break
            prev = env
            val -= mp.rgamma(bb - aa * k) * zz ** (-k)
        r = complex(val)
    assert rel(fracpp.mittag_leffler(z, a, b), r) <= 1e-13


@pytest.mark.parametrize("a", [0.3, 0.6, 1.0])
@pytest.mark.parametrize("g", [0.4, 1.7, 3.0])
def test_prabhakar_matches_mpmath(a, g):
    for b in (0.5, 1.5, 3.0):
        for z in (-30.0, -5.0, -1.5, 0.5, 1.2, 4.0, -4 + 1j, -20 + 3j, 1 + 2.5j):
            if abs(z) ** (1 / a) > 100:
                continue
            v = fracpp.mittag_leffler(z, a, b, g)
            r = ref_series(z, a, b, g)
            # Large z > 0: E grows like exp(z^(1/a)), condition number ~ g z^(1/a) / a.
            tol = 5e-14 * max(1.0, g * abs(z) ** (1 / a) / a) if complex(z).real > 0 else 1e-13
            # Where E is much smaller than its leading term |z|^-g / |Gamma(b - a g)| (close to a
            # zero), measure the error against that term instead.
            scale = max(abs(r), abs(z) ** -g * abs(float(mp.rgamma(b - a * g))))
            assert abs(complex(v) - r) <= tol * scale, (z, a, b, g)


@pytest.mark.parametrize("z, a, b, g", [(3.0, 1.5, 2.0, 0.7), (-10.0, 1.2, 1.0, 3.0)])
def test_prabhakar_alpha_above_one_at_the_issue_points(z, a, b, g):
    # Both were refused ("alpha must be in (0, 1] when gamma != 1").
    assert rel(fracpp.mittag_leffler(z, a, b, g), ref_series(z, a, b, g)) <= 1e-13


@pytest.mark.parametrize("a", [1.2, 1.5, 1.8, 2.0])
@pytest.mark.parametrize("g", [0.4, 1.7, 3.0])
def test_prabhakar_alpha_above_one_matches_mpmath(a, g):
    # alpha > 1: s^alpha - z crosses the negative axis on the contour; the transform's branch
    # has to be followed along it (a principal power would be off by a factor e^(2 pi i g)).
    for b in (0.5, 1.5, 3.0):
        for z in (-30.0, -5.0, -1.5, 0.5, 1.2, 4.0, -4 + 1j, -20 + 3j, 1 + 2.5j):
            v = fracpp.mittag_leffler(z, a, b, g)
            r = ref_series(z, a, b, g)
            tol = 5e-14 * max(1.0, g * abs(z) ** (1 / a) / a) if complex(z).real > 0 else 1e-13
            scale = max(abs(r), abs(z) ** -g * abs(float(mp.rgamma(b - a * g))))
            assert abs(complex(v) - r) <= tol * scale, (z, a, b, g, v, r)


def test_prabhakar_refuses_where_it_cannot_be_accurate():
    # gamma != 1, |arg z| < alpha pi with |z|^(1/alpha) large: the branch point s_0 would
    # need a contour with catastrophic cancellation; an error beats a wrong number.
    with pytest.raises(ValueError, match="gamma != 1"):
        fracpp.mittag_leffler(3 + 2j, 0.3, 0.5, 0.4)


@pytest.mark.parametrize("a, b, g", [(0.5, 1.0, 1.0), (0.8, 1.5, 1.0), (1.6, 0.7, 1.0),
                                     (2.0, 2.0, 1.0), (0.7, 1.2, 2.5)])
def test_derivative_matches_mpmath(a, b, g):
    for z in (-20.0, -3.0, -0.4, 0.0, 0.9, 5.0, 2 - 3j):
        v = fracpp.mittag_leffler_derivative(z, a, b, g)
        r = g * ref_series(z, a, a + b, g + 1)  # d/dz E^g_{a,b} = g E^{g+1}_{a,a+b}
        assert rel(v, r) <= 1e-12, (z, a, b, g, v, r)


def test_shapes_dtypes_and_broadcasting():
    z = np.linspace(-3, 3, 12).reshape(3, 4)
    out = fracpp.mittag_leffler(z, 1.0)
    assert out.shape == (3, 4) and out.dtype == np.float64
    np.testing.assert_allclose(out, np.exp(z), rtol=1e-14)
    grid = fracpp.mittag_leffler(np.array([[-1.0], [2.0]]), np.array([1.0, 2.0]))
    assert grid.shape == (2, 2)
    np.testing.assert_allclose(grid[1], [np.exp(2.0), np.cosh(np.sqrt(2.0))], rtol=1e-14)
    s = fracpp.mittag_leffler(-4.0, 2.0)
    assert np.ndim(s) == 0 and isinstance(s, float)
    assert math.isclose(s, math.cos(2.0), rel_tol=1e-14)
    c = fracpp.mittag_leffler(1j * np.pi, 1.0)
    assert isinstance(c, complex) and abs(c + 1) < 1e-15
    assert fracpp.mittag_leffler(np.arange(3), 1.0).dtype == np.float64  # ints in, floats out
    assert fracpp.mittag_leffler(np.float32(1.0), 1.0) == pytest.approx(math.e, rel=1e-15)
    zc = np.array([1 + 1j, -2 + 0.5j])
    assert fracpp.mittag_leffler(zc, 1.0).dtype == np.complex128
    assert fracpp.mittag_leffler(np.array([]), 0.5).shape == (0,)
    # Per-element parameters, including gamma.
    v = fracpp.mittag_leffler([0.5, 0.5], 1.0, [2.0, 2.5], [2.0, 2.5])
    np.testing.assert_allclose(v, np.exp(0.5) / np.array([math.gamma(2.0), math.gamma(2.5)]),
                               rtol=1e-14)
    d = fracpp.mittag_leffler_derivative(np.zeros((2, 2)), 1.0)
    assert d.shape == (2, 2) and np.allclose(d, 1.0)


def test_overflow_only_where_the_value_overflows():
    assert fracpp.mittag_leffler(709.0, 1.0) == pytest.approx(math.exp(709.0), rel=1e-13)
    assert fracpp.mittag_leffler(30.0, 0.5) == math.inf  # exp(900) erfc(-30) ~ 1e390
    assert fracpp.mittag_leffler(-30.0, 0.5) == pytest.approx(0.01879588886141675, rel=1e-15)


@pytest.mark.parametrize("call, name", [
    (lambda: fracpp.mittag_leffler(1.0, 2.5), "alpha"),
    (lambda: fracpp.mittag_leffler(1.0, 0.0), "alpha"),
    (lambda: fracpp.mittag_leffler(1.0, np.nan), "alpha"),
    (lambda: fracpp.mittag_leffler(1.0, 0.5, np.inf), "beta"),
    (lambda: fracpp.mittag_leffler(1.0, 0.5, 1.0, -1.0), "gamma"),
    (lambda: fracpp.mittag_leffler(1.0, 2.5, 1.0, 2.0), "alpha"),
    (lambda: fracpp.mittag_leffler(np.nan, 0.5), "z"),
    (lambda: fracpp.mittag_leffler([1.0, 2.0], 0.5 + 1j), "alpha"),
    (lambda: fracpp.mittag_leffler("x", 0.5), "z"),
    (lambda: fracpp.mittag_leffler(np.ones(3), np.ones(2)), "alpha"),
    (lambda: fracpp.mittag_leffler_derivative(1.0, 3.0), "alpha"),
    (lambda: fracpp.mittag_leffler_matrix(np.ones((2, 3)), 0.5), "A"),
    (lambda: fracpp.mittag_leffler_matrix(np.ones(3), 0.5), "A"),
    (lambda: fracpp.mittag_leffler_matrix(np.ones((2, 2)), 2.5), "alpha"),
    (lambda: fracpp.mittag_leffler_matrix(np.array([[1.0, np.nan], [0, 1]]), 0.5), "A"),
])
def test_errors_are_value_errors_naming_the_parameter(call, name):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        call()


def test_matrix_alpha_one_is_expm_for_non_normal_matrices():
    rng = np.random.default_rng(7)
    a = np.triu(rng.normal(size=(5, 5)) * 20, 1) + np.diag([-1.0, -1.1, -0.9, -2.0, -1.05])
    a[4, 0] = 0.2
    np.testing.assert_allclose(fracpp.mittag_leffler_matrix(a, 1.0), scipy.linalg.expm(a),
                               rtol=1e-12, atol=1e-12 * np.abs(scipy.linalg.expm(a)).max())
    c = rng.normal(size=(4, 4)) + 1j * rng.normal(size=(4, 4))
    out = fracpp.mittag_leffler_matrix(c, 1.0)
    assert out.dtype == np.complex128
    np.testing.assert_allclose(out, scipy.linalg.expm(c), rtol=1e-12, atol=1e-13)


def test_matrix_symmetric_against_eigendecomposition_and_mpmath():
    rng = np.random.default_rng(3)
    q, _ = np.linalg.qr(rng.normal(size=(4, 4)))
    lam = np.array([-6.0, -1.0, 0.5, 2.0])
    a = q @ np.diag(lam) @ q.T
    for alpha, beta in ((0.6, 1.0), (1.4, 1.8)):
        f = np.array([ref_series(x, alpha, beta).real for x in lam])
        expected = q @ np.diag(f) @ q.T
        np.testing.assert_allclose(fracpp.mittag_leffler_matrix(a, alpha, beta), expected,
                                   rtol=1e-12, atol=1e-13)


@pytest.mark.parametrize("lam, a, b", [(-1.5, 0.7, 1.0), (-3.0, 1.5, 1.0), (2.5, 1.8, 1.3),
                                       (-20.0, 1.9, 1.0)])
def test_matrix_jordan_block_against_mpmath_derivatives(lam, a, b):
    # E(J) for a 4x4 Jordan block J = lam I + N has entries f^(k)(lam) / k!, with
    # f^(k) / k! = E^{k+1}_{a, a k + b} (differentiated series), computed by mpmath.
    n = 4
    j = lam * np.eye(n) + np.eye(n, k=1)
    d = [ref_series(lam, a, a * k + b, k + 1).real for k in range(n)]
    expected = sum(d[k] * np.eye(n, k=k) for k in range(n))
    got = fracpp.mittag_leffler_matrix(j, a, b)
    assert np.abs(got - expected).max() <= 1e-13 * np.abs(expected).max()


def test_matrix_nearly_confluent_non_normal():
    # T = [[l1, c], [0, l2]] with l2 - l1 = 1e-9 and c = 1e3: E(T)_12 = c (f(l2) - f(l1)) / (l2 - l1),
    # the divided difference taken by mpmath at 40 digits (a naive double formula loses ~7 digits).
    l1, c, a = -1.0, 1e3, 0.8
    l2 = l1 + 1e-9
    t = np.array([[l1, c], [0.0, l2]])
    f1, f2 = ref_series(l1, a).real, ref_series(l2, a).real
    with mp.workdps(40):
        dd = float(c * (mp.mpf(ref_series_mp(l2, a)) - mp.mpf(ref_series_mp(l1, a)))
                   / (mp.mpf(l2) - mp.mpf(l1)))
    got = fracpp.mittag_leffler_matrix(t, a)
    assert abs(got[0, 0] - f1) <= 1e-15 and abs(got[1, 1] - f2) <= 1e-15
    assert abs(got[0, 1] - dd) <= 1e-12 * abs(dd)


def ref_series_mp(z, a, b=1.0):
    """The series at 40 digits, returned as an mpmath number (for divided differences)."""
    with mp.workdps(60):
        zz, aa, bb = mp.mpf(z), mp.mpf(a), mp.mpf(b)
        return mp.nsum(lambda k: zz ** k * mp.rgamma(aa * k + bb), [0, mp.inf])


def test_extreme_arguments_never_give_nan():
    zs = np.array([1e300, -1e300, 1e-300, -1e-300, 1e5, -1e5, 3.0, -3.0, 700.0])
    zc = np.array([1e300j, 1e5 + 1e5j, -1e3 + 1j, 0.5j, 1e3j])
    for a in (1e-8, 1e-3, 0.05, 0.5, 1.0, 1.7, 2.0):
        for b in (-50.0, -3.0, 0.0, 0.5, 7.0, 50.0):
            for f in (fracpp.mittag_leffler, fracpp.mittag_leffler_derivative):
                assert not np.isnan(f(zs, a, b)).any(), (f, a, b)
                assert not np.isnan(f(zc, a, b)).any(), (f, a, b)
    assert fracpp.mittag_leffler(1e300, 0.05) == math.inf
