"""MIMO transfer-function matrices, the relative gain array and decouplers (dissertation 4.2).

Build a matrix of SISO elements (each a :class:`~fracpp.Fotf` with its own delay, or a number)
with :func:`tf_matrix`:

>>> import fracpp
>>> P = fracpp.tf_matrix([["12.8*exp(-s)/(16.7s+1)", "-18.9*exp(-3s)/(21s+1)"],
...                       ["6.6*exp(-7s)/(10.9s+1)", "-19.4*exp(-3s)/(14.4s+1)"]])
>>> round(float(fracpp.rga(P)[0, 0]), 4)
2.0094
>>> result = fracpp.decoupler(P, method="simplified")   # eq. 4.14 with the delays of eq. 4.20

The elements stay Fotf objects (each evaluated in C++ over whole arrays of s); the matrix layer
is bookkeeping (indexing, names, products of elements) and lives in Python. A sum of differently
delayed products is kept exactly as a :class:`~fracpp.FotfSum`.
"""
from __future__ import annotations

import itertools
import numbers
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from . import _core
from .approx import FrequencyResponse, SosFilter, Zpk, oustaloup
from .lti import Fotf, FotfSum, tf

__all__ = ["TfMatrix", "tf_matrix", "rga", "rga_pairing", "RgaPairing", "decoupler", "Decoupler",
           "simplified_decoupler", "realize_filter", "RealizedFilter", "DecouplerFilter"]

_DELAY_TOL = 1e-12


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


def _is_zero(g):
    if isinstance(g, Fotf):
        coeffs, _ = g.num_terms()
        return bool(np.all(coeffs == 0.0))
    return False


def _add(a, b):
    """a + b that keeps exact zeros from introducing a spurious delayed sum."""
    if _is_zero(a):
        return b
    if _is_zero(b):
        return a
    return a + b


