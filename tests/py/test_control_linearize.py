"""FO feedback linearization (section 3.4.4) and the chuck heater's linearization (section 5.5):
closed-form linearizing controls, the Mittag-Leffler response of the linearized closed loop
(mpmath), the chuck heater's y-v map (scipy brentq on eq. 5.9's static equation) and its
transient against a Grunwald-Letnikov simulation written here, failing conditions, bad input."""
import mpmath
import numpy as np
import pytest
from scipy.optimize import brentq

import fracpp
from fracpp import control, identify


def pendulum(alpha=0.8, g=None):
    return control.affine_fo_system(
        f=lambda x: [x[1], -np.sin(x[0])],
        g=g or (lambda x: [0.0, 2.0 + np.cos(x[0])]),
        h=lambda x: [x[0]], alpha=alpha, n_states=2)


BOX = [[a, b] for a in (-1.0, 0.0, 1.0) for b in (-1.0, 0.0, 1.0)]


def test_pendulum_control_is_the_closed_form():
    lc = control.feedback_linearize(pendulum(), x0=[0, 0], points=BOX)
    assert lc.kind == "input_output" and list(lc.relative_degree) == [2]
    np.testing.assert_allclose(lc.A, [[0, 1], [0, 0]], atol=1e-12)
    np.testing.assert_allclose(lc.B, [[0], [1]], atol=1e-12)
    rng = np.random.default_rng(3)
    for x1, x2, v in rng.uniform(-1, 1, (10, 3)):
        u = lc.evaluate([x1, x2], [v])
        assert u[0] == pytest.approx((v + np.sin(x1)) / (2 + np.cos(x1)), abs=1e-8)
    np.testing.assert_allclose(lc.transform([0.3, -0.2]), [0.3, -0.2], atol=1e-7)
    assert "LinearizingControl" in repr(lc)


def ml_mpmath(z, alpha, terms=150):
    """E_alpha(z) by its power series (eq. 5.12) in 40-digit arithmetic."""
    with mpmath.workdps(40):
        z = mpmath.mpf(z)
        return float(mpmath.fsum(z ** k / mpmath.gamma(alpha * k + 1) for k in range(terms)))


def test_closed_loop_matches_the_linear_mittag_leffler_response():
    # v = -2 z1 - 3 z2: D^alpha z = [0 1; -2 -3] z, eigenvalues -1 and -2, eigenvectors (1, -1), (1, -2).
    alpha, dt = 0.8, 0.005
    lc = control.feedback_linearize(pendulum(alpha), x0=[0, 0], points=BOX)
    t = dt * np.arange(601)
    resp = lc.simulate(t, x0=[0.5, 0.0], K=[[2.0, 3.0]])
    c = np.linalg.solve([[1, 1], [-1, -2]], [0.5, 0.0])
    exact = [c[0] * ml_mpmath(-tk ** alpha, alpha) + c[1] * ml_mpmath(-2 * tk ** alpha, alpha) for tk in t[::20]]
    tt, y = resp
    # The stepper's product-integration error at dt = 0.005 (measured 7e-6).
    np.testing.assert_allclose(y[0, ::20], exact, atol=5e-5)
    assert resp.states.shape == (2, t.size)


def test_input_state_text_example_eq_3_90():
    sys = control.affine_fo_system(
        f=lambda x: [-x[1], x[0] - 2 * np.sin(x[0] + x[1] + 0.5) + x[1] ** 2],
        g=lambda x: [0.0, 1.0], h=lambda x: [x[0]], alpha=0.6, n_states=2)
    lc = control.feedback_linearize(sys, [0, 0], BOX, kind="input_state", A=[[0, -1], [1, 0]])
    for x1, x2 in [(0.2, -0.9), (-1.0, 0.4)]:
        assert lc.evaluate([x1, x2], [0.7])[0] == pytest.approx(2 * np.sin(x1 + x2 + 0.5) - x2 ** 2 + 0.7, abs=1e-12)
    j = control.jacobian_linearization(sys, [0, 0], lc.u0)
    np.testing.assert_allclose(j.A, [[0, -1], [1 - 2 * np.cos(0.5), -2 * np.cos(0.5)]], atol=1e-8)
    np.testing.assert_allclose(j.residual, 0.0, atol=1e-12)


