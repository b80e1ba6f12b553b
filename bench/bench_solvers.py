"""Benchmark: fracpp's FODE solvers (solve_fode, solve_linear_fode, solve_multiterm).

Run: ``.venv/bin/python bench/bench_solvers.py`` (PyPI ``pycaputo`` and ``mpmath`` optional;
``--quick`` skips N = 1e6).

1. Error at T versus dt for every method on the reference problems (Python right-hand
   sides), with the observed order log2(e(dt) / e(dt/2)) and the time; PyPI pycaputo's PECE and
   implicit trapezoidal on the same problems (errors compared at pycaputo's last step).
2. The linear pseudo state-space example (dissertation eq. 2.95, unit step): fracpp's
   all-C++ fast path against a first-order Grünwald-Letnikov scheme (the discretisation of the
   tools the dissertation surveys), versus the matrix Mittag-Leffler series.
3. Time growth with N = 1e4, 1e5, 1e6 steps on the C++ side (nested FFT histories), with the
   ratio time(1e6) / time(1e5) (N log^2 N gives about 14; N^2 would give 100); pycaputo's
   growth for comparison.
"""
from __future__ import annotations

import math
import os
import sys
import time

import numpy as np

import fracpp

try:
    import mpmath
except ImportError:  # pragma: no cover
    mpmath = None
try:
    from pycaputo.controller import make_fixed_controller
    from pycaputo.derivatives import CaputoDerivative
    from pycaputo.events import StepCompleted
    from pycaputo.fode import caputo as pc_caputo
    from pycaputo.stepping import evolve as pc_evolve
except ImportError:  # pragma: no cover
    pc_caputo = None

QUICK = "--quick" in sys.argv
METHODS = ["pi-pc", "pi-trapezoidal", "flmm2", "flmm2-trapezoidal"]


def ml(alpha, beta, z, dps=60, terms=700):
    with mpmath.workdps(dps):
        z = mpmath.mpf(z)
        return float(mpmath.fsum(z ** k / mpmath.gamma(alpha * k + beta) for k in range(terms)))


A_DFF = 0.5


def dff_rhs(t, y):
    a = A_DFF
    return (40320 / math.gamma(9 - a) * t ** (8 - a)
            - 3 * math.gamma(5 + a / 2) / math.gamma(5 - a / 2) * t ** (4 - a / 2)
            + 9 / 4 * math.gamma(a + 1) + (1.5 * t ** (a / 2) - t ** 4) ** 3
            - np.abs(y) ** 1.5)


def xue_bai(t, y):
    p = max(0.0, (y[1] - 0.5) * (y[2] - 0.3))
    return np.array([(p ** (1 / 6) + math.sqrt(t)) / math.sqrt(math.pi),
                     math.gamma(2.2) * (y[0] - 1.0),
                     math.gamma(2.8) / math.gamma(2.2) * (y[1] - 0.5)])


def relax_exact(t):
    return ml(0.8, 1.0, -10 * t ** 0.8) if t > 0 else 1.0


PROBLEMS = [
    # name, fun, jac, y0, alpha, T, exact(t) -> array
    ("D^0.8 y = -10 y", lambda t, y: -10.0 * y, lambda t, y: np.array([[-10.0]]), [1.0], 0.8,
     1.0, lambda t: np.array([relax_exact(t) if t != 1.0 else 0.024902819761976537])),
    ("D^1.8 y = 1 - y", lambda t, y: 1.0 - y, lambda t, y: np.array([[-1.0]]), [[0.0, 0.0]],
     1.8, 5.0, lambda t: np.array([0.90947621519843272 if t == 5.0 else
                                    t ** 1.8 * ml(1.8, 2.8, -t ** 1.8)])),
    ("Diethelm-Ford-Freed a=0.5", dff_rhs, None, [0.0], A_DFF, 1.0,
     lambda t: np.array([t ** 8 - 3 * t ** (4 + A_DFF / 2) + 9 / 4 * t ** A_DFF])),
    ("Xue-Bai multi-order", xue_bai, None, [1.0, 0.5, 0.3], [0.5, 0.2, 0.6], 1.0,
     lambda t: np.array([t + 1, t ** 1.2 + 0.5, t ** 1.8 + 0.3])),
]


