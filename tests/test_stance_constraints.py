"""systems/stance_constraints.py: the stance rows and wrench layout NominalModel mixes in."""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from smclab.diagrams import get_robot
from smclab.systems.foot_contact import FLAT, HEEL, TOE
from smclab.systems.inverse_dynamics import NominalModel
from smclab.systems.stance_constraints import StanceConstraints


def test_wrenches_lay_out_a_flat_foot_and_an_edge_foot_by_hand():
    lam = np.array([1.0, 2.0, 3.0, 4.0, 5.0])  # flat: [tau_y, f_x, f_z]; edge: [f_x, f_z]
    wrenches = StanceConstraints._wrenches(((0, FLAT), (1, TOE)), lam).reshape(2, 6)
    np.testing.assert_array_equal(wrenches, [[0, 1, 0, 2, 0, 3], [0, 0, 0, 4, 0, 5]])
    np.testing.assert_array_equal(
        StanceConstraints._wrenches(((1, HEEL),), lam[:2]), [0, 0, 0, 1, 0, 2])


def test_a_flat_foots_rows_are_drakes_jacobian_and_bias_at_its_contact_point():
    model = get_robot("exo").nominal_model()
    assert isinstance(model, NominalModel) and isinstance(model, StanceConstraints)
    plant, context = model.plant, model.context
    rng = np.random.default_rng(3)
    plant.SetPositions(context, plant.GetPositions(context) + rng.normal(0, 0.1,
                                                                         plant.num_positions()))
    plant.SetVelocities(context, rng.normal(0, 0.5, plant.num_velocities()))
    J, bias = model.constraint([False, True])
    frame, offset = model._frames[1]
    world = plant.world_frame()
    kv = JacobianWrtVariable.kV
    np.testing.assert_array_equal(
        J, plant.CalcJacobianSpatialVelocity(context, kv, frame, offset, world, world))
    np.testing.assert_array_equal(bias, plant.CalcBiasSpatialAcceleration(
        context, kv, frame, offset, world, world).get_coeffs())
    assert model.constraint([False, False])[0].shape == (0, plant.num_velocities())
