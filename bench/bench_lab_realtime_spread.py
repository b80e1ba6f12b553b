"""Benchmark: the spread of the identified elements over repeated real-time runs of the section-7.1
identification (``make demo``'s lab part), against the emulator's true heating-branch elements.

Run: ``.venv/bin/python bench/bench_lab_realtime_spread.py [--seeds 1-10] [--speed 100]
[--lockstep]`` (about 2 min wall a seed at x100 at a load average of 10-15).

Each seed: a fresh in-process emulator (seed = the seed) at the demo's time factor
(``fracpp.demo.DEMO_SPEED``), not in lockstep (the device clock runs on its own while the host
works, as in ``make demo``), the ambient check and the identification part of
:func:`fracpp.lab.workflow.platform_workflow` (``identify_mimo`` with ``platform_element`` and
:data:`DEFAULT_RELAY`, elements 1200 s apart), the demo's link settings. ``--lockstep`` runs the
same in lockstep for comparison (reproducible, no host timing in it).

Printed per run and element: the errors of K, T (the model's, from the relay points) and alpha
against the true element (``true_elements``), the identified L (the true element has none: the
sensor's filter and read latency show in it), the step fit's T error, and the host timing
seen in the samples: samples whose lease had expired (the outputs were off), late samples
(channel overruns), the longest gap between samples (device s), and the expired samples and
longest gap in the step to the operating point alone (the step K is fitted to). Then per
element the spread over the seeds (min / max of each error) and the runs outside the target:
|K| within 3 %, |T| within 10 %, |alpha| within 0.05.
"""
from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

import fracpp.lab as lab
from fracpp.demo import DEMO_SPEED
from fracpp.identify import identify_mimo
from fracpp.identify.mimo import fopdt_parameters
from fracpp.lab.experiments import ambient_check
from fracpp.lab.workflow import DEFAULT_RELAY, platform_element, true_elements

#: The targets of issue 15 (errors against the true element).
K_TOL, T_TOL, ALPHA_TOL = 3.0, 10.0, 0.05


def seeds_arg(text):
    if "-" in text:
        a, b = (int(x) for x in text.split("-"))
        return list(range(a, b + 1))
    return [int(x) for x in text.split(",")]


def timing(source, step):
    """(expired-lease samples, late samples, longest gap in device s; the same in the step to the
    operating point, its samples ``step``) of a board channel."""
    s = source.samples
    if len(s) < 2:
        return 0, 0, float("nan"), 0, float("nan")
    t = np.array([int(x.device_time_ms) for x in s]) / 1000.0
    lo, hi = step.start, min(step.stop, len(s))
    return (sum(1 for x in s if x.lease_expired), int(source.overruns), float(np.max(np.diff(t))),
            sum(1 for x in s[lo:hi] if x.lease_expired), float(np.max(np.diff(t[lo - 1:hi]))))


def run(seed, speed, lockstep, period=0.5, settle=1200.0):
    opts = dict(DEFAULT_RELAY)
    # platform_element's samples: 2 s at rest, then the step to u0 (precondition s)
    n0 = max(int(round(2.0 / period)), 2)
    step = slice(n0, n0 + int(round(opts["precondition"] / period)))

    def element(source, i, j):
        return platform_element(source, i, j, **opts)

    with tempfile.TemporaryDirectory() as d:
        with lab.connect("emulator", speed=speed, in_process=True, seed=seed, timeout=0.2,
                         retries=5, lockstep=lockstep) as board:
            try:
                ambient_check(board, duration=30.0, period=period)
                ident = identify_mimo(board, experiment=element, inputs=[0, 1], outputs=[0, 3],
                                      dt=period, settle=settle, out=d)
            except lab.PeltierError as err:
                # what each side saw of the link when it broke
                st = board.stats()
                emu = board.emulator.emulator.status()
                err.link = (f"host sent {st['frames_sent']} frames, received {st['frames_received']},"
                            f" {st['retries']} retries, {st['timeouts']} timeouts, p99 latency "
                            f"{st.get('latency_p99_ms', float('nan')):.1f} ms; emulator received "
                            f"{emu['frames_received']} frames at device time "
                            f"{emu['device_time_ms'] / 1000:.1f} s")
                raise
            truth = board.true_model()
    rows = []
    for r in ident.elements:
        for e in r:
            G = true_elements(truth, [e.output], [e.input])[0, 0]
            tp = fopdt_parameters(G)
            tK, tT, ta = tp["K"], tp["T"], tp["alpha"]
            p = e.parameters or {}
            sf = next((x for x in reversed(e.experiments) if hasattr(x, "params")), None)
            sT = float(sf.params["T"]) if sf is not None and sf.success else np.nan
            rows.append(dict(
                name=f"y{e.output + 1}<-u{e.input + 1}", ok=e.success,
                K=100 * (p.get("K", np.nan) / tK - 1), T=100 * (p.get("T", np.nan) / tT - 1),
                alpha=p.get("alpha", np.nan) - ta, L=p.get("L", np.nan),
                sT=100 * (sT / tT - 1), timing=timing(e.source, step)))
    return rows


