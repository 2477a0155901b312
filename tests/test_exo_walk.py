"""A short closed-loop walk: it walks, it does not fall, and ZMP and CoP agree."""

import numpy as np
import pytest

from smclab.diagrams.exo import run_exo, walk_plan
from smclab.diagrams.exo_setup import walk_metrics


@pytest.fixture(scope="module")
def walk():
    # The first 3.2 s of the 10 s walk: start, two steps.
    return run_exo("pd", duration=3.2, plan=walk_plan(10.0), progress=False)


def test_walks_without_falling(walk):
    m = walk_metrics(walk)
    assert not walk.fell
    assert m["steps"] >= 2
    assert m["distance"] > 0.5
    # The hip stays near its planned height (0.88 m) and the trunk upright.
    assert np.all(np.abs(walk.base_position[:, 2] - 0.88) < 0.03)
    assert np.max(np.sqrt(np.mean(walk.error**2, axis=0))) < 0.05


def test_zmp_and_cop_agree_while_a_foot_is_flat(walk):
    m = walk_metrics(walk)
    assert m["flat_samples"] > 0.8 * walk.time.size
    assert m["zmp_cop_gap_mean"] < 1e-3
    assert m["zmp_cop_gap_p95"] < 2e-3


def test_result_round_trip(walk, tmp_path):
    walk.save(tmp_path / "run.npz")
    from smclab.diagrams.result import RunResult

    loaded = RunResult.load(tmp_path / "run.npz")
    np.testing.assert_array_equal(loaded.zmp, walk.zmp)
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
