"""Planar (sagittal) inverse kinematics of a hip-knee-ankle leg.

Angles follow ``exo7.urdf``: x forward, z up; the trunk pitch ``theta`` is > 0 leaning forward;
hip ``> 0`` is flexion, knee ``> 0`` flexion, ankle ``> 0`` dorsiflexion; the foot pitch ``psi`` is
the sole's angle to the ground, > 0 with the toes up. With ``phi_t, phi_s`` the thigh and shank
angles from the downward vertical (> 0 with the distal end ahead of the proximal one):

``hip = phi_t + theta``, ``knee = phi_t - phi_s``, ``ankle = psi - phi_s``.
"""

import dataclasses

import numpy as np

__all__ = ["EXO7_LEG", "LegGeometry", "planar_leg_ik"]


@dataclasses.dataclass(frozen=True)
class LegGeometry:
    """Lengths of a planar leg and its foot (m).

    Attributes
    ----------
    thigh, shank : float
        Hip-knee and knee-ankle lengths.
    ankle_height : float
        Height of the ankle above the sole.
    heel, toe : float
        Horizontal distance of the heel and toe contact points behind / ahead of the ankle.
    edge_radius : float
        Radius of the heel and toe contact spheres, whose bottoms are those points on a flat
        foot: a foot on its heel or toe rolls on the sphere (0: pivots about the point).
    """

    thigh: float
    shank: float
    ankle_height: float
    heel: float
    toe: float
    edge_radius: float = 0.0

    @property
    def reach(self):
        """Longest hip-ankle distance (straight knee)."""
        return self.thigh + self.shank

    @property
    def sole_middle(self):
        """Horizontal offset of the middle of the sole's contact points from the ankle."""
        return 0.5 * (self.toe - self.heel)


# exo7.urdf: thigh 0.245 H, shank 0.246 H, ankle 0.039 H for H = 1.75 m (Winter Fig. 4.1);
# heel and toe contact points 0.040 m behind and 0.196 m ahead of the ankle, the bottoms of
# spheres of radius 0.015 m.
EXO7_LEG = LegGeometry(thigh=0.42875, shank=0.4305, ankle_height=0.06825, heel=0.040, toe=0.196,
                       edge_radius=0.015)


def planar_leg_ik(hip, ankle, theta, psi, geometry=EXO7_LEG):
    """Joint angles placing the ankle at ``ankle`` with the foot pitched ``psi``.

    Parameters
    ----------
    hip, ankle : array_like, shape (2,) or (N, 2)
        Hip and ankle positions ``(x, z)`` in world (m).
    theta, psi : float or array_like, shape (N,)
        Trunk pitch and foot pitch (rad).
    geometry : LegGeometry

    Returns
    -------
    ndarray, shape (3,) or (N, 3)
        ``(hip, knee, ankle)`` joint angles (rad), knee bent forward (``knee >= 0``).

    Raises
    ------
    ValueError
        If the ankle is out of the leg's reach (or closer than ``|thigh - shank|``).
    """
    hip, ankle = np.asarray(hip, dtype=float), np.asarray(ankle, dtype=float)
    d = ankle - hip
    r = np.hypot(d[..., 0], d[..., 1])
    a, b = geometry.thigh, geometry.shank
    if np.any(r > a + b + 1e-12) or np.any(r < abs(a - b)):
        worst = float(np.max(r))
        raise ValueError(f"ankle out of reach: hip-ankle distance {worst:.4f} m, the leg reaches "
                         f"{a + b:.4f} m")
    cos_knee = np.clip((r**2 - a**2 - b**2) / (2 * a * b), -1.0, 1.0)
    knee = np.arccos(cos_knee)
    leg_angle = np.arctan2(d[..., 0], -d[..., 1])
    phi_t = leg_angle + np.arctan2(b * np.sin(knee), a + b * np.cos(knee))
    phi_s = phi_t - knee
    return np.stack([phi_t + theta, knee, psi - phi_s], axis=-1)
