"""Matplotlib helpers for fractional-order systems: Bode, Nyquist, Nichols, root locus, RGA.

Each function draws on the given axes (or a new figure) and returns the axes it used.

>>> import matplotlib; matplotlib.use("Agg")
>>> import fracpp, fracpp.plot
>>> ax_mag, ax_phase = fracpp.plot.bode_plot(fracpp.tf("1/(s^1.5 + 1)"))
"""
from __future__ import annotations

import numpy as np

from ._validate import integer, vector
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


def _bode_omega(sys, omega, omega_limits, omega_num, Hz):
    """The frequencies in rad/s: ``omega`` as given (a two-element list is limits, as in
    python-control), ``omega_limits`` (in Hz when ``Hz``), or the default band."""
    if omega is not None and omega_limits is None and np.ndim(omega) == 1 and len(omega) == 2:
        omega_limits, omega = omega, None
    if omega is not None:
        if omega_limits is not None:
            raise ValueError("give omega or omega_limits, not both")
        return vector(omega, "omega", finite=True)
    num = 1000 if omega_num is None else integer(omega_num, "omega_num", 2)
    if omega_limits is None:
        w = _default_omega(sys)
        return w if omega_num is None else np.logspace(np.log10(w[0]), np.log10(w[-1]), num)
    lim = vector(omega_limits, "omega_limits", size=2, finite=True)
    if not 0 < lim[0] < lim[1]:
        raise ValueError(f"omega_limits must be (low, high) with 0 < low < high, got {list(lim)}")
    if Hz:
        lim = 2 * np.pi * lim
    return np.logspace(np.log10(lim[0]), np.log10(lim[1]), num)


def bode_plot(sys, omega=None, ax=None, dB=True, deg=True, *, omega_limits=None, omega_num=None, Hz=False,
              plot=True, **kwargs):
    """Bode magnitude and phase (unwrapped) of ``sys``.

    Parameters
    ----------
    sys : system
        A Fotf or FotfSum, a SISO python-control ``TransferFunction`` / ``StateSpace``, a string
        or a number.
    omega : array_like, optional
        Frequencies in rad/s (default: six decades around the corner frequencies); a list of
        two values is ``omega_limits``, as in python-control.
    omega_limits : (float, float), optional
        Frequency band, in Hz when ``Hz`` else rad/s, sampled by ``omega_num`` (default 1000)
        log-spaced points.
    Hz : bool
        Frequency axis (and ``omega_limits``) in Hz.
    dB, deg : bool
        Magnitude in dB (else absolute), phase in degrees (else radians).
    plot : bool
        False returns the data without drawing.
    ax : (Axes, Axes), optional
        Magnitude and phase axes; a new figure if omitted.

    Returns
    -------
    (Axes, Axes)
        The magnitude and phase axes; with ``plot=False`` the
        :class:`~fracpp.FrequencyResponse` ``magnitude, phase, omega`` (absolute magnitude,
        phase in radians, omega in rad/s, as python-control's ``plot=False``).
    """
    sys = _system(sys)
    w = _bode_omega(sys, omega, omega_limits, omega_num, Hz)
    response = frequency_response(sys, w)
    if not plot:
        return response
    mag, phase, w = response
    if ax is None:
        _, ax = _plt().subplots(2, 1, sharex=True)
    ax_mag, ax_phase = ax
    f = w / (2 * np.pi) if Hz else w
    with np.errstate(divide="ignore"):
        ax_mag.semilogx(f, 20 * np.log10(mag) if dB else mag, **kwargs)
    ax_phase.semilogx(f, np.degrees(phase) if deg else phase, **kwargs)
    if not dB:
        ax_mag.set_yscale("log")
    ax_mag.set_ylabel("Magnitude (dB)" if dB else "Magnitude")
    ax_phase.set_ylabel("Phase (deg)" if deg else "Phase (rad)")
    ax_phase.set_xlabel("Frequency (Hz)" if Hz else "Frequency (rad/s)")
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
