"""MIMO transfer-function matrices, the relative gain array and decouplers (dissertation 4.2).

Build a matrix of SISO elements (each a :class:`~fracpp.Fotf` with its own delay, or a number)
with :func:`tf_matrix`:

>>> import fracpp
>>> P = fracpp.tf_matrix([["12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"],
...                       ["6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"]])
>>> round(float(fracpp.rga(P)[0, 0]), 4)
2.0094
>>> result = fracpp.decoupler(P, method="simplified")   # eq. 4.14 with the delays of eq. 4.20

The matrix, its evaluation, the RGA and the decoupler designs are C++ (``fracpp::mimo``); this
module wraps them. A sum of differently delayed products is kept exactly as a
:class:`~fracpp.FotfSum`.
"""
from __future__ import annotations

import numbers
from typing import NamedTuple

import numpy as np

from . import _core
from .approx import FrequencyResponse, SosFilter, Zpk, oustaloup
from .lti import Fotf, FotfSum, tf

__all__ = ["TfMatrix", "tf_matrix", "rga", "rga_pairing", "RgaPairing", "decoupler", "Decoupler",
           "simplified_decoupler", "realize_filter", "RealizedFilter"]


def _element(x, where):
    if isinstance(x, (Fotf, FotfSum)):
        return x
    if isinstance(x, str):
        return tf(x)
    if isinstance(x, numbers.Real) and not isinstance(x, bool):
        return tf(float(x))
    if isinstance(x, np.ndarray) and x.ndim == 0:
        return tf(float(x))
    raise ValueError(f"element {where} must be a Fotf, FotfSum, string or real number, got {x!r}")


def _wrap_element(c):
    return Fotf._wrap(c) if isinstance(c, _core.Fotf) else FotfSum._wrap(c)


def _names(names, n, what):
    if names is None:
        return []
    names = [str(x) for x in names]
    if not names:
        raise ValueError(f"{what} must have {n} names, got 0")
    return names


