"""Walk-quality measures on hand-built NAO results whose answers are known by construction."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from smclab.analysis.walk_quality import TARGETS, meets_targets, torso_roll_pitch, walk_quality
from smclab.diagrams import get_robot
from smclab.diagrams.result import RunResult
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.walk import plan_walk, reference_offset
from smclab.planning.nao.zmp_reference import SOLE_CENTRE

N = 40
DT = 0.01


@pytest.fixture(scope="module")
def standing():
    """The NAO's plant and its standing positions with the soles on z = 0."""
    plant = get_robot("nao").kinematics_plant()
    walk = plan_walk("straight")
    context = plant.CreateDefaultContext()
    for name, angle in zip(LEG_JOINTS, walk.initial_positions()):
        plant.GetJointByName(name).set_angle(context, angle)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("torso"), RigidTransform(walk.torso[0]))
    sole = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("l_sole")).translation()
    assert abs(sole[2]) < 1e-9  # the plan stands on z = 0
    ankles = [plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(f)).translation()
              for f in ("l_ankle", "r_ankle")]
    return plant, plant.GetPositions(context), np.array(ankles)


def _posed(plant, q0, rpy=(0.0, 0.0, 0.0), shift=(0.0, 0.0, 0.0)):
    """``q0`` with the whole robot turned by ``rpy`` about the torso origin, then shifted."""
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q0)
    torso = plant.GetBodyByName("torso")
    X = plant.EvalBodyPoseInWorld(context, torso)
    turned = RigidTransform(RollPitchYaw(*rpy), X.translation() + np.asarray(shift))
    plant.SetFreeBodyPose(context, torso, turned)
    return plant.GetPositions(context)


def _result(plant, rows, stance, cop, zmp_desired, zmp=None):
    n = len(rows)
    zeros = np.zeros((n, 11))
    plant_q = np.array(rows)
    return RunResult(
        time=np.arange(n) * DT, q=zeros, v=zeros, q_desired=zeros, v_desired=zeros,
        control=zeros, disturbance=zeros, joint_names=[f"j{k}" for k in range(11)],
        zmp=np.asarray(zmp_desired if zmp is None else zmp, float), cop=np.asarray(cop, float),
        base_position=plant_q[:, 4:7], plant_q=plant_q,
        plant_v=np.zeros((n, plant.num_velocities())), zmp_desired=np.asarray(zmp_desired),
        stance=np.asarray(stance, float), foot_contacts=4 * np.asarray(stance, float),
        plant_position_names=plant.GetPositionNames(add_model_instance_prefix=False),
        plant_velocity_names=plant.GetVelocityNames(add_model_instance_prefix=False),
        feet=("l_ankle", "r_ankle"), metadata={"setup": "nao"})


def _sole_centre(ankle, foot):
    return ankle[:2] + np.array([SOLE_CENTRE[0], SOLE_CENTRE[1] * (1 if foot == 0 else -1)])


def test_zmp_rms_cop_share_and_reference_offset_by_hand(standing):
    plant, q0, ankles = standing
    stance = np.tile([1.0, 0.0], (N, 1))  # the right foot swings all along
    centre = _sole_centre(ankles[0], 0)
    cop = np.tile(centre, (N, 1))
    # The contact hull's inner edge (left foot) is at y = ankle - 0.033: rows 0-9 sit 5 mm
    # inside it (not the 1 cm asked), rows 10-39 at the centre (39 mm from that edge).
    cop[:10, 1] = ankles[0, 1] - 0.033 + 0.005
    desired = np.tile(centre + [0.0, 0.002], (N, 1))  # 2 mm off the centre line
    zmp = desired + [0.003, 0.004]  # 5 mm from the plan everywhere
    result = _result(plant, [q0] * N, stance, cop, desired, zmp)
    m = walk_quality(result, t_start=0.0)
    assert m["zmp_rms"] == pytest.approx(0.005, abs=1e-12)
    assert m["zmp_rms_single"] == pytest.approx(0.005, abs=1e-12)
    assert np.isnan(m["zmp_rms_double"])  # no double support in this run
    assert m["cop_inside_share"] == pytest.approx(30 / 40)
    assert m["zmp_reference_offset"] == pytest.approx(0.002, abs=1e-9)
    assert not m["fell"] and m["stance_tilt_p95"] == pytest.approx(0.0, abs=1e-9)


