"""The walker re-rooted at its stance foot: Drake's C++ inverse dynamics against NominalModel."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams import get_robot
from smclab.models.plants import make_nao_plant
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.stance_dynamics import (
    SingleSupportInverseDynamics,
    StanceFeedForward,
)

EXO = get_robot("exo")


@pytest.fixture(scope="module")
def model():
    return EXO.nominal_model()


def _eval(system, **inputs):
    context = system.CreateDefaultContext()
    for name, value in inputs.items():
        system.GetInputPort(name).FixValue(context, value)
    return system.GetOutputPort("tau").Eval(context)


def _random_state(rng):
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.7, 1.0), rng.uniform(-0.3, 0.3)],
                        rng.uniform(-0.5, 0.8, 6)])
    return np.concatenate([q, rng.normal(0, 1, 9)])


# Flat (1), toe (2) and heel (3) supports, alone (C++) and with the other foot (Python).
@pytest.mark.parametrize("stance", [[1, 0], [0, 1], [1, 1], [0, 0], [2, 0], [0, 2], [3, 0],
                                    [0, 3], [1, 2], [3, 1]])
def test_feed_forward_equals_the_nominal_model(model, stance):
    feed_forward = StanceFeedForward(model)
    rng = np.random.default_rng(sum(stance) + 4 * stance[0])
    for _ in range(10):
        x, a = _random_state(rng), rng.normal(0, 3, 6)
        tau = _eval(feed_forward, plant_state=x, desired_acceleration=a,
                    stance=np.asarray(stance, float))
        expected = model(x, a, np.asarray(stance, float))
        np.testing.assert_allclose(tau, expected, rtol=1e-12, atol=1e-10)


def test_single_support_is_the_rerooted_tree_with_the_foot_still(model):
    """The re-rooted tree's forward dynamics under ``tau`` (root held: its rows are the contact
    wrench) give back ``a*``; the foot keeps its pitch and the joints their angles."""
    single = SingleSupportInverseDynamics(model.plant, "right_foot", [0.078, 0.0, -0.06825])
    tree = single.tree
    rng = np.random.default_rng(3)
    x, a = _random_state(rng), rng.normal(0, 3, 6)
    tau = _eval(single, plant_state=x, desired_acceleration=a)
    np.testing.assert_allclose(tau, model(x, a, np.array([0.0, 1.0])), rtol=1e-12, atol=1e-10)
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositionsAndVelocities(context, x)
    foot = model.plant.EvalBodyPoseInWorld(context, model.plant.GetBodyByName("right_foot"))
    R = foot.rotation().matrix()
    assert tree.GetJointByName("root_pitch").type_name() == "revolute"
    assert tree.num_velocities() == 9 and tree.num_actuators() == 6
    # Reversed leg joints keep their angle: the trunk's pitch relative to the foot agrees.
    tree_context = tree.CreateDefaultContext()
    state = single.GetSubsystemByName("to_tree_state").D() @ x
    tree.SetPositionsAndVelocities(tree_context, state)
    R_tree = tree.EvalBodyPoseInWorld(tree_context, tree.GetBodyByName("right_foot")).rotation()
    np.testing.assert_allclose(R_tree.matrix(), R, atol=1e-12)
    torso = model.plant.EvalBodyPoseInWorld(context, model.plant.GetBodyByName("torso"))
    torso_tree = tree.EvalBodyPoseInWorld(tree_context, tree.GetBodyByName("torso"))
    np.testing.assert_allclose(torso_tree.rotation().matrix(), torso.rotation().matrix(),
                               atol=1e-12)
    # ... and its position relative to the contact point, the tree's root at the origin.
    offset = np.array([0.078, 0.0, -0.06825])
    np.testing.assert_allclose(torso_tree.translation(),
                               torso.translation() - (foot.translation() + R @ offset),
                               atol=1e-12)


def test_refuses_a_walker_it_does_not_cover(model):
    flat = NominalModel(model.plant, contacts=[("left_foot", [0.078, 0.0, -0.06825])],
                        planar=False)
    with pytest.raises(ValueError, match="planar"):
        StanceFeedForward(flat)
    builder = DiagramBuilder()
    nao = make_nao_plant(builder, time_step=1e-3)
    foot = next(nao.get_body(i).name() for i in nao.GetBodyIndices(nao.GetModelInstanceByName(
        "nao_v5")) if "ankle" in nao.get_body(i).name().lower())
    with pytest.raises(ValueError, match="not revolute"):  # the NAO welds its head
        SingleSupportInverseDynamics(nao, foot, [0.0, 0.0, 0.0])


def test_feed_forward_takes_the_models_scaled_masses():
    """A model 20 % heavier (its own context): the C++ single supports, flat and on an edge,
    use those masses too."""
    heavy = EXO.nominal_model().scale_masses(1.2)
    feed_forward = StanceFeedForward(heavy)
    rng = np.random.default_rng(11)
    for stance in ([1.0, 0.0], [0.0, 2.0]):
        x, a = _random_state(rng), rng.normal(0, 3, 6)
        tau = _eval(feed_forward, plant_state=x, desired_acceleration=a,
                    stance=np.array(stance))
        np.testing.assert_allclose(tau, heavy(x, a, np.array(stance)), rtol=1e-12, atol=1e-9)
        assert np.abs(tau - EXO.nominal_model()(x, a, np.array(stance))).max() > 1.0


def _edge_chains(system):
    """The edge supports' torque solves (``add_edge_torques``) anywhere in ``system``."""
    found = 0
    for child in system.GetSystems() if hasattr(system, "GetSystems") else ():
        found += child.get_name().endswith("edge_torques") or _edge_chains(child)
    return found


