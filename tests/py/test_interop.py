"""python-control interoperability (issue 11): fracpp functions take python-control systems, the
default time vector, step_info, bode_plot, TimeResponse as control.TimeResponseData, the Dirac
term of biproper impulse responses, and clear errors for bad systems. References: python-control
computed here (integer orders) and closed forms."""
import math

import control
import matplotlib
import numpy as np
import pytest
import scipy.optimize
import scipy.special

import fracpp
import fracpp.plot

matplotlib.use("Agg")


def random_stable_tf(rng, n):
    """A strictly proper integer-order transfer function with distinct stable poles."""
    re = -rng.uniform(0.2, 5.0, n)
    poles = re.astype(complex)
    if n >= 2 and rng.uniform() < 0.5:
        w = rng.uniform(0.5, 4.0)
        poles[0], poles[1] = re[0] + 1j * w, re[0] - 1j * w
    den = np.real(np.poly(poles))
    num = rng.uniform(-2, 2, rng.integers(1, n + 1))
    num[0] = num[0] if abs(num[0]) > 0.2 else 1.0
    return num, den


# --- python-control systems accepted everywhere -------------------------------------------------

def test_control_tf_in_siso_analysis_matches_python_control():
    num, den = [2.0, 1.0], [1.0, 3.0, 2.0, 0.5]
    Gc = control.tf(num, den)
    w = np.logspace(-2, 2, 50)
    mag, phase, _ = fracpp.frequency_response(Gc, w)
    ref = Gc(1j * w)
    np.testing.assert_allclose(mag, np.abs(ref), rtol=1e-12)
    np.testing.assert_allclose(np.exp(1j * phase), ref / np.abs(ref), atol=1e-12)
    np.testing.assert_allclose(np.sort_complex(fracpp.poles(Gc)), np.sort_complex(control.poles(Gc)), atol=1e-10)
    np.testing.assert_allclose(fracpp.zeros(Gc), control.zeros(Gc), atol=1e-12)
    assert fracpp.dcgain(Gc) == pytest.approx(control.dcgain(Gc), rel=1e-12)
    assert fracpp.is_stable(Gc) and not fracpp.is_stable(control.tf([1], [1, -1]))
    np.testing.assert_array_equal(tuple(fracpp.stability_margins(Gc)), tuple(fracpp.stability_margins(fracpp.tf(num, den))))
    G = fracpp.tf(Gc)
    assert isinstance(G, fracpp.Fotf)
    np.testing.assert_allclose(G(1j * w), ref, rtol=1e-12)


def test_control_statespace_converts_through_python_controls_tf():
    Sc = control.ss([[0, 1], [-2, -3]], [[0], [1]], [[1, 0.5]], [[0.2]])
    w = np.logspace(-1, 1, 9)
    np.testing.assert_allclose(fracpp.tf(Sc)(1j * w), Sc(1j * w), rtol=1e-10)
    S = fracpp.ss(Sc)
    assert isinstance(S, fracpp.FoStateSpace) and S.alpha == 1.0
    np.testing.assert_array_equal(S.A, Sc.A)
    np.testing.assert_array_equal(S.D, Sc.D)


def test_block_algebra_with_control_objects_matches_python_control():
    Gc, Hc = control.tf([1], [1, 1]), control.tf([2], [1, 4])
    w = np.logspace(-2, 2, 30)
    for ours, ref in ((fracpp.feedback(Gc, Hc), control.feedback(Gc, Hc)),
                      (fracpp.series(Gc, Hc), control.series(Gc, Hc)),
                      (fracpp.parallel(Gc, Hc), control.parallel(Gc, Hc)),
                      (fracpp.tf("s+1") * Gc, control.tf([1, 1], [1]) * Gc),
                      (Gc * fracpp.tf("2/(s+4)"), Gc * Hc),
                      (Gc + fracpp.tf("2/(s+4)"), Gc + Hc)):
        assert isinstance(ours, fracpp.Fotf)
        np.testing.assert_allclose(ours(1j * w), ref(1j * w), rtol=1e-10)
    # A delay on the fracpp side is kept exactly: exp(-0.5 s)/(s+1) * 2/(s+4).
    D = fracpp.tf("exp(-0.5 s)") * Hc * Gc
    assert D.delay == 0.5
    np.testing.assert_allclose(D(1j * w), np.exp(-0.5j * w) * Gc(1j * w) * Hc(1j * w), rtol=1e-10)


