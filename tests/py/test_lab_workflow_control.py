"""Issue 15's workflow steps after the identification: validation on a fresh record, controller
design from the identified model, closed-loop runs on the lockstep emulator, the report built
from the results, and the `fracpp lab control` command line."""
import json
import math
import re

import numpy as np
import pytest

import fracpp
import fracpp.cli
import fracpp.lab as lab
from fracpp.lab.closed_loop import Scenario, run_closed_loop, winner
from fracpp.lab.design import design_controllers
from fracpp.lab.validation import fit_percent, validate_model, validate_record

TS = 0.2


def _true_model(tm, scale=1.0):
    """The emulator's heating-branch elements as its sensors 0 and 3 see them: the sensor's
    filter and latency taken as a delay (together 0.25 s, against the 10 s bits of the PRBS)."""
    s = tm["sensor"]
    delay = s["latency_s"] + s["filter_tau_s"]
    return fracpp.tf_matrix([[fracpp.Fotf([scale * e["gain"]], [0.0], [e["time_constant"], 1.0],
                                          [e["alpha"], 0.0], delay=delay) for e in row]
                             for row in tm["heating"]])


def test_fit_percent_is_the_system_identification_fit():
    rng = np.random.default_rng(5)
    y = rng.normal(size=(200, 3)).cumsum(axis=0)
    y_hat = y + rng.normal(scale=0.3, size=y.shape)
    expected = [100.0 * (1.0 - np.sqrt(np.sum((y[:, i] - y_hat[:, i]) ** 2))
                         / np.sqrt(np.sum((y[:, i] - np.mean(y[:, i])) ** 2))) for i in range(3)]
    assert fit_percent(y, y_hat) == pytest.approx(expected, rel=1e-12)
    assert fit_percent(y[:, 0], y[:, 0]) == pytest.approx([100.0])
    assert fit_percent(y[:, 0], np.full(200, y[:, 0].mean())) == pytest.approx([0.0], abs=1e-9)
    assert math.isnan(fit_percent(np.ones(5), np.zeros(5))[0])
    with pytest.raises(ValueError, match="shape"):
        fit_percent(y, y_hat[:, :2])


def test_validation_of_the_true_model_reaches_the_noise_limit_and_a_wrong_model_does_not():
    with lab.connect("emulator", speed=50, in_process=True, seed=4, lockstep=True) as board:
        tm = board.true_model()
        good = validate_model(board, _true_model(tm), duration=200.0, bit_time=10.0)
    assert good.success, good.message
    assert good.output_labels == ["y1", "y4"] and good.input_labels == ["u1", "u2"]
    # the fit of the record's own arrays, computed here with numpy
    for i in range(2):
        y, yh = good.measured[:, i], good.predicted[:, i]
        ref = 100 * (1 - np.linalg.norm(y - yh) / np.linalg.norm(y - y.mean()))
        assert good.fit[i] == pytest.approx(ref, rel=1e-12)
    # the noise limit: with y_hat the noise-free output, ||y - y_hat|| is the noise's norm,
    # sqrt(N) sigma (sigma of a reading: noise 0.03 degC and the 0.02 degC quantum's q/sqrt(12))
    s = tm["sensor"]
    sigma = math.hypot(s["noise_c"], s["quantum_c"] / math.sqrt(12))
    n = good.time.size
    for i in range(2):
        spread = np.linalg.norm(good.measured[:, i] - good.measured[:, i].mean())
        limit = 100 * (1 - math.sqrt(n) * sigma / spread)
        assert limit > 95
        # within 2 points of the limit: what is left is the ZOH and the sensor filter taken as
        # a delay (the rms residual is about 1.3 sigma)
        assert limit - 2.0 <= good.fit[i] <= limit + 0.5, (good.fit, limit)
    # the same record, the gains halved: far below
    bad = validate_record(_true_model(tm, 0.5), good.time, good.inputs, good.measured,
                          good.rest_c)
    assert np.all(bad.fit < 60), bad.fit
    assert np.all(bad.fit < good.fit - 30)


def _elem(K, T, alpha, L):
    return lambda s: K * np.exp(-L * s) / (T * s**alpha + 1)


