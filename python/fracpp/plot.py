"""Matplotlib helpers for fractional-order systems: Bode, Nyquist, Nichols, root locus, RGA.

Each function draws on the given axes (or a new figure) and returns the axes it used.

>>> import matplotlib; matplotlib.use("Agg")
>>> import fracpp, fracpp.plot
>>> ax_mag, ax_phase = fracpp.plot.bode_plot(fracpp.tf("1/(s^1.5 + 1)"))
"""
from __future__ import annotations

import numpy as np

from .lti import FotfSum, _as_fotf, frequency_response, root_locus_data
from .mimo import rga

__all__ = ["bode_plot", "nyquist_plot", "nichols_plot", "root_locus_plot", "rga_plot"]


def _plt():
    import matplotlib.pyplot as plt
    return plt


def _system(sys):
    return sys if isinstance(sys, FotfSum) else _as_fotf(sys)


def _default_omega(sys):
    if isinstance(sys, FotfSum):
        return np.unique(np.concatenate([_default_omega(t) for t in sys.terms]))
    # Centre the band on the frequencies where the terms trade dominance (coefficient ratios).
    scales = []
    for c, e in (sys.num_terms(), sys.den_terms()):
        for i in range(1, len(c)):
            de = e[0] - e[i]
            if de > 0 and c[i] != 0 and c[0] != 0:
                scales.append(abs(c[i] / c[0]) ** (1.0 / de))
    lo, hi = (min(scales), max(scales)) if scales else (1.0, 1.0)
    return np.logspace(np.log10(lo) - 3, np.log10(hi) + 3, 1000)


def bode_plot(sys, omega=None, ax=None, dB=True, deg=True, **kwargs):
    """Bode magnitude and phase (unwrapped) of ``sys``.

    Parameters
    ----------
    omega : array_like, optional
        Frequencies in rad/s (default: six decades around the corner frequencies).
    ax : (Axes, Axes), optional
        Magnitude and phase axes; a new figure if omitted.

    Returns
    -------
    (Axes, Axes)
    """
    sys = _system(sys)
    w = _default_omega(sys) if omega is None else np.asarray(omega, dtype=float)
    mag, phase, w = frequency_response(sys, w)
    if ax is None:
        _, ax = _plt().subplots(2, 1, sharex=True)
    ax_mag, ax_phase = ax
    ax_mag.semilogx(w, 20 * np.log10(mag) if dB else mag, **kwargs)
    ax_phase.semilogx(w, np.degrees(phase) if deg else phase, **kwargs)
    ax_mag.set_ylabel("Magnitude (dB)" if dB else "Magnitude")
    ax_phase.set_ylabel("Phase (deg)" if deg else "Phase (rad)")
    ax_phase.set_xlabel("Frequency (rad/s)")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    return ax_mag, ax_phase


def nyquist_plot(sys, omega=None, ax=None, **kwargs):
    """Nyquist curve ``G(jw)`` for w > 0 (solid) and its mirror (dashed), with the point -1."""
    sys = _system(sys)
    w = _default_omega(sys) if omega is None else np.asarray(omega, dtype=float)
    g = sys(1j * w)
    if ax is None:
        _, ax = _plt().subplots()
    (line,) = ax.plot(g.real, g.imag, **kwargs)
    ax.plot(g.real, -g.imag, "--", color=line.get_color())
    ax.plot([-1], [0], "r+", markersize=10)
    ax.set_xlabel("Re")
    ax.set_ylabel("Im")
    ax.grid(True, alpha=0.3)
    return ax


def nichols_plot(sys, omega=None, ax=None, **kwargs):
    """Nichols chart data: magnitude (dB) against unwrapped phase (deg)."""
    sys = _system(sys)
    w = _default_omega(sys) if omega is None else np.asarray(omega, dtype=float)
    mag, phase, _ = frequency_response(sys, w)
    if ax is None:
        _, ax = _plt().subplots()
    ax.plot(np.degrees(phase), 20 * np.log10(mag), **kwargs)
    ax.plot([-180], [0], "r+", markersize=10)
    ax.set_xlabel("Phase (deg)")
    ax.set_ylabel("Magnitude (dB)")
    ax.grid(True, alpha=0.3)
    return ax


