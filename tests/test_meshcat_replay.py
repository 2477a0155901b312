"""The Meshcat replay (``smclab.diagrams.meshcat``) without a browser: what it draws, that it
replays a saved ``run.npz``, that its HTML names no external resource, and that a run without
``--meshcat`` starts nothing of Meshcat."""

import re
import subprocess
import sys

import numpy as np
import pytest

from smclab.diagrams import run
from smclab.diagrams.meshcat import new_meshcat, record_replay, write_replay
from smclab.diagrams.result import RunResult


@pytest.fixture(scope="module")
def meshcat():
    return new_meshcat()


@pytest.fixture(scope="module")
def exo_walk():
    return run("exo", "pd", duration=1.5, progress=False)


def test_walker_replay_draws_the_robot_and_its_balance_markers(meshcat, exo_walk):
    frames = record_replay(exo_walk, meshcat, frames_per_second=20.0)
    assert frames == 31  # 0 to 1.5 s at 20 frames per second
    assert meshcat.HasPath("/drake/visualizer/exo7/torso")
    for name in ("zmp", "cop"):
        assert meshcat.HasPath(f"/replay/{name}/ball") and meshcat.HasPath(f"/replay/{name}/pin")
    # The support polygon changes as the feet do: more than one polygon object, shown in turn.
    assert meshcat.HasPath("/replay/support/0") and meshcat.HasPath("/replay/support/1")


def test_arm_replay_has_no_balance_markers(meshcat):
    result = run("arm", "rise", duration=0.5, progress=False)
    assert record_replay(result, meshcat) == 16  # 30 frames per second by default
    assert meshcat.HasPath("/drake/visualizer/arm3/link3")
    assert not meshcat.HasPath("/replay")  # the previous scene was cleared


def test_a_saved_run_replays_into_self_contained_html(exo_walk, tmp_path):
    exo_walk.save(tmp_path / "run.npz")
    page = write_replay(RunResult.load(tmp_path / "run.npz"), tmp_path / "replay.html")
    html = page.read_text()
    assert html.startswith("<!DOCTYPE html>") or html.lstrip().startswith("<")
    # Scripts and styles are inlined: no tag loads anything by address (meshcat.js mentions
    # URLs in its code, e.g. for WebXR controllers, which a replay never fetches; the browser
    # test checks that nothing is requested).
    assert not re.search(r"<(script|link|img|iframe)[^>]*\b(src|href)\s*=", html, re.I)
    assert len(html) > 100_000  # meshcat.js and the recording are in the file


def test_run_without_meshcat_starts_no_meshcat(tmp_path):
    code = (
        "import sys\n"
        "from smclab.experiments.cli import main\n"
        f"assert main(['run', 'arm', '--duration', '0.2', '--quiet', '--out', {str(tmp_path)!r}"
        "]) == 0\n"
        "assert 'smclab.diagrams.meshcat' not in sys.modules\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "Meshcat listening" not in done.stderr  # Drake logs every Meshcat server it starts
    assert (tmp_path / "run.npz").is_file() and not (tmp_path / "replay.html").exists()


def test_cli_meshcat_prints_the_url_and_writes_the_replay(tmp_path, capsys):
    from smclab.experiments.cli import main

    assert main(["run", "arm", "--duration", "0.2", "--meshcat", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^meshcat: http://\S+:\d+$", out, re.M)
    assert "replay.html" in out and (tmp_path / "replay.html").stat().st_size > 100_000
    assert np.load(tmp_path / "run.npz")["time"][-1] == pytest.approx(0.2)
