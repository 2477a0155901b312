"""The NAO's search box (``robot.yaml`` ``tuning.bounds``): its rules, and every law's NAO
defaults inside it, so ``smclab tune nao`` starts from them."""

import numpy as np
import pytest

from smclab.diagrams import get_robot
from smclab.systems.controllers.registry import get_law, laws
from smclab.tuning.costs import tracking_cost
from smclab.tuning.evaluate import check_start

SLOPES = {"rise": "alpha1", "smc": "lam", "astsmc": "lam", "smc_implicit": "lam",
          "super_twisting_implicit": "lam", "tde": "beta"}


@pytest.mark.parametrize("law", laws())
def test_every_nao_default_lies_inside_its_search_box(law):
    robot = get_robot("nao")
    gains = robot.gains(get_law(law).name)
    names = tuple(gains.BOUNDS)
    cost = tracking_cost("nao", law, names)
    # Raises naming the gain when a default (its profile's mean) lies outside.
    start = check_start(gains.to_vector(names), *cost.bounds(), names)
    np.testing.assert_array_equal(start, gains.to_vector(names))


@pytest.mark.parametrize("law, gain", SLOPES.items())
def test_a_sliding_slope_is_searched_up_to_the_cycles_nyquist_frequency(law, gain):
    robot = get_robot("nao")
    lower, upper = tracking_cost("nao", law, (gain,)).bounds()
    assert upper[0] == pytest.approx(np.pi / robot.period, abs=0.5)
    # The stock servo's own slope Kp / Kd (200 1/s on the hips, knees and ankle rolls) and
    # the defaults' mean both lie under it.
    servo = robot.gains("pd")
    assert lower[0] < servo.kp / servo.kd < upper[0]
    assert lower[0] < robot.gains(law).to_vector((gain,))[0] < upper[0]


def test_the_smc_layer_is_searched_to_half_the_servos_linear_gain():
    robot = get_robot("nao")
    gains, servo = robot.gains("smc"), robot.gains("pd")
    lower, upper = tracking_cost("nao", "smc", ("phi",)).bounds()
    # K / phi is the law's linear gain inside the layer: the servo's Kd at the rule's phi.
    np.testing.assert_allclose(np.asarray(gains.k) / gains.phi, servo.kd, rtol=1e-3)
    rule = float(np.max(np.asarray(gains.k) / servo.kd))
    assert (lower[0], upper[0]) == (0.0, pytest.approx(2 * rule))