def test_control_mimo_tf_becomes_tf_matrix():
    Pc = control.tf([[[12.8], [-18.9]], [[6.6], [-19.4]]],
                    [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]])
    P = fracpp.tf_matrix(Pc)
    s = np.array([0.3j, 1.0 + 2j])
    for k, sk in enumerate(s):
        np.testing.assert_allclose(P(s)[k], Pc(sk), rtol=1e-12)
    K = control.dcgain(Pc)
    np.testing.assert_allclose(fracpp.rga(Pc), K * np.linalg.inv(K).T, rtol=1e-12)
    np.testing.assert_allclose(fracpp.tf_matrix([[Pc[0, 0], 1.0]])(s)[:, 0, 0],
                               [complex(Pc[0, 0](x)) for x in s], rtol=1e-12)
    with pytest.raises(ValueError, match="2 outputs and 2 inputs.*tf_matrix"):
        fracpp.poles(Pc)


def test_step_response_of_control_systems_matches_python_control():
    t = np.linspace(0, 8, 161)
    Gc = control.tf([1, 3], [1, 2, 5])
    np.testing.assert_allclose(fracpp.step_response(Gc, t).outputs, control.step_response(Gc, t).outputs,
                               atol=1e-9)
    np.testing.assert_allclose(fracpp.impulse_response(Gc, t).outputs, control.impulse_response(Gc, t).outputs,
                               atol=1e-9)
    Sc = control.ss([[-1, 0.5], [0, -2]], [[1, 0], [0, 1]], [[1, 0], [1, 1]], 0)
    ours, ref = fracpp.step_response(Sc, t), control.step_response(Sc, t)
    assert ours.outputs.shape == ref.outputs.shape == (2, 2, t.size)
    np.testing.assert_allclose(ours.outputs, ref.outputs, atol=1e-9)
    u = np.sin(t)
    np.testing.assert_allclose(fracpp.forced_response(Gc, t, u).outputs, control.forced_response(Gc, t, u).outputs,
                               atol=2e-4)


def test_discrete_control_system_is_refused():
    Gd = control.tf([1], [1, -0.5], 0.1)
    for f in (fracpp.tf, fracpp.poles, lambda g: fracpp.step_response(g, [0.0, 1.0]), fracpp.tf_matrix):
        with pytest.raises(ValueError, match="discrete-time.*dt=0.1"):
            f(Gd)


def test_to_control_for_integer_orders_and_clear_refusals():
    G = fracpp.tf("(2 s + 1)/(s^3 + 2 s^2 + 3 s + 4)")
    Gc = G.to_control()
    assert isinstance(Gc, control.TransferFunction)
    np.testing.assert_allclose(Gc.num_array[0, 0], [2, 1])
    np.testing.assert_allclose(Gc.den_array[0, 0], [1, 2, 3, 4])
    with pytest.raises(ValueError, match="non-integer order s\\^0.5.*approximate"):
        fracpp.tf("1/(s^0.5 + 1)").to_control()
    with pytest.raises(ValueError, match="delay.*pade"):
        fracpp.tf("exp(-2 s)/(s + 1)").to_control()
    S = fracpp.ss(1.0, [[0, 1], [-2, -3]], [0, 1], [1, 0])
    Sc = S.to_control()
    assert isinstance(Sc, control.StateSpace)
    np.testing.assert_array_equal(Sc.A, S.A)
    with pytest.raises(ValueError, match="alpha = 1"):
        fracpp.ss(0.5, [[-1]], [1], [1]).to_control()
    P = fracpp.tf_matrix([["1/(s+1)", "2/(s+3)"]])
    Pc = P.to_control()
    assert (Pc.noutputs, Pc.ninputs) == (1, 2)
    np.testing.assert_allclose(Pc(0.5j)[0, 1], 2 / (0.5j + 3))
    with pytest.raises(ValueError, match="element \\[0, 1\\]"):
        fracpp.tf_matrix([["1/(s+1)", "exp(-s)/(s+3)"]]).to_control()


