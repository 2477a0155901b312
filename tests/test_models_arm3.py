"""arm3.urdf against the arm paper's closed-form dynamics (seed 002, eqs. 2-3, Table 1)."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from smclab.models import configure_parser, model_path, model_url

# Table 1 of the arm paper.
M_LINK = np.array([1.2, 1.5, 3.0])
A_LINK = np.array([0.5, 0.4, 0.3])
I_O = np.array([43.33e-3, 25.08e-3, 32.67e-3])
GRAVITY = 9.81


def paper_d():
    """The paper's d1..d6 (eq. 3)."""
    m1, m2, m3 = M_LINK
    a1, a2, a3 = A_LINK
    return (
        0.5 * ((0.25 * m1 + m2 + m3) * a1**2 + I_O[0]),
        0.5 * ((0.25 * m2 + m3) * a2**2 + I_O[1]),
        0.5 * ((0.25 * m3) * a3**2 + I_O[2]),
        (0.5 * m2 + m3) * a1 * a2,
        0.5 * m3 * a1 * a3,
        0.5 * m3 * a2 * a3,
    )


def paper_mass_matrix(q):
    d1, d2, d3, d4, d5, d6 = paper_d()
    c2, c3, c23 = np.cos(q[1]), np.cos(q[2]), np.cos(q[1] + q[2])
    m11 = 2 * (d1 + d2 + d3) + 2 * d4 * c2 + 2 * d5 * c23 + 2 * d6 * c3
    m12 = 2 * (d2 + d3) + d4 * c2 + d5 * c23 + 2 * d6 * c3
    m13 = 2 * d3 + d5 * c23 + d6 * c3
    m22 = 2 * (d2 + d3) + 2 * d6 * c3
    m23 = 2 * d3 + d6 * c3
    m33 = 2 * d3
    return np.array([[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]])


def paper_coriolis_matrix(q, v):
    """The paper's C(q, v) of eq. 2, as printed."""
    _, _, _, d4, d5, d6 = paper_d()
    s2, s3, s23 = np.sin(q[1]), np.sin(q[2]), np.sin(q[1] + q[2])
    v1, v2, v3 = v
    return np.array([
        [
            -v2 * d4 * s2 - d5 * s23 * (v2 + v3) - d6 * s3 * v3,
            -d4 * s2 * (v1 + v2) - d5 * s23 * (v1 + v2 + v3) - d6 * s3 * v3,
            -(d5 * s23 + d6 * s3) * (v1 + v2 + v3),
        ],
        [
            (d4 * s2 + d5 * s23) * v1 - d6 * s3 * v3,
            -d6 * s3 * v3,
            -d6 * s3 * (v1 + v2 + v3),
        ],
        [
            d5 * s23 * v1 + d6 * s3 * (v1 + v2),
            d6 * s3 * (v1 + v2),
            0.0,
        ],
    ])


def paper_gravity(q):
    m1, m2, m3 = M_LINK
    a1, a2, a3 = A_LINK
    c1, c12, c123 = np.cos(q[0]), np.cos(q[0] + q[1]), np.cos(q[0] + q[1] + q[2])
    g = GRAVITY
    g1 = (0.5 * a1 * c1 * m1 + (a1 * c1 + 0.5 * a2 * c12) * m2
          + (a1 * c1 + a2 * c12 + 0.5 * a3 * c123) * m3) * g
    g2 = (0.5 * a2 * c12 * m2 + (a2 * c12 + 0.5 * a3 * c123) * m3) * g
    g3 = 0.5 * a3 * c123 * m3 * g
    return np.array([g1, g2, g3])


@pytest.fixture(scope="module")
def arm():
    plant = MultibodyPlant(time_step=0.0)
    parser = configure_parser(Parser(plant))
    parser.AddModels(url=model_url("arm/arm3.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant, plant.CreateDefaultContext()


def random_states(n=25, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield rng.uniform(-np.pi, np.pi, 3), rng.uniform(-3.0, 3.0, 3)


def test_gravity_constant_matches_paper(arm):
    plant, _ = arm
    assert plant.gravity_field().gravity_vector()[2] == pytest.approx(-GRAVITY)


def test_mass_matrix_matches_eq2(arm):
    plant, context = arm
    for q, v in random_states():
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        np.testing.assert_allclose(plant.CalcMassMatrix(context), paper_mass_matrix(q),
                                   rtol=0, atol=1e-12)


def test_coriolis_matches_eq2(arm):
    plant, context = arm
    for q, v in random_states():
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        np.testing.assert_allclose(plant.CalcBiasTerm(context),
                                   paper_coriolis_matrix(q, v) @ v, rtol=0, atol=1e-11)


def test_gravity_matches_eq2(arm):
    plant, context = arm
    for q, v in random_states():
        plant.SetPositions(context, q)
        plant.SetVelocities(context, v)
        # Drake's generalized gravity force is -G(q) of the paper's eq. 1.
        np.testing.assert_allclose(-plant.CalcGravityGeneralizedForces(context),
                                   paper_gravity(q), rtol=0, atol=1e-12)


def test_unknown_model_names_the_file():
    with pytest.raises(ValueError, match="nope.urdf"):
        model_path("nope.urdf")
