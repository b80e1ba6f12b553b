"""Soak benchmark (issue 6): a 20 Hz control loop for 10 minutes of device time against the
Peltier emulator on a pty, with 1 % injected byte corruption (both directions).

Counts: missed periods (loop overruns / skipped ticks), lost samples (ticks without a valid
sample after the client's retries), gaps in the device's sample counter (replies rejected by
the CRC and answered again on a retry), undetected errors (a reply accepted by the client that disagrees with
what the emulator did: applied outputs not equal to the command, device time going backwards,
a temperature outside the sensor range), retries and CRC errors from the client, and the loop
jitter. Usage::

    .venv/bin/python bench/bench_lab_soak.py [--minutes 10] [--speed 4] [--corrupt 0.01]
"""
from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0, help="device minutes (default 10)")
    ap.add_argument("--rate", type=float, default=20.0, help="loop rate, Hz of device time")
    ap.add_argument("--speed", type=float, default=4.0, help="emulator time factor")
    ap.add_argument("--corrupt", type=float, default=0.01, help="byte corruption probability")
    ap.add_argument("--timeout", type=float, default=None,
                    help="client timeout per attempt, wall s (default: period / speed / 20)")
    ap.add_argument("--retries", type=int, default=15,
                    help="resends after the first attempt (default 15: all within 80 %% of a period)")
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--json", default=None, help="also write the figures to this file")
    args = ap.parse_args(argv)

    import fracpp.lab as lab

    period = 1.0 / args.rate
    ticks = int(round(args.minutes * 60.0 / period))
    timeout = args.timeout or period / args.speed / 20.0
    emu = lab.PeltierEmulator(speed=args.speed, seed=args.seed,
                              faults={"byte_corrupt": args.corrupt})
    path = emu.start()
    client = lab.PeltierClient(path, timeout=timeout, retries=args.retries, boot_wait=0.2)
    board = lab.Board(client, speed=args.speed)
    lease = board.lease_for(period)
    lost = undetected = failures_logged = 0
    counter_steps = []
    latencies = []
    problems = []
    prev_time = prev_counter = None
    r0, r3 = None, None
    t_wall = time.monotonic()
    loop = board.loop(period, overrun="skip", ticks=ticks)
    u = np.zeros(2)
    try:
        with board:
            board.arm()
            for k in loop:
                t0 = time.perf_counter()
                try:
                    s = board.set_and_read(u[0], u[1], lease)
                except lab.PeltierFaultError:
                    raise
                except lab.PeltierError as e:
                    lost += 1
                    if failures_logged < 5:
                        problems.append(f"tick {k}: {type(e).__name__}: {e}")
                        failures_logged += 1
                    continue
                latencies.append(1e3 * (time.perf_counter() - t0))
                y = np.asarray(s.object_c, dtype=float)
                bad = []
                if tuple(int(v) for v in s.applied) != tuple(int(v) for v in board._u(*u)):
                    bad.append(f"applied {tuple(s.applied)} != commanded {tuple(board._u(*u))}")
                if prev_time is not None and int(s.device_time_ms) < prev_time:
                    bad.append(f"device time went back {prev_time} -> {s.device_time_ms}")
                ok = np.array([int(f) & 1 for f in s.sensor_flags], dtype=bool)
                if np.any((y[ok] < -70) | (y[ok] > 380)):  # flagged readings are not claims
                    bad.append(f"temperature out of the MLX90614 range: {y}")
                if bad:
                    undetected += 1
                    if len(problems) < 10:
                        problems.append(f"tick {k}: " + "; ".join(bad))
                if prev_counter is not None:
                    counter_steps.append(int(s.counter) - prev_counter)
                prev_time, prev_counter = int(s.device_time_ms), int(s.counter)
                # the control law: P control of sensors 0 and 3 to 1.5 degC below their start
                if r0 is None:
                    r0, r3 = y[0] - 1.5, y[3] - 1.5
                u = np.clip([-150.0 * (r0 - y[0]), -150.0 * (r3 - y[3])], 0, 200)
            st = board.stats()
    finally:
        emu.stop()
    ls = loop.stats()
    wall = time.monotonic() - t_wall
    lat = np.asarray(latencies)
    steps = np.asarray(counter_steps)
    # The device counts every sample it sends (one per SAMPLE / SET_AND_READ reply): a step of
    # more than 1 between two recorded ticks is a reply lost on the line (CRC-rejected) and
    # answered again on a retry, or a tick without a sample.
    gaps = int(np.sum(steps > 1)) if steps.size else 0
    on_line = int(np.sum(steps - 1)) if steps.size else 0
    fig = {
        "device_seconds": ticks * period, "wall_seconds": wall, "speed": args.speed,
        "rate_hz": args.rate, "byte_corrupt": args.corrupt, "timeout_s": timeout,
        "ticks": ticks, "ticks_run": ls.ticks, "missed_periods": ls.missed,
        "overruns": ls.overruns, "lost_samples": lost, "counter_gaps": gaps,
        "replies_lost_on_line": on_line,
        "undetected_errors": undetected, "retries": st.get("retries"),
        "crc_errors": st.get("crc_errors"), "timeouts": st.get("timeouts"),
        "duplicates": st.get("duplicates"), "frames_sent": st.get("frames_sent"),
        "latency_median_ms_wall": float(np.median(lat)) if lat.size else None,
        "latency_p99_ms_wall": float(np.percentile(lat, 99)) if lat.size else None,
        "period_mean_ms": 1e3 * ls.mean_period, "period_std_ms": 1e3 * ls.std_period,
        "jitter_rms_ms": 1e3 * ls.jitter_rms, "jitter_max_ms": 1e3 * ls.jitter_max,
        "problems": problems,
    }
    print(f"soak: {fig['device_seconds']:.0f} s device at {args.rate:g} Hz in {wall:.1f} s wall "
          f"(x{args.speed:g}), byte corruption {100 * args.corrupt:g} %")
    print(f"  loop: {ls.summary()}")
    print(f"  missed periods {ls.missed}, lost samples (ticks without a sample) {lost}, "
          f"undetected errors {undetected}")
    print(f"  counter gaps {gaps} ({on_line} device replies rejected on the line and answered "
          "again on a retry)")
    print(f"  client: retries {fig['retries']}, CRC errors {fig['crc_errors']}, timeouts "
          f"{fig['timeouts']}, duplicates {fig['duplicates']}, frames sent {fig['frames_sent']}")
    if lat.size:
        print(f"  SET_AND_READ (incl. retries, wall): median {fig['latency_median_ms_wall']:.3f} ms,"
              f" p99 {fig['latency_p99_ms_wall']:.3f} ms")
    for p in problems:
        print(f"  ! {p}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(fig, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
