"""The real firmware in the loop: build/firmware/peltier.elf on simavr's ATmega328P behind
``fracpp-peltier-hil`` (issue 17), through the same host client as the emulator.

The protocol checks run against both targets (the lockstep emulator and the lockstep HIL
harness, parametrized), so a difference is the firmware's and shows as one target failing. The
outputs are also checked where the plant sees them: for the HIL target that is the chip's
compare registers and direction pins as the harness reads them, not what the firmware reports.
References: docs/protocol.md's rules (lease, limits, slew, stream period, reply cache, BOOT),
the MLX90614's SMBus format, and the true plant elements of eqs. 5.13/5.14
(lab.workflow.true_elements) for the identification. Each test starts its harness and stops it.
"""
import os
import select
import subprocess
import sys

import numpy as np
import pytest

import fracpp.lab as lab
from fracpp import _core
from fracpp._core import PeltierClient, PeltierEmulator, PeltierFaultError, PeltierStatusError
from fracpp.lab import hil as hil_mod
from fracpp.lab.board import InProcessEmulator
from fracpp.lab.workflow import sensed_response, true_elements

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ELF = os.environ.get("FRACPP_FIRMWARE_ELF", os.path.join(REPO, "build", "firmware", "peltier.elf"))

# docs/protocol.md
SENSOR_OK, READ_ERROR, STALE, UNREAD = 1, 2, 4, 8
OVER_TEMPERATURE, SENSOR_ERROR = 1, 4
ARMED, LEASE_EXPIRED = 1, 2
HELLO, SAMPLE, DIAGNOSTICS = 0x01, 0x06, 0x0A
REPLY = 0x80


class HilTarget:
    """The firmware on simavr in lockstep; outputs() reads the chip's PWM and direction pins."""

    name = "hil"

    def __init__(self, faults=(), noise=False, timing=False):
        self.proc = hil_mod.HilProcess(elf=ELF, lockstep=True, noise=noise, faults=faults,
                                       timing=timing)
        self.path = self.proc.path
        self.sleep = self.proc.sleep
        self.clock = self.proc.clock
        self.sleep(0.05)  # boot: the firmware reads every sensor, then sends BOOT

    def outputs(self):
        s = self.proc.status()
        return s["u1"], s["u2"]

    def stop(self):
        rc = self.proc.stop()
        err = self.proc.stop_and_stderr()
        assert rc == 0, err


class EmulatorTarget:
    """The emulator (the same DeviceCore compiled for the host) in lockstep, in process."""

    name = "emulator"

    def __init__(self, faults=None, noise=False):
        self.emu = InProcessEmulator(speed=1.0, noise=noise, faults=faults, lockstep=True)
        self.path = self.emu.path
        self.sleep = self.emu.sleep
        self.clock = self.emu.clock
        self.sleep(0.05)

    def outputs(self):
        return tuple(self.emu.emulator.applied)

    def stop(self):
        self.emu.stop()


@pytest.fixture(params=["emulator", "hil"])
def target(request):
    t = HilTarget() if request.param == "hil" else EmulatorTarget()
    yield t
    t.stop()


@pytest.fixture
def hil():
    t = HilTarget()
    yield t
    t.stop()


def connect(path):
    return PeltierClient(path, timeout=1.0, retries=5, boot_wait=1.0)


# --- the protocol checks the emulator passes, against both targets -----------------------------

def test_handshake_arming_and_outputs_at_the_pins(target):
    with connect(target.path) as c:
        h = c.hello()
        assert h["protocol_version"] == 1 and h["firmware"] == "1.0.0"
        assert tuple(h["sensor_address"]) == (0x5A, 0x5B, 0x5C, 0x5D)
        assert h["reset_cause"] == "power_on"
        s = c.sample()
        assert s.sensor_flags == (SENSOR_OK,) * 4  # the boot sweep read every sensor
        np.testing.assert_allclose(s.object_c, 22.0, atol=0.1)  # the plate at ambient
        np.testing.assert_allclose(s.object_c, np.array(s.object_raw) * 0.02 - 273.15, atol=1e-9)
        with pytest.raises(PeltierStatusError) as info:
            c.set_out(10, 0, 1000)
        assert info.value.status == 3  # not armed
        with pytest.raises(PeltierStatusError) as info:
            c.set_out(0, 0, h["config"]["lease_min_ms"] - 1)
        assert info.value.status == 2  # bad value
        assert target.outputs() == (0, 0)
        c.arm()
        s = c.set_and_read(50, -50, 1000)
        assert s.armed and s.applied == (50, -50)
        target.sleep(0.005)
        assert target.outputs() == (50, -50)
        c.set_out(-200, 120, 1000)
        target.sleep(0.005)
        assert target.outputs() == (-200, 120)
        c.disarm()
        target.sleep(0.005)
        assert target.outputs() == (0, 0)


