"""nao_v5.urdf against the facts table (shared/reference/nao_v5.md) and the hip coupler."""

import numpy as np
import pytest
from pydrake.math import RigidTransform
from pydrake.multibody.tree import RevoluteJoint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.models.plants import make_nao_plant
from smclab.planning.nao.walk import ACTUATED_LEG_JOINTS

TOTAL_MASS = 5.30535  # nao_v5.md: sum of the links table
EFFORT = {"HipYawPitch": 3.348, "HipRoll": 3.348, "AnkleRoll": 3.348}  # nao_v5.md joints table
RATIO = {"HipYawPitch": 201.3, "HipRoll": 201.3, "AnkleRoll": 201.3, "HipPitch": 130.85,
         "KneePitch": 130.85, "AnklePitch": 130.85}  # nao_v5.md motors table


@pytest.fixture(scope="module")
def plant():
    return make_nao_plant()


def test_total_mass_is_the_facts_table_sum(plant):
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context) == pytest.approx(TOTAL_MASS, abs=1e-9)


def test_eleven_actuated_leg_joints_with_reflected_rotor_inertia(plant):
    actuators = [plant.get_joint_actuator(a) for a in plant.GetJointActuatorIndices()]
    assert tuple(a.joint().name() for a in actuators) == ACTUATED_LEG_JOINTS
    for actuator in actuators:
        kind = actuator.joint().name()[1:]
        assert actuator.default_gear_ratio() == pytest.approx(RATIO[kind])
        assert actuator.default_rotor_inertia() == pytest.approx(1e-7)
        if kind in EFFORT:
            assert actuator.effort_limit() == pytest.approx(EFFORT[kind])
    revolute = [plant.get_joint(j).name() for j in plant.GetJointIndices()
                if isinstance(plant.get_joint(j), RevoluteJoint)]
    assert len(revolute) == 12 and "RHipYawPitch" in revolute  # head and arms are welded
    assert plant.num_positions() == 7 + 12 and plant.num_velocities() == 6 + 12
    # The reflected inertia gear_ratio^2 * rotor_inertia sits on the mass matrix diagonal.
    context = plant.CreateDefaultContext()
    M = plant.CalcMassMatrix(context)
    knee = plant.GetJointByName("LKneePitch").velocity_start()
    context_bare = plant.CreateDefaultContext()
    plant.get_joint_actuator(plant.GetJointActuatorIndices()[3]).SetRotorInertia(context_bare,
                                                                                0.0)
    assert M[knee, knee] - plant.CalcMassMatrix(context_bare)[knee, knee] == pytest.approx(
        130.85**2 * 1e-7, rel=1e-9)


def test_joint_axes_and_limits_from_the_table(plant):
    left = plant.GetJointByName("LHipYawPitch")
    right = plant.GetJointByName("RHipYawPitch")
    np.testing.assert_allclose(left.revolute_axis(), [0, 0.707106, -0.707106], atol=1e-5)
    np.testing.assert_allclose(right.revolute_axis(), [0, 0.707106, 0.707106], atol=1e-5)
    knee = plant.GetJointByName("RKneePitch")
    assert knee.position_lower_limit() == pytest.approx(-0.0923279)
    assert knee.position_upper_limit() == pytest.approx(2.11255)


def test_arms_hang_at_the_documented_posture(plant):
    context = plant.CreateDefaultContext()
    wrist = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("l_wrist")).translation()
    shoulder = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName("LShoulder")).translation()
    # ShoulderPitch 1.4 rad turns the arm from pointing forward to hanging down.
    assert wrist[2] < shoulder[2] - 0.1
    assert abs(wrist[0] - shoulder[0]) < 0.06


def _hip_torque_run(duration, torso_at, **plant_options):
    """The NAO with its torso at ``torso_at`` under 0.6 N m on LHipYawPitch alone (RHipYawPitch
    has no actuator), simulated ``duration`` s: ``(plant, plant_context, diagram, context)``
    (the last two keep the first two alive)."""
    builder = DiagramBuilder()
    plant = make_nao_plant(builder, **plant_options)
    torque = np.zeros(plant.num_actuators())
    torque[0] = 0.6
    source = builder.AddSystem(ConstantVectorSource(torque))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    plant.SetFreeBodyPose(plant_context, plant.GetBodyByName("torso"), RigidTransform(torso_at))
    Simulator(diagram, context).AdvanceTo(duration)
    return plant, plant_context, diagram, context


def test_coupler_makes_right_hip_yaw_pitch_follow_the_left():
    plant, plant_context, *_ = _hip_torque_run(0.15, [0, 0, 1.0])
    left = plant.GetJointByName("LHipYawPitch").get_angle(plant_context)
    right = plant.GetJointByName("RHipYawPitch").get_angle(plant_context)
    assert abs(left) > 0.05  # the torque moved the joint ...
    assert right == pytest.approx(left, abs=1e-4)  # ... and the coupler carried the other


def _drop_on_carpet(sampled_outputs):
    """The NAO dropped onto the carpet under a constant hip torque for 0.1 s: its state and
    the contact results as the plant's output port gives them."""
    from smclab.models.terrain import Carpet

    plant, plant_context, *_ = _hip_torque_run(0.1, [0.3, 0.0, 0.34], carpet=Carpet(seed=0),
                                               sampled_outputs=sampled_outputs)
    contacts = plant.get_contact_results_output_port().Eval(plant_context)
    return plant, plant.GetPositionsAndVelocities(plant_context), contacts


def test_unsampled_outputs_step_the_same_dynamics():
    # Only when the outputs are computed differs: with nothing else in the diagram the
    # steps, contact included, are the same to round-off.
    sampled_plant, sampled, sampled_contacts = _drop_on_carpet(True)
    plant, unsampled, contacts = _drop_on_carpet(False)
    assert sampled_plant.has_sampled_output_ports() and not plant.has_sampled_output_ports()
    assert sampled_contacts.num_point_pair_contacts() > 0  # the soles are on the carpet
    np.testing.assert_allclose(unsampled, sampled, rtol=0, atol=1e-12)
    # Sampled: the last step's contact forces; unsampled: the next step's, from this state.
    assert contacts.num_point_pair_contacts() > 0
    with pytest.raises(ValueError, match="sampled_outputs"):
        make_nao_plant(sampled_outputs=1)


@pytest.mark.parametrize("approximation", ["lagged", "similar", "sap"])
def test_the_plant_takes_sap_s_approximations_and_near_rigid_threshold(approximation):
    plant = make_nao_plant(approximation=approximation, near_rigid_threshold=0.5)
    assert plant.get_discrete_contact_approximation().name == f"k{approximation.title()}"
    assert plant.get_sap_near_rigid_threshold() == 0.5
    default = make_nao_plant()
    assert default.get_discrete_contact_approximation().name == "kLagged"
    assert default.get_sap_near_rigid_threshold() == 1.0


@pytest.mark.parametrize("keywords, match", [
    ({"approximation": "tamsi"}, "approximation must be one of lagged, similar, sap"),
    ({"near_rigid_threshold": -0.1}, "near_rigid_threshold must be finite and >= 0"),
    ({"near_rigid_threshold": np.nan}, "near_rigid_threshold"),
    ({"near_rigid_threshold": True}, "near_rigid_threshold")])
def test_the_plant_refuses_a_solver_setting_by_name(keywords, match):
    with pytest.raises(ValueError, match=match):  # TAMSI takes no coupler constraint
        make_nao_plant(**keywords)
