"""The law registry: a law's name -> its LeafSystem class, its gains class and what it needs.

``smclab.diagrams.build_closed_loop`` puts any registered law on any robot. A law is a
:class:`~smclab.systems.controllers.base.JointController` subclass constructed as
``controller(num_joints, gains, period, **needs)``; what it reads beyond the common ports
(``plant_state``, ``stance``) it declares as input ports, and the builder connects those only
when they exist. Adding a law is its module plus one :func:`register_law` line (below, or in a
user's own code). A law written once as ``next_state``
(:class:`~smclab.systems.controllers.symbolic.SymbolicLaw`) has a symbolic form: the builder can
run it as a C++ system (``backend="cpp"``).
"""

import dataclasses
from importlib.metadata import entry_points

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
from smclab.systems.controllers.symbolic import SymbolicLaw
from smclab.systems.controllers.tde_sliding_mode import TdeSlidingModeController, TdeSmcGains
from smclab.systems.controllers.twisting import TwistingController, TwistingGains

__all__ = ["BACKENDS", "LAWS", "MODEL_NEEDS", "ROBOT_DATA", "Law", "choose_backend", "get_law",
           "laws", "load_plugins", "register_law", "unregister_law"]

#: The law back-ends: Drake's C++ systems or the Python ``JointController``.
BACKENDS = ("cpp", "python")

#: What a law may ask of the robot's nominal model: none, given when the robot has one, or a
#: must (a robot without a nominal model cannot run it).
MODEL_NEEDS = ("none", "optional", "required")

#: What else a law may take from the robot, as keyword arguments of the same names: the
#: joints' torque limits (N m, from the plant's actuators), their apparent inertia
#: ``1 / (M^-1)_ii`` at the initial pose (kg m^2) and the torques that hold that pose at rest
#: (N m, ``Robot.holding_torque``). See ``Robot.law_data``.
ROBOT_DATA = ("effort_limits", "joint_inertia", "initial_torque")


@dataclasses.dataclass(frozen=True)
class Law:
    """One registry entry.

    Attributes
    ----------
    name : str
        The ``--controller`` name.
    controller : type
        ``controller(num_joints, gains, period, **kwargs)`` -> a ``JointController``.
    gains : type
        Its :class:`~smclab.systems.controllers.gains.Gains` dataclass.
    model : {"none", "optional", "required"}
        Whether it takes ``model=NominalModel`` (the robot's nominal-model factory).
    servo_form : bool
        On a position-servo transmission the law *is* the servo (a joint PD): the builder
        sends ``q_cmd = q_d`` to the servo, with the law's gains, instead of driving the servo
        through the torque-to-position transformer.
    description : str
        One line for ``smclab list``.
    needs : tuple of str
        Robot data (:data:`ROBOT_DATA`) the law takes as keyword arguments.
    symbolic : bool
        Whether the law has a symbolic form (its update written once as ``next_state``), so it
        can run as a C++ system (its controller's ``cpp``). ``None`` at registration: inferred from
        the controller class (a :class:`~smclab.systems.controllers.symbolic.SymbolicLaw`).
    """

    name: str
    controller: type
    gains: type
    model: str = "none"
    servo_form: bool = False
    description: str = ""
    symbolic: bool = None
    needs: tuple = ()

    def __post_init__(self):
        if self.model not in MODEL_NEEDS:
            raise ValueError(f"law {self.name!r}: model must be one of {', '.join(MODEL_NEEDS)}, "
                             f"got {self.model!r}")
        unknown = [need for need in self.needs if need not in ROBOT_DATA]
        if unknown:
            raise ValueError(f"law {self.name!r}: unknown needs {', '.join(unknown)}; valid: "
                             f"{', '.join(ROBOT_DATA)}")
        object.__setattr__(self, "needs", tuple(self.needs))
        has_form = isinstance(self.controller, type) and issubclass(self.controller, SymbolicLaw)
        if self.symbolic is None:
            object.__setattr__(self, "symbolic", has_form)
        elif self.symbolic and not has_form:
            raise ValueError(f"law {self.name!r}: symbolic=True needs a SymbolicLaw controller "
                             "(its update written as next_state)")



#: Name -> :class:`Law`, in registration order.
LAWS = {}


