"""What ``build_closed_loop`` needs to know about a robot: the :class:`Robot` description.

A description is data plus a few small factories: the plant (with its ground), the nominal
model, the plan of each scenario (joint references, stance schedule, planned ZMP), the initial
state, the fall test, the disturbance sizing, default gains per law and the transmission
(direct joint torque, or a position servo driven through the torque-to-position transformer).
A new robot is one subclass; nothing else in ``diagrams`` changes.
"""

import dataclasses

import numpy as np
from pydrake.common.yaml import yaml_dump
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.primitives import MatrixGain

from smclab.diagrams.robots.data import RobotData
from smclab.diagrams.scenario import (
    BallKicks,
    MultiSineTorque,
    Percent,
    RobotDefault,
    SineTorque,
    gains_values,
)
from smclab.diagrams.typed_yaml import load_typed
from smclab.systems.controllers.registry import get_law
from smclab.systems.controllers.tde_sliding_mode import servo_hold_inertia
from smclab.systems.disturbances import SineDisturbance
from smclab.systems.inverse_dynamics import set_body_masses

__all__ = ["NoOptions", "Plan", "Robot"]


def multisine_amplitudes(amplitude, seed, terms=3):
    """``(amplitudes, frequencies, phases)``, each ``(terms, n)``: per joint, ``terms``
    sines with amplitudes summing to ``amplitude_i``, frequencies in 0.5-3 Hz and random
    phases, drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    amplitude = np.asarray(amplitude, dtype=float)
    weights = rng.uniform(0.5, 1.0, (terms, amplitude.size))
    weights /= weights.sum(axis=0)
    frequencies = 2 * np.pi * rng.uniform(0.5, 3.0, (terms, amplitude.size))
    phases = rng.uniform(-np.pi, np.pi, (terms, amplitude.size))
    return weights * amplitude[np.newaxis, :], frequencies, phases


def joint_torque_disturbance(disturbance, n, seed):
    """The ``SineDisturbance`` of a ``SineTorque`` or ``MultiSineTorque`` on ``n`` joints."""
    if isinstance(disturbance, SineTorque):
        rows = {"amplitude": disturbance.amplitude, "frequency": disturbance.frequency,
                "phase": disturbance.phase}
        for name, values in rows.items():
            if len(values) != n:
                raise ValueError(f"disturbance SineTorque.{name} has {len(values)} entries for "
                                 f"{n} joints")
        return SineDisturbance(amplitudes=np.array(disturbance.amplitude),
                               frequencies=disturbance.frequency, phases=disturbance.phase)
    if isinstance(disturbance, MultiSineTorque):
        if len(disturbance.amplitude) != n:
            raise ValueError(f"disturbance MultiSineTorque.amplitude has "
                             f"{len(disturbance.amplitude)} entries for {n} joints")
        if disturbance.terms < 1:
            raise ValueError(f"disturbance MultiSineTorque.terms must be >= 1, got "
                             f"{disturbance.terms}")
        return SineDisturbance(*multisine_amplitudes(disturbance.amplitude, seed,
                                                     disturbance.terms))
    raise ValueError(f"a joint-torque disturbance must be SineTorque or MultiSineTorque, got "
                     f"{type(disturbance).__name__}")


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


class Robot:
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

    def resolve_disturbance(self, disturbance, plan_name, plan, model):
        """The physical disturbance a scenario's ``disturbance`` stands for on this plan.

        Returns ``(physical, percent)``: a ``SineTorque``, ``MultiSineTorque``, ``BallKicks``
        or ``None``, and the percent it was sized from (``None`` when given physically).
        ``RobotDefault`` is :attr:`default_disturbance` percent; ``Percent`` goes through
        :meth:`disturbance_at`; ``model`` is the exact nominal model (or ``None``).
        """
        if isinstance(disturbance, RobotDefault):
            if self.default_disturbance is None:
                return None, None
            disturbance = Percent(self.default_disturbance)
        if isinstance(disturbance, Percent):
            percent = disturbance.percent
            return self.disturbance_at(percent, plan_name, plan, model), percent
        self.check_disturbance(disturbance, plan_name)
        return disturbance, None

    def disturbance_at(self, percent, plan_name, plan, model):
        """The physical disturbance of ``percent`` in this robot's sizing."""
        if not percent:
            return None
        raise ValueError(f"{self.name} sizes no disturbance in percent; give it in physical "
                         "units (SineTorque, MultiSineTorque)")

    def check_disturbance(self, disturbance, plan_name):
        """``ValueError`` for a physical disturbance this robot cannot take."""
        if isinstance(disturbance, BallKicks):
            raise ValueError(f"{self.name} takes no ball kicks (a floating-base walker's "
                             "disturbance)")

    def add_disturbance(self, builder, plant, plan, disturbance, seed):
        """Add the physical ``disturbance`` (may be ``None``) on the actuated joints.

        Returns ``(port, metadata, plant_rate_logs)``: the output port of ``tau_d`` in actuator
        order (logged as ``disturbance``; ``None`` when there is none), a JSON-friendly
        description, and ``{name: port}`` of signals to log at every plant step (e.g. a ball
        kick's force, which lasts a few plant steps).
        """
        if disturbance is None:
            return None, {}, {}
        source = builder.AddNamedSystem("disturbance", joint_torque_disturbance(
            disturbance, plant.num_actuators(), seed))
        force = source.GetOutputPort("generalized_force")
        if plant.num_velocities() != plant.num_actuators():  # a floating base: B tau_d
            to_plant = builder.AddNamedSystem("disturbance_to_plant",
                                              MatrixGain(plant.MakeActuationMatrix()))
            builder.Connect(force, to_plant.get_input_port())
            force = to_plant.get_output_port()
        builder.Connect(force, plant.get_applied_generalized_force_input_port())
        return source.GetOutputPort("disturbance"), {}, {}

    def base_position(self, plant_q):
        """Floating-base position in world, (N, 3) from plant positions (walkers)."""
        raise NotImplementedError

    def base_yaw(self, plant_q):
        """Heading of the floating base (rad) per row of plant positions (walkers)."""
        return np.zeros(np.atleast_2d(plant_q).shape[0])

    def diagnostics(self, plant_q, plan, plant_rate_logs, time_step):
        """Robot-specific numbers for ``metadata["result"]`` (e.g. a coupler's error)."""
        return {}

    def effort_limits(self, plant):
        """Per actuator, the torque it can give (N m; ``inf`` where the URDF sets none).

        The URDF's effort limits: what the NAO's servos saturate at, the exo's motors'
        ratings; the arm's joints have none.
        """
        limits = np.array([plant.get_joint_actuator(a).effort_limit()
                           for a in plant.GetJointActuatorIndices()], dtype=float)
        return np.where(limits > 0, limits, np.inf)

    def joint_inertia(self, plant, plan, terrain, period=None, masses=None):
        """Each actuated joint's apparent inertia ``1 / (M^-1)_ii`` (kg m^2) at the initial
        state, as a torque law sees it through this robot's transmission.

        From the plant's own ``CalcMassMatrix`` at :meth:`set_initial_state`'s pose, with every
        other coordinate free (a floating base included): the smallest inertia the joint can
        see in that pose (reflected rotor inertia included). ``M_ii`` itself (everything else
        held) is larger where the joints are coupled: on the arm at ``q = 0`` a diagonal
        ``Abar = 0.5 M_ii`` puts an eigenvalue of ``I - M^-1 Abar`` at -22 (eq. 4 broken),
        ``0.5 / (M^-1)_ii`` keeps them inside (-1, 1) over 200 random poses (worst 0.99).
        With a servo and a ``period``, the servo's pull back to the sampled state over one hold
        loads it (:func:`~smclab.systems.controllers.tde_sliding_mode.servo_hold_inertia`).
        ``masses``: a scenario's body masses (``{name: kg}``).
        """
        context = plant.CreateDefaultContext()
        set_body_masses(plant, context, masses or {})
        self.set_initial_state(plant, context, plan, terrain)
        mobility = np.linalg.inv(plant.CalcMassMatrix(context))
        joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
        inertia = 1.0 / np.diag(mobility)[[j.velocity_start() for j in joints]]
        if self.servo is None or period is None:
            return inertia
        kp = self.servo.kp_vector([j.name() for j in joints])
        return servo_hold_inertia(inertia, kp, self.servo.kd, period)

    def holding_torque(self, plant, plan, terrain, masses=None):
        """The actuator torques that hold :meth:`set_initial_state`'s pose at rest (N m).

        At rest ``M vdot + C v = 0``, so the actuators ``B tau`` and the feet's contact
        wrenches ``J_c^T lambda`` (walkers: every foot of ``feet`` on the ground, wrenches at
        the foot frames) balance gravity: ``B tau + J_c^T lambda = -tau_g``. The least-norm
        ``tau`` of it: ``(Q B)^+ Q (-tau_g)`` with ``Q = I - J_c^T (J_c^T)^+``, the part of
        the generalized forces no contact wrench can give. On a fixed base it is
        ``-tau_g``'s actuated rows. In double support the load's split between the feet is
        open; the least norm picks the one that asks the joints least. ``masses``: a
        scenario's body masses (``{name: kg}``).
        """
        context = plant.CreateDefaultContext()
        set_body_masses(plant, context, masses or {})
        self.set_initial_state(plant, context, plan, terrain)
        load = -plant.CalcGravityGeneralizedForces(context)
        actuation = plant.MakeActuationMatrix()
        if self.feet:
            world = plant.world_frame()
            contact = np.vstack([plant.CalcJacobianSpatialVelocity(
                context, JacobianWrtVariable.kV, plant.GetBodyByName(foot).body_frame(),
                np.zeros(3), world, world) for foot in self.feet]).T
            free = np.eye(plant.num_velocities()) - contact @ np.linalg.pinv(contact)
            actuation, load = free @ actuation, free @ load
        # rcond: Q B is rank-deficient in double support; round-off must not count as rank.
        return np.linalg.lstsq(actuation, load, rcond=1e-10)[0]

    def law_data(self, needs, plant, plan, terrain, period, masses=None):
        """``{name: value}`` of the robot data a law ``needs`` (``ROBOT_DATA`` names), for a
        law running at ``period`` on the robot with the scenario's body ``masses``."""
        data = {}
        if "effort_limits" in needs:
            data["effort_limits"] = self.effort_limits(plant)
        if "joint_inertia" in needs:
            data["joint_inertia"] = self.joint_inertia(plant, plan, terrain, period, masses)
        if "initial_torque" in needs:
            data["initial_torque"] = self.holding_torque(plant, plan, terrain, masses)
        return data

    # -- shared ----------------------------------------------------------------------------------
    @property
    def description(self):
        """One line for ``smclab list`` (``robot.yaml``'s ``summary``)."""
        return self.data.summary

    @property
    def paper_laws(self):
        """The laws the robot's paper compares; the first is the default law."""
        return tuple(self.data.paper_laws)

    @property
    def default_gains(self):
        """Law name -> this robot's default gains (``robot.yaml``'s ``gains``) for every law
        it names; a law it does not name gets its gains class's defaults."""
        if self._default_gains is None:
            self._default_gains = {law: self.gains_class(law).coerce(gains_values(values))
                                   for law, values in self.data.gains.items()}
        return self._default_gains

    def gains(self, law_name, gains=None):
        """The gains of law ``law_name`` on this robot: its default here, with overrides.

        ``gains`` is ``None``, a gains instance or a ``{name: value}`` dict applied to this
        robot's default (``ValueError`` names a bad field).
        """
        gains_class = self.gains_class(law_name)
        base = self.default_gains.get(law_name)
        return gains_class.coerce(gains, base=base)

    def gains_class(self, law_name):
        """The gains dataclass of ``law_name`` on this robot (a servo-form law on a servo robot
        takes the servo's gains)."""
        law = get_law(law_name)
        if self.servo is not None and law.servo_form:
            return type(self.servo)
        return law.gains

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
