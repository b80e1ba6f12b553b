"""Benchmark: the section-7.1 identification workflow on the lockstep emulator, seed by seed,
against the emulator's true elements.

Run: ``.venv/bin/python bench/bench_lab_workflow.py [--seeds 1-6] [--quick]``
(about 17 s a seed for the full workflow, 3 s with ``--quick``).

Full (``fracpp demo``'s settings): four elements, y0, y3 <- u1, u2. ``--quick``: the demo test's
reduced workflow, element y0 <- u1 after a 100 s step, seeds 0-7 by default. For every element:
the errors of K, T, alpha against the true heating-branch element (eq. 5.14), and of the relay
points (hysteresis, FO integrator) against the element as the sensor sees it (its filter and
read latency, ``true_model()['sensor']``). The runs are in lockstep, so they repeat exactly.
"""
from __future__ import annotations

import argparse
import pathlib
import tempfile
import time

import numpy as np

import fracpp.lab as lab
from fracpp.lab.workflow import DEFAULT_RELAY, platform_workflow, sensed_response, true_elements


def seeds_arg(text):
    if "-" in text:
        a, b = (int(x) for x in text.split("-"))
        return list(range(a, b + 1))
    return [int(x) for x in text.split(",")]


def run(seed, quick):
    kw = dict(inputs=(0,), outputs=(0,), ambient_duration=10.0, settle=0.0,
              relay=dict(DEFAULT_RELAY, precondition=100.0, t_max=300.0)) if quick else {}
    with tempfile.TemporaryDirectory() as d:
        # the demo test's and the demo's time factors (in lockstep they only scale the clock)
        with lab.connect("emulator", speed=60 if quick else 100, in_process=True, seed=seed,
                         lockstep=True) as board:
            res = platform_workflow(board, pathlib.Path(d), **kw)
            model = board.true_model()
    rows = []
    for r in res.identification.elements:
        for e in r:
            true = model["heating"][0 if e.output == 0 else 1][e.input]
            G = true_elements(model, [e.output], [e.input])[0, 0]
            p = e.parameters or {}
            pts = []
            for x in e.experiments[1:3]:
                g = sensed_response(G, model["sensor"], x.omega)
                pts.append((100 * (abs(x.G) / abs(g) - 1), float(np.degrees(np.angle(x.G / g)))))
            rows.append((f"y{e.output}<-u{e.input + 1}", e.success,
                         100 * (p.get("K", np.nan) / true["gain"] - 1),
                         100 * (p.get("T", np.nan) / true["time_constant"] - 1),
                         p.get("alpha", np.nan) - true["alpha"], pts, "K held" in e.message))
    return res.success, rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=seeds_arg, default=None)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    seeds = args.seeds or (list(range(8)) if args.quick else list(range(1, 7)))
    print(f"{'seed':>4} {'element':<9} {'K err':>7} {'T err':>7} {'alpha':>7} | "
          f"{'hyst |G|':>8} {'arg':>6} | {'FO |G|':>7} {'arg':>6}")
    worst = np.zeros(7)
    t0 = time.monotonic()
    for seed in seeds:
        ok, rows = run(seed, args.quick)
        for name, e_ok, dk, dT, da, pts, held in rows:
            (gh, ah), (gf, af) = pts
            flag = "" if e_ok else "  FAILED"
            flag += "  (fallback refinement, K held)" if held else ""
            print(f"{seed:>4} {name:<9} {dk:>+6.2f}% {dT:>+6.2f}% {da:>+7.3f} | "
                  f"{gh:>+7.2f}% {ah:>+6.2f} | {gf:>+6.2f}% {af:>+6.2f}{flag}")
            worst = np.fmax(worst, np.abs([dk, dT, da, gh, ah, gf, af]))
    print(f"\nworst |error| over {len(seeds)} seeds: K {worst[0]:.2f} %, T {worst[1]:.2f} %, "
          f"alpha {worst[2]:.3f}; hysteresis point {worst[3]:.2f} % / {worst[4]:.2f} deg, "
          f"FO-integrator point {worst[5]:.2f} % / {worst[6]:.2f} deg "
          f"({time.monotonic() - t0:.0f} s)")


if __name__ == "__main__":
    main()
