"""fracpp: fractional-order modeling and control of MIMO processes.

A C++17 engine (``fracpp._core``, private) under a Python API shaped like python-control.
``fracpp.sweep`` (sweeps on Dask, the optional extra ``fracpp[distributed]``) is imported on first
use, so ``import fracpp`` never imports Dask.
"""
import importlib
from . import _core
from ._core import nlopt_version, sundials_version
from ._base import LTI
from . import special, calculus, approx, solvers, stepper, lti, timeresp, mimo, statespace
from . import identify, control, lab
from .special import *  # noqa: F401,F403
from .calculus import *  # noqa: F401,F403
from .approx import *  # noqa: F401,F403
from .solvers import *  # noqa: F401,F403
from .stepper import *  # noqa: F401,F403
from .lti import *  # noqa: F401,F403
from .timeresp import *  # noqa: F401,F403
from .mimo import *  # noqa: F401,F403
from .statespace import *  # noqa: F401,F403

__version__ = _core.version()

__all__ = (["__version__", "LTI", "nlopt_version", "sundials_version"]
           + special.__all__ + calculus.__all__ + approx.__all__ + solvers.__all__
           + stepper.__all__ + lti.__all__ + timeresp.__all__ + mimo.__all__
           + statespace.__all__)


def __getattr__(name):
    # PEP 562: fracpp.sweep loads dask.distributed, an optional dependency, only when asked for.
    if name == "sweep":
        return importlib.import_module(".sweep", __name__)
    raise AttributeError(f"module 'fracpp' has no attribute {name!r}")
