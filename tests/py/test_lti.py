"""Python API of fracpp.lti: construction, algebra, frequency response and margins against
python-control in the integer-order limit, stability checks, plots render, ValueErrors."""
import matplotlib

matplotlib.use("Agg")

import control  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import mpmath  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

import fracpp  # noqa: E402
import fracpp.plot  # noqa: E402
from sigint import interrupted_after  # noqa: E402

RNG = np.random.default_rng(3)
POINTS = RNG.uniform(-2, 3, 15) + 1j * RNG.uniform(-3, 3, 15)


def test_string_form_matches_hand_formula_and_mpmath():
    g = fracpp.tf("12.8*exp(-s)/(16.7*s^0.5 + 1)")
    assert g.delay == 1.0
    for s in POINTS:
        ref = 12.8 * mpmath.exp(-mpmath.mpc(s)) / (16.7 * mpmath.power(mpmath.mpc(s), 0.5) + 1)
        assert abs(g(s) - complex(ref)) <= 1e-12 * abs(complex(ref))
    vals = g(POINTS.reshape(3, 5))
    assert vals.shape == (3, 5)


def test_forms_agree():
    s = fracpp.tf("s")
    a = fracpp.tf([2, 1], [1.2, 0], [1, 3, 1], [2.2, 0.9, 0], delay=0.5)
    b = (2 * s**1.2 + 1) / (s**2.2 + 3 * s**0.9 + 1) * fracpp.tf("exp(-0.5*s)")
    c = fracpp.tf("(2 s^1.2 + 1)/(s^2.2 + 3 s^0.9 + 1) exp(-0.5 s)")
    d = fracpp.Fotf([2, 1], [1.2, 0], [1, 3, 1], [2.2, 0.9, 0], 0.5)
    for other in (b, c, d):
        np.testing.assert_allclose(a(POINTS), other(POINTS), rtol=1e-12)
    assert "s^2.2" in str(a) and "exp(-0.5 s)" in str(a)
    assert repr(a).startswith("<Fotf")


def test_contract_with_time_responses():
    g = fracpp.tf("(6 s^1.2 + s^0.8 + 3)/(5 s^1.6 + 2) exp(-2 s)")
    assert g.delay == 2.0
    assert g.without_delay().delay == 0.0
    np.testing.assert_allclose(g(POINTS), g.without_delay()(POINTS) * np.exp(-2 * POINTS), rtol=1e-13)
    c, e = g.num_terms()
    np.testing.assert_array_equal(e, [1.2, 0.8, 0.0])
    np.testing.assert_array_equal(c, [6, 1, 3])
    c, e = g.den_terms()
    np.testing.assert_array_equal(e, [1.6, 0.0])
    assert g.is_proper() and g.is_strictly_proper()


def test_algebra_identities_at_random_points():
    g1 = fracpp.tf("(s^0.5 + 2)/(s^1.3 + s + 1)")
    g2 = fracpp.tf("3 s^0.7/(s^2 + 0.5)")
    v1, v2 = g1(POINTS), g2(POINTS)
    np.testing.assert_allclose((g1 + g2)(POINTS), v1 + v2, rtol=1e-10)
    np.testing.assert_allclose((g1 - 2)(POINTS), v1 - 2, rtol=1e-10)
    np.testing.assert_allclose((2 / g1)(POINTS), 2 / v1, rtol=1e-10)
    np.testing.assert_allclose(fracpp.feedback(g1, g2)(POINTS), v1 / (1 + v1 * v2), rtol=1e-10)
    np.testing.assert_allclose(g1.feedback(sign=1)(POINTS), v1 / (1 - v1), rtol=1e-10)
    np.testing.assert_allclose(fracpp.series(g1, g2, g1)(POINTS), v1 * v2 * v1, rtol=1e-10)
    np.testing.assert_allclose(fracpp.parallel(g1, g2)(POINTS), v1 + v2, rtol=1e-10)


@pytest.mark.parametrize("num,den,delay", [([1], [1, 1], 0.0), ([2, 1], [1, 3, 2, 1], 0.0),
                                             ([1, -1], [1, 2, 5], 0.7), ([4], [1, 2, 0], 0.0)])
