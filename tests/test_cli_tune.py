"""``smclab tune``: result.json and convergence.png, executor independence, kill-and-resume,
and bad input rejected with exit status 2 before anything is written."""

import json
import os
import re
import signal
import subprocess
import sys
import time

import pytest

from smclab.experiments.cli import main
from smclab.experiments.tune import tuned_table_markdown
from smclab.systems.controllers import RiseGains

TINY = ["tune", "arm", "--controller", "rise", "--optimizer", "pso", "--population", "3",
        "--iterations", "2", "--duration", "0.3", "--seed", "4", "--quiet"]


def cli(*args):
    return [sys.executable, "-m", "smclab.experiments.cli", *map(str, args)]


def test_writes_result_and_convergence(tmp_path, capsys):
    assert main(TINY + ["--out", str(tmp_path / "a")]) == 0
    assert capsys.readouterr().err == ""  # --quiet: no bar, no summary
    result = json.loads((tmp_path / "a" / "result.json").read_text())
    assert set(result["x"]) == {"ks", "beta1", "alpha2"}
    assert all(0.0 <= v <= 35.0 for v in result["x"].values())
    assert isinstance(result["cost"], float) and result["cost"] > 0
    assert len(result["history"]) == 2 and result["history"][-1] == result["cost"]
    assert result["evaluations"] == 6 and result["seed"] == 4
    assert result["failed"] == sum(result["failure_kinds"].values())
    assert result["optimizer"] == "pso" and result["controller"] == "rise"
    assert result["parameters"]["w"] == 0.7298 and result["parameters"]["vmax"] == 3.0
    # The arm's Table-2 PSO starts at random, as the paper's: no start point by default.
    assert not result["start_at_defaults"] and "start" not in result["parameters"]
    assert result["gains"]["alpha1"] == RiseGains().alpha1  # untuned: keeps its default
    assert {k: result["gains"][k] for k in result["x"]} == result["x"]
    assert result["reference"]["paper_cost"] == 0.001139
    assert (tmp_path / "a" / "convergence.png").read_bytes()[:4] == b"\x89PNG"
    table = tuned_table_markdown([tmp_path / "a" / "result.json", tmp_path / "missing.json"])
    lines = table.splitlines()
    assert len(lines) == 3 and lines[2].startswith("| rise | PSO (6 evals, 2 iterations")
    assert f"{result['cost']:.6f}" in lines[2] and "0.001139" in lines[2]
    assert "No tuning results" in tuned_table_markdown([tmp_path / "missing.json"])


def test_same_result_json_serial_workers_and_dask(tmp_path):
    pytest.importorskip("distributed")
    outs = {}
    for name, extra in {"serial": [], "workers": ["--workers", "2"],
                        "dask": ["--dask", "local"]}.items():
        assert main(TINY + extra + ["--out", str(tmp_path / name)]) == 0
        outs[name] = (tmp_path / name / "result.json").read_text()
    assert outs["serial"] == outs["workers"] == outs["dask"]
    # Three of these candidates pass the arm's 100 rad/s bound within 0.1 s (one then blows
    # up to NaN, two spin their last joint at 600-1100 rad/s); each costs inf wherever it ran.
    result = json.loads(outs["serial"])
    assert result["failed"] == 3 and result["failure_kinds"] == {"SimulationDiverged": 3}


def test_the_arm_from_its_defaults_on_request(tmp_path):
    assert main(TINY + ["--out", str(tmp_path / "a"), "--start-at-defaults"]) == 0
    result = json.loads((tmp_path / "a" / "result.json").read_text())
    paper = [RiseGains().ks, RiseGains().beta1, RiseGains().alpha2]
    assert result["start_at_defaults"] and result["parameters"]["start"] == paper
    # The first particle is the paper's gains: the first best is at most their MRSE.
    assert result["history"][0] <= result["reference"]["cost"]


def test_a_search_starts_at_a_point_read_from_an_earlier_result(tmp_path):
    assert main(TINY + ["--out", str(tmp_path / "a")]) == 0
    first = json.loads((tmp_path / "a" / "result.json").read_text())
    assert main(TINY + ["--out", str(tmp_path / "b"), "--start",
                        str(tmp_path / "a" / "result.json")]) == 0
    result = json.loads((tmp_path / "b" / "result.json").read_text())
    assert result["parameters"]["start"] == [first["x"][n] for n in ("ks", "beta1", "alpha2")]
    assert result["start"] == str(tmp_path / "a" / "result.json")
    assert not result["start_at_defaults"]
    # The first particle walks the earlier best: the first best is at most its cost.
    assert result["history"][0] <= first["cost"]


