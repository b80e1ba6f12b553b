"""Identification of fractional-order processes (dissertation chapter 3): relay feedback,
FOPDT from frequency points, order scanning, nonlinear gains, MIMO element by element."""

__all__ = []

# Time-domain identification and nonlinear processes (fit, nonlinear, inputs).
from . import fit, nonlinear, inputs  # noqa: E402
from .fit import *  # noqa: F401,F403,E402
from .nonlinear import *  # noqa: F401,F403,E402
from .inputs import *  # noqa: F401,F403,E402

__all__ += fit.__all__ + nonlinear.__all__ + inputs.__all__
