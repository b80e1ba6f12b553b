"""fracpp.lab end to end against the real Peltier emulator on a pseudo-terminal (no mock): the
subprocess emulator behind connect("emulator"), the context manager's safety checked on the
emulator's own state, an interlock trip as a typed exception with the data on disk, a step test
and a relay test through the serial protocol, and the CLI."""
import time

import numpy as np
import pytest

import fracpp
import fracpp.cli
import fracpp.lab as lab

SPEED = 20.0
OVER_TEMPERATURE = 1  # fault bit 0 of the protocol (protocol.hpp: fault_over_temperature)


@pytest.fixture
def emulator():
    """An in-process emulator whose state the test can inspect; stopped afterwards."""
    emu = lab.PeltierEmulator(speed=SPEED, seed=3, noise=False)
    path = emu.start()
    yield emu, path
    emu.stop()


# connect(path, ...) below skips the clock check (test_cli.py tests it): on a loaded host the
# emulator's clock can fall behind its speed, and that warning is not what these tests are about.


def wait_for(cond, timeout=5.0):
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if cond():
            return True
        time.sleep(0.005)
    return cond()


def test_connect_emulator_subprocess_handshake_and_termination():
    board = lab.connect("emulator", speed=SPEED)
    with board:
        assert board.info["firmware"] == "1.0.0"
        assert board.info["protocol_version"] == 1
        for _ in range(200):  # right after boot a sensor may not have been read yet
            s = board.sample()
            if all(int(f) & 1 for f in s.sensor_flags):
                break
        assert all(int(f) & 1 for f in s.sensor_flags)
        assert len(s.object_c) == 4 and np.all(np.abs(np.asarray(s.object_c) - 22.0) < 3.0)
        proc = board.emulator.proc
        assert proc.poll() is None
    assert proc.poll() is not None  # the emulator it started is gone


@pytest.mark.parametrize("exc", [RuntimeError, KeyboardInterrupt])
def test_context_manager_zeroes_and_disarms_the_device(emulator, exc):
    emu, path = emulator
    with pytest.raises(exc):
        with lab.connect(path, speed=SPEED, boot_wait=0.2, clock_check=0) as board:
            board.arm()
            board.set_out(90, -40, lease_ms=board.lease_max_ms)  # a lease far longer than the test
            assert wait_for(lambda: tuple(emu.applied) == (90, -40))
            assert emu.armed
            raise exc("stop")
    # on the device itself, right after the exit (long before the lease could expire)
    assert tuple(emu.applied) == (0, 0)
    assert not emu.armed


def test_interlock_trip_is_a_typed_fault_with_the_data_on_disk(tmp_path):
    # Lockstep (see test_step_test_through_the_protocol): the samples up to the trip are exact.
    with pytest.raises(lab.PeltierFaultError) as info:
        with lab.connect("emulator", speed=SPEED, in_process=True, seed=3, noise=False, lockstep=True,
                         faults={"over_temperature_at_s": 4.0}) as board:
            emu2 = board.emulator.emulator
            lab.step_test(board, input=0, amplitude=60, duration=30.0, period=0.25, pre=1.0,
                          out=tmp_path)
    assert info.value.fault_bits & OVER_TEMPERATURE
    assert emu2.fault_bits & OVER_TEMPERATURE and tuple(emu2.applied) == (0, 0)
    (csv,) = tmp_path.glob("step_u1-*.csv")
    meta, cols = lab.load_run(csv)
    assert meta["firmware"] == "1.0.0" and meta["experiment"]["amplitude"] == 60
    n = cols["counter"].size
    # the over-temperature event starts 4 s of device time after boot: the samples up to it
    assert n >= 8
    assert np.all(cols["device_time_ms"] <= 4000 + 500)
    assert np.all(np.diff(cols["device_time_ms"]) > 0)


