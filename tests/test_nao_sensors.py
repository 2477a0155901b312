"""The NAO's sensors against the plant's true values, noise off: FSRs, inertial unit, encoders."""

import dataclasses
import math
import types

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator

from smclab.analysis.walk_quality import walk_quality
from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.resolve import resolve
from smclab.diagrams.robots.nao import NaoOptions
from smclab.diagrams.robots.nao_options import SENSED_BALANCE, sensed_options
from smclab.diagrams.robots.nao_sensor_options import Fsr, Imu, check_sensing
from smclab.diagrams.scenario_files import dump_scenario, scenario_from_text
from smclab.diagrams.sensors import EncoderQuantisation
from smclab.models.terrain import Carpet
from smclab.planning.nao.balance import BalanceGains, WalkFeedback, torso_jacobian
from smclab.planning.nao.foot_feedback import measured_support, measured_zmp, support_system
from smclab.planning.nao.walk import WalkParameters, plan_walk
from smclab.systems.ground_reaction import center_of_pressure
from smclab.systems.nao_sensors import FSR_POSITIONS, FSR_RANGE, fsr_cop, fsr_split

SOLE = -0.04511


def test_fsr_split_keeps_force_and_moments_and_is_the_minimum_norm_split():
    for positions in FSR_POSITIONS.values():
        split = fsr_split(positions)
        A = np.vstack([np.ones(4), positions.T])
        for x, y, f in ((0.02, 0.004, 30.0), (0.06, -0.02, 12.0), (-0.025, 0.02, 5.0)):
            forces = split @ np.array([f, x * f, y * f])
            assert A @ forces == pytest.approx([f, x * f, y * f], abs=1e-12)
            assert fsr_cop(forces, positions) == pytest.approx([x, y], abs=1e-12)
            # Minimum norm: orthogonal to the null space of A.
            null = np.linalg.svd(A)[2][-1]
            assert abs(null @ forces) < 1e-9
    assert np.isnan(fsr_cop(np.zeros(4), FSR_POSITIONS["l_ankle"])).all()


@pytest.mark.parametrize("options, match", [
    (dict(fsr=Fsr(std=-1.0)), "fsr.std"), (dict(imu=Imu(gyro_std=math.nan)), "imu.gyro_std"),
    (dict(fsr=Fsr(fsr_range=0.0)), "fsr.fsr_range"),
    (dict(encoders=EncoderQuantisation(counts_per_turn=0)), "encoders.counts_per_turn"),
    (dict(delay=-1), "sensor_delay")])
def test_bad_sensor_options_are_refused_by_name(options, match):
    args = dict(fsr=None, imu=None, encoders=None, delay=0) | options
    with pytest.raises(ValueError, match=match):
        check_sensing(**args)


def _sensed_stand():
    """A stand with every sensor on, noise off and no delay, simulated to 0.5 s."""
    options = NaoOptions(fsr=Fsr(), imu=Imu(), encoders=EncoderQuantisation(4096),
                         sensor_delay=0)
    loop = build_closed_loop(make_scenario("nao", "pd", scenario="stand", duration=0.6,
                                           options=options, seed=0))
    simulator = Simulator(loop.diagram, loop.initial_context())
    simulator.AdvanceTo(0.5)
    return loop, simulator.get_context()


