"""The turning leg IK (yawed soles, the coupled hip yaw-pitch) inverts the plant's forward
kinematics to round-off."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from smclab.models.plants import make_nao_plant
from smclab.planning.nao.ik import LEG_JOINTS, nao_legs_ik
from smclab.planning.nao.ik_turning import coupled_torso_yaw, nao_legs_ik_yawed


@pytest.fixture(scope="module")
def plant():
    return make_nao_plant()


def _targets(rng, count):
    """Torso poses and yawed sole targets a turning walk reaches (soles about 0.29 m below the
    torso, each foot within 0.3 rad of the torso's heading)."""
    torso = np.column_stack([rng.uniform(-0.03, 0.03, (count, 2)), rng.uniform(0.30, 0.31, count)])
    torso_yaw = rng.uniform(-np.pi, np.pi, count)
    yaws = torso_yaw[:, None] + rng.uniform(-0.3, 0.3, (count, 2))
    soles = []
    for sign in (1.0, -1.0):
        local = np.column_stack([rng.uniform(-0.03, 0.03, count),
                                 sign * rng.uniform(0.04, 0.07, count),
                                 rng.uniform(-0.295, -0.28, count)])
        c, s = np.cos(torso_yaw), np.sin(torso_yaw)
        soles.append(torso + np.column_stack([c * local[:, 0] - s * local[:, 1],
                                              s * local[:, 0] + c * local[:, 1], local[:, 2]]))
    return torso, torso_yaw, soles[0], soles[1], yaws[:, 0], yaws[:, 1]


def _check_fk(plant, q, torso, torso_yaw, soles, yaws):
    context = plant.CreateDefaultContext()
    joints = [plant.GetJointByName(name) for name in LEG_JOINTS]
    torso_frame = plant.GetFrameByName("torso")
    for k in range(q.shape[0]):
        for joint, angle in zip(joints, q[k]):
            joint.set_angle(context, angle)
        X_WT = RigidTransform(RotationMatrix.MakeZRotation(torso_yaw[k]), torso[k])
        for name, sole, yaw in zip(("l_sole", "r_sole"), soles, yaws):
            X = X_WT.multiply(plant.CalcRelativeTransform(context, torso_frame,
                                                          plant.GetFrameByName(name)))
            np.testing.assert_allclose(X.translation(), sole[k], atol=1e-12)
            np.testing.assert_allclose(X.rotation().matrix(),
                                       RotationMatrix.MakeZRotation(yaw[k]).matrix(), atol=1e-12)


def test_yawed_ik_inverts_drake_forward_kinematics(plant):
    torso, torso_yaw, left, right, left_yaw, right_yaw = _targets(np.random.default_rng(3), 30)
    q = nao_legs_ik_yawed(torso, left, right, torso_yaw, left_yaw, right_yaw, False)
    _check_fk(plant, q, torso, torso_yaw, (left, right), (left_yaw, right_yaw))
    assert np.max(np.abs(q[:, 0] - q[:, 6])) > 0.05  # each leg its own yaw-pitch here


def test_coupled_torso_yaw_makes_one_hip_yaw_pitch_and_still_reaches(plant):
    torso, torso_yaw, left, right, left_yaw, right_yaw = _targets(np.random.default_rng(4), 30)
    yaw, q = coupled_torso_yaw(torso, left, right, left_yaw, right_yaw, check_limits=False)
    np.testing.assert_allclose(q[:, 0], q[:, 6], atol=1e-12)
    # The soles are where they were asked to be (in world) under the torso at that yaw.
    _check_fk(plant, q, torso, yaw, (left, right), (left_yaw, right_yaw))


def test_unyawed_targets_give_the_five_joint_legs():
    torso = np.array([[0.01, -0.005, 0.305]])
    left, right = np.array([[0.02, 0.05, 0.0]]), np.array([[-0.01, -0.05, 0.0]])
    np.testing.assert_allclose(nao_legs_ik_yawed(torso, left, right, 0.0, 0.0, 0.0),
                               nao_legs_ik(torso, left, right), atol=1e-15)
    # A mirrored pair of targets: the coupled yaw is the feet's mean, the pair equal.
    mirrored_yaw, q = coupled_torso_yaw(torso * [1, 0, 1], [[0.0, 0.05, 0.0]],
                                        [[0.0, -0.05, 0.0]], [0.2], [-0.2])
    assert mirrored_yaw[0] == pytest.approx(0.0, abs=1e-12)


def test_yaw_beyond_the_hip_yaw_pitch_limit_raises_naming_it():
    # Splayed by 2 * 1.3 rad: the hip yaw-pitch (lower limit -1.145 rad) cannot open that far.
    with pytest.raises(ValueError, match="HipYawPitch"):
        coupled_torso_yaw([[0.0, 0.0, 0.305]], [[0.0, 0.05, 0.0]], [[0.0, -0.05, 0.0]],
                          [1.3], [-1.3])
