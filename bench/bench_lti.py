"""Speed (and agreement) of fracpp.lti next to python-control (measured, not a test).

Run: .venv/bin/python bench/bench_lti.py

Prints the time per call of evaluation, frequency response, margins and poles for an integer
order TF (side by side with python-control) and for fractional-order TFs, and the largest
difference from python-control on the integer-order problem.
"""

import control
import numpy as np

import fracpp
from _timing import timeit


def main():
    w = np.logspace(-3, 3, 1000)
    num, den = [2, 1], [1, 3, 3, 1, 0]
    g, ref = fracpp.tf(num, den), control.tf(num, den)
    print("integer order (2s+1)/(s^4+3s^3+3s^2+s), 1000 frequencies:")
    rows = [
        ("frequency_response", lambda: g.frequency_response(w), lambda: control.frequency_response(ref, w)),
        ("stability_margins", lambda: fracpp.stability_margins(g), lambda: control.stability_margins(ref)),
        ("poles", lambda: g.poles(), lambda: control.poles(ref)),
    ]
    for name, a, b in rows:
        print(f"  {name:<20s} fracpp {timeit(a) * 1e3:8.3f} ms   python-control {timeit(b) * 1e3:8.3f} ms")
    mag, phase, _ = g.frequency_response(w)
    mr, pr, _ = control.frequency_response(ref, w)
    print(f"  max |mag - control| / mag = {np.max(np.abs(mag - mr) / mr):.2e}, "
          f"max |phase - unwrap(control)| = {np.max(np.abs(phase - np.unwrap(pr))):.2e} rad")
    gm, pm, *_ = fracpp.stability_margins(g)
    gr, pmr, *_ = control.stability_margins(ref)
    print(f"  margins: gm {gm:.12g} vs {gr:.12g}, pm {pm:.12g} vs {pmr:.12g} deg")

    print("fractional order:")
    cases = ["(s^1.2 + 1)/(0.8 s^2.2 + 0.5 s^0.9 + 1)", "1/(s^2.6 + s^1.3 + 1)",
             "12.8*exp(-s)/(16.7*s^0.5 + 1)"]
    for text in cases:
        h = fracpp.tf(text)
        t_fr = timeit(lambda: h.frequency_response(w))
        t_st = timeit(lambda: h.stability())
        t_mg = timeit(lambda: fracpp.stability_margins(h))
        print(f"  {text:<42s} freq.resp {t_fr * 1e3:7.3f} ms  stability {t_st * 1e3:7.3f} ms  "
              f"margins {t_mg * 1e3:7.3f} ms")
    irr = fracpp.Fotf([1], [0], [1, 3, 1], [np.sqrt(5), np.sqrt(2), 0])
    print(f"  argument-principle stability (irrational orders): {timeit(lambda: irr.stability()) * 1e3:.3f} ms, "
          f"{irr.stability().message}")
    h = fracpp.tf(cases[0])
    t_rl = timeit(lambda: fracpp.root_locus_data(h), repeat=2)
    print(f"  root_locus_data {cases[0]}: {t_rl * 1e3:.1f} ms, {len(fracpp.root_locus_data(h).gains)} gains")


if __name__ == "__main__":
    main()
