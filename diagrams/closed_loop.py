"""``build_closed_loop(scenario)``: any registered law on any robot, as one Diagram.

The picture (``DESIGN.md`` of the project has it drawn)::

    reference --desired_state, desired_acceleration--> law --control--> [transmission] --> plant
    plant --state--> joint_state (MatrixGain) --> law            (and plant_state, if declared)
    stance schedule --stance--> law                              (walkers, if declared)
    disturbance --generalized_force--> plant                     (robot-sized, optional)
    plant --state, generalized_acceleration--> ZMP;  plant --contact_results--> CoP
    every signal --> one multiplexed C++ logger at the robot's log period (or the law's)

The transmission is the robot's: direct joint torque (arm, exo), or the NAO's position servo
``PdServo`` driven through ``TorqueToPositionTransformer`` with the joint state sampled at the
law's instants, so the servo returns the law's torque at each sample. A servo-form law (the PD)
on a servo robot is the servo itself: ``q_cmd = q_d`` held every period (the stock baseline).

The law runs on one of two back-ends with the same ports and trajectory: ``"cpp"`` (the
default wherever the law allows it), its ``next_state`` compiled into Drake's C++
``SymbolicVectorSystem`` (:mod:`smclab.systems.controllers.symbolic`) or its own C++ diagram
(the PD on a fixed-base model: ``PdController.cpp_system``); or ``"python"``, its
``JointController``.
"""

import dataclasses
import functools
import inspect

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, TrajectorySource

from smclab.diagrams.hardware import add_actuators, add_sensors
from smclab.diagrams.logs import LogLayout
from smclab.diagrams.loop_logs import add_balance_logs, log_reference
from smclab.diagrams.model_error import (
    add_joint_damping,
    add_joint_friction,
    law_models,
    scale_plant_masses,
)
from smclab.diagrams.resolve import resolve
from smclab.diagrams.scenario_files import dump_scenario
from smclab.diagrams.stance import add_contact_gated_stance
from smclab.diagrams.transmission import add_servo, add_transformer
from smclab.systems.controllers.law_ports import connect_law_input, law_output_port
from smclab.systems.controllers.registry import choose_backend
from smclab.systems.controllers.symbolic import make_symbolic_controller
from smclab.systems.inverse_dynamics import set_body_masses
from smclab.systems.references import add_reference

__all__ = ["ClosedLoop", "build_closed_loop"]

@dataclasses.dataclass
class ClosedLoop:
    """A built closed loop and handles to its parts (see :func:`build_closed_loop`).

    ``scenario`` is the resolved :class:`~smclab.diagrams.scenario.Scenario` (every default
    filled in, the disturbance physical); ``plan_name`` its robot plan (``""``: none).
    ``controller``: the law's subsystem, or a flat C++ form's ``LawPorts`` (root context).
    """

    diagram: object
    plant: object
    controller: object
    robot: object
    law: object
    scenario: object
    plan_name: str
    plan: object
    terrain: object
    logs: LogLayout
    plant_rate_logs: object
    joint_names: tuple
    metadata: dict

    def initial_context(self):
        """A context of :attr:`diagram` ready to simulate: the scenario's body masses set in
        the plant's parameters, the robot in its initial state."""
        context = self.diagram.CreateDefaultContext()
        plant_context = self.plant.GetMyContextFromRoot(context)
        set_body_masses(self.plant, plant_context, self.scenario.masses)
        scale_plant_masses(self.plant, plant_context, self.scenario.plant_mass_error)
        add_joint_damping(self.plant, plant_context, self.scenario.joint_damping)
        self.robot.set_initial_state(self.plant, plant_context, self.plan, self.terrain)
        return context


def _plant_extras(robot, resolved, meshcat):
    """The keywords of ``robot.add_plant`` it takes, of ``ground`` (a walker's varied ground),
    ``duration`` (a carpet registers only what the run's feet reach) and ``visual`` (visual
    geometry only for a live view)."""
    extras = {"ground": resolved.ground, "duration": resolved.duration,
              "visual": meshcat is not None}
    accepted = inspect.signature(robot.add_plant).parameters
    return {name: value for name, value in extras.items()
            if name in accepted and not (name == "ground" and value is None)}


