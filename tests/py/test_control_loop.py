"""fracpp.control.feedback_loop: closed-loop analysis of delayed FO loops, against closed forms,
python-control (integer orders), numpy simulations written here and mpmath root finding."""
import control
import matplotlib
import mpmath
import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import fracpp
from fracpp.control import feedback_loop, fopi, fopid, fopd, pi_power

matplotlib.use("Agg")


def test_integrator_loop_sensitivities_closed_form():
    k = 2.0
    loop = feedback_loop(fracpp.tf("1/s"), k)
    s = 1j * np.array([0.01, 0.3, 2.0, 40.0])
    np.testing.assert_allclose(loop.S(s), s / (s + k), rtol=1e-13)
    np.testing.assert_allclose(loop.T(s), k / (s + k), rtol=1e-13)
    np.testing.assert_allclose(loop.GS(s), 1 / (s + k), rtol=1e-13)
    np.testing.assert_allclose(loop.CS(s), k * s / (s + k), rtol=1e-13)
    assert loop.Ms == 1.0
    mag, phase, w = loop.frequency_response(np.logspace(-2, 2, 50), which="T")
    np.testing.assert_allclose(mag, k / np.hypot(w, k), rtol=1e-13)
    np.testing.assert_allclose(phase, -np.arctan(w / k), atol=1e-12)


def test_delayed_integrator_ms_against_dense_scan():
    k = 0.8
    loop = feedback_loop("0.8 exp(-s)/s")
    f = lambda w: -1 / abs(1 + k * np.exp(-1j * w) / (1j * w))
    w = np.linspace(0.01, 5, 200001)
    i = int(np.argmin(f(w)))
    ref = minimize_scalar(f, bracket=(w[i - 1], w[i], w[i + 1]), tol=1e-12)
    ms, wms = loop.peak_sensitivity()
    assert ms == pytest.approx(-ref.fun, rel=1e-10)
    assert wms == pytest.approx(ref.x, rel=1e-6)
    g = lambda w: -abs(k * np.exp(-1j * w) / (1j * w + k * np.exp(-1j * w)))
    i = int(np.argmin(g(w)))
    ref_t = minimize_scalar(g, bracket=(w[i - 1], w[i], w[i + 1]), tol=1e-12)
    assert loop.Mt == pytest.approx(-ref_t.fun, rel=1e-10)
    assert loop.peak_complementary()[1] == pytest.approx(ref_t.x, rel=1e-6)


@pytest.mark.parametrize("lam", [0.5, 1.0, 1.5])
@pytest.mark.parametrize("wc", [0.2, 3.0])
def test_bode_ideal_loop_phase_margin_independent_of_gain(lam, wc):
    loop = feedback_loop(fracpp.tf([wc ** lam], [0.0], [1.0], [lam]))
    gm, pm, sm, wpc, wgc, wms = loop.margins()
    assert pm == pytest.approx(180 * (1 - lam / 2), abs=1e-9)
    assert wgc == pytest.approx(wc, rel=1e-10)


def _integer_loop():
    G = control.tf([1.0], [1.0, 3.0, 3.0, 1.0])
    C = control.tf([0.8, 0.3], [1.0, 0.0])  # PI: 0.8 + 0.3/s
    return G, C