def test_integer_order_frequency_response_matches_python_control(num, den, delay):
    w = np.logspace(-2, 2, 200)
    g = fracpp.tf(num, den, delay=delay)
    ref = control.tf(num, den)
    mag_r, phase_r, _ = control.frequency_response(ref, w)
    phase_r = np.unwrap(phase_r) - delay * w
    mag, phase, omega = g.frequency_response(w)
    np.testing.assert_allclose(omega, w)
    np.testing.assert_allclose(mag, mag_r, rtol=1e-12)
    # python-control's unwrap may start one turn away; the shape must agree exactly.
    offset = 2 * np.pi * np.round((phase[0] - phase_r[0]) / (2 * np.pi))
    np.testing.assert_allclose(phase, phase_r + offset, atol=1e-10)
    assert offset == 0.0


def test_unwrapped_phase_of_high_order_and_delay():
    w = np.array([0.1, 1.0, 10.0, 100.0])
    _, phase, _ = fracpp.frequency_response(fracpp.tf("exp(-0.5 s)/(s^1.5 + 1)^3"), w)
    ref = [-3 * float(mpmath.arg(mpmath.power(1j * x, 1.5) + 1)) - 0.5 * x for x in w]
    np.testing.assert_allclose(phase, ref, atol=1e-12)
    assert phase[-1] < -3 * 1.5 * np.pi / 2 + 0.1 - 0.5 * 100


@pytest.mark.parametrize("num,den", [([1], [1, 2, 1]), ([10], [1, 6, 11, 6]), ([2, 1], [1, 3, 3, 1, 0]),
                                     ([5], [1, 2, 2, 0])])
def test_margins_match_python_control(num, den):
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(control.tf(num, den))
    m = fracpp.stability_margins(fracpp.tf(num, den))
    if np.isinf(gm):
        assert np.isinf(m.gm)
    else:
        assert m.gm == pytest.approx(gm, rel=1e-6)
        assert m.wpc == pytest.approx(wpc, rel=1e-6)
    if np.isinf(pm):
        assert np.isinf(m.pm)
    else:
        assert m.pm == pytest.approx(pm, abs=1e-6)
        assert m.wgc == pytest.approx(wgc, rel=1e-6)
    assert m.sm == pytest.approx(sm, rel=1e-2)


@pytest.mark.parametrize("num,den,gm,wpc", [([4], [1, 2, 1, 0], 0.5, 1.0), ([100], [1, 10, 100, 0], 10.0, 10.0)])
def test_margins_at_crossovers_on_grid_points(num, den, gm, wpc):
    # L(j wpc) = -1/gm exactly, and wpc is a point of the default grid (200 per decade from
    # 1e-4): the crossing was reported one grid step late (gm 0.5117 at 1.0116 rad/s).
    m = fracpp.stability_margins(fracpp.tf(num, den))
    assert m.gm == pytest.approx(gm, rel=1e-12) and m.wpc == pytest.approx(wpc, rel=1e-12)
    ref = control.stability_margins(control.tf(num, den))
    assert m.gm == pytest.approx(ref[0], rel=1e-9) and m.wpc == pytest.approx(ref[3], rel=1e-9)


def random_loop(rng):
    """A strictly proper integer-order loop with its dynamics in [0.1, 10] rad/s: real and
    complex poles (some loops with an integrator), minimum-phase zeros, a log-uniform gain."""
    den = np.array([1.0])
    for _ in range(rng.integers(1, 4)):
        if rng.random() < 0.5:
            den = np.polymul(den, [1.0, 10 ** rng.uniform(-1, 1)])
        else:
            wn, zeta = 10 ** rng.uniform(-1, 1), rng.uniform(0.15, 0.9)
            den = np.polymul(den, [1.0, 2 * zeta * wn, wn * wn])
    if rng.random() < 0.4:
        den = np.polymul(den, [1.0, 0.0])
    num = np.array([1.0])
    for _ in range(rng.integers(0, len(den) - 1)):
        num = np.polymul(num, [1.0, 10 ** rng.uniform(-1, 1)])
    k = 10 ** rng.uniform(-1, 2) * abs(np.polyval(den, 1j)) / abs(np.polyval(num, 1j))
    return list(k * num), list(den)


