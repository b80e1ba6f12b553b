"""Identification of fractional-order processes (dissertation chapter 3): relay feedback,
FOPDT from frequency points, order scanning, nonlinear gains, MIMO element by element."""

from . import relay as _relay, fopdt as _fopdt
from .relay import *  # noqa: F401,F403
from .fopdt import *  # noqa: F401,F403

# Time-domain identification and nonlinear processes (fit, nonlinear, inputs).
from . import fit, nonlinear, inputs
from .fit import *  # noqa: F401,F403
from .nonlinear import *  # noqa: F401,F403
from .inputs import *  # noqa: F401,F403

# MIMO identification element by element, with the RGA for pairing.
from .mimo import ElementIdentification, MimoIdentification, identify_mimo

__all__ = (_relay.__all__ + _fopdt.__all__ + fit.__all__ + nonlinear.__all__ + inputs.__all__
           + ["ElementIdentification", "MimoIdentification", "identify_mimo"])
