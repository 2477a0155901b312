"""Measures of a planned walk: the ZMP's margin in the support polygon, the reference's offset
from the stance sole, and Drake's ``ZmpPlanner`` CoM for the same reference (a cross-check of the
preview controller).
"""

import numpy as np
from pydrake.planning import ZmpPlanner
from pydrake.trajectories import PiecewisePolynomial

from smclab.planning.nao.zmp_reference import SOLE_CENTRE, sole_support_polygon
from smclab.systems.support import stability_margin

__all__ = ["reference_offset", "zmp_margins", "zmp_planner_com"]


def zmp_margins(plan, zmp=None):
    """Signed distance (m, > 0 inside) of the planned ZMP to the support polygon, per sample.

    ``zmp`` defaults to the multibody ZMP of the planned motion (``plan.zmp_multibody``).
    """
    zmp = plan.zmp_multibody if zmp is None else zmp
    margins = np.empty(plan.times.size)
    for k in range(plan.times.size):
        feet = {"left": plan.left_sole[k, :2], "right": plan.right_sole[k, :2]}
        yaws = None if plan.yaws is None else {"left": plan.yaws[k, 1], "right": plan.yaws[k, 2]}
        margins[k] = stability_margin(zmp[k], sole_support_polygon(feet, plan.swing[k], yaws))
    return margins


def reference_offset(plan):
    """Largest lateral distance (m) of the ZMP reference from the stance sole's centre line
    during single support (the feet never turn, so that line runs along x)."""
    single = plan.swing > 0
    if not np.any(single):
        return float("nan")
    sign = np.where(plan.swing[single] == 2, 1.0, -1.0)  # left stance: centre outwards at +y
    stance_y = np.where(plan.swing[single] == 2, plan.left_sole[single, 1],
                        plan.right_sole[single, 1])
    centre = stance_y + sign * SOLE_CENTRE[1]
    return float(np.max(np.abs(plan.zmp_reference[single, 1] - centre)))


def zmp_planner_com(plan, r=1e-5):
    """CoM (K, 2) that Drake's ``pydrake.planning.ZmpPlanner`` plans for ``plan``'s ZMP reference.

    The reference the preview controller tracked (``zmp_reference + zmp_correction``) is handed
    over as a first-order hold through the same samples, with the same initial CoM (at rest)
    and height; ``r`` is the weight of the CoM acceleration in Drake's LQR cost (small: close
    ZMP tracking, as in the preview controller).
    """
    planner = ZmpPlanner()
    reference = PiecewisePolynomial.FirstOrderHold(
        plan.times, (plan.zmp_reference + plan.zmp_correction).T)
    x0 = np.concatenate([plan.com[0, :2], plan.com_velocity[0, :2]])
    planner.Plan(reference, x0, plan.com_height, 9.81, np.eye(2), r * np.eye(2))
    return np.array([planner.get_nominal_com(t).ravel() for t in plan.times])
