"""Property suite (issue 11) over fracpp's transfer functions: the constructors (strings, arrays,
explicit exponents), the algebra, evaluation, frequency responses, poles, zeros, stability,
margins, DC gain and the time responses, with random and hostile input.

Each example runs through :class:`strategies.Guard` (a worker process with a time limit), so a
crash or a hang is a failing example, not a dead or stuck test run. The check functions below run
in the worker and raise AssertionError on a contract violation. References are independent:
numpy.polyval, scipy.signal for integer-order step responses, the closed-form bounds of Simon
(2015) on the Mittag-Leffler function for FO step responses.
"""
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from scipy import signal

import fracpp
from strategies import (PROPS, REFUSED, Guard, attempt, complex_points, finite, fotf_terms, hostile_arrays,
                        hostile_floats, hostile_texts, hostile_times, integer_polys, stable_first_order,
                        successful_fields_finite, tf_expressions)

OMEGA = np.array([0.0, 1e-3, 0.1, 1.0, 10.0, 1e3])
POINTS = np.array([1j, 0.5 + 2j, 3.0, -1 + 0.5j, 10j])


@pytest.fixture(scope="module")
def guard():
    g = Guard()
    yield g
    g.close()


# --- checks (run in the worker) ----------------------------------------------------------------
def _check_fotf(G, what):
    """What every constructed transfer function must satisfy: finite terms and delay, a string
    form, no NaN in evaluation or frequency response where the value is defined."""
    for c, e in (G.num_terms(), G.den_terms()):
        finite(c, f"{what} coefficients")
        finite(e, f"{what} exponents")
        assert np.all(e >= 0), f"{what} has negative exponents {e}"
    finite(G.delay, f"{what} delay")
    assert str(G).strip()
    fr = attempt(fracpp.frequency_response, G, OMEGA[1:])
    if fr is not REFUSED:
        finite(fr.magnitude, f"|{what}(jw)|", allow_inf=True)
        finite(fr.phase, f"arg {what}(jw)")


def check_tf_text(text):
    G = attempt(fracpp.tf, text)
    if G is not REFUSED:
        _check_fotf(G, f"tf({text!r})")


def check_tf_arrays(num, den):
    G = attempt(fracpp.tf, num, den)
    if G is not REFUSED:
        _check_fotf(G, "tf(num, den)")


def check_fotf_arrays(nc, ne, dc, de, delay):
    G = attempt(fracpp.Fotf, nc, ne, dc, de, delay)
    if G is not REFUSED:
        _check_fotf(G, "Fotf(...)")


def _conditioned_gap(value, num, den, s, rtol):
    """|value - N/D| against rtol times the condition of N/D at s (sums of the terms' moduli)."""
    with np.errstate(all="ignore"):
        N, D = np.polyval(num, s), np.polyval(den, s)
        Na, Da = np.polyval(np.abs(num), abs(s)), np.polyval(np.abs(den), abs(s))
        ref = N / D
        scale = Na / abs(D) + abs(N) * Da / abs(D) ** 2
    return abs(value - ref), rtol * scale + 1e-300


def check_polyval(num, den, points):
    G = fracpp.tf(num, den)
    for s in points:
        gap, bound = _conditioned_gap(G(s), np.array(num), np.array(den), s, 1e-12)
        assert gap <= bound, f"G({s}) = {G(s)}, polyval gives gap {gap} > {bound}"


def _terms_value(G, s):
    """N(s), D(s) and the moduli sums of their terms, from the terms (numpy, principal powers)."""
    (b, beta), (a, alpha) = G.num_terms(), G.den_terms()
    N = np.sum(b * s ** beta)
    D = np.sum(a * s ** alpha)
    return N, D, np.sum(np.abs(b) * abs(s) ** beta), np.sum(np.abs(a) * abs(s) ** alpha)


def check_string_round_trip(nc, ne, dc, de, delay):
    G = attempt(fracpp.Fotf, nc, ne, dc, de, delay)
    if G is REFUSED:
        return
    H = fracpp.tf(str(G))
    assert abs(H.delay - G.delay) <= 1e-11 * max(1.0, G.delay)
    for s in POINTS:
        N, D, Na, Da = _terms_value(G, s)
        bound = 1e-10 * (Na / abs(D) + abs(N) * Da / abs(D) ** 2) * abs(np.exp(-G.delay * s))
        gap = abs(H(s) - G(s))
        assert gap <= bound + 1e-300, f"tf(str(G)) differs at s={s}: {H(s)} vs {G(s)} ({str(G)!r})"


