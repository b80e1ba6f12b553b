"""Input design for identification experiments (dissertation section 3.4.2): stairs, the three
input types of figure 3.13, and maximal-length pseudo-random binary sequences."""
import numpy as np

from .. import _core
from .._validate import integer

__all__ = ["stair_input", "gain_input", "figure_3_13_inputs", "prbs"]

_KINDS = ("relative", "absolute", "potential")




def stair_input(u_low, u_high, n_steps, hold):
    """Stair ``u_low, u_low + du, ..., u_high`` (``n_steps`` steps, ``n_steps + 1`` levels,
    ``du = (u_high - u_low) / n_steps``), each level held ``hold`` samples (figure 3.14)."""
    return np.asarray(_core.stair_input(float(u_low), float(u_high), integer(n_steps, "n_steps", 1),
                                        integer(hold, "hold", 1)))


def gain_input(kind, u_low, u_high, n_steps, hold):
    """One of the three inputs of figure 3.13 (levels ``u_i = u_low + i du``):

    - ``"relative"`` (for K_r, eq. 3.79): the stair ``u_0, u_1, ..., u_n``;
    - ``"absolute"`` (K_a, eq. 3.81): ``u_0, u_1, u_0, u_2, u_0, ..., u_n, u_0``;
    - ``"potential"`` (K_p, eq. 3.82): ``u_0, u_n, u_1, u_n, ..., u_{n-1}, u_n``.
    """
    if kind not in _KINDS:
        raise ValueError(f"kind must be one of {_KINDS}, got {kind!r}")
    return np.asarray(_core.gain_input(kind, float(u_low), float(u_high), integer(n_steps, "n_steps", 1),
                                       integer(hold, "hold", 1)))


def figure_3_13_inputs(u_low, u_high, n_steps, hold):
    """The three inputs of figure 3.13 as a dict ``{"relative": ..., "absolute": ..., "potential": ...}``."""
    return {k: gain_input(k, u_low, u_high, n_steps, hold) for k in _KINDS}


def prbs(n_bits, periods=1, hold=1, amplitude=1.0, offset=0.0):
    """Maximal-length PRBS from a Fibonacci LFSR with a primitive polynomial.

    Period ``2**n_bits - 1`` bits (``n_bits`` in [2, 24]), each held ``hold`` samples; values
    ``offset +- amplitude``. Per period ``2**(n_bits-1)`` high and ``2**(n_bits-1) - 1`` low bits;
    the circular autocorrelation of the +-1 sequence is 1 at lag 0 and ``-1/(2**n_bits - 1)`` at
    every other lag.
    """
    s = np.asarray(_core.prbs(integer(n_bits, "n_bits", 2), integer(periods, "periods", 1), integer(hold, "hold", 1)))
    amplitude, offset = float(amplitude), float(offset)
    if not (np.isfinite(amplitude) and np.isfinite(offset)):
        raise ValueError("amplitude and offset must be finite")
    return offset + amplitude * s