def test_tilt_torso_angles_and_heading_drift_by_hand(standing):
    plant, q0, ankles = standing
    roll, pitch = np.radians(1.5), np.radians(-2.5)
    rows = [q0] * 20 + [_posed(plant, q0, rpy=(roll, 0.0, 0.0))] * 10 + \
        [_posed(plant, q0, rpy=(0.0, pitch, 0.0))] * 9 + \
        [_posed(plant, q0, rpy=(0.0, 0.0, 0.1), shift=(0.5, 0.0, 0.0))]
    stance = np.ones((N, 2))
    centre = (ankles[0, :2] + ankles[1, :2]) / 2
    result = _result(plant, rows, stance, np.tile(centre, (N, 1)), np.tile(centre, (N, 1)))
    m = walk_quality(result, t_start=0.0)
    r, p = torso_roll_pitch(np.array(rows))
    assert r[25] == pytest.approx(roll) and p[35] == pytest.approx(pitch)
    assert m["torso_roll_max"] == pytest.approx(roll)
    assert m["torso_pitch_max"] == pytest.approx(abs(pitch))
    # Both feet tilt with the body: 20 of the 80 foot samples at 1.5 deg, 18 at 2.5 deg,
    # 42 level; the 95th percentile lies among the 2.5 deg ones.
    assert m["stance_tilt_p95"] == pytest.approx(abs(pitch), abs=1e-6)
    # 0.1 rad of yaw over the torso's planar travel (0.5 m plus the turn's own shift).
    travel = np.linalg.norm(rows[-1][4:6] - rows[0][4:6])
    assert m["heading_drift"] == pytest.approx(0.1)
    assert m["heading_drift_per_metre"] == pytest.approx(0.1 / travel)
    ok = meets_targets(m)
    assert ok["torso_roll_max"] and ok["torso_pitch_max"] and not ok["heading_drift_per_metre"]
    assert not ok["stance_tilt_p95"]  # 2.5 deg > 2 deg


def test_mid_swing_clearance_and_scuffing_by_hand(standing):
    plant, q0, ankles = standing
    # The right foot swings over rows 10-29 (middle row 19); the body is lifted rigidly, so
    # both soles are 12 mm up at row 19 and 0.5 mm up elsewhere.
    rows = [_posed(plant, q0, shift=(0.0, 0.0, 0.0005))] * N
    rows[19] = _posed(plant, q0, shift=(0.0, 0.0, 0.012))
    stance = np.ones((N, 2))
    stance[10:30, 1] = 0.0
    centre = _sole_centre(ankles[0], 0)
    result = _result(plant, rows, stance, np.tile(centre, (N, 1)), np.tile(centre, (N, 1)))
    m = walk_quality(result, t_start=0.0)
    assert m["swings"] == 1
    assert m["clearance_min"] == pytest.approx(0.012, abs=1e-9)
    assert m["scuff_share"] == 0.0  # near the ground but not sliding
    # Now the sole slides 2 mm per sample at 0.5 mm over rows 10-14 (0.2 m/s), then stays
    # 3 mm up (above the scuff height): 5 of the 20 swing samples scuff.
    for k in range(10, 30):
        lift = 0.0005 if k < 15 else 0.012 if k == 19 else 0.003
        rows[k] = _posed(plant, q0, shift=(0.002 * (min(k, 14) - 9), 0.0, lift))
    result.plant_q = np.array(rows)
    assert walk_quality(result, t_start=0.0)["scuff_share"] == pytest.approx(5 / 20)


def test_targets_read_the_issue_numbers():
    assert TARGETS["zmp_rms"] == (0.02, "max")
    assert TARGETS["cop_inside_share"] == (0.9, "min")
    assert TARGETS["clearance_min"] == (0.01, "min")
    assert np.degrees(TARGETS["stance_tilt_p95"][0]) == pytest.approx(2.0)
    m = {"fell": True, "zmp_rms": float("nan"), "cop_inside_share": 0.95}
    ok = meets_targets(m)
    assert not ok["no_fall"] and not ok["zmp_rms"] and ok["cop_inside_share"]


def test_default_plans_put_the_zmp_reference_on_the_sole_centre_line():
    for scenario in ("straight", "right"):
        assert reference_offset(plan_walk(scenario)) < 1e-9