def test_a_plan_without_edge_phases_builds_no_edge_chains_and_walks_the_same(monkeypatch):
    from smclab.diagrams import build_closed_loop, make_scenario, run
    from smclab.systems.inverse_dynamics import NominalModel

    flat = build_closed_loop(make_scenario("exo", "astsmc", duration=1.0, model_mass_error=0.2))
    assert flat.metadata["stance_source"] == "plan" and _edge_chains(flat.diagram) == 0
    huang = build_closed_loop(make_scenario("exo", "astsmc", scenario="huang", duration=1.0))
    assert _edge_chains(huang.diagram) == 4  # contact-gated: toe and heel of both feet
    options = dict(duration=1.2, model_mass_error=0.2, progress=False)  # into single support
    hinted = run("exo", "astsmc", **options)
    monkeypatch.setattr(NominalModel, "expect_stances", lambda self, codes: self)
    unhinted = run("exo", "astsmc", **options)
    assert np.array_equal(hinted.q, unhinted.q) and np.array_equal(hinted.control,
                                                                    unhinted.control)


def test_double_support_is_the_least_squares_minimum_norm_solve(model):
    """Both feet flat, rooted at either foot: NominalModel's torques to round-off, and the
    probe copy's inverse dynamics at rest is ``J_B^T J_B`` of the other foot's planar rows."""
    from pydrake.multibody.tree import JacobianWrtVariable

    from smclab.systems.double_support import DoubleSupportInverseDynamics
    from smclab.systems.foot_contact import FLAT
    feet = [c.body for c in model.contacts]
    offsets = [c.point(FLAT) for c in model.contacts]
    rng = np.random.default_rng(5)
    for order in ((0, 1), (1, 0)):
        double = DoubleSupportInverseDynamics(model.plant, [feet[k] for k in order],
                                              [offsets[k] for k in order], model.context)
        for _ in range(5):
            x, a = _random_state(rng), rng.normal(0, 3, 6)
            np.testing.assert_allclose(_eval(double, plant_state=x, desired_acceleration=a),
                                       model(x, a, np.array([1.0, 1.0])), rtol=1e-12,
                                       atol=1e-10)
    probe, tree, other = double.probe, double.tree, feet[0]  # rooted at feet[1]
    context = probe.CreateDefaultContext()
    probe.SetPositions(context, rng.uniform(-0.5, 0.5, probe.num_positions()))
    J = probe.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, probe.GetBodyByName(other).body_frame(),
        np.asarray(offsets[0]), probe.world_frame(), probe.world_frame())[1::2]
    np.testing.assert_allclose(probe.CalcMassMatrix(context), J.T @ J, atol=1e-12)
    assert probe.num_velocities() == tree.num_velocities()


@pytest.mark.parametrize("stance", [[1, 1], [1, 0], [0, 3], [2, 1], [0, 0]])
def test_feed_forward_with_double_support_in_cpp_equals_the_nominal_model(stance):
    model = EXO.nominal_model()
    model.cpp_double_support = True
    feed_forward = StanceFeedForward(model)
    assert any(s.get_name().startswith("double_") for s in feed_forward.GetSystems())
    rng = np.random.default_rng(21 + sum(stance))
    for _ in range(5):
        x, a = _random_state(rng), rng.normal(0, 3, 6)
        tau = _eval(feed_forward, plant_state=x, desired_acceleration=a,
                    stance=np.asarray(stance, float))
        np.testing.assert_allclose(tau, model(x, a, np.asarray(stance, float)), rtol=1e-12,
                                   atol=1e-10)


def test_the_walk_with_double_support_in_cpp_is_the_python_solves():
    """A 2 s ASTSMC walk (single and double support): ``ExoOptions(double_support="cpp")``
    against NominalModel's Python solve in the same C++ law, to round-off; another value is
    refused by name."""
    from smclab.diagrams import run
    from smclab.diagrams.robots.exo import ExoOptions

    python = run("exo", "astsmc", duration=2.0, progress=False)
    cpp = run("exo", "astsmc", duration=2.0, progress=False,
              options=ExoOptions(double_support="cpp"))
    stance = np.asarray(cpp.stance)
    assert np.mean(np.all(stance > 0.5, axis=1)) > 0.2  # double support is exercised
    assert not np.array_equal(cpp.control, python.control)  # another rounding: in C++
    np.testing.assert_allclose(cpp.q, python.q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.control, python.control, rtol=1e-9, atol=1e-7)
    with pytest.raises(ValueError, match="double_support"):
        ExoOptions(double_support="c++")
