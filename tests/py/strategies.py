"""Shared Hypothesis strategies and the call contract of the property suite (issue 11).

The contract for every public call: it raises ValueError or TypeError with a message that says
something (not an internal error that happens to derive from ValueError: LinAlgError,
UnicodeError; MemoryError for a size beyond the machine, as numpy), or it returns numbers that are finite wherever the result claims success, and it
returns within ``LIMIT_S`` seconds.

A C++ loop does not see a Python signal, and a crash kills the process it runs in, so each
example runs in a worker process (:class:`Guard`). The time limit is on the worker's CPU time, so
that it means the same on an idle and on a loaded machine: a call that used more than
``LIMIT_S`` seconds fails, one that runs on is killed by its CPU rlimit a little later
(SIGXCPU), and a wall-clock backstop catches a worker that blocks without computing. A crash is
the worker's exit code, a contract violation the AssertionError that the check function raised
in the worker, with its traceback. The worker has a 3 GB address-space limit, so a hostile size
fails fast with MemoryError instead of swapping the machine, and treats warnings as errors, as
the suite's ``filterwarnings = ["error"]`` does.
"""
from __future__ import annotations

import math
import multiprocessing
import signal
import time
import traceback
import warnings

import numpy as np
from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

LIMIT_S = 2.0
WALL_LIMIT_S = 300.0
MEMORY_LIMIT = 3 << 30

# Deterministic (derandomize), no example database in the tree, our own time guard instead of
# Hypothesis' deadline (which the worker's first start would trip).
PROPS = settings(derandomize=True, database=None, deadline=None, max_examples=60,
                 suppress_health_check=[HealthCheck.too_slow], print_blob=False)


# --- the worker ------------------------------------------------------------------------------
def _warm(module):
    import importlib

    importlib.import_module(module)


def _serve(conn):
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
    resource.setrlimit(resource.RLIMIT_CORE, (0, 0))   # a crash or SIGXCPU leaves no core file
    warnings.simplefilter("error")
    import fracpp  # noqa: F401  (import once, before the first timed call)

    conn.send("ready")
    while True:
        try:
            fn, args, limit = conn.recv()
        except EOFError:
            return
        start = time.process_time()
        resource.setrlimit(resource.RLIMIT_CPU, (int(start + limit) + 3, resource.RLIM_INFINITY))
        try:
            reply = ("ok", fn(*args))
        except BaseException as e:  # noqa: BLE001 (report everything, the parent judges)
            reply = ("error", type(e).__name__, str(e), traceback.format_exc())
        conn.send(reply + (time.process_time() - start,))


class Guard:
    """Runs ``fn(*args)`` in a worker process within ``limit`` seconds of CPU time (``fn`` a
    module-level function, ``args`` picklable). Raises AssertionError when the call is slower,
    crashes the worker, or raises (its traceback in the message)."""

    def __init__(self, limit=LIMIT_S):
        self.limit = limit
        self._proc = None
        self._conn = None

    def _start(self):
        ctx = multiprocessing.get_context("spawn")
        parent, child = ctx.Pipe()
        self._proc = ctx.Process(target=_serve, args=(child,), daemon=True)
        self._proc.start()
        child.close()
        self._conn = parent
        if not parent.poll(WALL_LIMIT_S) or parent.recv() != "ready":
            self.close()
            raise RuntimeError("the property-test worker did not start")

    def close(self):
        if self._proc is not None:
            self._proc.kill()
            self._proc.join()
            self._conn.close()
        self._proc = self._conn = None

    def __call__(self, fn, *args):
        if self._proc is None or not self._proc.is_alive():
            self._start()
            # Import the check's module (and what it imports) before the first timed call.
            self._conn.send((_warm, (fn.__module__,), 120.0))
            if not self._conn.poll(WALL_LIMIT_S) or self._conn.recv()[0] != "ok":
                self.close()
                raise RuntimeError(f"the property-test worker could not import {fn.__module__}")
        call = f"{fn.__name__}{args!r}"
        self._conn.send((fn, args, self.limit))
        if not self._conn.poll(WALL_LIMIT_S):
            self.close()
            raise AssertionError(f"hang: {call} did not return within {WALL_LIMIT_S} s of wall-clock time")
        try:
            reply = self._conn.recv()
        except EOFError:
            self._proc.join()
            code = self._proc.exitcode
            self.close()
            if code == -signal.SIGXCPU:
                raise AssertionError(f"hang: {call} ran past its CPU limit of {self.limit} s") from None
            raise AssertionError(f"crash: {call} killed the worker (exit code {code})") from None
        *reply, cpu = reply
        if reply[0] != "ok":
            _, name, message, tb = reply
            raise AssertionError(f"{call} raised {name}: {message}\n--- in the worker ---\n{tb}")
        if cpu > self.limit:
            raise AssertionError(f"slow: {call} took {cpu:.2f} s of CPU time (limit {self.limit} s)")
        return reply[1]