def forward_difference_jacobian(fun):
    """df/dy by forward differences: pycaputo 0.10.3's implicit methods need a Jacobian (without
    one they pass method=None to scipy.optimize.root, which fails with AttributeError)."""
    def jac(t, y):
        y = np.atleast_1d(np.asarray(y, dtype=float))
        f0 = np.atleast_1d(np.asarray(fun(t, y), dtype=float))
        out = np.empty((f0.size, y.size))
        for j in range(y.size):
            d = 1.5e-8 * max(1.0, abs(y[j]))
            yp = y.copy()
            yp[j] += d
            out[:, j] = (np.atleast_1d(np.asarray(fun(t, yp), dtype=float)) - f0) / d
        return out
    return jac


def pycaputo_left_out(kind, y0):
    """Why a pycaputo run is not made, or None. pycaputo 0.10.3's shape check of the initial
    conditions (stepping.py: ``shape = self.y0[0]``, the values instead of their shape) rejects
    the (y(0), y'(0)) of an order above 1 in its implicit Trapezoidal method, unless y(0) happens
    to equal the number of states."""
    if kind == "Trapezoidal" and np.asarray(y0, dtype=float).ndim == 2:
        return "peer bug: y0 check"
    return None


def pycaputo_solve(kind, fun, jac, y0, alpha, T, dt):
    y0 = np.atleast_1d(np.asarray(y0, dtype=float))
    alphas = np.atleast_1d(alpha) * np.ones(y0.shape[0] if y0.ndim == 2 else y0.size)
    ds = tuple(CaputoDerivative(float(a)) for a in alphas)
    y0s = (y0[:, 0], y0[:, 1]) if y0.ndim == 2 else (y0,)
    ctrl = make_fixed_controller(dt, tstart=0.0, tfinal=T)
    src = (lambda t, y: np.atleast_1d(np.asarray(fun(t, y), dtype=float)))
    if kind == "PECE":
        m = pc_caputo.PECE(ds=ds, control=ctrl, source=src, y0=y0s, corrector_iterations=1)
    else:
        sj = forward_difference_jacobian(fun) if jac is None else (lambda t, y: np.atleast_2d(jac(t, y)))
        m = pc_caputo.Trapezoidal(ds=ds, control=ctrl, source=src, source_jac=sj, y0=y0s)
    last = None
    for ev in pc_evolve(m):
        if isinstance(ev, StepCompleted):
            last = ev
    return float(last.t), np.asarray(last.y, dtype=float).ravel()


def section_errors():
    print("\n1. Error at T versus dt (max over states), observed order, time [s]")
    dts = [1 / 32, 1 / 64, 1 / 128, 1 / 256, 1 / 512]
    for name, fun, jac, y0, alpha, T, exact in PROBLEMS:
        print(f"\n  {name}, T = {T}")
        print(f"  {'method':<26}" + "".join(f"{'dt=1/%d' % round(1 / d):>24}" for d in dts))
        ref_T = exact(T)
        for method in METHODS:
            cells, prev = [], None
            for dt in dts:
                t0 = time.perf_counter()
                r = fracpp.solve_fode(fun, (0.0, T), y0, alpha, dt, method=method, jac=jac)
                el = time.perf_counter() - t0
                err = np.max(np.abs(r.y[:, -1] - ref_T)) if r.success else np.nan
                order = "" if prev is None else f"p={math.log2(prev / err):.2f}"
                cells.append(f"{err:8.2e} {order:>6} {el:6.3f}s")
                prev = err
            print(f"  {'fracpp ' + method:<26}" + "".join(f"{c:>24}" for c in cells))
        if pc_caputo is None:
            continue
        for kind in ("PECE", "Trapezoidal"):
            cells, prev = [], None
            for dt in dts:
                if kind == "Trapezoidal" and dt < 1 / 128:
                    cells.append("(slow, skipped)")
                    continue
                why = pycaputo_left_out(kind, y0)
                if why is not None:
                    cells.append(f"({why})")
                    continue
                t0 = time.perf_counter()
                try:
                    tl, yl = pycaputo_solve(kind, fun, jac, y0, alpha, T, dt)
                    err = np.max(np.abs(yl - exact(tl)))
                except Exception as exc:  # noqa: BLE001 - report and continue
                    cells.append(f"fails: {type(exc).__name__}")
                    continue
                el = time.perf_counter() - t0
                order = "" if prev is None else f"p={math.log2(prev / err):.2f}"
                cells.append(f"{err:8.2e} {order:>6} {el:6.3f}s")
                prev = err
            print(f"  {'pycaputo ' + kind:<26}" + "".join(f"{c:>24}" for c in cells))
    print("  (pycaputo's errors are at its last reported step t_N, compared with the exact "
          "solution there; its Trapezoidal gets a forward-difference Jacobian where the problem "
          "has none, and is left out on D^1.8 y = 1 - y, whose y0 = (0, 0) pycaputo 0.10.3's "
          "initial-condition check rejects: it compares the shape with the values; on Xue-Bai, whose "
          "p^(1/6) has no derivative at t = 0, its implicit solve fails its own residual check, "
          "AssertionError)")


