"""Control laws, one per module, all sharing the port contract of :mod:`.base`."""

from smclab.systems.controllers.base import JointController
from smclab.systems.controllers.gains import Gains
from smclab.systems.controllers.implicit_smc import ImplicitSmcController, ImplicitSmcGains
from smclab.systems.controllers.implicit_super_twisting import (
    ImplicitSuperTwistingController,
    ImplicitSuperTwistingGains,
)
from smclab.systems.controllers.implicit_twisting import (
    ImplicitTwistingController,
    ImplicitTwistingGains,
)
from smclab.systems.controllers.pd import PdController, PdGains
from smclab.systems.controllers.rise import RiseController, RiseGains
from smclab.systems.controllers.sliding_mode import SlidingModeController, SlidingModeGains
from smclab.systems.controllers.super_twisting import SuperTwistingController, SuperTwistingGains
from smclab.systems.controllers.symbolic import (
    SymbolicController,
    SymbolicLaw,
    make_symbolic_controller,
)
from smclab.systems.controllers.tde_sliding_mode import TdeSlidingModeController, TdeSmcGains
from smclab.systems.controllers.twisting import TwistingController, TwistingGains

__all__ = [
    "Gains",
    "ImplicitSmcController",
    "ImplicitSmcGains",
    "ImplicitSuperTwistingController",
    "ImplicitSuperTwistingGains",
    "ImplicitTwistingController",
    "ImplicitTwistingGains",
    "JointController",
    "PdController",
    "PdGains",
    "RiseController",
    "RiseGains",
    "SlidingModeController",
    "SlidingModeGains",
    "SuperTwistingController",
    "SuperTwistingGains",
    "SymbolicController",
    "SymbolicLaw",
    "TdeSlidingModeController",
    "TdeSmcGains",
    "TwistingController",
    "TwistingGains",
    "make_symbolic_controller",
]
