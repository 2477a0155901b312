"""The NAO's step adjustment: footholds moved by the capture point's error, in reach."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform

from smclab.diagrams import get_robot, make_scenario, run
from smclab.diagrams.resolve import resolve
from smclab.diagrams.robots.nao import NaoOptions
from smclab.diagrams.scenario_files import dump_scenario, scenario_from_text
from smclab.planning.nao.balance import torso_jacobian
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.schedule import smoothed_stance
from smclab.planning.nao.step_adjustment import StepAdjuster, StepAdjustment
from smclab.planning.nao.walk import plan_walk

PERIOD = 0.01


@pytest.fixture(scope="module")
def walk():
    return plan_walk("straight")


def _planned_com_state(walk, k):
    """The plan's CoM and rate relative to its support point, as the estimator gives them."""
    weights = smoothed_stance(walk.times, walk.swing)[k]
    share = weights / weights.sum()
    support = share[0] * walk.left_sole[k, :2] + share[1] * walk.right_sole[k, :2]
    return np.concatenate([walk.com[k, :2] - support, walk.com_velocity[k, :2], [0.0, 0.0]])


def _swing(walk, foot):
    """The first swing of ``foot`` (1 left, 2 right): its first and its touch-down samples."""
    first = int(np.argmax(walk.swing == foot))
    end = first + int(np.argmax(walk.swing[first:] != foot))
    return first, end


def _replay(adjuster, walk, rows, com_state):
    offsets = np.zeros(6)
    for k in rows:
        offsets = adjuster.next_offsets(walk.times[k], com_state(k), offsets)
    return offsets


def test_no_error_beyond_the_dead_band_leaves_the_plan(walk):
    adjuster = StepAdjuster(walk, StepAdjustment(), PERIOD, torso_jacobian(walk))
    offsets = _replay(adjuster, walk, range(walk.times.size),
                      lambda k: _planned_com_state(walk, k))
    assert offsets == pytest.approx(np.zeros(6), abs=0.0)


def test_the_swing_foot_lands_by_the_error_and_the_torso_follows(walk):
    settings = StepAdjustment(gain=0.8, dead_band=0.01, horizon=0.0, follow=0.2)
    adjuster = StepAdjuster(walk, settings, PERIOD, torso_jacobian(walk))
    first, end = _swing(walk, 2)  # the right foot's first swing
    error = np.array([0.03, -0.015])  # capture point ahead and to the right

    def pushed(k):
        state = _planned_com_state(walk, k)
        state[:2] += error
        return state

    # The measured capture point: the adjusted plan's, plus the error.
    offsets = _replay_from(adjuster, walk, np.zeros(6), range(first, end), pushed)
    band = error - np.sign(error) * settings.dead_band
    assert offsets[2:4] == pytest.approx(settings.gain * band, abs=1e-12)  # right foot
    assert offsets[:2] == pytest.approx([0.0, 0.0], abs=0.0)  # stance foot
    # After touch-down, no error left: the left foot's next landing moves by the same
    # offset, and the torso's offset follows the support feet's (time constant `follow`):
    # by the walk's end the whole walk is moved by the adjusted step.
    landed = offsets[2:4].copy()
    _, left_end = _swing(walk, 1)
    offsets = _replay_from(adjuster, walk, offsets, range(end, left_end),
                           lambda k: _planned_com_state(walk, k))
    assert offsets[:2] == pytest.approx(landed, abs=1e-12)
    offsets = _replay_from(adjuster, walk, offsets, range(left_end, walk.times.size),
                           lambda k: _planned_com_state(walk, k))
    assert offsets == pytest.approx(np.tile(landed, 3), abs=1e-9)


def _replay_from(adjuster, walk, offsets, rows, com_state):
    for k in rows:
        # The measured capture point moves with the plan's offsets (the adjusted plan's).
        state = com_state(k).copy()
        weights = smoothed_stance(walk.times, walk.swing)[k]
        share = weights / weights.sum()
        a = offsets.reshape(3, 2)
        state[:2] += a[2] - (share[0] * a[0] + share[1] * a[1])
        offsets = adjuster.next_offsets(walk.times[k], state, offsets)
    return offsets


@pytest.mark.parametrize("error, x, width", [
    ((0.5, 0.0), "reach", None), ((-0.5, 0.0), "-reach", None),
    ((0.0, 0.5), None, "inward"), ((0.0, -0.5), None, "outward")])
