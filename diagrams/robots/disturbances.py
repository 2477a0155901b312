"""A robot's disturbance: its sizing, its check and its systems (:class:`RobotDisturbances`).

A scenario gives the disturbance as the robot's default, as the paper's percent or in
physical units (:mod:`smclab.diagrams.disturbance`); a robot turns the first two into the
third on its plan and adds the systems that apply it. The joint-torque sines are shared by
every robot that takes them.
"""

import numpy as np
from pydrake.systems.primitives import Adder, MatrixGain

from smclab.diagrams.disturbance import (
    BallKicks,
    MultiSineTorque,
    Percent,
    RobotDefault,
    SineTorque,
)
from smclab.systems.disturbances import (
    BallKick,
    BodyPointKick,
    FloatingBaseKick,
    SineDisturbance,
)

__all__ = ["RobotDisturbances", "connect_generalized_force", "joint_torque_disturbance",
           "multisine_amplitudes", "push_body", "push_draws"]

#: The second entry of the seed sequence the pushes draw from (``[seed, PUSH_STREAM]``), so
#: that they do not repeat the disturbance's or the noise's draws.
PUSH_STREAM = 1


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


class RobotDisturbances:
    """The disturbance part of :class:`~smclab.diagrams.robots.base.Robot`: the default is
    joint-torque sines on the actuated joints, sized in physical units only."""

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

        The sines are added as the builder's own systems, with negated amplitudes
        (``disturbance_force``: :meth:`SineDisturbance.add_force_to`).

        Returns ``(port, metadata, plant_rate_logs)``: the output port of ``-tau_d`` in
        actuator order, the force the plant takes (logged negated, as ``disturbance``;
        ``None`` when there is none), a JSON-friendly
        description, and ``{name: port}`` of signals to log at every plant step (e.g. a ball
        kick's force, which lasts a few plant steps).
        """
        if disturbance is None:
            return None, {}, {}
        # One port, evaluated once a step, with no Diagram around it: a nested Diagram and a
        # negating gain cost every step.
        actuated = joint_torque_disturbance(disturbance, plant.num_actuators(),
                                            seed).add_force_to(builder, "disturbance_force")
        force = actuated
        if plant.num_velocities() != plant.num_actuators():  # a floating base: B tau_d
            to_plant = builder.AddNamedSystem("disturbance_to_plant",
                                              MatrixGain(plant.MakeActuationMatrix()))
            builder.Connect(actuated, to_plant.get_input_port())
            force = to_plant.get_output_port()
        builder.Connect(force, plant.get_applied_generalized_force_input_port())
        return actuated, {}, {}

    def add_pushes(self, builder, plant, pushes, seed):
        """Add ``pushes`` (:class:`~smclab.diagrams.disturbance.Pushes` or ``None``) as
        generalized forces on the plant, all C++ (:class:`FloatingBaseKick` on a floating
        base, :class:`BodyPointKick` elsewhere).

        Returns the output port of the world force (for the plant-rate log), or ``None``.
        """
        if pushes is None:
            return None
        body = push_body(plant, pushes.body)
        times, directions = push_draws(pushes, seed)
        kicks = [BallKick(body.index(), pushes.point, direction, [time],
                          ball_mass=pushes.impulse, speed=1.0, restitution=0.0,
                          duration=pushes.duration, sample_period=plant.time_step())
                 for time, direction in zip(times, directions, strict=True)]
        kind = FloatingBaseKick if body.is_floating_base_body() else BodyPointKick
        system = builder.AddNamedSystem("pushes", kind(plant, kicks))
        builder.Connect(plant.get_state_output_port(), system.GetInputPort("state"))
        connect_generalized_force(builder, plant, system.GetOutputPort("generalized_force"))
        return system.GetOutputPort("force")


def push_body(plant, name=""):
    """The body ``name`` of ``plant``, or for ``""`` the robot's push body: a walker's base
    body (the floating base, or the child of the last unactuated joint), a fixed-base
    robot's last link (the child of the last actuated joint)."""
    if name:
        if not plant.HasBodyNamed(name):
            raise ValueError(f"pushes.body: the robot has no body {name!r}")
        return plant.GetBodyByName(name)
    actuated = {plant.get_joint_actuator(a).joint().index()
                for a in plant.GetJointActuatorIndices()}
    joints = [plant.get_joint(j) for j in plant.GetJointIndices()
              if plant.get_joint(j).num_velocities() > 0]
    for i in plant.GetFloatingBaseBodies():
        return plant.get_body(i)
    unactuated = [j for j in joints if j.index() not in actuated]
    chosen = unactuated[-1] if unactuated else [j for j in joints if j.index() in actuated][-1]
    return chosen.child_body()


def push_draws(pushes, seed):
    """``(times, directions)`` of ``pushes``: ``count`` start times uniform in ``[start,
    end]`` (sorted) and unit directions uniform on the circle normal to ``normal``, drawn from
    ``numpy.random.default_rng([seed, PUSH_STREAM])``."""
    rng = np.random.default_rng([int(seed), PUSH_STREAM])
    times = np.sort(rng.uniform(pushes.start, pushes.end, pushes.count))
    angles = rng.uniform(0.0, 2 * np.pi, pushes.count)
    normal = np.asarray(pushes.normal, dtype=float)
    normal = normal / np.linalg.norm(normal)
    helper = np.eye(3)[int(np.argmin(np.abs(normal)))]  # the axis least along the normal
    first = np.cross(normal, helper)
    first /= np.linalg.norm(first)
    second = np.cross(normal, first)
    directions = np.cos(angles)[:, None] * first + np.sin(angles)[:, None] * second
    return times.tolist(), list(directions)


def connect_generalized_force(builder, plant, port):
    """Connect ``port`` to the plant's ``applied_generalized_force`` input; where a source is
    connected there already, both go through an ``Adder`` (``generalized_forces``, then
    ``generalized_forces_2``, ... for each further source)."""
    target = plant.get_applied_generalized_force_input_port()
    if not builder.IsConnectedOrExported(target):
        builder.Connect(port, target)
        return
    for (system, index), (source, output) in builder.connection_map().items():
        if system is plant and index == target.get_index():
            earlier = source.get_output_port(output)
            break
    builder.Disconnect(earlier, target)
    taken = {system.get_name() for system in builder.GetSystems()}
    name, k = "generalized_forces", 2
    while name in taken:
        name, k = f"generalized_forces_{k}", k + 1
    adder = builder.AddNamedSystem(name, Adder(2, plant.num_velocities()))
    builder.Connect(earlier, adder.get_input_port(0))
    builder.Connect(port, adder.get_input_port(1))
    builder.Connect(adder.get_output_port(), target)
