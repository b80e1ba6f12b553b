"""Benchmark: extremum seeking on the plasma impedance-matching case (dissertation sec. 5.7).

Run: ``.venv/bin/python bench/bench_control_esc.py [--out out/esc] [--seeds 10] [--duration 30]
[--c-initial 400]``.

Seeded closed loops (fracpp.control.run_plasma_esc: the case and the block in one C++ call) of
  - the FO sliding-mode ESC (eqs. 4.40-4.43, q = 0.5),
  - the integer-order SM-ESC with the same parameters (q = 1),
  - the sinusoidal ESC at a large and a small dither amplitude,
on the CCP with the recipe drift of fig. 5.46 (temperature +-10 deg C with a 20 s period, a
+30 mTorr pressure step at 15 s, gas-flow white noise of 0.5 sccm redrawn at 10 Hz), the "L"
network (L = 528 nH, the capacitor from 400 pF) and the actuator of eq. 5.28 at 10 Hz.

Measured per controller, mean (worst) over the seeds:
  - reaching time: the first time the load power is within 2 % of the moving optimum (the best
    power over C at that sample's recipe, a dense search) and stays within 2 % for the next 1 s;
  - tracking error after reaching: (P_opt - P_l) / P_opt in %, mean and max;
  - fraction of the time after reaching outside the 2 % band;
  - mean reflected power after reaching (W).
Targets (the dissertation's claims for the FO SM-ESC, sec. 5.7.3): reaching within 2 s including
the actuator, and the load power within 2 % of the moving optimum under the drift.

Measured with the defaults below (``--seeds 10``, 30 s; mean (worst) over the seeds; the optimum is
at about 705 pF, so 400 pF starts below it and 1000 pF above it):

  C0 = 400 pF                 reach (s)      err mean %  err max %      out of 2 %  P_r mean W  reached
  FO SM-ESC (q=0.5)           7.00 (7.10)    0.37        1.87 (1.97)    0.00        5.1         10/10
  IO SM-ESC (q=1)             inf            -           -              -           -           0/10
  sine ESC a=40 pF            20.35 (20.50)  0.53        1.91 (1.99)    0.00        5.8         10/10
  sine ESC a=10 pF            inf            -           -              -           -           0/10
  C0 = 1000 pF (--c-initial 1000)
  FO SM-ESC (q=0.5)           7.97 (8.00)    0.46        1.88 (1.97)    0.00        5.9         10/10
  IO SM-ESC (q=1)             inf            -           -              -           -           0/10
  sine ESC a=40 pF            14.23 (14.30)  43.27       83.70 (86.20)  87.95       433.8       10/10
  sine ESC a=10 pF            inf            -           -              -           -           0/10

So the FO SM-ESC holds the 2 % band of the moving optimum from both sides (worst 1.97 %) but does
NOT reach within 2 s (worst 7.1 s from below, 8.0 s from above); the integer-order SM-ESC with the
same parameters does not reach in 30 s (the dissertation: "much longer"). No setting of gamma0,
gamma2, k_min, alpha, alpha1, k_r2 and y_r0 found by the seeded grid reaches within 2 s from both
sides and holds 2 %: an ideal step command straight to the optimal C already needs 1.0 s through
the actuator of eq. 5.28 to bring P_l within 2 %, and the sliding mode's first move is reversed
after about 0.4 s because C lags the command (y does not rise as fast as the FO term's
gamma2 D^q sgn(e) demands, so tau crosses a repelling manifold), which costs about 2 s more; a
larger rho reaches sooner from one side (1.2-2.5 s) but then limit-cycles through the actuator lag
with errors of 5-25 %. Neither a start-up reference from the first measurement (y_r0 = y(0) + d,
d from 30 to 700 W; d = 400 W, about the default 1100 W, is the best) nor a slower ESC rate (dt =
0.02, 0.05, 0.1 s, the last synchronous with the actuator) reaches within 2 s (3 seeds each).
The earlier defaults (gamma0 = 600, k_min = 3, alpha = 5, k_r2 = 20) reached from 400 pF in
4.84 s but never from 1000 pF: rho decayed to about 12 pF/s, too slow for |h'| rho to follow y_r,
because k_min = 3 overstated the lower bound of gamma1 |h'|.

Figures under --out: esc_power.png / esc_capacitance.png (like figs. 5.50-5.51: power and C
versus time for all controllers, seed 0), esc_recipe.png (fig. 5.46), esc_sweep.png (fig. 5.47:
load power versus C for several recipes, 10 pF steps), and esc_table.csv. Last, the FO block's
cost per update over a 3-hour run at 100 Hz (the bounded-memory R-L operator keeps it constant).
"""
from __future__ import annotations

import argparse
import os
import time

import numpy as np

import fracpp.control as fc

