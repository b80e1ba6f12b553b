"""fracpp.lab.mpc_study: section 5.6's comparison (FO MPC, integer MPC, decentralized PI).

References: closed forms of first- and second-order step responses (IAE, overshoot, settling
time, effort); the Mittag-Leffler step responses of eqs. 5.13/5.14 summed by mpmath and a
least-squares fit by scipy (for the integer FOPDT fit); the references themselves (offset-free
tracking of the switched plant); the unconstrained least-squares move computed in the test from
simulated unit-move responses (for the OSQP peer); the emulator's own record (Historian CSV) and
its zone temperatures (for the simulated platform).
"""
import math

import mpmath
import numpy as np
import pytest
from scipy.optimize import least_squares

import fracpp.lab as lab
from fracpp.lab import mpc_study as ms


# --- metrics against closed forms ----------------------------------------------------------

def test_metrics_first_order_step_closed_forms():
    tau, step, y0, T = 2.0, 3.0, 24.0, 40.0
    t = np.linspace(0.0, T, 40001)
    y = y0 + step * (1.0 - np.exp(-t / tau))
    u = np.full(t.size, -50.0)
    m = lab.step_metrics(t, y, y0 + step, y0, u)
    assert m.iae == pytest.approx(step * tau * (1.0 - math.exp(-T / tau)), rel=1e-6)
    assert m.overshoot == 0.0
    # read at the first sample inside the band for good (python-control's step_info)
    assert m.settling_time == pytest.approx(tau * math.log(50.0), abs=t[1])
    assert m.effort == pytest.approx(50.0 * T, rel=1e-12)
    assert m.peak_input == 50.0


def test_metrics_underdamped_overshoot_and_downward_step():
    zeta, wn = 0.3, 1.0
    wd = wn * math.sqrt(1 - zeta**2)
    t = np.linspace(0.0, 60.0, 60001)
    s = 1 - np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    # a step down from 30 to 28: overshoot is below the reference
    y = 30.0 - 2.0 * s
    m = lab.step_metrics(t, y, 28.0, 30.0)
    assert m.overshoot == pytest.approx(100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2)), rel=1e-6)
    # settling: the last time |1 - s| leaves the 2 % band, by a root search on the continuous
    # response in the bracket of the last sample outside it (the metric reads the next sample)
    from scipy.optimize import brentq

    def err(x):
        return abs(math.exp(-zeta * wn * x) * (math.cos(wd * x) + zeta / math.sqrt(1 - zeta**2)
                                              * math.sin(wd * x))) - 0.02

    last = np.flatnonzero(np.abs(1 - s) > 0.02)[-1]
    ts = brentq(err, t[last], t[last + 1])
    assert m.settling_time == pytest.approx(ts, abs=t[1])
    assert math.isnan(m.effort)


def test_metrics_never_settling_and_bad_input():
    t = np.linspace(0, 10, 101)
    m = lab.step_metrics(t, 24.0 + 0.1 * t, 26.0, 24.0)
    assert math.isnan(m.settling_time)
    with pytest.raises(ValueError, match="reference - y0"):
        lab.step_metrics(t, t, 1.0, 1.0)
    with pytest.raises(ValueError, match="band"):
        lab.step_metrics(t, t, 2.0, 1.0, band=0)
    with pytest.raises(ValueError, match="u must"):
        lab.step_metrics(t, t, 2.0, 1.0, u=np.ones(3))


# --- the integer FOPDT fit -------------------------------------------------------------------

def _ml_step(K, T, alpha, t):
    """K (1 - E_alpha(-t^alpha / T)) by the Mittag-Leffler series in mpmath (|z| <= 7 here)."""
    mpmath.mp.dps = 40
    coef = [1 / mpmath.gamma(alpha * k + 1) for k in range(160)]
    out = []
    for x in t:
        z = -mpmath.mpf(x) ** alpha / T
        total, zk = mpmath.mpf(0), mpmath.mpf(1)
        for c in coef:
            total += c * zk
            zk *= z
        out.append(float(K * (1 - total)))
    return np.array(out)


@pytest.mark.parametrize("elements", [lab.COOLING, lab.HEATING], ids=["eq5.13", "eq5.14"])
def test_integer_fit_is_the_least_squares_fopdt_of_the_mittag_leffler_steps(elements):
    horizon, dt = 60.0, 0.25
    fit = lab.fit_integer_models(elements, horizon=horizon, dt=dt)
    t = dt * np.arange(int(round(horizon / dt)) + 1)
    for i in range(2):
        for j in range(2):
            K, T, alpha = elements[i][j]
            ref = _ml_step(K, T, alpha, t)

            def fopdt(p):
                k, tc, L = p
                return np.where(t >= L, k * (1 - np.exp(-np.maximum(t - L, 0) / tc)), 0.0)

            ls = least_squares(lambda p: fopdt(p) - ref, x0=[K, T, 0.1],
                               bounds=([-1.0, 0.1, 0.0], [0.0, 200.0, 10.0]), xtol=1e-14, ftol=1e-14)
            got = fit.params[i][j]
            assert got["K"] == pytest.approx(ls.x[0], rel=2e-3)
            assert got["T"] == pytest.approx(ls.x[1], rel=2e-3)
            assert got["L"] == pytest.approx(ls.x[2], abs=2e-2)
            # the model's own step response (closed form here) is what the fit claims
            resid = np.sqrt(np.mean((fopdt([got["K"], got["T"], got["L"]]) - ref) ** 2)) / abs(K)
            assert fit.rms_error[i, j] == pytest.approx(resid, rel=1e-3)
            # a first-order lag cannot follow the FO element's fast start and slow tail exactly
            assert 1e-3 < resid < 0.1


