"""Control laws, one per module, all sharing the port contract of :mod:`.base`."""

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.pd import PdController, PdGains
from smclab.systems.controllers.rise import RiseController, RiseGains
from smclab.systems.controllers.symbolic import (
    SymbolicController,
    SymbolicLaw,
    make_symbolic_controller,
)
from smclab.systems.controllers.tde_sliding_mode import TdeSlidingModeController, TdeSmcGains
from smclab.systems.controllers.twisting import TwistingController, TwistingGains

__all__ = [
    "Gains",
    "JointController",
    "PdController",
    "PdGains",
    "RiseController",
    "RiseGains",
    "SymbolicController",
    "SymbolicLaw",
    "TdeSlidingModeController",
    "TdeSmcGains",
    "TwistingController",
    "TwistingGains",
    "make_symbolic_controller",
]
