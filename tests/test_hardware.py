"""Sensor and actuator models of a scenario, each against a hand computation."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams import build_closed_loop, dump_scenario, make_scenario, simulate
from smclab.diagrams.scenario import (
    ActuationDelay,
    EncoderQuantisation,
    JointNoise,
    SensingDelay,
    TorqueNoise,
    TorqueStep,
)
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.diagrams.sensors import add_sensors


def _ticks(loop, ticks):
    """``(law input, law output, plant actuation)`` in the middle of each of ``ticks``."""
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    law = loop.controller.GetMyContextFromRoot(context)
    plant = loop.plant.GetMyContextFromRoot(context)
    period = loop.scenario.period
    seen, command, applied = [], [], []
    for k in range(ticks):
        simulator.AdvanceTo((k + 0.5) * period)
        seen.append(loop.controller.GetInputPort("state").Eval(law).copy())
        command.append(loop.controller.GetOutputPort("control").Eval(law).copy())
        applied.append(loop.plant.get_actuation_input_port().Eval(plant).copy())
    return (np.array(seen), np.array(command), np.array(applied),
            loop.plant.GetPositionsAndVelocities(plant))


def test_joint_noise_adds_seeded_normals_held_over_each_tick():
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.02, seed=3,
                                           sensors=[JointNoise(0.01, 0.1)]))
    seen, _, _, _ = _ticks(loop, 10)
    # What the law reads minus the plant's state, one tick at a time: numpy's generator from
    # [seed, 1, index of the sensor], positions scaled by 0.01, velocities by 0.1.
    normals = np.random.default_rng([3, 1, 0]).standard_normal((10, 6))
    expected = normals * np.r_[[0.01] * 3, [0.1] * 3]
    clean = build_closed_loop(make_scenario("arm", "rise", duration=0.02, seed=3))
    assert "sensor_0" in [s.get_name() for s in loop.diagram.GetSystems()]
    assert "sensor_0" not in [s.get_name() for s in clean.diagram.GetSystems()]
    # The law's input at tick k is sampled at k P; rebuild the plant state there.
    simulator = Simulator(loop.diagram)
    context = simulator.get_mutable_context()
    simulator.Initialize()
    for k in range(10):
        simulator.AdvanceTo(k * loop.scenario.period)
        x = loop.plant.GetPositionsAndVelocities(loop.plant.GetMyContextFromRoot(context))
        law = loop.controller.GetMyContextFromRoot(context)
        np.testing.assert_allclose(loop.controller.GetInputPort("state").Eval(law) - x,
                                   expected[k], rtol=0, atol=1e-15)
    assert seen.shape == (10, 6)


def test_zero_noise_and_no_delay_leave_the_run_bitwise_unchanged():
    base = simulate(build_closed_loop(make_scenario("arm", "rise", duration=0.1)),
                    progress=False)
    quiet = simulate(build_closed_loop(make_scenario(
        "arm", "rise", duration=0.1, sensors=[JointNoise()],
        actuators=[ActuationDelay(0)])), progress=False)
    assert np.array_equal(base.q, quiet.q) and np.array_equal(base.control, quiet.control)


@pytest.mark.parametrize("periods", [1, 2, 3])
def test_actuation_delay_applies_the_command_of_periods_ticks_before(periods):
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.02,
                                           actuators=[ActuationDelay(periods)]))
    _, command, applied, _ = _ticks(loop, 12)
    assert np.all(applied[:periods] == 0.0)
    np.testing.assert_array_equal(applied[periods:], command[:-periods])


def test_models_round_trip_through_a_scenario_file_and_bad_ones_are_named():
    scenario = make_scenario("arm", "rise", sensors=[JointNoise(0.001, 0.02)],
                             actuators=[ActuationDelay(2)])
    back = scenario_from_text(dump_scenario(scenario.replace(
        sensors=[JointNoise(0.001, 0.02), JointNoise(0.0, 0.5)])))
    assert back.sensors == [JointNoise(0.001, 0.02), JointNoise(0.0, 0.5)]
    assert back.actuators == [ActuationDelay(2)]
    assert scenario_from_text("sensors: [!JointNoise {position_std: 0.1}]").sensors == [
        JointNoise(0.1, 0.0)]
    with pytest.raises(ValueError, match=r"scenario.sensors\[0\]: unknown type !Noise"):
        scenario_from_text("sensors: [!Noise {position_std: 0.1}]")
    with pytest.raises(ValueError, match=r"unknown scenario.actuators\[0\] key 'period' "
                                         r"\(did you mean 'periods'\?\)"):
        scenario_from_text("actuators: [{period: 2}]")
    for bad, message in (({"sensors": [JointNoise(-0.1)]}, r"sensors\[0\].position_std must"),
                         ({"actuators": [ActuationDelay(1.5)]}, r"actuators\[0\].periods must"),
                         ({"sensors": [ActuationDelay(1)]}, r"sensors\[0\] must be a JointNoise")):
        with pytest.raises(ValueError, match=message):
            build_closed_loop(make_scenario("arm", "rise", **bad))


def test_body_masses_change_the_plant_and_the_laws_model_alike():
    # The arm stretched out (q = 0): gravity on joint 3 is m3 g lc3, so doubling link3's mass
    # doubles it, in the simulated plant and in the law's nominal model; link1 keeps its own.
    base = build_closed_loop(make_scenario("arm", "smc", duration=0.01))
    heavy = build_closed_loop(make_scenario("arm", "smc", duration=0.01,
                                            masses={"link3": 6.0}))
    contexts = [loop.plant.GetMyContextFromRoot(loop.initial_context()) for loop in (base, heavy)]
    tau = [loop.plant.CalcGravityGeneralizedForces(c) for loop, c in zip((base, heavy), contexts)]
    assert heavy.plant.GetBodyByName("link3").get_mass(contexts[1]) == 6.0
    assert heavy.plant.GetBodyByName("link1").get_mass(contexts[1]) == 1.2
    link3 = base.plant.GetBodyByName("link3")
    lc3 = link3.CalcCenterOfMassInBodyFrame(contexts[0])[0]
    assert tau[0][2] == pytest.approx(-3.0 * 9.81 * lc3, rel=1e-12)
    assert tau[1][2] == pytest.approx(2 * tau[0][2], rel=1e-12)
    rotational = [loop.plant.GetBodyByName("link3").CalcSpatialInertiaInBodyFrame(c)
                  .CalcRotationalInertia().get_moments()
                  for loop, c in zip((base, heavy), contexts)]
    np.testing.assert_allclose(rotational[1], 2 * rotational[0], rtol=1e-12)
    model = heavy.controller.model if hasattr(heavy.controller, "model") else None
    assert model is not None, "the SMC on the arm runs with its nominal model"
    body = model.plant.GetBodyByName("link3")
    assert body.get_mass(model.context) == 6.0
    assert heavy.metadata["scenario_file"].count("link3: 6.0") == 1
    with pytest.raises(ValueError, match="masses: the robot has no body 'link4' "
                                         r"\(did you mean 'link\d'\?\)"):
        build_closed_loop(make_scenario("arm", "rise", masses={"link4": 1.0}))
    with pytest.raises(ValueError, match=r"masses.link3 must be a finite mass > 0"):
        build_closed_loop(make_scenario("arm", "rise", masses={"link3": -1.0}))


def _sampled(sensors, ticks, revolute=None, period=0.01):
    """``(q(kP), what a law ticking at period P reads at tick k)`` for ``sensors`` on a
    known joint state ``x(t) = x0 + rate t``: a ``ZeroOrderHold`` stands in for the law (its
    discrete update reads its input when the law's does) and is read at mid-tick."""
    x0 = np.array([0.3, -1.2, 0.05, 0.4])
    rate = np.array([2.1, 0.37, -1.0, 3.0])
    builder = DiagramBuilder()
    line = PiecewisePolynomial.FirstOrderHold([0.0, 10.0], np.column_stack([x0, x0 + 10 * rate]))
    source = builder.AddSystem(TrajectorySource(line))
    port = add_sensors(builder, source.get_output_port(), sensors, seed=0, period=period,
                       duration=ticks * period, revolute=revolute)
    law = builder.AddSystem(ZeroOrderHold(period, 4))
    builder.Connect(port, law.get_input_port())
    diagram = builder.Build()
    simulator = Simulator(diagram)
    simulator.Initialize()
    read = []
    for k in range(ticks):
        simulator.AdvanceTo((k + 0.5) * period)
        read.append(law.GetMyContextFromRoot(simulator.get_context())
                    .get_discrete_state_vector().CopyToVector())
    times = np.arange(ticks) * period
    return x0 + times[:, None] * rate, np.array(read)


def _quantised(q, counts):
    step = 2 * np.pi / counts
    return np.floor(q / step + 0.5) * step


def test_encoder_rounds_positions_to_counts_and_differences_them_over_the_period():
    x, read = _sampled([EncoderQuantisation(256)], 20)
    quantised = _quantised(x[:, :2], 256)
    np.testing.assert_allclose(read[:, :2], quantised, rtol=0, atol=1e-15)
    assert np.any(read[:, :2] != x[:, :2])
    # The backward difference over P = 0.01 s; zero at the first tick, which has one sample.
    velocity = np.vstack([np.zeros(2), np.diff(quantised, axis=0) / 0.01])
    np.testing.assert_allclose(read[:, 2:], velocity, rtol=1e-12, atol=1e-12)
    assert np.count_nonzero(velocity[:, 0]) > 10 and np.count_nonzero(velocity[:, 1]) < 10


def test_encoder_velocity_low_passed_true_or_of_prismatic_joints():
    cutoff = 5.0
    x, read = _sampled([EncoderQuantisation(256, filter_cutoff=cutoff)], 20)
    gain = 1 - np.exp(-2 * np.pi * cutoff * 0.01)
    difference = np.vstack([np.zeros(2), np.diff(_quantised(x[:, :2], 256), axis=0) / 0.01])
    filtered, w = [], np.zeros(2)
    for d in difference:
        w = w + gain * (d - w)
        filtered.append(w)
    np.testing.assert_allclose(read[:, 2:], filtered, rtol=1e-12, atol=1e-12)
    x, read = _sampled([EncoderQuantisation(1024, velocity="true")], 8)
    np.testing.assert_allclose(read[:, :2], _quantised(x[:, :2], 1024), rtol=0, atol=1e-15)
    np.testing.assert_allclose(read[:, 2:], x[:, 2:], rtol=1e-15)
    # A prismatic joint (the second) passes unchanged, its position and its velocity.
    x, read = _sampled([EncoderQuantisation(16)], 6, revolute=[True, False])
    np.testing.assert_allclose(read[:, 0], _quantised(x[:, 0], 16), rtol=0, atol=1e-15)
    np.testing.assert_allclose(read[:, [1, 3]], x[:, [1, 3]], rtol=1e-15)


@pytest.mark.parametrize("periods", [1, 3])
def test_sensing_delay_reads_the_state_of_periods_ticks_before_and_the_first_one_first(
        periods):
    x, read = _sampled([SensingDelay(periods)], 10)
    assert np.all(x[0] != 0.0)  # so a buffer left at its default zeros would show
    np.testing.assert_allclose(read[:periods + 1], np.repeat(x[:1], periods + 1, axis=0),
                               rtol=1e-15)
    np.testing.assert_allclose(read[periods:], x[:-periods], rtol=1e-15)


def test_sensors_in_the_loop_sample_the_plant_state_the_laws_tick_reads():
    # At mid-tick k the plant holds the state its tick-k update made, which the law's (and
    # the sensors') tick-k updates read: the encoder's last sample is it, quantised; the
    # delay's buffer holds it and the one before (the first one at tick 0).
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.02, sensors=[
        EncoderQuantisation(2 ** 16), SensingDelay(2)]))
    simulator = Simulator(loop.diagram, loop.initial_context())
    context = simulator.get_mutable_context()
    simulator.Initialize()
    systems = {s.get_name(): s for s in loop.diagram.GetSystems()}
    quantised = []
    for k in range(8):
        simulator.AdvanceTo((k + 0.5) * loop.scenario.period)
        x = loop.plant.GetPositionsAndVelocities(loop.plant.GetMyContextFromRoot(context))
        encoder, delay = (systems[name].GetMyContextFromRoot(context)
                          .get_discrete_state_vector().CopyToVector()
                          for name in ("sensor_0", "sensor_1"))
        np.testing.assert_allclose(encoder[:3], _quantised(x[:3], 2 ** 16), rtol=0, atol=1e-15)
        quantised.append(encoder[:3])
        assert encoder[3] == 1.0 and delay[-1] == 1.0
        np.testing.assert_array_equal(delay[:3], quantised[-1])
        np.testing.assert_array_equal(delay[6:9], quantised[max(k - 1, 0)])
    assert len({tuple(q) for q in quantised}) > 4  # the arm moves by several counts


