"""``smclab run``'s figures drawn in forked processes (``experiments/cli_figures.py``): the same
files as drawn in the process, a child's failure a clear error that keeps the old set, and no
process left behind."""

import dataclasses
import filecmp
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from smclab.analysis.plots import figure_share, plot_run
from smclab.diagrams.result import RunResult
from smclab.experiments import cli_figures, cli_run
from smclab.experiments.cli import main

linux = pytest.mark.skipif(not sys.platform.startswith("linux"),
                           reason="the figures are forked on Linux only")
RUN = ["run", "arm", "--duration", "0.3", "--quiet"]


def _children():
    """Processes (zombies too) whose parent is this one."""
    pids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == os.getpid():
            pids.append(int(stat.parent.name))
    return pids


def _forked(monkeypatch, processes=2):
    monkeypatch.setattr(cli_run, "start_figures",
                        lambda setup, _: cli_figures.start_figures(setup, processes))


def _tiny_result():
    t = np.linspace(0.0, 1.0, 201)
    q = np.column_stack([np.sin(3 * t), np.cos(2 * t)])
    return RunResult(time=t, q=q, v=q, q_desired=q + 0.01, v_desired=q, control=2 * q,
                     disturbance=0 * q, joint_names=("a", "b"),
                     metadata={"setup": "toy", "controller": "pd"})


def test_figure_shares_write_each_figure_once(tmp_path):
    result = _tiny_result()
    whole = plot_run(result, tmp_path / "whole")
    for index in (0, 1):
        with figure_share(index, 2):
            assert plot_run(result, tmp_path / f"share{index}") == [
                tmp_path / f"share{index}" / p.name for p in whole]
    written = {index: sorted(p.name for p in (tmp_path / f"share{index}").iterdir())
               for index in (0, 1)}
    assert written == {0: ["error.png", "tracking.png"], 1: ["control.png"]}
    for index, names in written.items():
        for name in names:  # the same bytes as the figure drawn with all the others
            assert filecmp.cmp(tmp_path / f"share{index}" / name, tmp_path / "whole" / name,
                               shallow=False)
    with pytest.raises(ValueError, match="index=2, count=2"):
        with figure_share(2, 2):
            pass


@linux
def test_forked_figures_are_the_in_process_ones(tmp_path, monkeypatch):
    _forked(monkeypatch, processes=0)
    assert main([*RUN, "--out", str(tmp_path / "here")]) == 0
    _forked(monkeypatch)
    assert main([*RUN, "--out", str(tmp_path / "forked")]) == 0
    names = sorted(p.name for p in (tmp_path / "here").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "forked").iterdir())
    assert {"tracking.png", "control.png", "error.png", "run.npz"} <= set(names)
    for name in names:
        assert filecmp.cmp(tmp_path / "here" / name, tmp_path / "forked" / name, shallow=False)
    assert _children() == []


@pytest.mark.skipif(cli_figures.figure_processes() == 0,
                    reason="one CPU or no fork: the figures are drawn in the process")
def test_the_run_process_never_imports_matplotlib(tmp_path):
    code = ("import sys; from smclab.experiments.cli import main; "
            f"status = main({[*RUN, '--out', str(tmp_path / 'out')]!r}); "
            "print(status, 'matplotlib' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.split() == ["0", "False"]
    assert (tmp_path / "out" / "tracking.png").is_file()


def _no_ink(result, out_dir):
    raise RuntimeError("no ink")


def _killed(result, out_dir):
    os.kill(os.getpid(), signal.SIGKILL)


@linux
@pytest.mark.parametrize("plots, says", [
    (_no_ink, "(exit status 1): RuntimeError: no ink"),
    (_killed, "(killed by signal 9): killed by signal 9")])
def test_a_failing_child_is_a_clear_error_and_keeps_the_old_set(plots, says, tmp_path,
                                                                monkeypatch, capsys):
    out = tmp_path / "out"
    assert main([*RUN, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    get_setup = cli_run.get_setup
    monkeypatch.setattr(cli_run, "get_setup",
                        lambda name: dataclasses.replace(get_setup(name), plots=plots))
    _forked(monkeypatch)
    capsys.readouterr()
    assert main([*RUN, "--seed", "3", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == (f"smclab: error: drawing the figures failed in a plotting process "
                       f"{says}; {out} was left as it was")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging folder left
    assert _children() == []


@linux
def test_an_interrupted_run_leaves_no_process(tmp_path, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_run, "simulate", interrupted)
    _forked(monkeypatch)
    assert main([*RUN, "--out", str(tmp_path / "out")]) == 130
    assert _children() == []
    assert list(tmp_path.iterdir()) == []
