"""The piecewise path of one foot of the exo's gait: flat, toe-off, swing and heel-down phases.

Each phase starts and ends at rest (minimum-jerk profiles, :mod:`smclab.planning.curves`), so
the ankle's position and the foot's pitch are continuous in position and velocity at every
phase switch. A foot on its toe or heel rolls on that edge's contact sphere
(``LegGeometry.edge_radius``) without slipping, as the walker's own spheres do; with a zero
radius it pivots about the edge point. The swing goes from the lift-off pose to the strike pose
with a clearance bump (:func:`smclab.planning.curves.swing_bump`), its forward motion done by
``SWING_FORWARD`` of the swing. :func:`smclab.planning.exo.gait.plan_gait` lays out the phases
and samples the poses for the leg IK.
"""

import numpy as np

from smclab.planning.curves import minimum_jerk, swing_bump

SWING_FORWARD = 0.8  # fraction of the swing by which the swing foot has moved forward


class _Foot:
    """Piecewise pose of one foot: a list of ``(t0, t1, kind, data)`` segments."""

    def __init__(self, x0, geometry):
        self.geometry = geometry
        self.segments = []
        self.x = x0  # current foothold (ankle x when flat)
        self.t = 0.0

    def hold_until(self, t1):
        if t1 > self.t:
            self.segments.append((self.t, t1, "flat", (self.x,)))
            self.t = t1

    def toe_off(self, t1, angle):
        self.segments.append((self.t, t1, "toe", (self.x, angle)))
        self.t = t1

    def swing(self, t1, x1, lift_angle, strike_angle, clearance):
        self.segments.append((self.t, t1, "swing", (self.x, x1, lift_angle, strike_angle,
                                                    clearance)))
        self.x, self.t = x1, t1

    def heel_down(self, t1, angle):
        self.segments.append((self.t, t1, "heel", (self.x, angle)))
        self.t = t1

    def pose(self, t):
        """Ankle ``(x, z)``, foot pitch, and heel/toe-on-ground flags at times ``t``."""
        g = self.geometry
        t = np.asarray(t, dtype=float)
        ankle = np.empty(t.shape + (2,))
        psi = np.empty(t.shape)
        heel_on = np.zeros(t.shape, dtype=bool)
        toe_on = np.zeros(t.shape, dtype=bool)
        for i, (t0, t1, kind, data) in enumerate(self.segments):
            first, last = i == 0, i == len(self.segments) - 1
            mask = ((t >= t0) | first) & ((t < t1) | last)
            if not np.any(mask):
                continue
            s = minimum_jerk((t[mask] - t0) / (t1 - t0))[0]
            if kind == "flat":
                ankle[mask] = (data[0], g.ankle_height)
                psi[mask] = 0.0
                heel_on[mask] = toe_on[mask] = True
            elif kind == "toe":  # roll on the toe, toes down: psi from 0 to -q_b
                x, angle = data
                p = -angle * s
                ankle[mask] = np.column_stack(_rotated_about(x + g.toe, p, g.toe, g))
                psi[mask] = p
                toe_on[mask] = True
                heel_on[mask] = p == 0.0
            elif kind == "heel":  # roll on the heel, toes up: psi from q_f to 0
                x, angle = data
                p = angle * (1 - s)
                ankle[mask] = np.column_stack(_rotated_about(x - g.heel, p, -g.heel, g))
                psi[mask] = p
                heel_on[mask] = True
                toe_on[mask] = p == 0.0
            else:  # swing from the lift-off pose to the strike pose, rest to rest
                x0, x1, q_b, q_f, clearance = data
                start = _rotated_about(x0 + g.toe, -q_b, g.toe, g)
                end = _rotated_about(x1 - g.heel, q_f, -g.heel, g)
                tau = (t[mask] - t0) / (t1 - t0)
                mid = g.ankle_height + clearance - 0.5 * (start[1] + end[1])
                # Forward motion ends before the foot comes down, so a foot that is a little
                # low lands where planned instead of short.
                ahead = minimum_jerk(np.minimum(tau / SWING_FORWARD, 1.0))[0]
                ankle[mask, 0] = start[0] + (end[0] - start[0]) * ahead
                ankle[mask, 1] = (start[1] + (end[1] - start[1]) * s
                                  + max(mid, 0.0) * swing_bump(tau))
                psi[mask] = -q_b + (q_f + q_b) * s
        return ankle, psi, heel_on, toe_on


def _footholds(foot):
    """Distinct ankle x of a foot's flat phases, in order."""
    xs = []
    for _, _, kind, data in foot.segments:
        if kind == "flat" and (not xs or data[0] != xs[-1]):
            xs.append(float(data[0]))
    return xs


def _rotated_about(x_pivot, pitch, lever, g):
    """Ankle ``(x, z)`` of a foot pitched ``pitch`` on its edge sphere, rolled from the flat
    pose in which the sphere touched the ground at ``x_pivot``.

    ``lever`` is the edge's distance ahead of the ankle along the sole (toe > 0, heel < 0). The
    sphere (radius ``g.edge_radius``) rolls without slipping, so its centre moves ``-r pitch``
    and keeps height ``r``; with ``r = 0`` the foot pivots about the point.
    """
    r, above = g.edge_radius, g.ankle_height - g.edge_radius  # ankle above the centre
    centre = x_pivot - r * pitch
    return (centre - lever * np.cos(pitch) - above * np.sin(pitch),
            r - lever * np.sin(pitch) + above * np.cos(pitch))


def _edge_contact_x(ankle_x, pitch, lever, g):
    """Ground point ``x`` of the edge sphere ``lever`` ahead of the ankle (the sphere's
    bottom, below its centre) for a foot pitched ``pitch``."""
    return ankle_x + lever * np.cos(pitch) + (g.ankle_height - g.edge_radius) * np.sin(pitch)
