"""Benchmark: step/impulse responses of the dissertation's table 2.4 problems (Ts = 0.05 over
[0, 10]), fracpp's inverse Laplace methods (nilt = Weideman-Trefethen hyperbola with pole
subtraction, dehoog) against closed forms or an mpmath (30-digit Talbot) reference, side by side
with python-control on 1/(s+1) and with the first-order Grunwald-Letnikov simulation of
den(D) y = num(D) u that the surveyed toolboxes use (FOMCON's default) at several Ts.

Then the Python-visible time of ``step_response`` / ``forced_response`` on fracpp's own objects (a
delayed FO Fotf, a FotfSum, a 2 x 2 matrix of FO elements with delays), the figures to compare
before and after the responses moved into C++ (lti/timeresp.hpp): run this file once with the
package of the commit before the move and once with the current one (``--timing-only`` skips the
accuracy tables).

Run: ``.venv/bin/python bench/bench_timeresp.py`` (about half a minute; the mpmath references and
the O(N^2) G-L runs at small Ts take most of it).
"""
from __future__ import annotations

import math
import sys
import time

import mpmath
import numpy as np

import fracpp

mpmath.mp.dps = 30
SQ2, SQ3, SQ5 = math.sqrt(2.0), math.sqrt(3.0), math.sqrt(5.0)


class Tf:
    """sum b s^beta / sum a s^alpha in numpy, meeting fracpp's transfer-function contract."""

    def __init__(self, b, beta, a, alpha):
        self.b, self.beta, self.a, self.alpha = (np.asarray(x, float) for x in (b, beta, a, alpha))
        self.delay = 0.0

    def __call__(self, s):
        s = np.asarray(s, complex)
        return (sum(c * s ** e for c, e in zip(self.b, self.beta))
                / sum(c * s ** e for c, e in zip(self.a, self.alpha)))

    def without_delay(self):
        return self

    def num_terms(self):
        return self.b, self.beta

    def den_terms(self):
        return self.a, self.alpha


def mp_reference(tf, kind, t):
    def F(s):
        n = sum(c * s ** mpmath.mpf(e) for c, e in zip(tf.b, tf.beta))
        d = sum(c * s ** mpmath.mpf(e) for c, e in zip(tf.a, tf.alpha))
        return n / d / (s if kind == "step" else 1)
    return np.array([float(mpmath.invertlaplace(F, x, method="talbot")) for x in t])


def gl_weights(order, n):
    w = np.empty(n)
    w[0] = 1.0
    for k in range(1, n):
        w[k] = w[k - 1] * (1.0 - (order + 1.0) / k)
    return w


def gl_simulate(tf, kind, ts, t_end):
    """First-order G-L: sum_j a_j D^alpha_j y = sum_i b_i D^beta_i u, D^x f(t_n) ~ h^-x sum w_k f_{n-k}."""
    n = int(round(t_end / ts)) + 1
    u = np.ones(n) if kind == "step" else np.r_[1.0 / ts, np.zeros(n - 1)]
    wa = [c * ts ** -e * gl_weights(e, n) for c, e in zip(tf.a, tf.alpha)]
    wb = [c * ts ** -e * gl_weights(e, n) for c, e in zip(tf.b, tf.beta)]
    WA = np.sum(wa, axis=0)
    WB = np.sum(wb, axis=0)
    rhs = np.convolve(WB, u)[:n]
    y = np.zeros(n)
    for k in range(n):
        y[k] = (rhs[k] - np.dot(WA[1:k + 1], y[k - 1::-1][:k])) / WA[0]
    return np.linspace(0, t_end, n), y


PROBLEMS = [
    ("1: step 1/(s+1)", Tf([1], [0], [1, 1], [1, 0]), "step", lambda t: 1 - np.exp(-t)),
    ("2: impulse 1/sqrt(s)", Tf([1], [0], [1], [0.5]), "impulse", lambda t: 1 / np.sqrt(np.pi * t)),
    ("3: impulse 1/(s^0.5+1)", Tf([1], [0], [1, 1], [0.5, 0]), "impulse",
     lambda t: np.array([float(1 / mpmath.sqrt(mpmath.pi * x) - mpmath.exp(x) * mpmath.erfc(mpmath.sqrt(x)))
                         for x in t])),
    ("4: step (6s^1.2+s^0.8+2s^0.4+3)/(5s^1.6+s^0.8+2)", Tf([6, 1, 2, 3], [1.2, 0.8, 0.4, 0], [5, 1, 2], [1.6, 0.8, 0]),
     "step", None),
    ("5: step (2s^sqrt3+1)/(s^sqrt5+3s^sqrt2+1)", Tf([2, 1], [SQ3, 0], [1, 3, 1], [SQ5, SQ2, 0]), "step", None),
]


