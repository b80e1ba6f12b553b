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
from ._base import LTI
from ._response import from_core, response_method, time_vector
from .approx import FrequencyResponse, SosFilter, Zpk
from ._validate import control_kind, control_tf_elements
from .lti import Fotf, FotfSum, _integer_polynomials, tf

__all__ = ["TfMatrix", "tf_matrix", "rga", "rga_pairing", "RgaPairing", "decoupler", "Decoupler",
           "simplified_decoupler", "realize_filter", "RealizedFilter", "DecouplerFilter"]


def _element(x, where):
    if isinstance(x, (Fotf, FotfSum)):
        return x
    if isinstance(x, str):
        return tf(x)
    if isinstance(x, numbers.Real) and not isinstance(x, bool):
        return tf(float(x))
    if isinstance(x, np.ndarray) and x.ndim == 0:
        return tf(float(x))
    if control_kind(x) is not None:
        return tf(x)
    raise ValueError(f"element {where} must be a Fotf, FotfSum, string, real number or SISO python-control "
                     f"system, got {x!r}")


def _wrap_element(c):
    return Fotf._wrap(c) if isinstance(c, _core.Fotf) else FotfSum._wrap(c)


def _names(names, n, what):
    if names is None:
        return []
    names = [str(x) for x in names]
    if not names:
        raise ValueError(f"{what} must have {n} names, got 0")
    return names


