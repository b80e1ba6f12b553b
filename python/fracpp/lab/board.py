"""Connect to the Peltier board or its emulator; a safe context manager; channel adapters.

>>> import fracpp.lab
>>> with fracpp.lab.connect("emulator", speed=20) as board:      # or connect() for the board
...     board.arm()
...     s = board.set_and_read(60, 0)
...     ch = board.channel(input=0, output=0, period=0.5)        # identification source
...     y = ch.step(60.0)
"""
from __future__ import annotations

import glob
import math
import os
import select
import subprocess
import sys
import time
import weakref

import numpy as np

from . import _peltier
from .historian import Historian
from .loop import RealTimeLoop

__all__ = ["connect", "find_ports", "Board", "Channel", "NoPortError", "ClockRateWarning",
           "check_clock", "SUPPORTED_FIRMWARE_MAJOR", "HOST_MARGIN_S"]

SUPPORTED_FIRMWARE_MAJOR = 1
PORT_ENV = "FRACPP_PORT"
#: Wall seconds of host lateness (an fsync, the scheduler on a loaded machine, a garbage
#: collection) that a lease covers beyond its three periods (:meth:`Board.lease_for`).
HOST_MARGIN_S = 0.1


class NoPortError(_peltier.PeltierError):
    """No serial port was given and none was found."""


class ClockRateWarning(UserWarning):
    """The device clock does not run at the ``speed`` the host was given (an emulator started
    with another ``--speed``): every period and timeout of the host would be off by the ratio."""


def check_clock(board, seconds=0.05, rtol=0.5):
    """Measure the device clock against the host's over ``seconds`` of host time.

    Returns the measured rate (device seconds per host second; NaN when the device restarted in
    between) and warns with :class:`ClockRateWarning`, naming both rates, when it is more than
    ``1 + rtol`` times ``board.speed`` or less than ``1 / (1 + rtol)`` of it.
    """
    # each reply's device time is taken between the host's send and receive: the midpoint
    a0 = board.clock()
    s0 = board.sample()
    w0 = 0.5 * (a0 + board.clock())
    board.sleep(seconds)
    a1 = board.clock()
    s1 = board.sample()
    w1 = 0.5 * (a1 + board.clock())
    d_dev = (int(s1.device_time_ms) - int(s0.device_time_ms)) / 1000.0
    if not (w1 > w0 and d_dev > 0):
        return math.nan
    rate = d_dev / (w1 - w0)
    ratio = rate / board.speed
    if max(ratio, 1.0 / ratio) > 1.0 + rtol:
        import warnings

        warnings.warn(f"the device clock runs {rate:.3g} times the wall clock (measured over "
                      f"{seconds:g} s), but the host was given speed={board.speed:g}: pass the "
                      "--speed of the emulator behind the port, else every period and timeout "
                      f"is off by about {rate / board.speed:.2g}x", ClockRateWarning, stacklevel=3)
    return rate


def find_ports():
    """Candidate serial ports of a board, best first.

    Arduino entries of ``/dev/serial/by-id`` first (stable names), then ``/dev/ttyACM*`` (the
    Uno's USB CDC) and ``/dev/ttyUSB*`` (USB-serial adapters). Duplicates (a by-id link and its
    target) are listed once.
    """
    out, seen = [], set()
    for pattern in ("/dev/serial/by-id/*Arduino*", "/dev/ttyACM*", "/dev/ttyUSB*"):
        for p in sorted(glob.glob(pattern)):
            real = os.path.realpath(p)
            if real not in seen:
                seen.add(real)
                out.append(p)
    return out


def _wait_line(stream, timeout):
    """One line from a subprocess pipe within ``timeout`` s (None on timeout or EOF)."""
    deadline = time.monotonic() + timeout
    buf = b""
    fd = stream.fileno()
    while time.monotonic() < deadline:
        r, _, _ = select.select([fd], [], [], max(0.0, deadline - time.monotonic()))
        if not r:
            break
        chunk = os.read(fd, 1)
        if not chunk:
            return None
        buf += chunk
        if chunk == b"\n":
            return buf.decode("utf-8", "replace").strip()
    return None


