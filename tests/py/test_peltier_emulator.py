"""The Peltier host API against the emulator on a real pseudo-terminal: the installed
``fracpp-peltier-emu`` command as a subprocess, PeltierClient over its pty, host loss (kill -9),
an over-temperature interlock, a reset mid-run; and the in-process PeltierEmulator."""
import os
import selectors
import subprocess
import sys
import sysconfig
import threading
import time

import numpy as np
import pytest

from fracpp import _core
from fracpp._core import (PeltierClient, PeltierCrcError, PeltierEmulator, PeltierError,
                          PeltierFaultError, PeltierSample, PeltierStatusError,
                          PeltierTimeoutError, PeltierVersionError)
from fracpp.lab import emulator as emu_cli

SPEED = 5.0
OVER_TEMPERATURE = 1  # fault bit 0 (protocol.hpp)


def emulator_command():
    script = os.path.join(sysconfig.get_path("scripts"), "fracpp-peltier-emu")
    return [script] if os.path.exists(script) else [sys.executable, "-m", "fracpp.lab.emulator"]


def read_line(proc, timeout=30.0):
    sel = selectors.DefaultSelector()
    sel.register(proc.stdout, selectors.EVENT_READ)
    deadline = time.monotonic() + timeout
    line = b""
    while not line.endswith(b"\n"):
        left = deadline - time.monotonic()
        if left <= 0 or not sel.select(left):
            raise AssertionError(f"no line from {proc.args} within {timeout} s (got {line!r})")
        chunk = os.read(proc.stdout.fileno(), 1)
        if not chunk:
            raise AssertionError(f"{proc.args} closed stdout (exit {proc.poll()})")
        line += chunk
    return line.decode()


class EmulatorProcess:
    def __init__(self, *args):
        self.proc = subprocess.Popen(emulator_command() + ["--speed", str(SPEED), *args],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE)
        first = read_line(self.proc)
        assert first.startswith("PTY /dev/"), first
        self.path = first.split(" ", 1)[1].strip()

    def stop(self):
        """End of file on stdin stops it; returns the exit code."""
        self.proc.stdin.close()
        try:
            return self.proc.wait(timeout=20)
        finally:
            if self.proc.poll() is None:
                self.proc.kill()
                self.proc.wait()
            self.proc.stdout.close()
            self.proc.stderr.close()


@pytest.fixture
def emulator(request):
    args = getattr(request, "param", ())
    e = EmulatorProcess("--no-noise", *args)
    yield e
    assert e.stop() == 0


def connect(path):
    return PeltierClient(path, timeout=0.2, retries=5, boot_wait=10.0)


def settled_sample(client):
    """Samples until every sensor has been read once since boot."""
    s = client.sample()
    for _ in range(2000):
        if all(f & 1 for f in s.sensor_flags):
            break
        s = client.sample()
    return s


def test_exception_hierarchy():
    assert issubclass(PeltierError, RuntimeError)
    for exc in (PeltierTimeoutError, PeltierCrcError, PeltierVersionError, PeltierStatusError,
                PeltierFaultError):
        assert issubclass(exc, PeltierError)


