"""The stock-PD NAO walks the issue's scenarios on the uneven carpet (full 14 s runs)."""

import subprocess
import sys

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.result import RunResult
from smclab.experiments.setups import get_setup


def walk(scenario, duration=14.0, **options):
    return run("nao", "pd", scenario=scenario, duration=duration, progress=False, **options)


@pytest.fixture(scope="module")
def straight():
    return walk("straight")


@pytest.fixture(scope="module")
def right():
    return walk("right")


def test_straight_walks_20_steps_and_half_a_metre_without_falling(straight):
    metrics = get_setup("nao").metrics(straight)
    assert not straight.fell
    assert metrics["steps"] >= 20  # detected touchdowns, each a step from its last foothold
    assert metrics["distance_forward"] >= 0.5
    assert straight.base_position[:, 2].min() > 0.25  # the torso never sagged towards a fall


def test_right_side_steps_30_cm_without_falling(right):
    # 12 side steps of 27 mm (WalkParameters.side_step) plan 0.324 m to the right.
    metrics = get_setup("nao").metrics(right)
    assert not right.fell
    assert metrics["steps"] >= 20
    assert metrics["distance_right"] >= 0.3


def test_hip_yaw_pitch_angles_stay_equal_during_the_walk(straight):
    assert straight.metadata["result"]["coupler_max_error"] < 1e-4
    # The left one is servoed to zero but does move under the walk's loads.
    assert np.max(np.abs(straight.q[:, 0])) > 1e-3


def test_walk_tracks_its_references_and_logs_contacts(straight, tmp_path):
    rms = np.sqrt(np.mean(straight.error[straight.time > 1.0] ** 2, axis=0))
    assert np.all(rms < 0.05)  # radians, every joint
    cop = straight.cop[~np.isnan(straight.cop[:, 0])]
    assert cop.shape[0] > 0.95 * straight.time.size  # feet on the carpet nearly always
    straight.save(tmp_path / "run.npz")
    loaded = RunResult.load(tmp_path / "run.npz")
    np.testing.assert_array_equal(loaded.base_position, straight.base_position)
    assert loaded.metadata["walk"]["num_steps"] == 24


def test_multibody_zmp_agrees_with_the_contact_cop(straight):
    # DESIGN section 5: on (nearly) flat ground the two are the same point; the carpet's 0-3 mm
    # tiles and the impacts leave a small difference.
    both = ~np.isnan(straight.cop[:, 0]) & ~np.isnan(straight.zmp[:, 0])
    distance = np.linalg.norm(straight.zmp[both] - straight.cop[both], axis=1)
    assert np.median(distance) < 2e-3
    assert np.percentile(distance, 90) < 1e-2


def test_disturbance_percent_only_scales_the_kick():
    with pytest.raises(ValueError, match="kicks"):
        walk("straight", duration=0.1, disturbance=50.0)
    with pytest.raises(ValueError, match="controller"):  # (tde is registered now)
        run("nao", "no_such_law", scenario="straight", duration=0.1, progress=False)
    # In the kicks scenario the percentage scales the ball's speed, so the impulse.
    half = build_closed_loop(make_scenario("nao", "pd", scenario="kicks", disturbance=50.0))
    assert half.metadata["kick"]["impulse"] == pytest.approx(0.45 * 1.5 * 0.75)


def test_kicks_reports_the_applied_impulses_and_whether_it_fell():
    result = walk("kicks", duration=4.6)
    kick = result.metadata["kick"]
    assert kick["times"] == (4.0, 10.0) or list(kick["times"]) == [4.0, 10.0]
    # One hit inside the horizon, delivered in full at the plant step.
    assert result.metadata["result"]["applied_impulse"] == pytest.approx(kick["impulse"],
                                                                         rel=1e-9)
    assert kick["impulse"] == pytest.approx(0.45 * 1.5 * 1.5)
    assert isinstance(result.fell, bool)
    assert result.fell == (not np.isnan(result.fall_time))


def test_unknown_scenario_exits_2():
    process = subprocess.run([sys.executable, "-m", "smclab.experiments.cli", "run", "nao",
                              "--scenario", "backwards", "--quiet"], capture_output=True,
                             text=True, timeout=120)
    assert process.returncode == 2
    assert "backwards" in process.stderr and len(process.stderr.strip().splitlines()) == 1


def test_unreachable_step_raises_before_simulating():
    from smclab.diagrams.robots.nao import NaoOptions
    from smclab.planning.nao.walk import WalkParameters

    # The NAO's plan takes its walk parameters from its options; make its stride too long.
    options = NaoOptions(walk=WalkParameters(step_length=0.3))
    with pytest.raises(ValueError, match="step_length"):
        build_closed_loop(make_scenario("nao", "pd", scenario="straight", options=options))


def test_a_modified_nao_is_measured_with_its_own_description():
    from smclab.analysis.walk import result_robot, steps
    from smclab.diagrams.robots.nao import NaoOptions
    from smclab.planning.nao.walk import WalkParameters

    # Short strides: a touchdown counts as a step from half the run's own step length.
    options = NaoOptions(walk=WalkParameters(step_length=0.005))
    result = walk("straight", duration=5.0, options=options)
    robot = result_robot(result)[0]
    assert robot.options.walk.step_length == 0.005 and robot.min_step == 0.0025
    assert steps(result) == steps(result, min_step=0.0025) >= 4
    # Measured against the default NAO's longer threshold, its steps would not count.
    assert get_robot("nao").min_step > robot.min_step
    assert steps(result, min_step=get_robot("nao").min_step) < steps(result)
