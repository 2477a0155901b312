"""The ZMP reference of a footstep plan and the support polygons it must stay inside.

In single support the reference sits at a fixed point of the stance sole; in double support it
moves linearly from the old stance foot to the new one (Kajita 2003, fig. 6). It starts and ends
midway between the feet.
"""

import numpy as np

__all__ = ["SOLE_BOX", "support_polygon", "zmp_reference", "polygon_margin"]

#: Sole rectangle of the left foot in its ankle frame, x0 x1 y0 y1 (nao_v5.md "Feet"); the right
#: one is mirrored in y.
SOLE_BOX = (-0.055, 0.105, -0.038, 0.050)
#: Where the ZMP reference sits on a stance sole by default, relative to the ankle (m): 2 cm
#: ahead of the ankle, near the sole's centre and its FSR pattern (nao_v5.md "Feet"), and
#: ``inward`` towards the other foot (a smaller lateral sway).
ZMP_FORWARD = 0.02
ZMP_INWARD = 0.0


def _sole_corners(foot, xy):
    x0, x1, y0, y1 = SOLE_BOX
    if foot == "right":
        y0, y1 = -y1, -y0
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]]) + np.asarray(xy)


def zmp_reference(plan, times, forward=ZMP_FORWARD, inward=ZMP_INWARD):
    """ZMP reference (K, 2) of ``plan`` at ``times``: piecewise linear between the key points.

    On a stance foot the reference sits ``forward`` ahead of the ankle and ``inward`` towards
    the other foot (m).
    """
    offset = np.array([forward, 0.0])
    shift = {"left": np.array([forward, -inward]), "right": np.array([forward, inward])}
    left, right = np.asarray(plan.left_start), np.asarray(plan.right_start)
    timing = plan.timing
    knots_t = [0.0]
    knots_p = [(left + right) / 2 + offset]
    feet = {"left": left, "right": right}
    for k, step in enumerate(plan.steps):
        other = "left" if step.foot == "right" else "right"
        stance = feet[other] + shift[other]
        # Move onto the stance foot during the double support before the lift-off.
        start = step.lift_time - (timing.double_support if k > 0 else timing.initial / 2)
        knots_t += [start, step.lift_time]
        knots_p += [knots_p[-1], stance]
        feet[step.foot] = np.asarray(step.target)
    end = plan.steps[-1].land_time if plan.steps else timing.initial
    knots_t += [end, end + timing.double_support, max(times[-1], end + timing.double_support)]
    middle = (feet["left"] + feet["right"]) / 2 + offset
    knots_p += [knots_p[-1], middle, middle]
    knots_t, knots_p = np.asarray(knots_t), np.asarray(knots_p)
    return np.column_stack([np.interp(times, knots_t, knots_p[:, i]) for i in range(2)])


def support_polygon(foot_positions, swing):
    """Convex support polygon (counter-clockwise corners) for one sample.

    ``foot_positions`` is ``{"left": (x, y), "right": (x, y)}``; ``swing`` 0, 1 (left in the
    air) or 2 (right in the air).
    """
    corners = []
    if swing != 1:
        corners.append(_sole_corners("left", foot_positions["left"]))
    if swing != 2:
        corners.append(_sole_corners("right", foot_positions["right"]))
    return _convex_hull(np.vstack(corners))


def _convex_hull(points):
    """Andrew's monotone chain, counter-clockwise, no repeated end point."""
    pts = sorted(map(tuple, points))

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def polygon_margin(point, polygon):
    """Signed distance (m) from ``point`` to the boundary of a CCW convex polygon (> 0 inside)."""
    point = np.asarray(point, dtype=float)
    distances = []
    for a, b in zip(polygon, np.roll(polygon, -1, axis=0)):
        edge = b - a
        normal = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        distances.append(np.dot(point - a, normal))
    return float(min(distances))
