"""What ``build_closed_loop`` needs to know about a robot: the :class:`Robot` description.

A description is data plus a few small factories: the plant (with its ground), the nominal
model, the plan of each scenario (joint references, stance schedule, planned ZMP), the initial
state, the fall test, the disturbance sizing (:mod:`~smclab.diagrams.robots.disturbances`),
the data a law reads (:mod:`~smclab.diagrams.robots.law_data`), default gains per law, named
gain presets and the transmission (direct joint torque, or a position servo driven through the
torque-to-position transformer).
A new robot is one subclass; nothing else in ``diagrams`` changes.
"""

import dataclasses

import numpy as np
from pydrake.common.yaml import yaml_dump

from smclab.diagrams.robots.data import RobotData
from smclab.diagrams.robots.disturbances import RobotDisturbances
from smclab.diagrams.robots.gains import RobotGains
from smclab.diagrams.robots.law_data import RobotLawData
from smclab.diagrams.typed_yaml import load_typed

__all__ = ["NoOptions", "Plan", "Robot"]


@dataclasses.dataclass(frozen=True)
class NoOptions:
    """The options of a robot whose description has none to change."""


@dataclasses.dataclass
class Plan:
    """One scenario's plan, in the form the closed loop consumes.

    Attributes
    ----------
    make_reference : callable
        ``make_reference()`` -> a new Drake system with output ports ``desired_state`` (2n)
        and ``desired_acceleration`` (n), in actuator order.
    stance : PiecewisePolynomial or None
        Walkers: one row per foot, 1 while the foot is planned on the ground.
    zmp_desired : callable or None
        ``zmp_desired(times)`` -> (N, 2): the planned ZMP, world x-y.
    source : object
        The robot's own plan (``GaitPlan``, ``WalkPlan``), for its diagnostics.
    metadata : dict
        JSON-friendly description for the run's metadata.
    """

    make_reference: object
    stance: object = None
    zmp_desired: object = None
    source: object = None
    metadata: dict = dataclasses.field(default_factory=dict)


