"""Relay-feedback identification: the dissertation's simulation cases (tables 5.1-5.4) against
the true plants, the FO integrator against an mpmath quadrature, a live source, and bad input."""
import math

import mpmath
import numpy as np
import pytest

import fracpp
from fracpp.identify import (Relay, relay_experiment, fopdt_from_relays, fopdt_from_points, describing_function,
                             analyze_limit_cycle)

INTEGER_PLANT = "12.8*exp(-s)/(16.7*s + 1)"
FO_PLANT = "12.8*exp(-s)/(16.7*s^0.5 + 1)"


def _check_point(r, G, mag_tol, phase_tol_deg):
    assert r.success, r.message
    truth = complex(G(1j * r.omega))
    assert abs(abs(r.G) / abs(truth) - 1) < mag_tol
    assert abs(math.degrees(np.angle(r.G / truth))) < phase_tol_deg


@pytest.mark.parametrize("kw", [dict(alpha=2.0), dict(alpha=0.0), dict(kind="nonsense"),
                                dict(kind="hysteresis"), dict(kind="biased", bias=1.0),
                                dict(kind="delay", delay=-1.0), dict(amplitude=0.0),
                                dict(kind="two_channel")])
def test_invalid_relay_parameters_raise_value_error_naming_them(kw):
    kw = dict(kw)
    kind = kw.pop("kind", "fo_integrator" if "alpha" in kw else "ideal")
    name = next(iter(kw), "kind")
    expected = {"kind": "kind", "hysteresis": "hysteresis", "biased": "bias", "two_channel": "integral_amplitude"}
    if kind in ("hysteresis", "two_channel") and not kw:
        name = expected[kind]
    with pytest.raises(ValueError, match=name):
        Relay(kind, **kw)


@pytest.mark.parametrize("alpha", [0.4, 1.6])
def test_fo_integrator_block_matches_riemann_liouville_integral(alpha):
    # I^alpha sin(w t) = 1/Gamma(alpha) int_0^t (t - tau)^(alpha - 1) sin(w tau) dtau (mpmath quad).
    w, dt = 1.3, 0.01
    block = Relay("fo_integrator", alpha=alpha).block(dt)
    v = []
    for k in range(1001):
        block.update(math.sin(w * k * dt))
        v.append(block.switching_input)
    for k in (250, 600, 1000):
        t = k * dt
        ref = mpmath.quad(lambda s: (t - s) ** (alpha - 1) * mpmath.sin(w * s), [0, t]) / mpmath.gamma(alpha)
        assert abs(v[k] - float(ref)) < 2e-4 * max(1.0, abs(float(ref)))


def test_describing_functions_closed_forms():
    A, w = 0.9, 2.0
    assert describing_function(Relay("ideal", amplitude=2.0), A, w) == pytest.approx(8 / (math.pi * A))
    tc = Relay("two_channel", amplitude=1.0, integral_amplitude=2.0)
    assert tc.describing_function(A, w) == pytest.approx(4 / (math.pi * A) * (1 - 2j))
    assert tc.predicted_phase(A, w) == pytest.approx(-math.pi + math.atan(2.0))
    fo = Relay("fo_integrator", alpha=1.5)
    assert fo.predicted_phase(A, w) == pytest.approx(-math.pi + 1.5 * math.pi / 2)


def test_table51_integer_plant_every_variant_and_refinement():
    G = fracpp.tf(INTEGER_PLANT)
    relays = [Relay("ideal"), Relay("hysteresis", hysteresis=0.1), Relay("delay", delay=1.0), Relay("integrator"),
              Relay("two_channel", integral_amplitude=2.0), Relay("fo_integrator", alpha=0.8)]
    results = [relay_experiment(G, r, dt=0.01) for r in relays]
    for r in results:
        _check_point(r, G, 1e-3, 0.1)
        # integer-order FOPDT from this one point (eqs. 3.43-3.44) with the true K: within 2 %
        f = fopdt_from_relays(r, K=12.8, alpha=1)
        assert f.success, f.message
        assert f.T == pytest.approx(16.7, rel=0.02)
        assert f.L == pytest.approx(1.0, rel=0.02)
        # the describing-function view is reported beside it
        assert r.df_phase == pytest.approx(r.relay.predicted_phase(r.amplitude, r.omega))
    # Shen's ratio from a biased relay (eq. 3.69); dt = 0.002 keeps the duty cycle's quantisation
    # small against the limit cycle's small mean input
    rb = relay_experiment(G, Relay("biased", bias=0.2), dt=0.002, settle_periods=30, min_periods=6)
    assert rb.success, rb.message
    assert rb.dc_gain == pytest.approx(12.8, rel=0.005)
    f = fopdt_from_relays(results + [rb], alpha=1)
    assert f.success and not f.refined
    assert "unreliable" not in f.message and "unchecked" not in f.message  # converged here
    assert f.K == pytest.approx(12.8, rel=0.005)
    assert f.T == pytest.approx(16.7, rel=0.02)
    assert f.L == pytest.approx(1.0, rel=0.02)
    f = fopdt_from_relays(results, K=12.0, alpha=1, refine=True)
    assert f.success and f.refined, f.message
    assert f.K == pytest.approx(12.8, rel=0.005)
    assert f.T == pytest.approx(16.7, rel=0.005)
    assert f.L == pytest.approx(1.0, rel=0.005)
    assert isinstance(f.model, fracpp.Fotf) and f.model.delay == pytest.approx(f.L)


