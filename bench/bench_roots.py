"""Benchmark: the one first-sheet root finder (fracpp.first_sheet_roots) behind poles(),
stability(), the inverse Laplace transform and the state-space poles.

1. A commensurate order with a huge degree (issue 11): poles(1/(s^0.999 + s^0.001 + 1)) and
   poles(1/(s^1.999 + 0.5 s^0.999 + 1)), lambda = 1000, through the search path (the default
   above fracpp._core.COMPANION_MAX_DEGREE) next to the companion matrix of degree 1000 / 1999
   that poles() used before (forced here with max_degree), in one run.
2. Everyday cases through the companion matrix: table 2.2 (degree 26) and s^1.5 + 1, and an
   irrational order through the search.

Run: ``.venv/bin/python bench/bench_roots.py [--quick]`` (--quick skips the degree-1999 companion).
"""
from __future__ import annotations

import sys

import numpy as np

import fracpp
from _timing import timeit


def main():
    quick = "--quick" in sys.argv
    print("huge commensurate degree (lambda = 1000)")
    print(f"{'polynomial':36s} {'path':10s} {'time [s]':>10s}  first-sheet roots")
    cases = [([1, 1, 1], [0.999, 0.001, 0], "s^0.999 + s^0.001 + 1", 1000),
             ([1, 0.5, 1], [1.999, 0.999, 0], "s^1.999 + 0.5 s^0.999 + 1", 1999)]
    for c, e, text, degree in cases:
        t = timeit(lambda: fracpp.first_sheet_roots(c, e), repeat=3)
        r = fracpp.first_sheet_roots(c, e)
        print(f"{text:36s} {r.method.name:10s} {t:10.4f}  {np.round(r.first_sheet(), 6)}")
        if quick and degree > 1000:
            continue
        t = timeit(lambda: fracpp.first_sheet_roots(c, e, max_degree=degree), repeat=1)
        r = fracpp.first_sheet_roots(c, e, max_degree=degree)
        print(f"{text:36s} {r.method.name:10s} {t:10.4f}  {np.round(r.first_sheet(), 6)}")
    print("\neveryday cases")
    for c, e, text in [([1, 1, 1], [2.6, 1.3, 0], "s^2.6 + s^1.3 + 1 (table 2.2)"),
                       ([1, 1], [1.5, 0], "s^1.5 + 1"),
                       ([1, 3, 1], [np.sqrt(5), np.sqrt(2), 0], "s^sqrt5 + 3 s^sqrt2 + 1")]:
        t = timeit(lambda: fracpp.first_sheet_roots(c, e), repeat=20)
        r = fracpp.first_sheet_roots(c, e)
        print(f"{text:36s} {r.method.name:10s} {t * 1e3:8.3f} ms  max residual {r.max_error:.1e}")


if __name__ == "__main__":
    main()
