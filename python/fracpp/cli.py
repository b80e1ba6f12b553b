"""The ``fracpp`` command line (``python -m fracpp``).

    fracpp --version
    fracpp demo [--out out]                       showcase + the section-7.1 lab workflow
    fracpp lab diagnose [--port P]                ports, handshake, latency, counters, polarity,
                                                  and a verdict line
    fracpp lab emulator [--speed F] ...           run the Peltier emulator in the foreground
    fracpp lab ambient|step|relay [--port P] ...  experiments, recorded under --out
    fracpp lab workflow [--port P] --out DIR      section 7.1 from experiment to closed loop
    fracpp lab control --controller fopi|pi|mpc|impc --setpoint 26,29 --duration S
                                                  one closed-loop run, recorded under --out
    fracpp mpc-study [--mode simulation|emulator]  section 5.6: FO MPC, integer MPC and PI on the
                                                  Peltier models; table and figures under --out
    fracpp linearization-study [--out DIR]        section 5.5: feedback linearization of the
                                                  chuck heater; table and figures under --out
    fracpp ilc-study [--out DIR] [--trials N]     section 4.5.3: P and D^alpha ILC on a repeated
                                                  Peltier batch; table and figure under --out

``--port emulator`` runs any lab command against a freshly started emulator (``--lockstep``: in
this process, its clock in lockstep with the host). Times are device seconds, outputs PWM
counts, temperatures degC. Exit codes: 0 ok, 1 a failed experiment or an operational error
(one line on stderr), 2 a usage error, 130 interrupted.
"""
from __future__ import annotations

import argparse
import math
import subprocess
import sys
import time
import warnings

import numpy as np


#: Device seconds at u0 before ``lab relay`` starts (the workflow's, DEFAULT_RELAY): without
#: it the relay's baseline is the plate heating from rest, whose spread sets the threshold of the
#: gain-direction detection (2.4 degC) beyond anything the relay then moves.
DEFAULT_PRECONDITION = 300.0


class _Formatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """The module docstring as written, and every option's default in its help."""


class CliError(Exception):
    """An operational error: printed as one line on stderr, exit code 1."""