def check_algebra_pointwise(t1, t2):
    G1, G2 = (attempt(fracpp.Fotf, *t) for t in (t1, t2))
    if G1 is REFUSED or G2 is REFUSED:
        return
    for s in POINTS:
        v1, v2 = G1(s), G2(s)
        if not (np.isfinite(v1) and np.isfinite(v2)) or abs(v1) > 1e100 or abs(v2) > 1e100:
            continue
        P = attempt(lambda: G1 * G2)
        if P is not REFUSED:
            # Each factor is exact to rounding in its terms; the product's terms are the
            # pairwise products, so the error is bounded by the product of the conditions.
            N1, D1, Na1, Da1 = _terms_value(G1, s)
            N2, D2, Na2, Da2 = _terms_value(G2, s)
            c = (Na1 * Na2 / abs(D1 * D2) + abs(N1 * N2) * Da1 * Da2 / abs(D1 * D2) ** 2) * abs(
                np.exp(-(G1.delay + G2.delay) * s))
            assert abs(P(s) - v1 * v2) <= 1e-10 * c + 1e-300, f"(G1*G2)({s}) = {P(s)}, G1 G2 = {v1 * v2}"
        if G1.delay == G2.delay:
            S = attempt(lambda: G1 + G2)
            if S is not REFUSED:
                N1, D1, Na1, Da1 = _terms_value(G1, s)
                N2, D2, Na2, Da2 = _terms_value(G2, s)
                c = ((Na1 * abs(D2) + Na2 * abs(D1) + Da1 * Da2 * (abs(N1 / D1) + abs(N2 / D2))) / abs(D1 * D2)
                     * abs(np.exp(-G1.delay * s)))
                assert abs(S(s) - (v1 + v2)) <= 1e-10 * c + 1e-300, f"(G1+G2)({s}) = {S(s)}, sum {v1 + v2}"


def check_analysis(nc, ne, dc, de, delay):
    G = attempt(fracpp.Fotf, nc, ne, dc, de, delay)
    if G is REFUSED:
        return
    for fn in (fracpp.poles, fracpp.zeros):
        r = attempt(fn, G)
        if r is not REFUSED:
            finite(r, fn.__name__)
    st_ = attempt(fracpp.stability, G)
    if st_ is not REFUSED:
        assert isinstance(st_.stable, bool)
        finite(st_.error, "stability.error")
        if st_.method == "matignon":   # +inf without poles (the minimum over no roots)
            finite(st_.margin_deg, "stability.margin_deg", allow_inf=True)
        assert attempt(fracpp.is_stable, G) == st_.stable
    k = attempt(fracpp.dcgain, G)
    if k is not REFUSED:
        finite(k, "dcgain", allow_inf=True)
    m = attempt(fracpp.stability_margins, G, 1e-2, 1e2, 50)
    if m is not REFUSED:
        finite([m.gm, m.pm], "margins gm, pm", allow_inf=True)
        finite([m.sm, m.wms], "margins sm, wms")
        if np.isfinite(m.gm):
            finite(m.wpc, "margins wpc (finite gm)")
        if np.isfinite(m.pm):
            finite(m.wgc, "margins wgc (finite pm)")
    c = attempt(fracpp.commensurate_order, G)
    if c is not REFUSED and c.commensurate:
        assert c.lambda_ >= 1 and math.isfinite(c.fundamental_order)


def check_time_responses(nc, ne, dc, de, delay, times):
    G = attempt(fracpp.Fotf, nc, ne, dc, de, delay)
    if G is REFUSED:
        return
    stable = attempt(fracpp.is_stable, G)
    for fn in (fracpp.step_response, fracpp.impulse_response):
        r = attempt(fn, G, times)
        if r is REFUSED:
            continue
        t = np.asarray(r.time)
        y = np.asarray(r.outputs)
        assert y.shape == t.shape
        if r.success:
            # An unstable response may overflow where its true value does; an impulse response
            # is inf at t = L when the relative order is below 1 (documented).
            defined = t != G.delay if fn is fracpp.impulse_response else np.ones(t.shape, bool)
            finite(y[defined], f"{fn.__name__} outputs", allow_inf=stable is not True)
        else:
            assert str(r.message).strip()


