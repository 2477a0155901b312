"""Ground variation for the walkers (``ground``): the slope and the carpet, by hand."""

import numpy as np
import pytest

from smclab.diagrams.closed_loop import build_closed_loop
from smclab.diagrams.robots.exo import FEET
from smclab.diagrams.scenario import Ground, make_scenario
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.diagrams.simulate import simulate
from smclab.models.terrain import Carpet, Slope
from smclab.planning.exo.leg_ik import EXO7_LEG


def _distances(loop, points):
    """``{geometry name: signed distance}`` of each point to the plant's geometries, in the
    loop's initial context."""
    plant_context = loop.plant.GetMyContextFromRoot(loop.initial_context())
    query = loop.plant.get_geometry_query_input_port().Eval(plant_context)
    return [{query.inspector().GetName(d.id_G): d.distance
             for d in query.ComputeSignedDistanceToPoint(p)} for p in points]


def test_a_slope_rises_by_tan_per_metre_along_x():
    slope = Slope(5.0)
    a = np.radians(5.0)
    np.testing.assert_allclose(slope.height_at([0.0, 1.0, -2.0], [0.3, 0.0, 1.0]),
                               [0.0, np.tan(a), -2.0 * np.tan(a)], rtol=0, atol=1e-16)
    np.testing.assert_allclose(slope.normal, [-np.sin(a), 0.0, np.cos(a)], rtol=0, atol=1e-16)


@pytest.mark.parametrize("angle", [4.0, -3.0])
def test_the_exo_floor_is_the_sloped_plane_and_the_exo_starts_on_it(angle):
    loop = build_closed_loop(make_scenario("exo", "smc", duration=0.1,
                                           ground=Ground(slope=angle)))
    a = np.radians(angle)
    # A point h above the plane at x lies h cos(a) from it along its normal.
    points = [[x, 0.0, x * np.tan(a) + h] for x, h in ((1.0, 0.2), (-0.5, 0.05), (2.0, 0.0))]
    distances = [d["ground"] for d in _distances(loop, points)]
    np.testing.assert_allclose(distances, [0.2 * np.cos(a), 0.05 * np.cos(a), 0.0],
                               rtol=0, atol=1e-12)
    plant = loop.plant
    plant_context = plant.GetMyContextFromRoot(loop.initial_context())
    gaps = []
    for foot in FEET:
        X = plant.EvalBodyPoseInWorld(plant_context, plant.GetBodyByName(foot))
        for x in (-EXO7_LEG.heel, EXO7_LEG.toe):
            p = X @ np.array([x, 0.0, -EXO7_LEG.ankle_height])
            gaps.append(p[2] - p[0] * np.tan(a))
    assert min(gaps) == pytest.approx(0.0, abs=1e-12)  # the lowest sole point on the plane


def test_the_nao_carpet_has_the_seeded_tiles_of_the_roughness():
    loop = build_closed_loop(make_scenario("nao", "pd", duration=14.0, seed=7,
                                           ground=Ground(roughness=0.012)))
    carpet = Carpet(seed=7, max_height=0.012)
    assert loop.terrain == carpet
    heights = carpet.heights()
    assert 0.009 < heights.max() <= 0.012 and heights.min() >= 0.0
    kept = loop.robot.carpet_tiles("straight", carpet)  # the tiles near the plan's soles
    tiles = [(6, 8), (12, 9), (20, 7), (10, 2)]
    assert kept[6, 8] and kept[12, 9] and kept[20, 7] and not kept[10, 2]
    points = [[carpet.x_range[0] + (i + 0.5) * carpet.tile,
               carpet.y_range[0] + (j + 0.5) * carpet.tile, 0.05] for i, j in tiles]
    for (i, j), d in zip(tiles, _distances(loop, points)):
        if kept[i, j]:
            assert d[f"tile_{i}_{j}"] == pytest.approx(0.05 - heights[i, j], abs=1e-12)
        else:
            assert f"tile_{i}_{j}" not in d


@pytest.mark.parametrize("robot, ground", [("exo", Ground(slope=0.0)),
                                           ("nao", Ground(roughness=None))])
def test_a_ground_at_zero_walks_bitwise_the_default(robot, ground):
    runs = [simulate(build_closed_loop(make_scenario(robot, "pd", duration=0.3, **extra)))
            for extra in ({}, {"ground": ground})]
    for name in ("plant_q", "plant_v", "control", "zmp"):
        assert np.array_equal(getattr(runs[0], name), getattr(runs[1], name), equal_nan=True), name


@pytest.mark.parametrize("text, culprit", [
    ("robot: arm\nground: {slope: 1.0}", "ground: robot 'arm' has no ground"),
    ("robot: nao\nground: {slope: 1.0}", "ground.slope: robot 'nao' walks on its carpet"),
    ("robot: exo\nground: {roughness: 0.01}", "ground.roughness: robot 'exo' walks on a flat"),
    ("robot: exo\nground: {slope: 45.0}", "ground.slope must lie in"),
    ("robot: nao\nground: {roughness: 0.05}", "ground.roughness must lie in"),
    ("robot: exo\nground: {slope: .nan}", "ground.slope must be finite"),
])
def test_bad_grounds_are_refused_naming_the_field(text, culprit):
    with pytest.raises(ValueError, match=culprit):
        build_closed_loop(scenario_from_text(text))