def test_torque_noise_adds_seeded_normals_held_over_each_tick():
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.02, seed=5, actuators=[
        ActuationDelay(0), TorqueNoise(0.5)]))
    _, command, applied, _ = _ticks(loop, 12)
    # numpy's generator from [seed, 2, index of the actuator], times std.
    expected = np.random.default_rng([5, 2, 1]).standard_normal((12, 3)) * 0.5
    np.testing.assert_allclose(applied - command, expected, rtol=0, atol=1e-12)


def test_torque_pulses_add_their_magnitudes_while_on():
    times, durations = [0.0034, 0.0081, 0.0120], [0.002, 0.0101, 0.003]
    magnitudes = np.array([1.0, -2.0, 0.5])
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.03, actuators=[
        TorqueStep(times, durations, magnitudes.tolist())]))
    _, command, applied, _ = _ticks(loop, 25)
    middle = (np.arange(25) + 0.5) * loop.scenario.period
    on = sum(((middle >= t) & (middle < t + d)).astype(float) for t, d in zip(times, durations))
    assert on.max() == 2.0  # the second and third pulses overlap
    np.testing.assert_allclose(applied - command, on[:, None] * magnitudes, rtol=0,
                               atol=1e-12)
    with pytest.raises(ValueError, match=r"actuators\[0\].magnitudes must have one torque per "
                                         r"actuated joint \(3\), got 2"):
        build_closed_loop(make_scenario("arm", "rise", actuators=[
            TorqueStep([0.1], [0.1], [1.0, 2.0])]))


