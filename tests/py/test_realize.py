"""Decoupler elements and whole decouplers as real-time discrete filters (fracpp.realize_filter,
fracpp.DecouplerFilter) against closed forms and an independent scipy implementation."""
import itertools

import numpy as np
import pytest
from scipy import signal

import fracpp
from fracpp import tf, tf_matrix

from mimo_cases import EX1, EX1_F, EX2


def realized_response(r, w):
    """H(e^{jw dt}) of a RealizedFilter from its parts, with scipy: SOS, delay line, FIR."""
    _, h = signal.sosfreqz(np.array(r.filter.sos), worN=w * r.dt)
    fir = np.polyval(r.delay_taps[::-1], np.exp(-1j * w * r.dt))
    return h * fir * np.exp(-1j * w * r.dt * r.delay_line_samples)


def test_realize_filter_reports_the_error_including_its_delay():
    L, dt = 0.537, 0.01  # 53.7 samples
    g = tf("0.5*exp(-0.537s)/(2s^0.5+1)")
    r = fracpp.realize_filter(g, dt=dt, omega_b=1e-2)
    assert r.delay_samples == 54  # round(L / dt), as before
    assert r.delay_line_samples + r.fractional_delay == pytest.approx(L / dt, abs=1e-9)
    assert 1.0 <= r.fractional_delay < 2.0  # the cubic Lagrange FIR centred on its taps
    # Lagrange of order 3 is exact on cubics: sum h_n n^p = d^p
    n = np.arange(r.delay_taps.size)
    for p in range(4):
        assert np.sum(r.delay_taps * n ** p) == pytest.approx(r.fractional_delay ** p, rel=1e-12)
    exact = 0.5 * np.exp(-1j * r.omega * L) / (2 * (1j * r.omega) ** 0.5 + 1)
    err = np.abs(realized_response(r, r.omega) - exact) / np.abs(exact)
    np.testing.assert_allclose(err, r.relative_error_with_delay, rtol=1e-6, atol=1e-10)
    assert r.max_relative_error_with_delay == pytest.approx(np.max(err), rel=1e-6)
    # worst at the band edges, a decade inside Oustaloup's own band (about 5 % for f = 0.5)
    assert r.max_relative_error_with_delay < 0.06
    assert r.relative_error_with_delay[100] < 0.005


def test_realize_filter_cfe_and_bad_input():
    r = fracpp.realize_filter(tf("1/(s^0.5+1)"), dt=0.01, omega_b=5.0, omega_h=60.0, order=8, approximation="cfe")
    exact = 1 / ((1j * r.omega) ** 0.5 + 1)
    _, h = signal.sosfreqz(np.array(r.filter.sos), worN=r.omega * 0.01)
    np.testing.assert_allclose(np.abs(h - exact) / np.abs(exact), r.relative_error, rtol=1e-6, atol=1e-10)
    assert r.max_relative_error < 0.05
    with pytest.raises(ValueError, match="approximation must be"):
        fracpp.realize_filter(tf("1/(s+1)"), dt=0.01, approximation="pade")
    with pytest.raises(ValueError, match="omega_b < omega_h"):
        fracpp.realize_filter(tf("1/(s+1)"), dt=0.01, omega_b=1.0, omega_h=0.5)
    with pytest.raises(ValueError, match="dt must be > 0"):
        fracpp.realize_filter(tf("1/(s+1)"), dt=0.0)
    with pytest.raises(ValueError, match="Fotf element"):
        fracpp.realize_filter(1.0, dt=0.01)


class ScipyElement:
    """Independent runner of a RealizedFilter: input history, FIR on the delayed input, then
    scipy's sosfilt one sample at a time with its state."""

    def __init__(self, r):
        self.sos, self.taps, self.M = np.array(r.filter.sos), r.delay_taps, r.delay_line_samples
        self.zi = np.zeros((self.sos.shape[0], 2))
        self.hist = [0.0] * (self.M + self.taps.size)  # hist[j] = x_{n-1-j}
        g0 = np.prod(self.sos[:, 0] / self.sos[:, 3])
        self.feedthrough = g0 * self.taps[0] if self.M == 0 else 0.0

    def _v(self, x):
        xs = [x] + self.hist  # xs[lag] = x_{n-lag}
        return sum(h * xs[self.M + k] for k, h in enumerate(self.taps))

    def free(self):
        y, _ = signal.sosfilt(self.sos, [self._v(0.0)], zi=self.zi)
        return y[0]

    def step(self, x):
        y, self.zi = signal.sosfilt(self.sos, [self._v(x)], zi=self.zi)
        self.hist = [x] + self.hist[:-1]
        return y[0]