class TfMatrix:
    """Matrix of SISO transfer functions ``P[i, j]`` from input j to output i.

    Parameters
    ----------
    elements : nested list, ``noutputs`` rows of ``ninputs`` entries
        Each a :class:`~fracpp.Fotf` (own delay), :class:`~fracpp.FotfSum`, a string for
        :func:`~fracpp.tf` or a real number.
    inputs, outputs : list of str, optional
        Signal names; ``P["y1", "u2"]`` then indexes by name.

    Notes
    -----
    Satisfies the MIMO contract of :func:`fracpp.step_response`: ``noutputs``, ``ninputs`` and
    ``sys[i, j]`` returning SISO elements. Evaluation runs in C++ over the whole array of points.
    """

    __array_priority__ = 200

    def __init__(self, elements, inputs=None, outputs=None):
        if isinstance(elements, TfMatrix):
            c = elements._c
            rows = c.rows
            inputs = c.input_names if inputs is None else inputs
            outputs = c.output_names if outputs is None else outputs
        else:
            if isinstance(elements, (Fotf, FotfSum, numbers.Real, str)):
                elements = [[elements]]
            try:
                rows = [list(r) for r in elements]
            except TypeError:
                raise ValueError("elements must be a nested list (rows of outputs, columns of inputs)") from None
            if rows and rows[0]:
                ncols = len(rows[0])
                for i, r in enumerate(rows):
                    if len(r) != ncols:
                        raise ValueError(f"dimension mismatch: row 0 has {ncols} elements, row {i} has {len(r)}")
            rows = [[_element(x, (i, j))._c for j, x in enumerate(r)] for i, r in enumerate(rows)]
        ncols = len(rows[0]) if rows else 0
        self._set(_core.TfMatrix(rows, _names(inputs, ncols, "inputs"), _names(outputs, len(rows), "outputs")))

    def _set(self, c):
        self._c = c
        self._shape = (c.noutputs, c.ninputs)

    @classmethod
    def _wrap(cls, c):
        obj = cls.__new__(cls)
        obj._set(c)
        return obj

    @property
    def noutputs(self):
        return self._shape[0]

    @property
    def ninputs(self):
        return self._shape[1]

    @property
    def shape(self):
        return self._shape

    @property
    def input_names(self):
        return list(self._c.input_names)

    @property
    def output_names(self):
        return list(self._c.output_names)

    # --- indexing --------------------------------------------------------------------------------
    def _one(self, k, n, what):
        if isinstance(k, str):
            return [self._c.input_index(k) if what == "input" else self._c.output_index(k)], True
        if isinstance(k, slice):
            return list(range(n))[k], False
        if isinstance(k, (numbers.Integral, np.integer)) and not isinstance(k, bool):
            kk = int(k)
            if not -n <= kk < n:
                raise IndexError(f"{what} index {kk} out of range for {n} {what}s")
            return [kk % n], True
        try:
            ks = [self._one(x, n, what)[0][0] for x in k]
        except TypeError:
            raise ValueError(f"{what} index must be an int, name, slice or list, got {k!r}") from None
        return ks, False

    def __getitem__(self, key):
        if not isinstance(key, tuple) or len(key) != 2:
            raise ValueError("index a TfMatrix with two indices: P[output, input]")
        rows, rs = self._one(key[0], self.noutputs, "output")
        cols, cs = self._one(key[1], self.ninputs, "input")
        if rs and cs:
            return _wrap_element(self._c.element(rows[0], cols[0]))
        return TfMatrix._wrap(self._c.select(rows, cols))

    def __iter__(self):
        raise TypeError("TfMatrix is not iterable; index it as P[i, j]")

    # --- evaluation ------------------------------------------------------------------------------
    def __call__(self, s):
        """P(s): complex array ``(noutputs, ninputs)``, or ``(..., noutputs, ninputs)`` for arrays."""
        a = np.asarray(s, dtype=complex)
        return self._c.evaluate(a.reshape(-1)).reshape(a.shape + self._shape)

    def frequency_response(self, omega):
        """Magnitude and unwrapped phase (rad), each ``(noutputs, ninputs, len(omega))``."""
        w = np.asarray(omega, dtype=float).reshape(-1)
        mag, phase = self._c.frequency_response(w)
        return FrequencyResponse(mag, phase, w)

    def step_response(self, timepts, **kwargs):
        """Step responses ``(noutputs, ninputs, ntimes)``: :func:`fracpp.step_response` of this
        matrix (a :class:`~fracpp.FotfSum` element is responded to term by term there)."""
        from . import timeresp

        return timeresp.step_response(self, timepts, **kwargs)

    def dcgain(self):
        """Matrix of DC gains ``lim_{s->0+} P_ij(s)`` (delays do not change them)."""
        return np.array(self._c.dc_gain())

    # --- algebra ---------------------------------------------------------------------------------
    def __add__(self, other):
        if isinstance(other, TfMatrix):
            return TfMatrix._wrap(self._c + other._c)
        if isinstance(other, (Fotf, FotfSum, numbers.Real)):
            return TfMatrix._wrap(self._c.add(_element(other, "other")._c))
        return NotImplemented

    __radd__ = __add__

    def __neg__(self):
        return TfMatrix._wrap(-self._c)

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __matmul__(self, other):
        """Matrix product (series connection: ``P @ D`` is D first, then P)."""
        if not isinstance(other, TfMatrix):
            return NotImplemented
        return TfMatrix._wrap(self._c * other._c)

    def __mul__(self, other):
        """Matrix product with a TfMatrix (as python-control); elementwise scaling by a SISO/number."""
        if isinstance(other, TfMatrix):
            return self @ other
        if isinstance(other, (Fotf, FotfSum, numbers.Real)):
            return TfMatrix._wrap(self._c.scale(_element(other, "other")._c))
        return NotImplemented

    def __rmul__(self, other):
        if isinstance(other, (Fotf, FotfSum, numbers.Real)):
            return TfMatrix._wrap(self._c.scale(_element(other, "other")._c))
        return NotImplemented

    def __repr__(self):
        return f"<{self._c.to_string()}>"


def tf_matrix(elements, inputs=None, outputs=None):
    """Create a :class:`TfMatrix` from rows of SISO elements.

    Examples
    --------
    >>> P = tf_matrix([[fracpp.tf("1.2/(2s^0.5+1)"), 0.6], [0, 1]], inputs=["u1", "u2"])
    >>> P[0, "u2"]
    """
    return TfMatrix(elements, inputs=inputs, outputs=outputs)