class EmulatorProcess:
    """``fracpp-peltier-emu`` as a subprocess (``python -m fracpp.lab.emulator``).

    Started with its stdin on a pipe: the emulator ends on stdin EOF, so it never outlives this
    process even when it is killed.
    """

    def __init__(self, speed=1.0, seed=0, noise=True, faults=None, start_timeout=30.0):
        cmd = [sys.executable, "-m", "fracpp.lab.emulator", "--speed", repr(float(speed)),
               "--seed", str(int(seed))]
        if not noise:
            cmd.append("--no-noise")
        for key, value in (faults or {}).items():
            cmd += ["--fault", f"{key}={value}"]
        self.command = cmd
        self.speed = float(speed)
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE)
        line = _wait_line(self.proc.stdout, start_timeout)
        if line is None or not line.startswith("PTY "):
            err = self._stop_and_stderr()
            raise _peltier.PeltierError(
                f"the emulator did not announce its pty within {start_timeout:g} s "
                f"(first line {line!r}; stderr: {err.strip()[-500:]!r}); command: {' '.join(cmd)}")
        self.path = line[4:].strip()
        self._finalizer = weakref.finalize(self, EmulatorProcess._terminate, self.proc)

    @staticmethod
    def _terminate(proc, timeout=5.0):
        if proc.poll() is not None:
            return proc.returncode
        try:
            proc.stdin.close()
        except OSError:
            pass
        proc.terminate()
        try:
            proc.wait(timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout)
        for s in (proc.stdout, proc.stderr):
            try:
                s.close()
            except OSError:
                pass
        return proc.returncode

    def _stop_and_stderr(self):
        self._terminate(self.proc, timeout=2.0) if self.proc.poll() is None else None
        try:
            return self.proc.stderr.read().decode("utf-8", "replace")
        except (OSError, ValueError):
            return ""

    @property
    def running(self):
        return self.proc.poll() is None

    def stop(self):
        """Terminate the emulator (SIGTERM, then SIGKILL after 5 s); returns its exit code."""
        self._finalizer.detach()
        return self._terminate(self.proc)


class InProcessEmulator:
    """``PeltierEmulator`` in this process (a C++ thread): gives access to ``true_model()``.

    With ``lockstep`` the device clock stands still until the host sleeps: :meth:`clock` and
    :meth:`sleep` replace the wall clock of the :class:`Board` (``sleep(s)`` runs ``s * speed``
    device seconds), so that a run is deterministic for a seed whatever the host's load.
    """

    def __init__(self, speed=1.0, seed=0, noise=True, faults=None, ambient_c=22.0,
                 lockstep=False):
        self.speed = float(speed)
        self.lockstep = bool(lockstep)
        self.emulator = _peltier.PeltierEmulator(speed=self.speed, seed=int(seed),
                                                 ambient_c=float(ambient_c), noise=bool(noise),
                                                 faults=dict(faults) if faults else None,
                                                 lockstep=self.lockstep)
        self.path = self.emulator.start()
        self.command = (f"PeltierEmulator(speed={self.speed:g}, seed={int(seed)}, "
                        f"noise={bool(noise)}, faults={faults or {}}"
                        f"{', lockstep' if self.lockstep else ''}) in process")

    def clock(self):
        """Lockstep: the device time in wall-equivalent seconds (device s / speed)."""
        return self.emulator.virtual_time / self.speed

    def sleep(self, seconds):
        """Lockstep: run ``seconds * speed`` of device time."""
        if seconds > 0:
            self.emulator.advance(seconds * self.speed)

    @property
    def running(self):
        return bool(self.emulator.running)

    def true_model(self):
        return self.emulator.true_model()

    def stop(self):
        self.emulator.stop()
        return 0


#: Keywords of :func:`connect` for the emulator: every one, and those of the in-process one only.
EMULATOR_OPTIONS = ("seed", "noise", "faults", "ambient_c", "lockstep")
IN_PROCESS_OPTIONS = ("ambient_c", "lockstep")


def _check_emulator_options(options, port, in_process):
    """Unknown keywords name themselves and the accepted ones (they used to reach an internal
    class as its TypeError)."""
    unknown = sorted(set(options) - set(EMULATOR_OPTIONS))
    if unknown:
        raise TypeError(
            f"connect() got unknown keyword argument{'s' if len(unknown) > 1 else ''} "
            f"{', '.join(repr(k) for k in unknown)}; it accepts port, speed, baud, timeout, "
            f"retries, boot_wait, in_process, clock_check and, for port='emulator', "
            f"{', '.join(EMULATOR_OPTIONS)} ({' and '.join(IN_PROCESS_OPTIONS)} with in_process=True)")
    if port == "emulator" and not in_process and "ambient_c" in options:
        raise ValueError("emulator option 'ambient_c' needs in_process=True")


