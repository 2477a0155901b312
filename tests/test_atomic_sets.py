"""A run's files as one set: a real SIGKILL at chosen instants of the write leaves the complete
old set or the complete new one; stale files and temporaries do not survive; umask respected."""

import os
import signal
import stat
import subprocess
import sys
import time

import pytest

from smclab.diagrams.io import atomic_folder, write_text
from smclab.experiments.cli import main

RUN = ["run", "arm", "--controller", "twisting", "--duration", "0.3", "--quiet"]
SET = {"run.npz", "metrics.json", "scenario.yaml", "tracking.png", "control.png", "error.png"}


def snapshot(folder):
    """``{name: bytes}`` of every entry of ``folder``."""
    return {p.name: p.read_bytes() for p in folder.iterdir()}


def staging(out):
    return list(out.parent.glob(f".{out.name}.smclab-*"))


@pytest.fixture(scope="module")
def sets(tmp_path_factory):
    """The old set (c1 = 30) and the new one (c1 = 40), each written undisturbed."""
    root = tmp_path_factory.mktemp("sets")
    for name, c1 in (("old", 30), ("new", 40)):
        assert main(RUN + ["--gain", f"c1={c1}", "--out", str(root / name)]) == 0
    old, new = snapshot(root / "old"), snapshot(root / "new")
    assert set(old) == set(new) == SET and old["metrics.json"] != new["metrics.json"]
    return old, new


def start_writer(out, delay):
    """``smclab run`` of the new set into ``out``, each rename delayed ``delay`` s."""
    env = dict(os.environ, SMCLAB_SLOW_WRITE=str(delay))
    return subprocess.Popen([sys.executable, "-m", "smclab.experiments.cli", *RUN, "--gain",
                             "c1=40", "--out", str(out)], env=env, stderr=subprocess.PIPE)


def kill_when(process, condition, timeout=60.0):
    """SIGKILL ``process`` as soon as ``condition()`` holds; fail if it ends first."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert process.poll() is None, process.stderr.read().decode()
        assert time.monotonic() < deadline, "the instant was never reached"
        time.sleep(0.005)
    process.send_signal(signal.SIGKILL)
    process.wait()


@pytest.mark.parametrize("instant", ["one file staged", "all staged, before the swap",
                                     "after the swap"])
def test_a_kill_during_the_write_leaves_one_complete_set(instant, sets, tmp_path):
    old, new = sets
    out = tmp_path / "out"
    assert main(RUN + ["--gain", "c1=30", "--out", str(out)]) == 0
    assert snapshot(out) == old

    def staged(count):
        stages = [s for s in staging(out) if s.is_dir()]
        return bool(stages) and sum(not p.name.startswith(".")
                                    for p in stages[0].iterdir()) >= count

    conditions = {"one file staged": lambda: staged(1),
                  "all staged, before the swap": lambda: staged(len(SET)),
                  "after the swap": lambda: (out / "metrics.json").read_bytes()
                  == new["metrics.json"]}
    process = start_writer(out, 0.25)
    kill_when(process, conditions[instant])
    assert process.returncode == -signal.SIGKILL
    expected = new if instant == "after the swap" else old
    assert snapshot(out) == expected  # complete, nothing hidden inside, nothing mixed
    # What the killed writer left beside the folder goes at the next write.
    assert main(RUN + ["--gain", "c1=40", "--out", str(out)]) == 0
    assert snapshot(out) == new and staging(out) == []


def test_files_of_an_earlier_run_go_and_modes_follow_the_umask(sets, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "stale.png").write_text("from an earlier run\n")
    previous = os.umask(0o027)
    try:
        assert main(RUN + ["--gain", "c1=40", "--out", str(out)]) == 0
    finally:
        os.umask(previous)
    assert snapshot(out) == sets[1] and staging(out) == []
    assert stat.S_IMODE(out.stat().st_mode) == 0o750
    assert {stat.S_IMODE(p.stat().st_mode) for p in out.iterdir()} == {0o640}


def test_a_failed_block_leaves_the_old_set_and_no_staging(tmp_path):
    out = tmp_path / "out"
    with atomic_folder(out) as stage:
        write_text(stage / "a.txt", "old\n")
    with pytest.raises(RuntimeError, match="midway"):
        with atomic_folder(out) as stage:
            write_text(stage / "a.txt", "new\n")
            raise RuntimeError("midway")
    assert snapshot(out) == {"a.txt": b"old\n"} and staging(out) == []
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="not a folder"):
        with atomic_folder(tmp_path / "file"):
            pass


def test_an_unwritable_out_is_refused_before_simulating(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    assert main(RUN + ["--out", str(blocker / "sub")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--out" in err and str(blocker / "sub") in err
    assert main(RUN + ["--out", str(blocker)]) == 2
    assert "is not a folder" in capsys.readouterr().err