def test_failing_conditions_name_themselves():
    with pytest.raises(ValueError, match="relative degree of output 0 is not defined"):
        control.feedback_linearize(pendulum(g=lambda x: [x[0], 1.0]), [0, 0], BOX)
    with pytest.raises(ValueError, match="decoupling matrix"):
        control.feedback_linearize(pendulum(g=lambda x: [0.0, 1.0 + x[0]]), [0, 0], BOX)
    unmatched = control.affine_fo_system(f=lambda x: [x[1] + x[0] ** 2, 0.0], g=lambda x: [0.0, 1.0],
                                         h=lambda x: [x[0]], alpha=0.5, n_states=2)
    with pytest.raises(ValueError, match="chain rule"):
        control.feedback_linearize(unmatched, [0, 0], BOX)
    with pytest.raises(ValueError, match="not affine"):
        control.feedback_linearize(unmatched, [0, 0], BOX, kind="input_state")


def test_bad_input():
    with pytest.raises(ValueError, match="alpha"):
        control.feedback_linearize(pendulum(alpha=2.5), [0, 0])
    with pytest.raises(ValueError, match="x0"):
        control.feedback_linearize(pendulum(), [np.nan, 0])
    lc = control.feedback_linearize(pendulum(), [0, 0])
    with pytest.raises(ValueError, match="x"):
        lc.evaluate([np.nan, 0.0], [0.0])
    bad = control.affine_fo_system(f=lambda x: [0.0, 0.0, 0.0], g=lambda x: [0.0, 1.0], h=lambda x: [x[0]],
                                   alpha=0.5, n_states=2)
    with pytest.raises(ValueError, match="f must return shape"):
        control.feedback_linearize(bad, [0, 0])
    nan_f = control.affine_fo_system(f=lambda x: [x[1], np.nan if x[0] > 2 else -np.sin(x[0])],
                                     g=lambda x: [0.0, 1.0], h=lambda x: [x[0]], alpha=0.5, n_states=2)
    with pytest.raises(ValueError, match="must be finite at x"):
        control.feedback_linearize(nan_f, [0, 0], points=[[3.0, 0.0]])
    with pytest.raises(ValueError, match="not finite at x"):
        control.feedback_linearize(nan_f, [0, 0]).evaluate([3.0, 0.0], [0.0])
    with pytest.raises(ValueError, match="not strictly monotone"):
        control.static_inverse(lambda u: (-0.016 * u + 3.6) * u, 0.0, 150.0)
    with pytest.raises(ValueError, match="compensation"):
        control.compensated_loop(identify.chuck_heater(), control.fopi(1, 0.1, 0.8), [1.0], compensation="magic")


def static_y(u):  # eq. 5.9 at steady state with y = x - 10 (5.10), phi inactive on [0, 100]
    return (-0.016 * u + 3.6) * u - 10.0


def test_chuck_heater_yv_map_is_linear_over_the_range():
    lin = control.linearize_chuck_heater()
    assert (lin.v_min, lin.v_max) == pytest.approx((-10.0, 190.0))
    v = np.linspace(-10.0, 190.0, 81)
    u = lin.input(v)
    u_ref = [brentq(lambda s, vk=vk: static_y(s) - vk, 0.0, 100.0, xtol=1e-13) for vk in v]
    np.testing.assert_allclose(u, u_ref, atol=1e-8)
    # Linear to 1e-8 (the Brent tolerance) over the whole operating range.
    np.testing.assert_allclose(static_y(u), v, atol=1e-8)
    assert lin.input(500.0) == 100.0  # beyond the saturation: clamped


def gl_response(v, y0, dt, substeps=10, alpha=0.5, T=21.0):
    """D^alpha y = (v - y) / T (Caputo, y(0) = y0) by the implicit Grunwald-Letnikov rule."""
    h = dt / substeps
    vv = np.repeat(v, substeps)
    n = vv.size
    w = np.empty(n + 1)
    w[0] = 1.0
    for j in range(1, n + 1):
        w[j] = w[j - 1] * (1 - (alpha + 1) / j)
    ha = h ** alpha
    e = np.zeros(n + 1)  # y - y0
    for k in range(1, n + 1):
        hist = np.dot(w[1:k + 1], e[k - 1::-1])
        e[k] = (ha * (vv[k - 1] - y0) / T - hist) / (1 + ha / T)
    return y0 + e[::substeps]


def test_linearized_chuck_heater_transient_is_the_linear_fo_response():
    lin = control.linearize_chuck_heater()
    dt = 2.0
    v = np.repeat([20.0, 80.0, 150.0, 60.0], 100)
    plant = identify.chuck_heater(dt=dt, u0=lin.input(v[0]))
    y = np.r_[plant.output, plant.run(lin.input(v[1:]))]
    ref = gl_response(v[1:], v[0], dt)
    # GL (first order) against the stepper, which ramps each input change over dt / 10: measured
    # 0.07-0.13 (GL with 10 or 40 sub-steps); 1 % of the largest step is the bound.
    assert np.max(np.abs(y - ref)) < 0.7
    # Without the linearizing control the same power command misses by the curvature of eq. 5.9.
    y_raw = np.r_[identify.chuck_heater(dt=dt, u0=(v[0] + 10) / 2).output, identify.chuck_heater(
        dt=dt, u0=(v[0] + 10) / 2).run((v[1:] + 10) / 2)]
    assert np.max(np.abs(y_raw - ref)) > 20


