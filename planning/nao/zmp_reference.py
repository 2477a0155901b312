"""The ZMP reference of a footstep plan and the support polygons it must stay inside.

In single support the reference sits at a fixed point of the stance sole; in double support it
moves linearly from the old stance foot to the new one (Kajita 2003, fig. 6). It starts and ends
midway between the feet. A yawed sole carries its point and its corners with it. The hull of the
soles and the ZMP's margin in it are those of :mod:`smclab.systems.support`.
"""

import numpy as np

from smclab.systems.support import support_polygon

__all__ = ["SOLE_BOX", "SOLE_CENTRE", "ZMP_FORWARD", "ZMP_INWARD", "sole_support_polygon",
           "zmp_reference"]

#: Sole rectangle of the left foot in its ankle frame, x0 x1 y0 y1 (m), covering the real sole
#: (about 0.16 m x 0.09 m, Aldebaran's NAO V5 documentation); the right one is mirrored in y.
SOLE_BOX = (-0.055, 0.105, -0.038, 0.050)
#: The sole's centre in the left ankle frame (x, y), m: also the centre of the four contact
#: spheres' hull (nao_v5.urdf). Its y is 6 mm outwards of the ankle.
SOLE_CENTRE = ((SOLE_BOX[0] + SOLE_BOX[1]) / 2, (SOLE_BOX[2] + SOLE_BOX[3]) / 2)
#: Where the ZMP reference sits on a stance sole by default, relative to the ankle (m): at the
#: sole's centre, ``forward`` ahead of the ankle and ``inward`` towards the other foot
#: (negative: outwards).
ZMP_FORWARD = SOLE_CENTRE[0]
ZMP_INWARD = -SOLE_CENTRE[1]


def _rotate(vector, yaw):
    """``vector`` (2,) turned by ``yaw`` (rad); unchanged at zero yaw."""
    if yaw == 0.0:
        return vector
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1]])


def _sole_corners(foot, xy, yaw=0.0):
    x0, x1, y0, y1 = SOLE_BOX
    if foot == "right":
        y0, y1 = -y1, -y0
    corners = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    if yaw != 0.0:
        c, s = np.cos(yaw), np.sin(yaw)
        corners = corners @ np.array([[c, s], [-s, c]])
    return corners + np.asarray(xy)


def zmp_reference(plan, times, forward=ZMP_FORWARD, inward=ZMP_INWARD):
    """ZMP reference (K, 2) of ``plan`` at ``times``: piecewise linear between the key points.

    On a stance foot the reference sits ``forward`` ahead of the ankle and ``inward`` towards
    the other foot (m), in the sole's own heading; midway between the feet, ``forward`` ahead in
    their mean heading.
    """
    offset = np.array([forward, 0.0])
    shift = {"left": np.array([forward, -inward]), "right": np.array([forward, inward])}
    left, right = np.asarray(plan.left_start), np.asarray(plan.right_start)
    timing = plan.timing
    knots_t = [0.0]
    knots_p = [(left + right) / 2 + offset]
    feet = {"left": left, "right": right}
    yaws = {"left": 0.0, "right": 0.0}
    for k, step in enumerate(plan.steps):
        other = "left" if step.foot == "right" else "right"
        stance = feet[other] + _rotate(shift[other], yaws[other])
        # Move onto the stance foot during the double support before the lift-off.
        start = step.lift_time - (timing.double_support if k > 0 else timing.first_shift)
        knots_t += [start, step.lift_time]
        knots_p += [knots_p[-1], stance]
        feet[step.foot] = np.asarray(step.target)
        yaws[step.foot] = step.target_yaw
    end = plan.steps[-1].land_time if plan.steps else timing.initial
    knots_t += [end, end + timing.double_support, max(times[-1], end + timing.double_support)]
    middle = (feet["left"] + feet["right"]) / 2 + _rotate(offset,
                                                          (yaws["left"] + yaws["right"]) / 2)
    knots_p += [knots_p[-1], middle, middle]
    knots_t, knots_p = np.asarray(knots_t), np.asarray(knots_p)
    return np.column_stack([np.interp(times, knots_t, knots_p[:, i]) for i in range(2)])


def sole_support_polygon(foot_positions, swing, yaws=None):
    """Convex support polygon of the soles on the ground, for one sample.

    Parameters
    ----------
    foot_positions : dict
        ``{"left": (x, y), "right": (x, y)}``, the ankles' positions in world (m).
    swing : int
        0 (double support), 1 (left foot in the air) or 2 (right foot in the air).
    yaws : dict, optional
        ``{"left": yaw, "right": yaw}``, the soles' yaws (rad); default zero.

    Returns
    -------
    ndarray, shape (k, 2)
        Counter-clockwise corners (:func:`smclab.systems.support.support_polygon`).
    """
    yaws = {"left": 0.0, "right": 0.0} if yaws is None else yaws
    corners = []
    if swing != 1:
        corners.append(_sole_corners("left", foot_positions["left"], float(yaws["left"])))
    if swing != 2:
        corners.append(_sole_corners("right", foot_positions["right"], float(yaws["right"])))
    return support_polygon(np.vstack(corners))