def test_lease_expires_at_the_documented_time(target):
    with connect(target.path) as c:
        c.arm()
        t0 = c.set_and_read(120, -120, 600).device_time_ms
        target.sleep(0.55)
        s = c.sample()
        assert s.device_time_ms - t0 < 600 and s.applied == (120, -120) and not s.lease_expired
        assert target.outputs() == (120, -120)
        target.sleep(0.1)
        s = c.sample()
        assert s.device_time_ms - t0 >= 600
        assert s.applied == (0, 0) and s.lease_expired and s.armed
        assert target.outputs() == (0, 0)


def test_output_limit_clamps_and_slew_ramps(target):
    with connect(target.path) as c:
        assert c.set_config(output_limit=100)["output_limit"] == 100
        c.arm()
        assert c.set_and_read(200, -255, 2000).applied == (100, -100)
        target.sleep(0.005)
        assert target.outputs() == (100, -100)
        c.set_config(output_limit=255, slew_limit=2)  # 2 counts per millisecond
        t0 = c.set_and_read(0, 0, 2000).device_time_ms
        target.sleep(0.01)
        s0 = c.set_and_read(200, 0, 2000)
        target.sleep(0.04)
        s1 = c.sample()
        dt = s1.device_time_ms - s0.device_time_ms
        assert s0.device_time_ms > t0
        # a ramp of 2 counts per ms from where the command found the output (docs/protocol.md)
        assert abs(s1.applied[0] - (s0.applied[0] + 2 * dt)) <= 2
        assert 0 < s1.applied[0] < 200
        target.sleep(0.2)
        assert c.sample().applied == (200, 0)
        assert target.outputs() == (200, 0)


def test_stream_is_paced_by_the_device_clock(target):
    with connect(target.path) as c:
        c.stream(20)
        target.sleep(0.25)
        got = [c.next_stream_sample(5.0) for _ in range(10)]
        c.stream(0)
    assert all(g is not None for g in got)
    dt = np.diff([g.device_time_ms for g in got])
    assert np.all(dt > 0) and np.median(dt) == 20


def _raw_port(path):
    """The pty opened raw, after the frames already sent (BOOT) are read away."""
    fd = os.open(path, os.O_RDWR | os.O_NOCTTY | os.O_NONBLOCK)
    while select.select([fd], [], [], 0.2)[0]:
        if not os.read(fd, 4096):
            break
    return fd


def _sample(c, faults):
    """A sample; a FAULT frame the device sent meanwhile raises first: recorded in faults."""
    try:
        return c.sample()
    except PeltierFaultError as exc:
        faults.append(exc.fault_bits)
        return c.sample()


def _frames(fd, target, seconds=0.02):
    """The frames the device sends while ``seconds`` of device time run."""
    target.sleep(seconds)
    data = b""
    while select.select([fd], [], [], 0.2)[0]:
        chunk = os.read(fd, 4096)
        if not chunk:
            break
        data += chunk
    # (version, type, seq, payload) per frame
    return _core.PeltierFrameDecoder().push(data), data


def test_bad_frames_and_garbage_are_dropped_and_counted(target):
    rng = np.random.default_rng(4)
    fd = _raw_port(target.path)
    try:
        good = _core.encode_frame(SAMPLE, 3)
        bad_crc = bytearray(good)
        bad_crc[2] ^= 0x01  # a payload/CRC byte flipped, still valid COBS
        garbage = rng.integers(1, 256, size=20, dtype=np.uint8).tobytes() + b"\x00"
        overlong = bytes([0xFF] * 80) + b"\x00"
        os.write(fd, bytes(bad_crc) + garbage + overlong)
        replies, _ = _frames(fd, target)
        assert replies == []  # no reply to anything that is not a frame
        os.write(fd, _core.encode_frame(HELLO, 9, version=2))
        replies, _ = _frames(fd, target)
        assert len(replies) == 1
        version, type_, seq, payload = replies[0]
        assert (version, type_, seq) == (1, HELLO | REPLY, 9)
        assert bytes(payload) == bytes([6, 1])  # bad_version, then the device's version 1
    finally:
        os.close(fd)
    with connect(target.path) as c:
        d = c.diagnostics()
        assert d.decode_errors == 3
        assert d.crc_errors >= 1 and d.overflow_errors == 1
        assert d.decode_errors == d.overflow_errors + d.cobs_errors + d.short_errors + d.crc_errors
        assert d.rx_overruns == 0
        assert c.sample().fault_bits == 0


