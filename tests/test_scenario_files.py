"""``smclab run FILE.yaml``: a result's ``scenario.yaml`` reproduces its ``run.npz`` bitwise,
on every robot, and bad scenario files are refused in one line with nothing written."""

import numpy as np
import pytest

from smclab.experiments.cli import main

#: A short run of each robot that exercises its options and disturbance.
RUNS = {
    "arm": ["arm", "--controller", "rise", "--duration", "0.3"],
    "exo": ["exo", "--controller", "pd", "--duration", "0.3", "--disturbance", "20",
            "--seed", "3"],
    "nao": ["nao", "--scenario", "kicks", "--duration", "0.3", "--set",
            "options={feedback_period: null}"],
    "ur5e": ["ur5e", "--controller", "pd", "--duration", "0.3"],
}


@pytest.mark.parametrize("robot", RUNS)
def test_a_results_scenario_reproduces_its_run_bitwise(robot, tmp_path):
    assert main(["run", *RUNS[robot], "--out", str(tmp_path / "first"), "--quiet"]) == 0
    scenario = tmp_path / "first" / "scenario.yaml"
    assert main(["run", str(scenario), "--out", str(tmp_path / "again"), "--quiet"]) == 0
    first = np.load(tmp_path / "first" / "run.npz")
    again = np.load(tmp_path / "again" / "run.npz")
    assert first.files == again.files
    for key in first.files:
        assert np.array_equal(first[key], again[key],
                              equal_nan=first[key].dtype.kind == "f"), key
    assert (tmp_path / "again" / "scenario.yaml").read_text() == scenario.read_text()


def test_an_override_changes_the_run_and_its_scenario(tmp_path):
    assert main(["run", *RUNS["arm"], "--out", str(tmp_path / "a"), "--quiet"]) == 0
    assert main(["run", str(tmp_path / "a" / "scenario.yaml"), "--gain", "ks=5",
                 "--out", str(tmp_path / "b"), "--quiet"]) == 0
    assert "ks: [5.0]" in (tmp_path / "b" / "scenario.yaml").read_text()
    a, b = np.load(tmp_path / "a" / "run.npz"), np.load(tmp_path / "b" / "run.npz")
    assert not np.array_equal(a["control"], b["control"])


BAD = {
    "lwa: rise\n": "did you mean 'law'",
    "robot: nao\noptions: {feedback_perod: 0.01}\n": "feedback_perod",
    "seed: abc\n": "seed",
    "duration: .nan\n": "duration must be finite",
    "period: -0.001\n": "period must be > 0",
    "robot: tank\n": "unknown setup 'tank'",
    "law: nope\n": "unknown controller 'nope'",
    "robot: nao\nplan: moonwalk\n": "unknown nao scenario 'moonwalk'",
    "duration: 1e6\n": "duration must be > 0 and at most",
    "law: rise\ngains: {kp: 3}\n": "unknown gain(s) kp",
    "disturbance: !Wind {}\n": "unknown type !Wind",
}


@pytest.mark.parametrize("text", BAD)
def test_a_bad_scenario_file_is_one_line_exit_2_nothing_written(text, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("smclab: error: ") and BAD[text] in err, err
    assert not out.exists()