def test_each_sensor_reads_the_plants_true_value_to_its_quantisation():
    loop, root = _sensed_stand()
    plant = loop.plant
    context = plant.GetMyContextFromRoot(root)
    reference = loop.diagram.GetSubsystemByName("reference")
    sensed = reference.GetMyContextFromRoot(root)
    fsr = reference.GetOutputPort("fsr").Eval(sensed)
    imu = reference.GetOutputPort("imu").Eval(sensed)
    estimate = reference.GetOutputPort("engine_state").Eval(sensed)
    # FSRs: per sole, the readings are the split of its contacts' normal force and moments,
    # clamped; a sole whose split lies in range sums to its normal force, and its FSRs' CoP is
    # its contacts' CoP (the friction forces' moment arms of a few mm apart). On the carpet
    # the feet rest on three or four sole spheres, some outside the FSRs' narrower span, so
    # the split of one sole of seed 0 has negative parts that read 0.
    results = plant.get_contact_results_output_port().Eval(context)
    contacts = {foot: ([], []) for foot in FSR_POSITIONS}
    for i in range(results.num_point_pair_contacts()):
        info = results.point_pair_contact_info(i)
        a, b = (plant.get_body(index).name() for index in (info.bodyA_index(),
                                                           info.bodyB_index()))
        foot, force = (b, info.contact_force()) if b in contacts else (a, -info.contact_force())
        contacts[foot][0].append(info.contact_point())
        contacts[foot][1].append(force)
    in_range = 0
    for k, (foot, positions) in enumerate(FSR_POSITIONS.items()):
        reading = fsr[4 * k:4 * k + 4]
        pose = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot))
        R = pose.rotation().matrix()
        local = [(R.T @ (p - pose.translation()))[:2] for p in contacts[foot][0]]
        normal = [R[:, 2] @ f for f in contacts[foot][1]]
        load = np.array([sum(normal), sum(n * p[0] for n, p in zip(normal, local)),
                         sum(n * p[1] for n, p in zip(normal, local))])
        split = fsr_split(positions) @ load
        assert reading == pytest.approx(np.clip(split, 0.0, FSR_RANGE), abs=1e-9)
        if 0 <= split.min() and split.max() <= FSR_RANGE:
            in_range += 1
            assert reading.sum() == pytest.approx(load[0], rel=1e-12)
            # Its contacts' CoP on the sole plane, friction moments counted: the points lie
            # on the plane to the contact's penetration, which bounds the difference.
            points = np.array([R.T @ (p - pose.translation()) - [0, 0, SOLE]
                               for p in contacts[foot][0]])
            forces = np.array([R.T @ f for f in contacts[foot][1]])
            true = center_of_pressure(points, forces)
            bound = np.sum(np.abs(points[:, 2]) * np.linalg.norm(forces[:, :2], axis=1))
            cop = fsr_cop(reading, positions)
            assert np.linalg.norm(cop - true) <= bound / load[0] + 1e-12
            assert bound / load[0] < 2e-4  # 0.2 mm
    assert in_range >= 1
    # Inertial unit: gyro and accelerometer in the torso frame, roll and pitch.
    torso = plant.GetBodyByName("torso")
    R = plant.EvalBodyPoseInWorld(context, torso).rotation()
    velocity = plant.EvalBodySpatialVelocityInWorld(context, torso)
    # The discrete plant's acceleration over its next step (the torso is the floating base).
    acceleration = plant.get_generalized_acceleration_output_port().Eval(context)[3:6]
    gravity = plant.gravity_field().gravity_vector()
    assert imu[:3] == pytest.approx(R.inverse() @ velocity.rotational(), abs=1e-12)
    assert imu[3:6] == pytest.approx(R.inverse() @ (acceleration - gravity),
                                     abs=1e-9)
    rpy = RollPitchYaw(R)
    assert imu[6:] == pytest.approx([rpy.roll_angle(), rpy.pitch_angle()], abs=1e-12)
    # The engine state: joint positions to half a count, attitude and rates exactly.
    x = plant.GetPositionsAndVelocities(context)
    nq = plant.num_positions()
    half_count = math.pi / 4096
    assert np.max(np.abs(estimate[7:nq] - x[7:nq])) <= half_count + 1e-12
    assert np.all(np.abs(np.round(estimate[7:nq] / (2 * half_count)) * 2 * half_count
                         - estimate[7:nq]) < 1e-12)  # on the counts
    sign = np.sign(estimate[0] * x[0])
    assert sign * estimate[:4] == pytest.approx(x[:4] / np.linalg.norm(x[:4]), abs=1e-12)
    assert estimate[4:7] == pytest.approx(x[4:7], abs=0)
    assert estimate[nq:nq + 3] == pytest.approx(x[nq:nq + 3], abs=1e-12)