@pytest.mark.parametrize("alpha", [0.1, 0.7, 1.3, 1.9])
def test_table52_fo_integrator_relay_sweep(alpha):
    G = fracpp.tf(INTEGER_PLANT)
    r = relay_experiment(G, Relay("fo_integrator", alpha=alpha), dt=0.05 if alpha > 1.4 else 0.01, t_max=20000)
    _check_point(r, G, 1e-2, 1.0)
    assert r.df_phase == pytest.approx(-math.pi + alpha * math.pi / 2)


@pytest.mark.parametrize("noise", [0.0, 0.007])
def test_table53_fo_plant_four_parameters(noise):
    # noise 0.007 is 1 % of the output's oscillation amplitude (about 0.7)
    G = fracpp.tf(FO_PLANT)
    eps = 0.05 if noise else 0.0
    relays = [Relay("hysteresis", hysteresis=eps) if eps else Relay("ideal"), Relay("hysteresis", hysteresis=0.1),
              Relay("integrator", hysteresis=eps), Relay("delay", delay=0.5, hysteresis=eps),
              Relay("biased", bias=0.2, hysteresis=eps)]
    res = [relay_experiment(G, r, dt=0.002, noise=noise, seed=3, min_periods=6) for r in relays]
    # the FO-integrator relay reaches a low-frequency point (phase -45 deg), which conditions K
    res.append(relay_experiment(G, Relay("fo_integrator", alpha=1.5, hysteresis=eps), dt=0.01, noise=noise,
                                seed=4, t_max=5000))
    for r in res:
        _check_point(r, G, 5e-3, 0.3)
        if noise:
            assert r.noise_level == pytest.approx(noise, rel=0.1)
    # T, alpha, L from the ideal and hysteresis points (eqs. 3.71-3.72, 3.68) with the true K
    f0 = fopdt_from_relays(res[:2], K=12.8)
    assert f0.success, f0.message
    tol = 0.03 if noise else 0.01
    assert f0.T == pytest.approx(16.7, rel=tol)
    assert f0.alpha == pytest.approx(0.5, rel=tol)
    assert f0.L == pytest.approx(1.0, rel=tol)
    # Shen's ratio around this FO plant has not converged within the experiment (the mean of
    # the cycle settles like a power of time): far from the true K, and the direct solution
    # says so
    direct = fopdt_from_relays(res)
    assert abs(direct.shen_gain / 12.8 - 1) > 0.1
    assert "unreliable" in direct.message
    # K known (a step test's), held: T, alpha, L refined on the cycles
    fk = fopdt_from_relays(res, K=12.8, refine=True, refine_K=False)
    assert fk.success and fk.refined and fk.K == 12.8, fk.message
    for value, truth in ((fk.T, 16.7), (fk.alpha, 0.5), (fk.L, 1.0)):
        assert value == pytest.approx(truth, rel=tol)
    with pytest.raises(ValueError, match="refine_K=False needs K"):
        fopdt_from_relays(res[:2], refine=True, refine_K=False)
    # all four from the experiments alone (K refined from Shen's ratio)
    f = fopdt_from_relays(res, refine=True)
    assert f.success, f.message
    assert f.shen_gain is not None
    for value, truth in ((f.K, 12.8), (f.T, 16.7), (f.alpha, 0.5), (f.L, 1.0)):
        assert value == pytest.approx(truth, rel=tol)


def test_fopdt_from_points_closed_form_roundtrip():
    # points of the exact model: the two-point solution recovers it
    K, T, a, L = 3.0, 5.0, 0.7, 0.4
    w = np.array([0.3, 2.0])
    G = K * np.exp(-1j * w * L) / (T * (1j * w) ** a + 1)
    f = fopdt_from_points(K, w, G)
    assert f.success
    assert (f.T, f.alpha, f.L) == pytest.approx((T, a, L), rel=1e-9)