def test_hello_arm_set_and_read_stream(emulator):
    with connect(emulator.path) as c:
        assert c.port == emulator.path
        h = c.hello()
        assert h["protocol_version"] == 1
        assert h["firmware"] == "1.0.0"
        assert len(h["sensor_address"]) == 4
        assert h["reset_cause"] == "power_on"
        assert set(h["config"]) >= {"output_limit", "slew_limit", "t_max_c", "t_min_c",
                                    "lease_min_ms", "lease_max_ms", "stale_ms"}
        s0 = settled_sample(c)
        assert isinstance(s0, PeltierSample)
        # The plate starts at the emulator's ambient, 22 degC.
        np.testing.assert_allclose(s0.object_c, 22.0, atol=1.0)
        # object_c is the raw reading in degC: raw * 0.02 K - 273.15.
        np.testing.assert_allclose(s0.object_c, np.array(s0.object_raw) * 0.02 - 273.15, atol=1e-9)
        assert s0.object_c.shape == (4,) and s0.ambient_c.shape == (4,)
        assert not s0.armed
        with pytest.raises(PeltierStatusError) as info:
            c.set_out(10, 0, 1000)  # not armed
        assert info.value.status == 3
        with pytest.raises(PeltierStatusError) as info:
            c.set_out(0, 0, h["config"]["lease_min_ms"] - 1)  # lease below the device's bound
        assert info.value.status == 2
        c.arm()
        s = c.set_and_read(50, -50, 1000)
        assert s.armed and not s.lease_expired
        for _ in range(200):
            if s.applied == (50, -50):
                break
            s = c.set_and_read(50, -50, 1000)
        assert s.applied == (50, -50)
        with pytest.raises(ValueError, match="u1"):
            c.set_out(300, 0, 100)
        c.disarm()
        c.stream(20)
        got = [c.next_stream_sample(2.0) for _ in range(10)]
        c.stream(0)
        assert all(isinstance(g, PeltierSample) for g in got)
        times = np.array([g.device_time_ms for g in got])
        assert np.all(np.diff(times) > 0)
        # Device-paced: the device clock says 20 ms apart.
        assert np.median(np.diff(times)) == pytest.approx(20, abs=1)
        st = c.stats()
        assert st["stream_samples"] >= 10 and st["unsolicited_lost"] == 0
        assert st["frames_sent"] > 0 and st["frames_received"] >= st["frames_sent"]
        assert sum(st["latency_histogram"]["counts"]) == st["round_trips"]
        assert len(st["latency_histogram"]["edges_ms"]) == len(st["latency_histogram"]["counts"]) + 1
        assert 0 < st["latency_median_ms"] <= st["latency_p99_ms"]
        applied = c.set_config(output_limit=100)
        assert applied["output_limit"] == 100
    with pytest.raises(PeltierError, match="closed"):
        c.sample()


def test_command_exits_cleanly_on_sigterm():
    e = EmulatorProcess()
    e.proc.terminate()
    assert e.proc.wait(timeout=20) == 0
    e.stop()


def test_exclusive_open(emulator):
    with connect(emulator.path):
        with pytest.raises(PeltierError, match="exclusive"):
            connect(emulator.path)


HOST = """
import sys, time
from fracpp._core import PeltierClient
c = PeltierClient(sys.argv[1], timeout=0.2, retries=5, boot_wait=10.0)
c.arm()
s = c.set_and_read(120, -120, 600)
for _ in range(500):
    if s.applied == (120, -120):
        break
    s = c.set_and_read(120, -120, 600)
print("SET", s.applied[0], s.applied[1], s.device_time_ms, flush=True)
time.sleep(600)
"""