def test_a_repeated_command_is_executed_once(target):
    fd = _raw_port(target.path)
    try:
        frame = _core.encode_frame(SAMPLE, 77)
        os.write(fd, frame)
        first, raw1 = _frames(fd, target)
        os.write(fd, frame)  # a retry: same seq, same payload
        second, raw2 = _frames(fd, target)
        os.write(fd, _core.encode_frame(SAMPLE, 78))
        third, _ = _frames(fd, target)
    finally:
        os.close(fd)
    assert len(first) == len(second) == len(third) == 1
    assert raw1 == raw2  # the cached reply itself: same counter, same device time
    # reply payload: status, then the Sample: device_time_ms u32, counter u32, ...
    assert first[0][3][0] == 0 and third[0][3][0] == 0
    counter = int.from_bytes(bytes(first[0][3][5:9]), "little")
    assert int.from_bytes(bytes(third[0][3][5:9]), "little") == counter + 1
    with connect(target.path) as c:
        assert c.diagnostics().duplicates == 1


def test_over_temperature_on_the_heated_plate_cuts_the_outputs(target):
    with connect(target.path) as c:
        t_max = c.set_config(t_max_c=23.0)["t_max_c"]  # 1 K above the plate
        c.arm()
        with pytest.raises(PeltierFaultError) as info:
            for _ in range(100):  # 10 s of device time at most
                c.set_out(-255, 0, 1000)  # heating (eq. 5.14): +40 K at steady state
                target.sleep(0.1)
        assert info.value.fault_bits & OVER_TEMPERATURE
        fault = c.faults()[0]
        assert fault["fault_bits"] & OVER_TEMPERATURE and fault["value_c"] > t_max
        s = c.sample()
        assert not s.armed and s.applied == (0, 0)
        assert target.outputs() == (0, 0)


# --- what only the firmware on the chip can show ------------------------------------------------

def test_reset_button_boots_with_the_external_cause_in_the_safe_state(hil):
    with connect(hil.path) as c:
        c.arm()
        c.set_out(150, -80, 5000)
        hil.sleep(0.005)
        assert hil.outputs() == (150, -80)
        boots = c.stats()["boots"]
        hil.proc.reset()
        hil.sleep(0.05)
        assert hil.outputs() == (0, 0)
        assert c.hello()["reset_cause"] == "external"
        assert c.stats()["boots"] == boots + 1
        s = c.sample()
        assert not s.armed and s.applied == (0, 0) and s.device_time_ms < 200
        c.arm()
        assert c.set_and_read(10, 0, 1000).applied == (10, 0)


def test_a_hung_main_loop_is_reset_by_the_watchdog(hil):
    with connect(hil.path) as c:
        c.arm()
        c.set_out(100, 0, 5000)
        hil.sleep(0.005)
        t_hang = hil.proc.time_ms()
        hil.proc.hang()
        hil.sleep(0.2)  # within the 250 ms watchdog (WDTO_250MS): the outputs stay as they were
        st = hil.proc.status()
        assert st["resets"] == 0 and (st["u1"], st["u2"]) == (100, 0)
        hil.sleep(0.15)
        st = hil.proc.status()
        assert st["resets"] == 1 and st["hangs"] == 1
        assert (st["u1"], st["u2"]) == (0, 0)
        assert hil.proc.time_ms() - t_hang < 400
        assert c.hello()["reset_cause"] == "watchdog"
        s = c.sample()
        assert not s.armed and s.fault_bits == 0


@pytest.mark.parametrize("fault", ["bad_pec", "nack", "error_flag"])
def test_an_mlx90614_fault_is_flagged_and_never_read_as_a_temperature(hil, fault):
    tripped = []
    with connect(hil.path) as c:
        c.arm()
        c.set_out(-200, 0, 10000)  # heat zone 0 so that a stale reading differs from the truth
        hil.sleep(0.5)
        before = c.sample()
        hil.proc.fault(f"{fault}:0")
        hil.sleep(0.02)  # one sweep (16 ms): sensor 0 read once more, and failed
        s = _sample(c, tripped)
        assert s.sensor_flags[0] & READ_ERROR and not s.sensor_flags[0] & SENSOR_OK
        assert s.sensor_flags[1:] == (SENSOR_OK,) * 3
        # the last good reading is kept: 20 ms of heating move it by a count or two, while a
        # word with the bad-PEC corruption (low byte ^ 0x5A) would be >= 38 counts off and one
        # with the error flag >= 0x8000
        held = s.object_raw[0]
        assert abs(held - before.object_raw[0]) <= 5
        hil.sleep(0.05)  # three failed reads in a row: sensor_error latches, outputs cut
        s = _sample(c, tripped)
        assert tripped and tripped[0] & SENSOR_ERROR
        assert s.fault_bits & SENSOR_ERROR and not s.armed and s.applied == (0, 0)
        assert hil.outputs() == (0, 0)
        assert s.object_raw[0] == held
        with pytest.raises(PeltierFaultError):
            c.clear_fault()  # the condition still holds
        st = hil.proc.status()
        served = {"bad_pec": st["bad_pec_served"], "nack": st["nacks"],
                  "error_flag": st["error_flag_served"]}[fault]
        assert served >= 3
        hil.proc.clear()
        hil.sleep(0.05)
        c.clear_fault()
        c.arm()
        s = c.set_and_read(0, 0, 1000)
        assert s.sensor_flags == (SENSOR_OK,) * 4 and s.fault_bits == 0 and s.armed
        # the plate kept heating while the reading was held: the new one is the plate's
        assert s.object_raw[0] > held


