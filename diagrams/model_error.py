"""Parameter differences between the plant and the law's nominal model, as scenario fields.

A scenario's ``plant_mass_error`` scales every body's mass and inertia in the plant (the law's
model and the robot data a law reads keep the description's); its ``model_com_shift`` moves
every body's centre of mass in the law's nominal model (the plant keeps its own); its
``joint_damping`` adds viscous damping to the plant's actuated joints (the model keeps none).
Each acts on Drake parameters in a context, so it adds no system and nothing per step. Its
``joint_friction`` (:class:`JointFriction`) adds Coulomb friction to the plant's actuated
joints, a C++ ``SymbolicVectorSystem`` on the plant's state feeding its applied generalized
force: ``MultibodyPlant`` has no joint dry friction of its own.
``masses`` and ``model_mass_error`` (:mod:`~smclab.diagrams.scenario`) are the other mass
differences.
"""

import dataclasses

import numpy as np
from pydrake.multibody.tree import BodyIndex, SpatialInertia
from pydrake.symbolic import Expression, MakeVectorVariable, tanh
from pydrake.systems.primitives import Adder, SymbolicVectorSystem

__all__ = ["JointFriction", "add_joint_damping", "add_joint_friction", "check_com_shift",
           "check_joint_damping", "check_joint_friction", "check_plant_mass_error",
           "friction_torque", "law_models", "scale_plant_masses", "shift_centres_of_mass"]


@dataclasses.dataclass
class JointFriction:
    """Coulomb friction on the plant's actuated joints, smoothed over ``speed``:
    ``tau_j = -torque_j tanh(v_j / speed)``.

    Attributes
    ----------
    torque : list of float
        The friction torque (N m; N on a prismatic joint) at speeds well above ``speed``,
        one value for every actuated joint or one per joint (actuator order).
    speed : float
        The smoothing speed (rad/s, m/s). The plant applies the torque from the state at the
        start of its step, so its slope at rest, ``torque / speed``, times the step and the
        joint's inverse inertia, must stay below 2 for the step to be stable.
    """

    torque: list[float] = dataclasses.field(default_factory=list)
    speed: float = 0.1


def _numbers(values, where):
    if not isinstance(values, (list, tuple)) or any(
            isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v)
            for v in values):
        raise ValueError(f"{where} must be a list of finite numbers, got {values!r}")
    return [float(v) for v in values]


def check_com_shift(shift):
    """``model_com_shift``: empty or three finite numbers (m)."""
    shift = _numbers(shift, "model_com_shift")
    if len(shift) not in (0, 3):
        raise ValueError(f"model_com_shift must be [] or [dx, dy, dz] (m), got {shift!r}")
    return shift


def check_plant_mass_error(error):
    """``plant_mass_error``: a finite number > -1."""
    if isinstance(error, bool) or not isinstance(error, (int, float)) or not (
            np.isfinite(error) and error > -1):
        raise ValueError(f"plant_mass_error must be a finite number > -1, got {error!r}")
    return float(error)


def check_joint_damping(damping):
    """``joint_damping``: empty, or finite numbers >= 0 (one per actuated joint, or one)."""
    damping = _numbers(damping, "joint_damping")
    if any(d < 0 for d in damping):
        raise ValueError(f"joint_damping must be >= 0 (N m s/rad), got {damping!r}")
    return damping


def check_joint_friction(friction):
    """``joint_friction``: ``None``, or a :class:`JointFriction` of finite torques >= 0 (at
    least one) and a finite speed > 0."""
    if friction is None:
        return None
    if not isinstance(friction, JointFriction):
        raise ValueError(f"joint_friction must be a JointFriction or null, got "
                         f"{type(friction).__name__}")
    torque = _numbers(friction.torque, "joint_friction.torque")
    if not torque or any(t < 0 for t in torque):
        raise ValueError(f"joint_friction.torque must be one or more numbers >= 0 (N m), got "
                         f"{friction.torque!r}")
    speed = friction.speed
    if isinstance(speed, bool) or not isinstance(speed, (int, float)) or not (
            np.isfinite(speed) and speed > 0):
        raise ValueError(f"joint_friction.speed must be a finite number > 0 (rad/s), got "
                         f"{speed!r}")
    return JointFriction(torque=torque, speed=float(speed))


def friction_torque(friction, velocities):
    """``-torque_j tanh(v_j / speed)`` of ``friction`` at the joint ``velocities``."""
    v = np.asarray(velocities, dtype=float)
    torque = np.broadcast_to(np.asarray(friction.torque, dtype=float), v.shape)
    return -torque * np.tanh(v / friction.speed)


def _check_friction_step(plant, joints, torque, speed):
    """``ValueError`` where a joint's friction slope at rest, ``torque / speed``, times the
    plant's step and the joint's entry of the inverse mass matrix (at the default
    configuration) reaches 2: the explicitly applied torque would make the step unstable."""
    step = plant.time_step()
    if step == 0.0:
        return
    inverse = np.diag(np.linalg.inv(plant.CalcMassMatrix(plant.CreateDefaultContext())))
    for joint, value in zip(joints, torque, strict=True):
        gain = value / speed * step * inverse[joint.velocity_start()]
        if gain >= 2.0:
            raise ValueError(
                f"joint_friction on {joint.name()}: torque / speed x step x (M^-1)_jj = "
                f"{gain:.3g} >= 2 makes the {step:g} s step unstable; use a speed above "
                f"{value * step * inverse[joint.velocity_start()] / 2:.3g} rad/s or a "
                f"smaller torque")


