"""The ``fracpp`` command line (issue 11): operational errors as one line without a traceback,
``--version``, units and defaults in every option's help, ``lab relay`` with its defaults and
its progress, the device clock checked against ``--speed``, the verdict of ``diagnose`` and
one phase convention for the CLI and the report. Runs against emulators the tests start
themselves (in process and in lockstep where a run would otherwise take real time)."""
import argparse
import cmath
import math
import os
import re
import subprocess
import sys
from types import SimpleNamespace

import pytest

import fracpp
import fracpp.cli as cli
import fracpp.lab as lab


def run_cli(capsys, *argv):
    """``fracpp.cli.main(argv)`` in process: (exit code, stdout, stderr). A usage error exits
    through SystemExit like the real command."""
    try:
        code = cli.main(list(argv))
    except SystemExit as e:
        code = e.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture
def no_ports(monkeypatch):
    monkeypatch.delenv("FRACPP_PORT", raising=False)
    monkeypatch.setattr(lab.board, "find_ports", lambda: [])


def test_version(capsys):
    code, out, _ = run_cli(capsys, "--version")
    assert code == 0 and out.strip() == f"fracpp {fracpp.__version__}"


def test_operational_errors_are_one_line_without_a_traceback(capsys, no_ports, tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    cases = [
        (["lab", "diagnose"], 1, "no serial port found"),
        (["lab", "diagnose", "--port", str(tmp_path / "no-such-tty")], 1, "no-such-tty"),
        (["lab", "step", "--port", "emulator", "--speed", "0"], 2, "--speed: must be a finite number > 0"),
        (["lab", "relay", "--port", "emulator", "--kind", "bogus"], 2, "--kind: invalid choice: 'bogus'"),
        (["lab", "ambient", "--port", "emulator", "--fault", "nonsense=1"], 2, "fault must be KEY=VALUE"),
        (["lab", "ambient", "--port", "emulator", "--fault", "byte_drop=lots"], 2, "needs a float"),
        (["lab", "ambient", "--port", "emulator", "--out", str(blocker / "sub")], 1, "--out"),
        (["lab", "ambient", "--port", "emulator", "--period", "0"], 2, "--period: must be a finite number > 0"),
        (["lab", "step", "--port", "emulator", "--duration", "-10"], 2, "--duration"),
        (["lab", "step", "--port", "emulator", "--lockstep", "--amplitude", "1e6", "--pre", "1",
          "--duration", "2"], 1, "amplitude must be within the output limit"),
    ]
    for argv, want_code, text in cases:
        code, out, err = run_cli(capsys, *argv)
        assert code == want_code, (argv, code, out, err)
        lines = err.strip().splitlines()
        assert len(lines) == 1, (argv, err)
        assert re.match(r"fracpp( lab \w+)?: error: ", lines[0]) and text in lines[0], (argv, err)
        assert "Traceback" not in err


def test_the_process_prints_one_line_and_exits_non_zero():
    env = dict(os.environ, FRACPP_PORT="/nonexistent/tty-fracpp")
    p = subprocess.run([sys.executable, "-m", "fracpp", "lab", "diagnose"], capture_output=True,
                       text=True, env=env, timeout=120)
    assert p.returncode == 1
    assert p.stderr.count("\n") == 1 and p.stderr.startswith("fracpp: error: ")
    assert "/nonexistent/tty-fracpp" in p.stderr and "Traceback" not in p.stderr


def _subparsers(parser):
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield name, sub
                yield from _subparsers(sub)


def test_every_option_shows_its_default_and_units(capsys):
    parser = cli._parser()
    seen = 0
    for name, sub in _subparsers(parser):
        if name == "emulator":  # passed through to fracpp-peltier-emu, whose --help documents it
            continue
        for action in sub._actions:
            if not action.option_strings or isinstance(action, argparse._HelpAction):
                continue
            seen += 1
            expanded = " ".join(sub._get_formatter()._expand_help(action).split())
            assert "(default: " in expanded, (name, action.dest, expanded)
    assert seen > 30
    step = " ".join(next(s for n, s in _subparsers(parser) if n == "step").format_help().split())
    assert "device seconds of the step (default: 120.0)" in step
    assert "sample period (device s) (default: 0.5)" in step
    relay = " ".join(next(s for n, s in _subparsers(parser) if n == "relay").format_help().split())
    assert "relay hysteresis (degC) (default: 0.5)" in relay


def test_lab_relay_works_with_its_defaults_and_shows_progress(capsys, tmp_path):
    # Without a precondition the relay's baseline was the plate heating from rest at u0: its
    # spread (2.4 degC on the emulator) became the gain-direction threshold and the run failed
    # ("gain direction not detected"); the default now preconditions 300 device s at u0. Every
    # relay setting is the default; the time limit is shortened (the relay is done in ~150 s).
    code, out, err = run_cli(capsys, "lab", "relay", "--port", "emulator", "--lockstep",
                             "--seed", "2", "--time-limit", "300", "--out", str(tmp_path))
    assert code == 0, out + err
    assert "relay_u1_y0: ok: sustained oscillation" in out and "G(j omega)" in out
    assert "precondition [" in err and "\rrelay [" in err
    # the relay's progress names the device time, the switches and the output
    assert re.search(r"relay \[#*\s*\] +\d+\.\d% t \d+ of 300 device s, \d+ switches, y ", err)
    assert len(list(tmp_path.glob("precondition-*.csv"))) == 1


def test_a_speed_that_does_not_match_the_device_clock_is_told(capsys):
    emu = lab.PeltierEmulator(speed=20.0, seed=1, noise=False)
    path = emu.start()
    try:
        # 20, measured over 0.05 s: on a host as loaded as 25 processes on 2 cores it read 8.4
        rate = r"\d+(\.\d+)?"
        with pytest.warns(lab.ClockRateWarning, match=rf"runs {rate} times the wall clock "
                                                      r"\(measured over 0.05 s\), but the host "
                                                      r"was given speed=1"):
            with lab.connect(path, speed=1.0, boot_wait=0.2):
                pass
        code, out, err = run_cli(capsys, "lab", "diagnose", "--port", path, "--speed", "1",
                                 "--rounds", "5", "--polarity", "0")
        assert re.search(rf"fracpp: warning: the device clock runs {rate} times", err), err
        # the measurement sees the emulator's fast clock (20; a loaded host's emulator lags)
        with lab.connect(path, speed=20.0, boot_wait=0.2, clock_check=0) as board:
            assert 8.0 < lab.check_clock(board, 0.2, rtol=100.0) < 25.0
    finally:
        emu.stop()


def test_diagnose_ends_with_a_verdict_line(capsys):
    code, out, _ = run_cli(capsys, "lab", "diagnose", "--port", "emulator", "--lockstep",
                           "--rounds", "5", "--polarity", "2")
    assert code == 0, out
    assert out.strip().splitlines()[-1] == "verdict: ok (link, sensors, faults, polarity)"
    # an over-temperature event from boot on: the fault bits are in the verdict
    code, out, _ = run_cli(capsys, "lab", "diagnose", "--port", "emulator", "--lockstep",
                           "--rounds", "5", "--polarity", "0", "--fault", "over_temperature_at_s=0",
                           "--fault", "over_temperature_for_s=1000")
    last = out.strip().splitlines()[-1]
    assert code == 1 and last.startswith("verdict: PROBLEM: ") and "fault" in last, out


def test_phases_print_the_same_way_in_the_cli_and_the_report():
    # A point just past -180 degrees: RelayResult.phase (and the CLI) put it in (-360, 0]; the
    # report used to print np.angle's +179.4 for the same point.
    from fracpp.lab.report import phase_deg
    from fracpp.lab.workflow import _points_rows

    g = complex(-1.0, 0.01)
    expected = math.degrees(cmath.phase(g)) - 360.0
    assert phase_deg(g) == pytest.approx(expected)
    assert phase_deg(complex(-1.0, -0.01)) == pytest.approx(-180.0 + math.degrees(math.atan(0.01)))
    assert phase_deg(1j) == pytest.approx(-270.0) and phase_deg(1.0) == 0.0
    x = SimpleNamespace(success=True, relay=SimpleNamespace(kind="hysteresis"), G=g, omega=0.3)
    e = SimpleNamespace(output=0, input=0, experiments=[x])
    truth = {(0, 0): lambda s: g}
    rows = _points_rows(SimpleNamespace(elements=[[e]]), _Truth(truth))
    assert rows[0][4] == pytest.approx(expected) and rows[0][6] == pytest.approx(expected)


class _Truth:
    def __init__(self, table):
        self.table = table

    def __getitem__(self, key):
        return self.table[key]
