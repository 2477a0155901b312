"""The nominal model's mass edits (``systems/model_masses.py``) against the plant's own masses."""

import numpy as np
import pytest
from pydrake.multibody.tree import BodyIndex

from smclab.diagrams import get_robot
from smclab.systems.model_masses import set_body_masses


def _masses(model):
    plant = model.plant
    return {plant.get_body(BodyIndex(i)).name():
            plant.get_body(BodyIndex(i)).CalcSpatialInertiaInBodyFrame(model.context)
            for i in range(plant.num_bodies())}


def test_scale_masses_scales_every_mass_and_keeps_each_centre_and_unit_inertia():
    before = _masses(get_robot("arm").nominal_model())
    model = get_robot("arm").nominal_model()
    assert model.default_parameters
    after = _masses(model.scale_masses(1.25))
    assert not model.default_parameters
    moved = [name for name, M in before.items() if M.get_mass() > 0]
    assert moved
    for name in moved:
        assert after[name].get_mass() == pytest.approx(1.25 * before[name].get_mass(), rel=1e-15)
        np.testing.assert_array_equal(after[name].get_com(), before[name].get_com())
        np.testing.assert_allclose(after[name].get_unit_inertia().CopyToFullMatrix3(),
                                   before[name].get_unit_inertia().CopyToFullMatrix3(),
                                   rtol=1e-14, atol=1e-15)


def test_a_unit_scale_keeps_the_default_parameters():
    model = get_robot("arm").nominal_model().scale_masses(1.0)
    assert model.default_parameters


@pytest.mark.parametrize("factor", [0.0, -1.0, float("nan"), float("inf")])
def test_a_bad_scale_is_refused(factor):
    with pytest.raises(ValueError, match="mass factor"):
        get_robot("arm").nominal_model().scale_masses(factor)


def test_set_masses_sets_the_named_body_and_refuses_a_body_the_plant_lacks():
    model = get_robot("arm").nominal_model()
    name = next(n for n, M in _masses(model).items() if M.get_mass() > 0)
    assert model.set_masses({name: 3.5}) is model and not model.default_parameters
    assert _masses(model)[name].get_mass() == 3.5
    with pytest.raises(ValueError, match=r"no body 'not_a_link'"):
        set_body_masses(model.plant, model.context, {"not_a_link": 1.0})
