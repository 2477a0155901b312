"""A diverging run stops with ``SimulationDiverged`` (time, joints, what was logged); the CLI
says so in one line, exits 1 and keeps the logs marked as diverged; a tuner counts it inf."""

import json

import numpy as np
import pytest

from smclab.diagrams import SimulationDiverged, build_closed_loop, make_scenario, run
from smclab.diagrams.result import RunResult
from smclab.diagrams.simulate import SPEED_FACTOR, TORQUE_FACTOR, physical_bounds
from smclab.experiments.cli import main
from smclab.tuning.costs import TrackingCost
from smclab.tuning.evaluate import SafeCost

WILD = {"c1": 3e5, "c2": 1e5}  # twisting gains four orders above the paper's


def test_physical_bounds_come_from_the_urdf_limits():
    speed, torque = physical_bounds(build_closed_loop(make_scenario("exo", "pd", duration=0.1)))
    assert np.allclose(speed, SPEED_FACTOR * 8.0)
    assert sorted(set(torque / TORQUE_FACTOR)) == [250.0, 300.0]
    arm = build_closed_loop(make_scenario("arm", "pd", duration=0.1))  # no limits in its URDF
    speed, torque = physical_bounds(arm)
    assert np.all(speed == arm.robot.max_joint_speed)
    assert np.all(torque == arm.robot.max_joint_torque)


def test_a_torque_far_beyond_the_actuator_is_divergence():
    with pytest.raises(SimulationDiverged, match="torque .* beyond the bound") as caught:
        run("arm", "twisting", WILD, duration=1.0, progress=False)
    error = caught.value
    assert error.reason == "torque" and 0 < error.time < 0.1
    assert error.joints and set(error.joints) <= {"joint1", "joint2", "joint3"}
    assert error.result.time[-1] == pytest.approx(error.time)  # stopped there, logs kept
    assert np.max(np.abs(error.result.control)) > 1e4
    description = error.describe()
    assert description["time"] == error.time and description["reason"] == "torque"


def test_a_normal_run_stays_within_the_bounds():
    result = run("arm", "twisting", duration=0.5, progress=False)
    assert np.max(np.abs(result.control)) < 1e4 and result.time[-1] == pytest.approx(0.5)


def test_the_cli_exits_1_in_one_line_and_keeps_the_log(tmp_path, capsys):
    out = tmp_path / "wild"
    status = main(["run", "arm", "--controller", "twisting", "--gain", "c1=3e5", "--gain",
                   "c2=1e5", "--duration", "1", "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert status == 1 and err.count("\n") == 1, err
    assert err.startswith("smclab: simulation diverged: torque") and str(out) in err
    assert {p.name for p in out.iterdir()} == {"run.npz", "scenario.yaml", "metrics.json"}
    metrics = json.loads((out / "metrics.json").read_text(),
                         parse_constant=lambda name: pytest.fail(f"bare {name}"))
    assert metrics["diverged"]["reason"] == "torque" and metrics["diverged"]["joints"]
    logged = RunResult.load(out / "run.npz")
    assert logged.time[-1] == pytest.approx(metrics["diverged"]["time"])
    assert main(["run", "arm", "--controller", "twisting", "--duration", "0.2", "--out",
                 str(out), "--quiet"]) == 0
    assert json.loads((out / "metrics.json").read_text())["diverged"] is None


def test_a_tuner_counts_a_diverging_candidate_as_inf():
    cost = SafeCost(TrackingCost("twisting", ("c1", "c2"), duration=0.2))
    assert cost(np.array([3e5, 1e5])) == (float("inf"), "SimulationDiverged")
    value, failure = cost(np.array([32.0, 18.2]))
    assert np.isfinite(value) and failure is None
