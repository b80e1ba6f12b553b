"""MIMO matrices, RGA and decouplers: speed next to python-control, and the figures.

Run: .venv/bin/python bench/bench_mimo.py [--figures DIR]

Prints the time to evaluate a 2x2 matrix at 1000 points and its RGA at 1000 frequencies (fracpp
and python-control, integer order), the time to design each decoupler of example 2, the
frequency-dependent RGA of the original and half-order Wood-Berry processes (dissertation figure
5.23) and the largest off-diagonal |(P D)(jw)| of each decoupler of examples 1
and 2 (section 5.4.1). With --figures, writes rga_wood_berry.png, decoupled_frequency.png and,
when ``fracpp.step_response`` is available, decoupled_step.png and decoupled_step_example2.png
(figure 5.20/5.22 analogues).
"""
import argparse
import pathlib

import numpy as np

import fracpp
from _timing import timeit

WB = [["12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"],
      ["6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"]]
EX1 = [["1.2/(2s^0.5+1)", "0.6/(3s^0.7+1)"], ["0.5/(s^0.8+1)", "1.5/(3s^0.6+1)"]]
EX2 = [["12.8*exp(-3s)/(16.7s^0.5+1)", "-18.9*exp(-s)/(21s^0.5+1)"],
       ["6.6*exp(-s)/(10.9s^0.5+1)", "-19.4*exp(-7s)/(14.4s^0.5+1)"]]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--figures", type=pathlib.Path, default=None)
    args = parser.parse_args()

    w = np.logspace(-3, 2, 1000)
    P = fracpp.tf_matrix([["12.8/(16.7s+1)", "-18.9/(21s+1)"], ["6.6/(10.9s+1)", "-19.4/(14.4s+1)"]])
    print(f"fracpp P(jw), 2x2, 1000 points: {timeit(lambda: P(1j * w)) * 1e3:.3f} ms")
    try:
        import control
        Pc = control.tf([[[12.8], [-18.9]], [[6.6], [-19.4]]], [[[16.7, 1], [21, 1]], [[10.9, 1], [14.4, 1]]])
        print(f"python-control P(jw), same:     {timeit(lambda: Pc(1j * w)) * 1e3:.3f} ms")
        print(f"  largest difference: {np.max(np.abs(P(1j * w) - np.moveaxis(Pc(1j * w), -1, 0))):.2e}")
    except ImportError:
        print("python-control not installed")

    wb, wb_half = fracpp.tf_matrix(WB), fracpp.tf_matrix(EX2)
    print(f"fracpp RGA(jw), 2x2, 1000 frequencies: {timeit(lambda: fracpp.rga(P, omega=w)) * 1e3:.3f} ms")
    try:
        def rga_control():
            G = np.moveaxis(Pc(1j * w), -1, 0)
            return G * np.swapaxes(np.linalg.inv(G), -1, -2)
        print(f"python-control + numpy RGA(jw), same: {timeit(rga_control) * 1e3:.3f} ms")
    except NameError:
        pass
    ex2 = fracpp.tf_matrix(EX2)
    for method in ("ideal", "simplified", "inverted"):
        print(f"fracpp decoupler(example 2, {method!r}): {timeit(lambda: fracpp.decoupler(ex2, method)) * 1e3:.3f} ms")
    lam, lam_half = fracpp.rga(wb, omega=w), fracpp.rga(wb_half, omega=w)
    print(f"static RGA lambda_11 Wood-Berry: {fracpp.rga(wb)[0, 0]:.4f} (published 2.0094)")
    for k in (0, 400, 600, 800, 999):
        print(f"  w={w[k]:8.3g}  |lambda_11| integer {abs(lam[0, 0, k]):.4f}  half order {abs(lam_half[0, 0, k]):.4f}")

    s = 1j * w
    results = {}
    for name, spec in (("example 1", EX1), ("example 2", EX2)):
        Pm = fracpp.tf_matrix(spec)
        for method in ("ideal", "simplified", "inverted"):
            r = fracpp.decoupler(Pm, method)
            results[name, method] = (Pm, r)
            if r.D is None and method != "inverted":
                print(f"{name:9s} {method:10s}: {r.message}")
                continue
            PD = Pm(s) @ r(s)
            off = max(np.max(np.abs(PD[:, 0, 1])), np.max(np.abs(PD[:, 1, 0])))
            print(f"{name:9s} {method:10s}: max |off-diagonal of P D| = {off:.2e}; proper={r.proper} "
                  f"causal={r.causal} exact={r.exact}")

    if args.figures is None:
        return
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    args.figures.mkdir(parents=True, exist_ok=True)

    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogx(w, np.abs(lam[0, 0]), label="Wood-Berry (integer order)")
    ax.semilogx(w, np.abs(lam_half[0, 0]), label="modified, half order (example 2)")
    ax.set_xlabel("omega (rad/s)")
    ax.set_ylabel("|lambda_11(j omega)|")
    ax.legend()
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(args.figures / "rga_wood_berry.png", dpi=120)

    fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True)
    Pm, r = results["example 1", "simplified"]
    PD = Pm(s) @ r(s)
    P0 = Pm(s)
    for i in range(2):
        for j in range(2):
            ax = axes[i, j]
            ax.loglog(w, np.abs(P0[:, i, j]), label="P")
            ax.loglog(w, np.maximum(np.abs(PD[:, i, j]), 1e-18), label="P D (simplified)")
            ax.set_title(f"[{i}, {j}]")
            ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend()
    fig.suptitle("Example 1: |P(jw)| and |P(jw) D(jw)|")
    fig.tight_layout()
    fig.savefig(args.figures / "decoupled_frequency.png", dpi=120)

    if hasattr(fracpp, "step_response"):
        t = np.linspace(0, 60, 601)
        fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True)
        for label, sys in (("P", results["example 1", "simplified"][0]),
                           ("P D simplified", results["example 1", "simplified"][0]
                            @ results["example 1", "simplified"][1].D),
                           ("P D inverted", results["example 1", "inverted"][0]
                            @ results["example 1", "inverted"][1].D)):
            try:
                resp = fracpp.step_response(sys, t)
            except (ValueError, TypeError) as e:
                print(f"step_response({label}): {e}")
                continue
            y = np.asarray(resp.outputs)
            for i in range(2):
                for j in range(2):
                    axes[i, j].plot(resp.time, y[i, j], label=label)
        for i in range(2):
            for j in range(2):
                axes[i, j].set_title(f"y{i + 1} <- u{j + 1}")
                axes[i, j].grid(True, alpha=0.3)
        axes[0, 0].legend()
        fig.suptitle("Example 1: open-loop step responses before and after decoupling")
        fig.tight_layout()
        fig.savefig(args.figures / "decoupled_step.png", dpi=120)

        P2, r2 = results["example 2", "simplified"]
        t2 = np.linspace(0, 120, 481)
        fig, axes = plt.subplots(2, 2, figsize=(8, 6), sharex=True)
        for label, sys in (("P", P2), ("P D simplified, eq. 4.20 delays", P2 @ r2.D)):
            resp = sys.step_response(t2)  # FotfSum elements term by term
            y = np.asarray(resp.outputs)
            for i in range(2):
                for j in range(2):
                    axes[i, j].plot(resp.time, y[i, j], label=label)
                    axes[i, j].set_title(f"y{i + 1} <- u{j + 1}")
                    axes[i, j].grid(True, alpha=0.3)
        axes[0, 0].legend()
        fig.suptitle("Example 2 (half-order Wood-Berry): step responses, simplified decoupling")
        fig.tight_layout()
        fig.savefig(args.figures / "decoupled_step_example2.png", dpi=120)
    print(f"figures in {args.figures}")


if __name__ == "__main__":
    main()