def _mul(a, b):
    if _is_zero(a) or _is_zero(b):
        return tf(0.0)
    return a * b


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
    ``sys[i, j]`` returning SISO elements.
    """

    __array_priority__ = 200

    def __init__(self, elements, inputs=None, outputs=None):
        if isinstance(elements, TfMatrix):
            rows = [list(r) for r in elements._rows]
            inputs = elements.input_names if inputs is None else inputs
            outputs = elements.output_names if outputs is None else outputs
        else:
            if isinstance(elements, (Fotf, FotfSum, numbers.Real, str)):
                elements = [[elements]]
            try:
                rows = [list(r) for r in elements]
            except TypeError:
                raise ValueError("elements must be a nested list (rows of outputs, columns of inputs)") from None
            if not rows or not rows[0]:
                raise ValueError("elements must have at least one row and one column")
            ncols = len(rows[0])
            for i, r in enumerate(rows):
                if len(r) != ncols:
                    raise ValueError(f"dimension mismatch: row 0 has {ncols} elements, row {i} has {len(r)}")
            rows = [[_element(x, (i, j)) for j, x in enumerate(r)] for i, r in enumerate(rows)]
        self._rows = rows
        self.input_names = self._names(inputs, self.ninputs, "inputs", "u")
        self.output_names = self._names(outputs, self.noutputs, "outputs", "y")

    @staticmethod
    def _names(names, n, what, prefix):
        if names is None:
            return [f"{prefix}[{k}]" for k in range(n)]
        names = [str(x) for x in names]
        if len(names) != n:
            raise ValueError(f"{what} must have {n} names, got {len(names)}")
        if len(set(names)) != n:
            raise ValueError(f"{what} names must be unique, got {names}")
        return names

    @property
    def noutputs(self):
        return len(self._rows)

    @property
    def ninputs(self):
        return len(self._rows[0])

    @property
    def shape(self):
        return (self.noutputs, self.ninputs)

    # --- indexing --------------------------------------------------------------------------------
    def _one(self, k, names, n, what):
        if isinstance(k, str):
            if k not in names:
                raise ValueError(f"unknown {what} name {k!r}; known: {names}")
            return [names.index(k)], True
        if isinstance(k, slice):
            return list(range(n))[k], False
        if isinstance(k, (numbers.Integral, np.integer)) and not isinstance(k, bool):
            kk = int(k)
            if not -n <= kk < n:
                raise IndexError(f"{what} index {kk} out of range for {n} {what}s")
            return [kk % n], True
        try:
            ks = [self._one(x, names, n, what)[0][0] for x in k]
        except TypeError:
            raise ValueError(f"{what} index must be an int, name, slice or list, got {k!r}") from None
        return ks, False

    def __getitem__(self, key):
        if not isinstance(key, tuple) or len(key) != 2:
            raise ValueError("index a TfMatrix with two indices: P[output, input]")
        rows, rs = self._one(key[0], self.output_names, self.noutputs, "output")
        cols, cs = self._one(key[1], self.input_names, self.ninputs, "input")
        if rs and cs:
            return self._rows[rows[0]][cols[0]]
        return TfMatrix([[self._rows[i][j] for j in cols] for i in rows],
                        inputs=[self.input_names[j] for j in cols],
                        outputs=[self.output_names[i] for i in rows])

    def __iter__(self):
        raise TypeError("TfMatrix is not iterable; index it as P[i, j]")

    # --- evaluation ------------------------------------------------------------------------------
    def __call__(self, s):
        """P(s): complex array ``(noutputs, ninputs)``, or ``(..., noutputs, ninputs)`` for arrays."""
        a = np.asarray(s, dtype=complex)
        out = np.empty(a.shape + self.shape, dtype=complex)
        for i, r in enumerate(self._rows):
            for j, g in enumerate(r):
                out[..., i, j] = 0.0 if _is_zero(g) else g(a)
        return out

    def frequency_response(self, omega):
        """Magnitude and unwrapped phase (rad), each ``(noutputs, ninputs, len(omega))``."""
        w = np.asarray(omega, dtype=float).reshape(-1)
        if w.size == 0 or np.any(~np.isfinite(w)) or np.any(w < 0):
            raise ValueError("omega must be a non-empty array of finite frequencies >= 0")
        mag = np.empty(self.shape + (w.size,))
        phase = np.empty_like(mag)
        for i, r in enumerate(self._rows):
            for j, g in enumerate(r):
                if _is_zero(g):
                    mag[i, j] = 0.0
                    phase[i, j] = 0.0
                else:
                    m, p, _ = g.frequency_response(w)
                    mag[i, j], phase[i, j] = m, p
        return FrequencyResponse(mag, phase, w)

    def step_response(self, timepts, **kwargs):
        """Step responses ``(noutputs, ninputs, ntimes)``: :func:`fracpp.step_response` of this
        matrix (a :class:`~fracpp.FotfSum` element is responded to term by term there)."""
        from . import timeresp

        return timeresp.step_response(self, timepts, **kwargs)

    def dcgain(self):
        """Matrix of DC gains ``lim_{s->0+} P_ij(s)`` (delays do not change them)."""
        out = np.empty(self.shape)
        for i, r in enumerate(self._rows):
            for j, g in enumerate(r):
                if isinstance(g, Fotf):
                    out[i, j] = g.dcgain()
                else:
                    out[i, j] = sum(t.dcgain() for t in g.terms)
        return out

    # --- algebra ---------------------------------------------------------------------------------
    def _binary(self, other, op, name):
        if isinstance(other, TfMatrix):
            if other.shape != self.shape:
                raise ValueError(f"dimension mismatch in {name}: {self.shape} and {other.shape}")
            return TfMatrix([[op(a, b) for a, b in zip(ra, rb)] for ra, rb in zip(self._rows, other._rows)],
                            inputs=self.input_names, outputs=self.output_names)
        if isinstance(other, (Fotf, FotfSum, numbers.Real)):
            return TfMatrix([[op(a, _element(other, "other")) for a in r] for r in self._rows],
                            inputs=self.input_names, outputs=self.output_names)
        return NotImplemented

    def __add__(self, other):
        return self._binary(other, _add, "sum")

    __radd__ = __add__

    def __neg__(self):
        return TfMatrix([[-g for g in r] for r in self._rows], inputs=self.input_names,
                        outputs=self.output_names)

    def __sub__(self, other):
        return self + (-other)

    def __rsub__(self, other):
        return (-self) + other

    def __matmul__(self, other):
        """Matrix product (series connection: ``P @ D`` is D first, then P)."""
        if not isinstance(other, TfMatrix):
            return NotImplemented
        if self.ninputs != other.noutputs:
            raise ValueError(f"dimension mismatch in product: {self.shape} @ {other.shape} "
                             f"(ninputs {self.ninputs} != noutputs {other.noutputs})")
        rows = []
        for i in range(self.noutputs):
            row = []
            for j in range(other.ninputs):
                acc = tf(0.0)
                for k in range(self.ninputs):
                    acc = _add(acc, _mul(self._rows[i][k], other._rows[k][j]))
                row.append(acc)
            rows.append(row)
        return TfMatrix(rows, inputs=other.input_names, outputs=self.output_names)

    def __mul__(self, other):
        """Matrix product with a TfMatrix (as python-control); elementwise scaling by a SISO/number."""
        if isinstance(other, TfMatrix):
            return self @ other
        return self._binary(other, _mul, "product")

    def __rmul__(self, other):
        if isinstance(other, (Fotf, FotfSum, numbers.Real)):
            g = _element(other, "other")
            return TfMatrix([[_mul(g, a) for a in r] for r in self._rows], inputs=self.input_names,
                            outputs=self.output_names)
        return NotImplemented

    def __repr__(self):
        lines = [f"<TfMatrix {self.noutputs}x{self.ninputs} inputs={self.input_names} "
                 f"outputs={self.output_names}"]
        for i, r in enumerate(self._rows):
            for j, g in enumerate(r):
                lines.append(f"  [{i}, {j}] {g}")
        return "\n".join(lines) + ">"


def tf_matrix(elements, inputs=None, outputs=None):
    """Create a :class:`TfMatrix` from rows of SISO elements.

    Examples
    --------
    >>> P = tf_matrix([[fracpp.tf("1.2/(2s^0.5+1)"), 0.6], [0, 1]], inputs=["u1", "u2"])
    >>> P[0, "u2"]
    """
    return TfMatrix(elements, inputs=inputs, outputs=outputs)


def _as_matrix(sys, name="sys"):
    if isinstance(sys, TfMatrix):
        return sys
    if isinstance(sys, (Fotf, FotfSum)):
        return TfMatrix([[sys]])
    return TfMatrix(sys)


def _square(P, what):
    if P.noutputs != P.ninputs:
        raise ValueError(f"{what} needs a square process, got {P.noutputs} outputs x {P.ninputs} inputs")


def _rga_of(G):
    """Eq. 4.23: G .* (G^-1)^T for one (n, n) matrix; for an (n, m) one of full rank the
    non-square RGA G .* (G^+)^T with the pseudo-inverse (Chang and Yu, AIChE J. 36(4), 1990)."""
    cond = np.linalg.cond(G)
    if not np.isfinite(cond) or cond > 1e14:
        what = "singular" if G.shape[0] == G.shape[1] else "rank-deficient"
        raise ValueError(f"gain matrix is {what} (condition number {cond:.3g}); the RGA does not exist")
    if G.shape[0] == G.shape[1]:
        return G * np.linalg.inv(G).T
    return G * np.linalg.pinv(G).T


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
        return _rga_of(K)
    P = _as_matrix(sys)
    if omega is None:
        K = P.dcgain()
        if not np.all(np.isfinite(K)):
            raise ValueError("RGA: a DC gain is infinite (integrating element); use omega= for the "
                             "frequency-dependent RGA")
        try:
            return _rga_of(K)
        except ValueError as e:
            raise ValueError(f"static RGA: DC {e}") from None
    w = np.asarray(omega, dtype=float).reshape(-1)
    if w.size == 0 or np.any(~np.isfinite(w)) or np.any(w < 0):
        raise ValueError("omega must be a non-empty array of finite frequencies >= 0")
    G = P(1j * w)  # (nomega, n, n)
    out = np.empty(G.shape, dtype=complex)
    for k in range(w.size):
        try:
            out[k] = _rga_of(G[k])
        except ValueError as e:
            raise ValueError(f"RGA at omega={w[k]:g}: {e}") from None
    return np.moveaxis(out, 0, -1)


class RgaPairing(NamedTuple):
    """``pairs[k] = (output, input)``; ``lambdas`` their RGA elements; ``score`` = sum |lambda - 1|."""

    pairs: list
    lambdas: np.ndarray
    score: float
    all_positive: bool
    message: str


def _rga_at(sys, omega):
    L = rga(sys, None if omega is None else [float(omega)])
    return np.real(L[..., 0]) if omega is not None else L


def rga_pairing(sys_or_rga, omega=None):
    """Suggest input-output pairing from the (static, or at one frequency: real part) RGA.

    Rule: among all permutations (n <= 8), prefer those whose paired RGA elements are all
    positive, and among them the one minimising ``sum |lambda_ij - 1|`` (closest to 1).

    A non-square process (a system, not its RGA) first keeps the ``min(n, m)`` outputs (or
    inputs) with the largest row (column) sums of its non-square RGA (Chang and Yu 1990), then
    pairs on the square subsystem's own RGA; ``pairs`` index the full process and the message
    names the selection.
    """
    if isinstance(sys_or_rga, (TfMatrix, Fotf, FotfSum)):
        P = _as_matrix(sys_or_rga)
        if P.noutputs != P.ninputs:
            return _pairing_non_square(P, omega)
        L = _rga_at(P, omega)
    else:
        L = np.real(np.asarray(sys_or_rga))
    n = L.shape[0]
    if L.ndim != 2 or L.shape[1] != n:
        raise ValueError(f"pairing needs a square RGA, got shape {L.shape}; for a non-square "
                         "process pass the system itself (outputs or inputs are selected first)")
    if n > 8:
        raise ValueError(f"pairing search is exhaustive over permutations; n={n} > 8 is too large")
    best = None
    for perm in itertools.permutations(range(n)):
        lam = np.array([L[i, perm[i]] for i in range(n)])
        key = (not bool(np.all(lam > 0)), float(np.sum(np.abs(lam - 1.0))))
        if best is None or key < best[0]:
            best = (key, perm, lam)
    (neg, score), perm, lam = best
    pairs = [(i, perm[i]) for i in range(n)]
    msg = "paired RGA elements all positive" if not neg else \
        "no pairing with all RGA elements positive exists; best by sum |lambda - 1|"
    return RgaPairing(pairs, lam, score, not neg, msg)


def _pairing_non_square(P, omega):
    L = _rga_at(P, omega)
    n, m = L.shape
    tall = n > m
    sums = L.sum(axis=1) if tall else L.sum(axis=0)
    keep = sorted(int(k) for k in np.argsort(-sums, kind="stable")[:min(n, m)])
    sub = TfMatrix([[P[i, j] for j in (range(m) if tall else keep)] for i in (keep if tall else range(n))])
    inner = rga_pairing(sub, omega)
    pairs = [(keep[i], j) if tall else (i, keep[j]) for i, j in inner.pairs]
    what = "outputs" if tall else "inputs"
    sel = ", ".join(f"{k} ({sums[k]:.3g})" for k in keep)
    return inner._replace(pairs=pairs, message=f"{what} {sel} kept by the non-square RGA's "
                          f"{'row' if tall else 'column'} sums; {inner.message}")


def _v(L):
    """Eq. 4.21 (corrected remark): v(L) = L for L > 0, else 0."""
    return L if L > _DELAY_TOL else 0.0


def _delay_factor(L):
    return tf(1.0).with_delay(_v(L)) if _v(L) > 0 else tf(1.0)


def _check_fotf(P):
    for i in range(P.noutputs):
        for j in range(P.ninputs):
            if not isinstance(P[i, j], Fotf):
                raise ValueError(f"decoupling needs Fotf elements; element [{i}, {j}] is {type(P[i, j]).__name__}")
            if _is_zero(P[i, j]) and i == j:
                raise ValueError(f"diagonal element [{i}, {j}] is zero; pair the loops differently")


@dataclass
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
        The promised diagonal ``P @ D``.
    proper, causal : bool
        Every element proper (eq. 4.16) / no negative delay needed before eq. 4.20 was applied.
    exact : bool
        True if ``P @ D`` equals ``decoupled`` exactly (False for inverted decoupling whose
        feedback path needed artificial delays).
    message : str
    """

    method: str
    D: TfMatrix | None
    decoupled: TfMatrix | None
    proper: bool
    causal: bool
    exact: bool
    message: str
    direct: TfMatrix | None = None
    feedback: TfMatrix | None = None
    artificial_delays: dict = field(default_factory=dict)

    def __call__(self, s):
        """Equivalent series decoupler D(s), ``(..., n, n)`` complex."""
        if self.method == "inverted":
            Dd = self.direct(s)
            Do = self.feedback(s)
            n = Dd.shape[-1]
            return np.linalg.solve(np.eye(n) - Do, Dd)
        if self.D is None:
            raise ValueError(f"no decoupler: {self.message}")
        return self.D(s)