def _number(bound, accept):
    """An argparse type: a finite float for which ``accept(v)`` holds, ``bound`` naming the rule."""
    rule = f"a finite number {bound}".rstrip()

    def parse(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
        if not (math.isfinite(v) and accept(v)):
            raise argparse.ArgumentTypeError(f"must be {rule}, got {text!r}")
        return v

    return parse


_positive = _number("> 0", lambda v: v > 0)
_nonnegative = _number(">= 0", lambda v: v >= 0)
_finite = _number("", lambda v: True)


def _count(text):
    """argparse type: an integer >= 1."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be an integer, got {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {text!r}")
    return v


def _fault(text):
    """argparse type: one KEY=VALUE fault of the emulator (fracpp.lab.emulator.parse_fault)."""
    from .lab.emulator import parse_fault

    return parse_fault(text)


class Progress:
    """A one-line progress bar on stderr, redrawn at most every ``interval`` seconds."""

    _open = None  # the bar whose line is not finished yet

    @classmethod
    def end_line(cls):
        """Finish an open bar's line (before a warning or an error is printed)."""
        bar, cls._open = cls._open, None
        if bar is not None:
            bar.stream.write("\n")
            bar.stream.flush()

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
            Progress._open = None
        else:
            Progress._open = self
        self.stream.flush()


def _add_connection(p):
    from .lab.emulator import FAULT_KEYS

    p.add_argument("--port", default=None,
                   help="serial port (a device path), or 'emulator' to start one; None: "
                        "$FRACPP_PORT, else the first board found")
    p.add_argument("--speed", type=_positive, default=None,
                   help="device time / wall time (factor > 0); None: 1 for a port, 20 for "
                        "--port emulator. For a port it must be the --speed of the emulator "
                        "behind it (checked against the device clock at connect)")
    p.add_argument("--seed", type=int, default=0, help="emulator seed (integer)")
    p.add_argument("--fault", type=_fault, action="append", default=[], metavar="KEY=VALUE",
                   help="emulator fault injection, repeatable; KEY one of "
                        + ", ".join(FAULT_KEYS) + " (see fracpp-peltier-emu --help for units)")
    p.add_argument("--lockstep", action="store_true",
                   help="--port emulator only: run the emulator in this process, its clock in "
                        "lockstep with the host (reproducible for a seed, as fast as the host "
                        "goes, no real time)")


def _connect(args):
    from . import lab

    if args.port == "emulator":
        speed = 20.0 if args.speed is None else args.speed
        extra = dict(in_process=True, lockstep=True) if args.lockstep else {}
        return lab.connect("emulator", speed=speed, seed=args.seed, faults=dict(args.fault),
                           **extra)
    if args.fault:
        raise CliError("--fault only applies to --port emulator")
    if args.lockstep:
        raise CliError("--lockstep only applies to --port emulator")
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


def _read_all_sensors(board, timeout=3.0):
    """A sample in which every sensor has been read (right after boot some have not: their
    flags lack "ok"), waiting up to ``timeout`` device seconds; else the last sample."""
    s = board.sample()
    for _ in range(int(timeout / 0.1)):
        if all(int(f) & 1 for f in s.sensor_flags):
            break
        board.wait(0.1)
        s = board.sample()
    return s


def _diagnose(args):
    from . import lab

    print("serial ports: " + (", ".join(lab.find_ports()) or "(none found)"))
    problems = []
    with _connect(args) as board:
        try:
            _diagnose_board(args, board, problems)
        except lab.PeltierError as e:
            # a device fault or a broken link during the checks is the diagnosis
            problems.append(f"{type(e).__name__}: {_one_line(e)}")
    checked = "link, sensors, faults" + (", polarity" if args.polarity > 0 else "")
    if problems:
        print(f"verdict: PROBLEM: {'; '.join(problems)}")
        return 1
    print(f"verdict: ok ({checked})")
    return 0


def _diagnose_board(args, board, problems):
    """The checks of ``lab diagnose``; what fails is appended to ``problems``."""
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
    s = _read_all_sensors(board)
    if any(st.get(k, 0) for k in ("crc_errors", "decode_errors", "timeouts")):
        problems.append("link errors (" + ", ".join(f"{k} {st[k]}" for k in
                                                    ("crc_errors", "decode_errors", "timeouts")
                                                    if st.get(k, 0)) + ")")
    bad = [k for k, f in enumerate(s.sensor_flags) if not int(f) & 1]
    if bad:
        problems.append(f"sensors {bad} not reading (flags {tuple(int(f) for f in s.sensor_flags)})")
    if int(s.fault_bits):
        problems.append(f"fault bits 0x{int(s.fault_bits):04x}")
    print("temperatures: object " + " ".join(f"{v:.2f}" for v in s.object_c) + " degC, ambient "
          + " ".join(f"{v:.2f}" for v in s.ambient_c) + f" degC, flags {tuple(s.sensor_flags)},"
          f" fault bits 0x{int(s.fault_bits):04x}")
    if args.polarity > 0:
        print(f"polarity check: {args.amplitude:g} counts for {args.polarity:g} s on each "
              "Peltier")
        for j in (0, 1):
            u = np.zeros(2)
            u[j] = args.amplitude
            before = np.asarray(_read_all_sensors(board).object_c, dtype=float)
            board.arm()
            try:
                n = max(int(round(args.polarity / 0.25)), 1)
                for _ in board.loop(0.25, ticks=n):
                    s = board.set_and_read(u[0], u[1], board.lease_for(0.25))
            finally:
                board.safe()
            dT = np.asarray(s.object_c, dtype=float) - before
            moved = np.max(np.abs(dT)) > 3 * 0.02
            if not moved:
                problems.append(f"no response to u{j + 1}")
            elif int(s.applied[j]) != int(u[j]):
                problems.append(f"u{j + 1} applied {int(s.applied[j])} instead of {int(u[j])}")
            direction = "cools" if dT.mean() < 0 else "heats"
            print(f"  u{j + 1} = +{args.amplitude:g}: applied {tuple(s.applied)}, dT "
                  + " ".join(f"{v:+.2f}" for v in dT) + f" degC -> {direction}"
                  + ("" if moved else " (NO RESPONSE: check the wiring)"))
            board.wait(args.polarity)
    faults = board.faults()
    print("faults received: " + (str(faults) if faults else "none"))
    if faults:
        problems.append(f"{len(faults)} fault reports received")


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
    from .lab.report import phase_deg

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
                           sign="auto", t_max=args.time_limit, progress=Progress("relay"))
    _print_result(r)
    res = r.details["relay"]
    if res.success:
        print(f"  period {res.period:.4g} s, omega {res.omega:.4g} rad/s, output amplitude "
              f"{res.amplitude:.4g} degC, {res.n_periods} periods")
        print(f"  G(j omega) = {abs(res.G):.5g} degC/count at {phase_deg(res.G):.2f} deg "
              f"(describing function: {abs(res.df_estimate):.5g} at "
              f"{phase_deg(res.df_estimate):.2f} deg); Shen's ratio {res.dc_gain:.4g}")
    if args.out and r.time.size:
        print(f"figure: {r.save_png(f'{args.out}/{r.name}.png')}")
    return 0 if r.success else 1