def connect(port=None, speed=1.0, baud=250000, timeout=0.05, retries=3, boot_wait=None,
            in_process=False, clock_check=0.05, **emulator_options):
    """Open the board (or start the emulator), handshake, and return a :class:`Board`.

    Parameters
    ----------
    port : None, str or "emulator"
        None: ``$FRACPP_PORT`` if set, else the first of :func:`find_ports`. A device path: that
        port. ``"emulator"``: start ``fracpp-peltier-emu`` on a pseudo-terminal and connect to it.
    speed : float
        Device-to-wall time factor. For ``"emulator"`` it is passed on (its clock runs
        ``speed`` times faster); for a port it must be the factor of the device behind it (1 for
        a board, the ``--speed`` of an emulator started separately).
    baud, timeout, retries : serial settings of :class:`PeltierClient` (timeout per attempt, s).
    boot_wait : float, optional
        Longest wait, in seconds, for the first HELLO answer after opening (the handshake returns
        as soon as it comes; the Uno resets on open and runs its bootloader first); default 2.5
        for a board, 5 for the emulator (it does not reset, but a loaded host may be slow to
        schedule it).
    in_process : bool
        Emulator only: run ``PeltierEmulator`` in a thread of this process instead of the
        ``fracpp-peltier-emu`` subprocess (then ``board.true_model()`` is available).
    clock_check : float
        For a port (not an emulator started here): host seconds over which the device clock is
        compared with ``speed`` at connect (:func:`check_clock`; a :class:`ClockRateWarning`
        names both rates when they differ by more than a factor 1.5, as an emulator started
        with another ``--speed`` does). Short, so that a fresh device's clock is barely used;
        0 skips the check.
    **emulator_options
        ``seed``, ``noise``, ``faults`` (dict of fault-injection settings; ``ambient_c`` and
        ``lockstep`` in process) for the emulator. ``lockstep=True``: the device clock advances
        only while the host waits (see :class:`InProcessEmulator`); runs are then reproducible
        for a seed, and as fast as the host can go.

    Returns
    -------
    Board
        Use it as a context manager: outputs are zeroed and the board disarmed on exit,
        exceptions and Ctrl-C, and an emulator started here is terminated.

    Raises
    ------
    TypeError
        An unknown keyword (the message lists the accepted ones).
    ValueError
        Bad arguments. :class:`NoPortError` when no port is found.
        ``PeltierVersionError`` when the firmware/protocol is not supported.
    """
    speed = float(speed)
    if not (math.isfinite(speed) and speed > 0):
        raise ValueError(f"speed must be a finite factor > 0, got {speed}")
    _check_emulator_options(emulator_options, port, in_process)
    emu = None
    lockstep = bool(emulator_options.pop("lockstep", False))
    if lockstep and not (port == "emulator" and in_process):
        raise ValueError("lockstep needs port='emulator' and in_process=True")
    if port == "emulator":
        if in_process:
            emu = InProcessEmulator(speed=speed, lockstep=lockstep, **emulator_options)
        else:
            emu = EmulatorProcess(speed=speed, **emulator_options)
        path = emu.path
        wait = 5.0 if boot_wait is None else boot_wait
    else:
        if emulator_options:
            raise ValueError(f"emulator options {sorted(emulator_options)} need port='emulator'")
        path = port or os.environ.get(PORT_ENV)
        if not path:
            ports = find_ports()
            if not ports:
                raise NoPortError("no serial port found (looked for /dev/serial/by-id/*Arduino*, "
                                  f"/dev/ttyACM*, /dev/ttyUSB*); pass port=, set ${PORT_ENV}, or "
                                  "use port='emulator'")
            path = ports[0]
        wait = 2.5 if boot_wait is None else boot_wait
    try:
        client = _peltier.PeltierClient(path, baud=baud, timeout=timeout, retries=retries,
                                        boot_wait=wait)
    except BaseException:
        if emu is not None:
            emu.stop()
        raise
    try:
        if lockstep:
            # the device clock stands still while the host is late: no margin to cover
            return Board(client, speed=speed, emulator=emu, clock=emu.clock, sleep=emu.sleep,
                         host_margin=0.0)
        board = Board(client, speed=speed, emulator=emu)
        clock_check = float(clock_check)
        if not (math.isfinite(clock_check) and clock_check >= 0):
            raise ValueError(f"clock_check must be >= 0 (s), got {clock_check}")
        if emu is None and clock_check > 0:
            check_clock(board, clock_check)
        return board
    except BaseException:
        client.close()
        if emu is not None:
            emu.stop()
        raise


