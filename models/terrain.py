"""Grounds: the exo's floor, flat or on a :class:`Slope`, and the NAO's slightly uneven carpet.

``add_flat_ground`` registers a half space at z = 0 (the exo walker's floor), or through the
origin along a slope. The carpet is a seeded grid of tiles a few mm high.

The NAO paper walks on "a non perfectly flat carpet ... to create small obstacles" (section 5).
Ours is a grid of square box tiles registered on the world body, each tile's top at a seeded
random height in ``[0, max_height]``; the feet touch it through point contact. Around the tiles
a flat floor (a 10 m box with its top at z = 0; a half space would make Drake warn about
deformable contact) catches whatever leaves the carpet. ``add_carpet`` may register only the
tiles a walk's feet can reach (:meth:`Carpet.tiles_near`): the heights stay those of the whole
seeded grid, and a tile no sole touches changes no contact, while each registered tile costs
Drake's scene graph time to register and every diagram context a copy; so does a tile's visual
geometry, which only a visualizer reads (``add_carpet``'s ``visual``).
"""

import dataclasses
import logging

import numpy as np
from pydrake.geometry import AddContactMaterial, Box, HalfSpace, ProximityProperties
from pydrake.math import RigidTransform
from pydrake.multibody.plant import CoulombFriction

__all__ = ["Carpet", "Slope", "add_carpet", "add_flat_ground"]

#: Tile thickness below z = 0 (m): deep enough that no foot reaches the bottom.
TILE_DEPTH = 0.02
#: Depth of the floor's top below z = 0 (m), deeper than any sole sinks into a tile.
FLOOR_DROP = 0.005
#: The exo floor's point contact: stiffness (N/m), Hunt-Crossley dissipation (s/m), friction.
FLAT_GROUND = {"stiffness": 1.0e6, "dissipation": 2.0, "friction": 1.0}


class _NoDeformableHalfSpaceWarning(logging.Filter):
    """Drops Drake's warning that half spaces get no deformable contact: there are none here."""

    def filter(self, record):
        return "half spaces are not currently supported for deformable" not in record.getMessage()


@dataclasses.dataclass(frozen=True)
class Slope:
    """A plane through the origin that rises by ``tan(angle)`` per metre along +x.

    Attributes
    ----------
    angle : float
        The rise (deg); negative: downhill along +x.
    """

    angle: float = 0.0

    @property
    def normal(self):
        """The plane's upward unit normal, ``(-sin a, 0, cos a)``."""
        a = np.radians(self.angle)
        return np.array([-np.sin(a), 0.0, np.cos(a)])

    def height_at(self, x, y):
        """The plane's height ``x tan(angle)`` under the points ``(x, y)`` (m)."""
        x = np.asarray(x, dtype=float)
        return x * np.tan(np.radians(self.angle)) + 0.0 * np.asarray(y, dtype=float)


def add_flat_ground(plant, ground=FLAT_GROUND, slope=None):
    """Register a half space at z = 0 on ``plant``'s world body (call before ``Finalize``),
    or, with a :class:`Slope` ``slope``, its plane.

    Drake warns that half spaces take no deformable contact; there is none here, so that one
    warning is filtered from Drake's logger (installed on first use, not at import).
    """
    logger = logging.getLogger("drake")
    if not any(isinstance(f, _NoDeformableHalfSpaceWarning) for f in logger.filters):
        logger.addFilter(_NoDeformableHalfSpaceWarning())
    properties = ProximityProperties()
    properties.AddProperty("material", "coulomb_friction",
                           CoulombFriction(ground["friction"], ground["friction"]))
    properties.AddProperty("material", "point_contact_stiffness", ground["stiffness"])
    properties.AddProperty("material", "hunt_crossley_dissipation", ground["dissipation"])
    pose = RigidTransform() if slope is None else HalfSpace.MakePose(slope.normal, np.zeros(3))
    plant.RegisterCollisionGeometry(plant.world_body(), pose, HalfSpace(), "ground", properties)


