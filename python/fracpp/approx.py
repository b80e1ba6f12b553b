"""Rational and discrete approximations of the fractional operator ``s**alpha``.

Continuous approximations over a band ``[omega_b, omega_h]`` (:func:`oustaloup`,
:func:`refined_oustaloup`, :func:`matsuda`, :func:`carlson`) return a :class:`Zpk`.
Discrete approximations with sampling time ``dt`` (:func:`cfe`, :func:`gl_fir`, :func:`irid`)
return a :class:`DiscreteTf` in powers of ``z**-1``. :class:`SosFilter` and :class:`FirFilter`
run them in real time (the C++ objects allocate at construction, never per sample).

Frequency responses follow python-control's convention: ``sys.frequency_response(omega)``
returns a :class:`FrequencyResponse` that unpacks as ``magnitude, phase, omega`` with the phase in
radians; ``sys(s)`` evaluates the transfer function at complex points.
"""
from __future__ import annotations

import numbers
from typing import NamedTuple

import numpy as np

from . import _core
from ._validate import integer, real, vector

__all__ = [
    "Zpk", "DiscreteTf", "SosFilter", "FirFilter", "FrequencyResponse", "ApproximationError",
    "oustaloup", "refined_oustaloup", "matsuda", "carlson", "cfe", "gl_fir", "irid", "tf_to_sos",
]








