"""Benchmark: time-domain FOPDT identification on the dissertation's section 5.3.2 model
0.1584 exp(-0.86 s) / (15.79 s^0.8 + 1), 2000 samples over 100 s, step input.

1. Fit time and accuracy of the order-scanning and joint fits for each optimiser (one noise
   realisation, 1 % noise).
2. Noise sweep: mean and standard deviation of the parameter errors over noise realisations
   (joint LN_BOBYQA fit) at noise levels 0.1 %, 0.5 %, 1 %, 2 %, 5 % of the step amplitude.
3. Peer: scipy.optimize.least_squares on the same model, its step response evaluated by
   fracpp.mittag_leffler at every sample (the straightforward implementation), same data.
4. The three structures fitted to the same data, ranked by AIC.

Data come from fracpp.step_response (inverse Laplace), not from the fitting model.
Run: ``.venv/bin/python bench/bench_identify_fit.py [--quick]``.
"""
from __future__ import annotations

import sys
import time

import numpy as np
from scipy.optimize import least_squares

import fracpp
from fracpp import identify

TRUE = dict(K=0.1584, T=15.79, alpha=0.8, L=0.86)
N, DT = 2000, 0.05


def data(noise, seed):
    t = np.arange(N) * DT
    G = fracpp.Fotf([TRUE["K"]], [0.0], [TRUE["T"], 1.0], [TRUE["alpha"], 0.0], delay=TRUE["L"])
    y = fracpp.step_response(G, t).outputs
    return t, y + noise * TRUE["K"] * np.random.default_rng(seed).standard_normal(N)


def errors(p):
    return {k: (p[k] - TRUE[k]) if k == "alpha" else 100.0 * (p[k] / TRUE[k] - 1.0) for k in TRUE}


def fmt(e):
    return (f"alpha {e['alpha']:+.4f}  K {e['K']:+6.2f}%  T {e['T']:+6.2f}%  L {e['L']:+6.2f}%")


def scipy_fit(t, y):
    def model(x):
        K, T, a, L = x
        tau = np.clip(t - L, 0.0, None)
        return np.where(t > L, K * (1.0 - fracpp.mittag_leffler(-tau ** a / T, a)), 0.0)

    nfev = [0]

    def resid(x):
        nfev[0] += 1
        return model(x) - y

    t0 = time.perf_counter()
    r = least_squares(resid, x0=[y[-100:].mean(), 10.0, 1.0, 0.5],
                      bounds=([-10, 1e-3, 0.05, 0.0], [10, 1e4, 1.95, 50.0]), x_scale="jac")
    return dict(zip(TRUE, r.x)), time.perf_counter() - t0, nfev[0], r.success


def main():
    quick = "--quick" in sys.argv
    t, y = data(0.01, 42)
    print(f"FOPDT fit, {N} samples, 1 % noise (seed 42); time = wall clock of the fit call")
    print(f"{'method':6s} {'optimizer':14s} {'time [s]':>9s} {'nfev':>6s}  errors")
    runs = [("scan", "LN_BOBYQA"), ("scan", "LN_NELDERMEAD"), ("joint", "LN_BOBYQA"), ("joint", "LN_NELDERMEAD"),
            ("joint", "LN_SBPLX"), ("joint", "GN_DIRECT_L"), ("joint", "GN_CRS2_LM"), ("joint", "G_MLSL_LDS"),
            ("joint", "pso"), ("scan", "GN_DIRECT_L"), ("scan", "pso")]
    if quick:
        runs = runs[:3] + [("joint", "pso")]
    for method, opt in runs:
        r = identify.fit_fopdt(t, y, method=method, optimizer=opt)
        print(f"{method:6s} {opt:14s} {r.time:9.3f} {r.nfev:6d}  {fmt(errors(r.params))}"
              + ("" if r.success else f"  FAILED: {r.message}"))
    for crit in ("iae", "itae"):
        r = identify.fit_fopdt(t, y, method="joint", criterion=crit)
        print(f"joint  LN_BOBYQA/{crit:4s} {r.time:9.3f} {r.nfev:6d}  {fmt(errors(r.params))}")
    p, dt_s, nfev, ok = scipy_fit(t, y)
    print(f"peer   scipy.least_squares {dt_s:6.3f} {nfev:6d}  {fmt(errors(p))}  (success={ok})")

    print("\nStructure comparison on the same data (joint LN_BOBYQA): AIC, eq. 3.33 (lower is better)")
    for st in identify.STRUCTURES:
        r = identify.fit_model(st, t, y, method="joint")
        print(f"{st:17s} time {r.time:7.3f} s  nfev {r.nfev:5d}  aic {r.aic:10.2f}  success={r.success}")

    print("\nNoise sweep (joint LN_BOBYQA): mean +- std of the errors over realisations")
    seeds = range(1, 6 if quick else 21)
    for noise in (0.001, 0.005, 0.01, 0.02, 0.05):
        es = [errors(identify.fit_fopdt(*data(noise, s), method="joint").params) for s in seeds]
        parts = []
        for k in TRUE:
            v = np.array([e[k] for e in es])
            unit = "" if k == "alpha" else "%"
            parts.append(f"{k} {v.mean():+.3f}{unit} +- {v.std():.3f}{unit}")
        print(f"noise {100 * noise:4.1f} %: " + ",  ".join(parts))


if __name__ == "__main__":
    main()
