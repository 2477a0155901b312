"""The exo's defaults for the model-free and implicit laws: their rules (``robot.yaml``'s
comments) and the 10 s gait each walks with them, the law x robot matrix's run."""

import numpy as np
import pytest

from smclab.diagrams import get_robot, run
from smclab.diagrams.robots.exo import peak_nominal_torques


@pytest.fixture(scope="module")
def exo():
    robot = get_robot("exo")
    return robot, robot.effort_limits(robot.kinematics_plant())


def test_twisting_spans_the_peak_nominal_torque_to_the_effort_limit(exo):
    robot, limits = exo
    gains = robot.gains("twisting")
    peaks = peak_nominal_torques(robot.plan("", 10.0, None).source, robot.nominal_model())
    c1, c2 = np.asarray(gains.c1), np.asarray(gains.c2)
    np.testing.assert_allclose(c1 - c2, peaks, rtol=5e-3)
    np.testing.assert_allclose(c1 + c2, limits, rtol=5e-3)
    assert np.all(c1 + c2 <= limits)


def test_implicit_twisting_holds_eight_tenths_of_the_effort_limit(exo):
    robot, limits = exo
    gains = robot.gains("twisting_implicit")
    np.testing.assert_allclose(gains.c2, 0.1 * limits)
    np.testing.assert_allclose(np.asarray(gains.c1) - gains.c2, 0.8 * limits)


def test_rise_damping_is_the_pds_and_alpha1_keeps_its_rules_profile(exo):
    robot, _ = exo
    rise, pd = robot.gains("rise"), robot.gains("pd")
    np.testing.assert_allclose(np.asarray(rise.ks) + 1.0, pd.kd)
    rule = np.asarray(pd.kp) / pd.kd - 5.0  # alpha1 + alpha2 = kp / kd at alpha2 = 5
    ratio = np.asarray(rise.alpha1) / rule
    np.testing.assert_allclose(ratio, ratio.mean(), rtol=5e-3)


@pytest.mark.parametrize("law, rms", [("rise", 0.045), ("twisting", 0.01),
                                      ("twisting_implicit", 0.015), ("tde", 0.015)])
def test_the_default_walks_the_10_s_gait(law, rms):
    result = run("exo", law, progress=False)  # the robot's default disturbance: none
    assert not result.fell, result.fall_time
    assert np.sqrt(np.mean(result.error[result.time >= 1.0] ** 2)) < rms