def test_margins_match_python_control_on_random_loops():
    rng = np.random.default_rng(20261217)
    compared = 0
    while compared < 200:
        num, den = random_loop(rng)
        gm, pm, _, w180, wc, _ = control.stability_margins(control.tf(num, den), returnall=True)
        w180, wc = np.sort(w180[w180 > 0]), np.sort(wc[wc > 0])
        if np.any((w180 < 1e-3) | (w180 > 1e3)) or np.any((wc < 1e-3) | (wc > 1e3)):
            continue  # crossings outside the searched band [1e-4, 1e4] are not comparable
        compared += 1
        m = fracpp.stability_margins(fracpp.tf(num, den))
        np.testing.assert_allclose(m.phase_crossovers, w180, rtol=1e-6, err_msg=str((num, den)))
        np.testing.assert_allclose(m.gain_crossovers, wc, rtol=1e-6, err_msg=str((num, den)))
        ref = control.stability_margins(control.tf(num, den))
        if np.isinf(ref[0]):
            assert np.isinf(m.gm)
        else:
            assert m.gm == pytest.approx(ref[0], rel=1e-6) and m.wpc == pytest.approx(ref[3], rel=1e-6)
        if np.isinf(ref[1]):
            assert np.isinf(m.pm)
        else:
            assert m.pm == pytest.approx(ref[1], abs=1e-6) and m.wgc == pytest.approx(ref[4], rel=1e-6)


@pytest.mark.parametrize("alpha", [0.4, 0.9, 1.5])
def test_margins_fractional_integrator_with_delay_closed_form(alpha):
    # L = K e^(-T s) / s^alpha: wc = K^(1/alpha), pm = 180 - 90 alpha - T wc (deg),
    # wpc = (pi - alpha pi / 2) / T, gm = wpc^alpha / K; delay margin pm / wc (pm in rad).
    K, T = 2.5, 0.15
    g = fracpp.tf([K], [1.0], delay=T) / fracpp.tf(f"s^{alpha}")
    gm, pm, _, wpc, wgc, _ = fracpp.stability_margins(g)
    wc = K ** (1 / alpha)
    pm_rad = np.pi - alpha * np.pi / 2 - T * wc
    wp = (np.pi - alpha * np.pi / 2) / T
    assert wgc == pytest.approx(wc, rel=1e-12)
    assert pm == pytest.approx(np.degrees(pm_rad), abs=1e-9)
    assert wpc == pytest.approx(wp, rel=1e-12)
    assert gm == pytest.approx(wp ** alpha / K, rel=1e-11)
    core = fracpp._core.fotf_stability_margins(g._c, 1e-4, 1e4, 200)
    assert core.delay_margin == pytest.approx(pm_rad / wc, rel=1e-11)


def test_margins_integrator_with_delay_closed_form():
    k, L = 1.5, 0.4
    g = fracpp.tf([k], [1, 0], delay=L)
    gm, pm, _, wpc, wgc, _ = fracpp.stability_margins(g)
    assert wgc == pytest.approx(k, rel=1e-9)
    assert pm == pytest.approx(90 - L * k * 180 / np.pi, abs=1e-7)
    assert wpc == pytest.approx(np.pi / (2 * L), rel=1e-9)
    assert gm == pytest.approx(np.pi / (2 * L) / k, rel=1e-9)


@pytest.mark.parametrize("text,stable", [("1/(s^1.5+1)", True), ("1/(s^2.5+1)", False), ("1/(s^1.9+1)", True),
                                         ("1/(s^2.1+1)", False), ("1/(0.8 s^2.2 + 0.5 s^0.9 + 1)", True)])
def test_stability_checks_of_the_issue(text, stable):
    r = fracpp.tf(text).stability()
    assert r.stable is stable and r.method == "matignon"
    assert (r.margin_deg > 0) is stable
    assert fracpp.is_stable(text, method="argument") is stable


