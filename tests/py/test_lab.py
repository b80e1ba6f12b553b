"""fracpp.lab without the emulator: loop policies, the historian, the safe context manager and
the experiment templates against FakeClient, a small pure-Python TEST DOUBLE of PeltierClient on
a virtual clock (first-order plant with known gains). End-to-end runs through the real emulator
on a pty are in test_lab_emulator.py."""
import math

import numpy as np
import pytest

import fracpp.lab as lab
from fracpp.lab import experiments as ex


class VirtualClock:
    """Deterministic monotonic clock: sleep() advances it exactly."""

    def __init__(self):
        self.t = 0.0
        self.sleeps = []

    def __call__(self):
        return self.t

    def sleep(self, dt):
        assert dt >= 0
        self.sleeps.append(dt)
        self.t += dt

    def work(self, dt):
        self.t += dt


class FakeSample:
    def __init__(self, **kw):
        self.__dict__.update(kw)


class FakeClient:
    """TEST DOUBLE of fracpp._core.PeltierClient: y_i = 22 + sum_j K[i, j] x_j with
    tau dx_j/dt = u_j - x_j integrated exactly over piecewise-constant inputs on a virtual clock
    (device time = wall time x speed); lease expiry zeroes the outputs; an over-temperature
    interlock latches fault bit 0 and raises PeltierFaultError."""

    K = np.array([[-0.02, -0.008], [-0.01, -0.018], [-0.006, -0.02], [-0.015, -0.012]])
    tau = 5.0

    def __init__(self, clock, speed=1.0, firmware="1.0.0", t_max_c=80.0):
        self.clock, self.speed, self.firmware = clock, speed, firmware
        self.t_max_c = t_max_c
        self.x = np.zeros(2)
        self.u = np.zeros(2)
        self.armed = False
        self.fault_bits = 0
        self.lease_end = 0.0
        self.last = 0.0
        self.counter = 0
        self.seq = 0
        self.closed = False
        self.port = "/dev/fake"
        self.log = []

    def _now(self):
        return self.clock() * self.speed

    def _advance(self):
        now = self._now()
        # lease expiry inside the interval: integrate to it with u, then with 0
        for t_end in ((min(now, self.lease_end), now) if self.lease_end > self.last else (now,)):
            dt = t_end - self.last
            if dt > 0:
                self.x = self.u + (self.x - self.u) * math.exp(-dt / self.tau)
                self.last = t_end
            if t_end >= self.lease_end:
                self.u = np.zeros(2)
        if np.any(self.temps() > self.t_max_c) and not self.fault_bits:
            self.fault_bits = 1
            self.u = np.zeros(2)

    def temps(self):
        return 22.0 + self.K @ self.x

    def _check(self):
        self._advance()
        if self.fault_bits:
            e = lab.PeltierFaultError(f"device fault 0x{self.fault_bits:04x}")
            e.fault_bits = self.fault_bits
            raise e

    def hello(self):
        return {"protocol_version": 1, "firmware": self.firmware, "board_id": 42,
                "sensor_address": [0x5A, 0x5B, 0x5C, 0x5D], "reset_cause": "power_on",
                "config": {"output_limit": 255, "slew_limit": 0, "t_max_c": self.t_max_c,
                           "t_min_c": -20.0, "lease_min_ms": 20, "lease_max_ms": 5000,
                           "stale_ms": 1000}}

    def arm(self):
        self._check()
        self.armed = True
        self.log.append("arm")

    def disarm(self):
        self._advance()
        self.armed = False
        self.u = np.zeros(2)
        self.log.append("disarm")

    def clear_fault(self):
        self.fault_bits = 0

    def set_out(self, u1, u2, lease_ms):
        assert isinstance(u1, int) and isinstance(u2, int) and isinstance(lease_ms, int)
        self._check()
        self.u = np.array([u1, u2], float) if self.armed else np.zeros(2)
        self.lease_end = self._now() + lease_ms / 1000.0
        self.log.append(("set_out", u1, u2))

    def sample(self):
        self._check()
        self.counter += 1
        self.seq = (self.seq + 1) % 256
        y = self.temps()
        return FakeSample(device_time_ms=int(round(self._now() * 1000)), counter=self.counter,
                          seq=self.seq, object_c=y.copy(), ambient_c=np.full(4, 22.0),
                          object_raw=tuple(int(round((v + 273.15) / 0.02)) for v in y),
                          ambient_raw=(0, 0, 0, 0), sensor_flags=(1, 1, 1, 1),
                          applied=tuple(int(v) for v in self.u), fault_bits=self.fault_bits,
                          armed=self.armed, lease_expired=False)

    def set_and_read(self, u1, u2, lease_ms):
        self.set_out(u1, u2, lease_ms)
        return self.sample()

    def stats(self):
        return {"frames_sent": 0}

    def faults(self):
        return []

    def close(self):
        self.closed = True


