"""``smclab run``'s figures drawn in forked processes (``experiments/cli_figures.py``): the same
files as drawn in the process, a child's failure a clear error that keeps the old set, and no
process left behind."""

import dataclasses
import filecmp
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from smclab.analysis import plots as plots_module
from smclab.analysis.plots import drawn_here, figure_share, plot_run
from smclab.diagrams.result import RunResult
from smclab.experiments import cli_figure_child, cli_figures, cli_run, exo
from smclab.experiments.cli import main

linux = pytest.mark.skipif(not sys.platform.startswith("linux"),
                           reason="the figures are forked on Linux only")
RUN = ["run", "arm", "--duration", "0.3", "--quiet"]


def _processes():
    """``(pid, state, parent, group)`` of every process."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        found.append((int(stat.parent.name), fields[0], int(fields[1]), int(fields[2])))
    return found


def _children():
    """This process's children (zombies too)."""
    return {pid for pid, _, parent, _ in _processes() if parent == os.getpid()}


def _left_behind(groups, before=frozenset()):
    """Children of this process (zombies too) other than those in ``before`` (started by
    earlier tests of the session: a worker pool, a kernel), and live processes of the process
    groups ``groups`` (the figures' children lead theirs), after at most 2 s for killed ones
    to go."""
    deadline = time.monotonic() + 2.0
    while True:
        left = [pid for pid, state, parent, group in _processes()
                if (parent == os.getpid() and pid not in before)
                or (group in groups and state != "Z")]
        if not left or time.monotonic() > deadline:
            return left
        time.sleep(0.02)


@pytest.fixture
def forked(monkeypatch):
    """Force ``smclab run``'s figures into 2 shares (``forked(0)``: in the process); yields
    that function, and checks afterwards that no process it started is left."""
    groups, before = [], _children()

    def force(processes=2):
        def start(setup, _, panels=0):
            drawer = cli_figures.start_figures(setup, processes, panels)
            groups.extend([drawer._pid] if processes else [])
            return drawer

        monkeypatch.setattr(cli_run, "start_figures", start)

    yield force
    assert _left_behind(groups, before) == []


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


def test_a_figure_of_another_share_is_not_built(tmp_path, monkeypatch):
    result = _tiny_result()
    n = result.time.size
    result = dataclasses.replace(result, zmp=np.zeros((n, 2)), cop=np.full((n, 2), 1e-3),
                                 base_position=np.zeros((n, 3)))
    built = []
    zmp_figure = exo._zmp_figure
    monkeypatch.setattr(exo, "_zmp_figure", lambda r: built.append(r) or zmp_figure(r))
    assert [drawn_here(k) for k in range(3)] == [True] * 3  # outside a share: every one
    written = {}
    for index in (0, 1):  # zmp.png, the fourth figure, is share 1's of 2
        with figure_share(index, 2):
            assert [drawn_here(k) for k in range(4)] == [k % 2 == index for k in range(4)]
            names = [p.name for p in exo.plot_walk(result, tmp_path / str(index))]
        written[index] = sorted(p.name for p in (tmp_path / str(index)).iterdir())
        assert names == ["tracking.png", "control.png", "error.png", "zmp.png"]
        assert len(built) == index  # share 0 never built it, share 1 once
    assert written == {0: ["error.png", "tracking.png"], 1: ["control.png", "zmp.png"]}


@linux
def test_an_unsubmitted_child_reaps_its_shares_and_exits_by_itself(forked):
    drawer = cli_figures.ForkedFigures(object(), 3)
    os.close(drawer._request)  # end-of-file, as when the parent has no run to draw
    drawer._request = None
    _, status = os.waitpid(drawer._pid, 0)
    group, drawer._pid = drawer._pid, None
    assert os.waitstatus_to_exitcode(status) == 0
    live = [pid for pid, state, _, in_group in _processes() if in_group == group and state != "Z"]
    assert live == []  # its two shares' processes were reaped before it exited
    drawer.close()