def _safe_shutdown(client, lease_ms):
    """Zero the outputs and disarm; every step tried even if an earlier one fails."""
    problems = []
    for what, call in (("zero outputs", lambda: client.set_out(0, 0, lease_ms)),
                       ("disarm", client.disarm)):
        try:
            call()
        except Exception as e:  # noqa: BLE001 - best effort on the way out, reported
            problems.append(f"{what}: {type(e).__name__}: {e}")
    return problems


class Board:
    """A connected Peltier board (or emulator): commands, timing, recording, channels.

    Parameters
    ----------
    client : PeltierClient (or an object with its methods)
    speed : float
        Device-to-wall time factor (1 for a board).
    emulator : EmulatorProcess, optional
        Terminated by :meth:`close`.
    clock, sleep : callables
        ``time.monotonic`` and ``time.sleep`` (injectable for tests with a virtual clock).
    host_margin : float
        Wall seconds of host lateness every lease covers (:meth:`lease_for`; default
        :data:`HOST_MARGIN_S`, 0 in lockstep, where the device clock waits for the host).

    Attributes
    ----------
    info : dict
        The HELLO reply (firmware, board_id, sensor_address, config, reset_cause, ...).
    shutdown_problems : list of str
        What failed while zeroing/disarming at close (normally empty).
    """

    def __init__(self, client, speed=1.0, emulator=None, clock=time.monotonic, sleep=time.sleep,
                 host_margin=HOST_MARGIN_S):
        self.client = client
        self.clock = clock
        self.sleep = sleep
        self.speed = float(speed)
        host_margin = float(host_margin)
        if not (math.isfinite(host_margin) and host_margin >= 0):
            raise ValueError(f"host_margin must be >= 0 (wall s), got {host_margin}")
        self.host_margin = host_margin
        self.emulator = emulator
        self.closed = False
        self.shutdown_problems = []
        self.info = dict(client.hello())
        fw = str(self.info.get("firmware", ""))
        try:
            major = int(fw.split(".")[0])
        except ValueError:
            major = None
        if major != SUPPORTED_FIRMWARE_MAJOR:
            raise _peltier.PeltierVersionError(
                f"firmware {fw!r} is not supported (this fracpp speaks firmware "
                f"{SUPPORTED_FIRMWARE_MAJOR}.x); update the sketch under firmware/")
        cfg = dict(self.info.get("config", {}))
        self.lease_min_ms = int(cfg.get("lease_min_ms", 50))
        self.lease_max_ms = int(cfg.get("lease_max_ms", 10000))
        self.output_limit = int(cfg.get("output_limit", 255))
        self._finalizer = weakref.finalize(self, _safe_shutdown, client, self.lease_min_ms)

    # --- commands -------------------------------------------------------------------------
    @property
    def port(self):
        return getattr(self.client, "port", None)

    def lease_for(self, period):
        """A lease covering ``period`` device seconds three times over and :attr:`host_margin`
        wall seconds of host lateness, within the device bounds.

        Against a board (``speed`` 1) three periods decide for any period above 34 ms. Against
        an emulator ``speed`` times faster, three periods are ``3 period / speed`` wall seconds
        (15 ms for 0.5 s at x100), less than an fsync or a scheduling delay on a loaded host
        takes: every such hiccup let the lease lapse and cut the outputs for a moment, and an
        identification step lost part of its input (a 3 s stall every 25 s, a p90 fsync at
        x100, gave K 6 % low). The margin keeps the lease above such hiccups; a host that dies
        still stops the Peltiers within the lease.
        """
        ms = int(math.ceil(1000.0 * max(3.0 * float(period), self.host_margin * self.speed)))
        return int(min(max(ms, self.lease_min_ms), self.lease_max_ms))

    def _u(self, u1, u2):
        lim = self.output_limit
        vals = []
        for name, u in (("u1", u1), ("u2", u2)):
            u = float(u)
            if not math.isfinite(u):
                raise ValueError(f"{name} must be finite, got {u}")
            vals.append(int(max(-lim, min(lim, round(u)))))
        return vals

    def arm(self):
        self.client.arm()

    def disarm(self):
        self.client.disarm()

    def clear_fault(self):
        self.client.clear_fault()

    def set_out(self, u1, u2, lease_ms=None):
        """Set both outputs (PWM counts, rounded and clipped to the output limit) with a lease."""
        a, b = self._u(u1, u2)
        self.client.set_out(a, b, int(lease_ms or self.lease_for(0.5)))

    def set_and_read(self, u1, u2, lease_ms=None):
        a, b = self._u(u1, u2)
        return self.client.set_and_read(a, b, int(lease_ms or self.lease_for(0.5)))

    def sample(self):
        return self.client.sample()

    def set_config(self, **kwargs):
        applied = dict(self.client.set_config(**kwargs))
        self.info["config"] = applied
        self.lease_min_ms = int(applied.get("lease_min_ms", self.lease_min_ms))
        self.lease_max_ms = int(applied.get("lease_max_ms", self.lease_max_ms))
        self.output_limit = int(applied.get("output_limit", self.output_limit))
        return applied

    def stats(self):
        return dict(self.client.stats())

    def true_model(self):
        """The in-process emulator's ``true_model()`` (None for a board or a subprocess)."""
        tm = getattr(self.emulator, "true_model", None)
        return None if tm is None else tm()

    def faults(self):
        return list(self.client.faults())

    def diagnostics(self):
        """The device's decode-error counters, repeats, receive overruns and safety envelope
        (``PeltierDiagnostics``; docs/protocol.md, DIAGNOSTICS)."""
        return self.client.diagnostics()

    # --- timing and recording -------------------------------------------------------------
    def wait(self, seconds):
        """Sleep ``seconds`` of device time (``seconds / speed`` wall seconds)."""
        if seconds > 0:
            self.sleep(seconds / self.speed)

    def loop(self, period, overrun="skip", ticks=None):
        """A :class:`RealTimeLoop` at ``period`` device seconds on this board's time factor."""
        return RealTimeLoop(period, speed=self.speed, overrun=overrun, ticks=ticks,
                            clock=self.clock, sleep=self.sleep)

    def metadata(self, **experiment):
        """Metadata for a record: firmware, board, configuration, link, experiment parameters."""
        info = self.info
        return {"firmware": info.get("firmware"), "protocol_version": info.get("protocol_version"),
                "board_id": info.get("board_id"), "sensor_address": info.get("sensor_address"),
                "config": info.get("config"), "reset_cause": info.get("reset_cause"),
                "port": self.port, "speed": self.speed,
                "emulator": None if self.emulator is None else self._emulator_text(),
                "experiment": experiment}

    def _emulator_text(self):
        cmd = self.emulator.command
        return cmd if isinstance(cmd, str) else " ".join(cmd)

    def historian(self, folder, name, **experiment):
        """A :class:`Historian` under ``folder`` whose header carries :meth:`metadata`."""
        return Historian(folder, name=name, metadata=self.metadata(**experiment))

    def channel(self, input=0, output=0, hold=0.0, period=0.5, lease_ms=None, historian=None):
        """An identification source on one input/output pair (see :class:`Channel`)."""
        return Channel(self, input=input, output=output, hold=hold, period=period,
                       lease_ms=lease_ms, historian=historian)

    # --- shutdown -------------------------------------------------------------------------
    def safe(self):
        """Zero the outputs and disarm now (the board stays connected). Returns problems."""
        return _safe_shutdown(self.client, self.lease_min_ms)

    def close(self):
        """Zero outputs, disarm, close the port, stop an emulator started by :func:`connect`."""
        if self.closed:
            return
        self.closed = True
        self._finalizer.detach()
        self.shutdown_problems = _safe_shutdown(self.client, self.lease_min_ms)
        try:
            self.client.close()
        finally:
            if self.emulator is not None:
                self.emulator.stop()

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        # KeyboardInterrupt is a BaseException and arrives here like any other: outputs are
        # zeroed and the board disarmed before it propagates.
        self.close()
        return False

    def __repr__(self):
        return (f"Board(port={self.port!r}, firmware={self.info.get('firmware')!r}, "
                f"board_id={self.info.get('board_id')!r}, speed={self.speed:g})")