def root_locus_plot(sys, plane="s", gains=None, ax=None):
    """Root locus for unit negative feedback with gain K.

    The s-plane view is limited to three times the largest first-sheet pole/zero modulus.

    Parameters
    ----------
    plane : {"s", "w"}
        ``"s"``: first-Riemann-sheet branches in the s plane. ``"w"``: all branches in
        ``w = s**(1/lambda)`` with the first-sheet sector ``|arg w| < pi/lambda`` shaded and the
        stability boundary ``|arg w| = pi/(2 lambda)`` dashed.
    """
    if plane not in ("s", "w"):
        raise ValueError(f"plane must be 's' or 'w', got {plane!r}")
    rl = root_locus_data(sys, gains)
    if ax is None:
        _, ax = _plt().subplots()
    lam = rl.lambda_
    if plane == "w":
        pts = rl.w
        r = 1.2 * max(1.0, np.nanmax(np.abs(pts[np.isfinite(pts)])) if np.isfinite(pts).any() else 1.0)
        th = np.pi / lam
        ax.fill([0, r * np.cos(th), r, r * np.cos(th)], [0, r * np.sin(th), 0, -r * np.sin(th)],
                color="0.9", zorder=0, label="first sheet")
        for a in (np.pi / (2 * lam), -np.pi / (2 * lam)):
            ax.plot([0, r * np.cos(a)], [0, r * np.sin(a)], "k--", lw=0.8)
        for j in range(pts.shape[1]):
            ax.plot(pts[:, j].real, pts[:, j].imag, lw=1)
        ax.plot(rl.poles_w.real, rl.poles_w.imag, "x", color="k", label="open-loop poles")
        ax.plot(rl.zeros_w.real, rl.zeros_w.imag, "o", mfc="none", color="k", label="open-loop zeros")
        ax.set_xlabel("Re w")
        ax.set_ylabel("Im w")
    else:
        for j in range(rl.s.shape[1]):
            branch = np.where(rl.on_first_sheet[:, j], rl.s[:, j], np.nan)
            if np.isfinite(branch).any():
                ax.plot(branch.real, branch.imag, lw=1)
        ax.plot(rl.poles_s.real, rl.poles_s.imag, "x", color="k", label="open-loop poles")
        ax.plot(rl.zeros_s.real, rl.zeros_s.imag, "o", mfc="none", color="k", label="open-loop zeros")
        ax.axvline(0, color="k", lw=0.8)
        # Far branches (s = w**lambda grows fast) would hide the region around the poles.
        ref = np.concatenate([np.abs(rl.poles_s), np.abs(rl.zeros_s), [1.0]])
        r = 3 * np.max(ref[np.isfinite(ref)])
        ax.set_xlim(-r, r)
        ax.set_ylim(-r, r)
        ax.set_xlabel("Re s")
        ax.set_ylabel("Im s")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_title(f"root locus, {plane} plane (lambda = {lam})")
    ax.legend(loc="best", fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax


def rga_plot(sys, omega=None, ax=None):
    """Magnitudes of the frequency-dependent RGA elements |lambda_ij(j omega)| (dissertation
    4.2.5, eq. 4.23) of a square :class:`~fracpp.TfMatrix` versus omega; returns the axes."""

    w = np.logspace(-3, 2, 400) if omega is None else np.asarray(omega, dtype=float)
    lam = rga(sys, w)
    if ax is None:
        _, ax = _plt().subplots()
    n = lam.shape[0]
    for i in range(n):
        for j in range(n):
            ax.semilogx(w, np.abs(lam[i, j]), label=f"lambda_{i + 1}{j + 1}")
    ax.set(xlabel="omega (rad/s)", ylabel="|RGA element|", title="Relative gain array")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    return ax
