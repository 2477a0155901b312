"""The closed-loop walk: the issue's 10 s acceptance run, ZMP-CoP agreement, the disturbance."""

import numpy as np
import pytest

from smclab.diagrams.exo import run_exo, walk_plan
from smclab.diagrams.exo_setup import walk_metrics


@pytest.fixture(scope="module")
def walk():
    return run_exo("pd", duration=10.0, progress=False)


def test_ten_second_walk(walk):
    m = walk_metrics(walk)
    assert not walk.fell
    assert m["steps"] >= 8
    assert m["distance"] > 1.0
    # The hip stays near its planned height (0.88 m).
    assert np.all(np.abs(walk.base_position[:, 2] - 0.88) < 0.03)
    assert np.max(np.sqrt(np.mean(walk.error**2, axis=0))) < 0.05
    # Each foothold lands within 3 cm of its plan (footholds at multiples of the step length).
    step = walk.metadata["gait"]["step_length"]
    xs = np.array([x for _, _, x in walk.metadata["walk"]["footholds"]])
    np.testing.assert_allclose(xs, step * np.arange(2, 2 + xs.size), atol=0.03)


def test_zmp_and_cop_agree_while_a_foot_is_flat(walk):
    m = walk_metrics(walk)
    assert m["flat_samples"] > 0.6 * walk.time.size
    assert m["zmp_cop_gap_mean"] < 1e-3
    assert m["zmp_cop_gap_p95"] < 2e-3


def test_result_round_trip(walk, tmp_path):
    walk.save(tmp_path / "run.npz")
    from smclab.analysis.result import RunResult

    loaded = RunResult.load(tmp_path / "run.npz")
    np.testing.assert_array_equal(loaded.zmp, walk.zmp)
    np.testing.assert_array_equal(loaded.cop, walk.cop)
    assert loaded.metadata["walk"]["steps"] == walk.metadata["walk"]["steps"]


def test_disturbance_is_a_percentage_of_peak_nominal_torque():
    from smclab.diagrams.exo import make_nominal_model, peak_nominal_torques

    plan = walk_plan(10.0)
    result = run_exo("pd", duration=0.5, plan=plan, disturbance=20.0, seed=4, progress=False)
    peaks = peak_nominal_torques(plan, make_nominal_model())
    level = np.max(np.abs(result.disturbance), axis=0)
    assert np.all(level > 0)
    assert np.all(level <= 0.2 * peaks + 1e-9)
    again = run_exo("pd", duration=0.2, plan=plan, disturbance=20.0, seed=4, progress=False)
    np.testing.assert_array_equal(again.disturbance, result.disturbance[:again.time.size])