A295 = np.array([[0.0, 1.0], [-0.1, -0.2]])
B295 = np.array([[0.0], [1.0]])
C295 = np.array([[0.1, 0.3]])


def step_295_exact(t, alpha=0.7):
    with mpmath.workdps(40):
        A = mpmath.matrix(A295.tolist())
        term = mpmath.matrix(B295.tolist())
        x = mpmath.matrix(2, 1)
        for k in range(300):
            e = alpha * (k + 1)
            x += term * (mpmath.mpf(t) ** e / mpmath.gamma(e + 1))
            term = A * term
        return float((mpmath.matrix(C295.tolist()) * x)[0])


def gl_first_order(alpha, dt, n):
    """Implicit first-order Grünwald-Letnikov scheme for the step response (x0 = 0):
    dt^-alpha sum_j g_j x_{n-j} = A x_n + B; O(N^2) history as in the surveyed tools."""
    g = np.empty(n)
    g[0] = 1.0
    for j in range(1, n):
        g[j] = g[j - 1] * (1 - (alpha + 1) / j)
    x = np.zeros((n, 2))
    h = dt ** -alpha
    lu = np.linalg.inv(h * np.eye(2) - A295)
    for k in range(1, n):
        hist = g[1:k + 1][::-1] @ x[:k]
        x[k] = lu @ (B295[:, 0] - h * hist)
    return x @ C295[0]


def section_linear():
    print("\n2. Linear pseudo state space (dissertation eq. 2.95), unit step, error at t = 10")
    exact = step_295_exact(10.0)
    ml_exact = fracpp.linear_fode_exact(A295, B295, C295, [[0.0]], 0.7, [0.0, 10.0], u=1.0).y[0, -1]
    print(f"  reference (mpmath series) y(10) = {exact:.15f}; fracpp.linear_fode_exact "
          f"(matrix Mittag-Leffler) differs by {abs(ml_exact - exact):.1e}")
    dts = [0.1, 0.05, 0.025, 0.0125]
    print(f"  {'method':<26}" + "".join(f"{'dt=%g' % d:>22}" for d in dts))
    rows = [(f"fracpp {m}", m) for m in ("pi-trapezoidal", "flmm2", "pi-pc")]
    rows.append(("first-order G-L (numpy)", None))
    for label, method in rows:
        cells, prev = [], None
        for dt in dts:
            n = int(round(10 / dt)) + 1
            t = np.linspace(0, 10, n)
            t0 = time.perf_counter()
            if method is None:
                y = gl_first_order(0.7, dt, n)[-1]
            else:
                y = fracpp.solve_linear_fode(A295, B295, C295, [[0.0]], 0.7, t, u=1.0,
                                             method=method).y[0, -1]
            el = time.perf_counter() - t0
            err = abs(y - exact)
            order = "" if prev is None else f"p={math.log2(prev / err):.2f}"
            cells.append(f"{err:9.2e} {order:>6} {el * 1e3:5.1f}ms")
            prev = err
        print(f"  {label:<26}" + "".join(f"{c:>22}" for c in cells))


def best_time(fn, repeat=1, clock=time.perf_counter):
    best = np.inf
    for _ in range(repeat):
        t0 = clock()
        fn()
        best = min(best, clock() - t0)
    return best