def series_reference(block, R):
    n = block.ninputs
    U = np.zeros_like(R)
    for i, j in itertools.product(range(n), range(n)):
        e = block.element(i, j)
        x = np.r_[np.zeros(e.delay_line_samples), R[:, j]][:R.shape[0]]
        U[:, i] += signal.sosfilt(np.array(e.filter.sos), signal.lfilter(e.delay_taps, [1.0], x))
    return U


@pytest.mark.parametrize("spec, dt", [(EX1, 0.05), (EX2, 0.07)])
def test_series_decoupler_filter_matches_scipy(spec, dt):
    res = fracpp.decoupler(tf_matrix(spec), "simplified")
    block = fracpp.DecouplerFilter(res, dt=dt)
    assert block.structure == "series" and block.ninputs == 2
    R = np.random.default_rng(1).standard_normal((600, 2))
    U = block.run(R)
    np.testing.assert_allclose(U, series_reference(block, R), atol=1e-10)
    block.reset()
    np.testing.assert_allclose(np.array([block.update(r) for r in R]), U, atol=1e-13)
    assert block.status().samples == 600 and block.status().success
    # whole-block error: the exact response is D(jw) of eq. 4.14 (example 1: no delays)
    if spec is EX1:
        w = block.omega
        s = 1j * w
        D = np.zeros((w.size, 2, 2), complex)
        D[:, 0, 0] = D[:, 1, 1] = 1
        D[:, 0, 1] = -EX1_F[0][1](s) / EX1_F[0][0](s)
        D[:, 1, 0] = -EX1_F[1][0](s) / EX1_F[1][1](s)
        np.testing.assert_allclose(block.exact_response(w), D, rtol=1e-12)
        H = block.frequency_response(w)
        err = np.linalg.norm(H - D, ord=2, axis=(1, 2)) / np.linalg.norm(D, ord=2, axis=(1, 2))
        np.testing.assert_allclose(err, block.relative_error, rtol=1e-8, atol=1e-12)
        assert block.max_relative_error < 0.05


def saturated_loop_reference(block, R, lower, upper):
    """The inverted structure u = sat(r + F u) (Dd = I) per sample, with the scipy runners and a
    brute-force search over all active sets."""
    n = block.ninputs
    F = {(i, j): ScipyElement(block.feedback_element(i, j)) for i in range(n) for j in range(n) if i != j}
    Fd = np.zeros((n, n))
    for (i, j), e in F.items():
        Fd[i, j] = e.feedthrough
    U = np.zeros_like(R)
    for k, r in enumerate(R):
        b = r.copy()
        for (i, j), e in F.items():
            b[i] += e.free()
        found = []
        for sets in itertools.product((-1, 0, 1), repeat=n):
            u = np.where(np.array(sets) > 0, upper, lower).astype(float)
            free = [i for i in range(n) if sets[i] == 0]
            if free:
                A = np.eye(n)[np.ix_(free, free)] - Fd[np.ix_(free, free)]
                fixed = [i for i in range(n) if sets[i] != 0]
                rhs = b[free] + Fd[np.ix_(free, fixed)] @ u[fixed]
                u[free] = np.linalg.solve(A, rhs)
            v = b + Fd @ u
            ok = all((sets[i] == 0 and lower[i] <= v[i] <= upper[i]) or (sets[i] > 0 and v[i] >= upper[i])
                     or (sets[i] < 0 and v[i] <= lower[i]) for i in range(n))
            if ok:
                found.append(u)
        assert len(found) >= 1
        U[k] = found[0]
        for (i, j), e in F.items():
            e.step(U[k, j])
    return U


