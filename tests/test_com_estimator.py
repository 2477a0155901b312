"""The CoM estimator against the plant's true CoM and CoM rate relative to the support foot."""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from smclab.diagrams import get_robot, run
from smclab.models.terrain import Carpet
from smclab.planning.nao.ik import LEG_JOINTS
from smclab.planning.nao.schedule import smoothed_stance
from smclab.planning.nao.walk import plan_walk
from smclab.systems.com_estimator import GRAVITY, ComEstimator
from smclab.systems.nao_sensors import FSR_POSITIONS

SOLE = np.array([0.0, 0.0, -0.04511])
PERIOD = 0.01
STEP = 2 * np.pi / 4096  # the NAO's 12-bit encoders


@pytest.fixture(scope="module")
def plant():
    return get_robot("nao").kinematics_plant()


def _context(estimator, state, support, fsr=None, t=0.0):
    context = estimator.CreateDefaultContext()
    context.SetTime(t)
    estimator.GetInputPort("state").FixValue(context, state)
    estimator.GetInputPort("support").FixValue(context, support)
    if fsr is not None:
        estimator.GetInputPort("fsr").FixValue(context, fsr)
    return context


def _truth(plant, context, x, share):
    """``c - s`` and its rate by the plant's kinematics, ``s`` the weighted sole points."""
    plant.SetPositionsAndVelocities(context, x)
    points, rates = [], []
    for name in ("l_ankle", "r_ankle"):
        body = plant.GetBodyByName(name)
        pose = plant.EvalBodyPoseInWorld(context, body)
        velocity = plant.EvalBodySpatialVelocityInWorld(context, body)
        lever = pose.rotation().multiply(SOLE)
        points.append(pose.translation() + lever)
        rates.append(velocity.translational() + np.cross(velocity.rotational(), lever))
    com = plant.CalcCenterOfMassPositionInWorld(context)
    vcom = plant.CalcCenterOfMassTranslationalVelocityInWorld(context)
    return (com - share @ np.array(points))[:2], (vcom - share @ np.array(rates))[:2]


def _standing_state(plant, rng):
    walk = plan_walk("stand", duration=1.0)
    context = plant.CreateDefaultContext()
    for name, angle in zip(LEG_JOINTS, walk.initial_positions()):
        plant.GetJointByName(name).set_angle(context, angle)
    plant.SetFreeBodyPose(context, plant.GetBodyByName("torso"), RigidTransform(walk.torso[0]))
    x = plant.GetPositionsAndVelocities(context)
    x[plant.num_positions():] = 0.3 * rng.standard_normal(plant.num_velocities())
    return x


def test_position_and_rate_are_the_kinematics_and_ignore_the_unsensed_base_translation(plant):
    rng = np.random.default_rng(3)
    x = _standing_state(plant, rng)
    nq = plant.num_positions()
    estimator = ComEstimator(plant, com_height=0.26, period=PERIOD)
    share = np.array([0.7, 0.3])
    out = estimator.get_output_port().Eval(_context(estimator, x, 2 * share))
    position, rate = _truth(plant, plant.CreateDefaultContext(), x, share)
    assert out[:2] == pytest.approx(position, abs=1e-12)
    assert out[2:4] == pytest.approx(rate, abs=1e-12)
    assert out[4:] == pytest.approx([0.0, 0.0], abs=0.0)  # no FSRs read
    # The rate is the derivative of the position: a central difference along the motion.
    h = 1e-6
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x)
    qdot = plant.MapVelocityToQDot(context, x[nq:])
    ahead, behind = x.copy(), x.copy()
    ahead[:nq] += h * qdot
    behind[:nq] -= h * qdot
    ahead[:4] /= np.linalg.norm(ahead[:4])
    behind[:4] /= np.linalg.norm(behind[:4])
    numeric = (estimator.get_output_port().Eval(_context(estimator, ahead, share))[:2]
               - estimator.get_output_port().Eval(_context(estimator, behind, share))[:2]) / (2 * h)
    assert out[2:4] == pytest.approx(numeric, abs=1e-6)
    # The base's position and linear velocity (not sensed) cancel.
    moved = x.copy()
    moved[4:7] += [0.3, -0.2, 0.05]
    moved[nq + 3:nq + 6] += [0.5, 0.4, -0.1]
    assert estimator.get_output_port().Eval(_context(estimator, moved, share)) == (
        pytest.approx(out, abs=1e-12))


def test_filter_step_is_the_pendulum_prediction_blended_with_the_kinematic_rate(plant):
    rng = np.random.default_rng(4)
    x = _standing_state(plant, rng)
    blend, height = 0.6, 0.25
    estimator = ComEstimator(plant, com_height=height, period=PERIOD, blend=blend, fsr=True)
    fsr = np.array([4.0, 6.0, 2.0, 3.0, 1.0, 5.0, 7.0, 2.0])
    context = _context(estimator, x, np.array([0.5, 0.5]), fsr)
    first = estimator.get_output_port().Eval(context).copy()
    # The FSRs' CoP, by hand, from each sole's pose.
    plant_context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(plant_context, x)
    cop = np.zeros(2)
    for k, name in enumerate(("l_ankle", "r_ankle")):
        pose = plant.EvalBodyPoseInWorld(plant_context, plant.GetBodyByName(name))
        for force, (px, py) in zip(fsr[4 * k:4 * k + 4], FSR_POSITIONS[name]):
            cop += force * pose.multiply([px, py, SOLE[2]])[:2]
    cop /= fsr.sum()
    com = plant.CalcCenterOfMassPositionInWorld(plant_context)[:2]
    assert first[4:] == pytest.approx(com - cop, abs=1e-12)
    _, rate = _truth(plant, plant_context, x, np.array([0.5, 0.5]))
    assert first[2:4] == pytest.approx((1 - blend) * rate, abs=1e-12)  # no estimate yet
    context.SetDiscreteState(estimator.EvalUniquePeriodicDiscreteUpdate(context))
    second = estimator.get_output_port().Eval(context)
    predicted = first[2:4] + PERIOD * GRAVITY / height * (com - cop)
    assert second[2:4] == pytest.approx(blend * predicted + (1 - blend) * rate, abs=1e-12)


