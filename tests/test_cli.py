"""The ``smclab`` command line: outputs, and one-line exit-2 errors for bad input."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest

from smclab.diagrams import get_robot
from smclab.diagrams.result import RunResult
from smclab.experiments.cli import main
from smclab.experiments.setups import available_setups
from smclab.systems.controllers.registry import LAWS


def run_cli(*args):
    """Run the console entry point in a subprocess; return (code, stdout, stderr)."""
    process = subprocess.run([sys.executable, "-m", "smclab.experiments.cli", *args],
                             capture_output=True, text=True, timeout=300)
    return process.returncode, process.stdout, process.stderr


def test_list_names_setups_and_controllers(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "arm" in out and "rise" in out and "twisting" in out
    # The law x robot matrix: one row per registered law, one mark per setup, "paper" exactly
    # where the setup's paper compares that law.
    setups = available_setups()
    mark = r"\s+(paper|yes|needs model)"
    for law in LAWS:
        rows = [re.match(rf"\s+{law}{mark * len(setups)}\s", line) for line in out.splitlines()]
        rows = [row for row in rows if row]
        assert len(rows) == 1, f"no matrix row for {law}"
        for name, value in zip(setups, rows[0].groups()):
            assert (value == "paper") == (law in get_robot(name).paper_laws), (law, name, value)


def test_run_writes_results(tmp_path, capsys):
    out = tmp_path / "twist"
    code = main(["run", "arm", "--controller", "twisting", "--duration", "0.5", "--gain",
                 "c1=30", "--out", str(out), "--quiet"])
    assert code == 0
    files = {p.name for p in out.iterdir()}
    assert {"run.npz", "metrics.json", "tracking.png", "control.png", "error.png"} <= files
    assert not any(name.startswith(".") for name in files)  # no temporaries left
    result = RunResult.load(out / "run.npz")
    assert result.metadata["gains"]["c1"] == 30.0
    assert result.metadata["setup"] == "arm" and result.metadata["controller"] == "twisting"
    assert result.time[-1] == pytest.approx(0.5)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["mrse"] == pytest.approx(
        float(np.mean(np.linalg.norm(result.error, axis=1))))
    assert set(metrics["rms"]) == {"joint1", "joint2", "joint3"}


@pytest.mark.parametrize("args,culprit", [
    (["run", "robot"], "robot"),
    (["run", "arm", "--controller", "pid"], "pid"),
    (["run", "arm", "--gain", "ks=-1"], "ks"),
    (["run", "arm", "--gain", "beta1=nan"], "beta1"),
    (["run", "arm", "--gain", "kz=3"], "kz"),
    (["run", "arm", "--gain", "ks"], "NAME=VALUE"),
    (["run", "arm", "--controller", "twisting", "--gain", "c2=40"], "c1"),
    (["run", "arm", "--duration", "-2"], "--duration"),
    (["run", "arm", "--duration", "inf"], "--duration"),
    (["run", "exo", "--scenario", "uphill"], "uphill"),
    (["run", "nao", "--duration", "1e9"], "600"),
    (["run", "nao", "--controller", "rise", "--gain", "ks=-3"], "ks"),
    (["run", "nao", "--disturbance", "50"], "kicks"),
    (["frobnicate"], "frobnicate"),
])
def test_bad_input_exits_2_with_one_line(args, culprit, tmp_path):
    code, stdout, stderr = run_cli(*args, *(["--out", str(tmp_path / "x")]
                                            if args[0] == "run" else []))
    assert code == 2
    lines = stderr.strip().splitlines()
    assert len(lines) == 1, stderr
    assert culprit in lines[0]
    assert not (tmp_path / "x").exists()  # nothing written, not even the folder


def test_unknown_setup_lists_the_valid_names():
    code, _, stderr = run_cli("run", "robot")
    assert code == 2 and "valid: arm" in stderr


def test_unknown_controller_lists_the_valid_names():
    code, _, stderr = run_cli("run", "arm", "--controller", "pid")
    assert code == 2 and "valid: pd, rise, twisting" in stderr


def test_any_registered_law_runs_on_the_arm(tmp_path):
    out = tmp_path / "pd"
    assert main(["run", "arm", "--controller", "pd", "--duration", "0.2", "--out", str(out),
                 "--quiet"]) == 0
    result = RunResult.load(out / "run.npz")
    assert result.metadata["controller"] == "pd" and result.time[-1] == pytest.approx(0.2)


def test_out_that_is_a_file_exits_2(tmp_path):
    target = tmp_path / "taken"
    target.write_text("keep me")
    code, _, stderr = run_cli("run", "arm", "--duration", "0.1", "--out", str(target))
    assert code == 2 and len(stderr.strip().splitlines()) == 1
    assert target.read_text() == "keep me"
