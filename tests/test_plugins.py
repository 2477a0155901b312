"""Laws and robots from other distributions and folders reach every command.

A throwaway distribution (``tests/data/toy_plugin``: a package and its ``.dist-info`` with
``smclab.laws`` and ``smclab.robots`` entry points) is put on ``PYTHONPATH`` of a fresh
``smclab`` process, as an installed distribution is on ``sys.path``.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PLUGIN = Path(__file__).parent / "data" / "toy_plugin"


def _smclab(args, env, cwd):
    return subprocess.run([sys.executable, "-m", "smclab.experiments.cli", *args], env=env,
                          cwd=cwd, capture_output=True, text=True, timeout=600)


@pytest.fixture
def plugin_env(tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(PLUGIN), env.get("PYTHONPATH")) if p)
    return env


def test_a_plugin_law_and_robot_reach_list_run_tune_and_the_matrix(plugin_env, tmp_path):
    listing = _smclab(["list"], plugin_env, tmp_path)
    assert listing.returncode == 0, listing.stderr
    assert "toy_p" in listing.stdout and "a plugin's pendulum" in listing.stdout
    ran = _smclab(["run", "pendulum", "--duration", "1.0", "--out", "run", "--quiet"],
                  plugin_env, tmp_path)
    assert ran.returncode == 0, ran.stderr
    metrics = json.loads((tmp_path / "run" / "metrics.json").read_text())
    assert metrics["diverged"] is None and metrics["mrse"] < 0.1
    assert "law: toy_p" in (tmp_path / "run" / "scenario.yaml").read_text()
    on_arm = _smclab(["run", "arm", "--controller", "toy_p", "--gain", "kp=50",
                      "--gain", "kd=2", "--duration", "0.5", "--out", "arm", "--quiet"],
                     plugin_env, tmp_path)
    assert on_arm.returncode == 0, on_arm.stderr
    tuned = _smclab(["tune", "pendulum", "--controller", "toy_p", "--optimizer", "pso",
                     "--out", "tune", "--quiet"], plugin_env, tmp_path)
    assert tuned.returncode == 0, tuned.stderr
    result = json.loads((tmp_path / "tune" / "result.json").read_text())
    assert result["setup"] == "pendulum" and set(result["x"]) == {"kp", "kd"}
    assert result["evaluations"] == 2 and result["cost"] is not None
    matrix = subprocess.run([sys.executable, "-c", MATRIX], env=plugin_env, cwd=tmp_path,
                            capture_output=True, text=True, timeout=600)
    assert matrix.returncode == 0, matrix.stderr
    assert "| pendulum | toy_p | 1 | " in matrix.stdout
    assert "| pendulum | pd | 1 | " in matrix.stdout


#: The matrix study holds the plugin's robot and law on every side; its pendulum row runs
#: and the report renders it.
MATRIX = """
import dataclasses
from smclab.experiments.report import render
from smclab.experiments.study import load_study, run_study
study = load_study("matrix")
ids = {run.id for run in study.runs}
assert {"arm-toy_p", "pendulum-pd", "pendulum-toy_p", "ur5e-toy_p"} <= ids, sorted(ids)
pendulum = [run for run in study.runs if run.id.startswith("pendulum-")
            and run.id.split("-", 1)[1] in ("pd", "toy_p")]
run_study(dataclasses.replace(study, runs=pendulum), "out", quick=True)
print(render("out"))
"""


def test_without_the_plugin_its_law_is_unknown(tmp_path):
    out = _smclab(["run", "arm", "--controller", "toy_p"], dict(os.environ), tmp_path)
    assert out.returncode == 2 and "unknown controller 'toy_p'" in out.stderr


def test_adding_a_robot_is_one_folder_of_two_files(tmp_path):
    """DESIGN.md's "How to add a robot": a folder with its URDF and robot.yaml on
    SMCLAB_ROBOT_PATH, and nothing else, runs and tunes."""
    robots = tmp_path / "robots"
    shutil.copytree(PLUGIN / "toy_smclab" / "pendulum", robots / "swing")
    assert sorted(p.name for p in (robots / "swing").iterdir()) == ["pendulum.urdf",
                                                                    "robot.yaml"]
    text = (robots / "swing" / "robot.yaml").read_text()
    (robots / "swing" / "robot.yaml").write_text(
        text.replace("[toy_p]", "[pd]").replace("toy_p: {kp: 40.0, kd: 4.0}",
                                                 "pd: {kp: 40.0, kd: 4.0}"))
    env = dict(os.environ, SMCLAB_ROBOT_PATH=str(robots))
    ran = _smclab(["run", "swing", "--duration", "1.0", "--out", "run", "--quiet"], env,
                  tmp_path)
    assert ran.returncode == 0, ran.stderr
    assert json.loads((tmp_path / "run" / "metrics.json").read_text())["mrse"] < 0.1
    tuned = _smclab(["tune", "swing", "--controller", "smc", "--optimizer", "hs",
                     "--population", "2", "--iterations", "2", "--out", "tune", "--quiet"],
                    env, tmp_path)
    assert tuned.returncode == 0, tuned.stderr
