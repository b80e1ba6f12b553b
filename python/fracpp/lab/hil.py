"""``fracpp-peltier-hil``: the board's real firmware in the loop.

The ELF that ``scripts/build-firmware.sh`` builds (``build/firmware/peltier.elf``) runs on
simavr's ATmega328P at 16 MHz; a harness (``cpp/tools/peltier_hil``, installed next to this
package as ``fracpp/bin/fracpp-peltier-hil``) plays the board's electronics: UART0 on a
pseudo-terminal at 250000 baud in simulated time (``PTY <path>`` on stdout, like
``fracpp-peltier-emu``), four MLX90614 on the TWI bus with injectable faults, the PWM outputs and
direction pins fed to the emulator's plant (eqs. 5.13/5.14), a reset button and a main-loop hang.

Example::

    $ make firmware
    $ fracpp-peltier-hil --no-noise            # real time; --speed 0: as fast as possible
    PTY /dev/pts/5
    $ fracpp lab step --port /dev/pts/5        # in another shell

The firmware is ``--elf PATH``, else ``$FRACPP_FIRMWARE_ELF``, else
``build/firmware/peltier.elf`` under the current directory.
"""
from __future__ import annotations

import math
import os
import select
import subprocess
import sys
import tempfile
import time
import weakref

from . import _peltier

__all__ = ["main", "binary", "firmware_elf", "HilProcess", "HilError"]

BINARY_ENV = "FRACPP_PELTIER_HIL"
ELF_ENV = "FRACPP_FIRMWARE_ELF"


class HilError(_peltier.PeltierError):
    """The harness could not be found or started, or its control channel failed."""


def binary():
    """Path of the harness executable: ``$FRACPP_PELTIER_HIL``, else the one installed with
    the package (``fracpp/bin/fracpp-peltier-hil``). Raises :class:`HilError` when absent
    (the package was built without simavr's ``libsimavr-dev``)."""
    env = os.environ.get(BINARY_ENV)
    path = env or os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "bin",
                               "fracpp-peltier-hil")
    if not os.access(path, os.X_OK):
        raise HilError(f"no fracpp-peltier-hil at {path}: build fracpp with simavr installed "
                       "(scripts/install-system-deps.sh installs libsimavr-dev), or set "
                       f"{BINARY_ENV}")
    return path


def firmware_elf(path=None):
    """The firmware ELF: ``path``, else ``$FRACPP_FIRMWARE_ELF``, else
    ``build/firmware/peltier.elf`` under the current directory. Raises :class:`HilError` when
    the file does not exist (``make firmware`` builds it)."""
    elf = path or os.environ.get(ELF_ENV) or os.path.join(os.getcwd(), "build", "firmware", "peltier.elf")
    if not os.path.isfile(elf):
        raise HilError(f"no firmware ELF at {elf}: run `make firmware` (scripts/build-firmware.sh) "
                       f"or pass --elf / set {ELF_ENV}")
    return os.path.abspath(elf)


def _read_line(stream, timeout):
    """One line of a subprocess pipe within ``timeout`` s, or None (timeout or end of file)."""
    fd = stream.fileno()
    buf = b""
    deadline = time.monotonic() + timeout
    while True:
        left = deadline - time.monotonic()
        if left <= 0 or not select.select([fd], [], [], left)[0]:
            return None
        chunk = os.read(fd, 1)
        if not chunk:
            return None
        if chunk == b"\n":
            return buf.decode("utf-8", "replace")
        buf += chunk