class TfMatrix(LTI):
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
            if control_kind(elements) is not None:
                elements = [[tf(num, den) for num, den in row] for row in control_tf_elements(elements)]
            elif isinstance(elements, (Fotf, FotfSum, numbers.Real, str)):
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

    def step_response(self, timepts, method="auto", nodes=0, tol=1e-8):
        """Step responses ``(noutputs, ninputs, ntimes)``, as :func:`fracpp.step_response` of this
        matrix: one C++ call for all elements (a :class:`~fracpp.FotfSum` element term by term)."""
        t = time_vector(timepts)
        elements = [g for row in self._c.rows for g in row]
        r = _core.step_response(elements, self.noutputs, self.ninputs, t, response_method(method), nodes, tol)
        return from_core(r, t, True, "step response")

    def dcgain(self):
        """Matrix of DC gains ``lim_{s->0+} P_ij(s)`` (delays do not change them)."""
        return np.array(self._c.dc_gain())

    def to_control(self):
        """The python-control MIMO ``TransferFunction`` of a matrix of integer-order, delay-free
        Fotf elements (ValueError naming the element otherwise)."""
        import control
        num, den = [], []
        for i in range(self.noutputs):
            num.append([])
            den.append([])
            for j in range(self.ninputs):
                g = self[i, j]
                if isinstance(g, FotfSum):
                    raise ValueError(f"element [{i}, {j}] is a sum of differently delayed terms; python-control "
                                     "has no delays")
                n, d = _integer_polynomials(g, f"element [{i}, {j}]")
                num[i].append(n)
                den[i].append(d)
        return control.tf(num, den)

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
    if isinstance(sys, (Fotf, FotfSum, str)):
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
    if not isinstance(sys, (TfMatrix, Fotf, FotfSum)) and control_kind(sys) is None:
        try:
            K = np.asarray(sys, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(f"sys must be a TfMatrix, a python-control system or a 2-D array of real gains, "
                             f"got {type(sys).__name__}") from None
        if K.ndim != 2 or 0 in K.shape:
            raise ValueError(f"RGA needs a 2-D gain matrix, got shape {K.shape}")
        bad = np.argwhere(~np.isfinite(K))
        if bad.size:
            i, j = (int(v) for v in bad[0])
            raise ValueError(f"the gain matrix must be finite: element [{i}, {j}] is {K[i, j]}")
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
    if isinstance(sys_or_rga, (TfMatrix, Fotf, FotfSum)) or control_kind(sys_or_rga) is not None:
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

    ``filter`` (SosFilter of the delay-free part, step it with ``process``), ``zpk`` (the
    continuous rational approximation), ``delay_samples`` (the element's delay as whole samples,
    ``round(L/dt)``), ``omega`` and ``relative_error`` ``|H(e^{jw dt}) - G(jw)| / |G(jw)|`` over the
    band (delay excluded), ``max_relative_error``. The delay as realized by
    :class:`DecouplerFilter`: ``delay_line_samples`` whole samples, then the Lagrange FIR
    ``delay_taps`` (``[1.0]`` when ``L/dt`` is whole) of ``fractional_delay`` samples, and the error
    of the whole realized element, delay included: ``relative_error_with_delay``,
    ``max_relative_error_with_delay``.
    """

    filter: SosFilter
    zpk: Zpk
    dt: float
    delay_samples: int
    omega: np.ndarray
    relative_error: np.ndarray
    max_relative_error: float
    delay_line_samples: int = 0
    delay_taps: np.ndarray | None = None
    fractional_delay: float = 0.0
    relative_error_with_delay: np.ndarray | None = None
    max_relative_error_with_delay: float = 0.0


_APPROXIMATIONS = {"oustaloup": _core.FractionalApprox.oustaloup, "cfe": _core.FractionalApprox.cfe}


def _approximation(name):
    if name not in _APPROXIMATIONS:
        raise ValueError(f"approximation must be 'oustaloup' or 'cfe', got {name!r}")
    return _APPROXIMATIONS[name]


def _realized_filter(r):
    return RealizedFilter(SosFilter(np.array(r.sos)), Zpk._wrap(r.zpk), r.dt, int(round(r.element.delay / r.dt)),
                          np.array(r.omega), np.array(r.relative_error), float(r.max_relative_error),
                          int(r.delay_samples), np.array(r.delay_taps), float(r.fractional_delay),
                          np.array(r.relative_error_with_delay), float(r.max_relative_error_with_delay))


def realize_filter(sys, dt, omega_b=1e-3, omega_h=None, order=5, points=200, approximation="oustaloup",
                   delay_order=3):
    """Realise a proper FO element as a discrete SOS filter for sampling time ``dt``.

    Every fractional power ``s**a`` (``a = k + f``, ``0 < f < 1``) is replaced by ``s**k`` times
    Oustaloup's approximation of ``s**f`` on the widened band ``[omega_b / 10, 10 omega_h]``
    (Oustaloup et al. 2000; its edges are inaccurate, so they lie outside the reported band), the
    sums of terms are combined into one rational function (computed in ``x = s / omega_0``,
    ``omega_0 = sqrt(omega_b omega_h)``, for conditioning), and that is mapped to z by Tustin with
    prewarping at ``omega_0`` (:meth:`SosFilter.from_zpk`). The error of the discrete filter
    against the exact ``G(jw)`` is reported over ``[omega_b, omega_h]``, without and with the delay
    (whole samples plus a Lagrange fractional-delay FIR of order ``delay_order``). The work is
    done in C++ (``fracpp::realize_element``).

    Parameters
    ----------
    omega_h : float, optional
        Upper edge of the band where the filter should be accurate; default ``0.1 * pi / dt``
        (a tenth of the Nyquist frequency; Tustin's frequency warping grows towards Nyquist).
    approximation : {"oustaloup", "cfe"}
        Approximation of each ``s**f``: Oustaloup, or the continued-fraction expansion of the
        prewarped Tustin rule (order ``order``).
    """
    g = sys
    if not isinstance(g, Fotf):
        raise ValueError(f"realize_filter needs a Fotf element, got {type(g).__name__}")
    r = _core.realize_element(g._c, float(dt), omega_b=float(omega_b),
                              omega_h=None if omega_h is None else float(omega_h), order=int(order),
                              method=_approximation(approximation), delay_order=int(delay_order),
                              points=int(points))
    return _realized_filter(r)


def _core_element(x, where):
    if isinstance(x, Fotf):
        return x._c
    if isinstance(x, FotfSum):
        raise ValueError(f"{where} is a sum of differently delayed terms (FotfSum): a DecouplerFilter realizes "
                         "Fotf elements only")
    if isinstance(x, str):
        return tf(x)._c
    if isinstance(x, numbers.Real) and not isinstance(x, bool):
        return _core.Fotf.constant(float(x))
    raise ValueError(f"{where} must be a Fotf, a string or a number, got {type(x).__name__}")


def _limits(x, n):
    return None if x is None else np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), (n,)))


class DecouplerFilter:
    """A whole n x n decoupler as one real-time discrete block for sampling time ``dt``.

    Every element is realized as :func:`realize_filter` does (SOS of the delay-free part, the delay
    as whole samples plus a Lagrange fractional-delay FIR), and the elements are connected either in
    series, ``u = D r``, or as the inverted decoupler of dissertation figure 4.4, ``u = Dd r + F u``
    with the feedback path realized as a loop: optional input limits ``lower`` / ``upper`` act
    inside it, so the limited ``u`` is what is fed back. Where the feedback elements pass the
    current sample straight through, the loop is algebraic and is solved exactly at every sample
    (with limits: the fixed point ``u = sat(b + Fd u)``). The per-sample work is in C++
    (``fracpp::mimo::DecouplerFilter``).

    Parameters
    ----------
    decoupler : Decoupler or 2-D list
        The result of :func:`decoupler` (``method`` "ideal" and "simplified" realize ``D`` in series,
        "inverted" realizes ``direct`` and ``feedback``), or a 2-D list of Fotf / numbers / strings:
        ``D`` for ``structure="series"``, the feedback matrix ``F`` (zero diagonal, ``Dd = I``) for
        ``structure="inverted"``.
    dt : float
        Sampling time.
    structure : {"series", "inverted"}, optional
        Only for a 2-D list (a Decoupler says itself); default "series".
    omega_b, omega_h, order, points, approximation, delay_order
        As for :func:`realize_filter`, the same for every element.
    lower, upper : array_like, optional
        Per-input limits of ``u``.

    Examples
    --------
    >>> import fracpp
    >>> P = fracpp.tf_matrix([["1.2/(2s^0.5+1)", "0.6/(3s^0.7+1)"], ["0.5/(s^0.8+1)", "1.5/(3s^0.6+1)"]])
    >>> block = fracpp.DecouplerFilter(fracpp.decoupler(P, "simplified"), dt=0.05)
    >>> u = block.run([[1.0, 0.0]] * 100)   # (100, 2): u = D r, sample by sample in C++
    """

    def __init__(self, decoupler, dt, structure=None, omega_b=1e-3, omega_h=None, order=5, points=200,
                 approximation="oustaloup", delay_order=3, lower=None, upper=None):
        options = dict(omega_b=float(omega_b), omega_h=None if omega_h is None else float(omega_h),
                       order=int(order), method=_approximation(approximation), delay_order=int(delay_order),
                       points=int(points))
        if isinstance(decoupler, Decoupler):
            if structure is not None:
                raise ValueError("structure is given by the Decoupler itself; pass it only with a 2-D list")
            designed = decoupler.direct if decoupler.method == "inverted" else decoupler.D
            n = 0 if designed is None else designed.noutputs  # a refused design raises before n matters
            self._impl = _core.DecouplerFilter.from_design(decoupler._c, float(dt), lower=_limits(lower, n),
                                                           upper=_limits(upper, n), **options)
            return
        rows = list(decoupler)
        n = len(rows)
        if n == 0 or any(len(row) != n for row in rows):
            raise ValueError("the decoupler must be a square 2-D list (n x n elements)")
        structure = "series" if structure is None else structure
        if structure == "series":
            direct, feedback = rows, None
        elif structure == "inverted":
            direct, feedback = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)], rows
        else:
            raise ValueError(f"structure must be 'series' or 'inverted', got {structure!r}")
        name = "D" if structure == "series" else "Dd"
        cdirect = [_core_element(direct[i][j], f"{name}[{i},{j}]") for i in range(n) for j in range(n)]
        cfeedback = ([] if feedback is None else
                     [_core_element(feedback[i][j], f"F[{i},{j}]") for i in range(n) for j in range(n)])
        self._impl = _core.DecouplerFilter(
            _core.DecouplerStructure.series if structure == "series" else _core.DecouplerStructure.inverted,
            cdirect, cfeedback, float(dt), lower=_limits(lower, n), upper=_limits(upper, n), **options)

    @property
    def structure(self):
        """"series" or "inverted"."""
        return self._impl.structure.name

    @property
    def dt(self):
        return self._impl.dt

    @property
    def ninputs(self):
        """Number of references r (= number of process inputs u)."""
        return self._impl.size

    noutputs = ninputs

    def reset(self):
        """Back to rest (all element states zero, status counters cleared)."""
        self._impl.reset()

    def update(self, r):
        """One sample: references ``r`` (n,) in, process inputs ``u`` (n,) out."""
        a = np.asarray(r, dtype=float)
        if a.shape != (self.ninputs,):
            raise ValueError(f"r must have shape ({self.ninputs},), got {a.shape}")
        return np.asarray(self._impl.update(a))

    def run(self, references):
        """Whole arrays: ``references`` (samples, n) in, ``u`` (samples, n) out (continues the state)."""
        a = np.asarray(references, dtype=float)
        if a.ndim != 2 or a.shape[1] != self.ninputs:
            raise ValueError(f"references must have shape (samples, {self.ninputs}), got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError("references must be finite")
        return np.asarray(self._impl.run(np.ascontiguousarray(a)))

    def status(self):
        """Run-time record: ``success``, ``samples``, ``saturated_samples``, ``unresolved_samples``, ``message``."""
        return self._impl.status()

    def element(self, i, j):
        """The realized element (i, j) of ``D`` (series) or ``Dd`` (inverted), as a RealizedFilter."""
        return _realized_filter(self._impl.direct_element(int(i), int(j)))

    def feedback_element(self, i, j):
        """The realized feedback element (i, j) of the inverted structure, as a RealizedFilter."""
        return _realized_filter(self._impl.feedback_element(int(i), int(j)))

    @property
    def omega(self):
        """Frequencies of the error report."""
        return np.array(self._impl.omega)

    @property
    def element_errors(self):
        """(n, n) ``max_relative_error_with_delay`` of every direct element."""
        return np.array(self._impl.element_errors)

    @property
    def feedback_errors(self):
        """(n, n) ``max_relative_error_with_delay`` of every feedback element (zeros for series)."""
        return np.array(self._impl.feedback_errors)

    @property
    def relative_error(self):
        """Whole-block error ``||H(e^{jw dt}) - D_eq(jw)||_2 / ||D_eq(jw)||_2`` at each ``omega``."""
        return np.array(self._impl.relative_error)

    @property
    def max_relative_error(self):
        return float(self._impl.max_relative_error)

    def frequency_response(self, omega):
        """Realized equivalent ``H(e^{jw dt})``, shape (len(omega), n, n)."""
        return np.asarray(self._impl.frequency_response(np.atleast_1d(np.asarray(omega, dtype=float))))

    def exact_response(self, omega):
        """Exact ``D_eq(jw)`` (``D`` or ``(I - F)^-1 Dd``), shape (len(omega), n, n)."""
        return np.asarray(self._impl.exact_response(np.atleast_1d(np.asarray(omega, dtype=float))))
