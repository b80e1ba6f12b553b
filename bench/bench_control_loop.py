"""Closed-loop analysis of delayed FO loops (fracpp.control.feedback_loop): time of Ms, margins,
the Nyquist count and a 500-point closed-loop step; accuracy of the step against an independent
simulation (Grunwald-Letnikov with Richardson extrapolation for the FO loop, a Pade-free
discrete loop for the integer one); python-control side by side on a Pade approximation; long
horizons (10 and 20 (L + 2 pi / omega_c)) on the issue's plant with its FO-PI (error estimate,
time) and on an integer loop against the exact method-of-steps solution (error, time)."""
import pathlib
import sys

import control
import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "py"))

import fracpp  # noqa: E402
from _timing import timeit  # noqa: E402
from fracpp.control import feedback_loop, fopi  # noqa: E402
from test_control_loop import (BLT, WOOD_BERRY, _discrete, _gl_loop, _method_of_steps,  # noqa: E402
                               _simulate_discrete, _simulate_wood_berry)


def main():
    print(f"{'case':<44} {'quantity':<28} {'value':>14}")
    fo = feedback_loop("12.8 exp(-s)/(16.7 s^0.5 + 1)", fopi(0.02, 0.03, 0.9))
    t = np.linspace(0, 40, 500)
    for name, fn in (("Ms", lambda: fo.peak_sensitivity()), ("margins", lambda: fo._c.margins()),
                     ("stability (Nyquist count)", lambda: fo.stability()),
                     ("500-point reference step", lambda: fo.step_response(t))):
        print(f"{'FO: 12.8e^-s/(16.7s^0.5+1), FO-PI':<44} {name + ' time (ms)':<28} {1e3 * timeit(fn, 3):>14.3f}")
    t1, y1, u1 = _gl_loop(0.01, 40.0, 0.02, 0.03, 0.9)
    t2, y2, u2 = _gl_loop(0.005, 40.0, 0.02, 0.03, 0.9)
    ref = (2 * y2[::2] - y1)[::40]
    r = fo.step_response(t1[::40])
    print(f"{'FO loop vs GL (Richardson, h=0.01/0.005)':<44} {'max |y - y_GL|':<28} {np.max(np.abs(r.outputs - ref)):>14.3e}")
    print(f"{'':<44} {'max de Hoog estimate':<28} {np.max(r.output_error):>14.3e}")

    # Integer loop with delay: exact (fracpp) vs discrete Pade-free reference vs python-control Pade.
    dt, n = 0.01, 4001
    G, C = control.tf([1.0], [3.0, 1.0]), control.tf([0.6, 0.2], [1.0, 0.0])
    y_ref, _ = _simulate_discrete(_discrete(G, dt), _discrete(C, dt), 200, n, "reference")
    tt = np.arange(n) * dt
    loop = feedback_loop("exp(-2 s)/(3 s + 1)", fopi(0.6, 0.2, 1.0))
    ts = tt[::8]
    r = loop.step_response(ts)
    keep = np.abs(ts - 2.0) > dt / 2  # the tustin reference's half step at t = delay
    err = np.max(np.abs(r.outputs - y_ref[::8])[keep])
    print(f"{'int: e^-2s/(3s+1), PI 0.6+0.2/s':<44} {'max |y - y_discrete|':<28} {err:>14.3e}")
    print(f"{'':<44} {'fracpp 500-pt step (ms)':<28} {1e3 * timeit(lambda: loop.step_response(ts), 3):>14.3f}")
    print(f"{'':<44} {'fracpp margins+Ms (ms)':<28} {1e3 * timeit(lambda: loop.margins(), 3):>14.3f}")
    for order in (3, 6, 10):
        num, den = control.pade(2.0, order)
        L = C * G * control.tf(num, den)
        T = control.feedback(L, 1)
        _, yp = control.step_response(T, ts)
        print(f"{'':<44} {f'Pade {order}: max |y - y_discrete|':<28} {np.max(np.abs(yp - y_ref[::8])[keep]):>14.3e}")
        print(f"{'':<44} {f'Pade {order}: step time (ms)':<28} {1e3 * timeit(lambda: control.step_response(T, ts), 3):>14.3f}")
        gm, pm, *_ = control.stability_margins(L)
        print(f"{'':<44} {f'Pade {order}: margins time (ms)':<28} {1e3 * timeit(lambda: control.stability_margins(L), 3):>14.3f}")
        print(f"{'':<44} {f'Pade {order}: pm (deg)':<28} {pm:>14.6f}")
    m = loop.margins()
    print(f"{'':<44} {'fracpp exact pm (deg)':<28} {m.pm:>14.6f}")

    # Long horizons: the issue's plant with its FO-PI, and the integer loop against the exact
    # delay-differential solution, at 10 and 20 (L + 2 pi / omega_c).
    issue = feedback_loop("12.8 exp(-s)/(16.7 s^0.5 + 1)", fopi(0.307467, 0.21825, 0.947867))
    base = issue._default_times()[-1]
    for mult in (1, 2):
        tl = np.linspace(0, mult * base, 500)
        r = issue.step_response(tl)
        name = f"FO issue loop, 500 pts to {mult * base:.0f} s"
        print(f"{name:<44} {'success':<28} {str(r.success):>14}")
        print(f"{'':<44} {'max error estimate y':<28} {np.max(r.output_error):>14.3e}")
        print(f"{'':<44} {'step time (ms)':<28} {1e3 * timeit(lambda: issue.step_response(tl), 1):>14.3f}")
    wc_int = loop.margins().wgc
    base = 10 * (2.0 + 2 * np.pi / wc_int)
    for mult in (1, 2):
        tl = np.linspace(0, mult * base, 500)
        r = loop.step_response(tl)
        y_ref, _ = _method_of_steps(2.0, mult * base, "reference")(tl)
        name = f"int loop, 500 pts to {mult * base:.0f} s"
        print(f"{name:<44} {'max |y - y_steps|':<28} {np.max(np.abs(r.outputs - y_ref)):>14.3e}")
        print(f"{'':<44} {'max error estimate y':<28} {np.max(r.output_error):>14.3e}")
        print(f"{'':<44} {'step time (ms)':<28} {1e3 * timeit(lambda: loop.step_response(tl), 1):>14.3f}")

    # Wood-Berry column with Luyben's BLT PI: generalized Nyquist and the 2 x 2 step matrix.
    P = fracpp.TfMatrix(WOOD_BERRY)
    wb = feedback_loop(P, [fopi(kc, kc / ti, 1.0) for kc, ti in BLT])
    print(f"{'Wood-Berry, BLT PI (Luyben 1986)':<44} {'stability time (ms)':<28} {1e3 * timeit(wb.stability, 3):>14.3f}")
    t_eval = 0.25 + 0.15 * np.arange(500)  # on the 0.05 grid of the reference
    print(f"{'':<44} {'500-pt 2x2 step matrix (ms)':<28} "
          f"{1e3 * timeit(lambda: wb.step_response(t_eval, nodes=48, tol=1e-4), 3):>14.3f}")
    r = wb.step_response(t_eval, nodes=48, tol=1e-4)
    worst = 0.0
    for ref in (0, 1):
        tw, yw, _ = _simulate_wood_berry(BLT, 0.05, 1601, ref)
        k = np.round(t_eval / 0.05).astype(int)
        off = np.abs(t_eval - np.round(t_eval)) > 0.03  # away from the delays' sample instants
        worst = max(worst, np.max(np.abs(r.outputs[:, ref] - yw[:, k])[:, off]))
    print(f"{'':<44} {'max |y - y_discrete| (dt 0.05)':<28} {worst:>14.3e}")
    print(f"{'':<44} {'max de Hoog estimate':<28} {np.max(r.output_error):>14.3e}")


if __name__ == "__main__":
    main()
