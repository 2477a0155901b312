"""How a walker's foot touches the ground: the stance codes and a foot's contact geometry.

A planned stance gives one number per foot. ``0`` is in the air and ``1`` flat on the ground;
``2`` means rolling on the toe edge (toe-off) and ``3`` rolling on the heel edge (heel strike).
Code that asks only "on the ground?" reads ``stance > 0.5``.

A flat foot holds its sole frame still: x, z and pitch are fixed (three planar rows). A foot on an
edge touches the ground through one sphere of the sole (``exo7.urdf``: the heel and toe spheres,
radius 15 mm). That sphere rolls without slipping, so its centre ``c`` keeps its height and
``v_cx - r w_y = 0``: the bottom point is at rest. The foot's pitch is free. These are two
planar rows. With ``r = 0`` it is a pin at the edge point.
"""

import dataclasses

import numpy as np

__all__ = ["FLAT", "HEEL", "OFF", "TOE", "FootContact", "stance_code"]

OFF, FLAT, TOE, HEEL = 0, 1, 2, 3


def stance_code(value):
    """The code of one stance entry (a float from a trajectory): the nearest of 0-3."""
    code = int(round(float(value)))
    if not OFF <= code <= HEEL:
        raise ValueError(f"stance entry {value!r} is not one of 0 (air), 1 (flat), 2 (toe), "
                         "3 (heel)")
    return code


@dataclasses.dataclass(frozen=True)
class FootContact:
    """One foot's contact frames, in the foot's body frame (m).

    Attributes
    ----------
    body : str
        The foot's body name.
    sole : array_like (3,)
        Origin of the flat-foot contact frame, e.g. the middle of the sole.
    toe, heel : array_like (3,) or None
        Centres of the toe and heel contact spheres. ``None``: that edge is not modelled.
    radius : float
        The spheres' radius (0: pins at the points).
    """

    body: str
    sole: tuple
    toe: tuple = None
    heel: tuple = None
    radius: float = 0.0

    def __post_init__(self):
        for name in ("sole", "toe", "heel"):
            value = getattr(self, name)
            if value is None:
                continue
            value = np.asarray(value, dtype=float)
            if value.shape != (3,) or not np.all(np.isfinite(value)):
                raise ValueError(f"FootContact {name!r} must be 3 finite numbers, got {value!r}")
            object.__setattr__(self, name, tuple(value.tolist()))
        if not (np.isfinite(self.radius) and self.radius >= 0):
            raise ValueError(f"FootContact 'radius' must be finite and >= 0, got "
                             f"{self.radius!r}")

    def point(self, code):
        """The contact frame's origin for stance ``code`` (``FLAT``, ``TOE`` or ``HEEL``)."""
        point = {FLAT: self.sole, TOE: self.toe, HEEL: self.heel}.get(code)
        if point is None:
            raise ValueError(f"foot {self.body!r} has no contact for stance code {code!r}")
        return np.array(point)
