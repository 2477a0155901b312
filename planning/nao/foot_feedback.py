"""The walking engine's use of the soles' FSRs: support that follows the feet, and the CoP.

RoboCup engines (B-Human's, after rUNSWift's Walk2014) let the FSRs decide which foot
supports the robot. Here a foot's stance weight is its measured load over ``support_load``
(at most 1, :func:`measured_support`): a foot still loaded after its planned lift-off keeps
its stance feedback, one that touches down early gets it at once, and the plan's clock no
longer decides. The measured ZMP is the centre of pressure of the eight FSRs in the world
(:func:`measured_zmp`, each sole's FSRs placed by its measured position and heading); its
error from the plan's ZMP turns the loaded ankles (:func:`cop_ankle_terms`): a positive ankle
pitch presses the toes down and moves the CoP forward, a positive ankle roll presses the
sole's right edge down and moves it to the right.
"""

import math

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.primitives import SymbolicVectorSystem

from smclab.systems.nao_sensors import FSR_POSITIONS

__all__ = ["cop_ankle_gains", "measured_support", "measured_zmp", "support_system"]

_POSITIONS = np.array(list(FSR_POSITIONS.values()))  # (2, 4, 2): left, right


def measured_support(fsr, support_load):
    """Per foot (2,), its FSRs' load over ``support_load`` (N), clipped to ``[0, 1]``."""
    loads = np.asarray(fsr, float).reshape(2, 4).sum(axis=1)
    return np.minimum(np.maximum(loads / support_load, 0.0), 1.0)


def support_system(support_load):
    """:func:`measured_support` as a C++ ``SymbolicVectorSystem``: input the 8 FSRs, output
    the 2 weights."""
    u = sym.MakeVectorVariable(8, "fsr")
    weights = [sym.min(1.0, sym.max(0.0, sum(u[4 * k:4 * k + 4], sym.Expression(0.0))
                                    / support_load)) for k in range(2)]
    return SymbolicVectorSystem(input=u, output=weights)


def measured_zmp(fsr, feet):
    """World ``(x, y)`` of the FSRs' centre of pressure, ``None`` while they read no load.

    ``feet`` (2, 3): each sole's measured ``(x, y, yaw)`` under its ankle."""
    forces = np.asarray(fsr, float).reshape(2, 4)
    total = forces.sum()
    if not total > 0:
        return None
    out = np.zeros(2)
    for k in range(2):
        c, s = math.cos(feet[k, 2]), math.sin(feet[k, 2])
        local = forces[k] @ _POSITIONS[k]
        out += forces[k].sum() * feet[k, :2] + [c * local[0] - s * local[1],
                                                  s * local[0] + c * local[1]]
    return out / total


def cop_ankle_gains(names, k_pitch, k_roll):
    """Per leg (2, n, 2): rad of joint reference per m of ZMP error ``(e_x, e_y)`` in the
    stance heading's frame (``e`` = plan minus measured): ankle pitch ``+k_pitch e_x``,
    ankle roll ``-k_roll e_y`` (module doc)."""
    out = np.zeros((2, len(names), 2))
    index = {name: k for k, name in enumerate(names)}
    for leg, side in ((0, "L"), (1, "R")):
        if side + "AnklePitch" in index:
            out[leg, index[side + "AnklePitch"], 0] = k_pitch
        if side + "AnkleRoll" in index:
            out[leg, index[side + "AnkleRoll"], 1] = -k_roll
    return out
