"""The walking engine on a turning plan: the feet's yaw against the plan's, the gyro in the
torso's heading (Python and C++ alike)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from smclab.diagrams import get_robot
from smclab.planning.nao.balance import AttitudeFeedback, BalanceGains, WalkFeedback
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.schedule import support_share
from smclab.planning.nao.turning import yaw_jacobian
from smclab.planning.nao.walk import plan_walk


@pytest.fixture(scope="module")
def setup():
    return plan_walk("turn_45"), get_robot("nao").kinematics_plant()


def _state(plant, walk, k, extra_yaw=0.0, rate=(0.0, 0.0, 0.0)):
    """The plan's posture at sample ``k``, the torso at the plan's yaw (plus ``extra_yaw``)."""
    context = plant.CreateDefaultContext()
    for name, angle in zip(LEG_JOINTS, np.insert(walk.q[k], 6, walk.q[k, 0])):
        plant.GetJointByName(name).set_angle(context, angle)
    yaw = walk.yaws[k, 0] + extra_yaw
    plant.SetFreeBodyPose(context, plant.GetBodyByName("torso"),
                          RigidTransform(RollPitchYaw(0.0, 0.0, yaw), walk.torso[k]))
    x = plant.GetPositionsAndVelocities(context).copy()
    x[plant.num_positions():plant.num_positions() + 3] = rate
    return x


def _sample(walk, t):
    return int(round(t / (walk.times[1] - walk.times[0])))


def test_feet_at_the_plans_yaw_need_no_heading_correction(setup):
    walk, plant = setup
    feedback = WalkFeedback(walk, BalanceGains(k_yaw=0.5), plant)
    first, second = walk.footsteps.steps[:2]
    t = 0.5 * (first.land_time + second.lift_time)  # both feet down, the V open by 29 deg
    k = _sample(walk, t)
    assert np.degrees(walk.yaws[k, 1] - walk.yaws[k, 2]) == pytest.approx(29.0)
    np.testing.assert_allclose(feedback.correction(walk.times[k], _state(plant, walk, k)), 0.0,
                               atol=1e-12)
    # Turned 2 deg beyond the plan in mid-swing: the swing foot turns back by half of it.
    step = walk.footsteps.steps[5]
    k = _sample(walk, 0.5 * (step.lift_time + step.land_time))
    direction = yaw_jacobian(walk, plant, support_share(walk.times, walk.swing))[k]
    dq = feedback.correction(walk.times[k], _state(plant, walk, k, np.radians(2.0)))
    sign = 1.0 if step.foot == "right" else -1.0  # the stance foot's yaw enters with this sign
    np.testing.assert_allclose(dq, direction * sign * (-0.5 * np.radians(2.0)), rtol=1e-6,
                               atol=1e-12)


def test_the_gyro_is_read_in_the_torsos_heading(setup):
    walk, plant = setup
    names = walk.joint_names
    pitch = [j for j, n in enumerate(names) if n.endswith("AnklePitch")]
    roll = [j for j, n in enumerate(names) if n.endswith("AnkleRoll")]
    gains = BalanceGains(d_ankle=0.05)
    python, cpp = WalkFeedback(walk, gains, plant), AttitudeFeedback(walk, gains, plant)
    context = cpp.CreateDefaultContext()
    k = _sample(walk, 4.0)  # turned by about 120 deg
    heading = walk.yaws[k, 0]
    assert np.degrees(heading) > 100.0
    c, s = np.cos(heading), np.sin(heading)
    for body_rate, moved, still in (((0.2, 0.0), roll, pitch), ((0.0, 0.2), pitch, roll)):
        world = (c * body_rate[0] - s * body_rate[1], s * body_rate[0] + c * body_rate[1], 0.0)
        x = _state(plant, walk, k, rate=world)
        dq = python.correction(walk.times[k], x)
        assert np.max(np.abs(dq[moved])) > 1e-3
        np.testing.assert_allclose(dq[still], 0.0, atol=1e-12)
        context.SetTime(walk.times[k])
        cpp.get_input_port().FixValue(context, x)
        np.testing.assert_allclose(cpp.get_output_port().Eval(context)[:len(names)], dq,
                                   rtol=0, atol=1e-12)
