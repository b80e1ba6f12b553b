"""Shared timing helper of the benchmark scripts."""
import time

import numpy as np


def timeit(fn, repeat=5):
    """Best wall time of ``repeat`` calls of ``fn()``, in seconds."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best