def build_closed_loop(scenario, *, meshcat=None):
    """Wire the robot's plant, plan, transmission and disturbance around the scenario's law.

    Parameters
    ----------
    scenario : Scenario
        The run (:mod:`smclab.diagrams.scenario`; :func:`~smclab.diagrams.scenario.
        make_scenario` builds one from keywords).
    meshcat : Meshcat, optional
        Draw the plant live in this Meshcat (:mod:`smclab.diagrams.meshcat`).

    Returns
    -------
    ClosedLoop

    Raises
    ------
    ValueError
        For an unknown robot, law or plan, bad gains, a law that needs what the robot lacks,
        or a bad disturbance or period, before anything is simulated.
    """
    robot, spec, gains, resolved = resolve(scenario)
    law, plan_name, seed = spec.name, resolved.plan, resolved.seed
    duration, period, time_step = resolved.duration, resolved.period, resolved.plant_time_step
    stance_source, backend = resolved.stance_source, resolved.backend or None
    builder = DiagramBuilder()
    plant, terrain = robot.add_plant(builder, plan_name, seed, time_step,
                                     **_plant_extras(robot, resolved, meshcat))
    if meshcat is not None:  # imported only here: a run without a view loads no Meshcat code
        from smclab.diagrams.meshcat import add_live_view
        add_live_view(builder, meshcat)
    plan = robot.plan(plan_name, duration, terrain)
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    names = tuple(j.name() for j in joints)
    n = len(joints)
    state = plant.get_state_output_port()
    joint_state = add_sensors(builder, _joint_state(builder, plant, joints), resolved.sensors,
                              seed=seed, period=period, duration=duration,
                              revolute=[j.type_name() != "prismatic" for j in joints])
    reference = add_reference(builder, plan.make_reference())  # flat where it can be
    if reference.HasInputPort("plant_state"):  # a walking engine's online feedback
        builder.Connect(state, reference.GetInputPort("plant_state"))
    for name, port in (("contact_results", plant.get_contact_results_output_port()),
                       ("generalized_acceleration",
                        plant.get_generalized_acceleration_output_port())):
        if reference.HasInputPort(name):  # a walking engine's sensors
            builder.Connect(port, reference.GetInputPort(name))
    stance = None
    if plan.stance is not None:
        stance = builder.AddNamedSystem("stance", TrajectorySource(plan.stance))
    set_body_masses(plant, plant.CreateDefaultContext(), resolved.masses)  # names checked
    model, exact_model = law_models(robot, spec, resolved)
    if model is not None and stance is not None and stance_source == "plan":
        model.expect_stances(np.unique(plan.stance.vector_values(
            plan.stance.get_segment_times())))
    servo_law = robot.servo is not None and spec.servo_form
    controller = None
    if servo_law:
        backend = None  # no law system: the servo (C++ primitives) is the law
        control = add_servo(builder, plant, names, gains, joint_state, period,
                             reference.GetOutputPort("desired_state"))
    else:
        kwargs = {"model": model} if model is not None else {}
        kwargs.update(robot.law_data(spec.needs, plant, plan, terrain, period,
                                     resolved.masses))
        controller = spec.controller(n, gains, period, **kwargs)
        backend = choose_backend(spec, controller, model, backend, time_step)
        # A law that ticks at every plant step may hold its control in its own state.
        controller = (_add_cpp_law(builder, controller, period == time_step)
                      if backend == "cpp" else builder.AddNamedSystem("controller", controller))
        connect_law_input(builder, joint_state, controller, "state")
        for port in ("desired_state", "desired_acceleration"):
            connect_law_input(builder, reference.GetOutputPort(port), controller, port)
        if controller.HasInputPort("plant_state"):
            connect_law_input(builder, state, controller, "plant_state")
        if controller.HasInputPort("stance"):
            if stance is None:
                raise ValueError(f"law {law!r} reads a stance schedule; robot {robot.name!r} "
                                 "has none")
            law_stance = stance.get_output_port()
            if stance_source == "contact":
                law_stance = add_contact_gated_stance(builder, plant, robot.feet, law_stance)
            connect_law_input(builder, law_stance, controller, "stance")
        control = law_output_port(controller, "control")
        if robot.servo is not None:
            control = add_transformer(builder, plant, names, robot.servo, joint_state, period,
                                       control, ramp=robot.transformer_options().ramp)
    builder.Connect(add_actuators(builder, control, resolved.actuators, period=period,
                                  seed=seed, duration=duration),
                    plant.get_actuation_input_port())
    logs = LogLayout(builder, resolved.log_period)
    logs.add("plant_state", state)
    log_reference(builder, logs, reference)
    logs.add("control", control)
    disturbance, _ = robot.resolve_disturbance(resolved.disturbance, plan_name, plan,
                                                     exact_model)
    resolved.disturbance = disturbance
    disturbance_port, disturbance_meta, fast = robot.add_disturbance(
        builder, plant, plan, disturbance, seed)
    if disturbance_port is not None:  # (the port gives -tau_d, the force the plant takes)
        logs.add("disturbance", disturbance_port, negated=True)
    push_force = robot.add_pushes(builder, plant, resolved.pushes, seed)
    add_joint_friction(builder, plant, resolved.joint_friction)
    if push_force is not None:
        fast = {**fast, "push_force": push_force}
    if stance is not None:
        logs.add("stance", stance.get_output_port())
    if robot.is_walker and resolved.log_balance:
        add_balance_logs(builder, plant, robot, logs, terrain)
    logs.finish()
    plant_rate_logs = None
    if fast:
        plant_rate_logs = LogLayout(builder, time_step, name="plant_rate")
        for key, port in fast.items():
            plant_rate_logs.add(key, port)
        plant_rate_logs.finish()
    diagram = builder.Build()
    diagram.set_name(f"{robot.name}_{law}" + (f"_{plan_name}" if plan_name else ""))
    resolved.backend = backend or ""
    metadata = {
        "setup": robot.name, "controller": law, "scenario": plan_name or None,
        "gains": gains.as_dict(),
        "controller_period": period, "log_period": logs.period, "plant_time_step": time_step,
        "seed": int(seed), "transmission": ("torque" if robot.servo is None else "servo"
                                            if servo_law else "servo via torque-to-position"),
        "backend": backend, **disturbance_meta,
        "model_mass_error": resolved.model_mass_error if model is not None else None,
        "stance_source": stance_source,
        **plan.metadata,
        "scenario_file": dump_scenario(resolved),
    }
    return ClosedLoop(diagram, plant, controller, robot, spec, resolved, plan_name, plan,
                      terrain, logs, plant_rate_logs, names, metadata)


def _add_cpp_law(builder, law, control_in_state):
    """The law's C++ form as ``controller``: flat if its maker takes ``builder``, else nested."""
    make = getattr(law, "cpp_system", None) or functools.partial(make_symbolic_controller, law)
    if "builder" in inspect.signature(make).parameters:
        return make(control_in_state=control_in_state, builder=builder, name="controller")
    return builder.AddNamedSystem("controller", make(control_in_state=control_in_state))


def _joint_state(builder, plant, joints):
    """The actuated joints' (q, v): the plant's state itself when it is exactly that (a fixed
    base in actuator order), else a C++ ``MatrixGain`` selecting it."""
    select = plant.MakeStateSelectorMatrix([j.index() for j in joints])
    if select.shape[0] == select.shape[1] and np.array_equal(select, np.eye(select.shape[0])):
        return plant.get_state_output_port()
    selector = builder.AddNamedSystem("joint_state", MatrixGain(select))
    builder.Connect(plant.get_state_output_port(), selector.get_input_port())
    return selector.get_output_port()