DT = 0.01
# The SM-ESC parameters (shared by q = 0.5 and q = 1), chosen by a seeded grid over gamma0, gamma2,
# k_min, alpha, alpha1, k_r2 and y_r0 with starts on both sides of the optimum (400 and 1000 pF).
# rho of Theorem 9 with k_min = 1 (|h'| of the sweep is about 1.4 W/pF on the flanks, so k = 1 is a
# true lower bound there; k_min = 3 overstated it and left rho at about 12 pF/s once the ||y_t||
# term had decayed, too slow to follow y_r from above the optimum): rho starts at ||y|| + alpha
# ~ 750-1000 pF/s and decays with alpha1 = 0.5 toward alpha + gamma1 k_r2 = 19 pF/s, slow enough
# for the actuator's lag (double pole 0.74 at 10 Hz) to hold the 2 % band. gamma0 = 300 W spaces the
# sliding manifolds so that a wrong first move is turned back within about 1 s.
FO = dict(gamma0=300.0, gamma1=1.0, gamma2=300.0, k_r2=2.0, y_r0=1100.0, k_min=1.0, alpha=17.0, alpha1=0.5)
# The dither is slower than the actuator (1.26 rad/s, where the actuator lags about 0.9 rad, which
# the demodulation phase compensates); the gain k scales as 1 / a so both have the same loop rate.
SINE_LARGE = dict(a=40.0, omega=1.26, omega_h=0.3, omega_l=0.6, k=2.0, phase=0.9)
SINE_SMALL = dict(a=10.0, omega=1.26, omega_h=0.3, omega_l=0.6, k=8.0, phase=0.9)


def controllers(opts):
    common = dict(dt=opts.dt, u0=opts.c_initial, u_min=opts.c_min, u_max=opts.c_max)
    return {
        "FO SM-ESC (q=0.5)": lambda: fc.SlidingModeEsc(q=0.5, **FO, **common),
        "IO SM-ESC (q=1)": lambda: fc.SlidingModeEsc(q=1.0, **FO, **common),
        f"sine ESC a={SINE_LARGE['a']:g} pF": lambda: fc.SinusoidalEsc(**SINE_LARGE, **common),
        f"sine ESC a={SINE_SMALL['a']:g} pF": lambda: fc.SinusoidalEsc(**SINE_SMALL, **common),
    }


def metrics(r, band=0.02, hold=1.0):
    rel = (r.optimum_power - r.load_power) / r.optimum_power
    inside = rel <= band
    n_hold = int(round(hold / DT))
    # the first sample from which the next `hold` seconds are all inside the band
    starts = [i for i in range(rel.size) if inside[i] and np.all(inside[i:i + n_hold])]
    reach = r.time[starts[0]] if starts else np.inf
    after = r.time >= reach
    if not np.any(after):
        return dict(reach=np.inf, mean=np.nan, max=np.nan, outside=np.nan, reflected=np.nan)
    return dict(reach=reach, mean=100 * rel[after].mean(), max=100 * rel[after].max(),
                outside=100 * np.mean(~inside[after]), reflected=r.reflected_power[after].mean())


