"""Pseudo state space models of commensurate order (dissertation sections 2.2-2.3 and 4.1).

``D^alpha x = A x + B u``, ``y = C x + D u`` (Caputo, one order alpha in (0, 2) for all states).
:func:`ss` builds a :class:`FoStateSpace`; it converts to and from :class:`~fracpp.Fotf`
exactly in ``sigma = s**alpha`` (eq. 2.95-2.96), simulates through :func:`~fracpp.solve_linear_fode`
and :func:`~fracpp.linear_fode_exact`, and tests controllability and observability (theorems 7-8)
with the Gramians of definitions 23-24.
"""
import numpy as np

from . import _core
from ._base import LTI
from ._response import StateSpaceResponse, TimeResponse, unit_steps
from ._validate import control_kind, control_ss_matrices, matrix
from .lti import Fotf
from .mimo import tf_matrix
from .solvers import linear_fode_exact, solve_linear_fode

__all__ = ["FoStateSpace", "StateSpaceResponse", "ss", "tf2ss", "ss2tf"]


def _alpha(alpha):
    try:
        a = float(alpha)
    except (TypeError, ValueError):
        raise ValueError(f"alpha must be a real scalar in (0, 2), got {alpha!r}") from None
    if not np.isfinite(a) or a <= 0 or a >= 2:
        raise ValueError(f"alpha must be in (0, 2), got {alpha}")
    return a