def test_a_bus_held_low_times_out_recovers_the_bus_and_reads_again(hil):
    tripped = []
    with connect(hil.path) as c:
        before = c.sample()
        hil.proc.fault("bus_low")
        hil.sleep(0.1)
        s = _sample(c, tripped)
        assert tripped and tripped[0] & SENSOR_ERROR
        assert all(f & READ_ERROR for f in s.sensor_flags)
        assert s.object_raw == before.object_raw  # nothing new accepted
        st = hil.proc.status()
        assert st["bus_low_events"] > 0
        assert st["recovery_clocks"] >= 9  # the nine-clock recovery (firmware/smbus.cpp)
        hil.proc.clear()
        hil.sleep(0.05)
        c.clear_fault()
        assert c.sample().sensor_flags == (SENSOR_OK,) * 4
        assert hil.proc.status()["recovery_clocks"] % 9 == 0


# --- identification through fracpp.lab.connect ---------------------------------------------------

def _board(target):
    board = lab.connect(target.path, speed=1.0, timeout=1.0, retries=5, boot_wait=1.0, clock_check=0)
    board.clock, board.sleep = target.clock, target.sleep
    return board


def test_step_identifies_the_true_heating_element_as_on_the_emulator():
    t = HilTarget(noise=True)
    try:
        with _board(t) as board:
            ident = lab.identify_element(board, input=0, output=0, amplitude=-60, duration=150,
                                         period=0.2, pre=5)
    finally:
        t.stop()
    truth = PeltierEmulator().true_model()["heating"][0][0]
    assert ident.success, ident.message
    p = ident.params
    # the tolerances of the emulator's test (tests/py/test_lab_control.py)
    assert p["K"] == pytest.approx(truth["gain"], rel=0.05)
    assert p["alpha"] == pytest.approx(truth["alpha"], abs=0.05)
    assert p["T"] == pytest.approx(truth["time_constant"], rel=0.15)
    assert 0.05 < p["L"] < 0.6


def test_relay_gives_the_true_element_frequency_point():
    from fracpp.identify import Relay, relay_experiment

    t = HilTarget(noise=True)
    try:
        with _board(t) as board:
            board.arm()
            ch = board.channel(input=0, output=0, period=0.5)
            ch.start(-45.0)
            for _ in range(200):
                ch.step(-45.0)
            r = relay_experiment(ch, Relay("fo_integrator", amplitude=30.0, alpha=1.2, hysteresis=0.3),
                                 u0=-45.0, sign="auto", t_max=400.0)
    finally:
        t.stop()
    model = PeltierEmulator().true_model()
    truth = true_elements(model, outputs=[0], inputs=[0], direction="heating")
    assert r.success, r.message
    g = sensed_response(truth[0, 0], model["sensor"], r.omega)
    # as in tests/py/test_lab_emulator.py: within 1.5 % of the true element's gain there
    assert abs(r.G) == pytest.approx(abs(g), rel=0.015)


@pytest.mark.parametrize("args, word", [(["--fault", "bogus"], "fault must be"),
                                        (["--speed", "2000"], "--speed must be in"),
                                        (["--elf", "/nonexistent.elf"], "cannot read")])
def test_command_line_errors_name_the_option(args, word):
    r = subprocess.run([sys.executable, "-m", "fracpp.lab.hil", "--elf", ELF, *args],
                       capture_output=True, text=True, timeout=60)
    assert r.returncode == 2 and word in r.stderr
    with pytest.raises(hil_mod.HilError, match="no firmware ELF"):
        hil_mod.firmware_elf("/nonexistent/peltier.elf")
    with pytest.raises(ValueError, match="speed"):
        hil_mod.HilProcess(elf=ELF, speed=-1.0)