def test_hs_runs_through_the_cli(tmp_path):
    args = [a if a != "pso" else "hs" for a in TINY] + ["--out", str(tmp_path / "hs"),
                                                       "--gains", "ks,alpha1"]
    assert main(args) == 0
    result = json.loads((tmp_path / "hs" / "result.json").read_text())
    assert set(result["x"]) == {"ks", "alpha1"} and result["evaluations"] == 6
    assert result["parameters"]["memory_size"] == 3 and result["parameters"]["hmcr"] == 0.9


def test_sigkilled_search_resumes_to_the_same_result(tmp_path):
    args = ["tune", "arm", "--controller", "rise", "--optimizer", "pso", "--population", "4",
            "--iterations", "30", "--duration", "0.5", "--seed", "8"]
    checkpoint, killed_out = tmp_path / "search.ckpt", tmp_path / "killed"
    command = cli(*args, "--checkpoint", checkpoint, "--out", killed_out)
    process = subprocess.Popen(command + ["--quiet"], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE)
    deadline, reached = time.monotonic() + 120, 0
    try:
        while time.monotonic() < deadline and process.poll() is None:
            if checkpoint.exists():
                reached = json.loads(checkpoint.read_text())["state"]["iteration"]
                if reached >= 3:
                    break
            time.sleep(0.01)
    finally:
        os.kill(process.pid, signal.SIGKILL)
        process.wait()
    at_kill = json.loads(checkpoint.read_text())["state"]["iteration"]
    assert 3 <= at_kill < 30, process.stderr.read()
    # --out was created and checked writable before the search; nothing was written into it.
    assert killed_out.is_dir() and list(killed_out.iterdir()) == []
    resumed = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert resumed.stderr == ""  # not a terminal: no progress bar
    assert "best cost" in resumed.stdout
    assert main(args + ["--quiet", "--out", str(tmp_path / "straight")]) == 0
    assert ((killed_out / "result.json").read_text()
            == (tmp_path / "straight" / "result.json").read_text())


BASE = ["tune", "arm", "--controller", "rise", "--optimizer", "pso", "--population", "2",
        "--iterations", "1", "--duration", "0.1", "--quiet"]


@pytest.mark.parametrize("change, message", [
    ({"--optimizer": "ga"}, "unknown optimizer 'ga'"),
    ({"--population": "1"}, "--population must be >= 2"),
    ({"--iterations": "0"}, "--iterations must be >= 1"),
    ({"--workers": "0"}, "--workers must be >= 1"),
    ({"--dask": "tcp://127.0.0.1:9"}, "cannot reach the Dask scheduler"),
    ({"--gains": "ks,gamma"}, "unknown gain\\(s\\) gamma"),
    ({"--gains": "ks,"}, "--gains expects NAME,NAME"),
    ({"--controller": "pid"}, "unknown controller 'pid'; valid: pd, rise, twisting"),
    ({"--optimizer": "hs"}, "hs needs --iterations >= 2"),
    ({"--duration": "-1"}, "--duration must be finite and > 0"),
    ({"setup": "walker"}, "unknown setup 'walker'"),
    ({"--backend": "python"}, "--backend is for the exo's tuning"),
    ({"--start": "nope.json"}, "--start nope.json: not a readable JSON file"),
    ({"--spread": "0.2"}, "--spread is for hs, not pso"),
])
def test_bad_input_exits_2_quickly_writing_nothing(change, message, tmp_path, capsys):
    args = list(BASE)
    for key, value in change.items():
        if key == "setup":
            args[1] = value
        elif key in args:
            args[args.index(key) + 1] = value
        else:
            args += [key, value]
    if "tcp://" in change.get("--dask", ""):
        pytest.importorskip("distributed")
    out, checkpoint = tmp_path / "out", tmp_path / "ck.json"
    start = time.perf_counter()
    status = main(args + ["--out", str(out), "--checkpoint", str(checkpoint)])
    elapsed = time.perf_counter() - start
    err = capsys.readouterr().err
    assert status == 2
    assert err.startswith("smclab: error: ") and err.count("\n") == 1
    assert re.search(message, err), err
    assert elapsed < 10.0
    assert list(tmp_path.iterdir()) == []


def test_an_unwritable_out_is_refused_before_the_search(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder\n")
    start = time.perf_counter()
    status = main(BASE + ["--out", str(blocker / "sub")])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1
    assert "--out" in err and "cannot be written" in err, err
    assert time.perf_counter() - start < 10.0  # refused before the search, not after it
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file"]


def test_workers_and_dask_are_exclusive(capsys):
    assert main(BASE + ["--workers", "2", "--dask", "local"]) == 2
    assert "not allowed with argument" in capsys.readouterr().err