def test_design_follows_its_rules_on_the_identified_model():
    heat = ((-0.158, 15.7, 0.8, 1.0), (-0.035, 15.9, 0.8, 1.4)), ((-0.037, 15.8, 0.8, 1.2),
                                                                  (-0.16, 16.0, 0.8, 0.9))
    P = fracpp.tf_matrix([[fracpp.Fotf([K], [0.0], [T, 1.0], [a, 0.0], delay=L)
                           for (K, T, a, L) in row] for row in heat])
    d = design_controllers(P, Ts=TS, omega_c=0.15, phase_margin=60.0)
    assert d.success, d.message
    assert list(d.designs) == ["fopi", "pi", "mpc", "impc"]
    assert d.decoupler == "simplified"
    # FO-PI: each loop on the decoupled diagonal Q_kk = P_kk - P_kj P_jk / P_jj (simplified
    # decoupler, eq. 4.14) with 1.5 samples of loop delay, evaluated here in numpy: |C Q| = 1
    # and arg(C Q) = -180 + 60 deg at omega_c, and a flat phase there
    w = 0.15
    for k, j in ((0, 1), (1, 0)):
        c = d.decentralized.controllers[k]
        Pf = [[_elem(*heat[a][b][:3], heat[a][b][3] + 1.5 * TS) for b in range(2)]
              for a in range(2)]

        def loop(w):
            s = 1j * w
            Q = Pf[k][k](s) - Pf[k][j](s) * Pf[j][k](s) / Pf[j][j](s)
            return (c.Kp + c.Ki / s**c.lam) * Q

        L = loop(w)
        assert abs(L) == pytest.approx(1.0, rel=1e-4)
        assert math.degrees(np.angle(L)) == pytest.approx(-180.0 + 60.0, abs=0.05)
        dphase = (np.angle(loop(w * 1.001)) - np.angle(loop(w / 1.001))) / (2 * math.log(1.001))
        assert abs(dphase) < 1e-3
    # PI: SIMC (Skogestad 2003) on the alpha = 1 fits with 1.5 samples of loop delay, tau_c
    # = 1 / omega_c: Kc = T / (K (tau_c + L)), tau_I = min(T, 4 (tau_c + L))
    for i in range(2):
        p = d.integer_fit.params[i][i]
        theta = p["L"] + 1.5 * TS
        tau_c = 1 / 0.15
        kc = p["T"] / (p["K"] * (tau_c + theta))
        ti = min(p["T"], 4 * (tau_c + theta))
        c = d.designs["pi"].controller.controllers[i]
        assert c.Kp == pytest.approx(kc, rel=1e-9) and c.Ki == pytest.approx(kc / ti, rel=1e-9)
    # the integer fits: alpha = 1 least squares on the FO element's step, the identified delay
    # added: compare the fitted first-order step with the FO closed form K (1 - E_a(-t^a / T))
    t = np.linspace(0, 150, 751)
    for i in range(2):
        for j in range(2):
            K, T, a, L = heat[i][j]
            p = d.integer_fit.params[i][j]
            fo = K * (1 - fracpp.mittag_leffler(-(t**a) / T, a))
            y1 = np.where(t > p["L"] - L, p["K"] * (1 - np.exp(-(t - p["L"] + L) / p["T"])), 0.0)
            assert np.sqrt(np.mean((fo - y1) ** 2)) / abs(K) < 0.05
    with pytest.raises(ValueError, match="2 x 2"):
        design_controllers(fracpp.tf_matrix([[P[0, 0]]]))
    assert "kernel" in dict(d.designs["mpc"].parameters)["model"]
    # identified orders that differ (not commensurate): the FO MPC on Oustaloup's realization
    orders = ((0.8133, 0.8252), (0.836, 0.8243))     # as a relay identification gives them
    Q = fracpp.tf_matrix([[fracpp.Fotf([K], [0.0], [T, 1.0], [orders[i][j], 0.0], delay=L)
                           for j, (K, T, a, L) in enumerate(row)] for i, row in enumerate(heat)])
    assert "oustaloup" in dict(design_controllers(Q).designs["mpc"].parameters)["model"]