def test_step_test_through_the_protocol(tmp_path):
    # Lockstep: the same pseudo-terminal and protocol, with the device clock driven by the host,
    # so that a loaded machine cannot skip ticks (a real-time run lost 2 of 88 samples at load 3).
    with lab.connect("emulator", speed=SPEED, in_process=True, seed=3, noise=False, lockstep=True) as board:
        r = lab.step_test(board, input=0, amplitude=100, duration=20.0, period=0.25, pre=2.0,
                          out=tmp_path)
    assert r.success, r.message
    meta, cols = lab.load_run(r.path)
    n = cols["counter"].size
    assert n == r.time.size == 8 + 80
    # every sample of the run is on disk, in order, one period of device time apart
    assert np.all(np.diff(cols["counter"]) > 0)
    dt = np.diff(cols["device_time_ms"])
    assert np.median(dt) == pytest.approx(250, abs=5)
    # the device applied what the host asked for (no slew limit in the default configuration)
    assert np.array_equal(cols["applied1"][9:], cols["u1_cmd"][9:])
    assert set(cols["u1_cmd"][8:]) == {100} and set(cols["u2_cmd"]) == {0}
    # positive PWM on Peltier 1 cools the plate above it (the negative gains of eq. 5.13)
    assert r.details["gain"][0] < 0
    png = r.save_png(tmp_path / "step.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_loop_on_the_emulator_reports_device_time_statistics(emulator):
    emu, path = emulator
    with lab.connect(path, speed=SPEED, boot_wait=0.2, clock_check=0) as board:
        loop = board.loop(0.1, ticks=40)
        times = [int(board.sample().device_time_ms) for _ in loop]
    st = loop.stats()
    assert st.ticks + st.missed == 40
    # the device clock advanced by the loop period per tick on average (speed declared right)
    per_tick = (times[-1] - times[0]) / (len(times) - 1 + st.missed) / 1000.0
    assert per_tick == pytest.approx(0.1, rel=0.2)


def test_cli_diagnose_and_step_against_the_emulator(tmp_path, capsys):
    assert fracpp.cli.main(["lab", "diagnose", "--port", "emulator", "--speed", "20",
                            "--rounds", "30", "--polarity", "4"]) == 0
    text = capsys.readouterr().out
    assert "firmware: 1.0.0" in text and "round trip" in text and "crc_errors" in text
    assert "u1 = +100: applied (100, 0)" in text and "u2 = +100: applied (0, 100)" in text
    assert fracpp.cli.main(["lab", "step", "--port", "emulator", "--speed", "40", "--duration",
                            "10", "--pre", "2", "--out", str(tmp_path)]) == 0
    assert len(list(tmp_path.glob("step_u1-*.csv"))) == 1
    assert len(list(tmp_path.glob("step_u1-*.png"))) == 1


def test_cli_relay_through_the_emulator(tmp_path, capsys):
    assert fracpp.cli.main(["lab", "relay", "--port", "emulator", "--speed", "60", "--kind",
                            "fo_integrator", "--alpha", "1.2", "--precondition", "60",
                            "--time-limit", "600", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "relay_u1_y0: ok: sustained oscillation" in text and "G(j omega)" in text
    assert len(list(tmp_path.glob("relay_u1_y0-*.csv"))) == 1
    assert len(list(tmp_path.glob("precondition-*.csv"))) == 1


def test_cli_lab_emulator_passes_its_options_through(capfd):
    assert fracpp.cli.main(["lab", "emulator", "--help"]) == 0
    assert "--fault" in capfd.readouterr().out


def test_metadata_names_the_emulator():
    with lab.connect("emulator", speed=SPEED, in_process=True, seed=4) as board:
        assert board.metadata()["emulator"].startswith("PeltierEmulator(speed=20")
        assert board.true_model()["heating"][0][0]["gain"] < 0
    with lab.connect("emulator", speed=SPEED) as board:
        assert "fracpp.lab.emulator --speed 20.0" in board.metadata()["emulator"]
        assert board.true_model() is None


def _late_every(board, n, factor=3.0):
    """Make every n-th wait of the board's host last ``factor`` times as long (a host that
    misses periods), in lockstep: the device sees exactly that."""
    calls = [0]
    sleep = board.sleep

    def late(seconds):
        calls[0] += 1
        sleep(seconds * (factor if calls[0] % n == 0 else 1.0))

    board.sleep = late


def test_relay_through_a_host_that_misses_periods_is_analysed_on_the_device_clock():
    """A host that misses every 17th period (its wait three times too long): the channel reports
    the device's sample times and the limit cycle is analysed on them, so the relay's frequency
    point is still the true element's (eq. 5.14, heating branch; the sensor filter 1/(0.2 s + 1)
    costs under 1 % here). Taken on the nominal grid the same run is off by about 9 %."""
    from fracpp.identify import Relay, relay_experiment

    with lab.connect("emulator", speed=60, in_process=True, seed=4, lockstep=True) as board:
        _late_every(board, 17)
        board.arm()
        ch = board.channel(input=0, output=0, period=0.5)
        ch.start(-45.0)
        for _ in range(200):
            ch.step(-45.0)
        r = relay_experiment(ch, Relay("fo_integrator", amplitude=30.0, alpha=1.2, hysteresis=0.3),
                             u0=-45.0, sign="auto", t_max=400.0)
        true = board.true_model()["heating"][0][0]
    assert r.success, r.message
    assert r.overruns > 5
    # the record's clock is the device's: longer than the nominal (n - 1) dt
    assert r.t[-1] > 1.05 * (r.t.size - 1) * ch.dt
    assert np.all(np.diff(r.t) >= 0.5 * ch.dt)
    G = fracpp.Fotf([true["gain"]], [0.0], [true["time_constant"], 1.0], [true["alpha"], 0.0])
    assert abs(r.G) == pytest.approx(abs(G(1j * r.omega)), rel=0.015)


def test_lockstep_runs_repeat_exactly_for_a_seed(tmp_path):
    runs = []
    for k in range(2):
        with lab.connect("emulator", speed=60, in_process=True, seed=6, lockstep=True) as board:
            r = lab.step_test(board, input=0, amplitude=-80, duration=20.0, period=0.25, pre=2.0,
                              out=tmp_path / str(k))
            loop = board.loop(0.25, ticks=10)
            for _ in loop:
                board.sample()
        assert r.success, r.message
        assert loop.stats().missed == 0 and loop.stats().jitter_max < 1e-9
        _, cols = lab.load_run(r.path)
        runs.append(cols)
    assert np.all(np.diff(runs[0]["device_time_ms"]) == 250)
    for key in ("device_time_ms", "object0_c", "object1_c", "ambient0_c", "applied1"):
        assert np.array_equal(runs[0][key], runs[1][key]), key
    assert np.ptp(runs[0]["object0_c"]) > 0.5  # the plate heated: not two constant records


def test_lockstep_needs_the_in_process_emulator(emulator):
    _, path = emulator
    with pytest.raises(ValueError, match="lockstep"):
        lab.connect("emulator", speed=SPEED, lockstep=True)
    with pytest.raises(ValueError, match="lockstep"):
        lab.connect(path, speed=SPEED, lockstep=True)
    emu = lab.PeltierEmulator(speed=SPEED)
    emu.start()
    try:
        with pytest.raises(RuntimeError, match="lockstep"):
            emu.advance(1.0)
    finally:
        emu.stop()
