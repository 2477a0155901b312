"""The NAO's walk-quality figures: the support polygons they draw, the ZMP's inside/outside in
them, and the CoP in the sole frame, against hand computations."""

import types

import numpy as np
import pytest

from smclab.analysis.nao_figures import (
    feet_at,
    phase_polygon,
    sole_frame,
    step_groups,
    support_phases,
    zmp_support_figure,
)
from smclab.diagrams import get_robot
from smclab.planning.nao.footsteps import FootstepPlan, GaitTiming, Step
from smclab.systems.support import stability_margin, support_polygon

NAO = get_robot("nao")
# The soles' contact hulls in the ankle frames (nao_v5.urdf's sole spheres): left x -0.05..0.10,
# y -0.033..0.045; right mirrored, y -0.045..0.033.
CORNERS = {"left": NAO.sole_corners["l_ankle"], "right": NAO.sole_corners["r_ankle"]}
# One step: the right foot from (0, -0.05) to (0.035, -0.05), swinging 1.0-1.36 s.
PLAN = FootstepPlan((0.0, 0.05), (0.0, -0.05),
                    (Step("right", (0.0, -0.05), (0.035, -0.05), 1.0, 1.36),), GaitTiming())


def test_the_double_support_polygon_of_two_known_footsteps_is_the_hand_computed_hull():
    feet = feet_at(PLAN, 1.4)  # the right foot has landed
    np.testing.assert_array_equal(feet["right"], [0.035, -0.05])
    np.testing.assert_array_equal(feet_at(PLAN, 1.2)["right"], [0.0, -0.05])
    hull = phase_polygon(feet, ("left", "right"), CORNERS)
    # Left sole: x -0.05..0.10, y 0.017..0.095; right: x -0.015..0.135, y -0.095..-0.017. The
    # inner corners (0.10, 0.017) and (-0.015, -0.017) lie inside the hull; counter-clockwise
    # from the lowest x:
    expected = [(-0.05, 0.017), (-0.015, -0.095), (0.135, -0.095), (0.135, -0.017),
                (0.10, 0.095), (-0.05, 0.095)]
    np.testing.assert_allclose(hull, expected, atol=1e-15)
    single = phase_polygon(feet, ("left",), CORNERS)
    np.testing.assert_allclose(single, [(-0.05, 0.017), (0.10, 0.017), (0.10, 0.095),
                                        (-0.05, 0.095)], atol=1e-15)


def test_the_phases_and_steps_follow_the_planned_stance():
    stance = np.array([[1, 1], [1, 1], [1, 0], [1, 0], [1, 1], [0, 1], [1, 1]])
    phases = support_phases(stance)
    assert phases == [(0, 1, ("left", "right")), (2, 3, ("left",)), (4, 4, ("left", "right")),
                      (5, 5, ("right",)), (6, 6, ("left", "right"))]
    assert [[p[0] for p in g] for g in step_groups(phases)] == [[0], [2, 4], [5, 6]]


def _walk(zmp):
    """A fabricated run of :data:`PLAN` sampled at 0.0, 0.5, 1.1, 1.2, 1.4 s: double support,
    the right foot's swing, double support on the landed foot; ``zmp`` (5, 2)."""
    time = np.array([0.0, 0.5, 1.1, 1.2, 1.4])
    stance = np.array([[1, 1], [1, 1], [1, 0], [1, 0], [1, 1]], float)
    return types.SimpleNamespace(
        time=time, stance=stance, zmp=np.asarray(zmp, float),
        zmp_desired=np.zeros((5, 2)), feet=("l_ankle", "r_ankle"), fell=False, fall_time=np.inf,
        metadata={"setup": "nao", "scenario_file": "", "controller": "pd",
                  "scenario": "straight"})


def test_the_drawn_polygons_and_the_zmp_margins_are_the_measures(tmp_path):
    # In single support on the left sole: (0.02, 0.05) is 0.033 m inside (its edge y = 0.017),
    # (0.02, 0.0) 0.017 m outside; in the last double support (0.05, 0.0) lies inside the hull.
    zmp = [[0.0, 0.0], [0.02, 0.0], [0.02, 0.05], [0.02, 0.0], [0.05, 0.0]]
    path, drawn = zmp_support_figure(_walk(zmp), tmp_path / "zmp.png", footsteps=PLAN)
    assert path.is_file() and len(drawn) == 2  # the start, and step 1 with its double support
    (start,), (start_margin,) = drawn[0]
    (single, double), (single_margin, double_margin) = drawn[1]
    np.testing.assert_allclose(single, phase_polygon(feet_at(PLAN, 1.15), ("left",), CORNERS))
    np.testing.assert_allclose(double, phase_polygon(feet_at(PLAN, 1.4), ("left", "right"),
                                                     CORNERS))
    np.testing.assert_allclose(single_margin, [0.033, -0.017], atol=1e-12)
    # walk_quality's measure: the margin in the hull of the sole's corners.
    left = support_polygon(CORNERS["left"][:, :2] + [0.0, 0.05])
    np.testing.assert_allclose(single_margin, [stability_margin(z, left) for z in zmp[2:4]])
    assert double_margin[0] > 0 and start_margin[0] > 0
    # The start's hull: x -0.05..0.10, y -0.095..0.095; (0, 0) is 0.05 m from its heel edge.
    assert start_margin[0] == pytest.approx(0.05)


def test_the_cop_in_the_sole_frame_is_the_hand_computed_transform():
    # A foot at (1, 2) turned by 30 deg, tilted 2 deg about its own x: the heading alone counts.
    yaw, tilt = np.radians(30.0), np.radians(2.0)
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    Rx = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(tilt), -np.sin(tilt)],
                   [0.0, np.sin(tilt), np.cos(tilt)]])
    rotation = np.array([Rz @ Rx, Rz])
    position = np.array([[1.0, 2.0, 0.05], [1.0, 2.0, 0.0]])
    points = np.array([[1.1, 2.0], [1.0 + 0.1 * c, 2.0 + 0.1 * s]])
    # (0.1, 0) in the world is 0.1 cos 30 ahead and 0.1 sin 30 to the right of the turned
    # foot; a point 0.1 m along its heading is 0.1 m ahead.
    np.testing.assert_allclose(sole_frame(points, rotation, position),
                               [[0.1 * c, -0.1 * s], [0.1, 0.0]], atol=1e-15)
