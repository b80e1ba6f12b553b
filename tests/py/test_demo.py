"""The showcase behind `make demo` runs end to end and writes real PNG figures."""
import cmath
import math
import re
import time

import numpy as np
import pytest

import fracpp
import fracpp.cli


def test_demo_writes_its_figures(tmp_path, capsys):
    assert fracpp.cli.main(["demo", "--out", str(tmp_path), "--no-lab"]) == 0
    printed = capsys.readouterr().out
    # The Oustaloup check value of issue 2 (alpha 0.5, N 2, band [0.01, 100]) is printed.
    assert "45.02266839 deg" in printed
    names = sorted(p.name for p in tmp_path.glob("*.png"))
    assert names == ["frac_derivative.png", "mittag_leffler.png", "oustaloup_bode.png"]
    for p in tmp_path.glob("*.png"):
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert p.stat().st_size > 10_000


def test_lab_demo_quick_identifies_through_the_emulator(tmp_path, capsys):
    """The section-7.1 workflow, reduced to one element, on the emulator through the protocol:
    the identified element against the emulator's true model (eq. 5.14, heating branch).

    In lockstep (the device clock advances only while the host waits) the run does not depend
    on how loaded this machine is; the real-time path is `make demo`'s and the host tests'."""

    import fracpp.lab as lab
    from fracpp.lab.workflow import DEFAULT_RELAY, platform_workflow

    with lab.connect("emulator", speed=60, in_process=True, seed=2, lockstep=True) as board:
        res = platform_workflow(board, tmp_path, inputs=(0,), outputs=(0,), ambient_duration=10.0,
                                settle=0.0, relay=dict(DEFAULT_RELAY, precondition=100.0,
                                                       t_max=300.0))
        model = board.true_model()
    true = model["heating"][0][0]
    assert res.success, res.message
    e = res.identification.elements[0][0]
    p = e.parameters
    # K comes from an FOPDT fitted to the 100 s step to u0 (the step's last tenth alone would be
    # K (1 - E_alpha(-t^alpha / T)) there, 15 % short of K)
    assert p["K"] == pytest.approx(true["gain"], rel=0.02)
    assert abs(p["alpha"] - true["alpha"]) <= 0.1
    # that step fit's own T and alpha, reported beside the relay model's (measured on seeds 1-3
    # after 100 s steps: T within 1.7 %, alpha within 0.005)
    step = e.experiments[-1]
    assert step.params["T"] == pytest.approx(true["time_constant"], rel=0.05)
    assert abs(step.params["alpha"] - true["alpha"]) <= 0.02
    # the measured frequency points are the true element's as its sensor sees it (first-order
    # filter, read latency: true_model()["sensor"]). The hysteresis relay's point (about 21
    # samples a period, its switching quantised to them, 0.02 K sensor steps) scatters with the
    # seed: over seeds 0-7 |G| by 1.5 % (sd), at most 2.3 %, arg G at most 0.63 deg; the
    # FO-integrator relay's |G| at most 0.65 %, arg G 0.75 deg.
    sensor = model["sensor"]
    G = fracpp.Fotf([true["gain"]], [0.0], [true["time_constant"], 1.0], [true["alpha"], 0.0])
    for x, rel in zip(e.experiments[1:3], (0.04, 0.015)):
        s = 1j * x.omega
        g = G(s) * cmath.exp(-sensor["latency_s"] * s) / (sensor["filter_tau_s"] * s + 1)
        assert abs(x.G) == pytest.approx(abs(g), rel=rel)
        assert abs(math.degrees(cmath.phase(x.G / g))) < 1.5
    md = res.report_md.read_text()
    assert "| y1 <- u1 |" in md and "K (degC/count)" in md
    assert res.report_html.read_text().startswith("<!DOCTYPE html>")
    for f in res.figures:
        assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(list((tmp_path / "records").glob("relay_y0_u1-*.csv"))) == 1


def test_lab_workflow_in_lockstep_is_the_same_on_every_run(tmp_path):
    """`--lockstep` promises the same report on every machine: the device clock advances only
    while the host waits, so two runs of one seed see the same readings, whatever the host's
    timing in between (here one of them with a host that dawdles at every wait)."""
    import fracpp.lab as lab
    from fracpp.lab.workflow import DEFAULT_RELAY, platform_workflow

    def once(out, dawdle):
        with lab.connect("emulator", speed=60, in_process=True, seed=5, lockstep=True) as board:
            if dawdle:
                sleep = board.sleep
                board.sleep = lambda s: (time.sleep(0.002), sleep(s))
            res = platform_workflow(board, out, inputs=(0,), outputs=(0,), ambient_duration=10.0,
                                    settle=0.0, relay=dict(DEFAULT_RELAY, precondition=100.0,
                                                           t_max=300.0))
        assert res.success, res.message
        e = res.identification.elements[0][0]
        points = [(x.omega, x.G) for x in e.experiments[:3]]
        return e.parameters, points, e.source.data()

    a, b = once(tmp_path / "a", False), once(tmp_path / "b", True)
    assert a[0] == b[0] and a[1] == b[1]
    for x, y in zip(a[2], b[2]):
        assert np.array_equal(x, y)


