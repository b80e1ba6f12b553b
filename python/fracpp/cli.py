"""The ``fracpp`` command line (``python -m fracpp``).

    fracpp demo [--out out]                       showcase + the section-7.1 lab workflow
    fracpp lab diagnose [--port P]                ports, handshake, latency, counters, polarity
    fracpp lab emulator [--speed F] ...           run the Peltier emulator in the foreground
    fracpp lab ambient|step|relay [--port P] ...  experiments, recorded under --out

``--port emulator`` runs any lab command against a freshly started emulator.
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np


class Progress:
    """A one-line progress bar on stderr, redrawn at most every ``interval`` seconds."""

    def __init__(self, label, stream=None, interval=0.2, width=30):
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.interval = interval
        self.width = width
        self._last = -1e9
        self.calls = 0

    def __call__(self, done, total, text=""):
        self.calls += 1
        now = time.monotonic()
        if done < total and now - self._last < self.interval:
            return
        self._last = now
        frac = 0.0 if total <= 0 else min(1.0, done / total)
        bar = "#" * int(round(frac * self.width))
        self.stream.write(f"\r{self.label} [{bar:<{self.width}}] {100 * frac:5.1f}% {text}")
        if done >= total:
            self.stream.write("\n")
        self.stream.flush()


def _add_connection(p):
    p.add_argument("--port", default=None,
                   help="serial port, or 'emulator' (default: $FRACPP_PORT or auto-detect)")
    p.add_argument("--speed", type=float, default=None,
                   help="emulator time factor (default 1 for a board, 20 for the emulator)")
    p.add_argument("--seed", type=int, default=0, help="emulator seed")
    p.add_argument("--fault", action="append", default=[], metavar="KEY=VALUE",
                   help="emulator fault injection (repeatable)")


def _connect(args):
    from . import lab

    if args.port == "emulator":
        faults = {}
        for item in args.fault:
            key, _, value = item.partition("=")
            if not value:
                raise SystemExit(f"--fault needs KEY=VALUE, got {item!r}")
            faults[key] = value
        speed = 20.0 if args.speed is None else args.speed
        return lab.connect("emulator", speed=speed, seed=args.seed, faults=faults)
    if args.fault:
        raise SystemExit("--fault only applies to --port emulator")
    return lab.connect(args.port, speed=1.0 if args.speed is None else args.speed)


def _histogram_lines(hist, width=40):
    edges = list(hist.get("edges_ms", []))
    counts = list(hist.get("counts", []))
    if not counts:
        return ["  (no latency samples)"]
    top = max(max(counts), 1)
    lines = []
    for k, c in enumerate(counts):
        lo = edges[k] if k < len(edges) else float("nan")
        hi = edges[k + 1] if k + 1 < len(edges) else float("inf")
        lines.append(f"  {lo:7.2f}-{hi:<7.2f} ms {c:7d} {'#' * int(round(width * c / top))}")
    return lines


def _diagnose(args):
    from . import lab

    print("serial ports: " + (", ".join(lab.find_ports()) or "(none found)"))
    with _connect(args) as board:
        info = board.info
        print(f"connected {board.port} (speed x{board.speed:g})")
        for key in ("protocol_version", "firmware", "board_id", "sensor_address", "reset_cause",
                    "config"):
            print(f"  {key}: {info.get(key)}")
        t_host = []
        for _ in range(args.rounds):
            t0 = time.perf_counter()
            board.set_and_read(0, 0)
            t_host.append(1e3 * (time.perf_counter() - t0))
        t_host = np.asarray(t_host)
        print(f"SET_AND_READ round trip over {args.rounds} calls: median {np.median(t_host):.3f} ms,"
              f" p99 {np.percentile(t_host, 99):.3f} ms, max {t_host.max():.3f} ms")
        st = board.stats()
        print("link counters: " + ", ".join(f"{k} {st[k]}" for k in
                                            ("frames_sent", "frames_received", "crc_errors",
                                             "decode_errors", "retries", "timeouts", "duplicates")
                                            if k in st))
        if "latency_histogram" in st:
            print("latency histogram (client):")
            print("\n".join(_histogram_lines(st["latency_histogram"])))
        s = board.sample()
        print("temperatures: object " + " ".join(f"{v:.2f}" for v in s.object_c) + " degC, ambient "
              + " ".join(f"{v:.2f}" for v in s.ambient_c) + f" degC, flags {tuple(s.sensor_flags)},"
              f" fault bits 0x{int(s.fault_bits):04x}")
        ok = True
        if args.polarity > 0:
            print(f"polarity check: {args.amplitude:g} counts for {args.polarity:g} s on each "
                  "Peltier")
            for j in (0, 1):
                u = np.zeros(2)
                u[j] = args.amplitude
                before = np.asarray(board.sample().object_c, dtype=float)
                board.arm()
                try:
                    n = max(int(round(args.polarity / 0.25)), 1)
                    for _ in board.loop(0.25, ticks=n):
                        s = board.set_and_read(u[0], u[1], board.lease_for(0.25))
                finally:
                    board.safe()
                dT = np.asarray(s.object_c, dtype=float) - before
                moved = np.max(np.abs(dT)) > 3 * 0.02
                ok &= bool(moved) and int(s.applied[j]) == int(u[j])
                direction = "cools" if dT.mean() < 0 else "heats"
                print(f"  u{j + 1} = +{args.amplitude:g}: applied {tuple(s.applied)}, dT "
                      + " ".join(f"{v:+.2f}" for v in dT) + f" degC -> {direction}"
                      + ("" if moved else " (NO RESPONSE: check the wiring)"))
                board.wait(args.polarity)
        print("faults received: " + (str(board.faults()) if board.faults() else "none"))
    return 0 if ok else 1


def _emulator(args, rest):
    cmd = [sys.executable, "-m", "fracpp.lab.emulator"] + rest
    try:
        return subprocess.call(cmd)
    except KeyboardInterrupt:
        return 0


def _print_result(r):
    print(f"{r.name}: {'ok' if r.success else 'FAILED'}: {r.message}")
    if r.path is not None:
        print(f"record: {r.path}")
    if r.loop is not None:
        print(f"loop: {r.loop.summary()}")


def _ambient(args):
    from . import lab

    with _connect(args) as board:
        r = lab.ambient_check(board, duration=args.duration, period=args.period, out=args.out,
                              progress=Progress("ambient"))
    _print_result(r)
    print("mean " + " ".join(f"{v:.2f}" for v in r.details["mean_c"]) + " degC; drift "
          + " ".join(f"{v:+.3f}" for v in r.details["drift_c_per_min"]) + " degC/min")
    return 0 if r.success else 1


def _step(args):
    from . import lab

    with _connect(args) as board:
        r = lab.step_test(board, input=args.input - 1, amplitude=args.amplitude,
                          duration=args.duration, period=args.period, pre=args.pre,
                          hold=args.hold, out=args.out, progress=Progress(f"step u{args.input}"))
    _print_result(r)
    print("static gain per count: " + " ".join(f"{g:+.5f}" for g in r.details["gain"]))
    if args.out:
        png = r.save_png(f"{args.out}/{r.path.stem}.png")
        print(f"figure: {png}")
    return 0 if r.success else 1


def _held(args, u, n):
    rows = np.zeros((max(n, 1), 2))
    rows[:, args.input - 1] = u
    rows[:, 2 - args.input] = args.hold
    return rows


def _relay(args):
    from . import lab
    from .identify import Relay

    kw = dict(amplitude=args.amplitude, hysteresis=args.hysteresis)
    if args.kind == "biased":
        kw["bias"] = args.bias
    if args.kind == "fo_integrator":
        kw["alpha"] = args.alpha
    relay = Relay(args.kind, **kw)
    with _connect(args) as board:
        if args.precondition > 0:
            lab.run_open_loop(board, _held(args, args.u0, int(round(args.precondition / args.period))),
                              args.period, name="precondition", out=args.out,
                              progress=Progress("precondition"))
        r = lab.relay_test(board, relay, input=args.input - 1, output=args.output,
                           period=args.period, hold=args.hold, out=args.out, u0=args.u0,
                           sign="auto", t_max=args.time_limit)
    _print_result(r)
    res = r.details["relay"]
    if res.success:
        print(f"  period {res.period:.4g} s, omega {res.omega:.4g} rad/s, output amplitude "
              f"{res.amplitude:.4g} degC, {res.n_periods} periods")
        print(f"  G(j omega) = {abs(res.G):.5g} degC/count at {np.degrees(res.phase):.2f} deg "
              f"(describing function: {abs(res.df_estimate):.5g} at "
              f"{np.degrees(np.angle(res.df_estimate)):.2f} deg); Shen's ratio {res.dc_gain:.4g}")
    if args.out and r.time.size:
        print(f"figure: {r.save_png(f'{args.out}/{r.name}.png')}")
    return 0 if r.success else 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="fracpp", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="showcase of fracpp's core and the section-7.1 workflow "
                          "on the Peltier emulator")
    demo.add_argument("--out", default="out", help="folder for the report and figures (default: out)")
    demo.add_argument("--no-lab", action="store_true", help="only the core showcase")
    demo.add_argument("--speed", type=float, default=None, help="emulator time factor")
    demo.add_argument("--quick", action="store_true", help="a reduced lab workflow (for tests)")
    demo.add_argument("--lockstep", action="store_true",
                      help="emulator clock in lockstep with the host (reproducible, no real time)")

    labp = sub.add_parser("lab", help="the Peltier board and its emulator")
    lsub = labp.add_subparsers(dest="lab_command", required=True)
    d = lsub.add_parser("diagnose", help="ports, handshake, latency, counters, polarity check")
    _add_connection(d)
    d.add_argument("--rounds", type=int, default=200, help="latency round trips (default 200)")
    d.add_argument("--polarity", type=float, default=10.0,
                   help="device seconds per Peltier for the polarity check (0: skip)")
    d.add_argument("--amplitude", type=float, default=100.0, help="polarity-check PWM counts")
    lsub.add_parser("emulator", help="run fracpp-peltier-emu (options passed through: "
                    "--speed F --seed N --no-noise --fault KEY=VALUE)", add_help=False)
    a = lsub.add_parser("ambient", help="steady-state check with the outputs off")
    _add_connection(a)
    a.add_argument("--duration", type=float, default=30.0)
    a.add_argument("--period", type=float, default=0.5)
    a.add_argument("--out", default=None, help="folder for the CSV record")
    s = lsub.add_parser("step", help="open-loop step test on one Peltier")
    _add_connection(s)
    s.add_argument("--input", type=int, choices=(1, 2), default=1)
    s.add_argument("--amplitude", type=float, default=80.0, help="PWM counts")
    s.add_argument("--duration", type=float, default=120.0, help="device seconds")
    s.add_argument("--pre", type=float, default=10.0, help="device seconds before the step")
    s.add_argument("--period", type=float, default=0.5)
    s.add_argument("--hold", type=float, default=0.0, help="the other input")
    s.add_argument("--out", default=None, help="folder for the CSV record and PNG")
    r = lsub.add_parser("relay", help="relay-feedback test on one channel")
    _add_connection(r)
    r.add_argument("--kind", default="hysteresis",
                   help="relay kind (ideal, biased, fo_integrator, ...; see fracpp.identify.Relay)")
    r.add_argument("--input", type=int, choices=(1, 2), default=1)
    r.add_argument("--output", type=int, choices=(0, 1, 2, 3), default=0, help="sensor")
    r.add_argument("--amplitude", type=float, default=30.0, help="relay amplitude (counts)")
    r.add_argument("--bias", type=float, default=10.0, help="bias of the biased relay")
    r.add_argument("--hysteresis", type=float, default=0.5, help="degC")
    r.add_argument("--alpha", type=float, default=1.2, help="order of the FO integrator")
    r.add_argument("--period", type=float, default=0.5)
    r.add_argument("--hold", type=float, default=0.0)
    r.add_argument("--u0", type=float, default=-45.0,
                   help="input operating point (default -45: the linear heating branch)")
    r.add_argument("--precondition", type=float, default=0.0,
                   help="device seconds at u0 before the relay starts")
    r.add_argument("--time-limit", type=float, default=600.0, help="device seconds")
    r.add_argument("--out", default=None)

    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] == ["lab", "emulator"]:
        return _emulator(None, argv[2:])
    args = parser.parse_args(argv)
    if args.command == "demo":
        from .demo import run_demo

        run_demo(args.out, lab=not args.no_lab, speed=args.speed, quick=args.quick,
                 lockstep=args.lockstep)
        return 0
    handlers = {"diagnose": _diagnose, "ambient": _ambient, "step": _step, "relay": _relay}
    return handlers[args.lab_command](args)


if __name__ == "__main__":
    sys.exit(main())
