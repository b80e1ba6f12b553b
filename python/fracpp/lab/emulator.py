"""``fracpp-peltier-emu``: the Peltier board emulated on a pseudo-terminal.

Prints ``PTY <path>`` as its first line on stdout (flushed), then serves the board's serial
protocol on that device until SIGTERM, SIGINT or end of file on stdin, and exits with code 0.
The device clock runs ``--speed`` times faster than the wall clock.

Example::

    $ fracpp-peltier-emu --speed 10 --fault byte_corrupt=0.01
    PTY /dev/pts/4
"""
from __future__ import annotations

import argparse
import os
import select
import signal
import sys
import threading

from fracpp._core import PeltierEmulator

__all__ = ["main", "parse_fault", "FAULT_KEYS"]

#: Fault-injection keys and their value types (see PeltierEmulator).
FAULT_KEYS = {
    "byte_drop": float,
    "byte_corrupt": float,
    "reply_delay_ms": float,
    "reply_delay_prob": float,
    "reset_at_s": float,
    "stuck_sensor": int,
    "stuck_at_s": float,
    "over_temperature_at_s": float,
    "over_temperature_for_s": float,
}


def parse_fault(text: str) -> tuple[str, float | int]:
    """Parse one ``KEY=VALUE`` fault specification.

    Raises
    ------
    argparse.ArgumentTypeError
        For an unknown key or a value of the wrong type.
    """
    key, sep, value = text.partition("=")
    key = key.strip()
    if not sep or key not in FAULT_KEYS:
        raise argparse.ArgumentTypeError(
            f"fault must be KEY=VALUE with KEY one of {', '.join(FAULT_KEYS)}; got {text!r}")
    try:
        return key, FAULT_KEYS[key](value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"fault {key} needs a {FAULT_KEYS[key].__name__} value, got {value!r}") from None


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="fracpp-peltier-emu",
        description="Emulate the fracpp Peltier board (2 PWM outputs, 4 MLX90614) on a pseudo-terminal.")
    p.add_argument("--speed", type=float, default=1.0,
                   help="device time / wall time (default 1: real time; at most 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of noise and fault injection (default 0)")
    p.add_argument("--ambient", type=float, default=22.0, help="ambient temperature, degC (default 22)")
    p.add_argument("--no-noise", action="store_true", help="exact quantised readings, no read errors")
    p.add_argument("--fault", type=parse_fault, action="extend", nargs="+", default=[],
                   metavar="KEY=VALUE", help="inject a fault: " + ", ".join(FAULT_KEYS))
    p.add_argument("--ignore-stdin", action="store_true",
                   help="do not stop at end of file on stdin (run until a signal)")
    return p


def main(argv: list[str] | None = None) -> int:
    """Run the emulator until SIGTERM / SIGINT / stdin EOF; returns the exit code (0)."""
    args = _parser().parse_args(argv)
    try:
        emu = PeltierEmulator(speed=args.speed, seed=args.seed, ambient_c=args.ambient,
                              noise=not args.no_noise, faults=dict(args.fault))
    except ValueError as exc:
        print(f"fracpp-peltier-emu: {exc}", file=sys.stderr)
        return 2
    done = threading.Event()

    def on_signal(signum, frame):  # noqa: ARG001
        done.set()

    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGTERM, signal.SIGINT)}
    path = emu.start()
    try:
        print(f"PTY {path}", flush=True)
        # End of file on stdin ends the run: watched with select on the raw descriptor (no
        # thread holding the buffered reader, which would break interpreter shutdown).
        stdin_fd = None
        if not args.ignore_stdin and sys.stdin is not None:
            try:
                stdin_fd = sys.stdin.fileno()
            except (OSError, ValueError, AttributeError):
                stdin_fd = None
        while not done.is_set():
            if stdin_fd is None:
                done.wait(0.2)
                continue
            try:
                ready, _, _ = select.select([stdin_fd], [], [], 0.2)
                if ready and not os.read(stdin_fd, 4096):
                    done.set()
            except OSError:
                stdin_fd = None
    finally:
        emu.stop()
        for s, h in previous.items():
            signal.signal(s, h)
    status = emu.status()
    print(f"fracpp-peltier-emu: stopped at device time {status['device_time_ms']} ms, "
          f"{status['frames_received']} frames received, {status['resets']} resets",
          file=sys.stderr, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
