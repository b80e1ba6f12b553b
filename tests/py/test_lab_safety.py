"""Safety in closed loop (issue 15): the controllers run inside the board's lease and interlocks.

Every case runs a controller through the serial protocol against an emulator started here: the
in-process one in lockstep where timing matters (its clock advances only while the host waits,
so a stall lasts exactly what the test says), the ``fracpp-peltier-emu`` subprocess on a pty for
a host that is killed. The expected behaviour is the documented one (docs/protocol.md, "State
machine" and "Interlocks"; device_core.hpp), not numbers this code printed:

- every accepted SET_OUT / SET_AND_READ sets a deadline ``now + lease_ms``; when it passes, the
  outputs drop to 0 at once and state bit lease_expired is set until the next accepted command;
  expiry does not disarm (so a host that dies stops the Peltiers within its lease);
- an interlock latches its fault bit, disarms and cuts the outputs at once; a non-zero SET_OUT is
  then answered ``faulted`` (PeltierFaultError);
- sensor_stuck: a step of at least 100 counts of a Peltier that its sensors do not follow by a
  count within 5 s of device time; over_temperature: a reading above t_max (70 degC);
- the host zeroes the outputs and disarms when a run ends, whatever ended it, and the historian's
  file holds the samples recorded so far (flushed at the end, and every ``batch`` rows).
"""
import inspect
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import fracpp.control as ctl
import fracpp.lab as lab
from fracpp import Fotf, tf_matrix
from fracpp.lab.board import EmulatorProcess
from fracpp.lab.historian import Historian
from fracpp.lab.mpc_study import BoardPlatform, run_study_loop

PERIOD = 0.2
AMBIENT = 22.0
#: Fault bits (docs/protocol.md, FaultInfo) and the sensor flag "stuck" (Sample, bit 4).
OVER_TEMPERATURE, SENSOR_STUCK, FLAG_STUCK = 1 << 0, 1 << 4, 1 << 4
#: The stuck-sensor check (device_core.hpp: kStuckStepCounts, kStuckWindowMs).
STUCK_STEP, STUCK_WINDOW_S = 100, 5.0
#: A PI for y0 <- u1 (heating gain about -0.16 degC per count, eq. 5.14): a 3 degC error asks
#: for -120 counts at once, beyond the stuck check's 100-count step.
PI = ctl.fopi(-40.0, -4.0, 0.9)


#: Link settings: generous, a loaded machine can leave the emulator unscheduled for a while.
LINK = dict(timeout=0.5, retries=5)


def _board(seed, **faults):
    return lab.connect("emulator", speed=50, in_process=True, seed=seed, lockstep=True,
                       ambient_c=AMBIENT, **LINK, **({"faults": faults} if faults else {}))


def _state(board):
    """(device s, applied (u1, u2), armed, lease expired, fault bits) of a SAMPLE now."""
    s = board.sample()
    return (int(s.device_time_ms) / 1000.0, tuple(int(a) for a in s.applied), bool(s.armed),
            bool(s.lease_expired), int(s.fault_bits))


def _assert_safe(board):
    t, applied, armed, _, _ = _state(board)
    assert applied == (0, 0) and not armed
    return t


class FailingBlock(ctl.FoPidBlock):
    """An FO-PI block whose update raises after ``good`` updates."""

    def __init__(self, C, dt, good):
        super().__init__(C, dt, u_min=-255, u_max=255)
        self.good, self.calls = good, 0

    def update(self, r, y):
        self.calls += 1
        if self.calls > self.good:
            raise RuntimeError("controller failure injected by the test")
        return super().update(r, y)


class FailingMimo:
    """A 2x2 controller (``step(y, r) -> u``, as run_study_loop takes) heating both Peltiers at
    -120 counts, raising after ``good`` steps."""

    def __init__(self, good):
        self.good, self.calls = good, 0

    def reset(self):
        self.calls = 0

    def step(self, y, r):
        self.calls += 1
        if self.calls > self.good:
            raise RuntimeError("controller failure injected by the test")
        return np.array([-120.0, -120.0])


def _rows_match_run(path, run):
    meta, cols = lab.load_run(path)
    assert cols["counter"].size == run.time.size
    assert np.array_equal(cols["applied1"], run.applied[:, 0].astype(int))
    assert np.array_equal(cols["applied2"], run.applied[:, 1].astype(int))
    return meta, cols


# --- (a) a controller that throws -------------------------------------------------------------

