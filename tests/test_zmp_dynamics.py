"""The inverse-dynamics ZMP equals the multibody formula (zmp_from_accelerations) to round-off."""

import numpy as np
import pytest

from smclab.models.plants import make_exo_plant, make_nao_plant
from smclab.systems.zmp import zmp_from_accelerations
from smclab.systems.zmp_dynamics import InverseDynamicsZmp


def _zmp(system, state, vdot):
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, state)
    system.GetInputPort("generalized_acceleration").FixValue(context, vdot)
    return system.GetOutputPort("zmp").Eval(context)


@pytest.mark.parametrize("name", ["exo", "nao"])
def test_two_independent_computations_of_the_zmp_agree(name):
    plant = make_exo_plant(0.0, ground=False) if name == "exo" else make_nao_plant()
    system = InverseDynamicsZmp(plant)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(7)
    nq, nv = plant.num_positions(), plant.num_velocities()
    for _ in range(10):
        q = plant.GetPositions(context) + rng.uniform(-0.3, 0.3, nq)
        plant.SetPositions(context, q)  # the NAO's quaternion: renormalised below
        if name == "nao":
            q[:4] /= np.linalg.norm(q[:4])
            plant.SetPositions(context, q)
        v = rng.uniform(-1, 1, nv)
        vdot = rng.uniform(-2, 2, nv)
        plant.SetVelocities(context, v)
        state = np.concatenate([plant.GetPositions(context), v])
        reference = zmp_from_accelerations(plant, context, vdot, planar=name == "exo")
        ours = _zmp(system, state, vdot)
        np.testing.assert_allclose(ours[0], reference[0], atol=1e-9)
        if name == "nao":
            np.testing.assert_allclose(ours[1], reference[1], atol=1e-9)
        else:
            assert ours[1] == 0.0  # the planar base takes no lateral moment


def test_flight_has_no_zmp_and_a_fixed_base_is_refused():
    plant = make_exo_plant(0.0, ground=False)
    system = InverseDynamicsZmp(plant)
    nv = plant.num_velocities()
    state = np.concatenate([plant.GetPositions(plant.CreateDefaultContext()), np.zeros(nv)])
    vdot = np.zeros(nv)
    vdot[1] = -9.81  # the whole body in free fall: no external force
    assert np.all(np.isposinf(_zmp(system, state, vdot)))  # undefined (no NaN in symbolic)
    from smclab.models.plants import make_arm_plant

    with pytest.raises(ValueError, match="floating"):
        InverseDynamicsZmp(make_arm_plant(0.0))


def test_the_ground_point_on_a_slope_solves_the_moment_balance_along_the_plane():
    from pydrake.symbolic import Expression

    from smclab.systems.zmp_dynamics import ground_point

    rng = np.random.default_rng(3)
    rise = np.tan(np.radians(5.0))
    tangents = np.array([[1.0, 0.0, rise], [0.0, 1.0, 0.0]])
    for _ in range(20):
        wrench = np.concatenate([rng.uniform(-5, 5, 3), rng.uniform(-20, 20, 2), [300.0]])
        at = rng.uniform(-0.5, 0.5, 3)
        x, y = (e.Evaluate() for e in ground_point(
            [Expression(w) for w in wrench], [Expression(c) for c in at], 300.0, rise))
        # Independently: the point (x, y, rise x) whose moment tau_O - p x f has no component
        # along the plane, as a linear solve.
        tau_o, f = wrench[:3] + np.cross(at, wrench[3:]), wrench[3:]
        basis = np.array([[1.0, 0.0, rise], [0.0, 1.0, 0.0]])  # p = basis.T @ (x, y)
        A = np.array([[-(tangents[i] @ np.cross(basis[j], f)) for j in range(2)]
                      for i in range(2)])
        b = -tangents @ tau_o
        np.testing.assert_allclose([x, y], np.linalg.solve(A, b), rtol=0, atol=1e-12)
