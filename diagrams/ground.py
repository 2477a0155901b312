"""Ground variation for the walkers, as a scenario field: a slope or a rougher carpet.

A :class:`Ground` tilts the exo's floor (``slope``: it rises by ``tan(slope)`` per metre
along +x) or sets the height of the NAO carpet's tallest tile (``roughness``; the tiles'
heights are drawn from the scenario's seed). ``None`` (the default) leaves the robot's
ground: the exo's flat floor at z = 0, the NAO's 3 mm carpet.
"""

import dataclasses
import inspect
import math

__all__ = ["Ground", "check_ground"]

#: The steepest slope (deg) a scenario may ask for.
MAX_SLOPE = 30.0
#: The tallest carpet tile (m) a scenario may ask for (:class:`smclab.models.terrain.Carpet`).
MAX_ROUGHNESS = 0.02


@dataclasses.dataclass
class Ground:
    """The ground a walker walks on.

    Attributes
    ----------
    slope : float
        Planar walkers (the exo): the floor's rise along +x (deg); its height is
        ``x tan(slope)``, negative downhill.
    roughness : float or None
        Walkers on a carpet (the NAO): the tallest tile's top (m), tiles drawn from the
        scenario's seed in ``[0, roughness]``; ``None``: the robot's carpet.
    """

    slope: float = 0.0
    roughness: float | None = None


def _number(value, where):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ValueError(f"{where} must be a finite number, got {value!r}")
    return float(value)


def check_ground(ground, robot):
    """``ground`` (``None`` or a :class:`Ground`) checked for ``robot``: a walker whose
    ``add_plant`` takes a ``ground``; a slope within +-:data:`MAX_SLOPE` deg on a planar one,
    a roughness in ``[0, MAX_ROUGHNESS]`` m on a 3-D one. ``ValueError`` names the field."""
    if ground is None:
        return None
    if not isinstance(ground, Ground):
        raise ValueError(f"ground must be a Ground or null, got {type(ground).__name__}")
    if not robot.is_walker or "ground" not in inspect.signature(robot.add_plant).parameters:
        raise ValueError(f"ground: robot {robot.name!r} has no ground to vary (a walker's)")
    slope = _number(ground.slope, "ground.slope")
    roughness = None if ground.roughness is None else _number(ground.roughness,
                                                              "ground.roughness")
    if abs(slope) > MAX_SLOPE:
        raise ValueError(f"ground.slope must lie in [-{MAX_SLOPE:g}, {MAX_SLOPE:g}] deg, got "
                         f"{slope!r}")
    if slope and not robot.planar:
        raise ValueError(f"ground.slope: robot {robot.name!r} walks on its carpet; the slope "
                         "tilts a planar walker's floor")
    if roughness is not None and robot.planar:
        raise ValueError(f"ground.roughness: robot {robot.name!r} walks on a flat floor; the "
                         "roughness is a carpet's")
    if roughness is not None and not 0 <= roughness <= MAX_ROUGHNESS:
        raise ValueError(f"ground.roughness must lie in [0, {MAX_ROUGHNESS:g}] m, got "
                         f"{roughness!r}")
    return Ground(slope=slope, roughness=roughness)
