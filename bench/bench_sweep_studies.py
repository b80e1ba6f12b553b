"""fracpp.sweep's ready studies at scale: the largest study run on this machine.

``robustness``: a flat-phase FO-PI (tune_fopi, omega_c = 0.3 rad/s, 60 deg) on ``--n`` perturbed
plants around 12.8 e^{-s} / (16.7 s^0.5 + 1) (K, T +-30 %, alpha +-15 %, L +-50 %, uniform), each
loop analysed exactly (Nyquist count, margins, set-point step by de Hoog's inversion) on a
LocalCluster of ``--workers`` worker processes (the loop analysis holds the GIL); prints the wall time, cases/s and the table's
summary (stable share, quantiles of overshoot, IAE, settling time and phase margin). With
``--checkpoint`` the finished chunks go to that folder (an interrupted run resumes). Figures go to
out/ (``--plot``). Run from the repository root:

    .venv/bin/python bench/bench_sweep_studies.py               # n = 2000 on 2 workers
    .venv/bin/python bench/bench_sweep_studies.py --n 200 --plot
"""
import argparse
import os
import time

import numpy as np

import fracpp
import fracpp.sweep
from fracpp.control import tune_fopi

PLANT = {"K": 12.8, "T": 16.7, "alpha": 0.5, "L": 1.0}
PERTURBATIONS = {"K": 0.3, "T": 0.3, "alpha": 0.15, "L": 0.5}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2000, help="perturbed plants")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=25)
    ap.add_argument("--seed", type=int, default=20261218)
    ap.add_argument("--checkpoint", default=None, help="checkpoint folder")
    ap.add_argument("--plot", action="store_true", help="write out/sweep_robustness.png")
    args = ap.parse_args()
    G = fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)")
    tuned = tune_fopi(G, omega_c=0.3, phase_margin=60.0)
    C = tuned.controller
    with fracpp.sweep.local_cluster(n_workers=args.workers, threads_per_worker=1, processes=True) as client:
        w0, c0 = time.perf_counter(), time.process_time()
        study = fracpp.sweep.robustness(C, PLANT, PERTURBATIONS, n=args.n, seed=args.seed, client=client,
                                        chunk=args.chunk, checkpoint=args.checkpoint, progress=False)
        wall = time.perf_counter() - w0
        client_cpu = (time.process_time() - c0) / wall
    df = study.table
    ok = df["ok"].to_numpy(dtype=bool)
    stable = ok & df["stable"].fillna(False).to_numpy(dtype=bool)
    print(f"fracpp.sweep.robustness: {args.n} perturbed plants of {PLANT} ({PERTURBATIONS}, uniform), "
          f"controller {C!r}")
    print(f"{args.workers} worker processes, chunk {args.chunk}: {wall:.1f} s wall, {args.n / wall:.2f} cases/s "
          f"(client cpu/wall {client_cpu:.2f}); {study.sweep.computed} chunks computed, {study.sweep.loaded} read "
          f"from a checkpoint")
    print(f"valid plants {ok.sum()}, failed {(~ok).sum()}, stable loops {stable.sum()} "
          f"({100 * stable.sum() / max(1, ok.sum()):.1f} %), step figures available {df['iae'].notna().sum()}")
    print(f"{'figure':>16} {'nominal':>9} {'min':>9} {'5 %':>9} {'median':>9} {'95 %':>9} {'max':>9}")
    for name in ("overshoot", "iae", "settling_time", "phase_margin", "ms"):
        v = df.loc[stable, name].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        q = np.quantile(v, [0.0, 0.05, 0.5, 0.95, 1.0]) if v.size else [np.nan] * 5
        print(f"{name:>16} {study.nominal[name]:>9.3f} " + " ".join(f"{x:>9.3f}" for x in q))
    if args.plot:
        os.makedirs("out", exist_ok=True)
        study.plot().savefig("out/sweep_robustness.png", dpi=120)
        print("figure: out/sweep_robustness.png")


if __name__ == "__main__":
    main()
