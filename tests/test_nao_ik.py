"""The analytic NAO leg IK inverts the plant's forward kinematics; unreachable plans raise."""

import numpy as np
import pytest

from smclab.models.plants import make_nao_plant
from smclab.planning.nao.footsteps import GaitTiming
from smclab.planning.nao.ik import LEG_JOINTS, nao_legs_ik
from smclab.planning.nao.walk import WalkParameters, plan_walk


@pytest.fixture(scope="module")
def plant():
    return make_nao_plant()


def _random_targets(rng, count):
    torso = np.column_stack([rng.uniform(-0.03, 0.03, count), rng.uniform(-0.03, 0.03, count),
                             rng.uniform(0.29, 0.32, count)])
    left = torso + np.column_stack([rng.uniform(-0.05, 0.05, count),
                                    rng.uniform(0.02, 0.09, count),
                                    -torso[:, 2] + rng.uniform(0.0, 0.02, count)])
    right = torso + np.column_stack([rng.uniform(-0.05, 0.05, count),
                                     rng.uniform(-0.09, -0.02, count),
                                     -torso[:, 2] + rng.uniform(0.0, 0.02, count)])
    return torso, left, right


def test_ik_inverts_drake_forward_kinematics(plant):
    rng = np.random.default_rng(5)
    torso, left, right = _random_targets(rng, 40)
    q = nao_legs_ik(torso, left, right)
    context = plant.CreateDefaultContext()
    joints = [plant.GetJointByName(name) for name in LEG_JOINTS]
    torso_frame = plant.GetFrameByName("torso")
    for k in range(q.shape[0]):
        for joint, angle in zip(joints, q[k]):
            joint.set_angle(context, angle)
        for sole, target in (("l_sole", left[k]), ("r_sole", right[k])):
            X = plant.CalcRelativeTransform(context, torso_frame, plant.GetFrameByName(sole))
            np.testing.assert_allclose(X.translation(), target - torso[k], atol=1e-9)
            # Sole flat and facing forward: its frame parallel to the (level) torso.
            np.testing.assert_allclose(X.rotation().matrix(), np.eye(3), atol=1e-9)
    assert np.all(q[:, [0, 6]] == 0.0)  # hip yaw-pitch unused when the feet do not turn


def test_ik_out_of_reach_raises():
    with pytest.raises(ValueError, match="out of reach"):
        nao_legs_ik([[0, 0, 0.40]], [[0, 0.05, 0]], [[0, -0.05, 0]])


@pytest.mark.parametrize("scenario,kwargs,culprit", [
    ("straight", {"step_length": 0.2}, "step_length"),
    ("straight", {"step_length": -0.01}, "step_length"),
    ("right", {"side_step": 0.3}, "side_step"),
    ("straight", {"clearance": 0.08}, "clearance"),
    ("straight", {"hip_height": 0.25}, "hip_height"),
    ("straight", {"step_length": float("nan")}, "step_length"),
])
def test_unreachable_walk_parameters_raise_naming_them(scenario, kwargs, culprit):
    with pytest.raises(ValueError, match=culprit):
        plan_walk(scenario, WalkParameters(**kwargs))


def test_plan_beyond_joint_limits_raises_naming_the_parameters():
    # Within each parameter's own bounds, but a fast long stride with a high lift needs a hip
    # pitch beyond the joint limit.
    params = WalkParameters(step_length=0.08, clearance=0.04, hip_height=0.2,
                            timing=GaitTiming(single_support=0.2))
    with pytest.raises(ValueError, match="step_length"):
        plan_walk("straight", params)
