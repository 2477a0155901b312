"""NAO leg inverse kinematics for soles yawed against a level torso: a turning walk.

A sole yawed against the torso needs the hip yaw-pitch joint, whose axis lies at 45 deg in the
torso's y-z plane (``(0, 1, -1) / sqrt 2`` on the left, ``(0, 1, 1) / sqrt 2`` on the right). The
hip's three axes meet in one point and the ankle's two in another, so each leg decouples
(:func:`nao_leg_ik_yawed`): the hip-to-ankle vector in the sole's frame gives the knee and the
ankle's pitch and roll as :func:`~smclab.planning.nao.ik.nao_leg_ik` does in the torso's, and the
rest of the hip's rotation, ``R = R_yp(theta) R_x(roll) R_y(pitch)``, is a Z-X-Y Euler
decomposition after a 45 deg turn about x. One motor drives both hip yaw-pitch joints, so the
torso's yaw is not free: it is the one at which both legs' solutions agree
(:func:`coupled_torso_yaw`; the mean of the feet's yaws when the legs' targets mirror each other).
"""

import numpy as np

from smclab.planning.nao.ik import (
    FOOT_HEIGHT,
    HIP_OFFSET,
    THIGH,
    TIBIA,
    check_leg_limits,
    nao_legs_ik,
)

__all__ = ["coupled_torso_yaw", "nao_leg_ik_yawed", "nao_legs_ik_yawed", "plan_legs_ik"]


def _rot_z(angle):
    """Rotations about z (K, 3, 3) by ``angle`` (K,)."""
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros((np.size(angle), 3, 3))
    out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1], out[:, 2, 2] = c, -s, s, c, 1.0
    return out


def _rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def nao_leg_ik_yawed(side, hip_to_ankle, yaw):
    """The six angles of one leg putting its sole flat at ``yaw`` against the level torso.

    Parameters
    ----------
    side : str
        ``"left"`` or ``"right"`` (the hip yaw-pitch axis is ``(0, 1, -1) / sqrt 2`` on the left,
        ``(0, 1, 1) / sqrt 2`` on the right).
    hip_to_ankle : array_like, shape (K, 3)
        Vector from the hip joint to the ankle joint, in the torso frame (m).
    yaw : array_like, shape (K,)
        The sole's yaw against the torso (rad).

    Returns
    -------
    ndarray, shape (K, 6)
        ``(hip yaw-pitch, hip roll, hip pitch, knee pitch, ankle pitch, ankle roll)`` (rad).

    Raises
    ------
    ValueError
        If a target is farther than the stretched leg or nearer than the folded one.
    """
    d = np.atleast_2d(np.asarray(hip_to_ankle, dtype=float))
    foot = _rot_z(np.broadcast_to(np.asarray(yaw, dtype=float), d.shape[:1]))
    v = np.einsum("kji,kj->ki", foot, d)  # the hip-to-ankle vector in the sole's frame
    ankle_roll = np.arctan2(-v[:, 1], -v[:, 2])
    h = np.hypot(v[:, 1], v[:, 2])
    length_sq = v[:, 0] ** 2 + h**2
    cos_knee = (length_sq - THIGH**2 - TIBIA**2) / (2 * THIGH * TIBIA)
    if np.any(np.abs(cos_knee) > 1.0):
        worst = float(np.sqrt(length_sq[np.argmax(np.abs(cos_knee))]))
        raise ValueError(f"leg target at {worst:.4f} m from the hip is out of reach "
                         f"(leg length {THIGH + TIBIA:.4f} m)")
    knee = np.arccos(cos_knee)
    ankle_pitch = np.arctan2(v[:, 0], h) - np.arctan2(THIGH * np.sin(knee),
                                                      THIGH * np.cos(knee) + TIBIA)
    # The thigh's orientation: the sole's, less the ankle roll, then the ankle and knee pitch.
    c, s = np.cos(knee + ankle_pitch), np.sin(knee + ankle_pitch)
    cr, sr = np.cos(ankle_roll), np.sin(ankle_roll)
    lower = np.zeros((d.shape[0], 3, 3))  # R_y(knee + ankle pitch) R_x(ankle roll)
    lower[:, 0, 0], lower[:, 0, 1], lower[:, 0, 2] = c, s * sr, s * cr
    lower[:, 1, 1], lower[:, 1, 2] = cr, -sr
    lower[:, 2, 0], lower[:, 2, 1], lower[:, 2, 2] = -s, c * sr, c * cr
    turn = 1.0 if side == "left" else -1.0  # R_yp = R_x(+-pi/4) R_z(-+theta) R_x(-+pi/4)
    hip = _rot_x(-turn * np.pi / 4) @ np.einsum("kij,klj->kil", foot, lower)
    # hip = R_z(gamma) R_x(alpha) R_y(beta): read from its third row and second column.
    alpha = np.arcsin(np.clip(hip[:, 2, 1], -1.0, 1.0))
    beta = np.arctan2(-hip[:, 2, 0], hip[:, 2, 2])
    gamma = np.arctan2(-hip[:, 0, 1], hip[:, 1, 1])
    return np.column_stack([-turn * gamma, alpha + turn * np.pi / 4, beta, knee, ankle_pitch,
                            ankle_roll])


