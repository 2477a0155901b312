"""Kajita preview control: cart-table consistency, agreement with Drake's ZmpPlanner, and the
planned ZMP inside the support polygon."""

import numpy as np
import pytest

from smclab.planning.nao.preview import GRAVITY, PreviewController
from smclab.planning.nao.walk import WalkParameters, plan_walk, zmp_margins, zmp_planner_com

#: Largest CoM difference accepted between the preview controller and Drake's ZmpPlanner (m).
#: Both track the same ZMP reference closely (preview: Qe = 1, R = 1e-6 on the jerk; Drake's
#: LQR: Qy = I, R = 1e-5 on the acceleration), so their CoM plans differ by ~0.3 mm.
ZMP_PLANNER_TOLERANCE = 1e-3


@pytest.fixture(scope="module", params=["straight", "right"])
def plan(request):
    return plan_walk(request.param)


@pytest.mark.parametrize("scenario", ["straight", "right"])
def test_preview_com_agrees_with_drake_zmp_planner(scenario):
    # The preview controller against Drake's on the sawtooth reference itself; the multibody
    # passes add sharp corrections that the two planners' different weights smooth apart.
    plan = plan_walk(scenario, WalkParameters(zmp_iterations=0))
    drake_com = zmp_planner_com(plan)
    deviation = np.max(np.abs(drake_com - plan.com[:, :2]))
    assert deviation < ZMP_PLANNER_TOLERANCE
    # Not trivially equal: the CoM actually travels and sways.
    assert np.ptp(plan.com[:, 1]) > 0.02


def test_planned_zmp_stays_inside_the_support_polygon(plan):
    margins = zmp_margins(plan)
    assert margins.min() > 0.005  # at least 5 mm inside, every 10 ms sample


def test_planned_zmp_tracks_the_reference(plan):
    # The cart-table ZMP tracks the reference handed to the preview controller, and the whole
    # model's ZMP of the planned motion tracks the ZMP reference itself (Kajita 2003, sec. 4).
    handed = plan.zmp_planned - plan.zmp_reference - plan.zmp_correction
    assert np.sqrt(np.mean(np.sum(handed**2, axis=1))) < 0.005
    assert np.max(np.abs(plan.zmp_multibody - plan.zmp_reference)) < 0.01


def test_multibody_passes_correct_the_cart_table_plan():
    def error(iterations):
        walk = plan_walk("straight", WalkParameters(zmp_iterations=iterations))
        rows = walk.times > 1.0
        return np.sqrt(np.mean(np.sum((walk.zmp_multibody - walk.zmp_reference)[rows] ** 2, 1)))

    uncorrected, corrected = error(0), error(2)
    assert uncorrected > 0.008  # the legs' own motion: about 12 mm RMS off the reference
    assert corrected < 0.25 * uncorrected


def test_cart_table_output_is_com_minus_height_over_g_times_acceleration():
    controller = PreviewController(dt=0.01, com_height=0.26)
    t = np.arange(0, 4, 0.01)
    ref = np.where(t < 1.0, 0.0, 0.05)
    com, velocity, acceleration, zmp = controller.plan(ref)
    np.testing.assert_allclose(zmp, com - 0.26 / GRAVITY * acceleration, atol=1e-12)
    np.testing.assert_allclose(np.diff(com), 0.01 * velocity[:-1] + 0.5e-4 * acceleration[:-1]
                               + np.diff(acceleration) * 1e-4 / 6, atol=1e-12)
    # The preview starts moving the CoM before the step of the ZMP, and settles on it.
    assert com[90] > 1e-3 and com[-1] == pytest.approx(0.05, abs=1e-4)


def test_preview_gains_decay_over_the_window():
    controller = PreviewController(dt=0.01, com_height=0.26, preview_time=1.6)
    gd = np.abs(controller.Gd)
    assert controller.num_preview == 160
    assert gd[-1] < 1e-3 * gd[0]


@pytest.mark.parametrize("name", ["dt", "com_height", "preview_time", "qe", "r"])
def test_bad_preview_parameters_raise(name):
    with pytest.raises(ValueError, match=name):
        PreviewController(**{name: -1.0})