# --- default time vector ------------------------------------------------------------------------

def test_default_time_vector_is_python_controls_for_integer_orders():
    rng = np.random.default_rng(11)
    for _ in range(12):
        num, den = random_stable_tf(rng, int(rng.integers(1, 5)))
        Gc = control.tf(num, den)
        ours, ref = fracpp.step_response(fracpp.tf(num, den)), control.step_response(Gc)
        assert ours.time.size == ref.time.size
        np.testing.assert_allclose(ours.time, ref.time, rtol=1e-9)
        np.testing.assert_allclose(ours.outputs, ref.outputs, atol=1e-8)
        oi, ri = fracpp.impulse_response(Gc), control.impulse_response(Gc)
        np.testing.assert_allclose(oi.time, ri.time, rtol=1e-9)
    # A pole at 0 multiplies the horizon by 5 (python-control's rule; its own answer for
    # 1/(s(s+1)), tfinal 25, comes from applying the balancing permutation to the eigenvectors,
    # which drops the mode at -1): 5 ln(1000) with dt = ln(1000)/50.
    r = fracpp.step_response(control.tf([1], [1, 1, 0]))
    assert r.time[-1] == pytest.approx(5 * math.log(1000), rel=1e-12)
    assert r.time.size == int(np.ceil(5 * np.log(1000) / (np.log(1000) / 50))) + 1
    assert fracpp.step_response(control.tf([3], [1])).time[-1] == control.step_response(control.tf([3], [1])).time[-1]


def test_default_time_vector_adds_the_delay_and_settles_fractional_responses():
    G = fracpp.tf("exp(-5 s)/(2 s + 1)")
    r = fracpp.step_response(G)
    assert r.time[-1] == pytest.approx(5 + 2 * math.log(1000), rel=1e-12)
    # 1/(s^0.5 + 1) has no first-sheet pole: y = 1 - E_{1/2}(-sqrt t) = 1 - erfcx(sqrt t),
    # whose 1/sqrt(pi t) tail settles to 2 % only near t = 800; the horizon is 200 t_50.
    r = fracpp.step_response(fracpp.tf("1/(s^0.5 + 1)"))
    t50 = scipy.optimize.brentq(lambda t: scipy.special.erfcx(math.sqrt(t)) - 0.5, 1e-6, 10)
    assert r.time[-1] == pytest.approx(200 * t50, rel=0.02)
    assert r.time[1] <= t50 / 25 * 1.02 and 100 <= r.time.size <= 5000
    np.testing.assert_allclose(r.outputs, 1 - scipy.special.erfcx(np.sqrt(r.time)), atol=1e-9)
    # The README plant 12.8 exp(-s)/(16.7 s^0.5 + 1): y = 12.8 (1 - erfcx(sqrt(t - 1) / 16.7)),
    # half-rise at t - 1 = (16.7 x)^2 with erfcx(x) = 0.5; horizon 200 t_50 plus the delay.
    x = math.sqrt(t50)
    r = fracpp.step_response(fracpp.tf("12.8*exp(-s)/(16.7*s^0.5 + 1)"))
    assert r.time[-1] == pytest.approx(200 * (16.7 * x) ** 2 + 1, rel=0.02)
    tt = np.maximum(r.time - 1, 0)
    np.testing.assert_allclose(r.outputs, np.where(r.time >= 1, 12.8 * (1 - scipy.special.erfcx(np.sqrt(tt) / 16.7)),
                                                   0.0), atol=1e-8)


def test_python_control_keyword_names():
    Sc = control.ss([[-1, 0.5], [0, -2]], [[1, 0], [0, 1]], [[1, 0], [1, 1]], 0)
    t = np.linspace(0, 5, 51)
    ref = control.step_response(Sc, T=t, input=1, output=0)
    ours = fracpp.step_response(Sc, T=t, input=1, output=0)
    np.testing.assert_allclose(ours.outputs, ref.outputs, atol=1e-9)
    assert ours.outputs.shape == ref.outputs.shape == (t.size,)
    P = fracpp.tf_matrix([["1/(s+1)", "2/(s+2)"], ["3/(s+3)", "4/(s+4)"]])
    r = fracpp.step_response(P, t, input_indices=[1])
    np.testing.assert_allclose(r.outputs[1, 0], 1 - np.exp(-4 * t), atol=1e-9)
    np.testing.assert_allclose(fracpp.step_response(P, T=5, T_num=11).time, np.linspace(0, 5, 11))
    with pytest.raises(ValueError, match="initial_state"):
        fracpp.step_response(P, t, X0=[1, 0])
    with pytest.raises(ValueError, match="not both"):
        fracpp.step_response(P, t, T=t)


