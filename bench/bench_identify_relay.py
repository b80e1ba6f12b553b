"""Benchmark: relay-feedback identification (dissertation section 5.2, tables 5.1-5.4).

Run: ``.venv/bin/python bench/bench_identify_relay.py`` (about a minute).

1. Table 5.1 (12.8 e^{-s}/(16.7 s + 1)): per relay variant the error of the measured point
   against the true G(j w), T and L from it (eqs. 3.43-3.44, true K) next to the dissertation's
   describing-function T error, and the describing-function estimate from the same data; then
   the refined K, T, L from all variants.
2. Table 5.2: the FO-integrator relay sweep alpha = 0.1..1.9.
3. Tables 5.3-5.4 (12.8 e^{-s}/(16.7 s^0.5 + 1)): K, T, alpha, L errors (Shen + two points, and
   refined), next to the dissertation's.
4. Error versus noise level and versus the number of analysed periods, per variant, on the FO
   plant; time per experiment.
"""
import math
import time

import numpy as np

import fracpp
from fracpp.identify import Relay, relay_experiment, fopdt_from_relays

G1 = fracpp.tf("12.8*exp(-s)/(16.7*s + 1)")
G05 = fracpp.tf("12.8*exp(-s)/(16.7*s^0.5 + 1)")
DISS_T_ERR = {"ideal": 18.54, "hysteresis": 18.80, "delay": 18.79, "integrator": 20.01, "two_channel": 1.49,
              "fo_integrator": 18.88}
DISS_52 = {0.1: 19.66, 0.3: 18.92, 0.5: 18.91, 0.7: 18.87, 0.9: 18.73, 1.1: 17.96, 1.3: 13.48, 1.5: 3.98,
           1.7: -72.85, 1.9: -298.4}


def point_error(r, G):
    truth = complex(G(1j * r.omega))
    return 100 * (abs(r.G) / abs(truth) - 1), math.degrees(np.angle(r.G / truth))


def pct(x, truth):
    return 100 * (x / truth - 1)


def timed(*args, **kw):
    t0 = time.perf_counter()
    r = relay_experiment(*args, **kw)
    return r, time.perf_counter() - t0


def table51():
    print("\n1. Table 5.1: integer plant, exact harmonics (true K = 12.8 for T, L)")
    print(f"{'relay':<14}{'P (s)':>8}{'|G| err %':>11}{'phase err':>11}{'T err %':>9}{'L err %':>9}"
          f"{'DF T err %':>11}{'diss. %':>9}{'time s':>8}")
    relays = [Relay("ideal"), Relay("hysteresis", hysteresis=0.1), Relay("delay", delay=1.0), Relay("integrator"),
              Relay("two_channel", integral_amplitude=2.0), Relay("fo_integrator", alpha=0.8)]
    res = []
    for rel in relays:
        r, sec = timed(G1, rel, dt=0.01)
        res.append(r)
        me, pe = point_error(r, G1)
        f = fopdt_from_relays(r, K=12.8, alpha=1)
        # the dissertation's way: |G| = pi A / 4H at the variant's nominal phase
        df = fracpp.identify.fopdt_from_points(12.8, [r.omega], [r.df_estimate], alpha=1)
        print(f"{rel.kind:<14}{r.period:8.3f}{me:11.2e}{pe:10.2e}d{pct(f.T, 16.7):9.3f}{pct(f.L, 1.0):9.3f}"
              f"{pct(df.T, 16.7):11.2f}{DISS_T_ERR[rel.kind]:9.2f}{sec:8.3f}")
    rb, _ = timed(G1, Relay("biased", bias=0.2), dt=0.002, settle_periods=30, min_periods=6)
    f0 = fopdt_from_relays(res + [rb], alpha=1)
    print(f"Shen K (biased relay, dt 0.002) = {rb.dc_gain:.5f} ({pct(rb.dc_gain, 12.8):+.4f} %); with it, all points: "
          f"T {pct(f0.T, 16.7):+.3f} %, L {pct(f0.L, 1.0):+.3f} %")
    f = fopdt_from_relays(res + [rb], alpha=1, refine=True)
    print(f"refined: K {pct(f.K, 12.8):+.3f} %, "
          f"T {pct(f.T, 16.7):+.3f} %, L {pct(f.L, 1.0):+.3f} % ({f.evaluations} evaluations)")


