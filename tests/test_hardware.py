"""Sensor and actuator models of a scenario, each against a hand computation."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from smclab.diagrams import build_closed_loop, dump_scenario, make_scenario, simulate
from smclab.diagrams.scenario import ActuationDelay, JointNoise, scenario_from_text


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