def fake_board(speed=10.0, **kw):
    clock = VirtualClock()
    client = FakeClient(clock, speed=speed, **kw)
    return lab.Board(client, speed=speed, clock=clock, sleep=clock.sleep), client, clock


# --- the real-time loop --------------------------------------------------------------------

def run_loop(policy, slow_tick=3, slow_by=3.5, ticks=10, speed=1.0):
    clock = VirtualClock()
    loop = lab.RealTimeLoop(1.0, speed=speed, overrun=policy, ticks=ticks, clock=clock,
                            sleep=clock.sleep)
    seen = []
    for k in loop:
        seen.append((k, clock()))
        if k == slow_tick:
            clock.work(slow_by / speed)
    return seen, loop.stats()


def test_loop_skip_drops_the_missed_grid_points():
    # tick 3 starts at 3.0 and its body ends at 6.5: grid points 4 and 5 are dropped, 6 runs
    # at once (0.5 late), 7.. are back on the grid.
    seen, st = run_loop("skip")
    assert [k for k, _ in seen] == [0, 1, 2, 3, 6, 7, 8, 9]
    assert [t for _, t in seen] == [0.0, 1.0, 2.0, 3.0, 6.5, 7.0, 8.0, 9.0]
    assert (st.missed, st.overruns, st.ticks) == (2, 1, 8)
    assert st.jitter_max == pytest.approx(0.5)
    assert st.max_period == pytest.approx(3.5)


def test_loop_catch_up_runs_every_index():
    seen, st = run_loop("catch-up")
    assert [k for k, _ in seen] == list(range(10))
    # 4, 5, 6 back to back at 6.5 (4 and 5 a whole period or more late), then the grid
    assert [t for _, t in seen] == [0.0, 1.0, 2.0, 3.0, 6.5, 6.5, 6.5, 7.0, 8.0, 9.0]
    assert (st.missed, st.overruns) == (0, 2)


def test_loop_raise_on_overrun():
    with pytest.raises(lab.LoopOverrunError) as info:
        run_loop("raise")
    assert info.value.tick == 4
    assert info.value.lateness == pytest.approx(2.5)


def test_loop_statistics_are_in_device_time():
    # speed 20: a 1 s device period is 50 ms of wall time; statistics come back in device s
    seen, st = run_loop("skip", slow_tick=-1, speed=20.0, ticks=6)
    assert [t for _, t in seen] == pytest.approx([k / 20.0 for k in range(6)])
    assert st.mean_period == pytest.approx(1.0)
    assert st.std_period == pytest.approx(0.0, abs=1e-12)
    assert st.jitter_rms == pytest.approx(0.0, abs=1e-12)
    assert "6 ticks" in st.summary()


@pytest.mark.parametrize("kw, word", [(dict(period=0), "period"), (dict(period=1, speed=-1), "speed"),
                                      (dict(period=1, overrun="late"), "overrun"),
                                      (dict(period=1, ticks=-2), "ticks")])
def test_loop_rejects_bad_arguments(kw, word):
    with pytest.raises(ValueError, match=word):
        lab.RealTimeLoop(**kw)


# --- the historian -------------------------------------------------------------------------

def samples_of(n, client_clock=None):
    return [FakeSample(device_time_ms=100 * k, counter=k, seq=k % 256,
                       object_c=np.array([20.0 + k, 21.5, -3.25, 40.02]),
                       ambient_c=np.full(4, 22.0), sensor_flags=(1, 1, 3, 1),
                       applied=(k, -k), fault_bits=0, armed=True, lease_expired=k == 2)
            for k in range(n)]


