"""The leg IK's Jacobian of the torso's position along a NAO walk plan."""

import numpy as np

from smclab.planning.nao.ik_turning import plan_legs_ik

__all__ = ["torso_jacobian"]


def torso_jacobian(walk, step=1e-4, axes=(0, 1)):
    """``d q / d (torso x, y)`` of the leg IK along the plan: (K, n, 2), the feet held
    (``axes``: other torso axes, 2 for its height).

    Central differences of :func:`~smclab.planning.nao.ik.nao_legs_ik` over the whole plan,
    once, so the engine's torso shift costs one small product per tick instead of an IK.
    """
    out = np.empty((walk.times.size, len(walk.joint_names), len(axes)))
    for k, axis in enumerate(axes):
        delta = np.zeros(3)
        delta[axis] = step
        plus, minus = (plan_legs_ik(walk, walk.torso + sign * delta) for sign in (1.0, -1.0))
        out[:, :, k] = np.delete(plus - minus, 6, axis=1) / (2 * step)
    return out
