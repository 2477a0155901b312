"""The linearised RISE closed loop of the arm against the Routh bound of ``RiseGains``."""

import re

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.analysis.stability import (
    STRETCHED_OUT,
    RiseMap,
    linearize_rise,
    rise_stability_summary,
    routh_bound,
    spectral_radius,
    stability_bound,
)
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers.rise import RiseController, RiseGains


@pytest.fixture(scope="module")
def mass_matrix():
    plant = make_arm_plant(1e-3)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, STRETCHED_OUT)
    return plant.CalcMassMatrix(context)


def test_routh_bound_of_the_docstring(mass_matrix):
    assert mass_matrix[0, 0] == pytest.approx(4.22, abs=5e-3)
    assert routh_bound(RiseGains(), mass_matrix[0, 0]) == pytest.approx(7.9, abs=0.05)


def test_map_is_one_period_of_the_simulated_diagram():
    """The hand-assembled map equals one period of plant + law in a Simulator (the order:
    the plant steps on the held control, then the law updates from the stepped state)."""
    gains = RiseGains(beta1=0.0)
    builder = DiagramBuilder()
    plant = make_arm_plant(1e-3, builder)
    law = builder.AddSystem(RiseController(3, gains, 1e-3))
    desired = builder.AddSystem(ConstantVectorSource(np.zeros(6)))
    acceleration = builder.AddSystem(ConstantVectorSource(np.zeros(3)))
    builder.Connect(plant.get_state_output_port(), law.GetInputPort("state"))
    builder.Connect(desired.get_output_port(), law.GetInputPort("desired_state"))
    builder.Connect(acceleration.get_output_port(), law.GetInputPort("desired_acceleration"))
    builder.Connect(law.GetOutputPort("control"), plant.get_actuation_input_port())
    simulator = Simulator(builder.Build())
    root = simulator.get_mutable_context()
    plant_context, law_context = (system.GetMyMutableContextFromRoot(root)
                                  for system in (plant, law))
    rise_map = RiseMap(gains)
    z0 = rise_map.z_star + np.array(
        [0.01, -0.02, 0.03, 0.1, 0.2, -0.1, 1.0, 2.0, -1.0, 0.5, 0.1, 0.2])
    plant.SetPositionsAndVelocities(plant_context, z0[:6])
    simulator.Initialize()
    law_context.get_mutable_discrete_state(0).SetFromVector(z0[6:9])
    law_context.get_mutable_discrete_state(1).SetFromVector(np.concatenate([z0[9:], np.zeros(3)]))
    simulator.AdvanceTo(1e-3)
    simulated = np.concatenate([plant.GetPositionsAndVelocities(plant_context),
                                law_context.get_discrete_state(0).value(),
                                law_context.get_discrete_state(1).value()[:3]])
    np.testing.assert_allclose(rise_map(z0), simulated, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(rise_map(rise_map.z_star), rise_map.z_star)  # equilibrium


def test_linearisation_is_exact_enough():
    rise_map = RiseMap(RiseGains(alpha1=7.0))
    radii = [np.max(np.abs(np.linalg.eigvals(rise_map.jacobian(step)))) for step in (1e-4, 1e-6)]
    assert radii[0] == pytest.approx(radii[1], abs=1e-8)


@pytest.mark.parametrize("free_joints", [None, [0]])
def test_stable_at_default_unstable_at_ten(free_joints):
    A, eigenvalues = linearize_rise(RiseGains(), free_joints=free_joints)
    nf = 3 if free_joints is None else 1
    assert A.shape == (4 * nf, 4 * nf) and eigenvalues.shape == (4 * nf,)
    assert np.max(np.abs(eigenvalues)) < 1.0
    assert spectral_radius(RiseGains(alpha1=10.0), free_joints=free_joints) > 1.0


def test_discrete_bound_joint1_alone_matches_routh_at_m11(mass_matrix):
    """Joints 2 and 3 locked stretched out: joint 1 sees M11, the docstring's alpha1 ~ 7.9."""
    discrete = stability_bound("alpha1", free_joints=[0], bracket=(4.0, 10.0))
    routh = routh_bound(RiseGains(), mass_matrix[0, 0])
    assert discrete == pytest.approx(routh, rel=0.05)
    assert discrete < routh  # the 1 ms hold and forward-Euler integral cost a little margin


def test_discrete_bound_coupled_arm_matches_routh_at_largest_eigenvalue(mass_matrix):
    """All joints free: the mode of M's largest eigenvalue (5.25 > M11) fails first."""
    discrete = stability_bound("alpha1", bracket=(4.0, 10.0))
    routh = routh_bound(RiseGains(), np.linalg.eigvalsh(mass_matrix)[-1])
    assert discrete == pytest.approx(routh, rel=0.05)
    assert discrete < routh_bound(RiseGains(), mass_matrix[0, 0])


def test_bracket_must_straddle():
    with pytest.raises(ValueError, match="straddle"):
        stability_bound("alpha1", free_joints=[0], bracket=(1.0, 4.0))


def test_report_paragraph_gives_both_bounds():
    text = rise_stability_summary()
    # The paragraph prints the bounds the functions compute (two decimals).
    numbers = [float(x) for x in re.findall(r"\d+\.\d\d", text)]
    for expected in (7.63, 7.93, 5.84, 6.05):
        assert any(abs(x - expected) < 0.02 for x in numbers), (expected, text)