class HilProcess:
    """``fracpp-peltier-hil`` as a subprocess, with its control channel.

    Parameters
    ----------
    elf : str, optional
        Firmware ELF (see :func:`firmware_elf`).
    speed : float
        Simulated time / wall time (0: as fast as possible); ignored with ``lockstep``.
    lockstep : bool
        Simulated time advances only in :meth:`sleep` (and while bytes are on the line): give
        :meth:`clock` and :meth:`sleep` to a :class:`~fracpp.lab.Board`.
    noise : bool
        Sensor noise and random read errors.
    seed : int
        Seed of the noise.
    faults : sequence of str
        Faults from the start (``"bad_pec:1"``, ``"nack:0"``, ``"error_flag:2"``, ``"bus_low"``).
    timing : bool
        Measure the firmware's timing in cycles (:meth:`timing`).

    Examples
    --------
    >>> with HilProcess(lockstep=True, noise=False) as hil:        # doctest: +SKIP
    ...     board = fracpp.lab.connect(hil.path, clock_check=0)
    ...     board.clock, board.sleep = hil.clock, hil.sleep
    """

    def __init__(self, elf=None, speed=1.0, lockstep=False, noise=True, seed=0, faults=(),
                 timing=False, ambient_c=22.0, start_timeout=60.0):
        speed = float(speed)
        if not (math.isfinite(speed) and 0.0 <= speed <= 1000.0):
            raise ValueError(f"speed must be in [0, 1000] (0: as fast as possible), got {speed}")
        cmd = [binary(), "--elf", firmware_elf(elf), "--speed", repr(speed), "--seed", str(int(seed)),
               "--ambient", repr(float(ambient_c))]
        if lockstep:
            cmd.append("--lockstep")
        if not noise:
            cmd.append("--no-noise")
        if timing:
            cmd.append("--timing")
        for f in faults:
            cmd += ["--fault", str(f)]
        self.command = cmd
        self.lockstep = bool(lockstep)
        self.speed = 1.0 if lockstep or speed == 0.0 else speed
        self._carry_ms = 0.0
        # stderr to a file: a pipe nobody reads during a long run could fill and block it
        self._stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=self._stderr)
        self._finalizer = weakref.finalize(self, HilProcess._terminate, self.proc)
        line = _read_line(self.proc.stdout, start_timeout)
        if line is None or not line.startswith("PTY "):
            err = self.stop_and_stderr()
            raise HilError(f"fracpp-peltier-hil did not announce its pty within {start_timeout:g} s "
                           f"(first line {line!r}; stderr {err.strip()[-500:]!r}); command: {' '.join(cmd)}")
        self.path = line[4:].strip()

    @staticmethod
    def _terminate(proc, timeout=10.0):
        if proc.poll() is None:
            try:
                proc.stdin.close()  # end of file on stdin stops the harness
            except OSError:
                pass
            try:
                proc.wait(timeout)
            except subprocess.TimeoutExpired:
                proc.terminate()
                try:
                    proc.wait(timeout)
                except subprocess.TimeoutExpired:
                    proc.kill()
                    proc.wait(timeout)
        return proc.returncode

    def command_line(self, text, timeout=60.0):
        """Send one control command; returns its one-line answer. Raises :class:`HilError` on
        an ``ERROR`` answer or none within ``timeout`` wall seconds."""
        try:
            self.proc.stdin.write((text + "\n").encode())
            self.proc.stdin.flush()
        except (OSError, ValueError) as exc:
            raise HilError(f"fracpp-peltier-hil is gone ({exc}); command {text!r}") from None
        line = _read_line(self.proc.stdout, timeout)
        if line is None:
            raise HilError(f"no answer from fracpp-peltier-hil to {text!r} within {timeout:g} s")
        if line.startswith("ERROR"):
            raise HilError(line)
        return line

    def _key_values(self, text):
        words = self.command_line(text).split()
        return {k: (float(v) if "." in v or "e" in v else int(v))
                for k, _, v in (w.partition("=") for w in words[1:])}

    def status(self):
        """The harness's counters: simulated time, the outputs read from the chip (``u1``,
        ``u2``), resets, sensor reads and faults served, the plant's zones (dict)."""
        return self._key_values("status")

    def timing(self):
        """Cycle counts (``--timing``): ``loop_cycles_*`` between the main loop's watchdog
        resets, ``rx_latency_cycles_*`` from RXC0 to the RX interrupt vector,
        ``reply_cycles_*`` / ``set_and_read_reply_cycles_*`` from the firmware's read of a
        request's last byte to the reply's first byte written (dict of n, min, mean, max)."""
        return self._key_values("timing")

    def fault(self, spec):
        """Inject a fault: ``"bad_pec:K"``, ``"nack:K"``, ``"error_flag:K"`` or ``"bus_low"``."""
        self.command_line(f"fault {spec}")

    def clear(self):
        """Remove every injected fault."""
        self.command_line("clear")

    def reset(self):
        """Press the reset button (external reset)."""
        self.command_line("reset")

    def hang(self):
        """Stall the firmware's main loop (its interrupts still run): the watchdog must fire."""
        self.command_line("hang")

    def time_ms(self):
        """Simulated milliseconds since the start."""
        return int(self.command_line("time").split()[1])

    def clock(self):
        """Simulated seconds since the start (a :class:`~fracpp.lab.Board` clock)."""
        return self.time_ms() / 1000.0

    def sleep(self, seconds):
        """Lockstep: run ``seconds`` of simulated time (whole ms, the rounding carried over);
        otherwise wait until the simulated clock has advanced by ``seconds``."""
        if not (seconds > 0):
            return
        if self.lockstep:
            want = seconds * 1000.0 + self._carry_ms
            ms = math.floor(want)
            self._carry_ms = want - ms
            if ms > 0:
                line = self.command_line(f"run {ms}", timeout=max(60.0, seconds * 200.0))
                if not line.startswith("DONE"):
                    raise HilError(f"unexpected answer to run: {line!r}")
            return
        target = self.time_ms() + seconds * 1000.0
        while self.time_ms() < target:
            time.sleep(min(0.005, seconds / 10.0))

    @property
    def running(self):
        return self.proc.poll() is None

    def stop(self):
        """Stop the harness (end of file on stdin, then SIGTERM, SIGKILL); returns its exit
        code."""
        self._finalizer.detach()
        return self._terminate(self.proc)

    def stop_and_stderr(self):
        """Stop the harness and return what it wrote on stderr."""
        self.stop()
        try:
            self._stderr.seek(0)
            return self._stderr.read().decode("utf-8", "replace")
        except (OSError, ValueError):
            return ""
        finally:
            for s in (self.proc.stdout, self.proc.stdin, self._stderr):
                try:
                    s.close()
                except OSError:
                    pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop_and_stderr()
        return False


def main(argv=None):
    """Run ``fracpp-peltier-hil`` (exec): the firmware ELF is filled in when ``--elf`` is not
    given (see :func:`firmware_elf`). Exit code 2 when the harness or the ELF is missing."""
    args = list(sys.argv[1:] if argv is None else argv)
    try:
        exe = binary()
        if "--elf" not in args and not any(a.startswith("--elf=") for a in args) and \
                not {"-h", "--help"} & set(args):
            args = ["--elf", firmware_elf()] + args
    except HilError as exc:
        print(f"fracpp-peltier-hil: {exc}", file=sys.stderr)
        return 2
    sys.stdout.flush()
    os.execv(exe, [exe] + args)
    return 0  # not reached


if __name__ == "__main__":
    sys.exit(main())
