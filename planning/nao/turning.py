"""How the NAO's legs turn one foot against the other: the joint direction of a relative yaw.

The walk's feet slip a little in yaw, away from the plan's (zero, or a turning plan's), and the
heading drifts with them. To put a foot down at a corrected yaw, the engine
needs the joint change that yaws the right foot against the left one while keeping everything
else the plan's: the right foot's position, roll and pitch relative to the left foot, and the
torso's position, roll and pitch relative to the supporting foot (its yaw is free). That is 11
linear conditions on the 11 actuated leg joints, solved on the model's relative Jacobians
(``MultibodyPlant.CalcJacobianSpatialVelocity``) at every plan sample. The coupled hip
yaw-pitch pair (``RHipYawPitch = LHipYawPitch``) is the one joint that turns the legs apart.
"""

import collections
import hashlib
import threading

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import JacobianWrtVariable

from smclab.planning.nao.ik import LEG_JOINTS

__all__ = ["yaw_jacobian"]

#: Rows of a spatial velocity ``[w; v]`` kept for the torso: all but its yaw rate.
_TORSO_ROWS = [0, 1, 3, 4, 5]


def _columns(plant):
    """Velocity index of each of the 12 leg joints, :data:`LEG_JOINTS` order."""
    return [plant.GetJointByName(name).velocity_start() for name in LEG_JOINTS]


def _direction(plant, context, anchor, columns):
    """Joint change (11,) per rad of right-foot yaw against the left foot, the torso held on
    ``anchor`` (a body frame)."""
    left = plant.GetBodyByName("l_ankle").body_frame()
    right = plant.GetBodyByName("r_ankle").body_frame()
    torso = plant.GetBodyByName("torso").body_frame()
    zero = np.zeros(3)
    feet = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, right, zero,
                                             left, left)[:, columns]
    body = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kV, torso, zero,
                                             anchor, anchor)[_TORSO_ROWS][:, columns]
    system = np.vstack([feet, body])
    # RHipYawPitch (column 6) moves with LHipYawPitch (column 0): one unknown for the pair.
    system[:, 0] += system[:, 6]
    system = np.delete(system, 6, axis=1)
    target = np.zeros(11)
    target[2] = 1.0  # the right foot's yaw rate relative to the left foot
    return np.linalg.solve(system, target)


def yaw_jacobian(walk, plant, share):
    """``d q / d (right-foot yaw - left-foot yaw)`` along the plan: (K, 11), read-only.

    Parameters
    ----------
    walk : WalkPlan
    plant : MultibodyPlant
        A bare copy of the robot's plant (floating torso; leg joints by name).
    share : (K,) array
        The left foot's share of the support in [0, 1]; the torso is held on the left foot
        with that weight and on the right one with the rest (both directions satisfy the
        feet's conditions exactly, so their blend does too).

    Notes
    -----
    The result is a pure function of the plant's kinematics and of the plan's ``times``,
    ``torso``, ``yaws``, ``q`` and ``share``: a process keeps the latest
    :data:`CACHE_SIZE`, keyed on this plant object (the cache holds it, so its identity stays
    unique) and on those arrays' bytes, and returns them read-only.
    ``yaw_jacobian.cache_clear()`` empties the cache.
    """
    share = np.asarray(share, dtype=float)
    key = (id(plant), _digest(walk.times, walk.torso, walk.yaws, walk.q, share))
    with _LOCK:
        hit = _CACHE.get(key)
        if hit is not None:
            _CACHE.move_to_end(key)
            return hit[1]
    out = _yaw_jacobian(walk, plant, share)
    out.setflags(write=False)
    with _LOCK:
        _CACHE[key] = (plant, out)
        while len(_CACHE) > CACHE_SIZE:
            _CACHE.popitem(last=False)
    return out


#: How many plans' yaw Jacobians a process keeps.
CACHE_SIZE = 8
_CACHE = collections.OrderedDict()
_LOCK = threading.Lock()  # the threads of one process (a threaded executor) share the cache


def _cache_clear():
    with _LOCK:
        _CACHE.clear()


yaw_jacobian.cache_clear = _cache_clear


def _digest(*arrays):
    """A digest of the arrays' shapes, types and bytes (``None`` hashes as a marker)."""
    h = hashlib.blake2b(digest_size=20)
    for array in arrays:
        if array is None:
            h.update(b"none")
            continue
        array = np.ascontiguousarray(array)
        h.update(f"{array.dtype.str}{array.shape}".encode())
        h.update(array.tobytes())
    return h.digest()


def _yaw_jacobian(walk, plant, share):
    """:func:`yaw_jacobian`'s computation."""
    context = plant.CreateDefaultContext()
    joints = [plant.GetJointByName(name) for name in LEG_JOINTS]
    torso = plant.GetBodyByName("torso")
    anchors = [plant.GetBodyByName(name).body_frame() for name in ("l_ankle", "r_ankle")]
    columns = _columns(plant)
    out = np.empty((walk.times.size, 11))
    for k in range(walk.times.size):
        pose = (RigidTransform(walk.torso[k]) if walk.yaws is None else
                RigidTransform(RotationMatrix.MakeZRotation(walk.yaws[k, 0]), walk.torso[k]))
        plant.SetFreeBodyPose(context, torso, pose)
        for joint, angle in zip(joints, np.insert(walk.q[k], 6, walk.q[k, 0])):
            joint.set_angle(context, angle)
        out[k] = share[k] * _direction(plant, context, anchors[0], columns) + (
            1.0 - share[k]) * _direction(plant, context, anchors[1], columns)
    return out
