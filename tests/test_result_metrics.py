"""RunResult save/load and the metrics against hand computations."""

import json

import numpy as np
import pytest

from smclab.analysis.metrics import (
    chattering_index,
    chattering_power_share,
    compute_metrics,
    mrse,
    rms,
    sign_change_rate,
)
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


def _signal(time, control, setup="test"):
    control = np.asarray(control, dtype=float).reshape(len(time), -1)
    n = control.shape[1]
    zeros = np.zeros_like(control)
    return RunResult(time=time, q=zeros, v=zeros, q_desired=zeros, v_desired=zeros,
                     control=control, disturbance=zeros,
                     joint_names=tuple(f"j{i}" for i in range(n)), metadata={"setup": setup})


def test_total_variation_of_a_sine_is_4_a_f_per_second():
    # Over whole periods a sine of amplitude A rises and falls by 2 A twice per period.
    time = np.linspace(0.0, 2.0, 20001)
    result = _signal(time, 1.5 * np.sin(2 * np.pi * 3.0 * time))
    assert chattering_index(result) == pytest.approx(4 * 1.5 * 3.0, rel=1e-6)


def test_power_share_of_a_sine_is_all_below_or_all_above_the_bandwidth():
    time = np.arange(0.0, 3.3, 1e-3)  # not a whole number of periods
    result = _signal(time, np.column_stack([2.0 * np.sin(2 * np.pi * 5.0 * time + 0.3),
                                            0.5 * np.cos(2 * np.pi * 5.0 * time)]) + 4.0)
    assert chattering_power_share(result, 20.0) < 1e-4
    assert chattering_power_share(result, 1.0) > 1 - 2e-3  # the trend took a little
    # A line alone has no power left once its trend is removed.
    assert chattering_power_share(_signal(time, 3.0 + 2.0 * time), 1.0) == 0.0
    # Two joints, 5 Hz and 50 Hz with equal amplitudes: half the power is above 20 Hz.
    mixed = _signal(time, np.column_stack([np.sin(2 * np.pi * 5.0 * time),
                                           np.sin(2 * np.pi * 50.0 * time)]))
    assert chattering_power_share(mixed, 20.0) == pytest.approx(0.5, abs=2e-3)


def test_sign_changes_of_a_square_wave_are_2_f_per_second_and_zeros_do_not_count():
    time = np.arange(0.0, 2.0, 1e-3) + 5e-4  # off the square wave's edges
    f = 5.0
    square = np.where(np.sin(2 * np.pi * f * time) > 0, 1.0, -1.0)
    # 2 f T - 1 edges inside the window (20 half-periods), over the window's length.
    assert sign_change_rate(_signal(time, square)) == pytest.approx(
        (2 * f * 2.0 - 1) / (time[-1] - time[0]))
    assert sign_change_rate(_signal(time, square)) == pytest.approx(2 * f, rel=0.06)
    short = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    # Exact zeros are skipped: +, 0, + is no change; +, 0, - one; per joint, averaged.
    controls = np.array([[1.0, 1.0], [0.0, 0.0], [1.0, -1.0], [0.0, -2.0], [0.0, 3.0]])
    assert sign_change_rate(_signal(short, controls)) == pytest.approx((0 + 2) / 2 / 4.0)


def test_metrics_use_the_robots_bandwidth_and_keep_the_other_keys():
    time = np.arange(0.0, 1.0, 1e-3)
    control = np.sin(2 * np.pi * 10.0 * time)
    arm = compute_metrics(_signal(time, control, setup="arm"))
    assert arm["chattering_bandwidth"] == 3.0  # models/arm/robot.yaml
    assert arm["chattering_power_share"] > 0.99
    assert compute_metrics(_signal(time, control, setup="nao"))["chattering_power_share"] < 0.01
    unknown = compute_metrics(_signal(time, control))
    assert unknown["chattering_power_share"] is None
    assert compute_metrics(_signal(time, control), bandwidth_hz=3.0)[
        "chattering_power_share"] == arm["chattering_power_share"]
    assert unknown["chattering"] == chattering_index(_signal(time, control))
    assert unknown["sign_changes_per_s"] == sign_change_rate(_signal(time, control))
    json.dumps(arm)


def test_a_registered_robot_whose_description_does_not_load_is_an_error_not_no_bandwidth(
        tmp_path):
    from smclab.diagrams.robots import register_robot, unregister_robot

    (tmp_path / "robot.yaml").write_text("summary: a robot\nnot_a_key: 1\n")
    register_robot("broken_description", tmp_path)
    try:
        signal = _signal(np.arange(0.0, 1.0, 1e-3), np.zeros(1000), setup="broken_description")
        with pytest.raises(ValueError, match="not_a_key"):
            compute_metrics(signal)
    finally:
        unregister_robot("broken_description")