class FoStateSpace(LTI):
    """Commensurate pseudo state space ``D^alpha x = A x + B u``, ``y = C x + D u`` (Caputo).

    Build with :func:`ss`. Attributes ``A, B, C, D, alpha`` (so the model can be passed directly
    to :class:`~fracpp.FractionalStepper`, :func:`~fracpp.solve_linear_fode` and
    :func:`~fracpp.linear_fode_exact`), ``nstates``, ``ninputs``, ``noutputs``.
    """

    __array_priority__ = 100

    def __init__(self, alpha, A, B, C, D=None):
        self.alpha = _alpha(alpha)
        A = matrix(A, "A")
        if A.shape[0] != A.shape[1] or A.size == 0:
            raise ValueError(f"A must be a non-empty square matrix, got shape {A.shape}")
        n = A.shape[0]
        b = np.asarray(B)
        B = matrix(b.reshape(-1, 1) if b.ndim == 1 else b, "B", rows=n)
        C = matrix(C, "C", cols=n)
        m, p = B.shape[1], C.shape[0]
        D = np.zeros((p, m)) if D is None else matrix(D, "D")
        if D.shape != (p, m):
            if D.size == 1:
                D = np.full((p, m), D.item())
            else:
                raise ValueError(f"D must have shape ({p}, {m}), got {D.shape}")
        self.A, self.B, self.C, self.D = A, B, C, D

    nstates = property(lambda self: self.A.shape[0])
    ninputs = property(lambda self: self.B.shape[1])
    noutputs = property(lambda self: self.C.shape[0])

    def issiso(self):
        return self.ninputs == 1 and self.noutputs == 1

    # --- frequency domain ---------------------------------------------------------------------
    def __call__(self, s):
        """``C (s^alpha I - A)^-1 B + D`` (principal branch of s^alpha).

        Returns a complex ``(noutputs, ninputs)`` array for scalar ``s``, else
        ``(noutputs, ninputs) + s.shape``.
        """
        s_arr = np.asarray(s, dtype=complex)
        sig = (s_arr.reshape(-1)) ** self.alpha
        n = self.nstates
        M = sig[:, None, None] * np.eye(n) - self.A
        X = np.linalg.solve(M, np.broadcast_to(self.B, (sig.size,) + self.B.shape))
        G = self.C @ X + self.D
        G = np.moveaxis(G, 0, -1)
        return G[..., 0] if s_arr.ndim == 0 else G.reshape(G.shape[:2] + s_arr.shape)

    def frequency_response(self, omega):
        """Complex ``G(j omega)``, shape ``(noutputs, ninputs, len(omega))``."""
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if w.ndim != 1 or not np.all(np.isfinite(w)) or np.any(w < 0):
            raise ValueError("omega must be a 1-D array of finite values >= 0")
        return self(1j * w)

    def eigenvalues(self):
        """Eigenvalues lambda of A (poles in sigma = s^alpha)."""
        return np.linalg.eigvals(self.A)

    def poles(self):
        """First-sheet poles in s: every solution of ``s**alpha = lambda`` (principal power,
        ``-pi < arg s <= pi``) for each eigenvalue lambda of A, the library's one sheet convention
        (``fracpp.first_sheet_roots``). For alpha <= 1 an eigenvalue has at most one (none when
        ``|arg lambda| > alpha pi``); for alpha > 1 it can have two."""
        lam = np.ascontiguousarray(self.eigenvalues(), dtype=complex)
        return np.asarray(_core.sheet_preimages(lam, float(self.alpha)))

    def stability_margin(self):
        """``min |arg lambda| - alpha pi / 2`` in degrees (Matignon): > 0 means stable."""
        lam = self.eigenvalues()
        ang = np.where(np.abs(lam) <= 1e-14 * max(1.0, np.abs(self.A).max()), 0.0, np.abs(np.angle(lam)))
        return float(np.degrees(ang.min() - self.alpha * np.pi / 2))

    def is_stable(self, tolerance_deg=1e-9):
        """Matignon's criterion: every eigenvalue of A has ``|arg lambda| > alpha pi / 2``
        (by more than ``tolerance_deg`` degrees; the boundary counts as not stable)."""
        return self.stability_margin() > tolerance_deg

    # --- conversions ---------------------------------------------------------------------------
    def to_tf(self):
        """Transfer function, exact in ``sigma = s^alpha`` (eq. 2.96).

        Entry (i, j) is ``[det(sigma I - A + B_j C_i) - det(sigma I - A)] / det(sigma I - A) + D_ij``
        (matrix determinant lemma), before cancelling common factors. SISO: a :class:`~fracpp.Fotf`;
        MIMO: a :class:`~fracpp.TfMatrix`.
        """
        den = np.real(np.poly(self.A))
        n = self.nstates
        scale = np.abs(den).max()
        expo = self.alpha * np.arange(n, -1, -1)
        rows = []
        for i in range(self.noutputs):
            row = []
            for j in range(self.ninputs):
                num = np.real(np.poly(self.A - np.outer(self.B[:, j], self.C[i]))) - den + self.D[i, j] * den
                num_scale = (np.abs(self.B[:, j]).max() * np.abs(self.C[i]).max() * max(1.0, np.abs(self.A).max()) ** n
                             + abs(self.D[i, j]) * scale)
                num = np.where(np.abs(num) <= 1e-13 * max(num_scale, 1e-300), 0.0, num)
                nz = num != 0
                if not nz.any():
                    row.append(Fotf([0.0], [0.0], [1.0], [0.0]))
                else:
                    dz = den != 0
                    row.append(Fotf(num[nz], expo[nz], den[dz], expo[dz]))
            rows.append(row)
        if self.issiso():
            return rows[0][0]
        return tf_matrix(rows)

    @classmethod
    def from_tf(cls, G, max_denominator=1000, tolerance=1e-9):
        """Controllable canonical form of a commensurate, delay-free, proper transfer function.

        SISO Fotf: states in D^q, q the largest order of which every exponent is an integer
        multiple, divided by the smallest integer that brings it below 2 (the fewest states; C++
        ``fracpp::commensurate_realization``, lti/realization.hpp, which the time responses'
        ``method="solver"`` uses too). ``b(sigma)/a(sigma)`` with ``sigma = s^q`` and monic
        ``a`` of degree n gives ``A`` the companion of ``a`` (last row ``-a_0 .. -a_{n-1}``),
        ``B = e_n``, ``C = [b_0 - a_0 b_n, ..., b_{n-1} - a_{n-1} b_n]``, ``D = b_n``.

        MIMO :class:`~fracpp.TfMatrix`: one such block per element on a common base order q of
        all elements, assembled block-diagonally (input j drives the blocks of column j, output i
        sums the blocks of row i). The realization is not minimal: its order is the sum of the
        elements' degrees.
        """
        if isinstance(G, Fotf):
            rows = [[G]]
        elif not isinstance(G, FoStateSpace) and all(hasattr(G, k) for k in ("noutputs", "ninputs", "__getitem__")):
            rows = [[G[i, j] for j in range(G.ninputs)] for i in range(G.noutputs)]
        else:
            raise ValueError(f"G must be a fracpp.Fotf or fracpp.TfMatrix, got {type(G).__name__}")
        elements = []
        for g in (g for r in rows for g in r):
            if not isinstance(g, Fotf):
                raise ValueError(f"elements must be fracpp.Fotf, got {type(g).__name__}")
            elements.append(g._c)
        r = _core.commensurate_realization(elements, len(rows), len(rows[0]), int(max_denominator), float(tolerance))
        return cls(r.alpha, r.A, r.B, r.C, r.D)

    def to_control(self):
        """The python-control ``StateSpace`` of an integer-order model (alpha = 1); ValueError
        otherwise."""
        if self.alpha != 1.0:
            raise ValueError(f"to_control needs alpha = 1 (python-control has integer orders only), got alpha = "
                             f"{self.alpha:g}: approximate s^{self.alpha:g} by a rational function first "
                             "(fracpp.oustaloup)")
        import control
        return control.ss(self.A, self.B, self.C, self.D)

    # --- controllability and observability (theorems 7-8) ------------------------------------------
    def controllability_matrix(self):
        """``[B, AB, ..., A^(n-1) B]`` (eq. 4.5)."""
        cols, blk = [], self.B
        for _ in range(self.nstates):
            cols.append(blk)
            blk = self.A @ blk
        return np.hstack(cols)

    def observability_matrix(self):
        """``[C; CA; ...; C A^(n-1)]`` (eq. 4.2)."""
        rows, blk = [], self.C
        for _ in range(self.nstates):
            rows.append(blk)
            blk = blk @ self.A
        return np.vstack(rows)

    def is_controllable(self, tol=None):
        return int(np.linalg.matrix_rank(self.controllability_matrix(), tol)) == self.nstates

    def is_observable(self, tol=None):
        return int(np.linalg.matrix_rank(self.observability_matrix(), tol)) == self.nstates

    def _T(self, T):
        T = float(T)
        if not np.isfinite(T) or T <= 0:
            raise ValueError(f"T must be finite and > 0, got {T}")
        return T

    def controllability_gramian(self, T, levels=40, nodes=16):
        """Definition 24 on [0, T] with ``E_alpha(A, t) = Phi(t) = t^(alpha-1) E_{alpha,alpha}(A t^alpha)``
        (eq. 2.56), i.e. ``int_0^T t^(alpha-1) E_{a,a}(A t^a) B B^T E_{a,a}(A^T t^a) dt``
        (substituting t = T - tau in eq. 4.4). Computed in C++ by Gauss-Legendre on panels graded
        geometrically towards t = 0 (the t^(alpha-1) singularity). At alpha = 1 it is the usual ``int_0^T e^{At} B B^T e^{A^T t} dt``."""
        return np.asarray(_core.ss_controllability_gramian(self.A, self.B, self.alpha, self._T(T),
                                                           int(levels), int(nodes)))

    def observability_gramian(self, T, levels=40, nodes=16):
        """Definition 23 on [0, T]: ``int_0^T E_alpha(A^T t^alpha) C^T C E_alpha(A t^alpha) dt``
        (eq. 4.1, E_alpha = E_{alpha,1}, the state transition matrix)."""
        return np.asarray(_core.ss_observability_gramian(self.A, self.C, self.alpha, self._T(T),
                                                         int(levels), int(nodes)))

    # --- time responses ------------------------------------------------------------------------
    def _time(self, t):
        t = np.asarray(t, dtype=float)
        if t.ndim != 1 or t.size < 1 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
            raise ValueError("t must be a 1-D, finite, strictly increasing array")
        return t

    def step_response(self, t, input=None, method="exact", squeeze=None):
        """Unit-step response from rest, one trace per input.

        Parameters
        ----------
        t : array_like
            Increasing times (uniform for ``method`` other than ``"exact"``).
        input : int, optional
            Only this input; otherwise all.
        method : str
            ``"exact"`` (matrix Mittag-Leffler function, :func:`~fracpp.linear_fode_exact`) or a
            :func:`~fracpp.solve_linear_fode` method such as ``"pi-trapezoidal"``.

        Returns
        -------
        TimeResponse
            ``outputs`` (noutputs, ninputs, n_times), squeezed to (n_times,) for SISO.
        """
        t = self._time(t)
        inputs = range(self.ninputs) if input is None else [int(input)]
        if any(j < 0 or j >= self.ninputs for j in inputs):
            raise ValueError(f"input must be in [0, {self.ninputs}), got {input}")
        if method == "exact":
            cols = list(inputs)
            r = _core.ss_step_response(self.A, self.B[:, cols], self.C, self.D[:, cols], self.alpha, t)
            y = r.outputs.reshape(self.noutputs, len(cols), t.size)
            x = r.states.reshape(len(cols), self.nstates, t.size).transpose(1, 0, 2)
            if (self.issiso() if squeeze is None else squeeze):
                y = np.squeeze(y)
            return TimeResponse(t, y, self._steps(cols, t, y), r.success, r.message, method=method,
                                title="step response", states=x, ntraces=len(cols), issiso=y.ndim == 1)
        ys, xs, ok, msg = [], [], True, ""
        for j in inputs:
            u = np.zeros((self.ninputs, t.size))
            u[j] = 1.0
            r = solve_linear_fode(self, t, u, None, method)
            ys.append(r.y)
            xs.append(r.x)
            ok, msg = ok and r.success, msg or r.message
        y = np.stack(ys, axis=1)
        x = np.stack(xs, axis=1)
        if squeeze is None:
            squeeze = self.issiso()
        if squeeze:
            y = np.squeeze(y)
        cols = list(inputs)
        return TimeResponse(t, y, self._steps(cols, t, y), ok, msg, method=method, title="step response",
                            states=x, ntraces=len(cols), issiso=y.ndim == 1)

    def _steps(self, cols, t, y):
        # The unit steps, python-control's (ninputs, ntraces, ntimes), squeezed like the outputs.
        u = unit_steps(self.ninputs, t.size, False)[:, cols]
        return u.reshape(-1) if y.ndim == 1 and u.shape[0] == 1 else u

    def forced_response(self, t, u=None, x0=None, method="pi-trapezoidal", squeeze=None):
        """Response to samples ``u`` (interpolated linearly, :func:`~fracpp.solve_linear_fode`)
        from Caputo initial state ``x0`` (shape (n,), or (n, 2) with x'(0) for alpha > 1).
        ``method="exact"`` treats ``u`` as held (piecewise constant) instead.

        Returns a :class:`~fracpp.TimeResponse` with ``outputs`` (noutputs, n_times), squeezed to
        (n_times,) for single-output systems by default.
        """
        t = self._time(t)
        if method == "exact":
            r = linear_fode_exact(self, t, u, x0)
        else:
            r = solve_linear_fode(self, t, u, x0, method)
        y = r.y
        if squeeze is None:
            squeeze = self.noutputs == 1
        if squeeze:
            y = y[0]
        return TimeResponse(t, y, u, r.success, r.message, method=method, title="forced response", states=r.x)

    def initial_response(self, t, x0, squeeze=None):
        """Free response ``x(t) = E_alpha(A t^alpha) x0`` (+ ``t E_{alpha,2}(A t^alpha) x0'`` for
        alpha > 1), exact through the matrix Mittag-Leffler function."""
        if x0 is None:
            raise ValueError("x0 must be given for an initial response")
        return self.forced_response(t, None, x0, method="exact", squeeze=squeeze)

    # --- misc ----------------------------------------------------------------------------------
    def __getitem__(self, key):
        """``sys[outputs, inputs]``: the subsystem from the chosen inputs to the chosen outputs
        (ints or slices; the states are kept)."""
        if not isinstance(key, tuple) or len(key) != 2:
            raise ValueError("index as sys[outputs, inputs]")
        rows = np.atleast_1d(np.arange(self.noutputs)[key[0]])
        cols = np.atleast_1d(np.arange(self.ninputs)[key[1]])
        if rows.size == 0 or cols.size == 0:
            raise ValueError("sys[outputs, inputs] must select at least one output and one input")
        return FoStateSpace(self.alpha, self.A, self.B[:, cols], self.C[rows], self.D[np.ix_(rows, cols)])

    def __repr__(self):
        return (f"FoStateSpace(alpha={self.alpha}, nstates={self.nstates}, ninputs={self.ninputs}, "
                f"noutputs={self.noutputs})")

    def __str__(self):
        np_str = lambda M: np.array2string(M, precision=4, suppress_small=True)  # noqa: E731
        return (f"D^{self.alpha:g} x = A x + B u,  y = C x + D u\nA =\n{np_str(self.A)}\nB =\n{np_str(self.B)}\n"
                f"C =\n{np_str(self.C)}\nD =\n{np_str(self.D)}")