def _as_matrix(sys):
    if isinstance(sys, TfMatrix):
        return sys
    if isinstance(sys, (Fotf, FotfSum)):
        return TfMatrix([[sys]])
    return TfMatrix(sys)


def rga(sys, omega=None):
    """Relative gain array (dissertation 4.2.5).

    Parameters
    ----------
    sys : TfMatrix or (n, m) array of gains
    omega : array_like, optional
        Without it, the static RGA from the DC gains, ``K .* (K^-1)^T`` (real ``(n, m)``). With it,
        the frequency-dependent RGA ``G(jw) .* (G(jw)^-1)^T`` (eq. 4.23), complex ``(n, m, nomega)``.
        A non-square process (more outputs than inputs, or fewer) of full rank has the non-square
        RGA ``G .* (G^+)^T`` (Chang and Yu 1990): for n > m each column sums to 1 and the row sums,
        in [0, 1], rank the outputs (:func:`rga_pairing` keeps the m largest).

    Raises
    ------
    ValueError
        Singular or rank-deficient (DC) gain matrix.
    """
    if not isinstance(sys, (TfMatrix, Fotf, FotfSum)):
        K = np.asarray(sys, dtype=float)
        if K.ndim != 2 or 0 in K.shape:
            raise ValueError(f"RGA needs a 2-D gain matrix, got shape {K.shape}")
        return _core.rga_gains(K)
    P = _as_matrix(sys)
    if omega is None:
        return _core.rga_static(P._c)
    return _core.rga_frequency(P._c, np.asarray(omega, dtype=float).reshape(-1))


RgaPairing = _core.RgaPairing


def rga_pairing(sys_or_rga, omega=None):
    """Suggest input-output pairing from the (static, or at one frequency: real part) RGA.

    Rule: among all permutations (n <= 8), prefer those whose paired RGA elements are all
    positive, and among them the one minimising ``sum |lambda_ij - 1|`` (closest to 1).

    A non-square process (a system, not its RGA) first keeps the ``min(n, m)`` outputs (or
    inputs) with the largest row (column) sums of its non-square RGA (Chang and Yu 1990), then
    pairs on the square subsystem's own RGA; ``pairs`` index the full process and the message
    names the selection.

    Returns
    -------
    RgaPairing
        ``pairs[k] = (output, input)``, ``lambdas``, ``score`` = sum |lambda - 1|,
        ``all_positive``, ``message``.
    """
    if isinstance(sys_or_rga, (TfMatrix, Fotf, FotfSum)):
        P = _as_matrix(sys_or_rga)
        return _core.rga_pairing_system(P._c, None if omega is None else float(omega))
    L = np.real(np.asarray(sys_or_rga))
    if L.ndim != 2 or L.shape[0] != L.shape[1]:
        raise ValueError(f"pairing needs a square RGA, got shape {L.shape}; for a non-square "
                         "process pass the system itself (outputs or inputs are selected first)")
    return _core.rga_pairing(np.ascontiguousarray(L, dtype=float))


def _matrix_or_none(c):
    return None if c is None else TfMatrix._wrap(c)


