"""Property suite (issue 11) over fracpp's MIMO layer (tf_matrix, rga, rga_pairing, decoupler)
and the identification entry points (fits, frequency-point models, limit-cycle analysis, relay
experiments), with random and hostile input.

Examples run in the worker of :class:`strategies.Guard` (time limit, crash detection). References:
the RGA as G * inv(G)^T with numpy, row and column sums 1; the decoupled loop P(s) D(s) built from
the elements' values with numpy (diagonal where the decoupler claims exactness).
"""
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import fracpp
from fracpp import identify
from strategies import (PROPS, REFUSED, Guard, attempt, finite, fotf_terms, hostile_arrays, hostile_floats,
                        hostile_texts, successful_fields_finite, tf_expressions)

POINTS = np.array([0.3j, 1j, 0.5 + 2j])


@pytest.fixture(scope="module")
def guard():
    g = Guard()
    yield g
    g.close()


# --- checks (run in the worker) ----------------------------------------------------------------
def check_tf_matrix(elements):
    P = attempt(fracpp.tf_matrix, elements)
    if P is REFUSED:
        return
    assert P.shape == (len(elements), len(elements[0]))
    k = attempt(P.dcgain)
    if k is not REFUSED:
        finite(k, "dcgain", allow_inf=True)
    r = attempt(fracpp.rga, P)
    if r is not REFUSED:
        finite(r, "rga", allow_inf=True)


def check_rga_numeric(M):
    r = attempt(fracpp.rga, M)
    if r is REFUSED:
        return
    G = np.asarray(M, dtype=float)
    finite(r, "rga of a numeric matrix")
    if G.shape[0] == G.shape[1] and np.linalg.cond(G) < 1e8:
        ref = G * np.linalg.inv(G).T
        np.testing.assert_allclose(r, ref, rtol=1e-8, atol=1e-8 * np.max(np.abs(ref)))
        np.testing.assert_allclose(np.sum(r, axis=0), 1.0, atol=1e-7 * np.max(np.abs(ref)))
        np.testing.assert_allclose(np.sum(r, axis=1), 1.0, atol=1e-7 * np.max(np.abs(ref)))
    p = attempt(fracpp.rga_pairing, M)
    if p is not REFUSED and G.shape[0] == G.shape[1]:
        pairs = list(p.pairs)
        assert sorted(i for i, _ in pairs) == list(range(G.shape[0]))
        assert sorted(j for _, j in pairs) == list(range(G.shape[1]))


def _fotfs(terms):
    out = []
    for t in terms:
        g = attempt(fracpp.Fotf, *t)
        if g is REFUSED:
            return None
        out.append(g)
    return out


def check_decoupler(terms, method):
    g = _fotfs(terms)
    if g is None:
        return
    P = fracpp.tf_matrix([[g[0], g[1]], [g[2], g[3]]])
    d = attempt(fracpp.decoupler, P, method)
    if d is REFUSED:
        return
    assert str(d.message).strip()
    assert isinstance(d.proper, bool) and isinstance(d.causal, bool) and isinstance(d.exact, bool)
    if d.D is None or not (d.proper and d.causal):
        return
    for s in POINTS:
        Ps = P(s)
        if not np.all(np.isfinite(Ps)) or np.max(np.abs(Ps)) > 1e50:
            continue
        Ds = attempt(d, s)
        if Ds is REFUSED:
            continue
        finite(Ds, "D(s)", allow_inf=True)
        if d.exact and method != "inverted" and np.all(np.isfinite(Ds)):
            # Off-diagonal of P D against the size of its terms (the cancellation it relies on).
            Q = Ps @ Ds
            scale = np.abs(Ps) @ np.abs(Ds)
            for i, j in ((0, 1), (1, 0)):
                assert abs(Q[i, j]) <= 1e-8 * scale[i, j] + 1e-300, (s, Q, str(d.message))


def check_fit(t, y, structure, method):
    r = attempt(identify.fit_model, structure, t, y, None, method)
    if r is REFUSED:
        return
    successful_fields_finite(r, ["param_vector", "cost", "sse", "aic", "fitted"], "fit_model")


def check_fopdt_points(K, omega, G):
    r = attempt(identify.fopdt_from_points, K, omega, G)
    if r is REFUSED:
        return
    successful_fields_finite(r, ["K", "T", "alpha", "L", "residual"], "fopdt_from_points")


def check_limit_cycle(u, y, dt):
    r = attempt(identify.analyze_limit_cycle, u, y, dt)
    if r is REFUSED:
        return
    successful_fields_finite(r, ["period", "omega", "amplitude", "G", "distortion"], "analyze_limit_cycle")