def test_a_throwing_fopi_block_leaves_the_outputs_off_and_its_samples_on_disk(tmp_path):
    n0, good = int(round(2.0 / PERIOD)), 40
    with _board(11) as board:
        block = FailingBlock(PI, PERIOD, good)
        run = lab.run_controller(board, block, setpoint=AMBIENT + 3.0, duration=60.0,
                                 period=PERIOD, baseline=2.0, out=tmp_path)
        t_after = _assert_safe(board)
    assert not run.success
    assert isinstance(run.error, RuntimeError) and "injected" in run.message
    # the tick whose update raised was read and recorded first: n0 baseline ticks, `good`
    # updates, and that one
    assert run.time.size == n0 + good + 1
    # the controller was driving when it failed (its output is applied one tick later)
    assert run.applied[-1, 0] < 0
    # the host made the board safe at once, well within the lease
    _, cols = _rows_match_run(run.path, run)
    assert t_after - cols["device_time_ms"][-1] / 1000.0 <= board.lease_for(PERIOD) / 1000.0


def test_a_throwing_mimo_controller_in_the_study_loop(tmp_path):
    n0, good = int(round(2.0 / PERIOD)), 30
    with _board(12) as board:
        with Historian(tmp_path, "study") as h:
            platform = BoardPlatform(board, period=PERIOD, historian=h)
            run = run_study_loop(platform, FailingMimo(good), "failing", duration=60.0,
                                 baseline=2.0, period=PERIOD)
        _assert_safe(board)
        samples = platform.samples
    assert not run.success and isinstance(run.error, RuntimeError)
    assert "RuntimeError" in run.message
    assert len(samples) == n0 + good + 1
    assert tuple(samples[-1].applied) == (-120, -120)
    _, cols = lab.load_run(h.path)
    assert np.array_equal(cols["counter"], [int(s.counter) for s in samples])


# --- (b) the host stalls ------------------------------------------------------------------------

def _watch_lease(board, seconds, step=0.02):
    """Poll SAMPLE (which does not renew the lease) every ``step`` device s for ``seconds``."""
    out = [_state(board)]
    for _ in range(int(round(seconds / step))):
        board.wait(step)
        out.append(_state(board))
    return out


def _check_expiry(watch, lease_s, driven, tol=0.02):
    """Outputs as commanded until the lease from the first poll (the last SET_AND_READ) ends, zero
    and lease_expired from then on, still armed."""
    t0 = watch[0][0]
    for t, applied, armed, expired, bits in watch:
        assert armed and bits == 0
        if t - t0 < lease_s - tol:
            assert applied == driven and not expired
        elif t - t0 > lease_s + tol:
            assert applied == (0, 0) and expired


def test_a_stalled_host_loses_the_outputs_within_its_lease_and_then_resumes(tmp_path):
    n0, k_stall, stall = int(round(2.0 / PERIOD)), 60, 3.0
    with _board(13) as board:
        lease_s = board.lease_for(PERIOD) / 1000.0
        assert stall > 2 * lease_s
        watch = []

        def progress(k, n):
            if k == k_stall:
                watch.extend(_watch_lease(board, stall))

        run = lab.run_controller(board, PI, setpoint=AMBIENT + 3.0, duration=20.0,
                                 period=PERIOD, baseline=2.0, out=tmp_path, progress=progress)
        _assert_safe(board)
    assert run.success, run.message
    driven = tuple(int(a) for a in run.applied[k_stall - 1])
    assert driven[0] < 0
    _check_expiry(watch, lease_s, driven)
    # the loop dropped the ticks it missed ("skip") and went on with a new lease
    assert run.loop.missed == pytest.approx(stall / PERIOD, abs=1)
    # SET_AND_READ answers after it renewed the lease: the run's own record shows the outputs
    # driven again at once (the expiry is seen by the SAMPLEs above and in loop.missed)
    _, cols = _rows_match_run(run.path, run)
    assert np.all(cols["lease_expired"] == 0) and np.all(cols["armed"] == 1)
    assert np.all(run.applied[k_stall:, 0] < 0)


# --- (c) the host dies ----------------------------------------------------------------------------

HOST = textwrap.dedent("""
    import sys
    import fracpp.control as ctl
    import fracpp.lab as lab
    port, out, speed, period = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    with lab.connect(port, speed=speed, clock_check=0, timeout=0.5, retries=5) as board:
        print("lease", board.lease_for(period), flush=True)
        lab.run_controller(board, ctl.fopi(-40.0, -4.0, 0.9), setpoint=[(0.0, 30.0)],
                           duration=3600.0, period=period, baseline=1.0, out=out,
                           progress=lambda k, n: print("tick", k, flush=True))
""")


