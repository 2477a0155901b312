"""The NAO carpet's footprint: the tiles within ``carpet_margin`` of the plan's soles (up to
the run's duration), by hand, and a walk on them, without visual geometry, bitwise the walk on
the whole carpet."""

import numpy as np
import pytest
from pydrake.geometry import Role
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, simulate
from smclab.diagrams.robots import register_robot, unregister_robot
from smclab.diagrams.robots.nao import Nao, NaoOptions
from smclab.models.plants import make_nao_plant
from smclab.models.terrain import Carpet
from smclab.planning.nao.step_adjustment import StepAdjustment

CARPET = Carpet(seed=0)
WHOLE = "nao_whole_carpet"


class WholeCarpetNao(Nao):
    """The NAO on every tile of its carpet, drawn."""

    def carpet_margin(self):
        return None

    def add_plant(self, builder, scenario, seed, time_step):
        return super().add_plant(builder, scenario, seed, time_step, visual=True)


def _centre(i, j, carpet=CARPET):
    return [carpet.x_range[0] + (i + 0.5) * carpet.tile,
            carpet.y_range[0] + (j + 0.5) * carpet.tile]


def test_tiles_near_a_point_are_those_within_reach_of_it():
    t = CARPET.tile
    # At a tile's centre: reach 0 holds that tile; 0.05 m (over the diagonal neighbours'
    # sqrt(2) t / 2 = 0.042 m, under the next ring's 1.5 t = 0.09 m) the 3 x 3 block round it.
    for reach, block in ((0.0, (slice(5, 6), slice(7, 8))), (0.05, (slice(4, 7), slice(6, 9)))):
        expected = np.zeros(CARPET.shape, dtype=bool)
        expected[block] = True
        np.testing.assert_array_equal(CARPET.tiles_near([_centre(5, 7)], reach), expected)
    # At the corner four tiles share, reach 1 um short of a tile holds those four and no
    # more; two points give the union of their tiles.
    corner = [CARPET.x_range[0] + 3 * t, CARPET.y_range[0] + 2 * t]
    near = CARPET.tiles_near([corner], t - 1e-6)
    assert np.argwhere(near).tolist() == [[2, 1], [2, 2], [3, 1], [3, 2]]
    both = CARPET.tiles_near([corner, _centre(20, 15)], 1e-9)
    assert np.argwhere(both).tolist() == [[2, 1], [2, 2], [3, 1], [3, 2], [20, 15]]


@pytest.mark.parametrize("points, reach, match", [
    ([[0.0, 0.0, 0.0]], 0.1, "points must be a finite"), ([[np.nan, 0.0]], 0.1, "points"),
    ([[0.0, 0.0]], -0.1, "reach must be"), ([[0.0, 0.0]], np.inf, "reach must be")])
def test_tiles_near_refuses_bad_input_by_name(points, reach, match):
    with pytest.raises(ValueError, match=match):
        CARPET.tiles_near(points, reach)


def test_the_plant_registers_the_masked_tiles_and_the_floor():
    mask = np.zeros(CARPET.shape, dtype=bool)
    mask[[0, 3, 24], [0, 9, 16]] = True
    builder = DiagramBuilder()
    plant = make_nao_plant(builder, 1e-3, CARPET, carpet_tiles=mask)
    inspector = builder.GetSubsystemByName("scene_graph").model_inspector()
    world = plant.GetBodyFrameIdOrThrow(plant.world_body().index())
    names = {inspector.GetName(g) for g in inspector.GetGeometries(world, Role.kProximity)}
    assert names == {"tile_0_0", "tile_3_9", "tile_24_16", "floor"}
    with pytest.raises(ValueError, match=r"tiles must be a boolean mask of shape \(25, 17\)"):
        make_nao_plant(DiagramBuilder(), 1e-3, CARPET, carpet_tiles=mask[:, :5])