def test_hammerstein_inverse_and_gain_compensations():
    u_nodes = np.linspace(0, 100, 6)
    model = identify.HammersteinModel(u_nodes, static_y(u_nodes), T=21.0, alpha=0.5)
    inv = control.hammerstein_inverse(model)
    v = np.linspace(-10, 190, 201)
    y = static_y(inv(v))
    # Piecewise-linear interpolation of a quadratic: |y - v| <= |p''| h^2 / 8 = 0.032 * 20^2 / 8.
    assert np.max(np.abs(y - v)) <= 0.032 * 400 / 8 + 1e-9
    np.testing.assert_allclose(static_y(inv(static_y(u_nodes))), static_y(u_nodes), atol=1e-9)
    gains = model.gains
    # At the nodes, K_a and K_p compensations are exact (eqs. 3.81, 3.82 solved for u).
    yn = static_y(u_nodes)
    np.testing.assert_allclose(control.gain_compensation(gains, "absolute", yn[1:]), u_nodes[1:], atol=1e-9)
    np.testing.assert_allclose(control.gain_compensation(gains, "potential", yn[:-1]), u_nodes[:-1], atol=1e-9)
    # K_r from the low end: u = u_l + (v - T_l) / K_r(v), the closed form at a node.
    kr = (yn[3] - yn[2]) / 20.0
    assert control.gain_compensation(gains, "relative", yn[2]) == pytest.approx(min(100, (yn[2] + 10) / kr))


def test_compensated_loops_track_set_points_with_saturation():
    u_nodes = np.linspace(0, 100, 6)
    model = identify.HammersteinModel(u_nodes, static_y(u_nodes), T=21.0, alpha=0.5)
    tuning = control.tune_fopi(model.linear, omega_c=0.05, phase_margin=60)
    assert tuning.success, tuning.message
    # Steps the saturated input can follow: D^0.5 settles like t^-1/2, so a step to near the top
    # of the range is limited by u = 100 % for far longer than a segment.
    reference = np.repeat([20.0, 50.0], 800)
    runs = {}
    for comp in ("linearizing", "gain_scheduled"):
        runs[comp] = control.compensated_loop(identify.chuck_heater(dt=1.0), tuning.controller, reference,
                                              compensation=comp, inverse=control.hammerstein_inverse(model),
                                              gains=model.gains)
        r = runs[comp]
        assert np.all((r.inputs >= 0) & (r.inputs <= 100))
        assert len(r.metrics) == 2 and list(r.segment_start) == [0, 800]
        for k in (799, 1599):  # integral action: the set point at the end of each segment
            assert abs(r.outputs[k] - reference[k]) < 2.0
    fl = runs["linearizing"]
    assert np.all((fl.pi_outputs >= -10 - 1e-9) & (fl.pi_outputs <= 190 + 1e-9))
    # Metrics of the first segment against an IAE computed here from the samples.
    e = np.abs(reference[:800] - fl.outputs[:800])
    assert fl.metrics[0].iae == pytest.approx((getattr(np, "trapezoid", None) or np.trapz)(e, fl.time[:800]), rel=1e-9)


def test_study_cli_writes_figures_and_table(tmp_path, capsys):
    from fracpp.cli import main

    assert main(["linearization-study", "--out", str(tmp_path)]) == 0
    for name in ("yv_maps.png", "linearized_response.png", "closed_loop.png", "report.md"):
        assert (tmp_path / name).stat().st_size > 0
    report = (tmp_path / "report.md").read_text()
    assert "| set point |" in report and "| compensation |" in capsys.readouterr().out
    rows = {line.split("|")[1].strip(): float(line.split("|")[2]) for line in report.splitlines()
            if line.startswith("| feedback") or line.startswith("| Jacobian")}
    assert rows["feedback linearization (model, eq. 5.9 inverted)"] < 1e-3
    # The tangent at u0 = 50 (y0 = 130, slope 2): u = 50 + (v - 130) / 2 gives
    # y - v = -0.016 (u - 50)^2, largest at u = 0 (v = 30): 40 of the range 200, i.e. 20 %.
    assert rows["Jacobian linearization at u0 = 50 %"] == pytest.approx(20.0, abs=1e-3)