def ss(alpha, A=None, B=None, C=None, D=None):
    """Pseudo state space model ``D^alpha x = A x + B u``, ``y = C x + D u``.

    ``ss(sys)`` with one argument converts a python-control ``StateSpace`` (alpha = 1, the same
    matrices) or ``TransferFunction`` (its python-control realization), or realizes a fracpp
    Fotf / TfMatrix as :meth:`FoStateSpace.from_tf` does.

    Parameters
    ----------
    alpha : float
        Commensurate order in (0, 2).
    A, B, C : array_like
        (n, n), (n, m), (p, n) real matrices (1-D B is a column, 1-D C a row).
    D : array_like, optional
        (p, m) feedthrough (zero by default; a scalar is broadcast).

    Returns
    -------
    FoStateSpace

    Examples
    --------
    The dissertation's example (eq. 2.95):

    >>> import fracpp
    >>> sys = fracpp.ss(0.7, [[0, 1], [-0.1, -0.2]], [0, 1], [0.1, 0.3])
    >>> G = sys.to_tf()   # (3 s^0.7 + 1) / (10 s^1.4 + 2 s^0.7 + 1)
    """
    if A is None and B is None and C is None and D is None:
        return _one_system(alpha)
    if A is None or B is None or C is None:
        raise ValueError("ss takes (alpha, A, B, C[, D]) or one system")
    return FoStateSpace(alpha, A, B, C, D)


def _one_system(sys):
    kind = control_kind(sys)
    if kind == "ss":
        return FoStateSpace(1.0, *control_ss_matrices(sys))
    if kind == "tf":
        import control
        return FoStateSpace(1.0, *control_ss_matrices(control.ss(sys)))
    if isinstance(sys, FoStateSpace):
        return sys
    if isinstance(sys, LTI):
        return FoStateSpace.from_tf(sys)
    raise ValueError("ss takes (alpha, A, B, C[, D]) or one system (a python-control StateSpace or "
                     f"TransferFunction, a fracpp Fotf or TfMatrix), got {type(sys).__name__}")


ss.from_tf = FoStateSpace.from_tf


def tf2ss(G):
    """Controllable canonical realisation of a commensurate, delay-free Fotf or TfMatrix; see
    :meth:`FoStateSpace.from_tf`."""
    return FoStateSpace.from_tf(G)


def ss2tf(sys):
    """Transfer function of a :class:`FoStateSpace`; see :meth:`FoStateSpace.to_tf`."""
    if not isinstance(sys, FoStateSpace):
        raise ValueError(f"sys must be a FoStateSpace, got {type(sys).__name__}")
    return sys.to_tf()