def test_the_nao_carpet_holds_the_tiles_near_the_plan_s_soles():
    nao = get_robot("nao")
    assert nao.carpet_margin() == nao.data.carpet_margin == 0.1
    walk = nao._walk("right", CARPET.max_height)[0]
    soles = np.vstack([walk.left_sole[:, :2], walk.right_sole[:, :2]])
    # The corner spheres' farthest point from the sole origin: (0.10, 0.045) m plus 5 mm.
    reach = np.hypot(0.10, 0.045) + 0.005 + 0.1
    mask = nao.carpet_tiles("right", CARPET)
    np.testing.assert_array_equal(mask, CARPET.tiles_near(soles, reach))
    assert 0 < mask.sum() < mask.size
    # Step adjustment lands the feet off the plan: every tile.
    adjusted = nao.with_options(NaoOptions(feedback_period=0.01,
                                           step_adjustment=StepAdjustment()))
    assert adjusted.carpet_margin() is None and adjusted.carpet_tiles("right", CARPET) is None


def test_a_run_s_carpet_holds_the_tiles_its_duration_reaches_without_visuals():
    nao = get_robot("nao")
    walk = nao._walk("right", CARPET.max_height)[0]
    reach = np.hypot(0.10, 0.045) + 0.005 + 0.1
    rows = np.flatnonzero(walk.times > 1.5)[0] + 1  # through the first sample after 1.5 s
    soles = np.vstack([walk.left_sole[:rows, :2], walk.right_sole[:rows, :2]])
    short = nao.carpet_tiles("right", CARPET, 1.5)
    np.testing.assert_array_equal(short, CARPET.tiles_near(soles, reach))
    whole_plan = nao.carpet_tiles("right", CARPET)
    assert short.sum() < whole_plan.sum() and not np.any(short & ~whole_plan)
    np.testing.assert_array_equal(nao.carpet_tiles("right", CARPET, 1e3), whole_plan)
    with pytest.raises(ValueError, match="duration must be finite and > 0 s"):
        nao.carpet_tiles("right", CARPET, 0.0)
    # A run without a live view registers the tiles it reaches, with no visual geometry;
    # add_plant's default (a replay's) draws them.
    loop = build_closed_loop(make_scenario("nao", "pd", plan="right", duration=1.5))
    world = loop.plant.GetBodyFrameIdOrThrow(loop.plant.world_body().index())
    inspector = loop.diagram.GetSubsystemByName("scene_graph").model_inspector()
    assert len(inspector.GetGeometries(world, Role.kProximity)) == short.sum() + 1  # + floor
    assert inspector.GetGeometries(world, Role.kIllustration) == []
    builder = DiagramBuilder()
    nao.add_plant(builder, "right", 0, 1e-3, duration=1.5)
    inspector = builder.GetSubsystemByName("scene_graph").model_inspector()
    assert len(inspector.GetGeometries(world, Role.kIllustration)) == short.sum()
    with pytest.raises(ValueError, match="carpet_visual must be True or False"):
        make_nao_plant(DiagramBuilder(), 1e-3, CARPET, carpet_visual=1)


@pytest.mark.parametrize("plan, seed", [("right", 2)])
def test_a_walk_on_the_footprint_is_bitwise_the_walk_on_the_whole_carpet(plan, seed):
    register_robot(WHOLE, WholeCarpetNao)
    try:
        runs = [simulate(build_closed_loop(make_scenario(robot, "pd", plan=plan, seed=seed,
                                                         duration=1.5)), progress=False)
                for robot in ("nao", WHOLE)]
    finally:
        unregister_robot(WHOLE)
    assert runs[0].metadata["carpet"]["margin"] == 0.1
    assert runs[1].metadata["carpet"]["margin"] is None
    for name in ("plant_q", "plant_v", "control", "zmp", "cop", "foot_contacts"):
        assert np.array_equal(getattr(runs[0], name), getattr(runs[1], name), equal_nan=True), name