def _improper_msg(name, g):
    return (f"{name} = {g} is improper (relative order {g.relative_order():.3g} < 0): it would need "
            f"a fractional differentiator; condition eq. 4.16 fails")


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
        P21/P22 u1`` giving ``P @ D = diag(P11, P22)`` exactly when causal; with eq. 4.20 delays
        (non-causal case) only approximately (``exact=False``).
    target : (Fotf, Fotf), optional
        Diagonal target for ``"ideal"``.

    Returns
    -------
    Decoupler
        With ``proper=False`` and a message naming the improper element when eq. 4.16 fails.
    """
    P = _as_matrix(sys)
    if P.shape != (2, 2):
        if P.noutputs != P.ninputs:
            raise ValueError(f"decoupling needs a square process, got {P.noutputs} outputs x {P.ninputs} inputs")
        if method != "simplified":
            raise ValueError(f"method {method!r} is for TITO (2x2) processes; use simplified_decoupler for n x n")
        return simplified_decoupler(P)
    _check_fotf(P)
    P11, P12, P21, P22 = P[0, 0], P[0, 1], P[1, 0], P[1, 1]
    L11, L12, L21, L22 = P11.delay, P12.delay, P21.delay, P22.delay
    names = dict(inputs=P.input_names, outputs=P.input_names)  # D: references -> P's inputs
    gnames = dict(inputs=P.input_names, outputs=P.output_names)  # P @ D
    if method == "ideal":
        K = P.dcgain()
        if np.all(np.isfinite(K)) and abs(np.linalg.det(K)) <= 1e-12 * np.max(np.abs(K)) ** 2:
            raise ValueError(f"the DC gain matrix {K.tolist()} of P is singular: the ideal decoupler "
                             "P^-1 diag(P11, P22) (eq. 4.11) has infinite static gain")
        T1, T2 = (P11, P22) if target is None else (_element(target[0], "target[0]"), _element(target[1], "target[1]"))
        det = _add(_mul(P11, P22), -_mul(P12, P21))
        if isinstance(det, FotfSum):
            return Decoupler("ideal", None, None, False, False, False,
                             f"det P = P11 P22 - P12 P21 mixes delays {L11 + L22:g} and {L12 + L21:g}: a "
                             "quasi-polynomial, so no finite FO ideal decoupler (eq. 4.11) exists; use "
                             "method='simplified' or 'inverted' with the delays of eq. 4.20")
        try:
            # eq. 4.11 generalised: D = P^-1 diag(T1, T2)
            D = TfMatrix([[_mul(P22, T1) / det, -_mul(P12, T2) / det],
                          [-_mul(P21, T1) / det, _mul(P11, T2) / det]], **names)
        except ValueError as e:
            return Decoupler("ideal", None, None, False, False, False,
                             f"ideal decoupler not causal: {e}")
        bad = [f"D[{i},{j}]" for i in range(2) for j in range(2) if not _is_zero(D[i, j]) and not D[i, j].is_proper()]
        proper = not bad
        msg = "proper and causal" if proper else f"improper elements {bad}: not realizable"
        return Decoupler("ideal", D, TfMatrix([[T1, 0.0], [0.0, T2]], **gnames), proper, True, True, msg)
    if method not in ("simplified", "inverted"):
        raise ValueError(f"method must be 'ideal', 'simplified' or 'inverted', got {method!r}")
    # eq. 4.14 on the delay-free parts, then eq. 4.18-4.20 for the delays
    d12 = -(P12.without_delay() / P11.without_delay())
    d21 = -(P21.without_delay() / P22.without_delay())
    causal = L12 >= L11 - _DELAY_TOL and L21 >= L22 - _DELAY_TOL
    problems = [_improper_msg(n, g) for n, g in (("D12 = -P12/P11", d12), ("D21 = -P21/P22", d21))
                if not _is_zero(g) and not g.is_proper()]
    proper = not problems
    D12 = _mul(d12, _delay_factor(L12 - L11))
    D21 = _mul(d21, _delay_factor(L21 - L22))
    D11 = _delay_factor(L22 - L21)
    D22 = _delay_factor(L11 - L12)
    art = {"D11": _v(L22 - L21), "D12": _v(L12 - L11), "D21": _v(L21 - L22), "D22": _v(L11 - L12)}
    delay_msg = "" if causal else (" non-causal -P12/P11 or -P21/P22 (L12 < L11 or L21 < L22) made causal "
                                   f"with the artificial delays of eq. 4.20: {art}.")
    if method == "simplified":
        D = TfMatrix([[D11, D12], [D21, D22]], **names)
        # eq. 4.15 times the artificial delays: G11 = (P11 - P12 P21/P22) D11, G22 = (P22 - P12 P21/P11) D22
        G11 = _add(_mul(P11, D11), _mul(P12, D21))
        G22 = _add(_mul(P21, D12), _mul(P22, D22))
        G = TfMatrix([[G11, 0.0], [0.0, G22]], **gnames)
        msg = ("proper" if proper else "; ".join(problems)) + ("; causal" if causal else ";" + delay_msg)
        return Decoupler("simplified", D, G, proper, causal, True, msg, artificial_delays=art)
    # inverted (figure 4.4): the direct path carries the artificial delays so that, when the
    # decoupler is causal, the loops see diag(P11, P22) exactly.
    direct = TfMatrix([[1.0, 0.0], [0.0, 1.0]], **names)
    Fb = TfMatrix([[0.0, D12], [D21, 0.0]], **names)
    G = TfMatrix([[P11, 0.0], [0.0, P22]], **gnames)
    Deq = None
    if causal:
        den = _add(tf(1.0), -_mul(D12, D21))
        if isinstance(den, Fotf):
            Deq = TfMatrix([[tf(1.0) / den, D12 / den], [D21 / den, tf(1.0) / den]], **names)
    msg = ("proper" if proper else "; ".join(problems)) + (
        "; causal: P @ D = diag(P11, P22) exactly" if causal else
        ";" + delay_msg + " With delays in the feedback path P @ D is diag(P11, P22) only approximately.")
    return Decoupler("inverted", Deq, G, proper, causal, causal, msg, direct=direct, feedback=Fb,
                     artificial_delays={"D12": art["D12"], "D21": art["D21"]})


def _det(M):
    """Determinant of a small square list of Fotf by cofactor expansion along the first row."""
    n = len(M)
    if n == 1:
        return M[0][0]
    acc = tf(0.0)
    for j in range(n):
        if _is_zero(M[0][j]):
            continue
        minor = [row[:j] + row[j + 1:] for row in M[1:]]
        term = _mul(M[0][j], _det(minor))
        acc = _add(acc, term if j % 2 == 0 else -term)
    return acc


def simplified_decoupler(sys):
    """Simplified decoupling of an n x n process by inversion (generalises eq. 4.14, cf. 5.4.2).

    ``D_ij = (P^-1)_ij / (P^-1)_jj = C_ji / C_jj`` (C the cofactors of P; ``det P`` cancels), so
    ``D_jj = 1`` and ``P @ D = diag(1 / (P^-1)_jj) = diag(det P / C_jj)``. For n = 2 this is
    eq. 4.14 / 4.15. Delay-free elements only (with delays the cofactors are quasi-polynomials).

    Returns
    -------
    Decoupler
        ``proper=False`` with the improper elements named when a D_ij is improper.
    """
    P = _as_matrix(sys)
    _square(P, "decoupling")
    _check_fotf(P)
    n = P.noutputs
    if any(P[i, j].delay > _DELAY_TOL for i in range(n) for j in range(n)):
        raise ValueError("simplified_decoupler handles delay-free n x n elements; for TITO processes "
                         "with delay use decoupler(P, 'simplified') (eq. 4.20)")
    M = [[P[i, j] for j in range(n)] for i in range(n)]

    def cof(i, j):
        minor = [r[:j] + r[j + 1:] for k, r in enumerate(M) if k != i]
        c = _det(minor) if n > 1 else tf(1.0)
        return c if (i + j) % 2 == 0 else -c

    C = [[cof(i, j) for j in range(n)] for i in range(n)]
    for j in range(n):
        if _is_zero(C[j][j]):
            raise ValueError(f"cofactor C[{j},{j}] is zero: (P^-1)_{j}{j} = 0, no simplified decoupler")
    if abs(np.linalg.det(P.dcgain())) < 1e-12 * max(1.0, np.max(np.abs(P.dcgain()))) ** n:
        raise ValueError("the DC gain matrix of P is singular; no decoupler by inversion")
    rows = [[tf(1.0) if i == j else (tf(0.0) if _is_zero(C[j][i]) else C[j][i] / C[j][j])
             for j in range(n)] for i in range(n)]
    D = TfMatrix(rows, inputs=P.input_names, outputs=P.input_names)
    det = _det(M)
    G = TfMatrix([[det / C[j][j] if i == j else 0.0 for j in range(n)] for i in range(n)],
                 inputs=P.input_names, outputs=P.output_names)
    bad = [f"D[{i},{j}]" for i in range(n) for j in range(n) if not _is_zero(D[i, j]) and not D[i, j].is_proper()]
    msg = "proper" if not bad else f"improper elements {bad}: not realizable (cf. eq. 4.16)"
    # The Fotf algebra multiplies out numerators and denominators; verify the result numerically
    # against the inverse of P(s) so that lost precision is reported, not hidden.
    s = 1j * np.logspace(-3, 3, 13)
    Pi = np.linalg.inv(P(s))
    Dref = Pi / np.diagonal(Pi, axis1=1, axis2=2)[:, None, :]
    dev = float(np.max(np.abs(D(s) - Dref)) / max(1.0, np.max(np.abs(Dref))))
    exact = dev <= 1e-8
    if not exact:
        msg += (f"; the Fotf elements deviate from P(s)^-1 by {dev:.2g} (relative) at test points on "
                "the imaginary axis: precision lost in the multiplied-out polynomials")
    return Decoupler("simplified", D, G, not bad, True, exact, msg)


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
        if hasattr(decoupler, "method") and hasattr(decoupler, "D"):
            if structure is not None:
                raise ValueError("structure is given by the Decoupler itself; pass it only with a 2-D list")
            if decoupler.method == "inverted":
                if not getattr(decoupler, "exact", True):
                    raise ValueError(
                        "the inverted decoupler of this process is non-causal (L12 < L11 or L21 < L22): its feedback "
                        "elements -P12/P11 and -P21/P22 would need negative delays, and artificial delays inside the "
                        "feedback loop (figure 4.4) do not decouple (P D keeps large off-diagonal terms); realize "
                        "decoupler(P, method='simplified'), whose eq. 4.20 delays decouple exactly")
                n = decoupler.direct.noutputs
                direct = [[decoupler.direct[i, j] for j in range(n)] for i in range(n)]
                feedback = [[decoupler.feedback[i, j] for j in range(n)] for i in range(n)]
                structure = "inverted"
            else:
                if decoupler.D is None:
                    raise ValueError(f"the {decoupler.method} decoupler has no realizable D: "
                                     f"{getattr(decoupler, 'message', '')}")
                n = decoupler.D.noutputs
                direct = [[decoupler.D[i, j] for j in range(n)] for i in range(n)]
                feedback = None
                structure = "series"
        else:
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

        def limits(x):
            return None if x is None else np.ascontiguousarray(np.broadcast_to(np.asarray(x, dtype=float), (n,)))

        self._impl = _core.DecouplerFilter(
            _core.DecouplerStructure.series if structure == "series" else _core.DecouplerStructure.inverted,
            cdirect, cfeedback, float(dt), omega_b=float(omega_b),
            omega_h=None if omega_h is None else float(omega_h), order=int(order),
            method=_approximation(approximation), delay_order=int(delay_order), points=int(points),
            lower=limits(lower), upper=limits(upper))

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