def add_joint_friction(builder, plant, friction):
    """Add ``friction`` (a :class:`JointFriction` or ``None``) to ``plant``'s actuated joints:
    a ``SymbolicVectorSystem`` from the plant's state to its ``applied_generalized_force``
    input, summed (an ``Adder``) with whatever drives that input already. Returns the
    system, or ``None`` for no friction; ``ValueError`` where the friction's slope at rest
    would make a discrete plant's step unstable (see :class:`JointFriction`)."""
    if friction is None:
        return None
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    if len(friction.torque) not in (1, len(joints)):
        raise ValueError(f"joint_friction.torque has {len(friction.torque)} entries for "
                         f"{len(joints)} actuated joints (give one or one per joint)")
    torque = friction.torque * len(joints) if len(friction.torque) == 1 else friction.torque
    _check_friction_step(plant, joints, torque, friction.speed)
    x = MakeVectorVariable(plant.num_multibody_states(), "x")
    forces = [Expression(0.0)] * plant.num_velocities()
    for joint, value in zip(joints, torque, strict=True):
        k = joint.velocity_start()
        forces[k] = -value * tanh(x[plant.num_positions() + k] / friction.speed)
    system = builder.AddNamedSystem("joint_friction", SymbolicVectorSystem(
        state=[], input=x, output=forces, time_period=0.0))
    builder.Connect(plant.get_state_output_port(), system.get_input_port())
    target = plant.get_applied_generalized_force_input_port()
    if not builder.IsConnectedOrExported(target):
        builder.Connect(system.get_output_port(), target)
        return system
    earlier = next(source.get_output_port(output) for (sink, index), (source, output)
                   in builder.connection_map().items()
                   if sink is plant and index == target.get_index())
    builder.Disconnect(earlier, target)
    adder = builder.AddNamedSystem("joint_friction_and_forces",
                                   Adder(2, plant.num_velocities()))
    builder.Connect(earlier, adder.get_input_port(0))
    builder.Connect(system.get_output_port(), adder.get_input_port(1))
    builder.Connect(adder.get_output_port(), target)
    return system


def shift_centres_of_mass(model, shift):
    """Move every body's centre of mass in ``model`` (a ``NominalModel``) by ``shift``
    (m, each body's frame), mass and rotational inertia about the centre of mass kept.

    Returns the model; it no longer holds its plant's default parameters, so the law runs
    its Python feed-forward, which reads the model's context.
    """
    if not shift or not np.any(shift):
        return model
    shift = np.asarray(shift, dtype=float)
    for i in range(model.plant.num_bodies()):
        body = model.plant.get_body(BodyIndex(i))
        if body.index() == model.plant.world_body().index():
            continue
        M = body.CalcSpatialInertiaInBodyFrame(model.context)
        if M.get_mass() > 0:
            about_com = M.Shift(M.get_com())  # the same body, about its centre of mass
            moved = SpatialInertia(M.get_mass(), np.zeros(3), about_com.get_unit_inertia())
            body.SetSpatialInertiaInBodyFrame(model.context,
                                              moved.Shift(-(M.get_com() + shift)))
    model.default_parameters = False
    return model


def law_models(robot, spec, resolved):
    """``(model, exact)``: the robot's nominal model as the law ``spec`` sees it, and the same
    model with only the scenario's ``masses`` (what a disturbance is sized on).

    ``model`` has the resolved scenario's ``masses``, every mass scaled by
    ``1 + model_mass_error`` and, with a ``model_com_shift``, its centres of mass moved; it is
    ``exact`` itself when neither error is set. ``(None, None)`` for a law that reads no model
    or a robot that has none.

    Raises
    ------
    ValueError
        For a law that requires a model the robot does not provide.
    """
    if spec.model == "none":
        return None, None
    exact = robot.nominal_model()
    if exact is None:
        if spec.model == "required":
            raise ValueError(f"law {spec.name!r} needs a nominal model, which robot "
                             f"{robot.name!r} does not provide")
        return None, None
    exact.set_masses(resolved.masses)
    model, error = exact, resolved.model_mass_error
    if error or any(resolved.model_com_shift):
        model = robot.nominal_model().set_masses(resolved.masses).scale_masses(1.0 + error)
    if any(resolved.model_com_shift):
        model = shift_centres_of_mass(model, resolved.model_com_shift)
    return model, exact


def add_joint_damping(plant, context, damping):
    """Add ``damping`` (one value, or one per actuated joint, in actuator order) to the
    actuated joints' viscous damping in the plant's ``context``."""
    if not damping:
        return
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    if len(damping) not in (1, len(joints)):
        raise ValueError(f"joint_damping has {len(damping)} entries for {len(joints)} "
                         "actuated joints (give one or one per joint)")
    values = damping * len(joints) if len(damping) == 1 else damping
    for joint, value in zip(joints, values, strict=True):
        joint.SetDampingVector(context, joint.GetDampingVector(context) + value)


def scale_plant_masses(plant, context, error):
    """Scale every body's mass (and so its rotational inertia) by ``1 + error`` in the
    plant's ``context``, centres of mass kept."""
    if not error:
        return
    for i in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(i))
        if body.index() != plant.world_body().index() and body.get_mass(context) > 0:
            body.SetMass(context, body.get_mass(context) * (1.0 + error))