@linux
def test_forked_figures_are_the_in_process_ones(tmp_path, forked):
    forked(0)
    assert main([*RUN, "--out", str(tmp_path / "here")]) == 0
    forked()
    assert main([*RUN, "--out", str(tmp_path / "forked")]) == 0
    names = sorted(p.name for p in (tmp_path / "here").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "forked").iterdir())
    assert {"tracking.png", "control.png", "error.png", "run.npz"} <= set(names)
    for name in names:
        assert filecmp.cmp(tmp_path / "here" / name, tmp_path / "forked" / name, shallow=False)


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


def _second_share_fails(result, out_dir):
    if plots_module._SHARE.get()[0] == 1:
        raise RuntimeError("second share")
    return plot_run(result, out_dir)


def _second_share_killed(result, out_dir):
    if plots_module._SHARE.get()[0] == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return plot_run(result, out_dir)


@linux
@pytest.mark.parametrize("plots, says", [
    (_no_ink, "(exit status 1): RuntimeError: no ink"),
    (_killed, "(killed by signal 9): killed by signal 9"),
    (_second_share_fails, "(exit status 1): RuntimeError: second share"),
    (_second_share_killed, "(exit status 1): figure share 1: killed by signal 9")])
def test_a_failing_child_is_a_clear_error_and_keeps_the_old_set(plots, says, tmp_path,
                                                                monkeypatch, forked, capsys):
    out = tmp_path / "out"
    assert main([*RUN, "--out", str(out)]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    get_setup = cli_run.get_setup
    monkeypatch.setattr(cli_run, "get_setup",
                        lambda name: dataclasses.replace(get_setup(name), plots=plots))
    forked()
    capsys.readouterr()
    assert main([*RUN, "--seed", "3", "--out", str(out)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1] == (f"smclab: error: drawing the figures failed in a plotting process "
                       f"{says}; {out} was left as it was")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no staging folder left


@linux
def test_a_child_failing_before_the_run_comes_is_a_clear_error(tmp_path, monkeypatch, forked,
                                                                capsys):
    def no_fonts(panels=0):
        raise RuntimeError("no fonts")

    monkeypatch.setattr(cli_figure_child, "_warm_up", no_fonts)
    forked()
    assert main([*RUN, "--out", str(tmp_path / "out")]) == 1
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        "smclab: error: drawing the figures failed in a plotting process (exit status 1): "
        f"RuntimeError: no fonts; {tmp_path / 'out'} was left as it was")
    assert list(tmp_path.iterdir()) == []


@linux
def test_an_interrupted_run_leaves_no_process(tmp_path, monkeypatch, forked):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_run, "simulate", interrupted)
    forked()
    assert main([*RUN, "--out", str(tmp_path / "out")]) == 130
    assert list(tmp_path.iterdir()) == []


def test_one_cpu_draws_in_the_process(monkeypatch):
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0}, raising=False)
    assert cli_figures.figure_processes() == 0
    assert isinstance(cli_figures.start_figures(object()), cli_figures.InProcessFigures)
    monkeypatch.setattr(os, "sched_getaffinity", lambda pid: {0, 1, 2}, raising=False)
    assert cli_figures.figure_processes() == (2 if sys.platform.startswith("linux") else 0)
    with pytest.raises(ValueError, match="processes must be an int >= 1, got 0.5"):
        cli_figures.ForkedFigures(object(), 0.5)
    with pytest.raises(ValueError, match="panels must be an int >= 0, got -1"):
        cli_figures.ForkedFigures(object(), 2, -1)


@linux
def test_an_interrupt_while_the_figures_are_drawn_leaves_nothing(tmp_path, monkeypatch,
                                                                 forked):
    def interrupted(*args, **kwargs):  # the children have the run and are drawing it
        raise KeyboardInterrupt

    monkeypatch.setattr(cli_run, "_run_metrics", interrupted)
    forked()
    assert main([*RUN, "--out", str(tmp_path / "out")]) == 130
    assert list(tmp_path.iterdir()) == []