def test_models_are_the_emulators_plant():
    truth = lab.SimulatedPlatform().true_model
    for key, block in (("cooling", lab.COOLING), ("heating", lab.HEATING)):
        for i in range(2):
            for j in range(2):
                e = truth[key][i][j]
                assert (e["gain"], e["time_constant"], e["alpha"]) == block[i][j]


def test_simulated_platform_is_the_emulators_plant():
    """The same input sequence through the protocol (lockstep, no noise) and through the
    simulation: the emulator's zone temperatures (its status) and the simulated ones agree, on
    the heating and cooling branches and the hot side (u = 255)."""
    us = [(-100, -40)] * 40 + [(60, -200)] * 40 + [(255, 255)] * 20
    sim = lab.SimulatedPlatform()
    zones, ys = [], []
    with lab.connect("emulator", speed=50, in_process=True, lockstep=True, ambient_c=lab.AMBIENT_C,
                     noise=False, seed=1) as board:
        board.arm()
        lease = board.lease_for(lab.TS)
        for u in us:
            board.set_and_read(u[0], u[1], lease)
            zones.append(board.emulator.emulator.status()["zones_c"])
            ys.append(sim.exchange(u)[0])
            board.wait(lab.TS)
    zones, ys = np.array(zones), np.array(ys)
    assert np.ptp(zones[:, 0]) > 3.0          # the run moved the plate
    np.testing.assert_allclose(ys, zones, atol=1e-9)


# --- the OSQP peer -----------------------------------------------------------------------------

def test_osqp_mpc_unconstrained_move_is_the_least_squares_solution():
    rng = np.random.default_rng(3)
    n, m, p, Np, Nu = 4, 2, 2, 12, 4
    A = rng.normal(size=(n, n))
    A *= 0.9 / max(abs(np.linalg.eigvals(A)))
    B, C, Dm = rng.normal(size=(n, m)), rng.normal(size=(p, n)), 0.3 * rng.normal(size=(p, m))

    class Model:
        pass

    model = Model()
    model.A, model.B, model.C, model.D, model.Ts, model.input_map = A, B, C, Dm, 0.1, "linear"
    wy, wu, wdu = np.array([1.0, 0.5]), 0.01, 0.1
    mpc = ms.OsqpMpc(model, Np, Nu, wy=wy, wu=wu, wdu=wdu, eps=1e-10, polishing=True)
    r = np.array([1.0, -2.0])
    y = np.array([0.3, 0.1])          # from rest: the disturbance estimate is y itself
    u = mpc.step(y, r)

    def outputs(moves):
        """y_1..y_Np from rest for the blocked moves, by simulation (y_j = C x_j + D u_j)."""
        x, ys = np.zeros(n), []
        for k in range(Np):
            x = A @ x + B @ moves[min(k, Nu - 1)]
            ys.append(C @ x + Dm @ moves[min(k + 1, Nu - 1)])
        return np.concatenate(ys)

    basis = np.eye(Nu * m)
    G = np.column_stack([outputs(basis[:, c].reshape(Nu, m)) for c in range(Nu * m)])
    Wy = np.tile(np.sqrt(wy), Np)
    D = np.eye(Nu * m) - np.eye(Nu * m, k=-m)
    # u_0..u_{Np-1} of the blocked moves, each weighted by wu (control/mpc.hpp's cost)
    held = np.vstack([basis[min(k, Nu - 1) * m:(min(k, Nu - 1) + 1) * m] for k in range(Np)])
    rows = np.vstack([Wy[:, None] * G, math.sqrt(wu) * held, math.sqrt(wdu) * D])
    rhs = np.concatenate([Wy * np.tile(r - y, Np), np.zeros(Np * m), np.zeros(Nu * m)])
    U = np.linalg.lstsq(rows, rhs, rcond=None)[0]
    np.testing.assert_allclose(u, U[:m], rtol=1e-6, atol=1e-8)
    assert mpc.status.success
    assert mpc.status.cost == pytest.approx(float(np.sum((rows @ U - rhs) ** 2)), rel=1e-8)


# --- closed loops ----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def controllers():
    return ms.study_controllers()


