"""Benchmark: the Peltier link over the emulator's pseudo-terminal.

Run: ``.venv/bin/python bench/bench_peltier.py [--n 3000] [--soak-minutes 10 --soak-speed 20]``
(about half a minute without the soak).

1. SET_AND_READ round-trip latency at full rate against ``fracpp-peltier-emu`` (a separate
   process, real time): median, p99 and histogram (the client's C++ clock, send to reply), the
   Python-side time per call, throughput in round trips per second. Target: median <= 2 ms.
2. The same under 1 % injected byte corruption (both directions): retries, CRC/framing errors
   detected, failed calls, and plausibility of every accepted sample (none may be corrupted).
3. Optional soak: a 20 Hz loop (period 50 ms of device time) for --soak-minutes of device time at
   --soak-speed x real time under 1 % corruption: missed periods, lost samples, errors.
"""
from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import sysconfig
import time

import numpy as np

from fracpp._core import PeltierClient, PeltierError


def start_emulator(*args):
    script = os.path.join(sysconfig.get_path("scripts"), "fracpp-peltier-emu")
    cmd = [script] if os.path.exists(script) else [sys.executable, "-m", "fracpp.lab.emulator"]
    proc = subprocess.Popen(cmd + list(args), stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                            text=True)
    line = proc.stdout.readline()
    if not line.startswith("PTY "):
        proc.kill()
        raise RuntimeError(f"emulator did not start: {line!r}")
    return proc, line.split(" ", 1)[1].strip()


def stop_emulator(proc):
    proc.stdin.close()
    proc.wait(timeout=20)


def histogram_table(stats):
    edges, counts = stats["latency_histogram"]["edges_ms"], stats["latency_histogram"]["counts"]
    rows = []
    for lo, hi, c in zip(edges[:-1], edges[1:], counts):
        if c:
            rows.append(f"    [{lo:7.2f}, {hi:7.2f}) ms  {c:7d}")
    return "\n".join(rows)


def plausible(s):
    """Every sensor read so far (flag ok) near ambient, outputs in range, no fault."""
    ok = np.array([f & 1 for f in s.sensor_flags], dtype=bool)
    return (np.all(np.abs(s.object_c[ok] - 22.0) < 30.0) and abs(s.applied[0]) <= 255
            and abs(s.applied[1]) <= 255 and s.fault_bits == 0)


def run_round_trips(path, n, timeout, retries):
    c = PeltierClient(path, timeout=timeout, retries=retries)
    c.arm()
    per_call, failures, implausible = [], 0, 0
    last_counter = -1
    t_all = time.perf_counter()
    for i in range(n):
        u = 40 if (i // 50) % 2 else -40
        t0 = time.perf_counter()
        try:
            s = c.set_and_read(u, -u, 1000)
        except PeltierError:
            failures += 1
            continue
        per_call.append((time.perf_counter() - t0) * 1e3)
        if not plausible(s) or s.counter < last_counter:
            implausible += 1
        last_counter = s.counter
    wall = time.perf_counter() - t_all
    c.set_out(0, 0, 100)
    c.disarm()
    stats = c.stats()
    c.close()
    return stats, per_call, failures, implausible, wall


def report(title, n, stats, per_call, failures, implausible, wall):
    print(f"\n{title}")
    print(f"  round trips: {n}, failed calls: {failures}, implausible samples accepted: {implausible}")
    print(f"  latency (client, send->reply): median {stats['latency_median_ms']:.3f} ms, "
          f"p99 {stats['latency_p99_ms']:.3f} ms")
    if per_call:
        print(f"  per call from Python: median {statistics.median(per_call):.3f} ms, "
              f"p99 {np.percentile(per_call, 99):.3f} ms")
    print(f"  throughput: {n / wall:.0f} round trips/s")
    print(f"  frames sent {stats['frames_sent']}, received {stats['frames_received']}, "
          f"retries {stats['retries']}, timeouts {stats['timeouts']}, CRC errors {stats['crc_errors']}, "
          f"framing errors {stats['decode_errors']}, duplicates {stats['duplicates']}")
    print("  histogram:\n" + histogram_table(stats))


def soak(minutes, speed):
    proc, path = start_emulator("--speed", str(speed), "--fault", "byte_corrupt=0.01", "--seed", "11")
    try:
        # Retries must fit a period: 16 attempts of period / 16 each (a damaged reply is resent
        # at once; only a damaged request waits out its attempt).
        c = PeltierClient(path, timeout=0.05 / speed / 16, retries=15)
        c.arm()
        period_wall = 0.05 / speed
        n = int(minutes * 60 / 0.05)
        missed = lost = errors = late_start = slow_call = 0
        prev_time = None
        next_t = time.perf_counter()
        for k in range(n):
            start = time.perf_counter()
            if start - next_t > period_wall / 2:
                late_start += 1  # the host woke late (scheduler), before any link trouble
            next_t += period_wall
            try:
                s = c.set_and_read(30 if (k // 200) % 2 else -30, 0, 500)
                if time.perf_counter() - start > period_wall / 2:
                    slow_call += 1
                if prev_time is not None and s.device_time_ms - prev_time > 75:
                    missed += 1
                prev_time = s.device_time_ms
                if not plausible(s):
                    errors += 1
            except PeltierError:
                lost += 1
            delay = next_t - time.perf_counter()
            if delay > 0:
                time.sleep(delay)
        st = c.stats()
        c.close()
    finally:
        stop_emulator(proc)
    print(f"\nSoak: 20 Hz for {minutes} device minutes at {speed}x under 1 % corruption: "
          f"{n} periods, missed periods {missed} (host woke late {late_start}, call over half a "
          f"period {slow_call}), lost samples {lost}, implausible {errors}, "
          f"retries {st['retries']}, CRC errors {st['crc_errors']}, median {st['latency_median_ms']:.3f} ms")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=3000)
    p.add_argument("--soak-minutes", type=float, default=0.0)
    p.add_argument("--soak-speed", type=float, default=5.0)
    args = p.parse_args()

    proc, path = start_emulator("--seed", "1")
    try:
        res = run_round_trips(path, args.n, timeout=0.05, retries=3)
    finally:
        stop_emulator(proc)
    report("SET_AND_READ over the emulator's pty (clean line, real time)", args.n, *res)
    print("  target: median <= 2 ms ->", "met" if res[0]["latency_median_ms"] <= 2.0 else "NOT met")

    proc, path = start_emulator("--seed", "2", "--fault", "byte_corrupt=0.01")
    try:
        res = run_round_trips(path, args.n, timeout=0.01, retries=12)
    finally:
        stop_emulator(proc)
    report("SET_AND_READ under 1 % byte corruption (both directions)", args.n, *res)

    if args.soak_minutes > 0:
        soak(args.soak_minutes, args.soak_speed)


if __name__ == "__main__":
    main()
