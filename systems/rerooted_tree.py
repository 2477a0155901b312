"""A planar walker re-rooted at a point of one foot: the tree behind the C++ stance models.

:func:`rerooted_plant` builds the tree (world -> prismatic x -> prismatic z -> pitch -> foot ->
reversed ankle, knee, hip -> trunk -> other leg, each leg joint reversed: parent and child
swapped, axis flipped, so its angle and its torque keep their values). :func:`tree_maps` adds
the constant maps from the walker's state and ``a*`` to the tree's, and gives the one from the
tree's generalized forces back to the walker's actuators (see
:mod:`smclab.systems.stance_dynamics`).
"""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    BodyIndex,
    FixedOffsetFrame,
    PrismaticJoint,
    RevoluteJoint,
    SpatialInertia,
)
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.primitives import MatrixGain

__all__ = ["inverse_dynamics", "rerooted_plant", "tree_maps", "tree_matrices"]


def _path_to_root(plant, body):
    """Joints from the world to ``body``, root first."""
    path = []
    while body.index() != plant.world_body().index():
        joint = next(plant.get_joint(j) for j in plant.GetJointIndices()
                     if plant.get_joint(j).child_body().index() == body.index())
        path.append(joint)
        body = joint.parent_body()
    return path[::-1]


def rerooted_plant(plant, foot, contact_offset, context=None, inertias=None, gravity=None):
    """A continuous copy of the planar walker ``plant`` rooted at ``foot``'s contact frame.

    Same bodies (inertias in ``context``, default the plant's default context; ``inertias``,
    ``{body: SpatialInertia}``, replaces every body's, zero for one it does not name), a root chain
    world -> prismatic x -> prismatic z -> revolute pitch (about y) -> ``foot`` at
    ``contact_offset`` (in the foot frame), the joints between the foot and the floating base
    reversed, the others as they are, every leg joint actuated under its own name.

    Raises
    ------
    ValueError
        For a joint between the feet and the trunk that is not revolute.
    """
    context = plant.CreateDefaultContext() if context is None else context
    tree = MultibodyPlant(0.0)
    massless = SpatialInertia.Zero()
    bodies = {}
    for index in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(index))
        if body.index() == plant.world_body().index():
            continue
        inertia = body.CalcSpatialInertiaInBodyFrame(context)
        if inertia.get_mass() > 0:
            if inertias is not None:
                inertia = inertias.get(body.name(), massless)
            bodies[body.name()] = tree.AddRigidBody(body.name(), inertia)
    slider_x = tree.AddRigidBody("root_x", massless)
    slider_z = tree.AddRigidBody("root_z", massless)
    tree.AddJoint(PrismaticJoint("root_x", tree.world_frame(), slider_x.body_frame(),
                                 [1.0, 0.0, 0.0]))
    tree.AddJoint(PrismaticJoint("root_z", slider_x.body_frame(), slider_z.body_frame(),
                                 [0.0, 0.0, 1.0]))
    contact = tree.AddFrame(FixedOffsetFrame("stance_contact", bodies[foot].body_frame(),
                                             RigidTransform(np.asarray(contact_offset, float))))
    tree.AddJoint(RevoluteJoint("root_pitch", slider_z.body_frame(), contact, [0.0, 1.0, 0.0]))
    reversed_ = {int(j.index()) for j in _path_to_root(plant, plant.GetBodyByName(foot))}
    for index in plant.GetJointIndices():
        joint = plant.get_joint(index)
        child, parent = joint.child_body().name(), joint.parent_body().name()
        if child not in bodies or parent not in bodies:
            continue  # the floating base's chain, replaced by the root chain
        if not isinstance(joint, RevoluteJoint):
            raise ValueError(f"joint {joint.name()!r} is {joint.type_name()}, not revolute")
        X_PF = joint.frame_on_parent().GetFixedPoseInBodyFrame()
        X_CM = joint.frame_on_child().GetFixedPoseInBodyFrame()
        axis = joint.revolute_axis()
        if int(index) in reversed_:  # X_MF(q) = X_FM(q)^-1 = rotation by q about -axis
            parent, child, X_PF, X_CM, axis = child, parent, X_CM, X_PF, -axis
        on_parent = tree.AddFrame(FixedOffsetFrame(f"{joint.name()}_on_{parent}",
                                                   bodies[parent].body_frame(), X_PF))
        on_child = tree.AddFrame(FixedOffsetFrame(f"{joint.name()}_on_{child}",
                                                  bodies[child].body_frame(), X_CM))
        new = tree.AddJoint(RevoluteJoint(joint.name(), on_parent, on_child, axis))
        tree.AddJointActuator(joint.name(), new)
    tree.mutable_gravity_field().set_gravity_vector(
        plant.gravity_field().gravity_vector() if gravity is None else np.asarray(gravity, float))
    tree.Finalize()
    return tree