def nao_legs_ik_yawed(torso_position, left_sole, right_sole, torso_yaw, left_yaw, right_yaw,
                      check_limits=True):
    """The 12 leg joint angles placing both soles flat at the targets and yaws under a level
    torso at ``torso_yaw``.

    Parameters
    ----------
    torso_position, left_sole, right_sole : array_like, shape (K, 3)
        Torso frame and sole frame origins in world (m).
    torso_yaw, left_yaw, right_yaw : array_like, shape (K,)
        Their yaws in world (rad).
    check_limits : bool
        Raise if an angle leaves the joint limits.

    Returns
    -------
    ndarray, shape (K, 12)
        Angles in :data:`~smclab.planning.nao.ik.LEG_JOINTS` order, each hip yaw-pitch angle
        its own leg's (:func:`coupled_torso_yaw` makes them agree).

    Raises
    ------
    ValueError
        If a target is out of reach or (with ``check_limits``) needs an angle beyond a limit.
    """
    torso = np.atleast_2d(np.asarray(torso_position, dtype=float))
    count = torso.shape[0]
    torso_yaw, left_yaw, right_yaw = (np.broadcast_to(np.asarray(a, float), (count,))
                                      for a in (torso_yaw, left_yaw, right_yaw))
    frame = _rot_z(torso_yaw)
    q = np.zeros((count, 12))
    for side, sole, yaw, col in (("left", left_sole, left_yaw, 0),
                                 ("right", right_sole, right_yaw, 6)):
        ankle = np.atleast_2d(np.asarray(sole, dtype=float)) + np.array([0.0, 0.0, FOOT_HEIGHT])
        local = np.einsum("kji,kj->ki", frame, ankle - torso) - HIP_OFFSET[side]
        q[:, col:col + 6] = nao_leg_ik_yawed(side, local, yaw - torso_yaw)
    if check_limits:
        check_leg_limits(q)
    return q


def coupled_torso_yaw(torso_position, left_sole, right_sole, left_yaw, right_yaw,
                      iterations=8, check_limits=True):
    """The torso yaw (K,) at which both legs' hip yaw-pitch angles agree, and the legs there.

    Secant iterations on ``LHipYawPitch - RHipYawPitch`` from the feet's mean yaw, where the
    difference vanishes for mirrored targets; the difference is monotonic in the torso's yaw
    (each leg's yaw-pitch turns its foot the opposite way).

    Returns
    -------
    yaw : ndarray, shape (K,)
    q : ndarray, shape (K, 12)
        :func:`nao_legs_ik_yawed` at that yaw (limits checked with ``check_limits``), the hip
        yaw-pitch pair equal to round-off.
    """
    left_yaw = np.asarray(left_yaw, float)
    right_yaw = np.asarray(right_yaw, float)

    def gap(yaw):
        q = nao_legs_ik_yawed(torso_position, left_sole, right_sole, yaw, left_yaw,
                              right_yaw, False)
        return q[:, 0] - q[:, 6], q

    a = 0.5 * (left_yaw + right_yaw)
    b = a + 1e-3
    fa, q = gap(a)
    fb, _ = gap(b)
    for _ in range(iterations):
        slope = fb - fa
        step = np.divide(fb * (b - a), slope, out=np.zeros_like(fb), where=slope != 0)
        a, fa = b, fb
        b = b - step
        fb, q = gap(b)
    if check_limits:
        check_leg_limits(q)
    return b, q


def plan_legs_ik(walk, torso_position):
    """The 12 leg angles (K, 12) with ``walk``'s feet under the torso at ``torso_position``
    (K, 3), limits unchecked: :func:`~smclab.planning.nao.ik.nao_legs_ik` for a plan that does
    not turn, else at the :func:`coupled_torso_yaw` (``walk.yaws``: torso, left and right yaw,
    K x 3)."""
    if walk.yaws is None:
        return nao_legs_ik(torso_position, walk.left_sole, walk.right_sole, check_limits=False)
    q = coupled_torso_yaw(torso_position, walk.left_sole, walk.right_sole, walk.yaws[:, 1],
                          walk.yaws[:, 2], check_limits=False)[1]
    return q