class Robot(RobotDisturbances, RobotLawData, RobotGains):
    """Base of the robot descriptions (``arm``, ``exo``, ``nao``).

    Class attributes a subclass sets: ``name``, ``description``, ``scenarios`` (empty when it
    has none) and ``default_scenario``, ``period`` (controller period, s),
    ``plant_time_step`` (s), ``default_duration`` (s), ``feet`` (walkers: foot body names,
    empty for a fixed base), ``planar`` (sagittal-plane walker: the ZMP's planar form),
    ``servo`` (``None`` for direct joint torque, else the servo's ``PdServoGains``),
    ``default_disturbance`` (percent, or ``None`` for none) and ``default_gains``
    (law name -> gains instance; a law without an entry gets its gains class's defaults).

    ``max_duration`` bounds one run (s). Plans and logs are allocated up front, so a run's memory
    grows with its horizon: at the 600 s default the exo logs 0.6 M samples of 47 values
    (0.2 GB, twice that while the log grows) and the NAO 60 k samples; beyond it a run is
    refused before anything is built.

    ``max_joint_speed`` (rad/s) and ``max_joint_torque`` (N m) are the divergence bounds of a
    joint whose URDF gives no velocity or effort limit (the arm's); elsewhere the bounds are
    multiples of the URDF's limits (:func:`smclab.diagrams.simulate.physical_bounds`).

    What a scenario may change in the description is the robot's ``Options``
    (``options_class``, a frozen dataclass): an instance holds its options in ``options`` and
    :meth:`with_options` returns another instance, so two scenarios never share a change.
    """

    options_class = NoOptions

    def __init__(self, options=None, *, name=None, data=None, folder=None):
        if name is not None:
            self.name = name
        self.data = RobotData() if data is None else data
        self.folder = folder
        self._default_gains = None
        options = self.options_class() if options is None else options
        if not isinstance(options, self.options_class):
            raise ValueError(f"{self.name} options must be {self.options_class.__name__}, got "
                             f"{type(options).__name__}")
        self.check_options(options)
        self.options = options

    def check_options(self, options):
        """Raise ``ValueError`` naming a bad field of ``options``."""

    def with_options(self, options):
        """This robot with ``options`` (``None``: the defaults): a new instance."""
        if options is None and self.options == self.options_class():
            return self
        return type(self)(options, name=self.name, data=self.data, folder=self.folder)

    def read_options(self, data, base=None, where="options"):
        """``Options`` from ``data`` (a mapping, as read from YAML) over ``base`` (default:
        this instance's); ``ValueError`` for an unknown field or a wrong type."""
        base = self.options if base is None else base
        if not data:
            return base
        try:
            options = load_typed(self.options_class, yaml_dump(data), defaults=base)
            self.check_options(options)
        except ValueError as error:
            raise ValueError(f"{where}: {error}") from None
        return options

    name = ""
    scenarios = ()
    default_scenario = None
    period = 1e-3
    #: The log period (s): ``None`` logs at the controller period; a robot with a control
    #: cycle of its own logs at that cycle whatever its law's period (``build_closed_loop``).
    log_period = None
    plant_time_step = 1e-3
    #: Whether the plant must be discrete (``plant_time_step > 0``), e.g. for a constraint.
    needs_discrete_plant = False
    default_duration = 10.0
    feet = ()
    planar = False
    #: The ground is the plane z = 0 and the feet touch it through collision spheres: the
    #: contact CoP and counts then run in C++ (``FlatGroundCenterOfPressure``).
    flat_ground = False
    servo = None
    default_disturbance = None
    max_duration = 600.0
    max_joint_speed = 100.0
    max_joint_torque = 1e4
    #: Steps count touchdowns this far (m) from the same foot's previous counted foothold.
    min_step = 0.0
    #: Per foot, the sole's corners in the foot frame (k, 3), for support polygons.
    sole_corners = {}

    @property
    def is_walker(self):
        """Whether the robot has feet (a floating base on the ground)."""
        return bool(self.feet)

    # -- factories a subclass implements ---------------------------------------------------------
    def add_plant(self, builder, scenario, seed, time_step):
        """Add the plant (and its ground) to ``builder``; return ``(plant, terrain)``."""
        raise NotImplementedError

    def kinematics_plant(self):
        """A bare, finalized plant with the same positions, for offline kinematics."""
        raise NotImplementedError

    def nominal_model(self):
        """The controllers' ``NominalModel`` (their own plant copy), or ``None``."""
        return None

    def plan(self, scenario, duration, terrain):
        """The :class:`Plan` of ``scenario`` for ``duration`` seconds."""
        raise NotImplementedError

    def set_initial_state(self, plant, plant_context, plan, terrain):
        """Write the initial state into ``plant_context``."""
        raise NotImplementedError

    def fallen(self, plant_q):
        """Boolean array: whether each row of plant positions ``plant_q`` (N, nq) has fallen."""
        return np.zeros(np.atleast_2d(plant_q).shape[0], bool)

    def base_position(self, plant_q):
        """Floating-base position in world, (N, 3) from plant positions (walkers)."""
        raise NotImplementedError

    def base_yaw(self, plant_q):
        """Heading of the floating base (rad) per row of plant positions (walkers)."""
        return np.zeros(np.atleast_2d(plant_q).shape[0])

    def diagnostics(self, plant_q, plan, plant_rate_logs, time_step):
        """Robot-specific numbers for ``metadata["result"]`` (e.g. a coupler's error)."""
        return {}

    # -- shared ----------------------------------------------------------------------------------
    @property
    def description(self):
        """One line for ``smclab list`` (``robot.yaml``'s ``summary``)."""
        return self.data.summary

    @property
    def paper_laws(self):
        """The laws the robot's paper compares; the first is the default law."""
        return tuple(self.data.paper_laws)

    def stance_source(self, scenario):
        """Where a model-based law's stance comes from by default: ``"plan"`` or
        ``"contact"`` (:mod:`smclab.diagrams.stance`)."""
        return "plan"

    def check_scenario(self, scenario):
        """``scenario`` resolved (``None`` -> the default); ``ValueError`` if unknown."""
        if scenario is None:
            return self.default_scenario
        if scenario not in self.scenarios:
            valid = ", ".join(self.scenarios) if self.scenarios else "none"
            raise ValueError(f"unknown {self.name} scenario {scenario!r}; valid: {valid}")
        return scenario
