"""Parameter differences between the plant and the law's nominal model, as scenario fields.

A scenario's ``plant_mass_error`` scales every body's mass and inertia in the plant (the law's
model and the robot data a law reads keep the description's); its ``model_com_shift`` moves
every body's centre of mass in the law's nominal model (the plant keeps its own); its
``joint_damping`` adds viscous damping to the plant's actuated joints (the model keeps none).
Each acts on Drake parameters in a context, so it adds no system and nothing per step.
``masses`` and ``model_mass_error`` (:mod:`~smclab.diagrams.scenario`) are the other mass
differences.
"""

import numpy as np
from pydrake.multibody.tree import BodyIndex, SpatialInertia

__all__ = ["add_joint_damping", "check_com_shift", "check_joint_damping", "check_plant_mass_error",
           "scale_plant_masses", "shift_centres_of_mass"]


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
