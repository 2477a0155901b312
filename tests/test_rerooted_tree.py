"""The re-rooted walker behind the C++ stance models (``systems/rerooted_tree.py``)."""

import numpy as np
import pytest

from smclab.diagrams import get_robot
from smclab.systems.rerooted_tree import rerooted_plant


def _total_mass(plant, context):
    return sum(plant.get_body(i).CalcSpatialInertiaInBodyFrame(context).get_mass()
               for i in plant.GetBodyIndices(plant.GetModelInstanceByName("exo7")))


@pytest.mark.parametrize("factor", [1.0, 1.2])
def test_the_tree_takes_the_inertias_of_the_context_it_is_given(factor):
    """The tree carries the model's (mass-scaled) bodies, not the plant's defaults: the bug by
    which a model +20 % ran with the exact masses in single support."""
    model = get_robot("exo").nominal_model().scale_masses(factor)
    plant = model.plant
    tree = rerooted_plant(plant, "left_foot", np.zeros(3), model.context)
    tree_mass = sum(tree.get_body(i).default_mass() for i in tree.GetBodyIndices(
        tree.GetModelInstanceByName("DefaultModelInstance")))
    exact = _total_mass(plant, plant.CreateDefaultContext())
    assert tree_mass == pytest.approx(factor * exact, rel=1e-12)
    assert tree.num_actuators() == plant.num_actuators()
    assert {tree.get_joint_actuator(a).name() for a in tree.GetJointActuatorIndices()} == {
        plant.get_joint_actuator(a).joint().name() for a in plant.GetJointActuatorIndices()}