def section_growth():
    sizes = [10 ** 4, 10 ** 5] + ([] if QUICK else [10 ** 6])
    print("\n3. CPU time [s] (best of 3) versus N steps (C++ side, solve_linear_fode on "
          "D^0.8 x = -10 x and on the 2-state eq. 2.95 model)")
    print(f"  (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores: under load the 1e6 runs "
          "lose cache and the ratio rises)")
    print(f"  {'method':<32}" + "".join(f"{'N=%.0e' % n:>10}" for n in sizes) + "  ratio 1e6/1e5")
    for label, mats, alpha in (("1 state", ([[-10.0]], [[0.0]], [[1.0]], [[0.0]]), 0.8),
                               ("2 states", (A295, B295, C295, [[0.0]]), 0.7)):
        for method in ("pi-trapezoidal", "flmm2", "pi-pc"):
            ts = []
            for n in sizes:
                t = np.linspace(0, 10, n + 1)
                ts.append(best_time(lambda: fracpp.solve_linear_fode(
                    *mats, alpha, t, u=1.0, x0=np.ones(len(mats[0])), method=method),
                    repeat=3, clock=time.process_time))
            ratio = f"{ts[2] / ts[1]:10.2f}" if len(ts) == 3 else ""
            print(f"  {method + ' (' + label + ')':<32}" + "".join(f"{x:10.3f}" for x in ts)
                  + ratio)
    print("  (flmm2 grows faster than the other methods because of its setup, not its steps: Lubich's "
          "starting weights need one full-length FFT convolution of the weights with n^g per "
          "exponent g (3 to 6 of them), transforms of 2-4 million points whose working set "
          "leaves the cache; at N = 1e6 they are about half of flmm2's time, 4.5 of 9.0 s CPU "
          "measured under load, 0.33 of 0.57 s at N = 1e5)")
    print("\n  Python right-hand side (solve_fode, D^0.8 y = -10 y, analytic jac):")
    for method in ("pi-pc", "pi-trapezoidal", "flmm2"):
        ts = []
        for n in (10 ** 4, 10 ** 5):
            ts.append(best_time(lambda: fracpp.solve_fode(
                lambda t, y: -10.0 * y, (0, 10), [1.0], 0.8, 10 / n, method=method,
                jac=lambda t, y: np.array([[-10.0]]))))
        print(f"  {method:<32}" + "".join(f"{x:10.3f}" for x in ts)
              + f"   ({ts[1] / 1e5 * 1e6:.1f} us/step)")
    if pc_caputo is None:
        return
    print("\n  pycaputo PECE (same problem), time [s]:")
    ts = []
    ns = (1000, 2000, 4000)
    for n in ns:
        ts.append(best_time(lambda: pycaputo_solve("PECE", lambda t, y: -10.0 * y, None, [1.0],
                                                   0.8, 10.0, 10.0 / n)))
    print("  " + "".join(f"{'N=%d' % n:>10}" for n in ns))
    print("  " + "".join(f"{x:10.3f}" for x in ts)
          + f"   growth exponent {math.log(ts[-1] / ts[0]) / math.log(ns[-1] / ns[0]):.2f}")


def section_multiterm():
    print("\n4. Multi-term: y''' + D^2.5 y + y'' + 4y' + D^0.5 y + 4y = 6 cos t on [0, 5] "
          "(max error)")
    prev = None
    for dt in (1 / 25, 1 / 50, 1 / 100, 1 / 200):
        t0 = time.perf_counter()
        r = fracpp.solve_multiterm([1, 1, 1, 4, 1, 4], [3, 2.5, 2, 1, 0.5, 0],
                                   lambda t: 6 * np.cos(t), (0, 5), [1, 1, -1], dt)
        el = time.perf_counter() - t0
        err = np.max(np.abs(r.y - np.sqrt(2) * np.sin(r.t + np.pi / 4)))
        order = "" if prev is None else f"p={math.log2(prev / err):.2f}"
        print(f"  dt=1/{round(1 / dt):<5} error {err:9.2e} {order:>7} {el * 1e3:6.1f} ms")
        prev = err


if __name__ == "__main__":
    if mpmath is None:
        print("mpmath is needed for the reference solutions")
        sys.exit(1)
    if pc_caputo is None:
        print("(pycaputo not installed: `pip install pycaputo` for the side-by-side columns)")
    section_errors()
    section_linear()
    section_growth()
    section_multiterm()