class Decoupler:
    """A decoupler ``D`` for ``P``: ``P @ D`` is (promised to be) diagonal.

    Attributes
    ----------
    method : "ideal", "simplified" or "inverted"
    D : TfMatrix or None
        The series decoupler (for "inverted": the equivalent ``(I - Do)^-1 Dd`` only where it is
        a finite Fotf expression, else None; evaluate ``result(s)`` instead).
    direct, feedback : TfMatrix or None
        Inverted decoupling (figure 4.4): ``u = direct r + feedback u``; ``feedback`` has the
        off-diagonal elements ``-P_ij / P_ii`` (with the artificial delays of eq. 4.20).
    decoupled : TfMatrix or None
        The promised diagonal ``P @ D``; None when nothing is promised (a refused design).
    proper, causal : bool
        Every element proper (eq. 4.16) / no negative delay needed before eq. 4.20 was applied.
    exact : bool
        True if ``P @ D`` equals ``decoupled`` exactly. A non-causal inverted decoupler is
        refused (``exact=False``, no ``D``): its feedback elements must be exactly -P12/P11 and
        -P21/P22, so the delays of eq. 4.20 leave a large interaction (the message gives it).
    message : str
    artificial_delays : dict
        The delays v(L) of eqs. 4.20-4.21 by element name.
    """

    __slots__ = ("_c",)

    def __init__(self, core):
        self._c = core

    @property
    def method(self):
        return self._c.method.name

    @property
    def D(self):
        return _matrix_or_none(self._c.D)

    @property
    def decoupled(self):
        return _matrix_or_none(self._c.decoupled)

    @property
    def direct(self):
        return _matrix_or_none(self._c.direct)

    @property
    def feedback(self):
        return _matrix_or_none(self._c.feedback)

    @property
    def proper(self):
        return self._c.proper

    @property
    def causal(self):
        return self._c.causal

    @property
    def exact(self):
        return self._c.exact

    @property
    def message(self):
        return self._c.message

    @property
    def artificial_delays(self):
        return dict(self._c.artificial_delays)

    def __call__(self, s):
        """Equivalent series decoupler D(s), ``(..., n, n)`` complex."""
        a = np.asarray(s, dtype=complex)
        out = self._c.evaluate(a.reshape(-1))
        n = int(round(np.sqrt(out.shape[1])))
        return out.reshape(a.shape + (n, n))

    def __repr__(self):
        return (f"Decoupler(method={self.method!r}, proper={self.proper}, causal={self.causal}, "
                f"exact={self.exact}, message={self.message!r})")


def decoupler(sys, method="simplified", target=None):
    """Decoupler for a TITO process (dissertation 4.2), with properness and delay handling.

    Parameters
    ----------
    sys : TfMatrix, 2 x 2 of Fotf
    method : {"ideal", "simplified", "inverted"}
        ``"ideal"`` (eq. 4.11): ``D = P^-1 T`` with diagonal target ``T`` (default ``diag(P11,
        P22)``); needs ``L11 + L22 = L12 + L21`` (otherwise ``det P`` is a quasi-polynomial and no
        finite FO decoupler exists: ``proper=False``). ``"simplified"`` (eqs. 4.13-4.15) with the
        artificial delays of eq. 4.20: ``P @ D = diag(P11 - P12 P21/P22, P22 - P12 P21/P11)`` times
        the artificial delays. ``"inverted"`` (figure 4.4): ``u1 = r1 - P12/P11 u2``, ``u2 = r2 -
        P21/P22 u1`` giving ``P @ D = diag(P11, P22)`` exactly when causal; a non-causal one cannot
        be repaired by delays in its feedback path and is refused (``exact=False``, the message
        gives the interaction left and points to ``"simplified"``).
        A process whose ``det P`` is identically zero is reported (all flags False).
    target : (Fotf, Fotf), optional
        Diagonal target for ``"ideal"``.

    Returns
    -------
    Decoupler
        With ``proper=False`` and a message naming the improper element when eq. 4.16 fails.
    """
    P = _as_matrix(sys)
    t = None if target is None else (_element(target[0], "target[0]")._c, _element(target[1], "target[1]")._c)
    return Decoupler(_core.decoupler(P._c, str(method), t))


def simplified_decoupler(sys):
    """Simplified decoupling of an n x n process by inversion (generalises eq. 4.14, cf. 5.4.2).

    ``D_ij = (P^-1)_ij / (P^-1)_jj = C_ji / C_jj`` (C the cofactors of P; ``det P`` cancels), so
    ``D_jj = 1`` and ``P @ D = diag(1 / (P^-1)_jj) = diag(det P / C_jj)``. For n = 2 this is
    eq. 4.14 / 4.15. Delay-free elements only (with delays the cofactors are quasi-polynomials).

    Returns
    -------
    Decoupler
        ``proper=False`` with the improper elements named when a D_ij is improper; ``exact``
        False (with the deviation in the message) when the Fotf elements differ from the
        numerical inverse of P(s) by more than 1e-8.
    """
    return Decoupler(_core.simplified_decoupler(_as_matrix(sys)._c))


class RealizedFilter(NamedTuple):
    """A decoupler element as a real-time discrete filter.

    ``filter`` (SosFilter, step it with ``process``), ``zpk`` (the continuous rational
    approximation), ``delay_samples`` (the element's delay as whole samples, ``round(L/dt)``, to
    be realised as a buffer), ``omega`` and ``relative_error`` ``|H(e^{jw dt}) - G(jw)| / |G(jw)|``
    over the band (delay excluded), ``max_relative_error``.
    """

    filter: SosFilter
    zpk: Zpk
    dt: float
    delay_samples: int
    omega: np.ndarray
    relative_error: np.ndarray
    max_relative_error: float