def test_each_controller_reaches_its_set_points_on_the_lockstep_emulator():
    """From rest to [26, 29] degC through the serial protocol at Ts = 0.2 s, a fresh lockstep
    emulator per controller (designed on the emulator's true model, as sensed)."""
    sc = Scenario(change_at=80.0, load_at=85.0, duration=90.0, baseline=4.0, rest=0.0)
    with lab.connect("emulator", speed=50, in_process=True, seed=0, lockstep=True) as board:
        design = design_controllers(_true_model(board.true_model()), Ts=TS)
        s = board.true_model()["sensor"]
    runs = []
    for key in ("fopi", "pi", "mpc", "impc"):
        with lab.connect("emulator", speed=50, in_process=True, seed=1, lockstep=True) as board:
            r = run_closed_loop(board, design.designs[key], sc, TS)
        assert r.success, r.message
        assert r.missed == 0 and r.overruns == 0
        runs.append(r)
        # at the end of the step (its last 10 s of a 2 s moving average: 50 samples): within
        # 2 % of the step (the settling band) plus 3 standard errors of that mean
        sigma = math.hypot(s["noise_c"], s["quantum_c"] / math.sqrt(12)) / math.sqrt(50)
        for i in range(2):
            step = sc.reference[i] - r.run.baseline_c[i]
            tol = 0.02 * abs(step) + 3 * sigma
            assert abs(r.segments["step"][i].final_error) <= tol, (key, i, r.segments["step"][i])
        # the load phase: the input record is the controller's output plus the load
        on = (r.run.time >= sc.load_at + 2 * TS)
        assert np.all(np.abs(r.run.inputs[on]) <= 255)
    # the ranking: of the runs that ended their set-point phases near the references (here
    # the step alone is long enough), the lowest total IAE
    key, text = winner(runs)
    assert key is None and "did not reach its set points" in text
    iae = {r.key: float(np.sum(r.iae)) for r in runs}
    for r in runs:
        del r.segments["set-point change"]
    key, text = winner(runs)
    assert key == min(iae, key=iae.get) and "wins" in text


def test_report_parts_are_built_from_results_alone(tmp_path):
    """The closed-loop part of the report from a RunsResult with no board: the metrics table
    (1-based outputs, units in the headers) and the verdict."""
    from fracpp.lab.closed_loop import ClosedLoopRun, RunsResult, SegmentMetrics
    from fracpp.lab.mpc_study import StudyRun
    from fracpp.lab.report import Report
    from fracpp.lab.workflow_report import report_runs

    sc = Scenario(change_at=10.0, load_at=20.0, duration=30.0, rest=0.0)
    t = np.arange(150) * TS
    ref = np.array([sc.reference_at(x) for x in t])
    runs = []
    for k, (name, e) in enumerate((("A", 0.1), ("B", 0.05))):
        run = StudyRun(name, "record", True, "", t, ref, ref + e, np.zeros((150, 2)),
                       np.full(150, np.nan), np.array([22.0, 22.0]))
        seg = {name: [SegmentMetrics(1.0, 2.0, 3.0, 0.1, e)] * 2 for name, _, _ in sc.segments()}
        runs.append(ClosedLoopRun(name.lower(), name, True, "ok", run, seg, np.array([e, e]) * 30,
                                  0.0, np.zeros(2)))
    rep = Report("t")
    figs = report_runs(rep, RunsResult(True, "2 runs", sc, runs, ["y1", "y4"], ["u1", "u2"]),
                       tmp_path)
    md, html = rep.write(tmp_path)
    text = md.read_text()
    assert "| B | y4 |" in text and "IAE (degC s)" in text and "settling 2 % (s)" in text
    assert "B wins" in text
    assert html.read_text().count("data:image/png;base64,") == len(figs) == 1


def test_cli_lab_control_runs_one_controller_and_records_it(tmp_path, capsys):
    code = fracpp.cli.main(["lab", "control", "--controller", "pi", "--port", "emulator",
                            "--lockstep", "--setpoint", "26,29", "--duration", "30",
                            "--out", str(tmp_path)])
    out = capsys.readouterr().out
    assert code == 0, out
    csvs = list(tmp_path.glob("closed_loop_pi-*.csv"))
    assert len(csvs) == 1
    meta, cols = lab.load_run(csvs[0])
    assert cols["device_time_ms"].size >= 150 and meta["experiment"]["controller"] == "PI (SIMC)"
    assert "IAE" in out and "y1" in out and "y4" in out
    with pytest.raises(SystemExit) as usage:   # a usage error: exit code 2, the rule named
        fracpp.cli.main(["lab", "control", "--controller", "pi", "--port", "emulator",
                         "--lockstep", "--setpoint", "26", "--duration", "40"])
    assert usage.value.code == 2
    assert "must be two numbers 'a,b'" in capsys.readouterr().err