def outside(row):
    bad = []
    for key, tol in (("K", K_TOL), ("T", T_TOL), ("alpha", ALPHA_TOL)):
        v = row[key]
        if not np.isfinite(v) or abs(v) > tol:
            bad.append(key)
    return bad


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=seeds_arg, default=list(range(1, 11)))
    ap.add_argument("--speed", type=float, default=DEMO_SPEED)
    ap.add_argument("--lockstep", action="store_true")
    args = ap.parse_args()
    mode = "lockstep" if args.lockstep else "real time"
    print(f"identification of the 2x2 platform, {mode} at x{args.speed:g}, seeds {args.seeds}")
    print(f"{'seed':>4} {'element':<9} {'K err':>7} {'T err':>7} {'alpha':>7} {'L (s)':>6} "
          f"{'T step':>7} | {'expired':>7} {'late':>4} {'max gap':>7} | {'in the step':>11} "
          f"{'gap':>6}")
    table, failures = {}, []
    t0 = time.monotonic()
    for seed in args.seeds:
        ts = time.monotonic()
        try:
            rows = run(seed, args.speed, args.lockstep)
        except lab.PeltierError as err:
            # a link that broke (the emulator's thread starved past every retry): a failed run
            print(f"{seed:>4} run ended by {type(err).__name__}: {err} (load average "
                  f"{os.getloadavg()[0]:.1f}; {getattr(err, 'link', '')})", flush=True)
            failures.append(seed)
            continue
        for row in rows:
            table.setdefault(row["name"], []).append((seed, row))
            ex, late, gap, step_ex, step_gap = row["timing"]
            bad = outside(row)
            flag = ("" if row["ok"] else "  FAILED") + (f"  OUTSIDE ({', '.join(bad)})" if bad else "")
            print(f"{seed:>4} {row['name']:<9} {row['K']:>+6.2f}% {row['T']:>+6.2f}% "
                  f"{row['alpha']:>+7.3f} {row['L']:>6.2f} {row['sT']:>+6.1f}% | {ex:>7d} "
                  f"{late:>4d} {gap:>7.2f} | {step_ex:>11d} {step_gap:>6.2f}{flag}", flush=True)
        print(f"     ({time.monotonic() - ts:.0f} s wall, load average "
              f"{os.getloadavg()[0]:.1f})", flush=True)
    print(f"\nspread over {len(args.seeds)} seeds ({mode}, x{args.speed:g}; target |K| <= "
          f"{K_TOL:g} %, |T| <= {T_TOL:g} %, |alpha| <= {ALPHA_TOL:g}):")
    print(f"{'element':<9} {'K err min/max':>16} {'T err min/max':>16} {'alpha min/max':>16} "
          f"{'L min/max (s)':>14}  runs outside")
    n_out = 0
    for name, items in table.items():
        rows = [r for _, r in items]

        def rng(key, fmt):
            v = np.array([r[key] for r in rows], dtype=float)
            v = v[np.isfinite(v)]
            return f"{fmt.format(v.min())}/{fmt.format(v.max())}" if v.size else "failed"

        out = [f"{seed} ({','.join(outside(r))})" for seed, r in items if outside(r)]
        n_out += len(out)
        print(f"{name:<9} {rng('K', '{:+.2f}%'):>16} {rng('T', '{:+.2f}%'):>16} "
              f"{rng('alpha', '{:+.3f}'):>16} {rng('L', '{:.2f}'):>14}  "
              f"{', '.join(out) if out else 'none'}")
    print(f"\n{n_out} element runs outside the target, {len(failures)} runs ended by the link "
          f"{failures if failures else ''} ({time.monotonic() - t0:.0f} s wall)")


if __name__ == "__main__":
    main()