class _Parser(argparse.ArgumentParser):
    """Usage errors as one line on stderr (exit code 2), like the operational errors."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _parser():
    from . import __version__
    from .identify.relay import _KINDS

    parser = _Parser(prog="fracpp", description=__doc__, formatter_class=_Formatter)
    parser.add_argument("--version", action="version", version=f"fracpp {__version__}")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", formatter_class=_Formatter,
                          help="showcase of fracpp's core and the section-7.1 workflow on the "
                               "Peltier emulator")
    demo.add_argument("--out", default="out", help="folder for the report and figures")
    demo.add_argument("--no-lab", action="store_true", help="only the core showcase")
    demo.add_argument("--speed", type=_positive, default=None,
                      help="emulator time factor (device s per wall s); None: the demo's choice")
    demo.add_argument("--quick", action="store_true", help="a reduced lab workflow (for tests)")
    demo.add_argument("--lockstep", action="store_true",
                      help="emulator clock in lockstep with the host (reproducible, no real time)")
    demo.add_argument("--seed", type=int, default=1,
                      help="the emulators' seed (noise, sensor read errors): the identification's "
                           "emulator takes it, the closed loop's the next one")

    mp = sub.add_parser("mpc-study", formatter_class=_Formatter,
                        help="section 5.6: FO MPC against integer MPC and decentralized PI on the "
                             "switched Peltier plant (simulated or the emulator)")
    mp.add_argument("--out", default="out/mpc", help="folder for the table, records and figures")
    mp.add_argument("--mode", choices=("simulation", "emulator"), default="simulation",
                    help="the simulated switched plant, or the emulator through the serial "
                         "protocol in real time")
    mp.add_argument("--duration", type=_positive, default=150.0,
                    help="seconds of control per controller")
    mp.add_argument("--speed", type=_positive, default=1.0,
                    help="emulator time factor (device s per wall s; 1: real time)")
    mp.add_argument("--lockstep", action="store_true",
                    help="emulator clock in lockstep with the host (no real time)")
    mp.add_argument("--seed", type=int, default=0, help="emulator seed (integer)")
    mp.add_argument("--no-noise", action="store_true", help="emulator sensors without noise")
    mp.add_argument("--extended", action="store_true",
                    help="also the FO MPC on Oustaloup's realization (eq. 4.38)")

    lin = sub.add_parser("linearization-study", formatter_class=_Formatter,
                         help="section 5.5: FO feedback linearization of the chuck heater against "
                              "Jacobian and gain compensations, and the closed loops")
    lin.add_argument("--out", default="out/linearization", help="folder for the table and figures")
    ilcp = sub.add_parser("ilc-study", formatter_class=_Formatter,
                          help="section 4.5.3: P and D^alpha-type iterative learning control on a "
                               "repeated thermal batch of a Peltier element (eq. 5.14)")
    ilcp.add_argument("--out", default="out/ilc", help="folder for the figure and the table")
    ilcp.add_argument("--trials", type=_count, default=40, help="trials per learning law")

    labp = sub.add_parser("lab", formatter_class=_Formatter,
                          help="the Peltier board and its emulator")
    lsub = labp.add_subparsers(dest="lab_command", required=True)
    d = lsub.add_parser("diagnose", formatter_class=_Formatter,
                        help="ports, handshake, latency, counters, polarity check; ends with a "
                             "verdict line")
    _add_connection(d)
    d.add_argument("--rounds", type=_count, default=200, help="latency round trips (count)")
    d.add_argument("--polarity", type=_nonnegative, default=10.0,
                   help="device seconds per Peltier for the polarity check (0: skip)")
    d.add_argument("--amplitude", type=_positive, default=100.0,
                   help="polarity-check output (PWM counts)")
    lsub.add_parser("emulator", help="run fracpp-peltier-emu (options passed through: "
                    "--speed F --seed N --no-noise --fault KEY=VALUE; see its --help)",
                    add_help=False)
    a = lsub.add_parser("ambient", formatter_class=_Formatter,
                        help="steady-state check with the outputs off")
    _add_connection(a)
    a.add_argument("--duration", type=_positive, default=30.0,
                   help="device seconds (at least 10 periods for a verdict)")
    a.add_argument("--period", type=_positive, default=0.5, help="sample period (device s)")
    a.add_argument("--out", default=None, help="folder for the CSV record (None: no record)")
    s = lsub.add_parser("step", formatter_class=_Formatter,
                        help="open-loop step test on one Peltier")
    _add_connection(s)
    s.add_argument("--input", type=int, choices=(1, 2), default=1, help="Peltier (u1 or u2)")
    s.add_argument("--amplitude", type=_finite, default=80.0,
                   help="step (PWM counts, within the output limit; > 0 cools the plate)")
    s.add_argument("--duration", type=_positive, default=120.0,
                   help="device seconds of the step")
    s.add_argument("--pre", type=_nonnegative, default=10.0,
                   help="device seconds before the step")
    s.add_argument("--period", type=_positive, default=0.5, help="sample period (device s)")
    s.add_argument("--hold", type=_finite, default=0.0, help="the other input (PWM counts)")
    s.add_argument("--out", default=None, help="folder for the CSV record and PNG (None: none)")
    r = lsub.add_parser("relay", formatter_class=_Formatter,
                        help="relay-feedback test on one channel (preconditioned at --u0)")
    _add_connection(r)
    r.add_argument("--kind", default="hysteresis", choices=_KINDS,
                   help="relay kind (see fracpp.identify.Relay)")
    r.add_argument("--input", type=int, choices=(1, 2), default=1, help="Peltier (u1 or u2)")
    r.add_argument("--output", type=int, choices=(0, 1, 2, 3), default=0, help="sensor index")
    r.add_argument("--amplitude", type=_positive, default=30.0,
                   help="relay amplitude (PWM counts)")
    r.add_argument("--bias", type=_finite, default=10.0,
                   help="bias of the biased relay (PWM counts)")
    r.add_argument("--hysteresis", type=_nonnegative, default=0.5, help="relay hysteresis (degC)")
    r.add_argument("--alpha", type=_positive, default=1.2,
                   help="order of the FO-integrator relay, in (0, 2)")
    r.add_argument("--period", type=_positive, default=0.5, help="sample period (device s)")
    r.add_argument("--hold", type=_finite, default=0.0, help="the other input (PWM counts)")
    r.add_argument("--u0", type=_finite, default=-45.0,
                   help="input operating point (PWM counts; -45: the linear heating branch)")
    r.add_argument("--precondition", type=_nonnegative, default=DEFAULT_PRECONDITION,
                   help="device seconds at u0 before the relay starts, so that it starts near "
                        "the operating point (0: none; then the relay starts on a plate still "
                        "moving towards it)")
    r.add_argument("--time-limit", type=_positive, default=600.0,
                   help="device seconds of the relay")
    r.add_argument("--out", default=None, help="folder for the CSV records and PNG (None: none)")
    w = lsub.add_parser("workflow", formatter_class=_Formatter,
                        help="section 7.1: identification, validation, controller design and "
                             "closed-loop runs of every controller; report.md and report.html")
    _add_connection(w)
    w.add_argument("--out", default="out/lab", help="folder for the report, figures and records")
    w.add_argument("--settle", type=_nonnegative, default=1200.0,
                   help="device seconds with the outputs off between elements")
    w.add_argument("--controllers", default="fopi,pi,mpc,impc",
                   help="comma-separated controllers to run (fopi, pi, mpc, impc)")
    c = lsub.add_parser("control", formatter_class=_Formatter,
                        help="one closed-loop run of a controller designed from a model, at "
                             "Ts = 0.2 s; CSV record always, a live plot where a display exists")
    _add_connection(c)
    c.add_argument("--controller", required=True, choices=("fopi", "pi", "mpc", "impc"),
                   help="decoupled FO-PI, SIMC PI, FO MPC or integer MPC")
    c.add_argument("--setpoint", type=_pair, default=(26.0, 29.0),
                   help="set points of y1 and y4, degC, as 'a,b'")
    c.add_argument("--duration", type=_positive, default=150.0, help="device seconds of control")
    c.add_argument("--model", default=None,
                   help="identified_model.json of a `lab workflow` run (None: the "
                        "dissertation's eq. 5.14 with the sensor's 0.25 s)")
    c.add_argument("--out", default="out/lab/control", help="folder for the CSV record and PNG")
    return parser


def _pair(text):
    """argparse type: two finite numbers 'a,b'."""
    parts = text.split(",")
    try:
        values = tuple(float(v) for v in parts)
    except ValueError:
        values = ()
    if len(values) != 2 or not all(math.isfinite(v) for v in values):
        raise argparse.ArgumentTypeError(f"must be two numbers 'a,b', got {text!r}")
    return values


def _lab_workflow(args):
    from .lab.closed_loop import winner
    from .lab.design import CONTROLLERS
    from .lab.workflow import platform_workflow
    from .lab.workflow_report import metrics_markdown

    keys = tuple(k.strip() for k in args.controllers.split(",") if k.strip())
    bad = [k for k in keys if k not in CONTROLLERS]
    if bad or not keys:
        raise CliError(f"--controllers must be among {', '.join(CONTROLLERS)}, got "
                       f"{args.controllers!r}")
    with _connect(args) as board:
        res = platform_workflow(board, args.out, settle=args.settle, controllers=keys,
                                progress=lambda text: print(f"  {text}", flush=True))
    print(f"{'ok' if res.success else 'INCOMPLETE'}: {res.message}")
    if res.runs is not None:
        print(metrics_markdown(res.runs))
        print(winner(res.runs.runs)[1])
    print(f"report: {res.report_md}, {res.report_html}")
    return 0 if res.success else 1


def _lab_control(args):
    import json
    import os
    import pathlib

    from .lab import LivePlot
    from .lab.closed_loop import Scenario, run_closed_loop
    from .lab.design import design_controllers, model_from_dict
    from .lab.mpc_study import HEATING

    if args.model is None:
        import fracpp

        model = fracpp.tf_matrix([[fracpp.Fotf([K], [0.0], [T, 1.0], [a, 0.0], delay=0.25)
                                   for (K, T, a) in row] for row in HEATING])
    else:
        try:
            model = model_from_dict(json.loads(pathlib.Path(args.model).read_text()))
        except (OSError, json.JSONDecodeError) as e:
            raise CliError(f"--model {args.model}: {e}") from None
    design = design_controllers(model, output_labels=("y1", "y4"))
    d = design.designs[args.controller]
    scenario = Scenario(reference=args.setpoint, change_at=math.inf, load_at=math.inf,
                        duration=args.duration, rest=0.0)
    # a live plot where a display exists (redrawn at most once a second), the CSV always
    live = LivePlot(sensors=(0, 3)) if os.environ.get("DISPLAY") else None
    with _connect(args) as board:
        r = run_closed_loop(board, d, scenario, out=args.out, live=live,
                            progress=lambda text: print(f"  {text}", flush=True))
    png = None if live is None else live.save(
        pathlib.Path(args.out) / f"closed_loop_{args.controller}.png")
    print(r.message)
    for name, value in d.parameters:
        print(f"  {name}: {value}")
    if r.segments:
        for i, label in enumerate(("y1", "y4")):
            m = r.segments["step"][i]
            print(f"{label}: IAE {r.iae[i]:.4g} degC s, overshoot {m.overshoot:.3g} %, settling "
                  f"2 % {m.settling_time:.3g} s, final error {m.final_error:+.3f} degC")
        print(f"peak |u| {r.peak_input:.0f} counts; {r.missed} missed ticks; jitter rms "
              f"{1e3 * r.jitter_rms:.3g} ms")
    print(f"record: {r.path}" + ("" if png is None else f"; live plot: {png}"))
    return 0 if r.success else 1


def _check_out(args):
    """An --out folder that can be written (created if needed), before anything runs."""
    out = getattr(args, "out", None)
    if out is None:
        return
    import os
    import pathlib

    path = pathlib.Path(out)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise CliError(f"--out {out}: cannot create the folder ({e.strerror or e})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise CliError(f"--out {out}: the folder is not writable")


def _one_line(exc):
    text = str(exc).strip() or type(exc).__name__
    return " ".join(text.split())


def _show_warning(message, category, filename, lineno, file=None, line=None):  # noqa: ARG001
    Progress.end_line()
    print(f"fracpp: warning: {_one_line(message)}", file=sys.stderr)


def _mpc_study(args):
    from .lab import run_mpc_study

    study = run_mpc_study(args.out, mode=args.mode, duration=args.duration, speed=args.speed,
                          lockstep=args.lockstep, seed=args.seed, noise=not args.no_noise,
                          extended=args.extended)
    print(study.table_markdown())
    for run in study.runs:
        print(run.message)
    print(f"files under {args.out}: {len(study.files)}")
    return 0 if all(run.success for run in study.runs) else 1


def _study_summary(study, out):
    """Prints a study's table and how many files it wrote; 0 as the exit code."""
    print(study.table_markdown())
    print(f"files under {out}: {len(study.files)}")
    return 0


