"""The one first-sheet root finder (fracpp.first_sheet_roots) and the bound lti result classes:
roots against mpmath (polyroots of the w polynomial, findroot on the original FO polynomial) and
first-sheet counts by the argument principle evaluated here with numpy."""
import time

import mpmath
import numpy as np
import pytest

import fracpp
from fracpp import _core


def fo_poly(coeffs, exps, s):
    s = np.asarray(s, dtype=complex)
    return sum(c * np.where(e == 0, 1.0, s ** e) for c, e in zip(coeffs, exps))


def winding_count(coeffs, exps, eps=1e-6, radius=1e3, n=40000):
    """Zeros of D on the first sheet {eps < |s| < R, -pi < arg s <= pi} by the argument principle:
    big circle, upper side of the cut inward, small circle clockwise, lower side outward."""
    r_in = radius * (eps / radius) ** np.linspace(0, 1, n)
    path = np.concatenate([
        radius * np.exp(1j * np.linspace(-np.pi, np.pi, n)),
        r_in * np.exp(1j * np.pi),
        eps * np.exp(1j * np.linspace(np.pi, -np.pi, n)),
        r_in[::-1] * np.exp(-1j * np.pi),
    ])
    # Principal powers on the cut's two sides: s = r e^{+-i pi} exactly.
    logs = np.log(np.abs(path)) + 1j * np.concatenate([
        np.linspace(-np.pi, np.pi, n), np.full(n, np.pi), np.linspace(np.pi, -np.pi, n), np.full(n, -np.pi)])
    d = sum(c * np.exp(e * logs) for c, e in zip(coeffs, exps))
    return np.sum(np.angle(d[1:] / d[:-1])) / (2 * np.pi)


def test_table_2_2_roots_match_mpmath_polyroots_in_w():
    r = fracpp.first_sheet_roots([1, 1, 1], [2.6, 1.3, 0])
    assert r.method == _core.RootMethod.companion and r.lambda_ == 10 and len(r.w) == 26
    w_ref = np.array([complex(x) for x in mpmath.polyroots([1] + [0] * 12 + [1] + [0] * 12 + [1],
                                                           maxsteps=200, extraprec=200, asc=True)])
    on = np.abs(np.angle(w_ref)) < np.pi / 10
    np.testing.assert_allclose(np.sort_complex(r.w), np.sort_complex(w_ref), atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(r.first_sheet()), np.sort_complex(w_ref[on] ** 10), atol=1e-12)
    assert np.array_equal(np.sort_complex(r.first_sheet()), np.sort_complex(fracpp.poles("1/(s^2.6 + s^1.3 + 1)")))
    assert r.max_error < 1e-14 and len(r.error) == 26 and sum(r.on_sheet) == 2


def test_huge_commensurate_degree_is_fast_and_finds_the_roots():
    # lambda = 1000: the companion path would solve a degree-1000 eigenproblem (27 s).
    t0 = time.perf_counter()
    p = fracpp.poles(fracpp.tf("1/(s^0.999 + s^0.001 + 1)"))
    assert time.perf_counter() - t0 < 1.0
    assert p.size == 0
    assert abs(winding_count([1, 1, 1], [0.999, 0.001, 0])) < 1e-6
    t0 = time.perf_counter()
    q = fracpp.poles(fracpp.tf("1/(s^1.999 + 0.5 s^0.999 + 1)"))
    assert time.perf_counter() - t0 < 1.0
    assert q.size == round(winding_count([1, 0.5, 1], [1.999, 0.999, 0])) == 2
    d = lambda s: mpmath.power(s, 1.999) + 0.5 * mpmath.power(s, 0.999) + 1  # noqa: E731
    for s in q:
        ref = complex(mpmath.findroot(d, mpmath.mpc(s) * (1 + 1e-3)))
        assert abs(s - ref) < 1e-12 * abs(ref)
        assert abs(complex(d(s))) < 1e-13
    r = fracpp.first_sheet_roots([1, 0.5, 1], [1.999, 0.999, 0])
    assert r.method == _core.RootMethod.search and r.lambda_ == 0 and len(r.w) == 0
    assert "max_degree" in r.message


def test_irrational_search_counts_match_the_argument_principle():
    for c, e in [([1, 3, 1], [np.sqrt(5), np.sqrt(2), 0]), ([1, -0.5, 1], [np.sqrt(5), np.sqrt(2), 0])]:
        r = fracpp.first_sheet_roots(c, e)
        assert r.method == _core.RootMethod.search
        n = winding_count(c, e)
        assert abs(n - round(n)) < 1e-6 and len(r.s) == round(n)
        assert np.all(np.abs(fo_poly(c, e, r.s)) < 1e-12)


def test_branch_cut_and_origin_convention():
    # s^(2/3) - s^(1/3) + 1 = 0 at s = -1 exactly ((-1)^(1/3) = e^{i pi/3}): counted once, real.
    r = fracpp.first_sheet_roots([1, -1, 1], [2 / 3, 1 / 3, 0])
    s = r.first_sheet()
    assert s.shape == (1,) and s[0].imag == 0 and s[0].real == pytest.approx(-1, abs=1e-14)
    assert abs(complex(mpmath.power(-1, mpmath.mpf(2) / 3) - mpmath.power(-1, mpmath.mpf(1) / 3) + 1)) < 1e-15
    assert sum(r.on_cut) == 1
    # s^1.5 + s^0.5: the branch point s = 0 is reported, and s = -1 once.
    z = np.sort_complex(fracpp.first_sheet_roots([1, 1], [1.5, 0.5]).first_sheet())
    np.testing.assert_allclose(z, [-1, 0], atol=1e-14)