def test_integer_loop_against_python_control():
    G, C = _integer_loop()
    loop = feedback_loop(G, fopi(0.8, 0.3, 1.0))
    gm, pm, sm, wpc, wgc, wms = control.stability_margins(C * G)
    m = loop.margins()
    assert m.gm == pytest.approx(gm, rel=1e-7)
    assert m.pm == pytest.approx(pm, rel=1e-7)
    assert m.wgc == pytest.approx(wgc, rel=1e-7)
    assert m.wpc == pytest.approx(wpc, rel=1e-7)
    w = np.logspace(-2, 2, 30)
    S = control.feedback(1, C * G)
    T = control.feedback(C * G, 1)
    np.testing.assert_allclose(loop.S(1j * w), S(1j * w), rtol=1e-10)
    np.testing.assert_allclose(loop.T(1j * w), T(1j * w), rtol=1e-10)
    # Ms from python-control's sensitivity by a dense scan and a refinement.
    f = lambda x: -abs(S(1j * 10 ** x))
    x = np.linspace(-3, 3, 60001)
    i = int(np.argmin([f(v) for v in x[::100]])) * 100
    ref = minimize_scalar(f, bracket=(x[max(i - 100, 0)], x[i], x[i + 100]), tol=1e-12)
    assert loop.Ms == pytest.approx(-ref.fun, rel=1e-10)
    assert m.sm == pytest.approx(-1 / ref.fun, rel=1e-10)
    # The same loop with the controller given as a python-control system.
    other = feedback_loop(G, C)
    np.testing.assert_allclose(other.T(1j * w), T(1j * w), rtol=1e-10)
    assert other.margins().pm == pytest.approx(pm, rel=1e-7)
    assert loop.stability().stable
    assert loop.stability().stable == bool(np.all(control.poles(T).real < 0))


def test_integer_step_info_against_python_control():
    G, C = _integer_loop()
    loop = feedback_loop(G, fopi(0.8, 0.3, 1.0))
    t = np.linspace(0, 30, 3001)
    r = loop.step_response(t)
    assert r.success, r.message
    T = control.feedback(C * G, 1)
    _, yref = control.step_response(T, t)
    np.testing.assert_allclose(r.outputs, yref, atol=1e-7)
    ours = r.step_info()
    ref = control.step_info(T, T=t)
    assert ours.overshoot == pytest.approx(ref["Overshoot"], abs=1e-4)
    assert ours.rise_time == pytest.approx(ref["RiseTime"], abs=2 * (t[1] - t[0]))
    assert ours.settling_time == pytest.approx(ref["SettlingTime"], abs=2 * (t[1] - t[0]))
    assert ours.peak == pytest.approx(ref["Peak"], rel=1e-6)
    assert ours.steady_state_value == 1.0
    # IAE against the error integral of python-control's response.
    assert ours.iae == pytest.approx(np.trapezoid(np.abs(1 - yref), t), rel=1e-5)


def _discrete(sys, dt):
    d = control.c2d(sys, dt, method="tustin")
    num, den = (np.asarray(v, dtype=float).ravel() for v in control.tfdata(d)[:2])
    return num / den[0], den / den[0]


def _simulate_discrete(Gd, Cd, delay_steps, n, signal):
    """Unity feedback with the delay as exactly delay_steps samples: u = C e, y = G z^-d (u + d).
    The unit step enters as 1/2 at k = 0 (the trapezoidal rule's value at the jump)."""
    (bg, ag), (bc, ac) = Gd, Cd
    y, u, v, e = (np.zeros(n) for _ in range(4))
    step = np.ones(n)
    step[0] = 0.5
    r, dist = (step, np.zeros(n)) if signal == "reference" else (np.zeros(n), step)
    for k in range(n):
        # plant input delayed by delay_steps samples (strictly causal loop: no algebraic loop)
        for j in range(len(bg)):
            if k - j - delay_steps >= 0:
                y[k] += bg[j] * v[k - j - delay_steps]
        for j in range(1, len(ag)):
            if k - j >= 0:
                y[k] -= ag[j] * y[k - j]
        e[k] = r[k] - y[k]
        for j in range(len(bc)):
            if k - j >= 0:
                u[k] += bc[j] * e[k - j]
        for j in range(1, len(ac)):
            if k - j >= 0:
                u[k] -= ac[j] * u[k - j]
        v[k] = u[k] + dist[k]
    return y, u