# --- the contract, used inside the worker ------------------------------------------------------
class _Refused:
    def __repr__(self):
        return "REFUSED"


REFUSED = _Refused()
_INTERNAL = (np.linalg.LinAlgError, UnicodeError)


def attempt(fn, *args, **kwargs):
    """``fn(*args, **kwargs)``, or REFUSED when it raises ValueError/TypeError with a message
    (or MemoryError, as numpy does for a size beyond the machine); any other exception, an empty
    message or an internal error class propagates as a failure."""
    try:
        return fn(*args, **kwargs)
    except (ValueError, TypeError, MemoryError) as e:
        if isinstance(e, _INTERNAL):
            raise AssertionError(f"internal error leaked to the user: {type(e).__name__}: {e}") from e
        if not str(e).strip():
            raise AssertionError(f"{type(e).__name__} with an empty message") from e
        return REFUSED


def finite(x, what, allow_inf=False):
    """Asserts that ``x`` (number or array) has no NaN (and no inf unless ``allow_inf``)."""
    a = np.asarray(x)
    if a.dtype == object:
        raise AssertionError(f"{what} is not numeric: {x!r}")
    bad = np.isnan(a) if allow_inf else ~np.isfinite(a)
    if np.any(bad):
        raise AssertionError(f"{what} is not finite: {a.ravel()[np.flatnonzero(bad)[:4]]}")


def successful_fields_finite(result, fields, what, allow_inf=()):
    """For a result with ``success``: when it claims success, each named field is finite; a
    failure must carry a message."""
    if result.success:
        for f in fields:
            finite(getattr(result, f), f"{what}.{f}", allow_inf=f in allow_inf)
    else:
        assert str(result.message).strip(), f"{what}: success False without a message"


# --- strategies ---------------------------------------------------------------------------------
SPECIAL_FLOATS = (0.0, -0.0, 1.0, -1.0, 0.5, 2.0, math.nan, math.inf, -math.inf, 1e308, -1e308,
                  1.7976931348623157e308, 5e-324, 1e-308, 1e-300, 1e300, 1e16, 1e-16)

hostile_floats = st.one_of(st.sampled_from(SPECIAL_FLOATS),
                           st.floats(allow_nan=True, allow_infinity=True),
                           st.floats(-10, 10))
moderate_floats = st.floats(-10, 10, allow_nan=False, allow_infinity=False)


def hostile_arrays(max_size=6):
    """Lists of hostile floats (empty included), sometimes nested one level deeper."""
    flat = st.lists(hostile_floats, max_size=max_size)
    return st.one_of(flat, flat.map(lambda v: [v]), st.just([]), st.sampled_from([[[]], [[1.0, 2.0], [3.0]]]))


# Texts of numbers, hostile ones included (the parser has no nan/inf literals).
number_texts = st.one_of(
    st.sampled_from(["0", "1", "2", "0.5", ".5", "5.", "1e308", "1.7976931348623157e308", "1e309",
                     "1e-400", "5e-324", "0.0", "00001", "9" * 400, "1e", "1e+", "1.2.3", "nan",
                     "inf", "1_000", "0x10"]),
    st.floats(0, 1e6, allow_nan=False).map(repr),
    st.integers(0, 10**6).map(str))

exponent_texts = st.one_of(number_texts, st.sampled_from(["-1", "-0.5", "(1/3)", "(-2)", "1e300", "-1e300",
                                                         "0.001", "1000", "1001", "s", "(s+1)"]))