def test_landing_is_clipped_to_the_legs_reach_and_clear_of_the_stance_foot(walk, error, x,
                                                                             width):
    settings = StepAdjustment()
    adjuster = StepAdjuster(walk, settings, PERIOD, torso_jacobian(walk))
    first, end = _swing(walk, 2)
    offsets = _replay(adjuster, walk, range(first, end),
                      lambda k: _planned_com_state(walk, k) + np.array([*error, 0, 0, 0, 0]))
    landing = (walk.right_sole[end, :2] + offsets[2:4]) - walk.left_sole[end, :2]
    standing = walk.left_sole[0, 1] - walk.right_sole[0, 1]
    if x == "reach":
        assert landing[0] == pytest.approx(settings.forward_reach, abs=1e-12)
    if x == "-reach":
        assert landing[0] == pytest.approx(-settings.forward_reach, abs=1e-12)
    if width == "inward":  # the right foot moves towards the left one, no closer than this
        assert -landing[1] == pytest.approx(standing - settings.inward, abs=1e-12)
    if width == "outward":
        assert -landing[1] == pytest.approx(standing + settings.outward, abs=1e-12)


def test_joint_correction_moves_the_swing_foot_by_its_offset(walk):
    """The leg's correction ``T (a_torso - a_foot)``, applied to the plan's angles, moves the
    foot relative to the torso by ``a_foot - a_torso``, by forward kinematics, to the
    linearisation's error (second order: under 0.5 mm across for 2 cm)."""
    adjuster = StepAdjuster(walk, StepAdjustment(), PERIOD, torso_jacobian(walk))
    plant = get_robot("nao").kinematics_plant()
    context = plant.CreateDefaultContext()
    k = int(np.mean(_swing(walk, 2)))
    offsets = np.array([0.0, 0.0, 0.02, -0.01, 0.005, 0.0])

    def foot_from_torso(q11):
        plant.SetFreeBodyPose(context, plant.GetBodyByName("torso"), RigidTransform())
        for name, angle in zip(LEG_JOINTS, np.insert(q11, 6, q11[0])):
            plant.GetJointByName(name).set_angle(context, angle)
        return [plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(b)).translation()
                for b in ("l_ankle", "r_ankle")]

    before = foot_from_torso(walk.q[k])
    after = foot_from_torso(walk.q[k] + adjuster.correction(walk.times[k], offsets))
    assert after[1][:2] - before[1][:2] == pytest.approx(offsets[2:4] - offsets[4:6], abs=5e-4)
    assert after[0][:2] - before[0][:2] == pytest.approx(offsets[:2] - offsets[4:6], abs=5e-4)
    # The height moves to second order: a leg of about 0.2 m moved 2.2 cm sideways and
    # forward shortens by about 0.022^2 / (2 x 0.2) = 1.2 mm.
    assert after[1][2] == pytest.approx(before[1][2], abs=1.5e-3)


def test_an_undisturbed_walk_is_unchanged_and_the_option_round_trips():
    plain = run("nao", "pd", plan="straight", duration=2.5, seed=1, progress=False)
    adjusted = run("nao", "pd", plan="straight", duration=2.5, seed=1, progress=False,
                   options={"step_adjustment": StepAdjustment()})
    assert np.array_equal(plain.plant_q, adjusted.plant_q)
    assert NaoOptions().step_adjustment is None
    options = NaoOptions(step_adjustment=StepAdjustment(gain=1.5, dead_band=0.02))
    scenario = make_scenario("nao", "pd", options=options)
    assert scenario_from_text(dump_scenario(scenario)).options == options


@pytest.mark.parametrize("text, match", [
    ("{step_adjustment: {gain: 0}}", "step_adjustment.gain must be > 0"),
    ("{step_adjustment: {dead_band: -1}}", "step_adjustment.dead_band"),
    ("{step_adjustment: {blend: 1.0}}", "step_adjustment.blend must be < 1"),
    ("{step_adjustment: {blend: 0.5}}", "reads the soles' FSRs: set fsr"),
    ("{step_adjustment: {}, feedback_period: null}", "set feedback_period")])
def test_bad_step_adjustment_is_refused_by_name(text, match):
    with pytest.raises(ValueError, match=match):
        resolve(scenario_from_text(f"robot: nao\nlaw: pd\noptions: {text}"))
    assert not math.isnan(StepAdjustment().gain)