def test_inverted_decoupler_filter_with_limits_matches_reference_loop():
    res = fracpp.decoupler(tf_matrix(EX1), "inverted")
    lower, upper = np.array([-0.5, -0.3]), np.array([0.5, 0.3])
    block = fracpp.DecouplerFilter(res, dt=0.05, lower=lower, upper=upper)
    assert block.structure == "inverted"
    R = np.repeat(np.array([[1.0, 0.2], [1.0, -0.8], [-0.3, 0.1]]), 150, axis=0)
    U = block.run(R)
    assert np.all(U >= lower) and np.all(U <= upper)
    np.testing.assert_allclose(U, saturated_loop_reference(block, R, lower, upper), atol=1e-10)
    st = block.status()
    assert st.success and 0 < st.saturated_samples < R.shape[0]
    # limits that are never hit reproduce the unlimited loop
    wide = fracpp.DecouplerFilter(res, dt=0.05, lower=-100.0, upper=100.0)
    np.testing.assert_allclose(wide.run(R), fracpp.DecouplerFilter(res, dt=0.05).run(R), atol=1e-13)
    assert wide.status().saturated_samples == 0


def test_decoupler_filter_refusals():
    with pytest.raises(ValueError, match="simplified"):
        fracpp.DecouplerFilter(fracpp.decoupler(tf_matrix(EX2), "inverted"), dt=0.1)
    with pytest.raises(ValueError, match=r"D\[0,1\].*improper"):
        fracpp.DecouplerFilter([[1.0, tf("s^0.5+1")], [0.0, 1.0]], dt=0.1)
    with pytest.raises(ValueError, match="FotfSum"):
        fracpp.DecouplerFilter([[1.0, tf("exp(-s)") + tf("1")], [0.0, 1.0]], dt=0.1)
    with pytest.raises(ValueError, match="square"):
        fracpp.DecouplerFilter([[1.0, 0.0]], dt=0.1)
    with pytest.raises(ValueError, match="diagonal"):
        fracpp.DecouplerFilter([[1.0, 0.0], [0.0, 0.0]], dt=0.1, structure="inverted")
    block = fracpp.DecouplerFilter([["1/(s+1)", 0.0], [0.0, "exp(-0.25s)"]], dt=0.1)
    with pytest.raises(ValueError, match="shape"):
        block.update([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="shape"):
        block.run(np.zeros((5, 3)))
    with pytest.raises(ValueError, match="finite"):
        block.update([np.nan, 0.0])


def test_inverted_block_error_and_why_example_2_is_refused():
    # example 1: the block's exact response is (I - F)^-1 of figure 4.4, from the closed forms
    res = fracpp.decoupler(tf_matrix(EX1), "inverted")
    block = fracpp.DecouplerFilter(res, dt=0.05)
    w = block.omega
    s = 1j * w
    d12, d21 = -EX1_F[0][1](s) / EX1_F[0][0](s), -EX1_F[1][0](s) / EX1_F[1][1](s)
    Deq = np.stack([np.stack([np.ones_like(s), d12], -1), np.stack([d21, np.ones_like(s)], -1)], -2)
    Deq /= (1 - d12 * d21)[:, None, None]
    np.testing.assert_allclose(block.exact_response(w), Deq, rtol=1e-10)
    err = np.linalg.norm(block.frequency_response(w) - Deq, ord=2, axis=(1, 2)) / np.linalg.norm(Deq, ord=2, axis=(1, 2))
    np.testing.assert_allclose(err, block.relative_error, rtol=1e-8, atol=1e-12)
    assert block.max_relative_error < 0.05
    # example 2: with the eq. 4.20 delays inside the loop, P (I - F)^-1 is far from diagonal, which is
    # why DecouplerFilter refuses that design and points to the simplified one
    res2 = fracpp.decoupler(tf_matrix(EX2), "inverted")
    F = [[res2.feedback[i, j] for j in range(2)] for i in range(2)]
    forced = fracpp.DecouplerFilter(F, dt=0.1, structure="inverted")
    w2 = np.logspace(-3, np.log10(0.3), 50)
    PD = tf_matrix(EX2)(1j * w2) @ forced.exact_response(w2)
    assert np.max(np.abs(PD[:, 0, 1])) > 1.0
