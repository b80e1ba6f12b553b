"""fracpp.sweep.map: speed-up of 2 thread workers over 1 on a C++-bound study.

The study maps the Mittag-Leffler function E_{alpha,beta}(-x) (fracpp.mittag_leffler, computed in
C++ without the GIL) over an (alpha, beta) grid, each case on a vector of ``--points`` arguments,
returning its mean and its value at the largest argument. Each cluster (threads, 1 thread per
worker) is started once and timed over ``--repeat`` sweeps (best time); ``cpu/wall`` is this
process's CPU time over the wall time of those sweeps, the parallelism actually obtained (at most 1
if the GIL were held), which other load on the machine does not inflate. The same cases on plain
threads (concurrent.futures, no Dask) give the machine's own ceiling. Also checks that both runs
give bit-identical tables. Run from the repository root:

    .venv/bin/python bench/bench_sweep.py            # 16 x 16 = 256 cases of 20,000 points
    .venv/bin/python bench/bench_sweep.py --quick    # 8 x 8 cases
"""
import argparse
import os
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import fracpp
import fracpp.sweep

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _timing import timeit  # noqa: E402


def gil_share(x):
    """Share of its idle rate that a pure-Python thread keeps during one mittag_leffler call on
    ``x``: about 0 if the call held the GIL, about 1 on a free second core."""
    count, stop = [0], [False]

    def spin():
        while not stop[0]:
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    time.sleep(0.1)
    c0, w0 = count[0], time.perf_counter()
    fracpp.mittag_leffler(-x, 0.7, 1.2)
    wall, c1 = time.perf_counter() - w0, count[0]
    time.sleep(wall)
    c2 = count[0]
    stop[0] = True
    t.join()
    return (c1 - c0) / max(1, c2 - c1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="8 x 8 cases")
    ap.add_argument("--points", type=int, default=20000, help="arguments per case")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    n_axis = 8 if args.quick else 16
    x = np.linspace(0.0, 30.0, args.points)

    def case(alpha, beta):
        e = fracpp.mittag_leffler(-x, alpha, beta)
        return {"mean": float(e.mean()), "last": float(e[-1])}

    grid = {"alpha": np.linspace(0.3, 1.9, n_axis), "beta": np.linspace(0.5, 2.0, n_axis)}
    n = n_axis * n_axis
    times, cpu, tables, raw = {}, {}, {}, {}
    cases = fracpp.sweep.cases_of(grid)
    for workers in (1, 2):
        with fracpp.sweep.local_cluster(n_workers=workers, threads_per_worker=1, dashboard_address=":0") as client:
            run = lambda: fracpp.sweep.map(case, grid, client=client, chunk=4, progress=False)  # noqa: E731
            tables[workers] = run().table
            w0, c0 = time.perf_counter(), time.process_time()
            times[workers] = timeit(run, repeat=args.repeat)
            cpu[workers] = (time.process_time() - c0) / (time.perf_counter() - w0)
        with ThreadPoolExecutor(workers) as pool:
            raw[workers] = timeit(lambda: list(pool.map(lambda c: case(**c), cases)), repeat=args.repeat)
    assert tables[1].equals(tables[2]) and tables[1]["ok"].all()
    print(f"fracpp.sweep.map, {n} cases x {args.points} Mittag-Leffler points, chunk 4, threads "
          f"(os.cpu_count() = {os.cpu_count()})")
    print(f"{'workers':>8} {'time [s]':>10} {'cases/s':>9} {'speed-up':>9} {'cpu/wall':>9} "
          f"{'threads [s]':>12} {'speed-up':>9}")
    for w in (1, 2):
        print(f"{w:>8} {times[w]:>10.3f} {n / times[w]:>9.1f} {times[1] / times[w]:>9.2f} {cpu[w]:>9.2f} "
              f"{raw[w]:>12.3f} {raw[1] / raw[w]:>9.2f}")
    print(f"GIL: a Python thread keeps {gil_share(np.tile(x, 20)):.2f} of its idle rate during a C++ call")
    print(f"tables of 1 and 2 workers bit-identical: {tables[1].equals(tables[2])}")


if __name__ == "__main__":
    main()