def test_historian_round_trip_and_metadata(tmp_path):
    meta = {"firmware": "1.0.0", "board_id": 42, "config": {"lease_min_ms": 20},
            "experiment": {"amplitude": 80, "levels": np.array([1, 2])}}
    with lab.Historian(tmp_path, name="step u1", metadata=meta, batch=2, parquet=False) as h:
        for k, s in enumerate(samples_of(5)):
            h.record(s, u_cmd=(k, -k), tag="step", host_time=0.5 * k)
    m, cols = lab.load_run(h.path)
    assert h.path.name.startswith("step-u1-") and h.path.suffix == ".csv"
    assert m["firmware"] == "1.0.0" and m["board_id"] == 42
    assert m["experiment"] == {"amplitude": 80, "levels": [1, 2]}
    import fracpp
    assert m["fracpp"] == fracpp.__version__ and "start_utc" in m
    assert list(cols) == lab.COLUMNS
    assert cols["counter"].tolist() == [0, 1, 2, 3, 4]
    assert cols["device_time_ms"].tolist() == [0, 100, 200, 300, 400]
    assert cols["object0_c"].tolist() == [20.0, 21.0, 22.0, 23.0, 24.0]
    assert cols["object3_c"].tolist() == [40.02] * 5
    assert cols["flags2"].tolist() == [3] * 5
    assert cols["applied2"].tolist() == [0, -1, -2, -3, -4]
    assert cols["lease_expired"].tolist() == [0, 0, 1, 0, 0]
    assert cols["host_time"].tolist() == [0.0, 0.5, 1.0, 1.5, 2.0]
    assert set(cols["tag"]) == {"step"}


def test_historian_names_are_unique(tmp_path):
    paths = set()
    for _ in range(3):
        with lab.Historian(tmp_path, name="same", parquet=False) as h:
            paths.add(h.path)
    assert len(paths) == 3 and all(p.exists() for p in paths)


def test_historian_writes_batches_before_close_and_flushes_on_exception(tmp_path):
    h = lab.Historian(tmp_path, name="batch", batch=3, parquet=False)
    for s in samples_of(4):
        h.record(s)
    # one batch of 3 is on disk while the run goes on; the 4th row waits in the buffer
    assert len(h.path.read_text().splitlines()) == 2 + 3
    with pytest.raises(RuntimeError, match="boom"):
        with h:
            h.record(samples_of(1)[0])
            raise RuntimeError("boom")
    _, cols = lab.load_run(h.path)
    assert len(cols["counter"]) == 5


def test_historian_parquet_when_available(tmp_path):
    try:
        import pandas as pd
        import pyarrow  # noqa: F401
        have = True
    except ImportError:
        have = False
    with lab.Historian(tmp_path, name="pq", parquet=None) as h:
        for s in samples_of(3):
            h.record(s)
    pq = h.path.with_suffix(".parquet")
    if have:
        df = pd.read_parquet(pq)
        assert df["counter"].tolist() == [0, 1, 2]
    else:
        assert not pq.exists()
        with pytest.raises(ImportError):
            lab.Historian(tmp_path, name="pq", parquet=True)


def test_load_run_rejects_foreign_files(tmp_path):
    p = tmp_path / "x.csv"
    p.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="path"):
        lab.load_run(p)


# --- the board object ----------------------------------------------------------------------

def test_context_manager_zeroes_and_disarms_on_exception():
    board, client, _ = fake_board()
    with pytest.raises(ZeroDivisionError):
        with board:
            board.arm()
            board.set_out(120, -80)
            assert client.u.tolist() == [120, -80]
            1 / 0
    assert client.u.tolist() == [0, 0] and not client.armed and client.closed
    assert client.log[-2:] == [("set_out", 0, 0), "disarm"]


def test_context_manager_zeroes_and_disarms_on_keyboard_interrupt():
    board, client, _ = fake_board()
    with pytest.raises(KeyboardInterrupt):
        with board:
            board.arm()
            board.set_out(200, 200)
            raise KeyboardInterrupt
    assert client.u.tolist() == [0, 0] and not client.armed and client.closed


def test_unsupported_firmware_is_refused():
    clock = VirtualClock()
    with pytest.raises(lab.PeltierVersionError, match="firmware"):
        lab.Board(FakeClient(clock, firmware="2.3.0"), clock=clock, sleep=clock.sleep)


def test_outputs_are_rounded_and_clipped_to_the_limit():
    board, client, _ = fake_board()
    board.arm()
    board.set_out(300.4, -12.6)
    assert client.u.tolist() == [255, -13]
    with pytest.raises(ValueError, match="u2"):
        board.set_out(0, float("nan"))


