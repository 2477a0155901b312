"""The planned motion's own ZMP: Huang's check that a gait is dynamically feasible.

Huang et al. (2001) choose the hip parameters so that the ZMP of the *planned* motion stays well
inside the support polygon. ``planned_zmp`` evaluates the multibody ZMP
(:func:`smclab.systems.zmp.zmp_from_accelerations`) along a :class:`GaitPlan`'s positions,
velocities and accelerations, and its sagittal margin against the planned contact points.
"""

import numpy as np

from smclab.systems.support import planar_margin
from smclab.systems.zmp import BodyMassData, zmp_from_accelerations

__all__ = ["planned_zmp"]


def planned_zmp(plan, plant, times):
    """ZMP ``x`` of the planned motion and its sagittal stability margin at ``times``.

    Parameters
    ----------
    plan : GaitPlan
    plant : MultibodyPlant
        A finalized ``exo7.urdf`` plant (its position order is the plan's).
    times : array_like

    Returns
    -------
    zmp_x, margin : ndarray
        Margin > 0 when the ZMP lies between the rearmost and the foremost planned contact.
    """
    times = np.atleast_1d(np.asarray(times, float))
    q, v, a = plan.plant_motion(times)
    context = plant.CreateDefaultContext()
    data = BodyMassData(plant)
    zmp, margin = np.empty(times.size), np.empty(times.size)
    for k, t in enumerate(times):
        plant.SetPositions(context, q[k])
        plant.SetVelocities(context, v[k])
        zmp[k] = zmp_from_accelerations(plant, context, a[k], planar=True, mass_data=data)[0]
        margin[k] = planar_margin(zmp[k], [p[0] for p in plan.support_points(t)])
    return zmp, margin