def test_irrational_orders_use_the_argument_principle():
    g = fracpp.Fotf([1], [0], [1, 1], [np.sqrt(3), 0])
    r = fracpp.stability(g)
    assert r.method == "argument principle" and r.stable and r.error < 1e-3
    assert not fracpp.is_stable(fracpp.Fotf([1], [0], [1, 1], [np.sqrt(5), 0]))
    assert not fracpp.commensurate_order(g).commensurate
    with pytest.raises(ValueError, match="not commensurate"):
        g.poles()


def test_matignon_on_a_very_fine_commensurate_order_is_refused_not_a_hang():
    # Found by test_properties_lti.py: lambda = 1000 made method="matignon" build a companion
    # matrix of degree 10802 (no answer in 300 s). s^1.001 + 1 (degree 1001) has its roots at
    # s = exp(+-j pi / 1.001): |arg s| = 179.8 deg, on the first sheet and in the left half plane.
    g = fracpp.tf("1/(s^1.001 + 1)")
    with pytest.raises(ValueError, match=r"fractional degree 1001 > 500.*argument principle"):
        fracpp.stability(g, method="matignon")
    r = fracpp.stability(g)
    assert r.method == "argument principle" and r.stable and r.rhp_poles == 0


def test_argument_principle_counts_an_irrational_rhp_pair_found_by_mpmath():
    # D(s) = s^sqrt5 - 0.5 s^sqrt2 + 1: mpmath locates a conjugate pair with Re s > 0.
    d = lambda s: s**mpmath.sqrt(5) - 0.5 * s**mpmath.sqrt(2) + 1  # noqa: E731
    root = complex(mpmath.findroot(d, 0.4 + 1j))
    assert root.real > 0.3 and abs(complex(d(root))) < 1e-12
    r = fracpp.stability(fracpp.Fotf([1], [0], [1, -0.5, 1], [np.sqrt(5), np.sqrt(2), 0]))
    assert r.method == "argument principle" and r.rhp_poles == 2 and not r.stable and r.error < 1e-3
    # ... and the stable sibling (+0.5) agrees with Matignon on its rational neighbour (lambda = 100).
    assert fracpp.is_stable(fracpp.Fotf([1], [0], [1, 3, 1], [np.sqrt(5), np.sqrt(2), 0]))
    assert fracpp.stability("1/(s^2.24 + 3 s^1.41 + 1)").method == "matignon"
    assert fracpp.is_stable("1/(s^2.24 + 3 s^1.41 + 1)")


def test_table_2_2_poles():
    g = fracpp.tf("1/(s^2.6 + s^1.3 + 1)")
    c = g.commensurate_order()
    assert (c.lambda_, c.den_degree, c.fundamental_order) == (10, 26, 0.1)
    p = np.sort_complex(g.poles())
    np.testing.assert_allclose(p, [-0.0403 - 0.9992j, -0.0403 + 0.9992j], atol=1e-4)
    # mpmath: these are roots of the original FO polynomial on the principal branch.
    for s in p:
        assert abs(complex(mpmath.power(s, 2.6) + mpmath.power(s, 1.3) + 1)) < 1e-10


def test_zeros_and_dcgain():
    g = fracpp.tf("(s^1.2 - 1)/(s^2.4 + 3 s^1.2 + 2)")  # zero s^1.2 = 1 -> s = 1 on the first sheet
    np.testing.assert_allclose(fracpp.zeros(g), [1.0], atol=1e-12)
    assert fracpp.dcgain(g) == pytest.approx(-0.5)
    assert fracpp.dcgain("s^0.5/(s+1)") == 0.0
    assert np.isinf(fracpp.dcgain("1/(s^0.5 (s+1))"))


