"""Control of fractional-order processes: the FO-PID family, its real-time block, tuning and the
analysis of closed loops with delay (dissertation chapter 4).

>>> import fracpp
>>> C = fracpp.control.fopi(1.2, 0.8, 0.7)       # 1.2 + 0.8 / s^0.7
>>> L = C * fracpp.tf("12.8 exp(-s)/(16.7 s^0.5 + 1)")
"""
from . import pid, block, loop, tuning, rules, robustness, decentralized, mpc_model, mpc, esc, linearize, ilc
from .pid import *  # noqa: F401,F403
from .block import *  # noqa: F401,F403
from .loop import *  # noqa: F401,F403
from .tuning import *  # noqa: F401,F403
from .rules import *  # noqa: F401,F403
from .robustness import *  # noqa: F401,F403
from .decentralized import *  # noqa: F401,F403
from .mpc_model import *  # noqa: F401,F403
# The function mpc_model (star-imported above) replaces the module's name in this namespace.
from .mpc_model import __all__ as _mpc_model_all
from .mpc import *  # noqa: F401,F403
from .esc import *  # noqa: F401,F403
from .linearize import *  # noqa: F401,F403
from .ilc import *  # noqa: F401,F403

__all__ = (pid.__all__ + block.__all__ + loop.__all__ + tuning.__all__ + rules.__all__
           + robustness.__all__ + decentralized.__all__ + _mpc_model_all + mpc.__all__
           + esc.__all__ + linearize.__all__ + ilc.__all__)
