"""Identification of fractional-order processes (dissertation chapter 3): relay feedback,
FOPDT from frequency points, order scanning, nonlinear gains, MIMO element by element."""

__all__ = []
from .mimo import ElementIdentification, MimoIdentification, identify_mimo  # noqa: E402,F401