def _oustaloup_phase_deg(omega, alpha, wb, wh, order):
    """Phase of Oustaloup's filter from its published zeros and poles (Oustaloup et al. 2000),
    evaluated here with numpy: sum_k atan(w / w_z,k) - atan(w / w_p,k)."""
    k = np.arange(-order, order + 1)
    mu = wh / wb
    wz = wb * mu ** ((k + order + (1 - alpha) / 2) / (2 * order + 1))
    wp = wb * mu ** ((k + order + (1 + alpha) / 2) / (2 * order + 1))
    w = np.atleast_1d(omega)[:, None]
    return np.degrees(np.sum(np.arctan(w / wz) - np.arctan(w / wp), axis=1))


def test_demo_explains_the_oustaloup_phase_at_1_rad_s(tmp_path, capsys):
    """N = 5 reads 44.44 deg at 1 rad/s against N = 2's 45.02 because the filter tends to the
    band-limited operator, phase alpha [atan(w/wb) - atan(w/wh)] (44.4271 deg there), and N = 2
    has a ripple peak at 1 rad/s: the printed numbers against those closed forms."""
    assert fracpp.cli.main(["demo", "--out", str(tmp_path), "--no-lab"]) == 0
    printed = capsys.readouterr().out
    alpha, wb, wh = 0.5, 0.01, 100.0
    bl1 = math.degrees(alpha * (math.atan(1 / wb) - math.atan(1 / wh)))
    assert f"is {bl1:.4f} deg at 1 rad/s, not 45" in printed
    rows = {int(m.group(1)): [float(x) for x in m.group(2, 3, 4)] for m in re.finditer(
        r"^ {4}([ \d]\d) +(\d+\.\d{4}) +([+-]\d+\.\d{4}) +(\d+\.\d{4})$", printed, re.M)}
    assert sorted(rows) == [2, 3, 5, 8]
    w = np.logspace(-2, 2, 20001)  # a finer grid than the demo's, with 0.1 and 10 on it
    inner = (w >= 0.1 * (1 - 1e-12)) & (w <= 10 * (1 + 1e-12))
    bl = np.degrees(alpha * (np.arctan(w / wb) - np.arctan(w / wh)))
    for order, (ripple, at1, vs45) in rows.items():
        ph = _oustaloup_phase_deg(w, alpha, wb, wh, order)
        assert ripple == pytest.approx(np.max(np.abs(ph - bl)), abs=2e-4)
        assert at1 == pytest.approx(_oustaloup_phase_deg(1.0, alpha, wb, wh, order)[0] - bl1,
                                    abs=1e-4)
        assert vs45 == pytest.approx(np.max(np.abs(ph[inner] - 45.0)), abs=2e-4)
    # N = 2's value at 1 rad/s is a ripple maximum: the phase error has a local peak there
    e = _oustaloup_phase_deg(np.array([0.9, 1.0, 1.1]), alpha, wb, wh, 2) - \
        np.degrees(alpha * (np.arctan(np.array([0.9, 1.0, 1.1]) / wb)
                            - np.arctan(np.array([0.9, 1.0, 1.1]) / wh)))
    assert e[1] > e[0] and e[1] > e[2] and rows[2][1] > 0.5
    # and the ripple shrinks with N, so N = 5 is the better filter although further from 45 deg
    assert rows[2][0] > rows[3][0] > rows[5][0] > rows[8][0]
    m = re.search(r"A wider band \[0\.0001, 10000\] rad/s, N = 10 .*?: phase at 1 rad/s (\d+\.\d{4}) deg "
                  r"\(band-limited (\d+\.\d{4})\), max error against 45 deg on \[0\.1, 10\] rad/s "
                  r"(\d+\.\d{4}) deg", printed)
    assert m, printed
    wide = _oustaloup_phase_deg(w[inner], alpha, 1e-4, 1e4, 10)
    assert float(m.group(1)) == pytest.approx(_oustaloup_phase_deg(1.0, alpha, 1e-4, 1e4, 10)[0],
                                              abs=1e-4)
    assert float(m.group(2)) == pytest.approx(
        math.degrees(alpha * (math.atan(1e4) - math.atan(1e-4))), abs=1e-4)
    assert float(m.group(3)) == pytest.approx(np.max(np.abs(wide - 45.0)), abs=2e-4)
    # the wider band brings the filter's phase at 1 rad/s and over [0.1, 10] close to 45 deg
    assert abs(float(m.group(1)) - 45.0) < 0.1 and float(m.group(3)) < 0.5