def check_forced(nc, ne, dc, de, delay, times, inputs):
    G = attempt(fracpp.Fotf, nc, ne, dc, de, delay)
    if G is REFUSED:
        return
    r = attempt(fracpp.forced_response, G, times, inputs)
    if r is not REFUSED:
        successful_fields_finite(r, [], "forced_response")
        if r.success and attempt(fracpp.is_stable, G) is True:
            finite(r.outputs, "forced_response outputs")


def check_step_inside_simon_bounds(K, a, alpha, times):
    # y(t) = K (1 - E_alpha(-t^alpha / a)), and for 0 < alpha < 1, x >= 0 (Simon 2015, thm 4):
    # 1 / (1 + Gamma(1 - alpha) x) <= E_alpha(-x) <= 1 / (1 + x / Gamma(1 + alpha)).
    G = fracpp.tf([K], [0.0], [a, 1.0], [alpha, 0.0])
    assert fracpp.dcgain(G) == pytest.approx(K, rel=1e-15)
    t = np.asarray(times)
    r = fracpp.step_response(G, t)
    assert r.success, r.message
    x = t ** alpha / a
    lo = 1 - 1 / (1 + x / math.gamma(1 + alpha))
    hi = 1 - 1 / (1 + math.gamma(1 - alpha) * x)
    z = np.asarray(r.outputs) / K
    assert np.all(z >= lo - 1e-8) and np.all(z <= hi + 1e-8), (t, z, lo, hi)


def check_integer_step_against_scipy(zeros, poles, gain, t_end):
    num = gain * np.real(np.poly(zeros)) if len(zeros) else np.array([gain])
    den = np.real(np.poly(poles))
    t = np.linspace(0, t_end, 41)
    r = fracpp.step_response(fracpp.tf(num.tolist(), den.tolist()), t)
    _, y = signal.step(signal.lti(num, den), T=t)
    assert r.success, r.message
    scale = max(1.0, float(np.max(np.abs(y))))
    assert np.max(np.abs(r.outputs - y)) <= 1e-7 * scale
    # The final value theorem: a stable loop settles at dcgain = num(0) / den(0).
    assert fracpp.dcgain(fracpp.tf(num.tolist(), den.tolist())) == pytest.approx(num[-1] / den[-1], rel=1e-12)


def check_state_space(alpha, A, B, C, D):
    sys = attempt(fracpp.ss, alpha, A, B, C, D)
    if sys is REFUSED:
        return
    for name in ("eigenvalues", "poles"):
        v = attempt(getattr(sys, name))
        if v is not REFUSED:
            finite(v, name)
    s = attempt(sys.is_stable)
    assert s is REFUSED or isinstance(s, (bool, np.bool_))
    fr = attempt(sys.frequency_response, [0.1, 1.0, 10.0])
    if fr is not REFUSED:
        finite(fr.magnitude, "ss |G(jw)|", allow_inf=True)
    r = attempt(fracpp.step_response, sys, np.linspace(0, 2, 21))
    if r is not REFUSED and r.success and s is True:
        finite(r.outputs, "ss step outputs")


def _irrational(terms):
    """The same terms with the exponents scaled by sqrt(2): no commensurate order."""
    nc, ne, dc, de, L = terms
    return nc, [e * math.sqrt(2) for e in ne], dc, [e * math.sqrt(2) for e in de], L


# --- properties --------------------------------------------------------------------------------
@PROPS
@given(text=st.one_of(tf_expressions, hostile_texts))
def test_tf_string_constructor_refuses_or_returns_a_usable_fotf(guard, text):
    guard(check_tf_text, text)


@PROPS
@given(num=hostile_arrays(), den=hostile_arrays())
def test_tf_array_constructor_refuses_or_returns_a_usable_fotf(guard, num, den):
    guard(check_tf_arrays, num, den)