class ZohPlant:
    """A live-source stand-in: exact ZOH sampling of K e^{-d dt s}/(T s + 1) around y = 20."""

    def __init__(self, K, T, d, dt):
        self.dt = dt
        self.a = math.exp(-dt / T)
        self.K = K
        self.x = 0.0
        self.buf = [0.0] * d
        self.time = 0.0

    def step(self, u):
        self.buf.append(u)
        ud = self.buf.pop(0)
        self.x = self.a * self.x + (1 - self.a) * self.K * ud
        self.time += self.dt
        return 20.0 + self.x


def test_live_source_with_negative_gain_and_auto_sign():
    src = ZohPlant(-3.0, 16.7, 100, 0.01)
    r = relay_experiment(src, Relay("hysteresis", hysteresis=0.02), sign="auto", t_max=500)
    assert r.success, r.message
    assert r.sign == -1
    assert r.reference == pytest.approx(20.0)
    G = fracpp.tf("-3*exp(-s)/(16.7*s + 1)")
    _check_point(r, G, 1e-3, 0.1)


def test_bad_experiments_are_results_not_exceptions():
    G = fracpp.tf(INTEGER_PLANT)
    r = relay_experiment(G, Relay("ideal"), dt=0.01, sign=-1, t_max=100)
    assert not r.success and "no oscillation" in r.message
    r = relay_experiment(G, Relay("ideal"), dt=0.01, y_limits=(-0.5, 0.5))
    assert not r.success and "saturation" in r.message
    r = relay_experiment(G, Relay("ideal"), dt=0.01, t_max=8)
    assert not r.success and "time limit" in r.message
    f = fopdt_from_relays(r)
    assert not f.success and f.model is None


def test_bad_arguments_raise_value_error():
    G = fracpp.tf(INTEGER_PLANT)
    with pytest.raises(ValueError, match="dt"):
        relay_experiment(G, Relay("ideal"))
    with pytest.raises(ValueError, match="sign"):
        relay_experiment(G, Relay("ideal"), dt=0.01, sign=2)
    with pytest.raises(ValueError, match="source"):
        relay_experiment(object(), Relay("ideal"), dt=0.01)
    with pytest.raises(ValueError, match="t_max"):
        relay_experiment(G, Relay("ideal"), dt=0.01, t_max=-1)
    with pytest.raises(ValueError, match="y_limits"):
        relay_experiment(G, Relay("ideal"), dt=0.01, y_limits=(1, 0))


def test_analyze_limit_cycle_of_known_periodic_signals():
    # y = 2 cos(w t - 0.5) + 0.1 cos(3 w t + 1) against a held u = cos(w t) + 0.3 cos(3 w t):
    # G * hold = 2 e^{-0.5 j}, hold = e^{-j w dt/2} sinc(w dt/2) (the zero-order hold's harmonic)
    dt, P = 0.01, 3.14159
    w = 2 * math.pi / P
    t = np.arange(6000) * dt
    u = np.cos(w * t) + 0.3 * np.cos(3 * w * t)
    y = 2 * np.cos(w * t - 0.5) + 0.1 * np.cos(3 * w * t + 1)
    c = analyze_limit_cycle(u, y, dt, settle_periods=1)
    assert c.success, c.message
    x = w * dt / 2
    assert abs(c.G * np.exp(-1j * x) * math.sin(x) / x - 2 * np.exp(-0.5j)) < 1e-5
    assert c.period == pytest.approx(P, rel=1e-6)
    flat = analyze_limit_cycle(np.zeros(100), np.ones(100), dt)
    assert not flat.success and "no oscillation" in flat.message
    with pytest.raises(ValueError, match="same length"):
        analyze_limit_cycle(np.zeros(10), np.zeros(11), dt)


def test_analyze_limit_cycle_on_uneven_sampling_instants():
    # A square wave u = +-1 of period P switching at sample instants, y = 2 cos(w t - 0.5) +
    # 0.1 cos(3 w t + 1), sampled by a loop that runs up to 40 % late and misses every 23rd
    # period: over whole periods U1 = -4j/pi (closed form), Y1 = 2 e^{-0.5j}.
    P, dt = 3.14159, 0.005
    w = 2 * math.pi / P
    rng = np.random.default_rng(1)
    steps = dt * rng.uniform(0.6, 1.4, 6000)
    steps[22::23] = 3 * dt
    t = np.unique(np.concatenate([np.cumsum(np.r_[0.0, steps]), 0.5 * P * np.arange(17)]))
    t = t[t < 8 * P - 1e-3]
    u = np.where(np.mod(t + 1e-12, P) < 0.5 * P, 1.0, -1.0)
    y = 2 * np.cos(w * t - 0.5) + 0.1 * np.cos(3 * w * t + 1)
    c = analyze_limit_cycle(u, y, t=t, settle_periods=1)
    assert c.success, c.message
    assert c.period == pytest.approx(P, rel=1e-4)
    assert abs(c.G - 0.5 * math.pi * np.exp(1j * (0.5 * math.pi - 0.5))) < 2e-4 * math.pi / 2
    # on the nominal grid k dt the same samples give the wrong period
    wrong = analyze_limit_cycle(u, y, dt, settle_periods=1)
    assert not wrong.success or abs(wrong.period / P - 1) > 0.01
    with pytest.raises(ValueError, match="exactly one of dt"):
        analyze_limit_cycle(u, y)
    with pytest.raises(ValueError, match="exactly one of dt"):
        analyze_limit_cycle(u, y, dt, t=t)
    with pytest.raises(ValueError, match="strictly increasing"):
        analyze_limit_cycle(u, y, t=t[::-1])