@pytest.mark.parametrize("signal", ["reference", "disturbance"])
def test_integer_delayed_loop_against_discrete_python_control(signal):
    # G = e^{-2 s} / (3 s + 1), C = 0.6 + 0.2 / s; discretized by control.c2d (tustin), delay exact.
    dt, delay = 0.01, 2.0
    G, C = control.tf([1.0], [3.0, 1.0]), control.tf([0.6, 0.2], [1.0, 0.0])
    n = 4001
    y_ref, u_ref = _simulate_discrete(_discrete(G, dt), _discrete(C, dt), int(round(delay / dt)), n, signal)
    t = np.arange(n) * dt
    loop = feedback_loop(fracpp.tf("exp(-2 s)/(3 s + 1)"), fopi(0.6, 0.2, 1.0))
    r = loop.step_response(t[::20], signal=signal)
    assert r.success, r.message
    # The sample at t = delay itself carries the trapezoidal rule's half step (the tustin plant is
    # biproper), as does the sample at t = 0 for u: artifacts of the discrete reference; every other
    # sample is compared.
    keep = (np.abs(t[::20] - delay) > dt / 2) & (t[::20] > 0)
    np.testing.assert_allclose(r.outputs[keep], y_ref[::20][keep], atol=2e-4)
    np.testing.assert_allclose(r.control[keep], u_ref[::20][keep], atol=2e-4)
    assert np.all(r.output_error < 1e-5)