@dataclasses.dataclass(frozen=True)
class Carpet:
    """Seeded tile heights over a rectangle of the ground.

    Attributes
    ----------
    seed : int
    max_height : float
        Tallest tile top (m); 0 gives a flat floor of tiles.
    tile : float
        Tile edge (m).
    x_range, y_range : tuple of float
        Covered area (m).
    stiffness, dissipation, friction : float
        Point-contact stiffness (N/m), Hunt-Crossley dissipation (s/m), Coulomb friction.
    """

    seed: int = 0
    max_height: float = 0.003
    tile: float = 0.06
    x_range: tuple = (-0.3, 1.2)
    y_range: tuple = (-0.72, 0.3)
    stiffness: float = 1e5
    dissipation: float = 5.0
    friction: float = 0.8

    def __post_init__(self):
        if not np.isfinite(self.max_height) or not 0 <= self.max_height <= 0.02:
            raise ValueError(f"max_height must lie in [0, 0.02] m, got {self.max_height!r}")
        if not np.isfinite(self.tile) or self.tile <= 0:
            raise ValueError(f"tile must be > 0 m, got {self.tile!r}")

    @property
    def shape(self):
        """Number of tiles along x and y."""
        nx = int(np.ceil((self.x_range[1] - self.x_range[0]) / self.tile))
        ny = int(np.ceil((self.y_range[1] - self.y_range[0]) / self.tile))
        return nx, ny

    def heights(self):
        """Tile top heights (nx, ny), m."""
        rng = np.random.default_rng(self.seed)
        return rng.uniform(0.0, self.max_height, size=self.shape)

    def tiles_near(self, points, reach):
        """The tiles (a boolean ``(nx, ny)`` mask) whose square comes within ``reach`` (m) of
        any of ``points`` (``(k, 2)``, world x-y, m).

        Raises
        ------
        ValueError
            For ``points`` not of shape ``(k, 2)`` or not finite, or a ``reach`` not finite
            and >= 0.
        """
        points = np.asarray(points, dtype=float)
        if points.ndim != 2 or points.shape[1] != 2 or not np.all(np.isfinite(points)):
            raise ValueError(f"points must be a finite (k, 2) array, got shape {points.shape}")
        if not np.isfinite(reach) or reach < 0:
            raise ValueError(f"reach must be finite and >= 0 m, got {reach!r}")
        points = np.unique(points, axis=0)  # a stance foot repeats its sample many times
        nx, ny = self.shape
        x_low = self.x_range[0] + self.tile * np.arange(nx)
        y_low = self.y_range[0] + self.tile * np.arange(ny)
        # Per axis, each point's distance to each tile's interval (0 inside it).
        dx = np.maximum(0.0, np.maximum(x_low - points[:, :1], points[:, :1] - x_low - self.tile))
        dy = np.maximum(0.0, np.maximum(y_low - points[:, 1:], points[:, 1:] - y_low - self.tile))
        return np.any(dx[:, :, None] ** 2 + dy[:, None, :] ** 2 <= reach**2, axis=0)

    def height_at(self, x, y):
        """Carpet height under the points ``(x, y)`` (m); 0 outside the tiles."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        nx, ny = self.shape
        i = np.floor((x - self.x_range[0]) / self.tile).astype(int)
        j = np.floor((y - self.y_range[0]) / self.tile).astype(int)
        inside = (i >= 0) & (i < nx) & (j >= 0) & (j < ny)
        heights = self.heights()
        return np.where(inside, heights[np.clip(i, 0, nx - 1), np.clip(j, 0, ny - 1)], 0.0)


def add_carpet(plant, carpet, tiles=None, visual=True):
    """Register ``carpet``'s tiles on ``plant``'s world body: their collision geometry, and
    their visual geometry if ``visual`` (only a visualizer reads it).

    ``tiles``: a boolean ``(nx, ny)`` mask of the tiles to register (``None``: all of them), in
    the grid's order either way, so the tiles kept are registered as the whole carpet's are.
    Call before ``plant.Finalize()``; returns the tile heights (nx, ny).

    Raises
    ------
    ValueError
        For a ``tiles`` mask that is not boolean of the carpet's shape.
    """
    heights = carpet.heights()
    if tiles is not None:
        tiles = np.asarray(tiles)
        if tiles.dtype != bool or tiles.shape != heights.shape:
            raise ValueError(f"tiles must be a boolean mask of shape {heights.shape}, got "
                             f"{tiles.dtype} of shape {tiles.shape}")
    properties = ProximityProperties()
    AddContactMaterial(dissipation=carpet.dissipation, point_stiffness=carpet.stiffness,
                       friction=CoulombFriction(carpet.friction, carpet.friction),
                       properties=properties)
    world = plant.world_body()
    x0, y0, size = carpet.x_range[0], carpet.y_range[0], carpet.tile
    for (i, j), top in np.ndenumerate(heights):
        if tiles is not None and not tiles[i, j]:
            continue
        thickness = TILE_DEPTH + top
        pose = RigidTransform([x0 + (i + 0.5) * size, y0 + (j + 0.5) * size,
                               top - thickness / 2])
        shape = Box(size, size, thickness)
        plant.RegisterCollisionGeometry(world, pose, shape, f"tile_{i}_{j}", properties)
        if not visual:
            continue
        shade = 0.55 + 0.35 * (top / carpet.max_height if carpet.max_height else 0.0)
        plant.RegisterVisualGeometry(world, pose, shape, f"tile_{i}_{j}_visual",
                                     np.array([0.25, 0.3, shade, 1.0]))
    # The floor's top sits FLOOR_DROP below the lowest tile top, so a sole sinking into a low
    # tile does not touch the floor under it as well (two contacts for one sphere).
    plant.RegisterCollisionGeometry(world, RigidTransform([0.0, 0.0, -FLOOR_DROP - TILE_DEPTH / 2]),
                                    Box(10.0, 10.0, TILE_DEPTH), "floor", properties)
    return heights
