"""Benchmark: the whole section-7.1 workflow of ``make demo`` repeated on fresh emulators, and
the spread of what it delivers: the identified elements against the emulator's true ones, the
validation fit, and each controller's closed-loop IAE, deadline misses and the verdict.

Run: ``.venv/bin/python bench/bench_lab_workflow_spread.py [--seeds 1-10] [--lockstep]``
(about 4-5 min of wall time a seed in real time on this 2-core machine).

Each seed runs :func:`fracpp.demo.run_lab_demo` (seed ``seed`` for the identification's
emulator at ``DEMO_SPEED``, ``seed + 1`` for the closed loop's at ``DEMO_CONTROL_SPEED``): the
same code, settings and time factors as ``make demo``, in real time unless ``--lockstep``. The
report of each run is written under ``--out`` (default: a temporary folder). Printed per run:
K, T, alpha errors of each element against the true element (T and alpha of the model, from
the relay points), the validation fit per output, the total IAE of each controller, its
deadline misses, the winner and the wall time; then the spread over the seeds and the runs
outside issue 15's targets (|K| within 3 %, |T| within 10 %, |alpha| within 0.05).
"""
from __future__ import annotations

import argparse
import contextlib
import io
import os
import pathlib
import tempfile
import time

import numpy as np

from bench_lab_realtime_spread import ALPHA_TOL, K_TOL, T_TOL, outside, seeds_arg
from fracpp.demo import run_lab_demo
from fracpp.identify.mimo import fopdt_parameters
from fracpp.lab.closed_loop import winner


def element_rows(res):
    """K, T (%) and alpha errors of the identified elements against the true ones."""
    ident, truth = res.identification, res.true_model
    rows = []
    for a, row in enumerate(ident.elements):
        for b, e in enumerate(row):
            tp = fopdt_parameters(truth[a, b])
            p = e.parameters or {}
            rows.append(dict(name=f"y{e.output + 1}<-u{e.input + 1}", ok=e.success,
                             K=100 * (p.get("K", np.nan) / tp["K"] - 1),
                             T=100 * (p.get("T", np.nan) / tp["T"] - 1),
                             alpha=p.get("alpha", np.nan) - tp["alpha"]))
    return rows


def run(seed, lockstep, out):
    buf = io.StringIO()
    t0 = time.monotonic()
    with contextlib.redirect_stdout(buf):
        res = run_lab_demo(out, lockstep=lockstep, seed=seed, result=True)
    wall = time.monotonic() - t0
    runs = res.runs.runs if res.runs is not None else []
    key, text = winner(runs) if runs else (None, "no closed-loop runs")
    fit = res.validation.fit if res.validation is not None else np.full(2, np.nan)
    return dict(success=res.success, message=res.message, elements=element_rows(res),
                outputs=[f"y{k + 1}" for k in res.identification.outputs],
                fit=np.asarray(fit, dtype=float),
                iae={r.key: float(np.sum(r.iae)) for r in runs},
                missed={r.key: int(r.missed) for r in runs}, winner=key, verdict=text,
                wall=wall, lab_wall=res.wall_seconds, device=res.device_seconds)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=seeds_arg, default=list(range(1, 11)))
    ap.add_argument("--lockstep", action="store_true")
    ap.add_argument("--out", default=None, help="folder for the runs' reports (default: temporary)")
    args = ap.parse_args()
    mode = "lockstep" if args.lockstep else "real time"
    print(f"make demo's lab workflow, {mode}, seeds {args.seeds}", flush=True)
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        base = pathlib.Path(args.out or tmp)
        failures = []
        for seed in args.seeds:
            try:
                r = run(seed, args.lockstep, base / f"seed{seed}")
            except Exception as err:  # a run that broke (the link, say): counted, not fatal
                print(f"seed {seed}: run ended by {type(err).__name__}: {err} (load average "
                      f"{os.getloadavg()[0]:.1f})", flush=True)
                failures.append(seed)
                continue
            results[seed] = r
            elems = "  ".join(f"{e['name']} {e['K']:+.2f}% {e['T']:+.1f}% {e['alpha']:+.3f}"
                              + ("*" if outside(e) else "") for e in r["elements"])
            iae = ", ".join(f"{k} {v:.1f}" for k, v in r["iae"].items())
            missed = sum(r["missed"].values())
            print(f"seed {seed}: {'ok' if r['success'] else 'INCOMPLETE: ' + r['message']}; "
                  f"lab {r['lab_wall']:.0f} s wall for {r['device']:.0f} device s (load average "
                  f"{os.getloadavg()[0]:.1f})\n  K/T/alpha errors: {elems}\n  validation fit "
                  f"{', '.join(f'{v:.1f} %' for v in r['fit'])}; IAE {iae}; deadline misses "
                  f"{missed}; winner {r['winner']}", flush=True)
    print(f"\nspread over {len(results)} runs ({mode}; target |K| <= {K_TOL:g} %, |T| <= "
          f"{T_TOL:g} %, |alpha| <= {ALPHA_TOL:g}; * outside):")
    print(f"{'element':<9} {'K err min/max':>16} {'T err min/max':>16} {'alpha min/max':>16}  "
          "runs outside")
    names = [e["name"] for e in next(iter(results.values()))["elements"]] if results else []
    n_out = 0
    for i, name in enumerate(names):
        rows = [(s, r["elements"][i]) for s, r in results.items() if len(r["elements"]) > i]

        def rng(key, fmt):
            v = np.array([e[key] for _, e in rows], dtype=float)
            v = v[np.isfinite(v)]
            return f"{fmt.format(v.min())}/{fmt.format(v.max())}" if v.size else "failed"

        bad = [f"{s} ({','.join(outside(e))})" for s, e in rows if outside(e)]
        n_out += len(bad)
        print(f"{name:<9} {rng('K', '{:+.2f}%'):>16} {rng('T', '{:+.2f}%'):>16} "
              f"{rng('alpha', '{:+.3f}'):>16}  {', '.join(bad) if bad else 'none'}")
    fits = np.array([r["fit"] for r in results.values()])
    if fits.size:
        labels = next(iter(results.values()))["outputs"]
        print("validation fit min/max: " + ", ".join(
            f"{labels[k]} {np.nanmin(fits[:, k]):.1f}/{np.nanmax(fits[:, k]):.1f} %"
            for k in range(fits.shape[1])))
    keys = sorted({k for r in results.values() for k in r["iae"]})
    for k in keys:
        v = np.array([r["iae"].get(k, np.nan) for r in results.values()])
        m = sum(r["missed"].get(k, 0) for r in results.values())
        print(f"total IAE {k:<5} min/median/max {np.nanmin(v):.1f}/{np.nanmedian(v):.1f}/"
              f"{np.nanmax(v):.1f} degC s, deadline misses {m}")
    wins = [r["winner"] for r in results.values()]
    print("winners: " + ", ".join(f"{w} {wins.count(w)}" for w in sorted(set(map(str, wins)))))
    walls = [r["lab_wall"] for r in results.values()]
    print(f"{n_out} element runs outside the target; {sum(not r['success'] for r in results.values())}"
          f" incomplete runs; {len(failures)} runs ended by an exception {failures or ''}; lab "
          f"wall time {min(walls, default=0):.0f}-{max(walls, default=0):.0f} s")


if __name__ == "__main__":
    main()