# --- step_info ----------------------------------------------------------------------------------

def test_step_info_matches_python_control():
    rng = np.random.default_rng(5)
    for _ in range(10):
        num, den = random_stable_tf(rng, int(rng.integers(1, 5)))
        Gc = control.tf(num, den)
        # Not python-control's own grid: for a first-order lag it holds t = T ln 10 exactly,
        # where y = 0.9 K, and the 90 % crossing is decided by rounding.
        t = np.linspace(0, 1.3 * control.step_response(Gc).time[-1], 457)
        ref = control.step_info(Gc, T=t)
        ours = fracpp.step_info(fracpp.tf(num, den), t)
        for key, value in ref.items():
            assert ours[key] == pytest.approx(value, rel=1e-6, abs=1e-9), key
    ref = control.step_info(control.tf([-1, 1], [1, 1, 1]), T=np.linspace(0, 20, 2001), SettlingTimeThreshold=0.05,
                            RiseTimeLimits=(0.05, 0.95))
    ours = fracpp.step_info("(-s + 1)/(s^2 + s + 1)", np.linspace(0, 20, 2001), SettlingTimeThreshold=0.05,
                            RiseTimeLimits=(0.05, 0.95))
    assert ours.undershoot > 0
    for key, value in ref.items():
        assert ours[key] == pytest.approx(value, rel=1e-6), key


def test_step_info_second_order_closed_form():
    zeta, wn = 0.3, 2.0
    t = np.linspace(0, 12, 12001)   # values are read at the samples: dt = 1e-3
    info = fracpp.step_info(fracpp.tf([wn ** 2], [1, 2 * zeta * wn, wn ** 2]), t)
    assert info.overshoot == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta ** 2)), rel=1e-5)
    assert info.peak_time == pytest.approx(math.pi / (wn * math.sqrt(1 - zeta ** 2)), abs=1e-3)
    assert info.steady_state_value == 1.0 and info.undershoot == 0.0
    # First-order lag: 10-90 % rise time T ln 9, 2 % settling time T ln 50.
    info = fracpp.step_info(fracpp.tf("3/(2 s + 1)"), np.linspace(0, 20, 20001))
    assert info.rise_time == pytest.approx(2 * math.log(9), abs=2e-3)
    assert info.settling_time == pytest.approx(2 * math.log(50), abs=1e-3)
    assert info.steady_state_value == pytest.approx(3.0)


def test_step_info_of_a_response_and_of_mimo():
    P = fracpp.tf_matrix([["1/(s+1)", "-2/(s+2)"], ["3/(s^2+s+3)", "4/(s+4)"]])
    t = np.linspace(0, 15, 1501)
    r = fracpp.step_response(P, t)
    info = fracpp.step_info(r)
    assert len(info) == 2 and len(info[0]) == 2
    for i in range(2):
        for j in range(2):
            # From data the steady state is the last sample (python-control's rule for data);
            # python-control's step_info on the same samples is the reference.
            ref = control.step_info(r.outputs[i, j], T=t)
            for key, value in ref.items():
                assert info[i][j][key] == pytest.approx(value, rel=1e-6, abs=1e-12), key
    with pytest.raises(ValueError, match="needs timepts"):
        fracpp.step_info(np.ones(10))
    with pytest.raises(ValueError, match="SettlingTimeThreshold"):
        fracpp.step_info("1/(s+1)", t, SettlingTimeThreshold=2)


# --- bode_plot ----------------------------------------------------------------------------------

