"""The MIMO engine's Python-visible speed, side by side with python-control, and before/after.

Run: .venv/bin/python bench/bench_mimo_engine.py [--before PYTHON] [--repeat N]

Times a SISO frequency response and, for the Wood-Berry column (integer order, so python-control computes the same thing) and
its half-order variant: a 2 x 2 matrix evaluated at 1000 points, the frequency-dependent RGA at
1000 frequencies, the three decoupler designs, and the 2 x 2 step response on 201 points. With
``--before PYTHON`` (the interpreter of an environment with an older fracpp installed, e.g. a
checkout of the commit before the C++ MIMO engine built with ``make setup``) the same measurements
run there in a subprocess and print in a column beside this one. python-control's RGA has no
frequency-dependent form: its column is numpy's batched inverse of python-control's P(jw).
"""
import argparse
import json
import subprocess
import sys

import numpy as np

from _timing import timeit as best

WB = [["12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"],
      ["6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"]]
WB_FREE = [["12.8/(16.7s+1)", "-18.9/(21s+1)"], ["6.6/(10.9s+1)", "-19.4/(14.4s+1)"]]
HALF = [["12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"],
        ["6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"]]


def measure_fracpp(repeat):
    """Milliseconds per case, through the public API only (names every version has)."""
    import fracpp
    w = np.logspace(-3, 2, 1000)
    t = np.linspace(0.0, 100.0, 201)
    P0, P, H = fracpp.tf_matrix(WB_FREE), fracpp.tf_matrix(WB), fracpp.tf_matrix(HALF)
    G = fracpp.tf("12.8/(16.7s+1)")
    out = {
        "frequency_response, SISO integer, 1000 points": best(lambda: fracpp.frequency_response(G, w), repeat),
        "P(jw), 2x2 integer, 1000 points": best(lambda: P0(1j * w), repeat),
        "P(jw), 2x2 half order + delays, 1000 points": best(lambda: H(1j * w), repeat),
        "RGA(jw), Wood-Berry, 1000 frequencies": best(lambda: fracpp.rga(P, omega=w), repeat),
        "decoupler design, ideal (example 2)": best(lambda: fracpp.decoupler(H, "ideal"), repeat),
        "decoupler design, simplified (example 2)": best(lambda: fracpp.decoupler(H, "simplified"), repeat),
        "decoupler design, simplified (Wood-Berry)": best(lambda: fracpp.decoupler(P, "simplified"), repeat),
        "step response, 2x2 integer, 201 points": best(lambda: fracpp.step_response(P0, t), repeat),
        "step response, 2x2 half order + delays, 201 points": best(lambda: fracpp.step_response(H, t), repeat),
        "step response, SISO, 2 points (per-call cost)": best(
            lambda: fracpp.step_response(H[0, 0], np.array([1.0, 2.0])), repeat * 20),
    }
    return {k: v * 1e3 for k, v in out.items()}


def control_steps(t):
    """python-control's 2 x 2 step responses element by element (its MIMO conversion needs
    Slycot): (2, 2, len(t))."""
    import control
    num, den = [[[12.8], [-18.9]], [[6.6], [-19.4]]], [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]]
    return np.array([[control.step_response(control.tf(num[i][j], den[i][j]), t).outputs for j in range(2)]
                     for i in range(2)])


def measure_control(repeat):
    import control
    w = np.logspace(-3, 2, 1000)
    t = np.linspace(0.0, 100.0, 201)
    num = [[[12.8], [-18.9]], [[6.6], [-19.4]]]
    den = [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]]
    Pc = control.tf(num, den)
    delays = np.array([[1.0, 3.0], [7.0, 3.0]])

    def rga_numpy():
        G = np.moveaxis(Pc(1j * w), -1, 0) * np.exp(-delays[None] * 1j * w[:, None, None])
        return G * np.swapaxes(np.linalg.inv(G), 1, 2)

    Gc = control.tf([12.8], [16.7, 1])
    out = {
        "frequency_response, SISO integer, 1000 points": best(lambda: control.frequency_response(Gc, w), repeat),
        "P(jw), 2x2 integer, 1000 points": best(lambda: Pc(1j * w), repeat),
        "RGA(jw), Wood-Berry, 1000 frequencies": best(rga_numpy, repeat),
        "step response, 2x2 integer, 201 points": best(lambda: control_steps(t), repeat),
    }
    return {k: v * 1e3 for k, v in out.items()}


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--before", default=None, help="python of an environment with the older fracpp")
    parser.add_argument("--repeat", type=int, default=50)
    parser.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the --before subprocess
    args = parser.parse_args()
    if args.json:
        print(json.dumps(measure_fracpp(args.repeat)))
        return
    now = measure_fracpp(args.repeat)
    before = {}
    if args.before:
        r = subprocess.run([args.before, __file__, "--json", "--repeat", str(args.repeat)], check=True,
                           capture_output=True, text=True)
        before = json.loads(r.stdout.strip().splitlines()[-1])
    try:
        peer = measure_control(args.repeat)
    except ImportError:
        peer = {}
    print(f"best of {args.repeat}, milliseconds per call")
    print(f"{'case':52s} {'before':>9s} {'fracpp':>9s} {'python-control':>15s}")
    for k, v in now.items():
        b = f"{before[k]:9.3f}" if k in before else f"{'':9s}"
        c = f"{peer[k]:15.3f}" if k in peer else ""
        print(f"{k:52s} {b} {v:9.3f} {c}")

    import fracpp
    if not peer:
        return
    t = np.linspace(0.0, 100.0, 201)
    yc = control_steps(t)
    P0 = fracpp.tf_matrix(WB_FREE)
    print(f"largest difference of the 2x2 integer step responses: "
          f"{np.max(np.abs(fracpp.step_response(P0, t).outputs - yc)):.2e}")


if __name__ == "__main__":
    sys.exit(main())
