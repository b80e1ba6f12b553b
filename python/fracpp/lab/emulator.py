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
import textwrap
import threading

from fracpp._core import PeltierEmulator

__all__ = ["main", "parse_fault", "FAULT_KEYS", "FAULT_HELP"]

#: Fault-injection keys and their value types (see PeltierEmulator).
FAULT_KEYS = {
    "byte_drop": float,
    "byte_corrupt": float,
    "reply_delay_ms": float,
    "reply_delay_prob": float,
    "reset_at_s": float,
    "stuck_sensor": int,
    "stuck_at_s": float,
    "dead_sensor": int,
    "over_temperature_at_s": float,
    "over_temperature_for_s": float,
}


#: What each fault key does, its unit and its default (``fracpp-peltier-emu --help``).
FAULT_HELP = {
    "byte_drop": "probability, 0 <= p < 1, that a byte on the line (either direction) is lost "
                 "(default 0)",
    "byte_corrupt": "probability, 0 <= p < 1, that a byte on the line is changed (XOR with a "
                    "random non-zero byte; default 0)",
    "reply_delay_ms": "device milliseconds, 0 .. 60000, added before the device's bytes reach the "
                      "line (default 0; not with lockstep)",
    "reply_delay_prob": "fraction, 0 .. 1, of the device's frames that reply_delay_ms delays "
                        "(default 1: all)",
    "reset_at_s": "device seconds since start at which the device restarts once: BOOT frame, safe "
                  "state, default configuration, device clock from 0 (default -1: never)",
    "stuck_sensor": "sensor index 0 .. 3 whose readings freeze at the value of their first read "
                    "from stuck_at_s on (default -1: none); the device flags it stuck after a "
                    "sustained step of its Peltier (docs/protocol.md, Interlocks)",
    "stuck_at_s": "device seconds since start from which stuck_sensor is frozen (default 0)",
    "dead_sensor": "sensor index 0 .. 3 that never answers, from boot on (a disconnected sensor; "
                   "default -1: none): flagged unread and read_error, then the device trips "
                   "sensor_error and sensor_stale",
    "over_temperature_at_s": "device seconds since start from which sensor 0 reads 10 K above "
                             "t_max (default -1: never); the device's interlock trips",
    "over_temperature_for_s": "seconds, > 0, that the over-temperature reading lasts (default 2)",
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
    faults = "\n".join(f"  {key}=VALUE\n" + textwrap.fill(text, 88, initial_indent=" " * 6,
                                                           subsequent_indent=" " * 6)
                       for key, text in FAULT_HELP.items())
    p = argparse.ArgumentParser(
        prog="fracpp-peltier-emu",
        description="Emulate the fracpp Peltier board (2 PWM outputs, 4 MLX90614) on a pseudo-terminal. "
                    "Prints 'PTY <path>' first, then serves the protocol of docs/protocol.md until "
                    "SIGTERM, SIGINT or end of file on stdin. Times are device time, which runs "
                    "--speed times faster than the wall clock.",
        epilog="fault options (--fault KEY=VALUE, repeatable):\n" + faults,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--speed", type=float, default=1.0,
                   help="device time / wall time (default 1: real time; at most 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of noise and fault injection (default 0)")
    p.add_argument("--ambient", type=float, default=22.0, help="ambient temperature, degC (default 22)")
    p.add_argument("--no-noise", action="store_true", help="exact quantised readings, no read errors")
    p.add_argument("--fault", type=parse_fault, action="extend", nargs="+", default=[],
                   metavar="KEY=VALUE",
                   help="inject a fault (keys, units and defaults below): " + ", ".join(FAULT_KEYS))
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