def test_a_killed_host_leaves_the_outputs_off_within_its_lease_and_a_readable_record(tmp_path):
    speed, kill_after = 5.0, 130
    emu = EmulatorProcess(speed=speed, seed=14)
    try:
        host = subprocess.Popen([sys.executable, "-c", HOST, emu.path, str(tmp_path), str(speed),
                                 str(PERIOD)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                text=True)
        try:
            lease_ms = int(host.stdout.readline().split()[1])
            deadline = time.monotonic() + 60.0
            ticks = 0
            while ticks < kill_after and time.monotonic() < deadline:
                line = host.stdout.readline()
                assert line, host.stderr.read()
                ticks = int(line.split()[1])
            assert ticks == kill_after
            os.kill(host.pid, signal.SIGKILL)
            assert host.wait(10.0) == -signal.SIGKILL
        finally:
            if host.poll() is None:
                host.kill()
                host.wait(10.0)
            host.stdout.close()
            host.stderr.close()
        with lab.connect(emu.path, speed=speed, clock_check=0, **LINK) as board:
            first = _state(board)
            watch = [first]
            while watch[-1][0] < first[0] + 2 * lease_ms / 1000.0:
                time.sleep(0.01)
                watch.append(_state(board))
    finally:
        emu.stop()
    # the host's last command came before `first`: its lease ended by first + lease at the latest
    t_end = first[0] + lease_ms / 1000.0 + 0.05
    after = [w for w in watch if w[0] > t_end]
    assert after
    for t, applied, armed, expired, bits in after:
        assert applied == (0, 0) and expired and armed and bits == 0
    # the record: readable, every row a tick of the run in order, all rows but the last batch
    (path,) = tmp_path.glob("*.csv")
    _, cols = lab.load_run(path)
    n = cols["counter"].size
    batch = inspect.signature(Historian).parameters["batch"].default
    assert kill_after - batch < n <= kill_after + 2
    assert np.all(np.diff(cols["counter"]) > 0)
    gaps = np.diff(cols["device_time_ms"]) / 1000.0
    assert np.median(gaps) == pytest.approx(PERIOD, abs=0.02)
    # the host was driving the Peltier when it died
    assert cols["applied1"][-1] < 0 and cols["armed"][-1] == 1


def test_a_record_cut_in_the_middle_of_a_row_reads_up_to_the_last_whole_row(tmp_path):
    with _board(15) as board:
        with Historian(tmp_path, "cut", batch=1) as h:
            for _ in range(5):
                h.record(board.sample())
    text = h.path.read_text()
    cut = text[: text.rindex("\n", 0, len(text) - 1) + 9]  # eight characters of the last row
    h.path.write_text(cut)
    _, cols = lab.load_run(h.path)
    assert cols["counter"].size == 4


# --- (d) an MPC that misses its deadline ---------------------------------------------------------

def _integer_mpc(**options):
    """An integer-order MPC of the heating elements (eq. 5.14 with alpha = 1), at PERIOD."""
    rows = [[Fotf([K], [0.0], [T, 1.0], [1.0, 0.0]) for K, T in row]
            for row in (((-0.158, 15.7), (-0.035, 15.9)), ((-0.035, 15.9), (-0.158, 15.7)))]
    model = ctl.mpc_model(tf_matrix(rows), PERIOD, method="integer")
    return ctl.Mpc(model, 30, 10, wy=1.0, wdu=1e-3, u_min=-255, u_max=255, **options)


class SlowMpc:
    """An MPC whose solve takes ``seconds`` more device time at step ``at`` (the host waits,
    polling the device); keeps the moves it returned."""

    def __init__(self, mpc, board, at=0, seconds=0.0):
        self.mpc, self.board, self.at, self.seconds = mpc, board, at, seconds
        self.calls, self.watch, self.moves = 0, [], []

    def reset(self):
        self.calls = 0
        self.mpc.reset()

    @property
    def status(self):
        return self.mpc.status

    def step(self, y, r):
        self.calls += 1
        if self.calls == self.at:
            self.watch = _watch_lease(self.board, self.seconds)
        u = self.mpc.step(y, r)
        self.moves.append(np.array(u, dtype=float))
        return u


def test_an_mpc_over_its_time_budget_applies_a_bounded_move_and_the_run_goes_on():
    with _board(16) as board:
        ctrl = SlowMpc(_integer_mpc(time_budget=1e-9, solver="nlopt"), board)
        platform = BoardPlatform(board, period=PERIOD)
        run = run_study_loop(platform, ctrl, "budget", duration=10.0, baseline=2.0,
                             period=PERIOD)
        _assert_safe(board)
    assert run.success, run.message
    # the references (26, 29 degC from 22) saturate the inputs: the solver runs, and stops
    assert run.status_counts.get("time_budget", 0) > 0
    moves = np.array(ctrl.moves)
    assert moves.shape == (int(round(10.0 / PERIOD)), 2)
    assert np.all(np.isfinite(moves)) and np.all(np.abs(moves) <= 255.0 + 1e-9)
    assert platform.loop.stats().missed == 0


def test_an_mpc_slower_than_the_lease_leaves_the_outputs_off_meanwhile():
    n0, at, slow = int(round(2.0 / PERIOD)), 40, 2.0
    with _board(17) as board:
        lease_s = board.lease_for(PERIOD) / 1000.0
        ctrl = SlowMpc(_integer_mpc(), board, at, slow)
        platform = BoardPlatform(board, period=PERIOD)
        run = run_study_loop(platform, ctrl, "slow", duration=20.0, baseline=2.0, period=PERIOD)
        _assert_safe(board)
    assert run.success, run.message
    driven = tuple(int(a) for a in run.inputs[n0 + at - 1])
    assert min(driven) < 0
    _check_expiry(ctrl.watch, lease_s, driven)
    assert platform.loop.stats().missed == pytest.approx(slow / PERIOD, abs=1)


# --- (e), (f) interlocks during a closed-loop run -------------------------------------------------

def test_a_sensor_stuck_mid_run_trips_the_interlock_and_ends_the_run(tmp_path):
    # device time runs from 0 at connect: 2 s baseline, control from 2 s; the sensor freezes at
    # 20 s; the set point stays at rest until 25 s of control (27 s device), then +3 degC: the
    # block's output steps by more than 100 counts and the frozen reading does not follow
    freeze, t_step = 20.0, 25.0
    with _board(18, stuck_sensor=0, stuck_at_s=freeze) as board:
        run = lab.run_controller(board, PI, setpoint=[(t_step, AMBIENT + 3.0)], duration=60.0,
                                 period=PERIOD, baseline=2.0, out=tmp_path)
        t, applied, armed, _, bits = _state(board)
        faults = board.faults()
    assert not run.success
    assert isinstance(run.error, lab.PeltierFaultError) and run.error.fault_bits & SENSOR_STUCK
    assert "sensor_stuck" in run.message
    assert applied == (0, 0) and not armed and bits & SENSOR_STUCK
    (f,) = [x for x in faults if x["fault_bits"] & SENSOR_STUCK]
    t_fault = f["device_time_ms"] / 1000.0
    # the step came at 27 s device; judged at the end of its 5 s window
    assert 2.0 + t_step + STUCK_WINDOW_S - PERIOD <= t_fault <= 2.0 + t_step + STUCK_WINDOW_S + 2 * PERIOD
    assert abs(run.control[run.time >= t_step][0]) >= STUCK_STEP
    _, cols = _rows_match_run(run.path, run)
    # the frozen reading is the same in every row from the freeze on
    frozen = cols["object0_c"][cols["device_time_ms"] >= 1000 * (freeze + PERIOD)]
    assert frozen.size > 10 and np.all(frozen == frozen[0])
    assert cols["device_time_ms"][-1] / 1000.0 <= t_fault + PERIOD


def test_an_over_temperature_mid_run_trips_the_interlock_in_the_study_loop(tmp_path):
    at = 15.0
    with _board(19, over_temperature_at_s=at) as board:
        with Historian(tmp_path, "hot") as h:
            platform = BoardPlatform(board, period=PERIOD, historian=h)
            run = run_study_loop(platform, FailingMimo(10**6), "heating", duration=60.0,
                                 baseline=2.0, period=PERIOD)
        t, applied, armed, _, bits = _state(board)
        faults = board.faults()
        samples = platform.samples
    assert not run.success and isinstance(run.error, lab.PeltierFaultError)
    assert run.error.fault_bits & OVER_TEMPERATURE and "over_temperature" in run.message
    assert applied == (0, 0) and not armed and bits & OVER_TEMPERATURE
    (f,) = [x for x in faults if x["fault_bits"] & OVER_TEMPERATURE]
    assert at <= f["device_time_ms"] / 1000.0 <= at + 0.05 and f["sensor"] == 0
    assert f["value_c"] > 70.0
    # driven at -120 until the trip; every sample so far on disk
    assert tuple(samples[-1].applied) in ((-120, -120), (0, 0))
    assert int(samples[-1].device_time_ms) / 1000.0 <= at + PERIOD
    _, cols = lab.load_run(h.path)
    assert np.array_equal(cols["counter"], [int(s.counter) for s in samples])