class DeviceFault(Exception):
    pass


class FaultySource:
    dt = 0.1

    def __init__(self, fail_at, value=0.0):
        self.k, self.fail_at, self.value = 0, fail_at, value

    def step(self, u):
        self.k += 1
        if self.k >= self.fail_at:
            raise DeviceFault("link lost")
        return self.value


def test_live_source_faults_propagate_and_bad_output_is_value_error():
    with pytest.raises(DeviceFault, match="link lost"):
        relay_experiment(FaultySource(20), Relay("ideal"), t_max=100)

    class Text(FaultySource):
        def step(self, u):
            return "hot"

    with pytest.raises(ValueError, match="float"):
        relay_experiment(Text(10**9), Relay("ideal"), t_max=100)
    # a source that never responds: no oscillation, as a result
    r = relay_experiment(FaultySource(10**9, 1.0), Relay("ideal"), t_max=30)
    assert not r.success and "no oscillation" in r.message


def _suggested_dt(message):
    import re

    m = re.search(r"use dt <= ([0-9.eE+-]+) s", message)
    assert m, message
    return float(m.group(1))


def test_relay_cycle_set_by_the_sampling_is_a_failure_with_the_dt_to_use():
    # 1/(s+1) never reaches -180 degrees: an ideal relay around it oscillates only through the
    # sampling, at 2 dt (it switches every sample) whatever dt is; the "G" of such a cycle,
    # 0.0002-0.0076j at 313 rad/s, is not the plant's 1/(1 + 313j) = 1e-5-0.0032j.
    G = fracpp.tf("1/(s+1)")
    for dt in (0.01, 0.001):
        r = relay_experiment(G, Relay("ideal"), dt=dt, t_max=100 * dt / 0.01)
        assert not r.success
        assert "samples per period" in r.message and "set by the sampling" in r.message, r.message
        assert _suggested_dt(r.message) == pytest.approx(2 * dt / 16, rel=0.05)
        assert math.isnan(r.omega) and math.isnan(abs(r.G))


def test_relay_with_too_few_samples_per_period_fails_and_the_suggested_dt_measures_the_plant():
    # The README plant with dt = 100 s: a cycle of 2 samples (G 0.003-7.09j, the true G there
    # 2.78-2.01j); dt = 0.2 s: 14 samples per period, G 7 % off. Both fail and name a dt; at a
    # quarter of the suggested dt the measured point is the true G(j omega) (closed form)
    # within 2 %.
    G = fracpp.tf(FO_PLANT)
    r = relay_experiment(G, Relay("ideal"), dt=100.0, t_max=2000)
    assert not r.success and "set by the sampling" in r.message, r.message
    r = relay_experiment(G, Relay("ideal"), dt=0.2, t_max=600)
    assert not r.success and "samples per period" in r.message, r.message
    dt = _suggested_dt(r.message) / 4
    assert dt < 0.2 / 4
    ok = relay_experiment(G, Relay("ideal"), dt=dt, t_max=600)
    assert ok.success, ok.message
    assert ok.period / dt >= 16
    _check_point(ok, G, 0.02, 1.0)


def test_fo_integrator_relay_at_the_sampling_limit_fails_too():
    # The FO-integrator relay shares the experiment: alpha = 1.5 on the README plant at dt = 100 s
    # oscillates with 12 samples per period (G 5.61-3.40j against the true 5.68-2.65j): a
    # failure; at dt = 2 s (48 samples) the point is the closed-form G(j omega) within 1 %.
    G = fracpp.tf(FO_PLANT)
    relay = Relay("fo_integrator", alpha=1.5)
    r = relay_experiment(G, relay, dt=100.0, t_max=40000)
    assert not r.success and "samples per period" in r.message, r.message
    ok = relay_experiment(G, relay, dt=2.0, t_max=6000)
    _check_point(ok, G, 0.01, 0.5)
    with pytest.raises(ValueError, match="min_samples_per_period"):
        relay_experiment(G, relay, dt=2.0, min_samples_per_period=3)
