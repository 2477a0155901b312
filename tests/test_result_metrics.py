"""RunResult save/load and the metrics against hand computations."""

import json

import numpy as np
import pytest

from smclab.analysis.metrics import chattering_index, compute_metrics, mrse, rms
from smclab.diagrams.result import RunResult


def small_result(**extra):
    time = np.array([0.0, 0.5, 1.0, 1.5])
    q_desired = np.zeros((4, 2))
    q = np.array([[3.0, 4.0], [0.0, 1.0], [1.0, 0.0], [0.0, 0.0]])
    control = np.array([[0.0, 1.0], [2.0, -1.0], [2.0, 1.0], [0.0, 1.0]])
    return RunResult(time=time, q=q, v=np.zeros((4, 2)), q_desired=q_desired,
                     v_desired=np.zeros((4, 2)), control=control,
                     disturbance=np.ones((4, 2)), joint_names=("a", "b"),
                     metadata={"setup": "test", "gains": {"k": [1.0, 2.0]}}, **extra)


def test_mrse_is_eq12_by_hand():
    result = small_result()
    # norms of the error rows: 5, 1, 1, 0
    assert mrse(result) == pytest.approx((5 + 1 + 1 + 0) / 4)
    assert mrse(result, t_start=1.0) == pytest.approx(0.5)


def test_rms_per_joint_by_hand():
    values = rms(small_result())
    assert values["a"] == pytest.approx(np.sqrt((9 + 0 + 1 + 0) / 4))
    assert values["b"] == pytest.approx(np.sqrt((16 + 1 + 0 + 0) / 4))


def test_chattering_is_total_variation_per_second():
    # joint a: |2| + 0 + |-2| = 4; joint b: 2 + 2 + 0 = 4; over 1.5 s
    assert chattering_index(small_result()) == pytest.approx(8 / 1.5)


def test_metrics_dictionary():
    metrics = compute_metrics(small_result())
    assert set(metrics) >= {"mrse", "rms", "chattering", "fell"}
    json.dumps(metrics)


def test_save_load_round_trip_without_loss(tmp_path):
    base_position = np.arange(12.0).reshape(4, 3)
    result = small_result(zmp=np.ones((4, 2)), cop=np.zeros((4, 2)),
                          base_position=base_position, fell=True, fall_time=1.25)
    path = tmp_path / "run.npz"
    result.save(path)
    back = RunResult.load(path)
    for name in ("time", "q", "v", "q_desired", "v_desired", "control", "disturbance", "zmp",
                 "cop", "base_position"):
        np.testing.assert_array_equal(getattr(back, name), getattr(result, name))
    assert back.joint_names == ("a", "b")
    assert back.fell is True and back.fall_time == 1.25
    assert back.metadata == result.metadata
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"]  # no temporary left behind


def test_npz_keys_follow_the_contract(tmp_path):
    small_result().save(tmp_path / "run.npz")
    with np.load(tmp_path / "run.npz") as data:
        assert set(data.files) >= {"time", "q", "v", "q_desired", "v_desired", "control",
                                   "disturbance", "joint_names", "fell", "fall_time",
                                   "metadata"}
        assert np.isnan(data["fall_time"])


def test_wrong_shapes_are_rejected():
    with pytest.raises(ValueError, match="control"):
        RunResult(time=np.zeros(3), q=np.zeros((3, 2)), v=np.zeros((3, 2)),
                  q_desired=np.zeros((3, 2)), v_desired=np.zeros((3, 2)),
                  control=np.zeros((3, 1)), disturbance=np.zeros((3, 2)), joint_names="ab")