def check_relay(text, kind, amplitude, hysteresis, dt, t_max):
    G = attempt(fracpp.tf, text)
    if G is REFUSED:
        return
    relay = attempt(identify.Relay, kind, amplitude, hysteresis)
    if relay is REFUSED:
        return
    r = attempt(identify.relay_experiment, G, relay, dt, t_max)
    if r is REFUSED:
        return
    successful_fields_finite(r, ["period", "omega", "amplitude", "G"], "relay_experiment")
    if r.success:
        assert r.period > 0 and r.omega > 0


# --- properties --------------------------------------------------------------------------------
element = st.one_of(tf_expressions, hostile_texts, hostile_floats, st.sampled_from([None, [], "s", 1]))


@PROPS
@given(rows=st.integers(1, 3), cols=st.integers(1, 3), data=st.data())
def test_tf_matrix_refuses_or_builds_a_usable_matrix(guard, rows, cols, data):
    ragged = data.draw(st.booleans())
    elements = [data.draw(st.lists(element, min_size=1 if ragged else cols, max_size=cols + ragged))
                for _ in range(rows)]
    guard(check_tf_matrix, elements)


@PROPS
@given(n=st.integers(1, 4), m=st.integers(1, 4), data=st.data())
def test_rga_of_a_numeric_matrix_is_g_times_inverse_transpose(guard, n, m, data):
    entry = st.one_of(st.floats(-10, 10), hostile_floats)
    M = data.draw(st.one_of(st.lists(st.lists(entry, min_size=m, max_size=m), min_size=n, max_size=n),
                            hostile_arrays(4)))
    guard(check_rga_numeric, M)


@PROPS
@given(terms=st.lists(fotf_terms(max_terms=2, max_order=2.0), min_size=4, max_size=4),
       method=st.sampled_from(["ideal", "simplified", "inverted", "bogus"]))
def test_decoupler_reports_its_verdict_and_decouples_where_it_claims(guard, terms, method):
    guard(check_decoupler, terms, method)


# The order scans of the three-parameter-order structures cost seconds by design (a local fit per
# grid point: inverse_response by "scan" takes 9 s of CPU on 14 samples), so they stay out of a
# property with a 2 s limit; the scan is driven on the FOPDT structure.
FITS = [("fopdt", "scan"), ("fopdt", "joint"), ("two_order", "joint"), ("inverse_response", "joint"),
        ("bogus", "scan"), ("fopdt", "local"), ("fopdt", "")]


@PROPS
@given(n=st.integers(0, 30), fit=st.sampled_from(FITS), data=st.data())
def test_fit_model_refuses_or_returns_finite_parameters(guard, n, fit, data):
    structure, method = fit
    t = data.draw(st.one_of(st.just(list(np.arange(n) * 0.5)), st.lists(hostile_floats, min_size=n, max_size=n)))
    y = data.draw(st.one_of(st.lists(st.floats(-5, 5), min_size=n, max_size=n), hostile_arrays(8)))
    guard(check_fit, t, y, structure, method)


@PROPS
@given(K=hostile_floats, omega=st.one_of(hostile_arrays(3), st.lists(st.floats(0.01, 10), min_size=1, max_size=3)),
       G=st.lists(st.builds(complex, st.floats(-5, 5), st.floats(-5, 5)) | st.builds(complex, hostile_floats, hostile_floats),
                  max_size=3))
def test_fopdt_from_points_refuses_or_returns_finite_parameters(guard, K, omega, G):
    guard(check_fopdt_points, K, omega, G)


@PROPS
@given(n=st.integers(0, 400), dt=st.one_of(st.floats(1e-3, 1), hostile_floats), data=st.data())
def test_limit_cycle_analysis_refuses_or_returns_finite_values(guard, n, dt, data):
    k = np.arange(n)
    period = data.draw(st.integers(2, 50))
    u = data.draw(st.one_of(st.just(list(np.sign(np.sin(2 * np.pi * k / period + 0.1)))),
                            st.lists(st.floats(-1, 1), min_size=n, max_size=n)))
    y = data.draw(st.one_of(st.just(list(np.sin(2 * np.pi * k / period))), st.lists(hostile_floats, min_size=n, max_size=n)))
    guard(check_limit_cycle, u, y, dt)


@PROPS
@given(text=st.sampled_from(["1/(s+1)", "exp(-s)/(2 s^0.5 + 1)", "1/(s^1.5+s+1)", "exp(-0.2s)/s", "s/(s+1)", "-1/(s+1)"]),
       kind=st.sampled_from(["ideal", "hysteresis", "biased", "fo_integrator", "bogus"]),
       amplitude=st.one_of(st.floats(0.1, 5), hostile_floats), hysteresis=st.one_of(st.floats(0, 0.5), hostile_floats),
       dt=st.one_of(st.floats(0.005, 2), hostile_floats), steps=st.integers(1, 20000))
def test_relay_experiment_refuses_or_returns_finite_results(guard, text, kind, amplitude, hysteresis, dt, steps):
    t_max = dt * steps if np.isfinite(dt) and 0 < dt < 10 else 100.0
    guard(check_relay, text, kind, amplitude, hysteresis, dt, t_max)