@pytest.mark.parametrize("name", ["FO MPC", "integer MPC", "decentralized PI"])
def test_closed_loop_simulation_reaches_the_references(controllers, name):
    run = lab.run_study_loop(lab.SimulatedPlatform(), controllers[name], name, duration=150.0)
    assert run.success, run.message
    assert np.allclose(run.baseline_c, lab.AMBIENT_C, atol=1e-9)
    tail = run.time >= 140.0
    # the switched plant differs from each controller's model: no steady-state error anyway
    np.testing.assert_allclose(run.outputs[tail].mean(axis=0), lab.REFERENCE_C, atol=0.02)
    assert np.all(np.abs(run.inputs) <= lab.U_LIMIT)
    # heating: both inputs negative at the end (eq. 5.14's branch)
    assert np.all(run.inputs[-1] < 0)
    assert len(run.metrics) == 2 and all(math.isfinite(m.settling_time) for m in run.metrics)


def test_lockstep_emulator_run_is_logged(tmp_path):
    pi = lab.decentralized_pi()
    study = lab.run_mpc_study(tmp_path, mode="emulator", duration=30.0, baseline=1.0,
                          controllers={"decentralized PI": pi}, lockstep=True, speed=50.0, seed=2)
    run = study.runs[0]
    assert run.success, run.message
    record = [f for f in study.files if f.name.startswith("emulator_decentralized_pi-")]
    assert len(record) == 1
    meta, cols = lab.load_run(record[0])
    assert meta["experiment"]["controller"] == "decentralized PI"
    assert cols["u1_cmd"].size == run.time.size == 5 + 150
    # what the loop used is what the device reported, and what it sent is what the device applied
    np.testing.assert_allclose(cols["object0_c"], run.outputs[:, 0], atol=1e-9)
    np.testing.assert_allclose(cols["object3_c"], run.outputs[:, 1], atol=1e-9)
    np.testing.assert_array_equal(np.column_stack([cols["applied1"], cols["applied2"]]), run.inputs)
    # the emulator starts at its ambient and the plate heats towards the references
    assert np.allclose(run.baseline_c, lab.AMBIENT_C, atol=0.1)
    assert np.all(run.outputs[-1] > run.baseline_c + 1.0)


def test_study_writes_table_and_figures(tmp_path, controllers):
    small = {k: controllers[k] for k in ("integer MPC", "decentralized PI")}
    study = lab.run_mpc_study(tmp_path, mode="simulation", duration=20.0, controllers=small)
    names = {f.name for f in study.files}
    assert {"simulation_table.csv", "simulation_table.md", "simulation_integer_mpc.csv",
            "simulation_integer_mpc_outputs.png", "simulation_decentralized_pi_inputs.png"} <= names
    for f in study.files:
        assert f.stat().st_size > 0
    lines = (tmp_path / "simulation_table.csv").read_text().splitlines()
    assert len(lines) == 1 + 2 * 2
    row = lines[1].split(",")
    run = study.runs[0]
    assert float(row[2]) == pytest.approx(run.metrics[0].iae, rel=1e-5)
    assert "| integer MPC | y1 |" in (tmp_path / "simulation_table.md").read_text()
    with pytest.raises(ValueError, match="mode"):
        lab.run_mpc_study(tmp_path, mode="board")


def test_cli_mpc_study(tmp_path, capsys):
    from fracpp.cli import main

    assert main(["mpc-study", "--out", str(tmp_path), "--duration", "4"]) == 0
    out = capsys.readouterr().out
    assert "| FO MPC | y1 |" in out and "| decentralized PI | y2 |" in out
    assert (tmp_path / "simulation_table.md").exists()
    with pytest.raises(SystemExit) as stop:
        main(["mpc-study", "--mode", "board"])
    assert stop.value.code == 2


def test_moving_average_of_the_metrics():
    y = np.arange(10.0)
    # centred windows of 4 samples, truncated at the ends: computed here by hand
    ref = np.array([np.mean(y[max(k - 2, 0):min(k + 2, 10)]) for k in range(10)])
    np.testing.assert_allclose(ms._moving_average(y, 4), ref, rtol=1e-15)
    np.testing.assert_array_equal(ms._moving_average(y, 1), y)


def test_moving_average_leaves_missing_readings_out():
    # a reading that is not ok (NaN) must not poison the running sum of the rest of the record
    rng = np.random.default_rng(3)
    y = rng.normal(size=40)
    y[[0, 7, 8, 30]] = np.nan
    width = 5
    ref = np.array([np.nanmean(y[max(k - width // 2, 0):min(k - width // 2 + width, y.size)])
                    for k in range(y.size)])
    np.testing.assert_allclose(ms._moving_average(y, width), ref, rtol=1e-13)
    gap = np.full(12, np.nan)
    assert np.isnan(ms._moving_average(np.r_[gap, 1.0, 2.0], 3)[:10]).all()
