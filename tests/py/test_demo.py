"""The showcase behind `make demo` runs end to end and writes real PNG figures."""
import cmath
import math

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
    assert "| y0 <- u1 |" in md and "Relative gain array" in md
    assert res.report_html.read_text().startswith("<!DOCTYPE html>")
    for f in res.figures:
        assert f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(list((tmp_path / "records").glob("relay_y0_u1-*.csv"))) == 1