def test_bode_plot_omega_limits_hz_and_data():
    G = control.tf([1], [1, 0.2, 1])
    mag, phase, w = fracpp.plot.bode_plot(G, omega_limits=(0.01, 1.0), Hz=True, omega_num=200, plot=False)
    np.testing.assert_allclose(w, 2 * np.pi * np.logspace(-2, 0, 200))
    np.testing.assert_allclose(mag, np.abs(G(1j * w)), rtol=1e-12)
    ax_mag, ax_phase = fracpp.plot.bode_plot(G, omega_limits=(0.01, 1.0), Hz=True, omega_num=200)
    x, y = ax_mag.lines[0].get_data()
    np.testing.assert_allclose(x, np.logspace(-2, 0, 200))
    np.testing.assert_allclose(y, 20 * np.log10(np.abs(G(1j * w))), rtol=1e-10)
    assert "Hz" in ax_phase.get_xlabel()
    _, ax_phase = fracpp.plot.bode_plot("1/(s+1)", [0.1, 10.0], deg=False, dB=False)
    x, y = ax_phase.lines[0].get_data()
    np.testing.assert_allclose(x[[0, -1]], [0.1, 10.0])
    np.testing.assert_allclose(y, -np.arctan(x), atol=1e-12)
    with pytest.raises(ValueError, match="omega_limits"):
        fracpp.plot.bode_plot("1/(s+1)", omega_limits=(10, 1))


# --- TimeResponse as control.TimeResponseData ---------------------------------------------------

def test_time_response_squeeze_inputs_and_pandas_match_python_control():
    Sc = control.ss([[-1, 0.5], [0, -2]], [[1, 0], [0, 1]], [[1, 0], [1, 1]], 0)
    P = fracpp.tf_matrix(Sc)
    t = np.linspace(0, 4, 41)
    ours, ref = fracpp.step_response(P, t), control.step_response(Sc, t)
    np.testing.assert_array_equal(ours.inputs, ref.inputs)
    assert ours.ntraces == ref.ntraces == 2
    df, dref = ours.to_pandas(), ref.to_pandas()
    assert list(df.columns) == ["time", "trace", "u[0]", "u[1]", "y[0]", "y[1]"]
    np.testing.assert_allclose(df["y[1]"].to_numpy(), dref["y[1]"].to_numpy(), atol=1e-9)
    np.testing.assert_array_equal(df["trace"].to_numpy(), dref["trace"].to_numpy())
    np.testing.assert_array_equal(df["u[1]"].to_numpy(), dref["u[1]"].to_numpy())
    Gc = control.tf([1], [1, 1])
    for squeeze in (None, True, False):
        o = fracpp.step_response(Gc, t, squeeze=squeeze)
        c = control.step_response(Gc, t, squeeze=squeeze)
        assert o.outputs.shape == c.outputs.shape and o.inputs.shape == c.inputs.shape
        assert o(squeeze=False).outputs.shape == c(squeeze=False).outputs.shape == (1, 1, t.size)
    f = fracpp.forced_response(Gc, t, np.ones_like(t), squeeze=False)
    assert f.outputs.shape == control.forced_response(Gc, t, np.ones_like(t), squeeze=False).outputs.shape
    assert list(f.to_pandas().columns) == ["time", "u[0]", "y[0]"]


# --- impulse response of a biproper system ------------------------------------------------------

def test_impulse_of_biproper_system_reports_the_dirac_term():
    # (s + 2)/(s + 1) = 1 + 1/(s + 1): impulse response delta(t) + exp(-t).
    t = np.linspace(0, 5, 51)
    r = fracpp.impulse_response("(s + 2)/(s + 1)", t)
    np.testing.assert_allclose(r.outputs, np.exp(-t), atol=1e-10)
    assert r.direct_feedthrough == pytest.approx(1.0) and "Dirac" in r.message
    r = fracpp.impulse_response(fracpp.tf("(3 s + 2)/(s + 1)", delay=1.0), t)
    np.testing.assert_allclose(r.outputs, np.where(t >= 1, -np.exp(-(t - 1)), 0.0), atol=1e-10)
    assert r.direct_feedthrough == pytest.approx(3.0)
    assert fracpp.impulse_response("1/(s + 1)", t).direct_feedthrough == 0.0
    P = fracpp.tf_matrix([["(s + 2)/(s + 1)", "1/(s+1)"]])
    r = fracpp.impulse_response(P, t)
    np.testing.assert_allclose(r.direct_feedthrough, [[1.0, 0.0]])
    np.testing.assert_allclose(r.outputs[0, 0], np.exp(-t), atol=1e-10)