def test_every_model_round_trips_in_one_file_and_bad_values_are_named():
    sensors = [JointNoise(0.001), EncoderQuantisation(4096, filter_cutoff=30.0),
               SensingDelay(2), EncoderQuantisation(1024, velocity="true"), JointNoise(0.0, 0.1)]
    actuators = [TorqueNoise(0.2), ActuationDelay(1),
                 TorqueStep([0.5, 1.0], [0.1, 0.2], [1.0, 0.0, -1.0])]
    text = dump_scenario(make_scenario("arm", "rise", sensors=sensors, actuators=actuators))
    assert "!EncoderQuantisation" in text and "!JointNoise" not in text
    back = scenario_from_text(text)
    assert back.sensors == sensors and back.actuators == actuators
    assert scenario_from_text("sensors: [!SensingDelay {periods: 4}]").sensors == [
        SensingDelay(4)]
    with pytest.raises(ValueError, match=r"unknown scenario.sensors\[1\] key 'count_per_turn' "
                                         r"\(did you mean 'counts_per_turn'\?\)"):
        scenario_from_text("sensors: [{position_std: 0.1}, "
                           "!EncoderQuantisation {count_per_turn: 2}]")
    with pytest.raises(ValueError, match=r"unknown scenario.actuators\[0\] key 'sdt'"):
        scenario_from_text("actuators: [!TorqueNoise {sdt: 2}]")
    bad = [
        ({"sensors": [EncoderQuantisation(0)]}, r"sensors\[0\].counts_per_turn must be"),
        ({"sensors": [EncoderQuantisation(64.5)]}, r"sensors\[0\].counts_per_turn must be"),
        ({"sensors": [EncoderQuantisation(velocity="diff")]}, r"sensors\[0\].velocity must"),
        ({"sensors": [EncoderQuantisation(filter_cutoff=-1.0)]},
         r"sensors\[0\].filter_cutoff must"),
        ({"sensors": [EncoderQuantisation(velocity="true", filter_cutoff=5.0)]},
         r"sensors\[0\].filter_cutoff filters the difference"),
        ({"sensors": [JointNoise(), SensingDelay(-1)]}, r"sensors\[1\].periods must"),
        ({"sensors": [TorqueNoise(0.1)]}, r"sensors\[0\] must be a JointNoise, Encoder"),
        ({"actuators": [TorqueNoise(-0.1)]}, r"actuators\[0\].std must"),
        ({"actuators": [TorqueStep([0.1], [], [1.0, 1.0, 1.0])]},
         r"actuators\[0\].durations must have one value per time"),
        ({"actuators": [TorqueStep([-0.1], [0.1], [1.0] * 3)]}, r"actuators\[0\].times must"),
        ({"actuators": [TorqueStep([0.1], [0.0], [1.0] * 3)]},
         r"actuators\[0\].durations must be > 0"),
        ({"actuators": [SensingDelay(1)]}, r"actuators\[0\] must be an ActuationDelay"),
    ]
    for fields, message in bad:
        with pytest.raises(ValueError, match=message):
            build_closed_loop(make_scenario("arm", "rise", **fields))


def test_every_model_on_runs_and_zero_sized_ones_add_nothing():
    models = {"sensors": [JointNoise(1e-5), EncoderQuantisation(2 ** 16, filter_cutoff=100.0),
                          SensingDelay(1)],
              "actuators": [ActuationDelay(1), TorqueNoise(0.05),
                            TorqueStep([0.02], [0.01], [0.5, 0.5, 0.5])]}
    # The SMC (boundary layer) rides out the two ticks of delay that destabilise RISE here.
    result = simulate(build_closed_loop(make_scenario("arm", "smc", duration=0.05, **models)),
                      progress=False)
    assert np.all(np.isfinite(result.q)) and np.abs(result.v).max() < 50
    quiet = build_closed_loop(make_scenario("arm", "rise", duration=0.05, sensors=[
        SensingDelay(0)], actuators=[TorqueNoise(0.0), TorqueStep()]))
    names = [s.get_name() for s in quiet.diagram.GetSystems()]
    assert not any(n.startswith(("sensor_", "actuator_")) for n in names)