class Channel:
    """One input/output pair of the board as an identification source.

    ``step(u)`` sets input ``input`` to ``u`` (PWM counts; the other input held at ``hold``) with
    a lease, waits one period of device time and returns the object temperature of sensor
    ``output`` (degC) at its end: the sample-source contract of
    :func:`fracpp.identify.relay_experiment`, whose analysis runs on ``time``.

    Attributes
    ----------
    dt : float
        Sample period in device seconds.
    time : float
        Device seconds of the last sample since the first one (the device's clock: true even
        when the host was late).
    overruns : int
        Samples that came more than a quarter period (device clock) off one period after the
        previous one: the host missed or was late for that period (or the device restarted).
    samples : list
        Every sample taken (also recorded to ``historian`` if given).
    """

    def __init__(self, board, input=0, output=0, hold=0.0, period=0.5, lease_ms=None,
                 historian=None):
        if input not in (0, 1):
            raise ValueError(f"input must be 0 or 1 (u1, u2), got {input!r}")
        if output not in (0, 1, 2, 3):
            raise ValueError(f"output must be a sensor index 0..3, got {output!r}")
        period = float(period)
        if not (math.isfinite(period) and period > 0):
            raise ValueError(f"period must be > 0 (s), got {period}")
        h = np.broadcast_to(np.asarray(hold, dtype=float), (2,)).copy()
        self.board = board
        self.input = int(input)
        self.output = int(output)
        self.hold = h
        self.dt = period
        self.lease_ms = int(lease_ms or board.lease_for(period))
        self.historian = historian
        self.time = 0.0
        self.overruns = 0
        self.samples = []
        self.inputs = []
        self._next = self._last = None
        self._t0_ms = None

    def _u(self, u):
        us = self.hold.copy()
        us[self.input] = float(u)
        return us

    def start(self, u=None):
        """Apply ``u`` (default: the held value) and take the first sample now; returns y."""
        us = self._u(self.hold[self.input] if u is None else u)
        s = self.board.set_and_read(us[0], us[1], self.lease_ms)
        self._record(s, us)
        self._last = self.board.clock()
        self._next = self._last + self.dt / self.board.speed
        return float(np.asarray(s.object_c)[self.output])

    def _record(self, s, us):
        if self._t0_ms is None:
            self._t0_ms = int(s.device_time_ms)
        elif abs((int(s.device_time_ms) - int(self.samples[-1].device_time_ms)) / 1000.0
                 - self.dt) > 0.25 * self.dt:
            self.overruns += 1
        self.time = (int(s.device_time_ms) - self._t0_ms) / 1000.0
        self.samples.append(s)
        self.inputs.append(us)
        if self.historian is not None:
            self.historian.record(s, u_cmd=self.board._u(*us),
                                  tag=f"u{self.input + 1}->y{self.output}")

    def step(self, u):
        """Apply ``u`` for one period and return the output (degC) at its end."""
        us = self._u(u)
        Tw = self.dt / self.board.speed
        clock = self.board.clock
        if self._next is None:
            self._last = clock()
            self._next = self._last + Tw
        self.board.set_out(us[0], us[1], self.lease_ms)
        if self._next - self._last < 0.5 * Tw:
            # the last sample came more than half a period late: a new grid one period after it
            # (keeping the old one would end this period a moment after the late sample)
            self._next = self._last + Tw
        now = clock()
        if now < self._next:
            self.board.sleep(self._next - now)
        s = self.board.sample()
        self._last = clock()
        self._next += Tw
        self._record(s, us)
        return float(np.asarray(s.object_c)[self.output])

    def data(self):
        """``(time s, inputs (N, 2), objects (N, 4) degC)`` of the samples taken."""
        if not self.samples:
            return np.zeros(0), np.zeros((0, 2)), np.zeros((0, 4))
        t0 = self._t0_ms
        t = np.array([(int(s.device_time_ms) - t0) / 1000.0 for s in self.samples])
        return t, np.asarray(self.inputs, dtype=float), np.array([np.asarray(s.object_c, dtype=float)
                                                                   for s in self.samples])
