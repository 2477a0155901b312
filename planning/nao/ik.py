"""Analytic, vectorised NAO leg inverse kinematics for a level torso and flat feet.

With the torso level and both soles flat and parallel to it (a walk that does not turn), the hip
yaw-pitch joints stay at zero and each leg is a hip roll, three parallel pitch joints and an ankle
roll. Then, for the vector ``d`` from the hip joint to the ankle joint, in the torso frame:

- hip roll ``r = atan2(d_y, -d_z)``, ankle roll ``-r`` (keeps the sole parallel to the torso);
- in the rolled leg plane the ankle lies at ``(d_x, -h)``, ``h = sqrt(d_y^2 + d_z^2)``; the knee
  ``k = acos((L^2 - l1^2 - l2^2) / (2 l1 l2))`` with ``L^2 = d_x^2 + h^2``, the hip pitch
  ``atan2(-d_x, h) - atan2(l2 sin k, l1 + l2 cos k)``, and the ankle pitch ``-(hip + knee)``.

A sole yawed against the torso needs the hip yaw-pitch joints: :mod:`~smclab.planning.nao.
ik_turning`.

Geometry from the NAO V5 description (ros-naoqi/nao_robot, after Aldebaran's 'links' table), as
in ``nao_v5.urdf``.
"""

import numpy as np

__all__ = ["FOOT_HEIGHT", "HIP_OFFSET", "LEG_JOINTS", "THIGH", "TIBIA", "check_leg_limits",
           "nao_leg_ik", "nao_legs_ik"]

THIGH = 0.100  # Aldebaran: ThighLength (LKneePitch origin z = -0.1)
TIBIA = 0.1029  # Aldebaran: TibiaLength (LAnklePitch origin z = -0.1029)
FOOT_HEIGHT = 0.04511  # V5 description: sole frame below the ankle (Aldebaran V3.3: 0.04519)
HIP_OFFSET = {"left": np.array([0.0, 0.050, -0.085]),  # V5 description: LHipYawPitch origin
              "right": np.array([0.0, -0.050, -0.085])}  # V5 description: RHipYawPitch origin

#: The 12 leg joints in the order :func:`nao_legs_ik` returns them.
LEG_JOINTS = ("LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
              "RHipYawPitch", "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")

#: Joint limits (rad) of the NAO V5 description (as in ``nao_v5.urdf``), in LEG_JOINTS order.
LEG_LIMITS = np.array([
    [-1.14529, 0.740718], [-0.379435, 0.79046], [-1.53589, 0.48398], [-0.0923279, 2.11255],
    [-1.18944, 0.922581], [-0.397761, 0.768992],
    [-1.14529, 0.740718], [-0.79046, 0.379435], [-1.53589, 0.48398], [-0.0923279, 2.11255],
    [-1.1863, 0.932006], [-0.768992, 0.397761]])


def nao_leg_ik(hip_to_ankle):
    """Roll, pitch, knee, ankle-pitch, ankle-roll angles of one leg for ``hip_to_ankle``.

    Parameters
    ----------
    hip_to_ankle : array_like, shape (3,) or (K, 3)
        Vector from the hip joint to the ankle joint, in the (level) torso frame (m).

    Returns
    -------
    ndarray, shape (K, 5)
        ``(hip roll, hip pitch, knee pitch, ankle pitch, ankle roll)`` (rad).

    Raises
    ------
    ValueError
        If a target is farther than the stretched leg or nearer than the folded one.
    """
    d = np.atleast_2d(np.asarray(hip_to_ankle, dtype=float))
    roll = np.arctan2(d[:, 1], -d[:, 2])
    h = np.hypot(d[:, 1], d[:, 2])
    length_sq = d[:, 0] ** 2 + h**2
    cos_knee = (length_sq - THIGH**2 - TIBIA**2) / (2 * THIGH * TIBIA)
    if np.any(cos_knee > 1.0) or np.any(cos_knee < -1.0):
        worst = float(np.sqrt(length_sq[np.argmax(np.abs(cos_knee))]))
        raise ValueError(f"leg target at {worst:.4f} m from the hip is out of reach "
                         f"(leg length {THIGH + TIBIA:.4f} m)")
    knee = np.arccos(cos_knee)
    pitch = np.arctan2(-d[:, 0], h) - np.arctan2(TIBIA * np.sin(knee), THIGH + TIBIA * np.cos(knee))
    return np.column_stack([roll, pitch, knee, -(pitch + knee), -roll])


def nao_legs_ik(torso_position, left_sole, right_sole, check_limits=True):
    """The 12 leg joint angles placing both soles at the targets under a level torso.

    Parameters
    ----------
    torso_position : array_like, shape (K, 3)
        Torso frame origin in world (the torso is level and faces +x).
    left_sole, right_sole : array_like, shape (K, 3)
        Sole frame origins in world (soles flat, facing +x).
    check_limits : bool
        Raise if an angle leaves the joint limits (:data:`LEG_LIMITS`).

    Returns
    -------
    ndarray, shape (K, 12)
        Angles in :data:`LEG_JOINTS` order (both hip yaw-pitch angles zero).

    Raises
    ------
    ValueError
        If a target is out of reach or (with ``check_limits``) needs an angle beyond a limit;
        the message names the joint and the time index.
    """
    torso = np.atleast_2d(np.asarray(torso_position, dtype=float))
    q = np.zeros((torso.shape[0], 12))
    for side, sole, col in (("left", left_sole, 0), ("right", right_sole, 6)):
        ankle = np.atleast_2d(np.asarray(sole, dtype=float)) + np.array([0.0, 0.0, FOOT_HEIGHT])
        q[:, col + 1:col + 6] = nao_leg_ik(ankle - torso - HIP_OFFSET[side])
    if check_limits:
        check_leg_limits(q)
    return q


def check_leg_limits(q):
    """``ValueError`` naming the first joint and sample of ``q`` (K, 12) beyond its limits."""
    low, high = LEG_LIMITS[:, 0], LEG_LIMITS[:, 1]
    bad = (q < low - 1e-9) | (q > high + 1e-9)
    if np.any(bad):
        k, j = np.argwhere(bad)[0]
        raise ValueError(f"{LEG_JOINTS[j]} = {q[k, j]:.4f} rad at sample {k} is outside its "
                         f"limits [{low[j]}, {high[j]}]")