def test_bad_estimator_parameters_are_refused_by_name(plant):
    for kwargs, name in ((dict(com_height=0.0), "com_height"), (dict(period=np.nan), "period"),
                         (dict(blend=1.0), "blend")):
        args = dict(com_height=0.26, period=PERIOD) | kwargs
        with pytest.raises(ValueError, match=name):
            ComEstimator(plant, **args)


def _sensed(plant, q, v_true, previous):
    """The engine's state from the 12-bit encoders (noise off): the legs' angles quantised,
    their rates by differencing over the cycle, the base as the plant's."""
    x = np.concatenate([q, v_true])
    quantised = q.copy()
    nq = plant.num_positions()
    for name in LEG_JOINTS:
        joint = plant.GetJointByName(name)
        source = plant.GetJointByName("LHipYawPitch" if name == "RHipYawPitch" else name)
        value = STEP * np.floor(q[source.position_start()] / STEP + 0.5)
        quantised[joint.position_start()] = value
    x[:nq] = quantised
    if previous is not None:
        for name in LEG_JOINTS:
            joint = plant.GetJointByName(name)
            x[nq + joint.velocity_start()] = (quantised[joint.position_start()]
                                              - previous[joint.position_start()]) / PERIOD
    return x, quantised


def _fsr_for(plant, context, cop, load):
    """Eight FSR forces (minimum norm) summing to ``load`` with their CoP at ``cop``."""
    columns = []
    for name in ("l_ankle", "r_ankle"):
        pose = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(name))
        for px, py in FSR_POSITIONS[name]:
            columns.append(pose.multiply([px, py, SOLE[2]])[:2])
    points = np.array(columns)
    A = np.vstack([np.ones(8), points.T])
    return np.linalg.lstsq(A, load * np.array([1.0, *cop]), rcond=None)[0]


def test_estimate_from_the_encoders_matches_the_plant_on_a_short_walk(plant):
    """A 3 s straight walk (the standing start and four steps), PD, carpet seed 0. Replayed
    through the estimator with the NAO's 12-bit encoders, noise off, against the plant's true
    CoM relative to the support point and its true rate.

    Bounds: a count is 1.53 mrad, so each leg angle reads within 0.77 mrad; the CoM and the
    soles hang on at most the 11 leg joints with levers under 0.3 m, so the position reads
    within 11 x 0.77e-3 x 0.3 = 2.5 mm. The differenced rates are the mean rate over the
    cycle, quantised: the kinematic rate's error is dominated by the count over the cycle
    (0.15 rad/s per joint), its RMS asserted under 30 mm/s. The pendulum blend, fed the true
    CoP, averages that count noise down: its RMS error is asserted below the kinematic one.
    """
    result = run("nao", "pd", plan="straight", duration=3.0, seed=0, progress=False)
    walk = plan_walk("straight", ground_height=Carpet(seed=0).max_height / 2)
    weights = smoothed_stance(walk.times, walk.swing)
    estimators = {blend: ComEstimator(plant, walk.com_height, PERIOD, blend=blend, fsr=True)
                  for blend in (0.0, 0.7)}
    contexts = {blend: e.CreateDefaultContext() for blend, e in estimators.items()}
    truth_context = plant.CreateDefaultContext()
    nq = plant.num_positions()
    previous, errors = None, {blend: [] for blend in estimators}
    position_error = []
    for k, t in enumerate(result.time):
        q, v = result.plant_q[k], result.plant_v[k]
        x, previous = _sensed(plant, q, v, previous)
        w = np.interp(t, walk.times, weights[:, 0]), np.interp(t, walk.times, weights[:, 1])
        share = np.array(w) / max(sum(w), 1e-9)
        position, rate = _truth(plant, truth_context, np.concatenate([q, v]), share)
        plant.SetPositions(truth_context, q)
        fsr = _fsr_for(plant, truth_context, result.cop[k], 50.0)
        for blend, estimator in estimators.items():
            context = contexts[blend]
            context.SetTime(t)
            estimator.GetInputPort("state").FixValue(context, x)
            estimator.GetInputPort("support").FixValue(context, np.array(w))
            estimator.GetInputPort("fsr").FixValue(context, fsr)
            out = estimator.get_output_port().Eval(context)
            # Compared where the support share is steady (its ramps move s itself).
            steady = t > 0.2 and abs(np.interp(t + PERIOD, walk.times, weights[:, 0])
                                     - np.interp(t - PERIOD, walk.times, weights[:, 0])) < 1e-9
            if steady:
                errors[blend].append(out[2:4] - rate)
                if blend == 0.0:
                    position_error.append(out[:2] - position)
            context.SetDiscreteState(estimator.EvalUniquePeriodicDiscreteUpdate(context))
    assert nq == plant.num_positions()
    position_error = np.abs(np.array(position_error))
    rms = {blend: float(np.sqrt(np.mean(np.array(e) ** 2))) for blend, e in errors.items()}
    assert len(position_error) > 150
    assert position_error.max() < 2.5e-3
    assert rms[0.0] < 0.03
    assert rms[0.7] < rms[0.0]