def _omega(omega):
    """omega as a flat float array plus the shape to restore."""
    try:
        w = np.asarray(omega, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("omega must be an array of real numbers") from None
    if w.size == 0:
        raise ValueError("omega must not be empty")
    return np.ascontiguousarray(w.ravel()), w.shape


class FrequencyResponse(NamedTuple):
    """Frequency response; unpacks as ``magnitude, phase, omega`` (phase in radians).

    ``response`` gives the complex values ``magnitude * exp(1j * phase)``.
    """

    magnitude: np.ndarray
    phase: np.ndarray
    omega: np.ndarray

    @property
    def response(self):
        return self.magnitude * np.exp(1j * self.phase)


class ApproximationError(NamedTuple):
    """Error of an approximation against ``(1j * omega)**alpha`` at each omega.

    ``magnitude_db`` = 20 log10 |H| - 20 alpha log10 omega; ``phase_deg`` = arg(H / (j omega)^alpha)
    in degrees, wrapped to (-180, 180]; the maxima are over |.|.
    """

    omega: np.ndarray
    magnitude_db: np.ndarray
    phase_deg: np.ndarray
    max_abs_magnitude_db: float
    max_abs_phase_deg: float


def _error(d, shape):
    return ApproximationError(d["omega"].reshape(shape), d["magnitude_db"].reshape(shape),
                              d["phase_deg"].reshape(shape), float(d["max_abs_magnitude_db"]),
                              float(d["max_abs_phase_deg"]))


class _Approximation:
    """What the continuous and discrete approximation models share: the wrapped core object and
    the order ``alpha`` they approximate (if recorded)."""

    @classmethod
    def _wrap(cls, impl, alpha=None):
        obj = cls.__new__(cls)
        obj._impl = impl
        obj.alpha = alpha
        return obj

    def _alpha(self, alpha):
        if alpha is None:
            if self.alpha is None:
                raise ValueError("alpha must be given: this model does not record the order it approximates")
            return self.alpha
        return real(alpha, "alpha")


class Zpk(_Approximation):
    """Continuous-time SISO zero-pole-gain model ``gain * prod(s - zeros) / prod(s - poles)``.

    Complex zeros and poles must come in conjugate pairs (real coefficients).

    Parameters
    ----------
    zeros, poles : array_like of complex
    gain : float
    alpha : float, optional
        The order of ``s**alpha`` this model approximates, if any; the default for
        :meth:`error_report`.

    Examples
    --------
    >>> g = fracpp.Zpk([-1.0], [-10.0], 10.0)
    >>> complex(g(0.0))
    (1+0j)
    """

    def __init__(self, zeros, poles, gain, alpha=None):
        self._impl = _core.Zpk(vector(zeros, "zeros", dtype=complex), vector(poles, "poles", dtype=complex),
                               real(gain, "gain"))
        self.alpha = None if alpha is None else float(alpha)

    @property
    def zeros(self):
        return np.array(self._impl.zeros)

    @property
    def poles(self):
        return np.array(self._impl.poles)

    @property
    def gain(self):
        return self._impl.gain

    def __call__(self, s):
        """G(s) at complex point(s) s; a scalar in gives a scalar out."""
        a = np.asarray(s, dtype=complex)
        out = np.asarray(self._impl.evaluate(np.ascontiguousarray(a.ravel()))).reshape(a.shape)
        return out[()] if a.ndim == 0 else out

    def frequency_response(self, omega):
        """Magnitude, unwrapped phase (rad) and omega of G(j omega).

        The phase is the sum of the factors' arguments, so it is continuous in omega.
        """
        w, shape = _omega(omega)
        return FrequencyResponse(np.asarray(self._impl.magnitude(w)).reshape(shape),
                                 np.asarray(self._impl.phase(w)).reshape(shape), w.reshape(shape))

    def error_report(self, omega, alpha=None):
        """Magnitude (dB) and phase (deg) error against ``(1j*omega)**alpha`` (see ApproximationError)."""
        alpha = self._alpha(alpha)
        w, shape = _omega(omega)
        return _error(_core.approximation_error_continuous(self._impl, alpha, w), shape)

    def dc_gain(self):
        """G(0) (inf for a pole at the origin)."""
        return self._impl.dc_gain()

    def is_stable(self):
        return self._impl.is_stable()

    def is_minimum_phase(self):
        return self._impl.is_minimum_phase()

    def inverse(self):
        """1/G."""
        return Zpk._wrap(self._impl.inverse(), None if self.alpha is None else -self.alpha)

    def __mul__(self, other):
        """Series connection with another Zpk, or scaling by a real number."""
        if isinstance(other, Zpk):
            return Zpk(np.concatenate([self.zeros, other.zeros]), np.concatenate([self.poles, other.poles]),
                       self.gain * other.gain)
        if isinstance(other, numbers.Real):
            return Zpk(self.zeros, self.poles, self.gain * float(other), self.alpha)
        return NotImplemented

    __rmul__ = __mul__

    def __truediv__(self, other):
        if isinstance(other, Zpk):
            return self * other.inverse()
        if isinstance(other, numbers.Real):
            return self * (1.0 / float(other))
        return NotImplemented

    def to_ss(self):
        """Real realization ``(A, B, C, D)``: a cascade of first- and second-order sections.

        Usable with python-control: ``control.ss(*g.to_ss())``.
        """
        return tuple(np.array(m) for m in self._impl.to_state_space())

    def to_filter(self, dt, prewarp_omega=None):
        """Tustin-discretized :class:`SosFilter` (optionally prewarped at ``prewarp_omega`` rad/s)."""
        return SosFilter.from_zpk(self, dt, prewarp_omega)

    def __repr__(self):
        return f"Zpk(zeros={self.zeros!r}, poles={self.poles!r}, gain={self.gain!r})"


class DiscreteTf(_Approximation):
    """Discrete transfer function ``num(z**-1) / den(z**-1)`` with sampling time ``dt``.

    Parameters
    ----------
    num, den : array_like
        Coefficients of ascending powers of ``z**-1`` (scipy.signal.lfilter's ``b``, ``a``).
    dt : float
        Sampling time in seconds.
    alpha : float, optional
        The order of ``s**alpha`` it approximates, if any.
    """

    def __init__(self, num, den, dt, alpha=None):
        self._impl = _core.DiscreteTf(vector(num, "num"), vector(den, "den"), real(dt, "dt"))
        self.alpha = None if alpha is None else float(alpha)

    @property
    def num(self):
        return np.array(self._impl.num)

    @property
    def den(self):
        return np.array(self._impl.den)

    @property
    def dt(self):
        return self._impl.dt

    def __call__(self, z):
        """H(z) at complex point(s) z."""
        z = np.asarray(z, dtype=complex)
        x = 1.0 / z
        out = np.polyval(self.num[::-1], x) / np.polyval(self.den[::-1], x)
        return out[()] if z.ndim == 0 else out

    def frequency_response(self, omega):
        """Magnitude, phase (rad, wrapped to (-pi, pi]) and omega of H(exp(j omega dt))."""
        w, shape = _omega(omega)
        h = np.asarray(self._impl.frequency_response(w)).reshape(shape)
        return FrequencyResponse(np.abs(h), np.angle(h), w.reshape(shape))

    def error_report(self, omega, alpha=None):
        """Magnitude (dB) and phase (deg) error against ``(1j*omega)**alpha``, omega in (0, pi/dt)."""
        alpha = self._alpha(alpha)
        w, shape = _omega(omega)
        return _error(_core.approximation_error_discrete(self._impl, alpha, w), shape)

    def poles(self):
        """Poles in the z plane."""
        return np.array(self._impl.poles())

    def zeros(self):
        """Zeros in the z plane."""
        return np.array(self._impl.zeros())

    def is_stable(self):
        return self._impl.is_stable()

    def is_minimum_phase(self):
        return self._impl.is_minimum_phase()

    def to_sos(self):
        """Second-order sections, rows ``[b0, b1, b2, a0, a1, a2]`` (scipy.signal layout)."""
        return tf_to_sos(self.num, self.den)

    def to_filter(self):
        """A real-time filter: :class:`FirFilter` for an FIR, else :class:`SosFilter`."""
        if self._impl.is_fir():
            return FirFilter(self.num / self.den[0])
        return SosFilter(self.to_sos())

    def __repr__(self):
        return f"DiscreteTf(num={self.num!r}, den={self.den!r}, dt={self.dt!r})"


class _RealTimeFilter:
    def process(self, x):
        """Filter a sample (float in, float out) or a 1-D array (array out), continuing the state.

        The block is processed in C++ (no Python loop per sample).
        """
        if isinstance(x, float):  # the fast path for a per-sample loop in Python
            return self._impl.process_sample(x)
        if np.ndim(x) == 0:
            return self._impl.process_sample(real(x, "x"))
        a = np.asarray(x, dtype=float)
        if a.ndim != 1:
            raise ValueError(f"x must be a scalar or 1-D, got shape {a.shape}")
        return np.asarray(self._impl.process_block(np.ascontiguousarray(a)))

    def reset(self):
        """Return to rest (zero state)."""
        self._impl.reset()


class SosFilter(_RealTimeFilter):
    """Real-time cascade of second-order sections with its state kept inside.

    Parameters
    ----------
    sos : array_like, shape (n_sections, 6)
        Rows ``[b0, b1, b2, a0, a1, a2]`` as in scipy.signal (``sosfilt`` gives the same output).

    Examples
    --------
    >>> f = fracpp.cfe(alpha=0.5, dt=0.01, rule="tustin", order=5).to_filter()
    >>> y = f.process(np.ones(100))    # block, in C++
    >>> y_next = f.process(1.0)        # one more sample
    """

    def __init__(self, sos):
        s = np.asarray(sos, dtype=float)
        if s.ndim != 2 or s.shape[1] != 6:
            raise ValueError(f"sos must have shape (n_sections, 6), got {s.shape}")
        self._impl = _core.SosFilter(np.ascontiguousarray(s))

    @classmethod
    def from_tf(cls, num, den):
        """From ``num(z**-1) / den(z**-1)`` through the roots (poles paired with nearest zeros)."""
        return cls(tf_to_sos(num, den))

    @classmethod
    def from_zpk(cls, system, dt, prewarp_omega=None):
        """Tustin (bilinear) discretization of a continuous :class:`Zpk`.

        With ``prewarp_omega`` (rad/s, in (0, pi/dt)) the discrete response equals the continuous one
        exactly at that frequency.
        """
        if not isinstance(system, Zpk):
            raise ValueError("system must be a fracpp.Zpk")
        pw = 0.0 if prewarp_omega is None else real(prewarp_omega, "prewarp_omega")
        if prewarp_omega is not None and not pw > 0.0:
            raise ValueError(f"prewarp_omega must be > 0, got {pw}")
        return cls(_core.tustin_sos(system._impl, real(dt, "dt"), pw))

    @property
    def sos(self):
        return np.ascontiguousarray(self._impl.sos)

    @property
    def n_sections(self):
        return self._impl.n_sections

    def frequency_response(self, omega, dt):
        """Magnitude, phase (rad) and omega of the cascade for sampling time ``dt``."""
        w, shape = _omega(omega)
        h = np.asarray(_core.sos_frequency_response(self._impl.sos, real(dt, "dt"), w)).reshape(shape)
        return FrequencyResponse(np.abs(h), np.angle(h), w.reshape(shape))


class FirFilter(_RealTimeFilter):
    """Real-time FIR filter ``y[n] = sum_k taps[k] x[n-k]`` (circular buffer, no allocation per sample)."""

    def __init__(self, taps):
        self._impl = _core.FirFilter(vector(taps, "taps"))

    @property
    def taps(self):
        return np.array(self._impl.taps)


def tf_to_sos(num, den):
    """Second-order sections of ``num(z**-1) / den(z**-1)`` (rows ``[b0, b1, b2, a0, a1, a2]``)."""
    return np.ascontiguousarray(_core.tf_to_sos(vector(num, "num"), vector(den, "den")))


def oustaloup(alpha, omega_b, omega_h, order=5):
    """Oustaloup's recursive approximation of ``s**alpha`` on ``[omega_b, omega_h]`` (FOMCON convention).

    ``2*order + 1`` zero/pole pairs, ``w_z,k = omega_b * mu**((k + order + (1 - alpha)/2)/(2 order + 1))``,
    ``w_p,k`` likewise with ``1 + alpha``, ``mu = omega_h/omega_b``, gain ``omega_h**alpha``
    (Oustaloup et al. 2000). For ``|alpha| >= 1`` the nearest integer power is split off as roots at
    the origin.

    Parameters
    ----------
    alpha : float
        Order in [-10, 10]; negative is a fractional integrator.
    omega_b, omega_h : float
        Band edges in rad/s, ``0 < omega_b < omega_h``.
    order : int
        N in [1, 50].

    Returns
    -------
    Zpk

    Examples
    --------
    >>> g = fracpp.oustaloup(alpha=0.5, omega_b=0.01, omega_h=100, order=2)
    >>> np.round(-g.zeros.real, 6).tolist()
    [0.015849, 0.1, 0.630957, 3.981072, 25.118864]
    >>> round(float(np.degrees(g.frequency_response(1.0).phase)), 8)
    45.02266839
    """
    a = real(alpha, "alpha")
    return Zpk._wrap(_core.oustaloup(a, real(omega_b, "omega_b"), real(omega_h, "omega_h"),
                                     integer(order, "order")), a)


def refined_oustaloup(alpha, omega_b, omega_h, order=5, b=10.0, d=9.0):
    """Refined Oustaloup filter (Xue, Zhao & Chen 2006) of ``s**alpha``.

    ``(d wh / b)^alpha (d s^2 + b wh s) / (d (1-alpha) s^2 + b wh s + d alpha)
    prod_{k=-N}^{N} (s + w'_k) / (s + w_k)`` with ``w_k = (b wh / d)^((alpha + 2k) / (2N + 1))`` and
    ``w'_k = (d wb / b)^((alpha - 2k) / (2N + 1))``, as published (and documented by FOMCON's
    ``new_fod``). Its phase is flatter than Oustaloup's, but the published gain leaves a mid-band
    magnitude offset (-0.91 dB for alpha = 0.5, the defaults and band [1e-3, 1e3]): prefer
    :func:`oustaloup` where the gain matters. A negative fractional part is the inverse of the
    approximation of ``-alpha`` (pole at the origin).

    Parameters
    ----------
    alpha : float
    omega_b, omega_h : float
    order : int
    b, d : float
        Positive weights (defaults 10 and 9).

    Returns
    -------
    Zpk
    """
    a = real(alpha, "alpha")
    return Zpk._wrap(_core.refined_oustaloup(a, real(omega_b, "omega_b"), real(omega_h, "omega_h"),
                                             integer(order, "order"), real(b, "b"), real(d, "d")), a)


def matsuda(alpha, omega_b, omega_h, order=5):
    """Matsuda & Fujii (1993) approximation of ``s**alpha``.

    Thiele continued-fraction interpolation of ``|(j w)**alpha| = w**alpha`` at ``2*order + 1``
    logarithmically spaced frequencies in ``[omega_b, omega_h]``; numerator and denominator of
    degree ``order``.

    Returns
    -------
    Zpk

    Examples
    --------
    >>> g = fracpp.matsuda(alpha=0.5, omega_b=0.01, omega_h=100, order=4)
    >>> bool(abs(g(1.0) - 1.0) < 1e-12)      # interpolates w**alpha at w = 1
    True
    """
    a = real(alpha, "alpha")
    return Zpk._wrap(_core.matsuda(a, real(omega_b, "omega_b"), real(omega_h, "omega_h"),
                                   integer(order, "order")), a)


def carlson(alpha, iterations=2, omega_c=1.0):
    """Carlson & Halijak (1964) approximation of ``s**alpha`` for ``alpha = +-1/q``.

    Newton iteration ``H <- H ((q-1) H^q + (q+1) x) / ((q+1) H^q + (q-1) x)`` on ``H^q = x`` with
    ``x = s/omega_c``, ``H_0 = 1``. Accurate around ``omega_c``; the band widens with each iteration
    (the degree grows as ``(q+1) deg + 1``, capped at 60).

    Parameters
    ----------
    alpha : float
        ``+-1/q`` with q an integer in [2, 10].
    iterations : int
        In [1, 8].
    omega_c : float
        Centre frequency (rad/s).

    Returns
    -------
    Zpk
    """
    a = real(alpha, "alpha")
    return Zpk._wrap(_core.carlson(a, integer(iterations, "iterations"), real(omega_c, "omega_c")), a)


def cfe(alpha, dt, rule="tustin", order=5):
    """Continued-fraction expansion (dfod1/dfod3 family) of a generating function raised to ``alpha``.

    ``s ~ w(z**-1)`` with rule ``"euler"`` ``(1 - z^-1)/dt``, ``"tustin"`` ``(2/dt)(1 - z^-1)/(1 + z^-1)``
    or ``"al-alaoui"`` ``(8/(7 dt))(1 - z^-1)/(1 + z^-1/7)``; the ``[order/order]`` Pade approximant of
    the power series of ``w**alpha`` (the even convergent of the continued fraction), computed in long
    double (Vinagre, Podlubny et al. 2000; Chen, Vinagre & Podlubny 2004). The results are stable and
    minimum phase for all supported orders (checked in the tests).

    Parameters
    ----------
    alpha : float
        In [-1, 1].
    dt : float
        Sampling time > 0.
    rule : {"tustin", "euler", "al-alaoui"}
    order : int
        Degree of numerator and denominator, in [1, 12].

    Returns
    -------
    DiscreteTf

    Examples
    --------
    >>> h = fracpp.cfe(alpha=0.5, dt=0.001, rule="tustin", order=9)
    >>> h.error_report(np.geomspace(100, 900, 50)).max_abs_magnitude_db < 0.35
    True
    """
    a = real(alpha, "alpha")
    if not isinstance(rule, str):
        raise ValueError(f"rule must be 'euler', 'tustin' or 'al-alaoui', got {rule!r}")
    return DiscreteTf._wrap(_core.cfe(a, real(dt, "dt"), rule.lower(), integer(order, "order")), a)


def gl_fir(alpha, dt, length):
    """Grunwald-Letnikov FIR (power-series expansion of the backward difference, dfod2).

    ``h[k] = dt**-alpha * (-1)**k * binom(alpha, k)``, ``k = 0 .. length-1``. The truncation error of
    the response is at most ``dt**-alpha * sum_{k >= length} |binom(alpha, k)|`` for alpha > 0.

    Parameters
    ----------
    alpha : float
        In [-10, 10].
    dt : float
    length : int
        Number of taps, in [1, 10**6].

    Returns
    -------
    DiscreteTf
        An FIR (``den == [1]``); ``to_filter()`` gives a :class:`FirFilter`.
    """
    a = real(alpha, "alpha")
    return DiscreteTf._wrap(_core.gl_fir(a, real(dt, "dt"), integer(length, "length")), a)


def irid(alpha, dt, order=5, samples=1000):
    """Impulse-response-invariant discretization of ``s**alpha`` (Chen 2008, irid_fod).

    The integrator ``s**-r`` (``r = |alpha|``) has impulse response ``t**(r-1)/Gamma(r)``; its samples
    times dt, ``dt**r k**(r-1)/Gamma(r)``, with ``h[0] = -dt**r zeta(1-r)/Gamma(r)`` (which removes the
    constant term of the low-frequency expansion of their z-transform) are fitted by an IIR of the
    given order (Prony, then Steiglitz-McBride; roots outside the unit circle are reflected in).
    For alpha > 0 the integrator's fit is inverted. Impulse invariance aliases: the approximation is
    good well below Nyquist (about 1 dB / 6 deg over [0.003, 0.3] pi/dt).

    Parameters
    ----------
    alpha : float
        In (-1, 1).
    dt : float
    order : int
        In [1, 20].
    samples : int
        Impulse-response samples fitted, in [4 order, 10**5].

    Returns
    -------
    DiscreteTf
    """
    a = real(alpha, "alpha")
    return DiscreteTf._wrap(_core.irid(a, real(dt, "dt"), integer(order, "order"),
                                       integer(samples, "samples")), a)