def test_measured_support_and_zmp_have_their_closed_forms():
    fsr = np.array([5.0, 5.0, 5.0, 5.0, 1.0, 1.0, 0.0, 0.0])
    assert measured_support(fsr, 10.0) == pytest.approx([1.0, 0.2])
    system = support_system(10.0)
    context = system.CreateDefaultContext()
    system.get_input_port().FixValue(context, fsr)
    assert system.get_output_port().Eval(context) == pytest.approx([1.0, 0.2], abs=1e-15)
    # Left sole at (0.1, 0.05) turned by 90 deg, right at (0.1, -0.05) square; each FSR
    # pattern's local CoP from fsr_cop, placed and weighted by hand.
    feet = np.array([[0.1, 0.05, math.pi / 2], [0.1, -0.05, 0.0]])
    left, right = (fsr_cop(fsr[4 * k:4 * k + 4], p) for k, p in enumerate(
        FSR_POSITIONS.values()))
    expected = (20.0 * (feet[0, :2] + [-left[1], left[0]])
                + 2.0 * (feet[1, :2] + right)) / 22.0
    assert measured_zmp(fsr, feet) == pytest.approx(expected, abs=1e-15)
    assert measured_zmp(np.zeros(8), feet) is None


def test_the_cop_term_turns_the_loaded_ankles_towards_the_plans_zmp():
    walk = plan_walk("stand", WalkParameters(), duration=1.0)
    plant = get_robot("nao").kinematics_plant()
    gains = BalanceGains(k_cop_pitch=0.5, k_cop_roll=0.2, support_load=20.0)
    feedback = WalkFeedback(walk, gains, plant)
    context = plant.CreateDefaultContext()
    get_robot("nao").set_initial_state(plant, context, types.SimpleNamespace(source=walk),
                                       Carpet(max_height=0.0))
    x = plant.GetPositionsAndVelocities(context)
    names = list(walk.joint_names)
    loads = np.array([9.0, 9.0, 3.0, 3.0] * 2)  # both soles loaded towards their toes
    feet = np.array([[*walk.left_sole[0, :2], 0.0], [*walk.right_sole[0, :2], 0.0]])
    error = walk.zmp_reference[0, :2] - measured_zmp(loads, feet)
    assert abs(error[0]) > 0.01
    out = feedback.correction(0.0, x, loads)
    for side in "LR":  # each foot carries 24 N > support_load: weight 1, shared 1/2; the
        # measured soles' yaw and place differ from the plan's by round-off of the IK
        assert out[names.index(side + "AnklePitch")] == pytest.approx(
            0.5 * 0.5 * error[0], abs=2e-4)
        assert out[names.index(side + "AnkleRoll")] == pytest.approx(
            -0.5 * 0.2 * error[1], abs=2e-4)
    with pytest.raises(ValueError, match="set fsr"):
        resolve(make_scenario("nao", "pd", options=NaoOptions(balance=gains)))


def test_a_perfect_inertial_unit_without_delay_reads_as_the_plant():
    """With no noise and no delay the engine on the inertial unit walks as the one on the
    plant's state (the attitude reassembled from roll, pitch and heading, to round-off)."""
    runs = [run("nao", "pd", scenario="stand", duration=0.5, seed=2, options=options)
            for options in (NaoOptions(), NaoOptions(imu=Imu(), sensor_delay=0))]
    # Contact amplifies the round-off over the 50 cycles; a frame or sign error would not
    # stay below a microradian.
    assert np.max(np.abs(runs[0].plant_q - runs[1].plant_q)) < 1e-6


