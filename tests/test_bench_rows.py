"""A bench's rows: journaled per run, rewritten whole only as they double, resumed from the
journal after a kill; and the bench's CPU accounted by process, worker and row."""

import json
import math

import pytest

from smclab.experiments import run_queue as queue_module
from smclab.experiments import study_job as job_module
from smclab.experiments.bench import bench_study, ladder_from_text
from smclab.experiments.rows import append_row, journal_path, read_journal, read_rows
from smclab.experiments.study import run_study

LADDER = """
robot: arm
criterion: {description: "d", settling_time: 0.1, rms_threshold: 2.0}
duration: 0.2
tuning_seeds: [1]
heldout_seeds: [11, 12, 13, 14, 15]
categories:
  torque_noise:
    values: [0, 1, 2]
    levels: [{}, {actuators: [!TorqueNoise {std: 1.0}]}, {actuators: [!TorqueNoise {std: 2.0}]}]
"""


def _fake(text, measures, folder=None, figures=True):
    """An outcome without a simulation: bench measures that name the request's seed."""
    seed = int(text.split("seed: ")[1].split()[0])
    measures = {"seed": seed, "duration": 0.2,
                "windows": {"0": {"rms": [0.01], "chattering": 1.0}}}
    return {"scenario": text, "measures": measures, "diverged": None, "failure": None,
            "wall_s": 0.0, "cpu_s": 0.25, "started": "now"}


def test_a_torn_journal_line_is_dropped_and_the_next_row_stands(tmp_path):
    path = tmp_path / "rows.json"
    for i in range(3):
        append_row(path, {"id": f"r{i}", "seed": i, "x": [0.5, math.nan]})
    journal = journal_path(path)
    assert journal.name == "rows.jsonl"
    rows = read_journal(path)
    assert [r["id"] for r in rows] == ["r0", "r1", "r2"] and rows[0]["x"] == [0.5, None]
    journal.write_bytes(journal.read_bytes()[:-7])  # a kill tore the last line
    assert [r["id"] for r in read_journal(path)] == ["r0", "r1"]
    append_row(path, {"id": "r3", "seed": 3})
    assert [r["id"] for r in read_journal(path)] == ["r0", "r1", "r3"]
    assert read_journal(tmp_path / "none.json") == []


def test_the_rows_file_is_rewritten_as_its_rows_double(tmp_path, monkeypatch):
    study = bench_study(ladder_from_text(LADDER), laws=["pd", "smc"])  # 2 x 3 x 5 = 30 runs
    writes = []
    real = job_module.write_rows
    monkeypatch.setattr(queue_module, "evaluate", _fake)
    monkeypatch.setattr(job_module, "write_rows", lambda path, s, q, rows, complete, facts:
                        writes.append((len(rows), complete)) or real(path, s, q, rows,
                                                                      complete, facts))
    path = run_study(study, tmp_path)
    # 1, 2, 4, 8, 16 rows, then the complete file: 6 writes, not 30.
    assert writes == [(1, False), (2, False), (4, False), (8, False), (16, False), (30, True)]
    data = read_rows(path)
    assert data["complete"] and sorted((r["id"], r["seed"]) for r in data["rows"]) == sorted(
        (r.id, r.seed) for r in study.runs)
    assert all(r["measures"]["seed"] == r["seed"] for r in data["rows"])
    assert not journal_path(path).exists()  # the complete rows file holds every row


def test_a_killed_bench_resumes_from_its_journal(tmp_path, monkeypatch):
    study = bench_study(ladder_from_text(LADDER), laws=["pd"])  # 15 runs
    calls = []

    def dies_at_the_eleventh(text, *args):
        calls.append(text)
        if len(calls) == 11:
            raise KeyboardInterrupt
        return _fake(text, *args)

    monkeypatch.setattr(queue_module, "evaluate", dies_at_the_eleventh)
    with pytest.raises(KeyboardInterrupt):
        run_study(study, tmp_path)
    folder = tmp_path / study.name
    assert len(read_journal(folder / "rows.json")) == 10
    interrupted = read_rows(folder)  # flushed on the way out
    assert not interrupted["complete"] and len(interrupted["rows"]) == 10
    # A SIGKILL leaves the rows file of the last doubling (8 rows) and a torn journal line.
    (folder / "rows.json").unlink()
    journal = folder / "rows.jsonl"
    journal.write_bytes(journal.read_bytes() + b'{"id": "pd-torque_noise-2", "se')
    calls.clear()
    monkeypatch.setattr(queue_module, "evaluate", lambda text, *a: calls.append(text)
                        or _fake(text, *a))
    data = read_rows(run_study(study, tmp_path))
    assert len(calls) == 5 and data["complete"] and len(data["rows"]) == 15
    assert {(r["id"], r["seed"]) for r in data["rows"]} == {(r.id, r.seed) for r in study.runs}


def test_a_bench_on_two_workers_accounts_its_cpu(tmp_path):
    from smclab.experiments.bench_usage import run_bench, usage_line

    study = bench_study(ladder_from_text(LADDER), laws=["pd"], seeds=2)  # 6 runs
    path, usage = run_bench(study, tmp_path, workers=2)
    rows = read_rows(path)["rows"]
    workers = usage["workers"]
    assert 1 <= len(workers) <= 2 and sum(w["runs"] for w in workers.values()) == 6
    assert usage["rows_cpu_s"] == pytest.approx(sum(r["cpu_s"] for r in rows), abs=0.01)
    assert sum(w["rows_cpu_s"] for w in workers.values()) == pytest.approx(
        usage["rows_cpu_s"], abs=0.02)
    # A worker's own count holds its runs' and its start-up: the imports of Drake and smclab.
    assert all(w["cpu_s"] > w["rows_cpu_s"] > 0 for w in workers.values())
    # The tree (this process and its waited-for children) holds this process and the workers.
    own = usage["process_cpu_s"] + sum(w["cpu_s"] for w in workers.values())
    assert usage["tree_cpu_s"] >= own - 0.05
    assert usage["threads"]["MainThread"] <= usage["process_cpu_s"] + 0.05
    line = usage_line(usage)
    assert "\n" not in line and f"rows {usage['rows_cpu_s']:.1f} s" in line
    json.dumps(usage)


def test_a_bench_worker_killed_from_outside_gives_the_identical_rows(tmp_path):
    import signal
    import subprocess
    import sys
    import time

    import psutil

    from smclab.experiments.study import run_study

    ladder = tmp_path / "tiny.yaml"
    ladder.write_text(LADDER)
    out = tmp_path / "pool"
    process = subprocess.Popen([sys.executable, "-m", "smclab.experiments.cli", "bench",
                                str(ladder), "--laws", "pd", "--workers", "2", "--out",
                                str(out), "--quiet"])
    journal = out / "bench-arm" / "rows.jsonl"
    deadline = time.monotonic() + 300
    while not (journal.exists() and journal.read_text().count("\n") >= 2):
        assert process.poll() is None and time.monotonic() < deadline
        time.sleep(0.05)
    workers = [child for child in psutil.Process(process.pid).children()
               if "spawn_main" in " ".join(child.cmdline())]
    workers[0].send_signal(signal.SIGKILL)
    assert process.wait(timeout=300) == 0
    rows = read_rows(out / "bench-arm")["rows"]
    study = bench_study(ladder_from_text(LADDER), laws=["pd"])
    here = read_rows(run_study(study, tmp_path / "here"))["rows"]
    assert sorted((r["id"], r["seed"], json.dumps(r["measures"])) for r in rows) == sorted(
        (r["id"], r["seed"], json.dumps(r["measures"])) for r in here)