def test_root_locus_integer_limit_matches_closed_loop_poles():
    g = fracpp.tf([1, 2], [1, 4, 3])
    rl = fracpp.root_locus_data(g, gains=[0, 0.5, 2, 8])
    assert rl.lambda_ == 1
    for k, row in zip(rl.gains, rl.s):
        ref = np.roots(np.polyadd([1, 4, 3], k * np.array([1, 2])))
        np.testing.assert_allclose(np.sort_complex(row), np.sort_complex(ref), atol=1e-9)
    np.testing.assert_allclose(rl.asymptote_angles_w, [np.pi])


def test_fractional_root_locus_branches_are_continuous():
    rl = fracpp.root_locus_data("(s^1.2 + 1)/(0.8 s^2.2 + 0.5 s^0.9 + 1)")
    assert rl.lambda_ == 10 and rl.w.shape[1] == 22
    steps = np.abs(np.diff(rl.w, axis=0)) / (1 + np.abs(rl.w[:-1]))
    assert np.nanmax(steps) < 0.06
    # Every point solves den(w) + K num(w) = 0 with w = s^(1/10).
    k, w = rl.gains[40], rl.w[40]
    resid = 0.8 * w**22 + 0.5 * w**9 + 1 + k * (w**12 + 1)
    assert np.max(np.abs(resid)) < 1e-8 * (1 + k)


@pytest.mark.parametrize("bad,match", [
    ("2*x", "position 2"), ("1/(s+1", "missing"), ("exp(2*s)", "non-causal"), ("s^", "position 2"),
])
def test_parser_errors(bad, match):
    with pytest.raises(ValueError, match=match):
        fracpp.tf(bad)


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="delay"):
        fracpp.tf([1], [1, 1], delay=-1)
    with pytest.raises(ValueError, match="same length"):
        fracpp.Fotf([1, 2], [0], [1], [0])
    with pytest.raises(ValueError, match="empty"):
        fracpp.Fotf([], [], [1], [0])
    with pytest.raises(ValueError, match="finite"):
        fracpp.Fotf([np.nan], [0], [1], [0])
    with pytest.raises(ValueError, match="non-causal"):
        fracpp.tf("1/(s+1)") / fracpp.tf("exp(-s)")
    with pytest.raises(ValueError, match="delay in the loop"):
        fracpp.feedback(fracpp.tf("exp(-s)/(s+1)"))
    with pytest.raises(ValueError, match="method"):
        fracpp.stability("1/(s+1)", method="routh")


def test_sum_of_differently_delayed_terms_stays_exact():
    a, b = fracpp.tf("exp(-s)/(s+1)"), fracpp.tf("2 exp(-3 s)/(s^0.5+1)")
    g = a + b
    assert isinstance(g, fracpp.FotfSum) and g.delay == 1.0
    ref = np.exp(-POINTS) / (POINTS + 1) + 2 * np.exp(-3 * POINTS) / (POINTS**0.5 + 1)
    np.testing.assert_allclose(g(POINTS), ref, rtol=1e-12)
    np.testing.assert_allclose(g.without_delay()(POINTS) * np.exp(-POINTS), ref, rtol=1e-12)
    np.testing.assert_allclose((3 - g * fracpp.tf("s"))(POINTS), 3 - ref * POINTS, rtol=1e-12)
    assert isinstance(g - b, fracpp.Fotf) or len((g - b).terms) == 1
    w = np.linspace(0, 40, 81)
    _, phase, _ = (fracpp.tf("exp(-s)") + fracpp.tf("0.5 exp(-3 s)")).frequency_response(w)
    np.testing.assert_allclose(phase, -w + np.angle(1 + 0.5 * np.exp(-2j * w)), atol=1e-9)
    with pytest.raises(ValueError, match="quasi-polynomial"):
        fracpp.feedback(g)
    with pytest.raises(ValueError, match="quasi-polynomial"):
        1 / g