def realize_filter(sys, dt, omega_b=1e-3, omega_h=None, order=5, points=200):
    """Realise a proper FO element as a discrete SOS filter for sampling time ``dt``.

    Every fractional power ``s**a`` (``a = k + f``, ``0 < f < 1``) is replaced by ``s**k`` times
    Oustaloup's approximation of ``s**f`` on the widened band ``[omega_b / 10, 10 omega_h]``
    (Oustaloup et al. 2000; its edges are inaccurate, so they lie outside the reported band), the
    sums of terms are combined into one rational function (computed in ``x = s / omega_0``,
    ``omega_0 = sqrt(omega_b omega_h)``, for conditioning), and that is mapped to z by Tustin with
    prewarping at ``omega_0`` (:meth:`SosFilter.from_zpk`). The error of the discrete filter
    against the exact ``G(jw)`` is reported over ``[omega_b, omega_h]``.

    Parameters
    ----------
    omega_h : float, optional
        Upper edge of the band where the filter should be accurate; default ``0.1 * pi / dt``
        (a tenth of the Nyquist frequency; Tustin's frequency warping grows towards Nyquist).
    """
    g = sys
    if not isinstance(g, Fotf):
        raise ValueError(f"realize_filter needs a Fotf element, got {type(g).__name__}")
    dt = float(dt)
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}")
    if omega_h is None:
        omega_h = 0.1 * np.pi / dt
    if not 0 < omega_b < omega_h <= np.pi / dt:
        raise ValueError(f"need 0 < omega_b < omega_h <= pi/dt, got {omega_b}, {omega_h}")
    if not g.is_proper():
        raise ValueError(f"{g} is improper: no causal discrete filter realises it")
    w0 = float(np.sqrt(omega_b * omega_h))
    approx = {}

    def rational(coeffs, exps):
        # sum c * s^a as (num, den) polynomials in x = s / w0 (highest power first)
        groups = {}
        for c, a in zip(coeffs, exps):
            k = int(np.floor(a + 1e-12))
            f = round(a - k, 12)
            if f >= 1.0 - 1e-12:
                k, f = k + 1, 0.0
            if f not in approx:
                if f == 0.0:
                    approx[f] = (np.array([1.0]), np.array([1.0]))
                else:
                    z = oustaloup(f, 0.1 * omega_b / w0, 10.0 * omega_h / w0, order)
                    approx[f] = (np.real(np.poly(z.zeros)) * z.gain, np.real(np.poly(z.poles)))
            n_f, _ = approx[f]
            term = np.polymul(n_f, np.r_[1.0, np.zeros(k)]) * c * w0 ** a
            groups[f] = np.polyadd(groups.get(f, np.zeros(1)), term)
        num = np.zeros(1)
        den = np.ones(1)
        for f, nf in groups.items():
            df = approx[f][1]
            num = np.polyadd(np.polymul(num, df), np.polymul(nf, den))
            den = np.polymul(den, df)
        return num, den

    Nn, Nd = rational(*g.num_terms())
    Dn, Dd = rational(*g.den_terms())
    num = np.trim_zeros(np.polymul(Nn, Dd), "f")
    den = np.trim_zeros(np.polymul(Nd, Dn), "f")
    zx, px = np.roots(num), np.roots(den)
    gain = num[0] / den[0] * w0 ** (px.size - zx.size)
    zpk = Zpk(zx * w0, px * w0, float(np.real(gain)))
    filt = SosFilter.from_zpk(zpk, dt, prewarp_omega=w0)
    w = np.logspace(np.log10(omega_b), np.log10(omega_h), points)
    mag, phase, _ = filt.frequency_response(w, dt)
    H = np.asarray(mag) * np.exp(1j * np.asarray(phase))
    G = g.without_delay()(1j * w)
    err = np.abs(H - G) / np.abs(G)
    return RealizedFilter(filt, zpk, dt, int(round(g.delay / dt)), w, err, float(np.max(err)))