def test_the_force_difference_control_shortens_the_overloaded_leg():
    walk = plan_walk("stand", WalkParameters(), duration=1.0)
    plant = get_robot("nao").kinematics_plant()
    feedback = WalkFeedback(walk, BalanceGains(k_force=0.002), plant)
    context = plant.CreateDefaultContext()
    get_robot("nao").set_initial_state(plant, context, types.SimpleNamespace(source=walk),
                                       Carpet(max_height=0.0))
    loads = np.array([4.5] * 4 + [1.5] * 4)  # the left foot carries 3/4 of the weight
    out = feedback.correction(0.0, plant.GetPositionsAndVelocities(context), loads)
    left, right = walk.left_sole[0, :2], walk.right_sole[0, :2]
    wanted = (walk.zmp_reference[0, :2] - right) @ (left - right) / np.sum((left - right) ** 2)
    lengthen = 0.5 * 0.002 * (wanted - 0.75)  # both feet planned down: weight 1
    assert lengthen < -2e-4  # the left leg shortens, the right lengthens
    height = torso_jacobian(walk, axes=(2,))[0, :, 0]
    sign = np.array([1.0 if n.startswith("L") else -1.0 for n in walk.joint_names])
    sign[[k for k, n in enumerate(walk.joint_names) if "HipYawPitch" in n]] = 0.0
    # The measured soles stand where the plan has them, to the IK's round-off.
    assert out == pytest.approx(height * sign * lengthen, abs=1e-6)
    assert np.max(np.abs(out)) > 1e-3


def test_sensor_options_round_trip_through_a_scenario_file_and_bad_ones_are_named():
    options = NaoOptions(fsr=Fsr(std=0.5), imu=Imu(gyro_std=0.01),
                         encoders=EncoderQuantisation(4096), sensor_delay=2)
    scenario = make_scenario("nao", "pd", options=options)
    assert scenario_from_text(dump_scenario(scenario)).options == options
    assert scenario_from_text(dump_scenario(make_scenario("nao", "pd"))).options is None
    with pytest.raises(ValueError, match="fsr.std must be a finite number >= 0"):
        scenario_from_text("robot: nao\noptions: {fsr: {std: -1}}")


def _sensed_walk(options):
    """``(loop, simulator, reference, root context, plant context)`` of a 0.6 s straight PD
    walk on ``options``' sensors, ready to step."""
    loop = build_closed_loop(make_scenario("nao", "pd", scenario="straight", duration=0.6,
                                           options=options, seed=0))
    simulator = Simulator(loop.diagram, loop.initial_context())
    root = simulator.get_context()
    return (loop, simulator, loop.diagram.GetSubsystemByName("reference"), root,
            loop.plant.GetMyContextFromRoot(root))


def test_a_delayed_engine_reads_every_part_of_one_earlier_sample():
    """With ``sensor_delay`` d, the engine's state at tick k is the plant's state after its
    step of tick k - d throughout: the unsensed base position and velocity, the joints and the
    inertial unit's attitude and rates (reassembled, to round-off), never parts of two ticks."""
    delay = 2
    options = NaoOptions(fsr=Fsr(), imu=Imu(), sensor_delay=delay)
    loop, simulator, reference, root, plant_context = _sensed_walk(options)
    read, after_step = [], []
    for k in range(40, 48):
        simulator.AdvanceTo(0.01 * k)  # the tick's read, before the updates of that instant
        read.append(reference.GetOutputPort("engine_state").Eval(
            reference.GetMyContextFromRoot(root)).copy())
        simulator.AdvanceTo(0.01 * k + 1e-3)  # the plant's state after its step of tick k
        after_step.append(loop.plant.GetPositionsAndVelocities(plant_context).copy())
    read, after_step = np.array(read), np.array(after_step)
    nq = loop.plant.num_positions()
    base = [4, 5, 6, nq + 3, nq + 4, nq + 5]  # the position and linear velocity: the plant's
    attitude = [0, 1, 2, 3, nq, nq + 1, nq + 2]  # from the inertial unit
    joints = [loop.plant.GetJointByName(name).position_start() for name in ("LKneePitch",
                                                                            "RAnkleRoll")]
    for lag in range(4):
        error = np.abs(read[lag:] - after_step[:len(after_step) - lag])
        if lag == delay:
            assert np.max(error[:, base + joints]) < 1e-12
            assert np.max(error[:, attitude]) < 1e-4
        else:
            assert np.max(error[:, base + joints]) > 1e-4