def test_state_space_poles_match_the_characteristic_polynomial():
    # Eigenvalues e^{+-0.6 i pi} in sigma = s^1.5: det = s^3 - 2 cos(0.6 pi) s^1.5 + 1, in
    # w = s^(1/2) the polynomial w^6 - 2 cos(0.6 pi) w^3 + 1, first sheet |arg w| < pi/2.
    c = np.cos(0.6 * np.pi)
    rot = [[c, -np.sin(0.6 * np.pi)], [np.sin(0.6 * np.pi), c]]
    sys = fracpp.ss(1.5, rot, [1.0, 0.0], [1.0, 0.0])
    w = np.array([complex(x) for x in mpmath.polyroots([1, 0, 0, -2 * c, 0, 0, 1], asc=True)])
    ref = w[np.abs(np.angle(w)) < np.pi / 2] ** 2
    assert ref.size == 4
    np.testing.assert_allclose(np.sort_complex(sys.poles()), np.sort_complex(ref), atol=1e-12)


def test_results_are_bound_read_only_classes():
    g = fracpp.tf("1/(s^1.5 + 1)")
    r = _core.fotf_stability(g._c, "auto")
    assert isinstance(r, _core.StabilityResult) and r.stable and r.method == "matignon"
    with pytest.raises(AttributeError):
        r.stable = False
    roots = _core.fotf_pole_roots(g._c)
    assert isinstance(roots, _core.FoRoots) and roots.lambda_ == 2 and roots.method.name == "companion"
    assert isinstance(_core.fotf_commensurate_order(g._c, 1000, 1e-9), _core.CommensurateOrder)
    assert [m.name for m in _core.StabilityMethod.__members__.values()] == ["automatic", "matignon",
                                                                            "argument_principle"]
    assert [m.name for m in _core.RootMethod.__members__.values()] == ["companion", "search"]
    m = fracpp.stability_margins(fracpp.tf([2], [1, 2, 2, 1]))
    assert isinstance(m, fracpp.StabilityMargins)


def test_first_sheet_roots_bad_input():
    with pytest.raises(ValueError, match="same length"):
        fracpp.first_sheet_roots([1, 2], [0.5])
    with pytest.raises(ValueError, match="exponents must be >= 0"):
        fracpp.first_sheet_roots([1, 1], [-0.5, 0])
    with pytest.raises(ValueError, match="all zero"):
        fracpp.first_sheet_roots([0, 0], [0.5, 0])


def principal_roots_mpmath(coefficients, exponents, radii, n_angles=24):
    """First-sheet roots of sum_j c_j s^e_j (principal branch) by mpmath.findroot from a polar
    grid of starting points, kept when |D(s)| is at rounding level, |arg s| <= pi, merged."""
    c = [mpmath.mpf(x) for x in coefficients]
    e = [mpmath.mpf(x) for x in exponents]

    def d(s):
        return mpmath.fsum(cj * mpmath.power(s, ej) for cj, ej in zip(c, e))

    found = []
    with mpmath.workdps(30):
        for r in radii:
            for k in range(n_angles):
                s0 = mpmath.mpc(r * np.cos(np.pi * (k + 0.5) / n_angles * 2 - np.pi),
                                r * np.sin(np.pi * (k + 0.5) / n_angles * 2 - np.pi))
                try:
                    s = mpmath.findroot(d, s0, tol=1e-25, maxsteps=100)
                except (ValueError, ZeroDivisionError):
                    continue
                if abs(d(s)) > 1e-20 or abs(mpmath.arg(s)) > mpmath.pi:
                    continue
                s = complex(s)
                if all(abs(s - o) > 1e-8 * (1 + abs(s)) for o in found):
                    found.append(s)
    return sorted(found, key=lambda z: (round(z.real, 6), z.imag))


@pytest.mark.parametrize("text,coefficients,exponents", [
    ("1/(s^0.999 + s^0.001 + 1)", [1, 1, 1], [0.999, 0.001, 0]),
    ("1/(s^1.999 + 0.5 s^0.999 + 1)", [1, 0.5, 1], [1.999, 0.999, 0]),
    ("1/(s^2.5 + 2 s^1.25 + 3 s^0.005 + 1)", [1, 2, 3, 1], [2.5, 1.25, 0.005, 0]),
])
def test_fine_commensurate_orders_take_the_search_and_match_mpmath(text, coefficients, exponents):
    # lambda = 1000 (or 200): fractional degree 999 to 1999, far above COMPANION_MAX_DEGREE; a
    # companion eigenproblem of that size took 27 s. The search's poles against mpmath.
    g = fracpp.tf(text)
    roots = _core.fotf_pole_roots(g._c)
    assert roots.method.name == "search"
    got = [complex(p) for p in fracpp.poles(g)]
    ref = principal_roots_mpmath(coefficients, exponents, radii=(0.3, 1.0, 2.0, 4.0))
    assert len(got) == len(ref), (got, ref)
    for p, r in zip(sorted(got, key=lambda z: (round(z.real, 6), z.imag)), ref):
        assert abs(p - r) <= 1e-9 * abs(r), (p, r)