def test_plots_render(tmp_path):
    g = fracpp.tf("(s^1.2 + 1)/(0.8 s^2.2 + 0.5 s^0.9 + 1)")
    fig, axes = plt.subplots(2, 3, figsize=(12, 7))
    fracpp.plot.bode_plot(g * fracpp.tf("exp(-0.2 s)"), ax=(axes[0, 0], axes[1, 0]))
    fracpp.plot.nyquist_plot(g, ax=axes[0, 1])
    fracpp.plot.nichols_plot(g, ax=axes[1, 1])
    fracpp.plot.root_locus_plot(g, plane="s", ax=axes[0, 2])
    fracpp.plot.root_locus_plot(g, plane="w", ax=axes[1, 2])
    fracpp.plot.bode_plot(fracpp.tf("exp(-s)/(s+1)") + fracpp.tf("exp(-2 s)/(s^0.5+1)"))
    out = tmp_path / "lti.png"
    fig.savefig(out)
    plt.close(fig)
    assert out.stat().st_size > 20000
    with pytest.raises(ValueError, match="plane"):
        fracpp.plot.root_locus_plot(g, plane="z")


# Issue 11: inputs that crashed the interpreter, hung, or raised something other than ValueError.
def test_hostile_strings_raise_value_error():
    with pytest.raises(ValueError, match="nesting deeper than 200 levels"):
        fracpp.tf("(" * 7000 + "s" + ")" * 7000)
    with pytest.raises(ValueError, match="number out of range"):
        fracpp.tf("1e309/(s+1)")
    with pytest.raises(ValueError, match="orders up to 1000"):
        fracpp.tf("1/(s^1e308 + 1)")
    g = fracpp.tf("(" * 100 + "s" + ")" * 100)
    assert g(0.5j) == pytest.approx(0.5j)


# Found by test_properties_lti.py::test_tf_string_constructor_refuses_or_returns_a_usable_fotf:
# a non-ASCII character reached Python as UnicodeDecodeError (the message quoted one byte of its
# UTF-8 sequence), a NUL cut the message short.
@pytest.mark.parametrize("text,match", [
    ("s²", r"unexpected '²' at position 1\n  s²\n   \^"),
    ("\x80", r"unexpected '\x80' at position 0"),
    ("1/(s\u00a0+1)", r"expected '\)' but found '\u00a0' at position 4"),
    ("s\x00+1", r"unexpected '\\x00' at position 1\n  s\?\+1\n   \^"),
])
def test_parser_errors_name_unicode_and_control_characters(text, match):
    with pytest.raises(ValueError, match=match) as info:
        fracpp.tf(text)
    assert type(info.value) is ValueError


# Found by test_properties_lti.py::test_tf_array_constructor_refuses_or_returns_a_usable_fotf:
# s^3 / (s^3 + 1) with its coefficients at 1e300 gave |G(jw)| = NaN for w >= 1e3 (inf / inf).
def test_evaluation_and_frequency_response_survive_overflowing_terms():
    g = fracpp.tf([1e300, 0, 0, 0], [1e300, 0, 0, 1e300])
    w = np.array([1e3, 1e5, 1e50])
    s = np.array([1e3 + 1e3j, -1e4 + 5j, 1e60j])
    with np.errstate(over="ignore"):
        ref = lambda x: 1 / (1 + x**-3.0)   # noqa: E731  (s^3 / (s^3 + 1) without overflow)
        mag, phase, _ = fracpp.frequency_response(g, w)
        np.testing.assert_allclose(mag, np.abs(ref(1j * w)), rtol=1e-12)
        np.testing.assert_allclose(np.exp(1j * phase), ref(1j * w) / np.abs(ref(1j * w)), atol=1e-12)
        np.testing.assert_allclose(g(s), ref(s), rtol=1e-12)
        np.testing.assert_allclose(g(1j * w), ref(1j * w), rtol=1e-12)


def test_ctrl_c_interrupts_a_long_step_response():
    # 2e6 samples of a fractional step response take > 20 s (about 15 us each by NILT); the
    # C++ loop polls the interpreter's signals and raises KeyboardInterrupt within a few ms.
    g = fracpp.tf("1/(s^0.5 + 1)")
    t = np.linspace(0.0, 100.0, 2_000_000)
    assert interrupted_after(0.2, lambda: fracpp.step_response(g, t)) < 3.0
    assert fracpp.step_response(g, t[:5]).outputs.shape[-1] == 5  # the next call runs normally
