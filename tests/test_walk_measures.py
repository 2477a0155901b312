"""Walker measures on a hand-built exo RunResult: margins and the flat-foot share by hand."""

import numpy as np
import pytest

from smclab.analysis.walk import (
    cop_in_sole_share,
    steps,
    touchdowns,
    walk_measures,
    zmp_margin,
)
from smclab.diagrams import get_robot
from smclab.diagrams.result import RunResult
from smclab.diagrams.robots.exo import walk_plan
from smclab.planning.exo.leg_ik import EXO7_LEG


@pytest.fixture(scope="module")
def standing():
    exo = get_robot("exo")
    plant = exo.kinematics_plant()
    q0 = walk_plan(2.0).initial_positions()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    ankle = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("left_foot"))
    heel = (ankle @ np.array([-EXO7_LEG.heel, 0.0, -EXO7_LEG.ankle_height]))[0]
    toe = (ankle @ np.array([EXO7_LEG.toe, 0.0, -EXO7_LEG.ankle_height]))[0]
    return plant, q0, heel, toe


def _result(plant, q, contacts, cop):
    n = len(contacts)
    names = plant.GetPositionNames(add_model_instance_prefix=False)
    zeros = np.zeros((n, 6))
    return RunResult(time=np.arange(n) * 1e-3, q=zeros, v=zeros, q_desired=zeros,
                     v_desired=zeros, control=zeros, disturbance=zeros,
                     joint_names=[f"j{k}" for k in range(6)], zmp=np.asarray(cop, float),
                     cop=np.asarray(cop, float), base_position=np.zeros((n, 3)),
                     plant_q=np.tile(q, (n, 1)), plant_v=np.zeros((n, 9)),
                     plant_position_names=names,
                     plant_velocity_names=plant.GetVelocityNames(add_model_instance_prefix=False),
                     foot_contacts=np.asarray(contacts, float), feet=("left_foot", "right_foot"),
                     metadata={"setup": "exo"})


def test_margins_and_flat_share_by_hand(standing):
    plant, q0, heel, toe = standing
    middle = 0.5 * (heel + toe)
    result = _result(plant, q0, [[2, 0], [1, 0], [2, 0], [0, 0]],
                     [[middle, 0.09], [heel, 0.09], [toe + 0.01, 0.09], [np.nan, np.nan]])
    margin = zmp_margin(result)
    np.testing.assert_allclose(margin[:3], [0.5 * (toe - heel), 0.0, -0.01], atol=1e-12)
    assert np.isnan(margin[3])  # nothing on the ground
    # Single support in rows 0-2; only row 0's CoP is inside (row 1 sits on the heel's edge).
    assert cop_in_sole_share(result) == pytest.approx(1 / 3)


def test_steps_count_touchdowns_away_from_the_last_foothold(standing):
    plant, q0, _, _ = standing
    moved = q0.copy()
    moved[0] += 0.2  # the whole body, so both feet, 0.2 m forward
    rows = [q0, q0, moved, moved, moved]
    result = _result(plant, q0, [[2, 2], [0, 2], [2, 2], [2, 0], [2, 2]], np.zeros((5, 2)))
    result.plant_q = np.array(rows)
    assert [(foot, round(t, 4)) for t, foot, _ in touchdowns(result)] == [
        ("left_foot", 0.002), ("right_foot", 0.004)]
    # The left foot re-lands 0.2 m ahead (a step at min_step 0.15), the right one too.
    assert steps(result) == 2
    assert steps(result, min_step=0.25) == 0


def test_margin_skips_samples_under_the_normal_force_threshold(standing):
    plant, q0, heel, toe = standing
    weight = 9.81 * plant.CalcTotalMass(plant.CreateDefaultContext())
    middle = 0.5 * (heel + toe)
    # Row 0: a start's first sample (no force yet, ZMP far behind the heel); row 1 exactly at
    # 5 % of the weight; row 2 just under it; row 3 the full weight.
    result = _result(plant, q0, [[1, 0], [2, 0], [2, 0], [2, 0]],
                     [[heel - 0.12, 0.09], [middle, 0.09], [toe + 0.5, 0.09], [toe, 0.09]])
    result.normal_force = np.array([[0.0], [0.05 * weight], [0.05 * weight - 1e-6], [weight]])
    every = zmp_margin(result)
    np.testing.assert_allclose(every, [-0.12, 0.5 * (toe - heel), -0.5, 0.0], atol=1e-12)
    defined = zmp_margin(result, min_normal=0.05)
    assert np.isnan(defined[0]) and np.isnan(defined[2])
    np.testing.assert_allclose(defined[[1, 3]], every[[1, 3]], atol=0)
    measures = walk_measures(result, every=1, min_normal=0.05)
    assert measures["zmp_margin_min"] == pytest.approx(0.0, abs=1e-12)
    assert measures["zmp_outside_share"] == 0.0
    with pytest.raises(ValueError, match="min_normal must be >= 0"):
        zmp_margin(result, min_normal=-0.1)
    result.normal_force = None
    with pytest.raises(ValueError, match="normal_force"):
        zmp_margin(result, min_normal=0.05)