def figures(out, runs, opts):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    first = next(iter(runs.values()))
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(first.time, first.optimum_power, "k--", lw=1, label="moving optimum")
    for name, r in runs.items():
        ax.plot(r.time, r.load_power, lw=1, label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("load power P_l (W)")
    ax.set_ylim(500, 1010)
    ax.legend(fontsize=8)
    ax.set_title("CCP matching: load power (cf. figs. 5.50-5.51)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "esc_power.png"), dpi=120)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(first.time, first.optimum_capacitance, "k--", lw=1, label="optimal C")
    for name, r in runs.items():
        ax.plot(r.time, r.capacitance, lw=1, label=name)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("C (pF)")
    ax.legend(fontsize=8)
    ax.set_title("CCP matching: capacitance (cf. figs. 5.50-5.51)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "esc_capacitance.png"), dpi=120)
    plt.close(fig)

    fig, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    for ax, key, unit in zip(axes, ("temperature", "pressure", "gas_flow"), ("deg C", "mTorr", "sccm")):
        ax.plot(first.time, getattr(first, key), lw=1)
        ax.set_ylabel(f"{key} ({unit})")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title("recipe perturbations (cf. fig. 5.46)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "esc_recipe.png"), dpi=120)
    plt.close(fig)

    c = np.arange(300.0, 1200.0 + 1e-9, 10.0)
    recipes = np.array([[110, 300, 45], [100, 300, 45], [120, 300, 45], [110, 330, 45], [110, 300, 43.5],
                        [110, 300, 46.5]], dtype=float)
    p = fc.plasma_power_sweep(c, recipes, opts)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for row, rec in zip(p, recipes):
        ax.plot(c, row, ".-", ms=3, lw=1, label=f"T={rec[0]:g} C, P={rec[1]:g} mTorr, G={rec[2]:g} sccm")
    ax.set_xlabel("C (pF)")
    ax.set_ylabel("load power (W)")
    ax.legend(fontsize=8)
    ax.set_title("sweep of C under several recipes, 10 pF steps (cf. fig. 5.47)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "esc_sweep.png"), dpi=120)
    plt.close(fig)
    return p, recipes, c


def cost_per_update():
    """The FO block's per-sample cost and memory over a 3-hour run at 100 Hz (constant cost)."""
    n = 1_080_000
    y = np.full(n, 900.0)
    esc = fc.SlidingModeEsc(dt=DT, q=0.5, **FO, u0=400.0, u_min=100.0, u_max=2000.0)
    t0 = time.perf_counter()
    esc.run(y[: n // 10])
    first = (time.perf_counter() - t0) / (n // 10)
    esc.reset()
    t0 = time.perf_counter()
    esc.run(y)
    whole = (time.perf_counter() - t0) / n
    print(f"FO SM-ESC update(): {1e9 * whole:.0f} ns/sample over {n} samples (3 h at 100 Hz), "
          f"{1e9 * first:.0f} ns/sample over the first 18 min; {esc.n_modes} exponential modes + 16 exact "
          "intervals of memory")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/esc")
    ap.add_argument("--seeds", type=int, default=10)
    ap.add_argument("--duration", type=float, default=30.0)
    ap.add_argument("--c-initial", type=float, default=400.0, help="capacitance at t = 0 (pF)")
    ap.add_argument("--y-r0", type=float, default=FO["y_r0"],
                    help="y_r(0) of the SM-ESC (W); it sets the side of the first move (tau(0) = y(0) - y_r0)")
    args = ap.parse_args()
    FO["y_r0"] = args.y_r0
    os.makedirs(args.out, exist_ok=True)
    opts = fc.PlasmaCaseOptions(dt=DT, c_initial=args.c_initial)
    print(f"ESC on the plasma matching case: {args.seeds} seeds x {args.duration:g} s, dt = {DT} s, "
          f"actuator eq. 5.28 at 10 Hz, C from {opts.c_initial:g} pF")
    print(f"FO/IO SM-ESC parameters: {FO}")
    print(f"sine ESC: large {SINE_LARGE}, small {SINE_SMALL}")
    table = {}
    seed0 = {}
    t0 = time.perf_counter()
    for name, make in controllers(opts).items():
        rows = []
        for seed in range(args.seeds):
            r = fc.run_plasma_esc(make(), args.duration, opts.with_seed(seed))
            rows.append(metrics(r))
            if seed == 0:
                seed0[name] = r
        table[name] = rows
    elapsed = time.perf_counter() - t0
    header = f"{'controller':24s} {'reach (s)':>16s} {'err mean %':>11s} {'err max %':>16s} " \
             f"{'out of 2% %':>12s} {'P_r mean W':>11s} {'reached':>8s}"
    print(header)
    lines = ["controller,reach_mean_s,reach_worst_s,err_mean_pct,err_max_mean_pct,err_max_worst_pct,"
             "outside_pct,reflected_mean_w,reached"]
    for name, rows in table.items():
        reach = np.array([m["reach"] for m in rows])
        ok = np.isfinite(reach)
        def agg(key, f=np.nanmean):
            v = np.array([m[key] for m in rows], dtype=float)
            return f(v) if np.any(np.isfinite(v)) else np.nan
        rm = reach[ok].mean() if ok.any() else np.inf
        rw = reach.max()
        print(f"{name:24s} {rm:7.2f} ({rw:6.2f}) {agg('mean'):11.2f} {agg('max'):7.2f} ({agg('max', np.nanmax):6.2f}) "
              f"{agg('outside'):12.2f} {agg('reflected'):11.1f} {ok.sum():4d}/{len(rows)}")
        lines.append(f"{name},{rm},{rw},{agg('mean')},{agg('max')},{agg('max', np.nanmax)},{agg('outside')},"
                     f"{agg('reflected')},{ok.sum()}/{len(rows)}")
    print(f"({len(table) * args.seeds} closed loops of {int(args.duration / DT)} samples in {elapsed:.1f} s, "
          "the moving optimum searched at every sample)")
    fo = np.array([m["reach"] for m in table["FO SM-ESC (q=0.5)"]])
    fo_errs = np.array([m["max"] for m in table["FO SM-ESC (q=0.5)"]], dtype=float)
    fo_max = np.nanmax(fo_errs) if np.any(np.isfinite(fo_errs)) else np.inf
    print(f"target FO SM-ESC reaches within 2 s: {'met' if np.all(fo <= 2.0) else 'NOT met'} "
          f"(worst {fo.max():.2f} s); keeps within 2 %: {'met' if fo_max <= 2.0 else 'NOT met'} "
          f"(worst {fo_max:.2f} %)")
    with open(os.path.join(args.out, "esc_table.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    p, recipes, c = figures(args.out, seed0, opts)
    print("fig. 5.47 sweep: optimum C per recipe (pF) / peak power (W):")
    for row, rec in zip(p, recipes):
        print(f"  T={rec[0]:5.1f} P={rec[1]:5.1f} G={rec[2]:4.1f}: C* = {c[np.argmax(row)]:6.1f}, "
              f"P* = {row.max():7.2f}")
    cost_per_update()
    print(f"figures and table written to {args.out}")


if __name__ == "__main__":
    main()