def timed(fn, repeat=5, clock=time.perf_counter):
    best = np.inf
    for _ in range(repeat):
        t0 = clock()
        out = fn()
        best = min(best, clock() - t0)
    return out, best


def cpu_timed(fn, repeat=20):
    """Best-of-repeat process CPU time: stable on a loaded machine (every call is single-threaded)."""
    return timed(fn, repeat, time.process_time)


def python_visible_timing():
    """Best-of-20 CPU milliseconds per call of the public functions on fracpp objects."""
    T = np.round(np.arange(0.0, 10.0 + 1e-9, 0.05), 10)
    G = fracpp.tf("12.8*exp(-s)/(16.7*s^0.5 + 1)")
    Gsum = fracpp.tf("exp(-s)/(s+1)") + fracpp.tf("2*exp(-3*s)/(s^0.5+1)")
    P = fracpp.tf_matrix([["12.8*exp(-s)/(16.7*s^0.5+1)", "-18.9*exp(-3*s)/(21*s^0.9+1)"],
                          ["6.6*exp(-7*s)/(10.9*s^1.1+1)", "-19.4*exp(-3*s)/(14.4*s+1)"]])
    T1 = np.linspace(0.0, 50.0, 1001)
    u = np.sin(0.3 * T1)
    T2 = np.array([1.0, 2.0])
    cases = [
        ("step_response(Fotf FO + delay), 2 points (per-call cost)", lambda: fracpp.step_response(G, T2)),
        ("step_response(2x2 TfMatrix), 2 points (per-call cost)", lambda: fracpp.step_response(P, T2)),
        ("step_response(Fotf FO + delay), 201 points", lambda: fracpp.step_response(G, T)),
        ("step_response(FotfSum), 201 points", lambda: fracpp.step_response(Gsum, T)),
        ("step_response(2x2 TfMatrix), 201 points", lambda: fracpp.step_response(P, T)),
        ("step_response(Fotf 1/(s+1)), 201 points", lambda: fracpp.step_response(fracpp.tf("1/(s+1)"), T)),
        ("forced_response(Fotf, sine), 1001 points", lambda: fracpp.forced_response(G, T1, u)),
        ("forced_response(2x2, sines), 1001 points", lambda: fracpp.forced_response(P, T1, np.vstack([u, u]))),
        ("step_response(Fotf, method='solver'), 1001 points",
         lambda: fracpp.step_response(fracpp.tf("1/(16.7*s^0.5 + 1)"), T1, method="solver")),
    ]
    print("\nPython-visible time (best of 20, process CPU time)")
    for name, fn in cases:
        _, sec = cpu_timed(fn, repeat=200 if "2 points" in name else 20)
        print(f"{name:58s} {1e3 * sec:8.3f} ms")
    core = fracpp._core
    if hasattr(core, "step_response"):
        _, sec_py = cpu_timed(lambda: fracpp.step_response(G, T2), repeat=200)
        _, sec_c = cpu_timed(lambda: core.step_response(G._c, T2), repeat=200)
        print(f"{'Python layer over _core.step_response, 2 points':58s} {1e6 * (sec_py - sec_c):8.1f} us "
              f"({1e6 * sec_c:.1f} us in the C++ call)")
    try:
        import control
    except ImportError:
        return
    # The integer-order 2 x 2 matrix as python-control state space (one first-order lag K/(T s + 1)
    # per element; MIMO tf -> ss conversion needs slycot).
    K = np.array([[12.8, -18.9], [6.6, -19.4]])
    Tc = np.array([[16.7, 21.0], [10.9, 14.4]])
    A, B, C = np.diag(-1 / Tc.ravel()), np.zeros((4, 2)), np.zeros((2, 4))
    for k in range(4):
        i, j = divmod(k, 2)
        B[k, j], C[i, k] = 1.0, K[i, j] / Tc[i, j]
    Pc = control.ss(A, B, C, np.zeros((2, 2)))
    Pf = fracpp.tf_matrix([["12.8/(16.7*s+1)", "-18.9/(21*s+1)"], ["6.6/(10.9*s+1)", "-19.4/(14.4*s+1)"]])
    (_, yc), sec_c = cpu_timed(lambda: control.step_response(Pc, T))
    rf, sec_f = cpu_timed(lambda: fracpp.step_response(Pf, T))
    err = float(np.max(np.abs(np.asarray(yc) - rf.outputs)))
    print(f"{'2x2 integer-order step, 201 points, python-control':58s} {1e3 * sec_c:8.3f} ms")
    print(f"{'2x2 integer-order step, 201 points, fracpp':58s} {1e3 * sec_f:8.3f} ms   max |diff| {err:.1e}")