@PROPS
@given(nc=hostile_arrays(4), ne=hostile_arrays(4), dc=hostile_arrays(4), de=hostile_arrays(4), delay=hostile_floats)
def test_fotf_constructor_refuses_or_returns_a_usable_fotf(guard, nc, ne, dc, de, delay):
    guard(check_fotf_arrays, nc, ne, dc, de, delay)


@PROPS
@given(polys=integer_polys(), points=st.lists(complex_points, min_size=1, max_size=4))
def test_integer_order_tf_evaluates_as_polyval(guard, polys, points):
    guard(check_polyval, *polys, points)


@PROPS
@given(terms=fotf_terms(max_terms=4))
def test_string_form_parses_back_to_the_same_function(guard, terms):
    guard(check_string_round_trip, *terms)


@PROPS
@given(t1=fotf_terms(), t2=fotf_terms(), same_delay=st.booleans())
def test_product_and_sum_evaluate_pointwise(guard, t1, t2, same_delay):
    if same_delay:
        t2 = t2[:4] + (t1[4],)
    guard(check_algebra_pointwise, t1, t2)


@PROPS
@given(terms=st.one_of(fotf_terms(max_terms=4), fotf_terms(max_order=20.0, grid=10), fotf_terms(grid=100),
                       fotf_terms(coeff=st.floats(1e-6, 1e6) | st.floats(-1e6, -1e-6)),
                       fotf_terms(max_order=3.0, grid=10).map(_irrational)))
def test_analysis_functions_refuse_or_return_finite_results(guard, terms):
    guard(check_analysis, *terms)


@PROPS
@given(terms=fotf_terms(), times=hostile_times)
def test_step_and_impulse_responses_refuse_or_return_finite_outputs(guard, terms, times):
    guard(check_time_responses, *terms, times)


@PROPS
@given(terms=fotf_terms(), n=st.integers(0, 6), data=st.data())
def test_forced_response_refuses_or_returns_finite_outputs(guard, terms, n, data):
    times = data.draw(st.one_of(hostile_times, st.just(list(np.linspace(0, 5, n)))))
    inputs = data.draw(st.one_of(hostile_arrays(), st.lists(st.floats(-5, 5), min_size=n, max_size=n)))
    guard(check_forced, *terms, times, inputs)


@PROPS
@given(params=stable_first_order(), times=st.lists(st.floats(1e-3, 1e4), min_size=1, max_size=6))
def test_fo_step_response_lies_inside_the_mittag_leffler_bounds(guard, params, times):
    guard(check_step_inside_simon_bounds, *params, times)


@st.composite
def _stable_integer_system(draw):
    re = st.floats(-3, -0.2)
    n_real = draw(st.integers(0, 3))
    n_pairs = draw(st.integers(0 if n_real else 1, 1))
    poles = [draw(re) for _ in range(n_real)]
    for _ in range(n_pairs):
        p = complex(draw(re), draw(st.floats(0.1, 3)))
        poles += [p, p.conjugate()]
    zeros = draw(st.lists(st.floats(-3, 3), max_size=len(poles) - 1))
    gain = draw(st.floats(0.2, 5) | st.floats(-5, -0.2))
    return zeros, poles, gain


@PROPS
@given(system=_stable_integer_system(), t_end=st.floats(1, 30))
def test_integer_order_step_response_matches_scipy_and_settles_at_dcgain(guard, system, t_end):
    guard(check_integer_step_against_scipy, *system, t_end)


def _matrix(rows, cols):
    return st.lists(st.lists(hostile_floats | st.floats(-3, 3), min_size=cols, max_size=cols),
                    min_size=rows, max_size=rows)


@PROPS
@given(n=st.integers(1, 3), alpha=st.one_of(hostile_floats, st.floats(0.05, 1.95)), data=st.data())
def test_state_space_constructor_and_analysis(guard, n, alpha, data):
    A = data.draw(st.one_of(_matrix(n, n), _matrix(n, n + 1), hostile_arrays()))
    B = data.draw(st.one_of(_matrix(n, 1), _matrix(1, n)))
    C = data.draw(st.one_of(_matrix(1, n), _matrix(n, 1)))
    D = data.draw(st.one_of(st.none(), _matrix(1, 1)))
    guard(check_state_space, alpha, A, B, C, D)
