"""The showcase behind ``make demo`` (``python -m fracpp demo``).

1. fracpp's fractional-calculus core: a few results against their closed forms and three
   figures (Mittag-Leffler relaxation curves, a fractional derivative against its closed form,
   the Bode plot of an Oustaloup approximation of s^0.5 against the ideal operator and the
   band-limited operator it tends to, with its phase ripple per order N).
2. The lab: the Peltier emulator is started faster than real time and the workflow of
   dissertation section 7.1 runs on the 2x2 platform through the real serial protocol
   (:func:`fracpp.lab.workflow.platform_workflow`): identification, validation on a fresh
   record, controller design (decoupled FO-PI, SIMC PI, FO MPC, integer MPC) and every
   controller in closed loop; the report goes to ``<out>/lab/report.md`` and ``report.html``.
"""
from __future__ import annotations

import math
import pathlib

import numpy as np


def _figure():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


#: Device-to-wall time factor of the demo's emulator run (declared in the report).
DEMO_SPEED = 100.0


def run_demo(out: str = "out", lab: bool = True, speed: float | None = None,
             quick: bool = False, lockstep: bool = False, seed: int = 1) -> list[pathlib.Path]:
    """Run the showcase, print its figures of merit and return the paths written.

    Parameters
    ----------
    out : folder
    lab : bool
        Also run the section-7.1 workflow on the emulator (``<out>/lab``).
    speed : float, optional
        Emulator time factor (default :data:`DEMO_SPEED`).
    quick : bool
        A reduced workflow (one element, short checks) for tests.
    lockstep : bool
        Run the emulator in lockstep (its clock advances only while the host waits): the
        report is then the same on every run and machine, produced as fast as the host goes.
    seed : int
        The emulators' seed (:func:`run_lab_demo`).
    """
    import fracpp

    plt = _figure()
    folder = pathlib.Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    written = []

    print(f"fracpp {fracpp.__version__} (SUNDIALS {fracpp.sundials_version()}, "
          f"NLopt {fracpp.nlopt_version()})")

    # 1. Mittag-Leffler: closed forms, then the relaxation curves E_alpha(-t^alpha).
    x = np.linspace(-10.0, 2.0, 7)
    checks = {
        "E_1,1(x) = exp(x)": (fracpp.mittag_leffler(x, 1.0), np.exp(x)),
        "E_2,1(-x^2) = cos(x)": (fracpp.mittag_leffler(-(x**2), 2.0), np.cos(x)),
        "E_1,2(x) = (e^x - 1)/x": (fracpp.mittag_leffler(x[x != 0], 1.0, 2.0),
                                   np.expm1(x[x != 0]) / x[x != 0]),
    }
    print("\nMittag-Leffler closed forms (max relative error):")
    for name, (got, exact) in checks.items():
        print(f"  {name:28s} {np.max(np.abs(got - exact) / np.abs(exact)):.2e}")
    print(f"  E_1/2(-30) = {fracpp.mittag_leffler(-30.0, 0.5):.16e}  (erfcx(30), where "
          "exp(900)*erfc(30) overflows)")

    t = np.linspace(0.0, 10.0, 1001)
    fig, ax = plt.subplots(figsize=(6, 4))
    for alpha in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 1.75):
        ax.plot(t, fracpp.mittag_leffler(-(t**alpha), alpha), label=f"alpha = {alpha}")
    ax.set(xlabel="t", ylabel="E_alpha(-t^alpha)", title="Mittag-Leffler relaxation")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    written.append(folder / "mittag_leffler.png")
    fig.savefig(written[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)

    # 2. The dissertation's table 2.5 problems: D^0.5 (3t) and I^0.75 sqrt(t), h = 0.01 on [0, 5].
    dt = 0.01
    t = np.arange(501) * dt
    d_exact = 3 * math.gamma(2) / math.gamma(1.5) * np.sqrt(t)
    i_exact = math.gamma(1.5) / math.gamma(2.25) * t**1.25
    print("\nTable 2.5 problems, sum of absolute errors over 501 points "
          "(published: glfdiff 1.82 / 2.12, FIT 0.0000 / 0.0743):")
    for method in fracpp.calculus.METHODS:
        e1 = np.sum(np.abs(fracpp.frac_derivative(3 * t, 0.5, dt, method=method) - d_exact))
        e2 = np.sum(np.abs(fracpp.frac_integral(np.sqrt(t), 0.75, dt, method=method) - i_exact))
        print(f"  {method:22s} D^0.5(3t): {e1:.3e}   I^0.75(sqrt t): {e2:.3e}")
    d_gl = fracpp.frac_derivative(3 * t, 0.5, dt, method="gl")
    d_best = fracpp.frac_derivative(3 * t, 0.5, dt)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    ax1.plot(t, d_exact, "k", lw=2, label="closed form 3 sqrt(t) / Gamma(1.5)")
    ax1.plot(t, d_best, "--", label="fracpp default")
    ax1.set(ylabel="D^0.5 (3t)")
    ax1.legend(fontsize=8)
    floor = 1e-17  # exact zeros drawn at the floor of double precision
    ax2.semilogy(t[1:], np.maximum(np.abs(d_gl - d_exact)[1:], floor), label="Grunwald-Letnikov")
    ax2.semilogy(t[1:], np.maximum(np.abs(d_best - d_exact)[1:], floor), label="default (lubich2)")
    ax2.set(xlabel="t", ylabel="|error|", ylim=(floor / 2, None))
    ax2.legend(fontsize=8)
    written.append(folder / "frac_derivative.png")
    fig.savefig(written[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)

    # 3. Oustaloup approximation of s^0.5 over [0.01, 100] rad/s, N = 2 (and N = 5).
    omega = np.logspace(-4, 4, 400)
    ideal = (1j * omega) ** 0.5
    wb, wh = 0.01, 100.0
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(6, 7.5), sharex=True)
    ax1.semilogx(omega, 20 * np.log10(np.abs(ideal)), "k", lw=2, label="(j omega)^0.5")
    ax2.semilogx(omega, np.degrees(np.angle(ideal)), "k", lw=2)
    ax2.semilogx(omega, band_limited_phase_deg(omega, 0.5, wb, wh), "k:", lw=1.5,
                 label="band-limited 0.5 [atan(w/wb) - atan(w/wh)]")
    print(f"\nOustaloup approximation of s^0.5 on [{wb:g}, {wh:g}] rad/s:")
    for order in (2, 5):
        g = fracpp.oustaloup(0.5, omega_b=wb, omega_h=wh, order=order)
        mag, phase, _ = g.frequency_response(omega)
        ax1.semilogx(omega, 20 * np.log10(mag), "--", label=f"Oustaloup N = {order}")
        ax2.semilogx(omega, np.degrees(phase), "--")
        ax3.semilogx(omega, np.degrees(phase) - band_limited_phase_deg(omega, 0.5, wb, wh), "--",
                     label=f"N = {order} against the band-limited operator")
        band = (omega >= 0.1) & (omega <= 10)
        report = g.error_report(omega[band], alpha=0.5)
        print(f"  N = {order}: phase at 1 rad/s {np.degrees(g.frequency_response(1.0).phase):.8f}"
              f" deg; on [0.1, 10] rad/s max error {report.max_abs_magnitude_db:.3f} dB, "
              f"{report.max_abs_phase_deg:.3f} deg")
    _explain_oustaloup(fracpp, 0.5, wb, wh)
    ax1.set(ylabel="magnitude (dB)", title="Oustaloup approximation of s^0.5 on [0.01, 100] rad/s")
    ax1.legend(fontsize=8)
    ax2.set(ylabel="phase (deg)")
    ax2.legend(fontsize=8)
    ax3.axhline(0.0, color="k", lw=0.8)
    ax3.set(xlabel="omega (rad/s)", ylabel="phase ripple (deg)", xlim=(1e-3, 1e3), ylim=(-2, 2))
    ax3.legend(fontsize=8)
    for ax in (ax1, ax2, ax3):
        ax.grid(True, which="both", alpha=0.3)
    written.append(folder / "oustaloup_bode.png")
    fig.savefig(written[-1], dpi=120, bbox_inches="tight")
    plt.close(fig)

    print("\nFigures: " + ", ".join(str(p) for p in written))
    if lab:
        written += run_lab_demo(folder / "lab", speed=speed, quick=quick, lockstep=lockstep,
                                seed=seed)
    return written


def band_limited_phase_deg(omega, alpha, omega_b, omega_h):
    """Phase in degrees of the band-limited operator ((1 + s/omega_b) / (1 + s/omega_h))^alpha,
    alpha [atan(w / omega_b) - atan(w / omega_h)]: what Oustaloup's filter approximates as N grows
    (its phase reaches alpha 90 deg only for omega_b << w << omega_h)."""
    omega = np.asarray(omega, dtype=float)
    return np.degrees(alpha * (np.arctan(omega / omega_b) - np.arctan(omega / omega_h)))


#: Orders of the ripple table and the wider band of the demo's Oustaloup explanation.
RIPPLE_ORDERS = (2, 3, 5, 8)
WIDE_BAND = (1e-4, 1e4)
#: Its order: twice N = 5 for twice the decades, the same density of zeros and poles.
WIDE_ORDER = 10


def _explain_oustaloup(fracpp, alpha, wb, wh):
    """Why N = 5 reads further from alpha 90 deg at 1 rad/s than N = 2: printed numbers."""
    grid = np.logspace(np.log10(wb), np.log10(wh), 4001)
    inner = np.logspace(-1.0, 1.0, 2001)  # [0.1, 10] rad/s, its ends included
    target = band_limited_phase_deg(grid, alpha, wb, wh)
    at1 = float(band_limited_phase_deg(1.0, alpha, wb, wh))
    print(f"  Why N = 5 reads further from {alpha * 90:g} deg at 1 rad/s than N = 2: as N grows the "
          f"filter tends to the band-limited\n  operator ((1 + s/wb)/(1 + s/wh))^{alpha:g}, whose "
          f"phase {alpha:g} [atan(w/wb) - atan(w/wh)] is {at1:.4f} deg at 1 rad/s, not "
          f"{alpha * 90:g}; around it\n  the phase ripples with 2N + 1 maxima, and N = 2 has a "
          "ripple peak at 1 rad/s (the band's geometric centre).")
    print(f"  Phase on [{wb:g}, {wh:g}] rad/s, max |error| in deg:\n"
          "     N   ripple (vs band-limited)   vs band-limited at 1 rad/s   "
          f"vs {alpha * 90:g} deg on [0.1, 10]")
    for order in RIPPLE_ORDERS:
        g = fracpp.oustaloup(alpha, omega_b=wb, omega_h=wh, order=order)
        phase = np.degrees(g.frequency_response(grid).phase)
        peak = float(np.degrees(g.frequency_response(1.0).phase)) - at1
        mid = np.degrees(g.frequency_response(inner).phase)
        print(f"    {order:2d}   {np.max(np.abs(phase - target)):24.4f}   {peak:+26.4f}   "
              f"{np.max(np.abs(mid - alpha * 90)):18.4f}")
    lo, hi = WIDE_BAND
    g = fracpp.oustaloup(alpha, omega_b=lo, omega_h=hi, order=WIDE_ORDER)
    phase = np.degrees(g.frequency_response(inner).phase)
    print(f"  A wider band [{lo:g}, {hi:g}] rad/s, N = {WIDE_ORDER} (zeros and poles as dense "
          f"as N = 5 on [{wb:g}, {wh:g}]): phase at 1 rad/s "
          f"{float(np.degrees(g.frequency_response(1.0).phase)):.4f} deg (band-limited "
          f"{float(band_limited_phase_deg(1.0, alpha, lo, hi)):.4f}), max error against "
          f"{alpha * 90:g} deg on [0.1, 10] rad/s {np.max(np.abs(phase - alpha * 90)):.4f} deg")


#: Device-to-wall time factor of the demo's closed-loop runs (a second emulator): a tick of
#: 0.2 device s is then 10 ms of wall time, room for the host loop and the MPC's solve on a
#: loaded 2-core machine (at the identification's x100 it would be 2 ms).
DEMO_CONTROL_SPEED = 20.0


def run_lab_demo(out, speed=None, quick=False, lockstep=False, control_speed=None, seed=1,
                 result=False):
    """The section-7.1 workflow on the emulator, from the experiments to the controllers
    running in closed loop; returns the report and figure paths.

    The identification and validation run on an emulator at ``speed`` (default
    :data:`DEMO_SPEED`), the closed-loop runs on a second one at ``control_speed`` (default
    :data:`DEMO_CONTROL_SPEED`), the same plant, seeded ``seed`` and ``seed + 1`` (noise,
    sensor read errors). ``quick``: one element, no validation or control (for tests).
    ``result``: return the :class:`~fracpp.lab.workflow.WorkflowResult` instead.
    """
    from .lab import connect
    from .lab.workflow import DEFAULT_RELAY, platform_workflow
    from .lab.workflow_report import metrics_markdown

    speed = DEMO_SPEED if speed is None else float(speed)
    control_speed = DEMO_CONTROL_SPEED if control_speed is None else float(control_speed)
    clock = ("in lockstep with the host" if lockstep else
             f"at x{speed:g} real time (closed loop at x{control_speed:g})")
    print(f"\nLab: starting the Peltier emulator {clock}; the section-7.1 workflow through the "
          "serial protocol: identification, validation, design, closed-loop runs")
    kw = dict(inputs=(0,), outputs=(0,), ambient_duration=10.0, settle=0.0,
              relay=dict(DEFAULT_RELAY, precondition=100.0)) if quick else {}
    # generous link timeouts: on a loaded machine the emulator thread can be late to answer
    link = dict(in_process=True, timeout=0.2, retries=5, lockstep=lockstep)
    with connect("emulator", speed=speed, seed=int(seed), **link) as board, \
            connect("emulator", speed=control_speed, seed=int(seed) + 1, **link) as control:
        res = platform_workflow(board, out, progress=lambda text: print(f"  {text}", flush=True),
                                control_board=control, **kw)
    print(f"  {'ok' if res.success else 'INCOMPLETE'}: {res.message}")
    if res.runs is not None:
        from .lab.closed_loop import winner

        print("\n" + metrics_markdown(res.runs) + "\n")
        print("  " + winner(res.runs.runs)[1])
    print(f"  {res.device_seconds:.0f} s of device time in {res.wall_seconds:.1f} s wall")
    print(f"  report: {res.report_md}, {res.report_html}")
    if result:
        return res
    return [res.report_md, res.report_html] + list(res.figures)