def test_channel_applies_one_input_holds_the_other_and_waits_one_period():
    board, client, clock = fake_board(speed=10.0)
    board.arm()
    ch = board.channel(input=1, output=2, hold=30.0, period=0.5)
    assert ch.dt == 0.5
    y = [ch.step(100.0) for _ in range(8)]
    # exact first-order response of sensor 2 to u = (30, 100) from rest, sampled every 0.5 s
    t = 0.5 * np.arange(1, 9)
    K = FakeClient.K[2]
    expected = 22.0 + (K[0] * 30 + K[1] * 100) * (1 - np.exp(-t / FakeClient.tau))
    assert y == pytest.approx(expected, abs=1e-9)
    assert ch.time == pytest.approx(4.0 - 0.5)  # first sample at 0.5 s
    assert clock() == pytest.approx(4.0 / 10.0)  # wall time = device time / speed
    assert client.log[-2] == ("set_out", 30, 100)


def test_step_test_records_and_measures_the_gains(tmp_path):
    board, client, _ = fake_board(speed=50.0)
    with board:
        r = lab_step(board, tmp_path)
    assert r.success, r.message
    # after 60 s = 12 tau the response is within exp(-12) of the static gain K[:, 0]
    assert r.details["gain"] == pytest.approx(FakeClient.K[:, 0], rel=1e-4)
    meta, cols = lab.load_run(r.path)
    assert meta["experiment"]["amplitude"] == 80.0
    assert meta["board_id"] == 42
    assert len(cols["counter"]) == r.time.size == 4 + 120
    assert cols["u1_cmd"][:4].tolist() == [0] * 4 and set(cols["u1_cmd"][4:]) == {80}
    assert not client.armed and client.u.tolist() == [0, 0]


def lab_step(board, out):
    return ex.step_test(board, input=0, amplitude=80.0, duration=60.0, period=0.5, pre=2.0,
                        out=out)


def test_interlock_trip_raises_typed_fault_with_data_on_disk(tmp_path):
    board, client, _ = fake_board(speed=50.0, t_max_c=23.0)
    with pytest.raises(lab.PeltierFaultError) as info:
        with board:
            # heating: u = -255 raises sensor 0 by up to 5.1 degC; the interlock trips at 23
            ex.step_test(board, input=0, amplitude=-255, duration=60.0, period=0.5, pre=1.0,
                         out=tmp_path)
    assert info.value.fault_bits == 1
    (path,) = tmp_path.glob("step_u1-*.csv")
    _, cols = lab.load_run(path)
    n = len(cols["counter"])
    assert n > 3
    # the last sample on disk is the last good one: below the trip level, outputs on
    assert np.max(cols["object0_c"]) <= 23.0
    assert cols["applied1"][-1] == -255
    assert not client.armed


def test_ambient_check_reports_steady_and_drift():
    board, client, _ = fake_board(speed=50.0)
    r = ex.ambient_check(board, duration=20.0, period=0.5)
    assert r.success and r.details["mean_c"] == pytest.approx(np.full(4, 22.0))
    # a plate still relaxing from a previous heating run drifts: not steady
    client.x = np.array([-200.0, 0.0])
    client.u = np.zeros(2)
    r = ex.ambient_check(board, duration=20.0, period=0.5, drift_tolerance=0.2)
    assert not r.success and "drift" in r.message


def test_stair_and_prbs_templates():
    board, client, _ = fake_board(speed=50.0)
    r = ex.stair_test(board, input=1, levels=(50, 100), dwell=40.0, period=0.5)
    # settled level of every sensor after 40 s = 8 tau: K[:, 1] * level within exp(-6) (3/4 dwell)
    for lvl, got in zip((50, 100), r.details["settled_c"]):
        assert got - 22.0 == pytest.approx(FakeClient.K[:, 1] * lvl, rel=5e-3)
    r = ex.prbs_test(board, input=0, amplitude=40.0, bias=10.0, nbits=4, bit_time=1.0, period=0.5)
    assert set(r.commanded[:, 0]) == {50.0, -30.0} and r.success


@pytest.mark.parametrize("nbits", [3, 4, 5, 6, 7, 9, 10])
def test_prbs_is_a_maximum_length_sequence(nbits):
    b = lab.experiments.prbs_sequence(nbits, periods=2)
    n = 2**nbits - 1
    assert b.size == 2 * n
    assert np.array_equal(b[:n], b[n:])
    # m-sequence invariants: 2^(n-1) ones per period; circular autocorrelation -1 off peak
    assert np.sum(b[:n] > 0) == 2 ** (nbits - 1)
    ac = [np.dot(b[:n], np.roll(b[:n], k)) for k in range(1, n)]
    assert set(ac) == {-1.0}


def test_find_ports_returns_paths():
    ports = lab.find_ports()
    assert all(p.startswith("/dev/") for p in ports)


