"""NominalModel: fixed base against Drake's inverse dynamics; stance-constrained against the
exact dynamics of the plant with the stance foot pinned (Gauss's principle)."""

import numpy as np
import pytest
from pydrake.multibody.tree import MultibodyForces

from smclab.diagrams.arm import make_arm_plant
from smclab.diagrams.exo import make_exo_plant, make_nominal_model
from smclab.systems.inverse_dynamics import NominalModel


def test_fixed_base_matches_calc_inverse_dynamics():
    plant = make_arm_plant(0.0)
    model = NominalModel(plant)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(7)
    for _ in range(20):
        x, a = rng.normal(0, 1.5, 6), rng.normal(0, 3, 3)
        plant.SetPositionsAndVelocities(context, x)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(context, forces)  # gravity
        expected = plant.CalcInverseDynamics(context, a, forces)
        np.testing.assert_allclose(model(x, a), expected, rtol=1e-12, atol=1e-10)


def test_fixed_base_requires_actuated_velocities():
    with pytest.raises(ValueError, match="actuated"):
        NominalModel(make_exo_plant(0.0, ground=False))


def stance_state(plant, model, rng, foot):
    """A random state with the stance foot's sole frame at rest."""
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.8, 0.9), rng.uniform(-0.2, 0.2)],
                        rng.uniform(-0.4, 0.6, 6)])
    q[[4, 7]] = np.abs(q[[4, 7]])  # knees flexed
    v = rng.normal(0, 1, 9)
    model.set_state(np.concatenate([q, v]))
    stance = [k == foot for k in range(2)]
    J, _ = model.constraint(stance)
    v[:3] = np.linalg.lstsq(J[:, :3], -J[:, 3:] @ v[3:], rcond=None)[0]
    return np.concatenate([q, v]), stance


@pytest.mark.parametrize("foot", [0, 1])
def test_constrained_model_gives_desired_accelerations_with_foot_pinned(foot):
    model = make_nominal_model()
    plant, ctx = model.plant, model.context
    rng = np.random.default_rng(8 + foot)
    B = plant.MakeActuationMatrix()
    for _ in range(10):
        x, stance = stance_state(plant, model, rng, foot)
        a_star = rng.normal(0, 3, 6)
        tau = model(x, a_star, stance)
        # Exact dynamics of the plant with the foot pinned (Gauss's principle).
        model.set_state(x)
        J, bias = model.constraint(stance)
        np.testing.assert_allclose(J @ x[9:], 0.0, atol=1e-12)
        M = plant.CalcMassMatrix(ctx)
        h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx)
        free = np.linalg.solve(M, B @ tau - h)
        Minv_Jt = np.linalg.solve(M, J.T)
        lam = np.linalg.lstsq(J @ Minv_Jt, -bias - J @ free, rcond=None)[0]
        vdot = free + Minv_Jt @ lam
        np.testing.assert_allclose(vdot[3:], a_star, atol=1e-8)
        np.testing.assert_allclose(J @ vdot + bias, 0.0, atol=1e-8)