def test_with_differenced_encoders_the_base_velocity_is_differenced_too():
    """The engine state's base linear velocity is the backward difference of the base's
    position over the cycle, between the same samples as the encoders' differenced rates."""
    options = NaoOptions(encoders=EncoderQuantisation(4096))
    loop, simulator, reference, root, plant_context = _sensed_walk(options)
    nq = loop.plant.num_positions()
    knee = loop.plant.GetJointByName("LKneePitch")
    step = 2 * math.pi / 4096
    moved = 0.0
    for k in range(40, 44):
        simulator.AdvanceTo(0.01 * k + 1e-3)  # after the plant's step of tick k: the sample
        sample = loop.plant.GetPositionsAndVelocities(plant_context).copy()
        simulator.AdvanceTo(0.01 * (k + 1))
        read = reference.GetOutputPort("engine_state").Eval(reference.GetMyContextFromRoot(root))
        x = loop.plant.GetPositionsAndVelocities(plant_context)
        difference = (x[4:7] - sample[4:7]) / 0.01
        assert read[nq + 3:nq + 6] == pytest.approx(difference, abs=1e-12)
        assert read[4:7] == pytest.approx(x[4:7], abs=1e-15)
        counts = [np.floor(q / step + 0.5) for q in (x[knee.position_start()],
                                                      sample[knee.position_start()])]
        assert read[nq + knee.velocity_start()] == pytest.approx(
            (counts[0] - counts[1]) * step / 0.01, abs=1e-9)
        moved = max(moved, float(np.max(np.abs(difference))))
    assert moved > 1e-3  # the base moves: the check is not 0 = 0


def test_sensed_options_put_the_sensors_in_the_loop_with_the_gains_of_their_delay():
    options = sensed_options(1, NaoOptions(feedback_hold="zero"))
    assert (options.fsr, options.imu, options.encoders) == (
        Fsr(), Imu(), EncoderQuantisation(4096, velocity="difference"))
    assert options.sensor_delay == 1 and options.balance == SENSED_BALANCE[1]
    assert options.feedback_hold == "zero"  # the rest of the options kept
    for delay in (3, True):
        with pytest.raises(ValueError, match=f"no engine gains for sensor_delay {delay!r}"):
            sensed_options(delay)


def test_the_sensed_gains_walk_the_delayed_loop_closer_to_the_plan_than_the_plant_state_gains():
    """At one cycle of delay, the engine's gains for it keep the ZMP nearer the plan than the
    gains of the undelayed loop, in single and in double support (2 s straight, carpet 0)."""
    sensed = sensed_options(1)
    runs = [walk_quality(run("nao", "pd", scenario="straight", duration=2.0, seed=0,
                             options=options), 1.0)
            for options in (sensed, dataclasses.replace(sensed, balance=NaoOptions().balance))]
    assert not (runs[0]["fell"] or runs[1]["fell"])
    for measure in ("zmp_rms_single", "zmp_rms_double"):
        assert runs[0][measure] < runs[1][measure]


def test_the_walk_table_runs_on_the_sensed_options_under_its_yaml(monkeypatch, capsys):
    from smclab.experiments import nao_walk
    seen = []
    monkeypatch.setattr(nao_walk, "quality_rows", lambda *args, **kwargs: seen.append(
        kwargs["options"]) or [])
    monkeypatch.setattr(nao_walk, "quality_table", lambda rows: [])
    nao_walk.main(["--sensed", "1", "--options", "{feedback_hold: zero}"])
    assert seen == [dataclasses.replace(sensed_options(1), feedback_hold="zero")]
    with pytest.raises(SystemExit) as stop:
        nao_walk.main(["--sensed", "3"])
    assert stop.value.code == 2
    assert "no engine gains for sensor_delay 3" in capsys.readouterr().err.splitlines()[-1]