def test_host_loss_zeroes_outputs_within_the_lease(emulator):
    host = subprocess.Popen([sys.executable, "-c", HOST, emulator.path], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    try:
        words = read_line(host).split()
    finally:
        host.kill()  # SIGKILL: no cleanup runs in the host
        host.wait()
        host.stdout.close()
        host.stderr.close()
    assert words[:3] == ["SET", "120", "-120"]
    set_time = int(words[3])
    with connect(emulator.path) as c:
        s = c.sample()
        while s.device_time_ms < set_time + 600 + 50:
            s = c.sample()
        assert s.applied == (0, 0)
        assert s.lease_expired


@pytest.mark.parametrize("emulator", [("--fault", "over_temperature_at_s=1.0")], indirect=True)
def test_over_temperature_is_a_typed_fault(emulator):
    with connect(emulator.path) as c:
        settled_sample(c)
        c.arm()
        with pytest.raises(PeltierFaultError) as info:
            # Bounded by device time: the event is at 1 s.
            while c.set_and_read(10, 10, 1000).device_time_ms < 10000:
                pass
        assert info.value.fault_bits & OVER_TEMPERATURE
        faults = c.faults()
        assert faults and faults[0]["fault_bits"] & OVER_TEMPERATURE
        assert faults[0]["value_c"] > c.hello()["config"]["t_max_c"]


@pytest.mark.parametrize("emulator", [("--fault", "reset_at_s=1.0")], indirect=True)
def test_client_recovers_from_a_reset(emulator):
    with connect(emulator.path) as c:
        boots0 = c.stats()["boots"]  # the power-on BOOT, if it came during the handshake
        t = 0
        while c.stats()["boots"] == boots0 and t < 10000:  # the reset is at 1 s
            t = max(t, c.sample().device_time_ms)
        assert c.stats()["boots"] == boots0 + 1
        assert c.hello()["reset_cause"] == "watchdog"
        c.arm()
        assert c.set_and_read(10, 10, 1000).armed


def test_in_process_emulator():
    emu = PeltierEmulator(speed=SPEED, seed=1, noise=False, ambient_c=25.0)
    assert not emu.running
    path = emu.start()
    try:
        assert emu.running and emu.path == path and emu.speed == SPEED
        with connect(path) as c:
            s = settled_sample(c)
            np.testing.assert_allclose(s.object_c, 25.0, atol=1.0)
            c.arm()
            for _ in range(500):
                if c.set_and_read(40, 0, 10000).applied == (40, 0):
                    break
            assert emu.applied == (40, 0)
            assert emu.armed and emu.fault_bits == 0
            assert emu.device_time_ms > 0
            # Two Python threads sharing the client take turns (the GIL is released in calls).
            errors = []

            def poll():
                try:
                    for _ in range(200):
                        c.sample()
                except Exception as exc:  # noqa: BLE001
                    errors.append(exc)

            before = c.stats()["round_trips"]
            threads = [threading.Thread(target=poll) for _ in range(2)]
            for t in threads:
                t.start()
            for t in threads:
                t.join(timeout=60)
            assert not errors
            assert c.stats()["round_trips"] >= before + 400
    finally:
        emu.stop()
    assert not emu.running
    model = emu.true_model()
    # Eq. 5.13 (cooling) and eq. 5.14 (heating) as printed in the dissertation.
    assert model["cooling"][0][0] == {"gain": -0.018, "time_constant": 6.73, "alpha": 0.9}
    assert model["heating"][1][1] == {"gain": -0.16, "time_constant": 16.0, "alpha": 0.8}
    assert np.allclose(np.sum(model["sensor_mix"], axis=1), 1.0)


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown key 'nope'"):
        PeltierEmulator(faults={"nope": 1})
    with pytest.raises(ValueError, match="speed"):
        PeltierEmulator(speed=0.0)
    with pytest.raises(ValueError, match="byte_drop"):
        PeltierEmulator(faults={"byte_drop": 1.5})
    with pytest.raises(PeltierError, match="/dev/fracpp-none"):
        PeltierClient("/dev/fracpp-none")
    with pytest.raises(ValueError, match="timeout"):
        PeltierClient("/dev/null", timeout=0.0)
    with pytest.raises(SystemExit) as info:
        emu_cli.main(["--fault", "nope=1"])
    assert info.value.code == 2
    assert hasattr(_core, "PeltierEmulator")


# Issue 11, in lockstep with the in-process emulator (the device clock advances only in wait()).
import fracpp.lab as lab  # noqa: E402

SENSOR_OK, READ_ERROR, STALE, UNREAD, STUCK = 1, 2, 4, 8, 16  # sensor flags (docs/protocol.md)
SENSOR_ERROR, SENSOR_STUCK = 4, 16                           # fault bits


def test_lockstep_step_test_baseline_is_the_plate_not_absolute_zero():
    # The call: sensors 1-3 read -273.15 degC with flags 0 before their first read, and
    # that entered the baseline ("+147.10, +147.19, +147.36 degC", success=True).
    with lab.connect("emulator", in_process=True, lockstep=True) as b:
        first = b.sample()
        ambient = b.true_model()["ambient_c"]
        r = lab.step_test(b, input=0, amplitude=80, duration=5, pre=1, period=0.5)
    assert first.sensor_flags == (SENSOR_OK,) * 4 and all(first.sensor_ok)
    np.testing.assert_allclose(first.object_c, ambient, atol=0.5)
    assert np.all(np.abs(r.outputs - ambient) < 5.0)
    np.testing.assert_allclose(r.details["baseline_c"], ambient, atol=0.5)
    # 80 counts for 5 s cannot move a sensor by more than the plant's element gains allow
    # (eq. 5.13: |K| <= 0.019 per count, and the hot side 0.021 * 80^2 / 255).
    assert np.all(np.abs(r.details["gain"] * 80) < 0.019 * 80 + 0.021 * 80**2 / 255 + 0.5)


def test_a_sensor_never_read_is_flagged_and_has_no_temperature():
    with lab.connect("emulator", in_process=True, lockstep=True, noise=False,
                     faults={"dead_sensor": 2}) as b:
        s = b.sample()
        assert s.sensor_flags[2] == READ_ERROR | STALE | UNREAD
        assert s.sensor_ok == (True, True, False, True)
        assert s.object_raw[2] == 0 and np.isnan(s.object_c[2]) and np.isnan(s.ambient_c[2])
        assert np.all(np.isfinite(s.object_c[[0, 1, 3]]))
        assert "nan" in repr(s)
        b.wait(0.1)  # three failed reads (16 ms apart) trip sensor_error; no under_temperature on 0
        with pytest.raises(PeltierFaultError) as info:
            b.arm()
        assert info.value.fault_bits == SENSOR_ERROR


def test_set_config_cannot_widen_the_safety_envelope():
    with lab.connect("emulator", in_process=True, lockstep=True, noise=False) as b:
        d = b.diagnostics()
        assert d.envelope_t_max_c == pytest.approx(17658 * 0.02 - 273.15)
        assert d.envelope_t_min_c == pytest.approx(13658 * 0.02 - 273.15)
        assert (d.envelope_lease_max_ms, d.envelope_stale_max_ms) == (10000, 1000)
        # The configuration: interlocks off, a 65.5 s lease.
        for bad in (dict(t_max_c=65535 * 0.02 - 273.15, t_min_c=-273.15, lease_max_ms=65535),
                    dict(t_max_c=d.envelope_t_max_c + 0.02), dict(t_min_c=d.envelope_t_min_c - 0.02),
                    dict(lease_max_ms=10001), dict(stale_ms=1001)):
            with pytest.raises(PeltierStatusError) as info:
                b.set_config(**bad)
            assert info.value.status == 2  # bad_value
        assert b.client.hello()["config"]["t_max_c"] == pytest.approx(17158 * 0.02 - 273.15)
        applied = b.set_config(t_max_c=d.envelope_t_max_c, stale_ms=1000)  # tightening or equal: ok
        assert applied["t_max_c"] == pytest.approx(d.envelope_t_max_c)


def test_stuck_sensor_is_flagged_and_latches_a_fault_in_lockstep():
    with lab.connect("emulator", in_process=True, lockstep=True, noise=False,
                     faults={"stuck_sensor": 0}) as b:
        b.arm()
        t_step = b.set_and_read(200, 0, lease_ms=2000).device_time_ms
        with pytest.raises(PeltierFaultError) as info:
            for _ in range(40):  # 10 s of device time
                b.wait(0.25)
                b.set_out(200, 0, lease_ms=2000)
        assert info.value.fault_bits == SENSOR_STUCK and "sensor_stuck" in str(info.value)
        fault = b.faults()[0]
        assert fault["fault_bits"] == SENSOR_STUCK and fault["sensor"] == 0
        assert fault["device_time_ms"] - t_step == 5000  # the documented window
        s = b.sample()
        assert s.sensor_flags[0] == STUCK and s.sensor_flags[1] == SENSOR_OK
        assert s.applied == (0, 0) and not s.armed
        b.clear_fault()
        assert b.sample().sensor_flags[0] == SENSOR_OK


def test_a_live_sensor_through_the_same_step_is_not_stuck():
    with lab.connect("emulator", in_process=True, lockstep=True, noise=False) as b:
        b.arm()
        for _ in range(60):  # 15 s of device time, steady drive after the step
            b.set_out(200, 0, lease_ms=2000)
            b.wait(0.25)
        s = b.sample()
        assert s.fault_bits == 0 and s.sensor_flags == (SENSOR_OK,) * 4 and s.applied == (200, 0)


def test_diagnostics_count_what_the_line_did():
    with lab.connect("emulator", in_process=True, lockstep=True, noise=False, retries=20,
                     faults={"byte_corrupt": 0.02}) as b:
        for _ in range(200):
            b.sample()
        d = b.diagnostics()
        st = b.emulator.emulator.status()
    assert st["bytes_corrupted"] > 0
    assert d.decode_errors > 0
    assert d.decode_errors == d.overflow_errors + d.cobs_errors + d.short_errors + d.crc_errors
    assert d.rx_overruns == 0 and d.frames_received > 200
    assert "decode_errors=" in repr(d)


def test_emulator_help_explains_every_fault_with_its_unit(capsys):
    with pytest.raises(SystemExit) as info:
        emu_cli.main(["--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    for key in emu_cli.FAULT_KEYS:
        assert f"{key}=VALUE" in text
        assert any(u in emu_cli.FAULT_HELP[key] for u in ("probability", "fraction", "seconds",
                                                          "milliseconds", "index"))
