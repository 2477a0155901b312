"""The torso-attitude terms of the walking engine's feedback, and their C++ form.

The inertial unit's angles (:func:`roll_pitch`) and the gyro's rates in the torso's heading
(:func:`heading_rates`), the per-leg gains of the ankle, hip and levelling terms
(:func:`attitude_gains`, the signs of :class:`~smclab.planning.nao.balance_gains.BalanceGains`),
and :class:`AttitudeFeedback`: those terms alone in one ``SymbolicVectorSystem``.
"""

import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.foot_feedback import support_system
from smclab.planning.nao.schedule import smoothed_stance

__all__ = ["ATTITUDE_TERMS", "AttitudeFeedback", "attitude_gains", "heading_rates", "roll_pitch"]

#: The gains of the torso-attitude terms (the inertial unit's angles and rates, a few products
#: per call); the others need the plant's kinematics (CoM, feet: the costly part).
ATTITUDE_TERMS = ("k_ankle", "d_ankle", "k_hip", "d_hip", "k_level")


def roll_pitch(quaternion):
    """Roll and pitch (ZYX Euler angles) of a unit quaternion ``(w, x, y, z)``, as floats."""
    w, x, y, z = (float(c) for c in quaternion)
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(min(1.0, max(-1.0, 2 * (w * y - z * x))))
    return roll, pitch


def heading_rates(quaternion, rates, cos=math.cos, sin=math.sin, atan2=math.atan2):
    """World roll and pitch rates ``(w_x, w_y)`` turned into the heading of the unit
    quaternion ``(w, x, y, z)``, as the torso's gyro reads them (with ``cos``, ``sin`` and
    ``atan2`` of :mod:`pydrake.symbolic`, symbolically)."""
    w, x, y, z = quaternion
    yaw = atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    c, s = cos(yaw), sin(yaw)
    return np.array([c * rates[0] + s * rates[1], -s * rates[0] + c * rates[1]])


def attitude_gains(names, gains):
    """The attitude terms' gains per leg (2, n, 4), rad of joint per ``[roll, pitch, w_x,
    w_y]``: the stance legs' (ankle and hip) and the swing foot's levelling
    (:class:`~smclab.planning.nao.balance_gains.BalanceGains`)."""
    n = len(names)
    index = {name: k for k, name in enumerate(names)}
    stance, level = np.zeros((2, n, 4)), np.zeros((2, n, 4))
    for leg, side in ((0, "L"), (1, "R")):
        for joint, axis, k, d in (("AnklePitch", 1, gains.k_ankle, gains.d_ankle),
                                  ("AnkleRoll", 0, gains.k_ankle, gains.d_ankle),
                                  ("HipPitch", 1, gains.k_hip, gains.d_hip),
                                  ("HipRoll", 0, gains.k_hip, gains.d_hip)):
            if side + joint in index:
                stance[leg, index[side + joint], axis] = k
                stance[leg, index[side + joint], 2 + axis] = d
        for joint, axis in (("AnkleRoll", 0), ("AnklePitch", 1)):
            if side + joint in index:
                level[leg, index[side + joint], axis] = -gains.k_level
    return stance, level


class AttitudeFeedback(Diagram):
    """The torso-attitude terms of
    :class:`~smclab.planning.nao.walk_feedback.WalkFeedback` alone, in C++ (no Python per read).

    The stance legs' ankle and hip terms and the swing foot's levelling (``k_ankle``,
    ``d_ankle``, ``k_hip``, ``d_hip``, ``k_level``; the CoM and foot gains are ignored): the
    plan's stance weights from a ``TrajectorySource`` (linear between the plan's samples, as
    ``WalkFeedback`` reads them) and the inertial unit's angles and rates from the base's
    quaternion and angular velocity, in one ``SymbolicVectorSystem``; with a ``support_load``,
    the weights the soles' FSRs measure (input ``fsr``, :func:`~smclab.planning.nao.
    foot_feedback.support_system`). Equal to ``WalkFeedback`` with the CoM and foot gains
    zeroed, to round-off. Input ``plant_state``, output ``correction`` (2n: positions, then
    zero velocities).

    Parameters
    ----------
    walk, gains, plant
        As :class:`~smclab.planning.nao.walk_feedback.WalkFeedback`.
    """

    def __init__(self, walk, gains, plant):
        super().__init__()
        names = walk.joint_names
        n, nq = len(names), plant.num_positions()
        stance, level = attitude_gains(names, gains)
        x = np.array([sym.Variable(f"x{i}") for i in range(nq + plant.num_velocities())])
        weight = np.array([sym.Variable("s_left"), sym.Variable("s_right")])
        w, qx, qy, qz = x[:4]
        roll = sym.atan2(2 * (w * qx + qy * qz), 1 - 2 * (qx * qx + qy * qy))
        pitch = sym.asin(sym.min(1.0, sym.max(-1.0, 2 * (w * qy - qz * qx))))
        signals = np.array([roll, pitch, x[nq], x[nq + 1]])
        if walk.yaws is not None:  # turning: the gyro's rates in the torso's heading
            signals[2:] = heading_rates(x[:4], signals[2:], sym.cos, sym.sin, sym.atan2)
        total = sym.max(1.0, weight[0] + weight[1])
        share = [weight[0] / total, weight[1] / total]
        out = [sym.Expression(0.0)] * (2 * n)
        def dot(coefficients, part=slice(None)):  # the non-zero terms only: small trees
            return sum((c * z for c, z in zip(coefficients[part], signals[part]) if c),
                       sym.Expression(0.0))

        angles, rates = slice(0, 2), slice(2, 4)
        for j in range(n):
            terms = [weight[leg] * dot(stance[leg, j], angles)
                     + share[leg] * dot(stance[leg, j], rates)
                     + (1 - weight[leg]) * dot(level[leg, j])
                     for leg in range(2) if stance[leg, j].any() or level[leg, j].any()]
            if terms:
                out[j] = sum(terms[1:], terms[0])
        builder = DiagramBuilder()
        if gains.support_load:  # the stance weights the FSRs measure
            weights = builder.AddNamedSystem("stance_weights",
                                             support_system(gains.support_load))
            builder.ExportInput(weights.get_input_port(), "fsr")
        else:
            weights = builder.AddNamedSystem("stance_weights", TrajectorySource(
                PiecewisePolynomial.FirstOrderHold(
                    walk.times, smoothed_stance(walk.times, walk.swing).T)))
        mux = builder.AddNamedSystem("mux", Multiplexer([x.size, 2]))
        law = builder.AddNamedSystem("attitude", SymbolicVectorSystem(
            input=np.concatenate([x, weight]), output=out))
        builder.Connect(weights.get_output_port(), mux.get_input_port(1))
        builder.Connect(mux.get_output_port(), law.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "plant_state")
        builder.ExportOutput(law.get_output_port(), "correction")
        builder.BuildInto(self)