def _binary(children):
    ops = st.sampled_from(["+", "-", "*", "/", " ", "**"])
    return st.tuples(children, ops, children).map(lambda t: f"{t[0]}{t[1]}{t[2]}")


def _wrapped(children):
    return st.one_of(
        children.map(lambda c: f"({c})"),
        children.map(lambda c: f"-{c}"),
        st.tuples(children, exponent_texts).map(lambda t: f"({t[0]})^{t[1]}"),
        number_texts.map(lambda L: f"exp(-{L}*s)"),
        number_texts.map(lambda L: f"exp({L} s)"),
    )


tf_expressions = st.recursive(
    st.one_of(st.just("s"), number_texts, exponent_texts.map(lambda e: f"s^{e}")),
    lambda children: st.one_of(_binary(children), _wrapped(children)),
    max_leaves=12)

hostile_texts = st.one_of(
    st.text(max_size=30),
    st.sampled_from(["", " ", "\t\n", "(((", ")", "s^", "exp(", "exp(-s", "s^s", "1/0", "1/(s-s)", "s²",
                     "ｓ+1", "s\x00+1", "\x00", "1/(s\u00a0+1)", "é", "exp(-s)^0.5", "exp(s)", "sss", "s ^ ^ 2", "2**-**2"]),
    st.integers(150, 260).map(lambda n: "(" * n + "s" + ")" * n),
    st.integers(150, 260).map(lambda n: "-" * n + "s"),
    st.integers(100, 140).map(lambda n: "exp(" * n + "-s" + ")" * n),
    st.integers(100, 2000).map(lambda n: "s+" * n + "1"),
    st.integers(10, 300).map(lambda n: "s^" * n + "2"),
)


@st.composite
def fotf_terms(draw, max_terms=3, max_order=3.0, grid=10, coeff=moderate_floats, delay=True):
    """``(num_coeffs, num_exponents, den_coeffs, den_exponents, delay)`` of a well-formed FO
    transfer function: exponents on the commensurate grid k / grid up to ``max_order``, a
    non-zero denominator."""
    def poly(min_size):
        n = draw(st.integers(min_size, max_terms))
        exps = draw(st.lists(st.integers(0, int(max_order * grid)), min_size=n, max_size=n, unique=True))
        cs = draw(st.lists(coeff.filter(lambda c: abs(c) > 1e-3), min_size=n, max_size=n))
        return cs, [e / grid for e in exps]

    nc, ne = poly(1)
    dc, de = poly(1)
    L = draw(st.sampled_from([0.0, 0.5]) | st.floats(0, 5)) if delay else 0.0
    return nc, ne, dc, de, L


@st.composite
def stable_first_order(draw):
    """``(K, a, alpha)`` of ``K / (a s^alpha + 1)``, alpha in (0, 1), a > 0 (stable)."""
    K = draw(st.floats(0.1, 10) | st.floats(-10, -0.1))
    a = draw(st.floats(0.1, 10))
    alpha = draw(st.floats(0.05, 0.95))
    return K, a, alpha


@st.composite
def integer_polys(draw, max_degree=4):
    """``(num, den)`` coefficient lists in descending powers, leading coefficients non-zero."""
    c = st.floats(-10, 10, allow_nan=False).filter(lambda x: abs(x) > 0.05)
    dd = draw(st.integers(0, max_degree))
    nd = draw(st.integers(0, dd))
    return draw(st.lists(c, min_size=nd + 1, max_size=nd + 1)), draw(st.lists(c, min_size=dd + 1, max_size=dd + 1))


complex_points = st.builds(complex, st.floats(-5, 5), st.floats(-5, 5)).filter(lambda z: abs(z) > 1e-3)

hostile_times = st.one_of(
    st.lists(st.floats(0, 100), min_size=1, max_size=8),
    st.lists(hostile_floats, max_size=8),
    st.sampled_from([[], [0.0], [1e308], [5e-324], [3.0, 1.0, 2.0], [1.0, 1.0, 1.0], [-1.0, 0.0],
                     [0.0, 1e300], [[0.0, 1.0]]]),
    hostile_floats)