# --- clear errors -------------------------------------------------------------------------------

def test_rga_of_non_finite_gains_names_the_element():
    with pytest.raises(ValueError, match="element \\[0, 1\\] is nan"):
        fracpp.rga([[1, np.nan], [2, 4]])
    with pytest.raises(ValueError, match="element \\[1, 0\\] is inf"):
        fracpp.rga([[1, 2], [np.inf, 4]])


def test_responses_accept_strings_and_numbers_as_feedback_does():
    t = np.linspace(0, 3, 31)
    np.testing.assert_allclose(fracpp.step_response("1/(s+1)", t).outputs, 1 - np.exp(-t), atol=1e-10)
    np.testing.assert_allclose(fracpp.step_response(42, t).outputs, np.full(t.size, 42.0), atol=1e-10)
    np.testing.assert_allclose(fracpp.forced_response("2", t, t).outputs, 2 * t, atol=1e-9)
    np.testing.assert_allclose(fracpp.impulse_response("1/(s+2)", t).outputs, np.exp(-2 * t), atol=1e-10)
    for bad in (None, [1, 2], object()):
        with pytest.raises(ValueError, match="sys must be a fracpp system"):
            fracpp.step_response(bad, t)


def test_solve_fode_rhs_returning_none_is_named():
    with pytest.raises(ValueError, match="fun returned None"):
        fracpp.solve_fode(lambda t, y: None, (0, 1), [1.0], 0.5, 0.1)
    with pytest.raises(ValueError, match="fun must return a float array"):
        fracpp.solve_fode(lambda t, y: "abc", (0, 1), [1.0], 0.5, 0.1)


@pytest.mark.parametrize("y0", [[], [[]], np.zeros((0, 2))])
def test_solve_fode_without_initial_values_is_a_value_error(y0):
    # Found by test_properties_numerics.py: y0 = [[]] reached the right-hand side probe as an
    # IndexError.
    with pytest.raises(ValueError, match="y0 must hold at least one initial value"):
        fracpp.solve_fode(lambda t, y: -y, (0, 1), y0, 0.5, 0.1)


G1 = "1/(s+1)"


@pytest.mark.parametrize("call, match", [
    (lambda: fracpp.step_response(G1, "abc"), "timepts must be an array of real times"),
    (lambda: fracpp.tf([1], [1, 1], delay="a"), "delay must be a real number"),
    (lambda: fracpp.Fotf([1], [0], [1, 1], [1, 0], "a"), "delay must be a real number"),
    (lambda: fracpp.tf(G1).with_delay("x"), "delay must be a real number"),
    (lambda: fracpp.tf(G1) ** "a", "exponent must be a real number"),
    (lambda: fracpp.tf(None), "tf\\(sys\\) takes a string.*got NoneType"),
    (lambda: fracpp.tf([1, 2]), "tf\\(sys\\) takes.*tf\\(num, den\\)"),
    (lambda: fracpp.stability_margins(G1, omega_min="a"), "omega_min must be a real number"),
    (lambda: fracpp.commensurate_order(G1, max_denominator="a"), "max_denominator must be an integer"),
    (lambda: fracpp.forced_response(G1, np.linspace(0, 1, 5), "abc"), "inputs must be an array of real samples"),
    (lambda: fracpp.step_response(G1, [0, 1], nodes="x"), "nodes must be an integer"),
    (lambda: fracpp.step_response(G1, [0, 1], squeeze="x"), "squeeze must be None, True or False"),
    (lambda: fracpp.solve_fode(lambda t, y: -y, (0, 1), [1.0], "a", 0.1), "alpha must be a real order"),
    (lambda: fracpp.solve_fode(lambda t, y: -y, (0, 1), "a", 0.5, 0.1), "y0 must be an array of real"),
    (lambda: fracpp.rga("abc"), "sys must be a TfMatrix, a python-control system or a 2-D array"),
])
def test_bad_arguments_name_the_parameter(call, match):
    with pytest.raises(ValueError, match=match):
        call()