def register_law(name, controller, gains, *, model="none", servo_form=False, description="",
                 symbolic=None, needs=(), replace=False):
    """Register a law under ``name`` and return its :class:`Law` (``symbolic``, ``needs``: see
    :class:`Law`; ``symbolic`` inferred by default).

    Raises
    ------
    ValueError
        For a name already taken (unless ``replace``), or an empty name.
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"a law needs a non-empty name, got {name!r}")
    if name in LAWS and not replace:
        raise ValueError(f"law {name!r} is already registered")
    law = Law(name, controller, gains, model, servo_form, description, symbolic, needs)
    LAWS[name] = law
    return law


def unregister_law(name):
    """Remove ``name`` from the registry (a no-op when absent)."""
    LAWS.pop(name, None)


_PLUGINS_LOADED = False


def load_plugins():
    """Register the laws of installed distributions' ``smclab.laws`` entry points, once.

    An entry point names a :class:`Law`, or a callable that returns one (or registers its
    laws itself and returns ``None``). A name already taken is left as it is.
    """
    global _PLUGINS_LOADED
    if _PLUGINS_LOADED:
        return
    _PLUGINS_LOADED = True
    for entry in entry_points(group="smclab.laws"):
        law = entry.load()
        if callable(law) and not isinstance(law, Law):
            law = law()
        if isinstance(law, Law) and law.name not in LAWS:
            LAWS[law.name] = law


def laws():
    """Name -> :class:`Law` of every registered law, plugins' included."""
    load_plugins()
    return LAWS


def get_law(name):
    """The :class:`Law` called ``name``; ``ValueError`` listing the valid names otherwise."""
    load_plugins()
    if name not in LAWS:
        raise ValueError(f"unknown controller {name!r}; valid: {', '.join(LAWS)}")
    return LAWS[name]


register_law("pd", PdController, PdGains, model="optional", servo_form=True,
             description="joint PD plus the nominal model's feed-forward when the robot has one")
register_law("rise", RiseController, RiseGains,
             description="RISE, robust integral of the sign of the error (arm paper eqs. 5-8)")
register_law("twisting", TwistingController, TwistingGains,
             description="twisting second-order sliding mode (arm paper eq. 10)")
# The model-based laws take the nominal model wherever the robot has one (arm: fixed base;
# exo: stance-constrained); "optional", not "required", so they also run on the NAO, which has
# none: there tau_hat = 0 and the law is its robust part alone (and runs in C++).
register_law("smc", SlidingModeController, SlidingModeGains, model="optional",
             description="boundary-layer sliding mode on the nominal model (exo paper eq. 2)")
register_law("astsmc", SuperTwistingController, SuperTwistingGains, model="optional",
             description="adaptive super-twisting on the nominal model (exo paper eqs. 3-4)")
register_law("tde", TdeSlidingModeController, TdeSmcGains,
             needs=("effort_limits", "joint_inertia", "initial_torque"),
             description="time-delay-estimation sliding mode, exponential reaching law, no model "
                         "(NAO paper eqs. 6-11)")
# The implicit laws solve the set-valued sign at the next tick with the joints' apparent
# inertias (Acary & Brogliato 2010; Huber et al. 2014).
register_law("smc_implicit", ImplicitSmcController, ImplicitSmcGains, model="optional",
             needs=("joint_inertia",),
             description="implicit-Euler first-order sliding mode on the nominal model: the "
                         "sign is a projection at the next tick")
register_law("twisting_implicit", ImplicitTwistingController, ImplicitTwistingGains,
             needs=("joint_inertia",),
             description="implicit-Euler twisting: both signs solved at the next tick, no model")
register_law("super_twisting_implicit", ImplicitSuperTwistingController,
             ImplicitSuperTwistingGains, model="optional", needs=("joint_inertia",),
             description="implicit-Euler super-twisting on the nominal model: |S|^(1/2) and "
                         "the sign at the next tick, a quadratic in closed form")


def choose_backend(spec, controller, model, backend, time_step):
    """The back-end law ``spec`` runs on: ``backend`` checked, or the fastest it allows.

    ``controller`` is the built Python law, ``model`` its nominal model (or ``None``) and
    ``time_step`` the plant's (0: continuous).

    A law with its own C++ form (``cpp_system``, e.g. the PD on a fixed base) says when it
    cannot build it (``cpp_reasons``); a symbolic law runs as a ``SymbolicVectorSystem``.
    """
    own = getattr(controller, "cpp_reasons", None)
    if own is not None:
        reasons = list(own())
    else:
        reasons = []
        if time_step == 0:
            # Drake's SymbolicVectorSystem with a time period asserts when a continuous-time
            # integrator asks it for derivatives (pydrake 1.51), even with no continuous state.
            reasons.append("would sit in a continuous-time diagram (plant_time_step = 0)")
        if not spec.symbolic:
            reasons.append("has no symbolic form")
        if model is not None:
            reasons.append("takes the nominal model")
        reasons += [f"reads {port}" for port in ("plant_state", "stance")
                    if controller.HasInputPort(port)]
    if backend is None:
        return "python" if reasons else "cpp"
    if backend == "cpp" and reasons:
        raise ValueError(f"law {spec.name!r} cannot run on the cpp back-end: it "
                         f"{', '.join(reasons)}")
    return backend
