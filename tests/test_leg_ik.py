"""Planar leg IK against its own forward kinematics and against Drake's kinematics of exo7."""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

from smclab.models import configure_parser, model_url
from smclab.planning.exo.leg_ik import EXO7_LEG, planar_leg_ik


def planar_leg_fk(hip, joints, theta, geometry=EXO7_LEG):
    """Knee and ankle positions and foot pitch from the joint angles: the inverse of
    ``planar_leg_ik``, checked here against Drake's kinematics of exo7 (also used by
    ``test_gait``).

    Parameters
    ----------
    hip : array_like, shape (2,) or (N, 2)
        Hip position ``(x, z)`` in world (m).
    joints : array_like, shape (3,) or (N, 3)
        ``(hip, knee, ankle)`` joint angles (rad).
    theta : float or array_like, shape (N,)
        Trunk pitch (rad).
    geometry : LegGeometry

    Returns
    -------
    knee, ankle : ndarray, shape (2,) or (N, 2)
    psi : float or ndarray
    """
    hip, joints = np.asarray(hip, dtype=float), np.asarray(joints, dtype=float)
    phi_t = joints[..., 0] - theta
    phi_s = phi_t - joints[..., 1]
    knee = hip + geometry.thigh * np.stack([np.sin(phi_t), -np.cos(phi_t)], axis=-1)
    ankle = knee + geometry.shank * np.stack([np.sin(phi_s), -np.cos(phi_s)], axis=-1)
    return knee, ankle, joints[..., 2] + phi_s



def random_legs(rng, count):
    joints = np.column_stack([rng.uniform(-0.4, 1.2, count), rng.uniform(0.05, 1.8, count),
                              rng.uniform(-0.7, 0.45, count)])
    return joints, rng.uniform(-0.3, 0.3, count), rng.normal(0, 1, (count, 2))


def test_ik_inverts_fk():
    rng = np.random.default_rng(1)
    joints, theta, hip = random_legs(rng, 200)
    _, ankle, psi = planar_leg_fk(hip, joints, theta)
    np.testing.assert_allclose(planar_leg_ik(hip, ankle, theta, psi), joints, atol=1e-10)


def test_fk_matches_drake_exo7():
    plant = MultibodyPlant(0.0)
    configure_parser(Parser(plant)).AddModels(url=model_url("exo/exo7.urdf"))
    plant.Finalize()
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(2)
    joints, theta, hip = random_legs(rng, 20)
    for k in range(20):
        q = np.concatenate([[hip[k, 0], hip[k, 1], theta[k]], joints[k], joints[-k - 1]])
        plant.SetPositions(context, q)
        for side, leg in (("left", joints[k]), ("right", joints[-k - 1])):
            knee, ankle, psi = planar_leg_fk(hip[k], leg, theta[k])
            X = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(f"{side}_foot"))
            np.testing.assert_allclose(X.translation()[[0, 2]], ankle, atol=1e-12)
            forward = X.rotation().matrix()[:, 0]
            assert np.arctan2(forward[2], forward[0]) == pytest.approx(psi, abs=1e-12)
            X_s = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(f"{side}_shank"))
            np.testing.assert_allclose(X_s.translation()[[0, 2]], knee, atol=1e-12)


def test_out_of_reach_raises():
    with pytest.raises(ValueError, match="reach"):
        planar_leg_ik([0.0, 1.0], [0.0, 1.0 - 1.01 * EXO7_LEG.reach], 0.0, 0.0)
