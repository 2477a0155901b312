"""Coulomb joint friction on the plant (``joint_friction``): the torque it applies, by hand."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams.closed_loop import build_closed_loop
from smclab.diagrams.model_error import JointFriction, add_joint_friction, friction_torque
from smclab.diagrams.scenario import make_scenario
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.models.plants import make_arm_plant

FRICTION = JointFriction(torque=[1.0, 2.0, 3.0], speed=0.1)
V = np.array([0.05, -0.2, 0.0])
#: -torque tanh(v / speed), by hand: -1 tanh(0.5), -2 tanh(-2), -3 tanh(0).
CLOSED_FORM = np.array([-np.tanh(0.5), 2.0 * np.tanh(2.0), 0.0])


def test_the_friction_torque_is_the_smoothed_coulomb_closed_form():
    np.testing.assert_allclose(friction_torque(FRICTION, V), CLOSED_FORM, rtol=0, atol=1e-15)
    one = friction_torque(JointFriction(torque=[2.0], speed=0.5), [1e3, -1e3])
    np.testing.assert_allclose(one, [-2.0, 2.0], rtol=0, atol=1e-15)  # sliding: -F sgn(v)


def test_the_plant_accelerates_by_the_friction_torque_through_its_mass_matrix():
    fields = {"disturbance": None, "plant_time_step": 0.0, "duration": 1.0}
    rough = build_closed_loop(make_scenario("arm", "pd", joint_friction=FRICTION, **fields))
    plain = build_closed_loop(make_scenario("arm", "pd", **fields))
    derivatives = []
    for loop in (rough, plain):
        context = loop.initial_context()
        plant_context = loop.plant.GetMyMutableContextFromRoot(context)
        loop.plant.SetVelocities(plant_context, V)
        derivatives.append(loop.plant.EvalTimeDerivatives(plant_context).CopyToVector()[3:])
        mass = loop.plant.CalcMassMatrix(plant_context)
    np.testing.assert_allclose(mass @ (derivatives[0] - derivatives[1]), CLOSED_FORM,
                               rtol=0, atol=1e-12)
    names = [s.get_name() for s in rough.diagram.GetSystems()]
    assert "joint_friction" in names
    assert "joint_friction" not in [s.get_name() for s in plain.diagram.GetSystems()]


def test_friction_is_summed_with_a_force_already_on_the_plant():
    builder = DiagramBuilder()
    plant = make_arm_plant(1e-3, builder)
    other = builder.AddSystem(ConstantVectorSource(np.array([0.5, -0.25, 4.0])))
    builder.Connect(other.get_output_port(), plant.get_applied_generalized_force_input_port())
    add_joint_friction(builder, plant, FRICTION)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetVelocities(plant_context, V)
    applied = plant.get_applied_generalized_force_input_port().Eval(plant_context)
    np.testing.assert_allclose(applied, CLOSED_FORM + [0.5, -0.25, 4.0], rtol=0, atol=1e-15)


def test_a_floating_base_gets_friction_on_its_joints_only():
    loop = build_closed_loop(make_scenario("exo", "smc", duration=0.1,
                                           joint_friction=JointFriction(torque=[3.0], speed=0.2)))
    context = loop.initial_context()
    plant = loop.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    v = np.linspace(-0.3, 0.3, plant.num_velocities())
    plant.SetVelocities(plant_context, v)
    applied = plant.get_applied_generalized_force_input_port().Eval(plant_context)
    joints = [plant.get_joint_actuator(a).joint().velocity_start()
              for a in plant.GetJointActuatorIndices()]
    expected = np.zeros(plant.num_velocities())
    expected[joints] = -3.0 * np.tanh(v[joints] / 0.2)
    # The disturbance (0 % on the exo by default) adds nothing, so what arrives is friction.
    np.testing.assert_allclose(applied, expected, rtol=0, atol=1e-14)
    assert len(joints) == 6 and not np.any(applied[:3])


@pytest.mark.parametrize("text, culprit", [
    ("joint_friction: {torque: [-1.0]}", "joint_friction.torque"),
    ("joint_friction: {torque: []}", "joint_friction.torque"),
    ("joint_friction: {torque: [1.0], speed: 0.0}", "joint_friction.speed"),
    ("joint_friction: {torque: [1.0, 2.0]}", "joint_friction.torque has 2 entries"),
])
def test_bad_friction_is_refused_naming_it(text, culprit):
    with pytest.raises(ValueError, match=culprit):
        build_closed_loop(scenario_from_text(text))


def test_friction_too_steep_for_the_plants_step_is_refused_naming_the_joint():
    # The arm's step is 1 ms: 2 = torque / speed x 1e-3 x (M^-1)_jj bounds the speed below.
    plant = make_arm_plant(1e-3, DiagramBuilder())
    inverse = np.diag(np.linalg.inv(plant.CalcMassMatrix(plant.CreateDefaultContext())))
    speed = 1e-3 * inverse.max() / 2 * 0.9  # 10 % steeper than stable on the lightest joint
    with pytest.raises(ValueError, match="joint_friction on .* >= 2 makes the 0.001 s step"):
        builder = DiagramBuilder()
        add_joint_friction(builder, make_arm_plant(1e-3, builder),
                           JointFriction(torque=[1.0], speed=speed))
    builder = DiagramBuilder()
    add_joint_friction(builder, make_arm_plant(1e-3, builder),
                       JointFriction(torque=[1.0], speed=speed / 0.8))  # inside the bound