def _method_of_steps(delay, tend, signal):
    """Exact delay-differential simulation (method of steps, scipy's solve_ivp at rtol 1e-12) of
    G = e^{-2 s} / (3 s + 1), C = 0.6 + 0.2 / s: x' = (v(t - delay) - x) / 3 with the plant input
    v = u + d, u = 0.6 e + 0.2 z, z' = e = r - x; one interval [m delay, (m + 1) delay] at a time,
    the delayed input from the previous interval's dense output (the solution's kinks at the
    delay's multiples are interval ends). Returns a callable t -> (y, u)."""
    from scipy.integrate import solve_ivp
    r, d = (1.0, 0.0) if signal == "reference" else (0.0, 1.0)
    pieces = []

    def rhs(t, w, prev):
        if prev is None:
            v = 0.0
        else:
            xd, zd = prev(t - delay)
            v = 0.6 * (r - xd) + 0.2 * zd + d
        return [(v - w[0]) / 3.0, r - w[0]]

    w0, prev = [0.0, 0.0], None
    for m in range(int(np.ceil(tend / delay))):
        sol = solve_ivp(rhs, (m * delay, (m + 1) * delay), w0, method="DOP853", rtol=1e-12, atol=1e-14,
                        dense_output=True, args=(prev,))
        pieces.append(sol.sol)
        w0, prev = sol.y[:, -1], sol.sol

    def at(t):
        t = np.asarray(t, dtype=float)
        w = np.array([pieces[min(int(tt // delay), len(pieces) - 1)](tt) for tt in t]).T
        return w[0], 0.6 * (r - w[0]) + 0.2 * w[1]
    return at


@pytest.mark.parametrize("signal", ["reference", "disturbance"])
def test_integer_delayed_loop_long_horizon_against_method_of_steps(signal):
    # Out to 20 (L + 2 pi / omega_c), with omega_c from brentq on |L(j w)| = 1; every sample within
    # 1e-6 of the exact delay-differential solution, and the error estimate at or above the error.
    from scipy.optimize import brentq
    delay = 2.0
    L = lambda w: abs((0.6 + 0.2 / (1j * w)) / (3j * w + 1))
    wc = brentq(lambda w: L(w) - 1.0, 0.01, 10.0, xtol=1e-14)
    tend = 20 * (delay + 2 * np.pi / wc)
    assert tend > 400
    loop = feedback_loop(fracpp.tf("exp(-2 s)/(3 s + 1)"), fopi(0.6, 0.2, 1.0))
    t = np.linspace(0.0, tend, 301)
    r = loop.step_response(t, signal=signal)
    assert r.success, r.message
    y_ref, u_ref = _method_of_steps(delay, tend, signal)(t)
    np.testing.assert_allclose(r.outputs, y_ref, atol=1e-6)
    np.testing.assert_allclose(r.control, u_ref, atol=1e-6)
    assert np.all(np.abs(r.outputs - y_ref) <= 10 * r.output_error + 1e-9)
    assert np.max(r.output_error) < 1e-6


def _gl_weights(alpha, n):
    w = np.empty(n)
    w[0] = 1.0
    for k in range(1, n):
        w[k] = w[k - 1] * (1 - (alpha + 1) / k)
    return w


def _gl_loop(h, tend, kp, ki, lam):
    """Grunwald-Letnikov simulation of y = 12.8 e^{-s}/(16.7 s^0.5 + 1) u, u = (kp + ki s^-lam)(1 - y)."""
    n = int(round(tend / h)) + 1
    d = int(round(1.0 / h))
    wa = _gl_weights(0.5, n)
    wi = _gl_weights(-lam, n)
    x, e, u = np.zeros(n), np.zeros(n), np.zeros(n)
    c = 16.7 * h ** -0.5
    for k in range(n):
        hist = np.dot(wa[1:k + 1], x[k - 1::-1]) if k else 0.0
        drive = 12.8 * u[k - d] if k >= d else 0.0
        x[k] = (drive - c * hist) / (c + 1.0)
        e[k] = 1.0 - x[k]
        u[k] = kp * e[k] + ki * h ** lam * np.dot(wi[:k + 1], e[k::-1])
    return np.arange(n) * h, x, u


def test_fractional_delayed_loop_against_grunwald_letnikov():
    kp, ki, lam = 0.02, 0.03, 0.9
    loop = feedback_loop("12.8 exp(-s)/(16.7 s^0.5 + 1)", fopi(kp, ki, lam))
    assert loop.stability().stable
    t1, y1, u1 = _gl_loop(0.01, 40.0, kp, ki, lam)
    t2, y2, u2 = _gl_loop(0.005, 40.0, kp, ki, lam)
    # Richardson extrapolation of the first-order GL scheme on the coarse grid.
    y_ref = 2 * y2[::2] - y1
    u_ref = 2 * u2[::2] - u1
    tt = t1[::100]
    r = loop.step_response(tt)
    assert r.success, r.message
    # At t = 1 (the delay) the GL scheme applies the whole step u(0) at once, and at t = 0 its
    # integral already holds h^lam of the error: artifacts of the reference at the jumps that
    # extrapolation does not remove; every other sample is compared.
    keep = (np.abs(tt - 1.0) > 1e-9) & (tt > 0)
    np.testing.assert_allclose(r.outputs[keep], y_ref[::100][keep], atol=1e-5)
    np.testing.assert_allclose(r.control[keep], u_ref[::100][keep], atol=1e-5)


@pytest.mark.parametrize("theta, stable", [(0.9, True), (1.4, False)])
def test_fractional_stability_against_mpmath_roots(theta, stable):
    # L = s^-1.2 e^{-theta s}: critical delay 0.4 pi = 1.2566 at w = 1; the root pair crossing
    # there is found by mpmath.findroot from the crossing, on the principal branch.
    loop = feedback_loop(fracpp.tf([1.0], [0.0], [1.0], [1.2], delay=theta))
    st = loop.stability()
    assert st.success, st.message
    assert st.stable == stable
    f = lambda s: s ** 1.2 + mpmath.exp(-theta * s)
    root = complex(mpmath.findroot(f, mpmath.mpc(0.0, 1.0)))
    assert abs(f(root)) < 1e-12
    assert (root.real < 0) == stable
    if not stable:
        assert st.closed_loop_rhp_poles == 2  # the root and its conjugate


@pytest.mark.parametrize("k, stable", [(0.5, True), (1.5, True), (1.6, False)])
def test_delayed_integrator_stability_boundary(k, stable):
    st = feedback_loop(f"{k} exp(-s)/s").stability()
    assert st.success and st.stable == stable
    assert st.error < 1e-6


def test_first_order_step_metrics_closed_form():
    # G = 1/s, C = k: y = 1 - e^{-kt}; IAE = 1/k, ISE = 1/(2k), ITAE = 1/k^2.
    k = 2.0
    t = np.linspace(0, 20, 4001)
    info = feedback_loop("1/s", k).step_info(t)
    assert info.iae == pytest.approx(1 / k, rel=1e-5)
    assert info.ise == pytest.approx(1 / (2 * k), rel=1e-4)
    assert info.itae == pytest.approx(1 / k ** 2, rel=1e-4)
    assert info.rise_time == pytest.approx(np.log(9) / k, abs=2 * (t[1] - t[0]))
    assert info.peak_control == pytest.approx(k, rel=1e-6)


def test_power_form_controller_and_unpacking():
    loop = feedback_loop("exp(-0.5 s)/(s + 1)", pi_power(0.8, 0.5, 0.7))
    s = np.array([0.3 + 1j, 2j])
    c = (0.8 + 0.5 / s) ** 0.7
    g = np.exp(-0.5 * s) / (s + 1)
    np.testing.assert_allclose(loop.L(s), c * g, rtol=1e-13)
    st = loop.stability()
    assert st.success and st.stable, st.message
    assert loop.dcgain("T") == 1.0 and loop.dcgain("S") == 0.0
    r = loop.step_response(np.linspace(0, 30, 61))
    t, y = r
    assert r.success, r.message
    assert t.shape == y.shape == (61,)


def test_plots_render(tmp_path):
    import matplotlib.pyplot as plt
    loop = feedback_loop("12.8 exp(-s)/(16.7 s^0.5 + 1)", fopi(0.02, 0.03, 0.9))
    for name, draw in (("nyquist", loop.nyquist_plot), ("bode", loop.bode_plot),
                       ("steps", lambda: loop.step_plot(np.linspace(0, 40, 200)))):
        draw()
        path = tmp_path / f"{name}.png"
        plt.savefig(path)
        plt.close("all")
        assert path.stat().st_size > 1000


def test_bad_input():
    with pytest.raises(ValueError, match="proper"):
        feedback_loop("1", fopd(1.0, 1.0, 0.8)).stability()
    loop = feedback_loop("exp(-s)/(s + 1)", 0.5)
    with pytest.raises(ValueError, match="which"):
        loop.frequency_response([1.0], which="X")
    with pytest.raises(ValueError, match="signal"):
        loop.step_response([0.0, 1.0], signal="noise")
    with pytest.raises(ValueError):
        loop.step_response([0.0, -1.0])
    with pytest.raises(ValueError, match="controller"):
        feedback_loop("1/(s+1)", 0.0)
    with pytest.raises(ValueError, match="G must be"):
        feedback_loop(object(), 1.0)
    neutral = feedback_loop("exp(-s)", fopi(0.5, 0.2, 0.7)).stability()
    assert not neutral.success and "neutral" in neutral.message
    unstable = feedback_loop("2 exp(-s)/s").step_response([0.0, 1.0, 2.0])
    assert not unstable.success and "unstable" in unstable.message


WOOD_BERRY = [["12.8 exp(-s)/(16.7 s + 1)", "-18.9 exp(-3 s)/(21 s + 1)"],
              ["6.6 exp(-7 s)/(10.9 s + 1)", "-19.4 exp(-3 s)/(14.4 s + 1)"]]
WB_ELEMENTS = [[(12.8, 16.7, 1.0), (-18.9, 21.0, 3.0)], [(6.6, 10.9, 7.0), (-19.4, 14.4, 3.0)]]
BLT = [(0.375, 8.29), (-0.075, 23.6)]  # Luyben 1986, biggest log-modulus tuning


def _simulate_wood_berry(pi_settings, dt, n, ref, signal="reference"):
    """The Wood-Berry loop with decentralized PI, every element discretized by control.c2d
    (tustin) and its delay exact in samples; unit step (1/2 at k = 0) on reference `ref`, or
    (signal "disturbance") of load disturbance added at plant input `ref`. Returns t, y and the
    controller outputs u (before the disturbance is added)."""
    plants = [[_discrete(control.tf([K], [tau, 1.0]), dt) + (int(round(L / dt)),) for K, tau, L in row]
              for row in WB_ELEMENTS]
    ctrls = [_discrete(control.tf([kc * ti, kc], [ti, 0.0]), dt) for kc, ti in pi_settings]
    w = np.zeros((2, 2, n))
    y, e, u = (np.zeros((2, n)) for _ in range(3))
    r, dist = np.zeros((2, n)), np.zeros((2, n))
    step = r if signal == "reference" else dist
    step[ref] = 1.0
    step[ref, 0] = 0.5
    v = np.zeros((2, n))  # the plant inputs u + dist
    for k in range(n):
        for i in range(2):
            for j in range(2):
                b, a, d = plants[i][j]
                acc = sum(b[m] * v[j, k - m - d] for m in range(len(b)) if k - m - d >= 0)
                acc -= sum(a[m] * w[i, j, k - m] for m in range(1, len(a)) if k - m >= 0)
                w[i, j, k] = acc
            y[i, k] = w[i, 0, k] + w[i, 1, k]
            e[i, k] = r[i, k] - y[i, k]
        for i in range(2):
            b, a = ctrls[i]
            u[i, k] = sum(b[m] * e[i, k - m] for m in range(len(b)) if k - m >= 0) - \
                sum(a[m] * u[i, k - m] for m in range(1, len(a)) if k - m >= 0)
            v[i, k] = u[i, k] + dist[i, k]
    return np.arange(n) * dt, y, u


def test_wood_berry_blt_against_discrete_simulation():
    P = fracpp.TfMatrix(WOOD_BERRY)
    loop = feedback_loop(P, [fopi(kc, kc / ti, 1.0) for kc, ti in BLT])
    st = loop.stability()
    assert st.success and st.stable, st.message
    dt, n = 0.05, 1601
    t_eval = np.arange(0.25, 80.0, 2.0)  # between samples of the delays (the tustin half steps)
    r = loop.step_response(t_eval, nodes=48, tol=1e-4)
    assert r.success, r.message
    for ref in (0, 1):
        t, y, u = _simulate_wood_berry(BLT, dt, n, ref)
        k = np.round(t_eval / dt).astype(int)
        np.testing.assert_allclose(r.outputs[:, ref], y[:, k], atol=2e-3)
        np.testing.assert_allclose(r.inputs[:, ref], u[:, k], atol=2e-3)
    # The interactions are there: y2 moves on a step of r1.
    assert np.max(np.abs(r.outputs[1, 0])) > 0.1


def test_wood_berry_blt_load_disturbance_matrix_against_discrete_simulation(tmp_path):
    import matplotlib.pyplot as plt
    # A unit load step at plant input j: outputs S P (column j), controller-side plant inputs
    # -D K S P, against the Pade-free tustin simulation of the whole 2 x 2 loop.
    P = fracpp.TfMatrix(WOOD_BERRY)
    loop = feedback_loop(P, [fopi(kc, kc / ti, 1.0) for kc, ti in BLT])
    dt, n = 0.05, 1601
    t_eval = np.arange(0.25, 80.0, 2.0)
    r = loop.step_response(t_eval, nodes=48, tol=1e-4, signal="disturbance")
    assert r.success, r.message
    assert r.signal == "disturbance"
    for j in (0, 1):
        t, y, u = _simulate_wood_berry(BLT, dt, n, j, signal="disturbance")
        k = np.round(t_eval / dt).astype(int)
        np.testing.assert_allclose(r.outputs[:, j], y[:, k], atol=2e-3)
        np.testing.assert_allclose(r.inputs[:, j], u[:, k], atol=2e-3)
    # The disturbance reaches the other output (interaction) ...
    assert np.max(np.abs(r.outputs[1, 0])) > 0.5
    # ... and integral action rejects it: y -> 0 and the controllers' plant inputs -> -d, i.e.
    # -I (closed form: y = P(0) (u + d) = 0 with P(0) invertible).
    late = loop.step_response([1500.0], nodes=48, tol=1e-4, signal="disturbance")
    assert late.success, late.message
    np.testing.assert_allclose(late.outputs[:, :, 0], 0.0, atol=1e-4)
    np.testing.assert_allclose(late.inputs[:, :, 0], -np.eye(2), atol=1e-4)
    ax = r.plot()
    assert ax[1][0].get_title() == "d1 -> y2 (interaction)"
    plt.savefig(tmp_path / "mimo_disturbance.png")
    plt.close("all")
    assert (tmp_path / "mimo_disturbance.png").stat().st_size > 1000
    with pytest.raises(ValueError, match="signal"):
        loop.step_response([1.0], signal="noise")


@pytest.mark.parametrize("factor", [1.0, 4.0])
def test_wood_berry_stability_agrees_with_simulation(factor):
    settings = [(kc * factor, ti) for kc, ti in BLT]
    P = fracpp.TfMatrix(WOOD_BERRY)
    st = feedback_loop(P, [fopi(kc, kc / ti, 1.0) for kc, ti in settings]).stability()
    assert st.success, st.message
    t, y, _ = _simulate_wood_berry(settings, 0.1, 3001, 0)
    tail = np.max(np.abs(y[:, -500:]))
    diverges = tail > 10.0
    assert st.stable == (not diverges)
    assert st.stable == (factor == 1.0)


def test_wood_berry_simplified_decoupler_removes_interactions(tmp_path):
    import matplotlib.pyplot as plt
    P = fracpp.TfMatrix(WOOD_BERRY)
    D = fracpp.decoupler(P)
    loop = feedback_loop(P, [fopi(0.2, 0.02, 1.0), fopi(-0.05, -0.003, 1.0)], decoupler=D)
    s = np.array([0.05 + 0.3j, 1j])
    # P D is diagonal, so T = (I + P D K)^-1 P D K is diagonal as well.
    T = loop.T(s)
    assert np.max(np.abs(T[:, 0, 1])) < 1e-12 and np.max(np.abs(T[:, 1, 0])) < 1e-12
    st = loop.stability()
    assert st.success and st.stable, st.message
    # Between the decoupler's delay instants (its biproper elements make the plant inputs jump
    # at t = 2 and 4, where a sample would be the midpoint of the jump).
    r = loop.step_response(0.5 + 2.0 * np.arange(51), nodes=48, tol=1e-4)
    assert r.success, r.message
    assert np.max(np.abs(r.outputs[0, 1])) < 1e-6 and np.max(np.abs(r.outputs[1, 0])) < 1e-6
    t, y = r
    assert y.shape == (2, 2, 51)
    r.plot()
    plt.savefig(tmp_path / "mimo.png")
    plt.close("all")
    assert (tmp_path / "mimo.png").stat().st_size > 1000


def test_mimo_bad_input():
    P = fracpp.TfMatrix(WOOD_BERRY)
    with pytest.raises(ValueError, match="controllers"):
        feedback_loop(P, [fopi(0.1, 0.01, 1.0)])
    with pytest.raises(ValueError, match="list"):
        feedback_loop(P, fopi(0.1, 0.01, 1.0))
    with pytest.raises(ValueError, match="square"):
        feedback_loop(fracpp.TfMatrix([["1/(s+1)", "1/(s+2)"]]), [1.0])
    with pytest.raises(ValueError, match="decoupler"):
        feedback_loop("1/(s+1)", 1.0, decoupler=[[1.0]])


def test_fotfsum_plant_margins_against_numpy():
    # A plant of two differently delayed paths (a FotfSum) with an FO-PI: the evaluation-based
    # margins against scipy's brentq on the closed-form L(jw).
    from scipy.optimize import brentq
    G = fracpp.tf("exp(-s)/(s+1)") + fracpp.tf("0.5*exp(-2*s)/(2*s+1)")
    loop = feedback_loop(G, fopi(0.6, 0.3, 0.8))
    L = lambda w: (0.6 + 0.3 / (1j * w) ** 0.8) * (np.exp(-1j * w) / (1j * w + 1) + 0.5 * np.exp(-2j * w) / (2j * w + 1))
    np.testing.assert_allclose(loop.L(1j * np.array([0.1, 1.0, 7.0])), L(np.array([0.1, 1.0, 7.0])), rtol=1e-13)
    wgc = brentq(lambda w: abs(L(w)) - 1, 0.1, 1.5, xtol=1e-15)
    wpc = brentq(lambda w: L(w).imag, 1.0, 2.0, xtol=1e-15)  # the first -180 deg crossing
    assert L(wpc).real < 0
    m = loop.margins()
    assert m.wgc == pytest.approx(wgc, rel=1e-10)
    assert m.pm == pytest.approx(180 + np.degrees(np.angle(L(wgc))), abs=1e-8)
    assert m.wpc == pytest.approx(wpc, rel=1e-10)
    assert m.gm == pytest.approx(1 / abs(L(wpc)), rel=1e-9)
    assert loop.stability().stable


def test_plots_of_an_integrating_delayed_loop_show_the_critical_region_and_every_step(tmp_path):
    import matplotlib.pyplot as plt
    # Integral action sends L(jw) to infinity at low frequency: the default view must still show
    # -1 and the Ms circle (before: the axes spanned |L| ~ 5000 and the circle was a dot), and
    # the steps on the default horizon (10 (L + 2 pi / omega_c) = 219 s) must be drawn, and are
    # accurate (before the Fourier-series remainder, de Hoog's estimate there was 0.29).
    G = fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)")
    loop = feedback_loop(G, fopi(0.307467, 0.21825, 0.947867))
    ax = loop.nyquist_plot()
    ms = loop.Ms
    lo, hi = ax.get_xlim()
    assert lo <= -1 - 1 / ms and hi >= 0 and hi - lo <= 2 * (2 + 1 / ms) + 1e-9
    ax.figure.savefig(tmp_path / "nyquist.png")
    plt.close(ax.figure)
    ax_y, ax_u = loop.step_plot()
    assert len(ax_y.lines) == 2 and len(ax_u.lines) == 2
    # Plain labels: both responses met tol = 1e-6 (otherwise "... (accuracy not assured)").
    assert [line.get_label() for line in ax_y.lines] == ["reference", "disturbance"]
    assert ax_y.lines[0].get_xdata()[-1] == pytest.approx(10 * (1.0 + 2 * np.pi / loop.margins().wgc))
    assert all(len(line.get_xdata()) > 100 for line in ax_y.lines)
    ax_y.figure.savefig(tmp_path / "steps.png")
    plt.close(ax_y.figure)
    with pytest.raises(ValueError, match="window must be > 0"):
        loop.nyquist_plot(window=-1)


def test_mimo_loop_matrices_at_many_points_match_numpy():
    # L = P K, S = (I + L)^-1, T = S L from the Wood-Berry closed forms, at 25 points at once.
    P = fracpp.TfMatrix(WOOD_BERRY)
    loop = feedback_loop(P, [fopi(kc, kc / ti, 1.0) for kc, ti in BLT])
    s = (1j * np.logspace(-3, 1, 25)).reshape(5, 5)
    Pn = np.array([[K * np.exp(-L * s) / (T * s + 1) for K, T, L in row] for row in WB_ELEMENTS])  # (2, 2, 5, 5)
    Kn = np.array([kc * (1 + 1 / (ti * s)) for kc, ti in BLT])  # (2, 5, 5)
    Ln = np.moveaxis(Pn * Kn[None, :, :, :], (0, 1), (-2, -1))
    Sn = np.linalg.inv(np.eye(2) + Ln)
    np.testing.assert_allclose(loop.L(s), Ln, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(loop.S(s), Sn, rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(loop.T(s), Sn @ Ln, rtol=1e-10, atol=1e-12)