def main():
    if "--timing-only" in sys.argv:
        python_visible_timing()
        return
    T = np.round(np.arange(0.0, 10.0 + 1e-9, 0.05), 10)
    tp = T[1:]                                    # t = 0 excluded (singular for problems 2, 3)
    print("fracpp inverse Laplace on the table 2.4 problems, Ts = 0.05 over (0, 10] (200 points)")
    print(f"{'problem':52s} {'method':7s} {'max |err|':>10s} {'ms/resp':>8s} {'ref':>7s}")
    rows = {}
    for name, tf, kind, exact in PROBLEMS:
        if exact is not None:
            ref_t, ref, ref_name = tp, exact(tp), "exact"
        else:
            ref_t = tp[::4]
            ref, ref_name = mp_reference(tf, kind, ref_t), "mpmath"
        fn = fracpp.step_response if kind == "step" else fracpp.impulse_response
        for method in ("nilt", "dehoog"):
            r, sec = timed(lambda: fn(tf, tp, method=method))
            y = r.outputs[np.searchsorted(tp, ref_t)]
            err = float(np.max(np.abs(y - ref)))
            rows[(name, method)] = err
            print(f"{name:52s} {method:7s} {err:10.2e} {1e3 * sec:8.3f} {ref_name:>7s}")
        for ts in (0.05, 0.01, 0.001):
            (tg, yg), sec = timed(lambda: gl_simulate(tf, kind, ts, 10.0), repeat=1)
            stride = int(round(0.05 / ts))
            yg = yg[::stride][1:]
            idx = np.searchsorted(tp, ref_t)
            err = float(np.max(np.abs(yg[idx] - ref)))
            print(f"{name:52s} {'GL ' + str(ts):7s} {err:10.2e} {1e3 * sec:8.1f} {ref_name:>7s}")
    try:
        import control
    except ImportError:
        print("python-control not installed: skipping its row")
        return
    plant = control.tf([1], [1, 1])
    (t_c, y_c), sec = timed(lambda: control.step_response(plant, T))
    print(f"\npython-control step_response(1/(s+1)), 201 points: max |err| "
          f"{np.max(np.abs(y_c - (1 - np.exp(-T)))):.2e}, {1e3 * sec:.3f} ms/response")
    r, sec = timed(lambda: fracpp.step_response(PROBLEMS[0][1], T))
    print(f"fracpp  step_response(1/(s+1)), 201 points: max |err| "
          f"{np.max(np.abs(r.outputs - (1 - np.exp(-T)))):.2e}, {1e3 * sec:.3f} ms/response")
    g22 = Tf([1], [0], [0.8, 0.5, 1], [2.2, 0.9, 0])
    pub = np.array([0.423976252450147, 1.26928390160689, 0.585082992742685, 0.820332518587934])
    y = fracpp.step_response(g22, [1, 2, 5, 10]).outputs
    print(f"1/(0.8s^2.2+0.5s^0.9+1) step at t = 1, 2, 5, 10: max |y - published| = {np.max(np.abs(y - pub)):.2e}")
    python_visible_timing()


if __name__ == "__main__":
    main()