def test_connect_needs_a_port_or_the_emulator(monkeypatch):
    monkeypatch.delenv("FRACPP_PORT", raising=False)
    monkeypatch.setattr(lab.board, "find_ports", lambda: [])
    with pytest.raises(lab.NoPortError, match="emulator"):
        lab.connect()
    with pytest.raises(ValueError, match="speed"):
        lab.connect("/dev/ttyACM0", speed=0)
    with pytest.raises(ValueError, match="emulator options"):
        lab.connect("/dev/ttyACM0", seed=3)


def test_progress_bar_is_throttled_and_ends_with_a_newline():
    import io

    from fracpp.cli import Progress

    buf = io.StringIO()
    p = Progress("step", stream=buf, interval=3600.0, width=10)
    for k in range(1, 101):
        p(k, 100)
    text = buf.getvalue()
    # the first call draws, the throttle drops the rest until the final one
    assert text.count("\r") == 2 and text.endswith("100.0% \n")
    assert "[##########]" in text and p.calls == 100


def test_cli_lab_needs_a_subcommand():
    import fracpp.cli

    with pytest.raises(SystemExit) as info:
        fracpp.cli.main(["lab"])
    assert info.value.code == 2


def test_live_plot_is_throttled_and_saves_a_png(tmp_path):
    live = lab.LivePlot(min_interval=3600.0)
    board, client, _ = fake_board(speed=50.0)
    ex.step_test(board, input=0, amplitude=50.0, duration=5.0, period=0.5, pre=1.0, live=live)
    assert live.redraws == 1  # the first sample only; the throttle holds the rest back
    png = live.save(tmp_path / "live.png")
    assert live.redraws == 2 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(live._t) == 2 + 10


def test_experiment_result_plot_renders(tmp_path):
    board, _, _ = fake_board(speed=50.0)
    r = ex.step_test(board, input=1, amplitude=50.0, duration=5.0, period=0.5, pre=1.0)
    png = r.save_png(tmp_path / "r.png")
    assert png.stat().st_size > 5000
    t, y = r
    assert y.shape == (t.size, 4)


def test_ambient_check_leaves_flagged_readings_out():
    board, client, _ = fake_board(speed=50.0)
    real = client.sample
    calls = []

    def first_unread():  # sensor 3 not read yet in the first sample after boot: raw 0
        s = real()
        calls.append(1)
        if len(calls) == 1:
            s.object_c[3] = -273.15
            s.sensor_flags = (1, 1, 1, 0)
        return s

    client.sample = first_unread
    r = ex.ambient_check(board, duration=30.0, period=0.5)
    assert r.success, r.message
    assert r.details["mean_c"] == pytest.approx(np.full(4, 22.0))
    assert "1 flagged" in r.message


# --- impossible parameters, clipped outputs, unknown keywords (issue 11) --------------------

@pytest.mark.parametrize("kw, word", [
    (dict(amplitude=1e6), "amplitude"), (dict(amplitude=0.0), "amplitude"),
    (dict(amplitude=float("nan")), "amplitude"), (dict(duration=-10.0), "duration"),
    (dict(duration=0.5), "duration"), (dict(pre=-1.0), "pre"), (dict(period=0.0), "period"),
    (dict(period=float("inf")), "period"), (dict(hold=300.0), "hold"), (dict(input=2), "input"),
    (dict(duration=1e9, period=1e-3), "samples")])
def test_step_test_refuses_impossible_parameters(kw, word):
    board, client, _ = fake_board(speed=50.0)
    args = dict(input=0, amplitude=80.0, duration=5.0, period=0.5, pre=1.0)
    args.update(kw)
    with pytest.raises(ValueError, match=word):
        ex.step_test(board, **args)
    assert client.log == []  # refused before anything reached the device


@pytest.mark.parametrize("call, word", [
    (lambda b: ex.ambient_check(b, duration=-5.0), "duration"),
    (lambda b: ex.ambient_check(b, period=0.0), "period"),
    (lambda b: ex.ambient_check(b, drift_tolerance=-0.1), "drift_tolerance"),
    (lambda b: ex.stair_test(b, levels=(40, 300)), "levels"),
    (lambda b: ex.stair_test(b, dwell=0.0), "dwell"),
    (lambda b: ex.prbs_test(b, amplitude=200.0, bias=100.0), "bias \\+ amplitude"),
    (lambda b: ex.prbs_test(b, bit_time=-1.0), "bit_time"),
    (lambda b: ex.relay_test(b, _relay(amplitude=250.0), u0=-45.0), "relay level"),
    (lambda b: ex.relay_test(b, _relay(), period=-0.5), "period"),
    (lambda b: ex.run_open_loop(b, [[0.0, 400.0]]), "output limit")])
