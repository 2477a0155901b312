"""ZMP (multibody formula) and CoP: closed forms, two independent computations, helpers."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import JacobianWrtVariable, RotationalInertia, SpatialInertia

from smclab.diagrams.exo import make_exo_plant
from smclab.systems.support import planar_margin, stability_margin, support_polygon
from smclab.systems.zmp import ZmpCalculator, center_of_pressure, zmp_from_accelerations


@pytest.fixture(scope="module")
def exo():
    plant = make_exo_plant(0.0, ground=False)
    return plant, plant.CreateDefaultContext()


def random_exo_state(rng):
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.7, 1.0), rng.uniform(-0.3, 0.3)],
                        rng.uniform(-0.5, 0.5, 6)])
    return q, rng.normal(0, 1, 9), rng.normal(0, 3, 9)


@pytest.mark.parametrize("planar", [False, True])
def test_static_zmp_is_com_ground_projection(exo, planar):
    plant, context = exo
    rng = np.random.default_rng(3)
    for _ in range(10):
        q, _, _ = random_exo_state(rng)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, np.zeros(9))
        zmp = zmp_from_accelerations(plant, context, np.zeros(9), planar=planar)
        com = plant.CalcCenterOfMassPositionInWorld(context)
        np.testing.assert_allclose(zmp, com[:2], atol=1e-12)


def test_planar_and_3d_forms_agree_for_planar_motion(exo):
    plant, context = exo
    rng = np.random.default_rng(4)
    for _ in range(10):
        q, v, vdot = random_exo_state(rng)
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        np.testing.assert_allclose(zmp_from_accelerations(plant, context, vdot, planar=True),
                                   zmp_from_accelerations(plant, context, vdot), atol=1e-12)


def test_zmp_matches_momentum_rate_of_a_tumbling_body():
    """3-D: ``x = (m g x_c - Hdot_Oy) / (m (g + zdd_c))`` with ``Hdot_O`` by finite differences."""
    plant = MultibodyPlant(0.0)
    inertia = SpatialInertia.MakeFromCentralInertia(2.5, [0.05, -0.02, 0.1],
                                                    RotationalInertia(0.04, 0.02, 0.03))
    plant.AddRigidBody("box", inertia)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(5)
    q = np.concatenate([rng.normal(size=4), [0.3, -0.2, 1.1]])
    q[:4] /= np.linalg.norm(q[:4])
    v, vdot = rng.normal(0, 2, 6), rng.normal(0, 2, 6)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    zmp = zmp_from_accelerations(plant, context, vdot)

    def momentum(dt):
        ctx = plant.CreateDefaultContext()
        plant.SetPositions(context, q)
        qdot = plant.MapVelocityToQDot(context, v)
        qq = q + dt * qdot
        qq[:4] /= np.linalg.norm(qq[:4])
        plant.SetPositions(ctx, qq)
        plant.SetVelocities(ctx, v + dt * vdot)
        return plant.CalcSpatialMomentumInWorldAboutPoint(ctx, np.zeros(3)).rotational()

    dt = 1e-6
    hdot = (momentum(dt) - momentum(-dt)) / (2 * dt)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    com = plant.CalcCenterOfMassPositionInWorld(context)
    world, kv = plant.world_frame(), JacobianWrtVariable.kV
    zdd = (plant.CalcBiasCenterOfMassTranslationalAcceleration(context, kv, world, world)
           + plant.CalcJacobianCenterOfMassTranslationalVelocity(context, kv, world, world)
           @ vdot)[2]
    m, g = 2.5, 9.81
    expected = np.array([(m * g * com[0] - hdot[1]) / (m * (g + zdd)),
                         (m * g * com[1] + hdot[0]) / (m * (g + zdd))])
    np.testing.assert_allclose(zmp, expected, rtol=1e-6, atol=1e-7)


def test_zmp_system_output(exo):
    plant, context = exo
    system = ZmpCalculator(plant)
    ctx = system.CreateDefaultContext()
    rng = np.random.default_rng(6)
    q, v, vdot = random_exo_state(rng)
    system.GetInputPort("state").FixValue(ctx, np.concatenate([q, v]))
    system.GetInputPort("generalized_acceleration").FixValue(ctx, vdot)
    plant.SetPositions(context, q)
    plant.SetVelocities(context, v)
    np.testing.assert_allclose(system.GetOutputPort("zmp").Eval(ctx),
                               zmp_from_accelerations(plant, context, vdot), atol=1e-14)


def test_center_of_pressure_closed_form():
    points = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.0]]
    forces = [[0.0, 0.0, 300.0], [0.0, 0.0, 100.0]]
    np.testing.assert_allclose(center_of_pressure(points, forces), [0.05, 0.025])
    # A tangential force applied below the plane shifts the CoP by z f_x / f_z.
    cop = center_of_pressure([[0.1, 0.0, -0.01]], [[50.0, 0.0, 500.0]])
    np.testing.assert_allclose(cop, [0.1 + 0.01 * 50 / 500, 0.0])
    assert np.all(np.isnan(center_of_pressure([], [])))


def test_support_polygon_and_margins():
    square = support_polygon([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.2, 0.7]])
    assert len(square) == 4
    assert stability_margin([0.5, 0.5], square) == pytest.approx(0.5)
    assert stability_margin([0.9, 0.5], square) == pytest.approx(0.1)
    assert stability_margin([1.5, 0.5], square) == pytest.approx(-0.5)
    segment = support_polygon([[0, 0], [1, 0]])
    assert stability_margin([0.5, 0.2], segment) == pytest.approx(-0.2)
    assert planar_margin(0.3, [0.0, 1.0, 0.4]) == pytest.approx(0.3)
    assert planar_margin(-0.1, [0.0, 1.0]) == pytest.approx(-0.1)