def _state_map(plant, tree, foot):
    """``S`` with ``x_tree = S x`` (root position and translational velocity zero), found by
    unit steps (the map is linear) and checked at random states."""
    context, tree_context = plant.CreateDefaultContext(), tree.CreateDefaultContext()
    nq, nv = plant.num_positions(), plant.num_velocities()
    frame = plant.GetBodyByName(foot).body_frame()
    pitch = tree.GetJointByName("root_pitch")
    S = np.zeros((tree.num_positions() + tree.num_velocities(), nq + nv))
    for name in (tree.get_joint(j).name() for j in tree.GetJointIndices()):
        if name.startswith("root_"):
            continue
        joint, mine = plant.GetJointByName(name), tree.GetJointByName(name)
        S[mine.position_start(), joint.position_start()] = 1.0
        S[tree.num_positions() + mine.velocity_start(), nq + joint.velocity_start()] = 1.0

    def foot_pitch(q):
        plant.SetPositions(context, q)
        R = plant.CalcRelativeTransform(context, plant.world_frame(), frame).rotation().matrix()
        return np.arctan2(R[0, 2], R[0, 0])

    q0 = plant.GetPositions(context)
    base = foot_pitch(q0)
    # Unit steps: a pitch-axis joint moves the foot's pitch by +-1 rad, any other by 0.
    gains = np.round([foot_pitch(q0 + step) - base for step in np.eye(nq)], 9)
    S[pitch.position_start(), :nq] = gains
    S[tree.num_positions() + pitch.velocity_start(), nq:] = gains
    rng = np.random.default_rng(1)
    for _ in range(3):
        q = q0 + rng.uniform(-0.4, 0.4, nq)
        tree.SetPositions(tree_context, S[:tree.num_positions(), :nq] @ q)
        R = tree.CalcRelativeTransform(tree_context, tree.world_frame(),
                                       tree.GetBodyByName(foot).body_frame()).rotation().matrix()
        if not np.isclose(np.arctan2(R[0, 2], R[0, 0]), foot_pitch(q), atol=1e-9):
            raise ValueError("the stance foot's pitch is not a signed sum of the positions "
                             "(a joint axis off y?)")
    return S


def inverse_dynamics(tree):
    """Drake's C++ ``InverseDynamics`` of ``tree`` (``M vdot + C v - tau_g``)."""
    return InverseDynamics(tree, InverseDynamics.InverseDynamicsMode.kInverseDynamics)


def tree_matrices(plant, tree, foot):
    """``(S, A, T)``: the walker's state to ``tree``'s (``x_tree = S x``), ``a*`` (actuator
    order) to the tree's accelerations, and the tree's generalized forces to the walker's
    actuators. Every tree rooted on one foot has the same joint layout, so the same
    matrices, whatever the root point."""
    B_tree = tree.MakeActuationMatrix()
    # Walker actuator k -> the tree's actuator of the same joint.
    to_tree = np.zeros((tree.num_actuators(), plant.num_actuators()))
    for k, a in enumerate(plant.GetJointActuatorIndices()):
        name = plant.get_joint_actuator(a).joint().name()
        to_tree[int(tree.GetJointActuatorByName(name).index()), k] = 1.0
    return _state_map(plant, tree, foot), B_tree @ to_tree, to_tree.T @ B_tree.T


def tree_maps(builder, plant, foot, contact_offset, context=None):
    """The re-rooted tree and, added to ``builder``, the gains from the walker's state and
    ``a*`` to the tree's; also the matrix from the tree's generalized forces to the walker's
    actuators."""
    tree = rerooted_plant(plant, foot, contact_offset, context)
    S, A, T = tree_matrices(plant, tree, foot)
    state = builder.AddNamedSystem("to_tree_state", MatrixGain(S))
    acceleration = builder.AddNamedSystem("to_tree_acceleration", MatrixGain(A))
    return tree, state, acceleration, T