def test_every_template_refuses_impossible_parameters(call, word):
    board, client, _ = fake_board(speed=50.0)
    with pytest.raises(ValueError, match=word):
        call(board)
    assert client.log == []


def _relay(**kw):
    from fracpp.identify import Relay

    return Relay("hysteresis", hysteresis=0.2, **{"amplitude": 30.0, **kw})


def test_ambient_check_on_too_few_samples_gives_no_verdict():
    # 2 s at 0.5 s: 4 readings per sensor. It used to say "steady" (with a drift of 1.2 degC/min
    # excused by its own standard error); now it is a failure that says why.
    board, client, _ = fake_board(speed=50.0)
    client.x = np.array([-200.0, 0.0])  # a plate still relaxing: drifting
    r = ex.ambient_check(board, duration=2.0, period=0.5)
    assert not r.success
    assert "too few samples for a verdict" in r.message and "at least 10" in r.message


class ClippingClient(FakeClient):
    """A device that applies at most 60 counts although its configuration says 255 (the
    compile-time envelope of a firmware tightened below the configured limit)."""

    def set_out(self, u1, u2, lease_ms):
        super().set_out(u1, u2, lease_ms)
        self.u = np.clip(self.u, -60, 60)


def test_step_test_computes_the_gain_with_the_applied_value_and_warns_when_clipped():
    clock = VirtualClock()
    client = ClippingClient(clock, speed=50.0)
    board = lab.Board(client, speed=50.0, clock=clock, sleep=clock.sleep)
    with pytest.warns(ex.OutputClippedWarning, match="asked for 80 .* applied 60"):
        r = ex.step_test(board, input=0, amplitude=80.0, duration=60.0, period=0.5, pre=2.0)
    assert r.success, r.message
    assert r.details["applied_amplitude"] == 60.0
    # per applied count: the true static gain K[:, 0] (12 tau after the step), not 60/80 of it
    assert r.details["gain"] == pytest.approx(FakeClient.K[:, 0], rel=1e-4)
    assert "the device applied 60" in r.message
    with pytest.warns(ex.OutputClippedWarning, match="stair 2"):
        r = ex.stair_test(board, input=1, levels=(50, 100), dwell=10.0, period=0.5)
    assert r.details["applied_levels"].tolist() == [50.0, 60.0]


def test_connect_names_an_unknown_keyword_and_lists_the_accepted_ones():
    for in_process in (False, True):
        with pytest.raises(TypeError, match=r"connect\(\) got unknown keyword argument 'bogus'"
                                            r".*seed, noise, faults, ambient_c, lockstep"):
            lab.connect("emulator", in_process=in_process, bogus=1)
    with pytest.raises(ValueError, match="ambient_c.*in_process"):
        lab.connect("emulator", ambient_c=30.0)


def test_step_test_leaves_readings_never_taken_out_of_the_baseline():
    # Right after boot sensors 1-3 had not been read: -273.15 degC with flags 0 (no "ok"). They
    # entered the baseline and the step reported "+147 degC"; now only readings flagged ok count.
    board, client, _ = fake_board(speed=50.0)
    real = client.sample
    calls = []

    def first_unread():
        s = real()
        calls.append(1)
        if len(calls) == 1:
            s.object_c[1:] = -273.15
            s.sensor_flags = (1, 0, 0, 0)
        return s

    client.sample = first_unread
    r = ex.step_test(board, input=0, amplitude=80.0, duration=60.0, period=0.5, pre=2.0)
    assert r.success, r.message
    assert r.details["gain"] == pytest.approx(FakeClient.K[:, 0], rel=1e-4)
    assert r.details["baseline_c"] == pytest.approx(np.full(4, 22.0))
    # a sensor never read at all: no gain for it, and the step says so
    client.sample = lambda: _unread(real(), 2)
    r = ex.step_test(board, input=0, amplitude=80.0, duration=5.0, period=0.5, pre=1.0)
    assert not r.success and "sensors [2] have no valid reading" in r.message
    assert np.isnan(r.details["gain"][2]) and np.all(np.isfinite(r.details["gain"][[0, 1, 3]]))


def _unread(s, k):
    s.object_c[k] = -273.15
    flags = list(s.sensor_flags)
    flags[k] = 0
    s.sensor_flags = tuple(flags)
    return s