def test_report_prose_has_no_dict_reprs_or_long_coefficients():
    from fracpp.lab.workflow_report import prose

    text = ("made causal with the artificial delays of eq. 4.20: {'D11': 0.053368855401852544, "
            "'D12': 0.0}; (1) * exp(-0.0533688554019 s)")
    assert prose(text) == ("made causal with the artificial delays of eq. 4.20: D11 0.0534, "
                           "D12 0; (1) * exp(-0.05337 s)")
    assert prose("pairing y0-u1, y3-u2", zero_based_outputs=True) == "pairing y1-u1, y4-u2"
    assert prose("loop 1 (y1 <- u1)") == "loop 1 (y1 <- u1)"


def test_cli_lab_workflow_names_the_controllers_it_accepts(tmp_path, capsys):
    code = fracpp.cli.main(["lab", "workflow", "--port", "emulator", "--lockstep",
                            "--controllers", "fopi,lqr", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 1 and "--controllers must be among fopi, pi, mpc, impc" in err


def _record(path):
    """(device time s, tags, object temperatures (N, 4)) of a Historian CSV."""
    import csv

    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    t = np.array([int(r["device_time_ms"]) for r in rows]) / 1000.0
    y = np.array([[float(r[f"object{k}_c"]) for k in range(4)] for r in rows])
    return t, [r["tag"] for r in rows], y


def test_cli_lab_workflow_runs_from_the_experiments_to_the_closed_loop(tmp_path, capsys):
    """`fracpp lab workflow` end to end on the lockstep emulator: the four elements identified,
    validated, the controllers designed and run, the report written; checked against the
    emulator's eq. 5.14 elements and the scenario's references, from the records on disk."""
    out = tmp_path / "lab"
    code = fracpp.cli.main(["lab", "workflow", "--port", "emulator", "--lockstep",
                            "--controllers", "fopi,mpc", "--out", str(out)])
    printed = capsys.readouterr().out
    assert code == 0, printed
    assert "ok: identified 4 elements; pairing y1-u1, y4-u2" in printed
    # the identified gains against eq. 5.14's heating branch (degC per count)
    model = json.loads((out / "identified_model.json").read_text())
    for row, true_row in zip(model["elements"], [[-0.158, -0.035], [-0.037, -0.16]]):
        for e, k in zip(row, true_row):
            assert e["K"] == pytest.approx(k, rel=0.03)
            assert abs(e["alpha"] - 0.8) <= 0.05
    # each controller's record: the outputs at the references at the end of each phase
    sc = Scenario()
    for key in ("fopi", "mpc"):
        (path,) = sorted((out / "records").glob(f"closed_loop_{key}-*.csv"))
        t, tags, y = _record(path)
        ctrl = np.array([tag != "baseline" for tag in tags])
        tc = t[ctrl] - t[ctrl][0]
        yc = y[ctrl][:, [0, 3]]
        for end, ref in ((sc.change_at, sc.reference), (sc.load_at, sc.change_to),
                         (sc.duration, sc.change_to)):
            last = (tc >= end - 10.0) & (tc < end)
            assert np.all(np.abs(yc[last].mean(axis=0) - np.asarray(ref)) < 0.3), (key, end)
    md = (out / "report.md").read_text()
    for heading in ("## 2. Relay tests", "## 4. Validation", "## 5. Controller design",
                    "## 6. Closed-loop runs", "## 7. Verdict"):
        assert heading in md
    assert "| FO-PI (decoupled) | y1 |" in md and "| FO MPC | y4 |" in md
    html = (out / "report.html").read_text()
    # self-contained: every figure inline
    assert html.count('src="data:image/png;base64,') >= 10
    assert re.findall(r'src="(?!data:)', html) == []
