"""The base of every fracpp system, like python-control's ``LTI``: the bottom of the engine
modules (lti, mimo, statespace and the responses build on it; it imports nothing of theirs).
"""
import numbers

import numpy as np

__all__ = ["LTI"]


class LTI:
    """What a transfer function, a transfer-function matrix and a pseudo state space share.

    ``ninputs``, ``noutputs`` and ``shape`` (``(noutputs, ninputs)``), ``issiso()``, the input
    ``delay`` (0 where the system has none), evaluation ``sys(s)`` at complex points, and
    indexing ``sys[i, j]``. A SISO system is its own only element: ``G[0, 0] is G``. Subclasses
    with several inputs or outputs override ``ninputs``, ``noutputs`` and ``__getitem__``.
    """

    __slots__ = ()

    @property
    def ninputs(self):
        return 1

    @property
    def noutputs(self):
        return 1

    @property
    def shape(self):
        return (self.noutputs, self.ninputs)

    def issiso(self):
        return self.noutputs == 1 and self.ninputs == 1

    @property
    def delay(self):
        """Input delay L (0 for a system without delay)."""
        return 0.0

    def __call__(self, s):
        raise NotImplementedError(f"{type(self).__name__} does not evaluate at complex points")

    def __getitem__(self, key):
        if not isinstance(key, tuple) or len(key) != 2:
            raise ValueError("index a system with two indices: sys[output, input]")
        for k, n, what in ((key[0], self.noutputs, "output"), (key[1], self.ninputs, "input")):
            if isinstance(k, (numbers.Integral, np.integer)) and not isinstance(k, bool):
                if not -n <= int(k) < n:
                    raise IndexError(f"{what} index {int(k)} out of range for {n} {what}s")
            elif not (isinstance(k, slice) and len(range(n)[k]) == n):
                raise ValueError(f"{what} index must be an int or a full slice of a SISO system, got {k!r}")
        return self
