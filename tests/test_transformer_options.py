"""The NAO's ``transformer`` option: the ramped command and the law's torque clamp behind the
servo (``diagrams/transmission.py``)."""

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.robots.nao import NaoOptions
from smclab.diagrams.transmission import TransformerOptions, hold_clamp
from smclab.systems.actuators import PdServo, TorqueToPositionTransformer


def _tde_loop(transformer):
    return build_closed_loop(make_scenario("nao", "tde", duration=0.1, backend="python",
                                           options=NaoOptions(transformer=transformer)))


def test_the_default_clamps_at_the_effort_limits_without_the_ramp():
    loop = _tde_loop(TransformerOptions())
    limits = get_robot("nao").effort_limits(loop.plant)
    np.testing.assert_array_equal(loop.controller.effort_limits, limits)
    assert loop.diagram.GetSubsystemByName("torque_to_position").hold_period is None


def test_the_hold_clamp_reaches_the_law_with_the_ramp_on():
    loop = _tde_loop(TransformerOptions("hold", ramp=True))
    nao, plant = get_robot("nao"), loop.plant
    transformer = loop.diagram.GetSubsystemByName("torque_to_position")
    assert transformer.hold_period == nao.period
    assert transformer.plant_step == plant.time_step()
    context = plant.CreateDefaultContext()
    nao.set_initial_state(plant, context, loop.plan, loop.terrain)
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    inertia = np.diag(plant.CalcMassMatrix(context))[[j.velocity_start() for j in joints]]
    s = nao.period - plant.time_step()
    by_hand = nao.effort_limits(plant) * (1 + (transformer.kp * s ** 2 / 2
                                               + transformer.kd * s) / inertia)
    np.testing.assert_allclose(loop.controller.effort_limits, by_hand, rtol=1e-12)


def test_no_law_clamp_leaves_the_servo_as_the_only_limit():
    loop = _tde_loop(TransformerOptions("none", ramp=True))
    assert np.all(np.isinf(loop.controller.effort_limits))


@pytest.mark.parametrize("data, culprit", [
    ({"law_clamp": "servo"}, "transformer.law_clamp"),
    ({"law_clamp": "hold"}, "transformer.ramp: true"),
])
def test_bad_transformer_options_are_refused_by_name(data, culprit):
    with pytest.raises(ValueError, match=culprit):
        get_robot("nao").read_options({"transformer": data})


def test_at_the_hold_clamp_the_servo_leaves_its_limit_at_the_cycles_last_step():
    # A free joint behind the ramped transformer, the servo at its limit from the sample on:
    # it moves at tau_max / J, and the servo's unclamped torque falls to tau_max at s.
    kp, kd, limit, inertia, period, step = 300.0, 1.5, 3.02, 0.004, 0.01, 0.001
    clamp = hold_clamp([limit], [inertia], [kp], [kd], period, step)[0]
    servo = PdServo(kp, kd, [limit])
    transformer = TorqueToPositionTransformer(kp, kd, 1, hold_period=period, plant_step=step)
    q0, v0, a = 0.2, 1.5, limit / inertia

    def unclamped(s):
        command = transformer.position_command([clamp], [q0], [v0], elapsed=s)
        return kp * (command[0] - (q0 + v0 * s + a * s * s / 2)) - kd * (v0 + a * s)

    s = period - step
    assert unclamped(s) == pytest.approx(limit, rel=1e-12)
    assert unclamped(s / 2) > limit
    assert servo.torque(transformer.position_command([clamp], [q0], [v0], 0.0), [q0],
                        [v0])[0] == limit


def test_the_pd_walk_is_the_servo_alone_whatever_the_transformer():
    plain = run("nao", "pd", scenario="straight", seed=0, duration=0.5, progress=False)
    other = run("nao", "pd", scenario="straight", seed=0, duration=0.5, progress=False,
                options=NaoOptions(transformer=TransformerOptions("hold", ramp=True)))
    np.testing.assert_array_equal(plain.plant_q, other.plant_q)


def test_the_ramp_changes_the_tde_walk_and_the_default_keeps_it():
    plain = run("nao", "tde", scenario="straight", seed=0, duration=0.5, progress=False)
    default = run("nao", "tde", scenario="straight", seed=0, duration=0.5, progress=False,
                  options=NaoOptions(transformer=TransformerOptions()))
    ramped = run("nao", "tde", scenario="straight", seed=0, duration=0.5, progress=False,
                 options=NaoOptions(transformer=TransformerOptions(ramp=True)))
    np.testing.assert_array_equal(plain.plant_q, default.plant_q)
    assert not np.array_equal(plain.plant_q, ramped.plant_q)
    assert not ramped.fell


def test_transformer_walks_measures_each_law_as_a_plain_run():
    from smclab.analysis.metrics import chattering_index, mrse
    from smclab.experiments.nao_tde_limits import TRANSIENT, transformer_walks

    [row] = transformer_walks(TransformerOptions(), ["pd"], plans=("straight",), duration=1.5)
    plain = run("nao", "pd", scenario="straight", seed=0, duration=1.5, progress=False)
    assert row == {"law": "pd", "plan": "straight", "fall_time": None,
                   "mrse": mrse(plain, TRANSIENT), "chattering": chattering_index(plain, TRANSIENT)}