def _linearization_study(args):
    from .control import run_linearization_study

    return _study_summary(run_linearization_study(args.out), args.out)


def _ilc_study(args):
    from .control import run_ilc_study

    return _study_summary(run_ilc_study(args.out, trials=args.trials), args.out)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; returns the exit code (0 ok, 1 a failed experiment or an
    operational error, printed as one line on stderr, 2 a usage error, 130 Ctrl-C)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv[:2] == ["lab", "emulator"]:
        return _emulator(None, argv[2:])
    args = _parser().parse_args(argv)
    from .lab import ClockRateWarning, OutputClippedWarning, PeltierError

    with warnings.catch_warnings():
        # fracpp's own warnings are for the user at the terminal: one line each, every time
        for category in (ClockRateWarning, OutputClippedWarning):
            warnings.filterwarnings("always", category=category)
        warnings.showwarning = _show_warning
        try:
            _check_out(args)
            if args.command == "demo":
                from .demo import run_demo

                run_demo(args.out, lab=not args.no_lab, speed=args.speed, quick=args.quick,
                         lockstep=args.lockstep, seed=args.seed)
                return 0
            if args.command == "mpc-study":
                return _mpc_study(args)
            if args.command == "linearization-study":
                return _linearization_study(args)
            if args.command == "ilc-study":
                return _ilc_study(args)
            handlers = {"diagnose": _diagnose, "ambient": _ambient, "step": _step,
                        "relay": _relay, "workflow": _lab_workflow, "control": _lab_control}
            return handlers[args.lab_command](args)
        except KeyboardInterrupt:
            Progress.end_line()
            print("fracpp: interrupted (outputs zeroed, board disarmed)", file=sys.stderr)
            return 130
        except (CliError, PeltierError, OSError, ValueError, TypeError, RuntimeError) as e:
            # operational errors (no port, a bad path or value, a link or device fault): one
            # line, no traceback
            Progress.end_line()
            print(f"fracpp: error: {_one_line(e)}", file=sys.stderr)
            return 1


if __name__ == "__main__":
    sys.exit(main())
