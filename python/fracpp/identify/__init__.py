"""Identification of fractional-order processes (dissertation chapter 3): relay feedback,
FOPDT from frequency points, order scanning, nonlinear gains, MIMO element by element."""

from . import relay as _relay, fopdt as _fopdt
from .relay import *  # noqa: F401,F403
from .fopdt import *  # noqa: F401,F403

__all__ = []
__all__ += _relay.__all__ + _fopdt.__all__
from .mimo import ElementIdentification, MimoIdentification, identify_mimo  # noqa: E402,F401