def table52():
    print("\n2. Table 5.2: FO-integrator relay sweep on the integer plant")
    print(f"{'alpha':>6}{'P (s)':>9}{'|G| err %':>11}{'phase err deg':>15}{'phase deg':>11}{'DF phase':>10}"
          f"{'T err %':>9}{'diss. T err %':>15}{'time s':>8}")
    for a in [0.1 + 0.2 * i for i in range(10)]:
        a = round(a, 1)
        r, sec = timed(G1, Relay("fo_integrator", alpha=a), dt=0.05 if a > 1.4 else 0.01, t_max=20000)
        if not r.success:
            print(f"{a:6.1f}  FAILED: {r.message}")
            continue
        me, pe = point_error(r, G1)
        f = fopdt_from_relays(r, K=12.8, alpha=1)
        print(f"{a:6.1f}{r.period:9.2f}{me:11.2e}{pe:15.2e}{math.degrees(r.phase):11.2f}"
              f"{math.degrees(r.df_phase):10.1f}{pct(f.T, 16.7):9.3f}{DISS_52[a]:15.2f}{sec:8.3f}")


def fo_relays(eps):
    return [Relay("hysteresis", hysteresis=eps) if eps else Relay("ideal"), Relay("hysteresis", hysteresis=0.1),
            Relay("integrator", hysteresis=eps), Relay("delay", delay=0.5, hysteresis=eps),
            Relay("biased", bias=0.2, hysteresis=eps)]


def table53():
    print("\n3. Tables 5.3-5.4: FO plant, errors in % (dissertation: K 3.9, T 15.6, L 7, alpha 0)")
    for noise in (0.0, 0.007):
        eps = 0.05 if noise else 0.0
        res = [relay_experiment(G05, r, dt=0.002, noise=noise, seed=3, min_periods=6) for r in fo_relays(eps)]
        fo15 = relay_experiment(G05, Relay("fo_integrator", alpha=1.5, hysteresis=eps), dt=0.01, noise=noise,
                                seed=4, t_max=5000)
        f0 = fopdt_from_relays(res[:2], K=12.8)
        f1 = fopdt_from_relays(res)
        t0 = time.perf_counter()
        f2 = fopdt_from_relays(res, refine=True)
        sec = time.perf_counter() - t0
        f3 = fopdt_from_relays(res + [fo15], refine=True)
        for name, f in (("two points, true K", f0), ("Shen K + two points", f1), ("refined", f2),
                        ("refined + FO relay 1.5", f3)):
            print(f"noise {noise:5.3f} {name:<22} K {pct(f.K, 12.8):+8.3f}  T {pct(f.T, 16.7):+8.3f}  "
                  f"alpha {pct(f.alpha, 0.5):+8.3f}  L {pct(f.L, 1.0):+8.3f}")
        print(f"   refinement {sec * 1e3:.1f} ms, {f2.evaluations} evaluations")


def sweeps():
    print("\n4. FO plant: point error (|G| %, phase deg) vs noise and vs periods, per variant")
    kinds = [("ideal", dict()), ("hysteresis", dict(hysteresis=0.1)), ("integrator", dict()),
             ("delay", dict(delay=0.5)), ("two_channel", dict(integral_amplitude=2.0)),
             ("fo_integrator", dict(alpha=0.8))]
    print(f"{'relay':<14}" + "".join(f"{'noise ' + str(n):>22}" for n in (0.0, 0.0035, 0.007, 0.014, 0.028)))
    for kind, kw in kinds:
        row = f"{kind:<14}"
        for noise in (0.0, 0.0035, 0.007, 0.014, 0.028):
            extra = dict(kw)
            if noise and "hysteresis" not in extra:
                extra["hysteresis"] = max(0.05, 5 * noise)
            r = relay_experiment(G05, Relay(kind, **extra), dt=0.002, noise=noise, seed=11, min_periods=6)
            if r.success:
                me, pe = point_error(r, G05)
                row += f"{me:+11.3f}{pe:+10.3f}d"
            else:
                row += f"{'failed':>22}"
        print(row)
    print(f"{'relay':<14}" + "".join(f"{str(n) + ' periods':>22}" for n in (1, 2, 4, 8, 16)) + f"{'time (4) s':>12}")
    for kind, kw in kinds:
        row = f"{kind:<14}"
        t4 = 0.0
        for n in (1, 2, 4, 8, 16):
            r, sec = timed(G05, Relay(kind, **kw), dt=0.002, min_periods=n)
            if n == 4:
                t4 = sec
            if r.success:
                me, pe = point_error(r, G05)
                row += f"{me:+11.4f}{pe:+10.4f}d"
            else:
                row += f"{'failed':>22}"
        print(row + f"{t4:12.3f}")


if __name__ == "__main__":
    table51()
    table52()
    table53()
    sweeps()
