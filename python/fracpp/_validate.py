"""Argument checks shared by the Python layer (the bottom of its import chain).

Each raises ValueError naming the parameter, like the C++ core's checks (common/validate.hpp),
so that a bad argument gets the same kind of message whether Python or C++ catches it.
"""
import numbers

import numpy as np

__all__ = ["real", "integer", "choice", "vector", "matrix", "control_kind", "control_tf_elements",
           "control_ss_matrices"]


def real(value, name, *, finite=False):
    """``value`` as a float; ``finite`` also refuses inf and nan."""
    if isinstance(value, (bool, str, bytes)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    if finite and not np.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def integer(value, name, minimum=None):
    """``value`` as an int (an integral float such as 3.0 is accepted; bools are not)."""
    ok = not isinstance(value, bool) and (
        isinstance(value, numbers.Integral)
        or (isinstance(value, numbers.Real) and float(value).is_integer()))
    if not ok or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise ValueError(f"{name} must be an integer{bound}, got {value!r}")
    return int(value)


def choice(value, allowed, name):
    """``value`` (case-insensitive) as one of the lowercase strings ``allowed``."""
    if not isinstance(value, str) or value.lower() not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(repr(a) for a in allowed)}, got {value!r}")
    return value.lower()


def vector(values, name, *, dtype=float, size=None, scalar=True, finite=False):
    """A contiguous 1-D array. ``scalar`` promotes a 0-d value to one entry; a complex array
    where ``dtype`` is float is refused, not truncated; ``size`` and ``finite`` add checks."""
    a = np.asarray(values)
    if np.iscomplexobj(a) and not np.issubdtype(np.dtype(dtype), np.complexfloating):
        raise ValueError(f"{name} must be real, got dtype {a.dtype}")
    try:
        a = np.asarray(a, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of real numbers, got {values!r}") from None
    if a.ndim == 0 and scalar:
        a = a.reshape(1)
    if a.ndim != 1:
        raise ValueError(f"{name} must be a 1-D array, got shape {a.shape}")
    if size is not None and a.size != size:
        raise ValueError(f"{name} must have {size} entries, got {a.size}")
    if finite and not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, element {int(np.argmin(np.isfinite(a)))} is not")
    return np.ascontiguousarray(a)


def matrix(value, name, rows=None, cols=None):
    """A real, finite 2-D float array (1-D and scalars promoted), with optional shape checks."""
    a = np.asarray(value)
    if a.dtype == object or not (np.issubdtype(a.dtype, np.number) or a.dtype == bool):
        raise ValueError(f"{name} must be numeric, got dtype {a.dtype}")
    if np.iscomplexobj(a):
        raise ValueError(f"{name} must be real")
    if a.ndim > 2:
        raise ValueError(f"{name} must be at most 2-D, got shape {a.shape}")
    m = np.atleast_2d(a.astype(float))
    if rows is not None and m.shape[0] != rows:
        raise ValueError(f"{name} must have {rows} rows, got shape {m.shape}")
    if cols is not None and m.shape[1] != cols:
        raise ValueError(f"{name} must have {cols} columns, got shape {m.shape}")
    if not np.all(np.isfinite(m)):
        raise ValueError(f"{name} must be finite")
    return m


def control_kind(obj):
    """``"tf"`` or ``"ss"`` for a python-control ``TransferFunction`` or ``StateSpace`` (found by
    its class, without importing control), else None. A discrete-time one (``dt`` not 0 or None)
    raises ValueError: fracpp's systems are continuous-time."""
    names = {c.__name__ for c in type(obj).__mro__ if c.__module__.split(".")[0] == "control"}
    kind = "tf" if "TransferFunction" in names else "ss" if "StateSpace" in names else None
    if kind is not None:
        dt = getattr(obj, "dt", 0)
        if dt is not None and dt is not False and dt != 0:
            raise ValueError(f"sys is a discrete-time python-control system (dt={dt!r}); fracpp handles "
                             "continuous-time systems only (dt=0), convert it with control.d2c first")
    return kind


def control_tf_elements(obj):
    """The elements of a python-control system as rows of ``(num, den)`` coefficient arrays in
    descending integer powers of s (a StateSpace is converted by python-control's ``tf``)."""
    ss = control_kind(obj) == "ss"
    if ss:
        import control
    rows = []
    for i in range(obj.noutputs):
        row = []
        for j in range(obj.ninputs):
            # Element by element: python-control converts a MIMO StateSpace only with slycot.
            g = control.tf(obj[i, j]) if ss else obj
            k = (0, 0) if ss else (i, j)
            num = np.atleast_1d(np.asarray(g.num_array[k], dtype=float))
            den = np.atleast_1d(np.asarray(g.den_array[k], dtype=float))
            if not (np.all(np.isfinite(num)) and np.all(np.isfinite(den))):
                raise ValueError(f"sys element [{i}, {j}] has non-finite coefficients")
            row.append((num, den))
        rows.append(row)
    return rows


def control_ss_matrices(obj):
    """``(A, B, C, D)`` of a python-control StateSpace as float arrays."""
    return tuple(np.atleast_2d(np.asarray(getattr(obj, k), dtype=float)) for k in "ABCD")
