"""``smclab run``'s figures, drawn beside the simulation.

On Linux with more than one usable CPU, :func:`start_figures` forks a child before the
simulation (:class:`ForkedFigures`), which readies matplotlib and the shares' processes while
the parent simulates (:mod:`~smclab.experiments.cli_figure_child`). The parent then writes
``run.npz`` and hands its path to it (:meth:`ForkedFigures.submit`); each share's process
loads it and draws its share of the setup's figures, each written atomically, while the parent
computes the metrics; :meth:`ForkedFigures.collect` waits for them. A failure raises
:class:`FiguresFailed` with the failed process's traceback and exit status. Elsewhere, and with
one CPU, :class:`InProcessFigures` draws them in the process, after the metrics.

The child leads its own process group, which the parent kills whole on Ctrl-C or an error;
it exits on its own when the parent goes away (its request pipe reads end-of-file).
"""

import contextlib
import json
import os
import signal
import sys
import time
from pathlib import Path

from smclab.experiments.cli_figure_child import FiguresFailed, child_main, read_all, write_all

__all__ = ["FiguresFailed", "ForkedFigures", "InProcessFigures", "figure_processes",
           "start_figures"]


def figure_processes():
    """How many processes draw ``smclab run``'s figures: 2 on Linux with more than one usable
    CPU (a run has 3 or 4 figures, and each share's process runs the whole plotting code for
    its share of the drawing), else 0 (in the process itself)."""
    if not (sys.platform.startswith("linux") and hasattr(os, "fork")):
        return 0
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return 2 if (cpus or 1) > 1 else 0


def start_figures(setup, processes=None, panels=0):
    """The figure drawer of ``setup`` (an :class:`~smclab.experiments.setups.Setup`):
    :class:`ForkedFigures` of ``processes`` children (default :func:`figure_processes`), or
    :class:`InProcessFigures` when that is 0. ``panels``: the run's joint count, whose joint
    figure a forked child lays out before the run comes (0: none)."""
    processes = figure_processes() if processes is None else processes
    if processes == 0:
        return InProcessFigures(setup)
    return ForkedFigures(setup, processes, panels)


class InProcessFigures:
    """Draws the setup's figures in this process, when :meth:`collect` is called.

    Parameters
    ----------
    setup : Setup
        Whose ``plots(result, out_dir)`` draws them.
    """

    def __init__(self, setup):
        self._setup, self._job = setup, None

    def submit(self, result, run_path, out):
        """Remember the run ``result`` (saved at ``run_path``) and the folder ``out``."""
        self._job = (result, Path(out))

    def collect(self):
        """Draw the submitted run's figures; returns their paths."""
        result, out = self._job
        return [Path(p) for p in self._setup.plots(result, out)]

    def close(self, wait=0.0):
        """Nothing to release (``wait`` is :meth:`ForkedFigures.close`'s)."""


class ForkedFigures:
    """A forked child that draws the setup's figures in ``processes`` shares (module doc).

    The child imports matplotlib once and forks the other shares' processes from itself while
    the parent simulates (:func:`~smclab.experiments.cli_figure_child.child_main`). It leads a
    process group of its own, so :meth:`close` ends every one of them at once.

    Parameters
    ----------
    setup : Setup
        Whose ``plots(result, out_dir)`` each share's process runs.
    processes : int
        How many shares (processes), at least 1.
    panels : int, optional
        The run's joint count: the child lays out the joint figure of that many panels while
        it waits for the run (0, the default: none).
    """

    def __init__(self, setup, processes, panels=0):
        if not (isinstance(processes, int) and processes >= 1):
            raise ValueError(f"processes must be an int >= 1, got {processes!r}")
        if not (isinstance(panels, int) and panels >= 0):
            raise ValueError(f"panels must be an int >= 0, got {panels!r}")
        self._submitted = False
        request_read, self._request = os.pipe()
        self._reply, reply_write = os.pipe()
        try:
            pid = os.fork()
        except BaseException:
            for fd in (request_read, self._request, self._reply, reply_write):
                os.close(fd)
            raise
        if pid == 0:  # it keeps its own two ends, so its request reads EOF with us gone
            child_main(setup, processes, panels, request_read, reply_write,
                       close=(self._request, self._reply))
        self._pid = pid
        with contextlib.suppress(OSError):  # the child sets it too: whichever runs first
            os.setpgid(pid, pid)
        os.close(request_read)
        os.close(reply_write)

    def submit(self, result, run_path, out):
        """Have the child draw the run saved at ``run_path`` into the folder ``out``
        (``result`` itself stays here: the child loads the file). A child that has already
        failed is reported by :meth:`collect`."""
        self._submitted = True
        with contextlib.suppress(BrokenPipeError):  # it exited: its answer says why
            write_all(self._request, json.dumps({"run": str(run_path), "out": str(out)}).encode())
        os.close(self._request)
        self._request = None

    def collect(self):
        """Wait for the child; returns the figures' paths.

        Raises
        ------
        FiguresFailed
            When a share's process raised (its traceback in ``details``), died or exited
            non-zero, or a figure is missing. The child has been reaped by then.
        """
        try:
            data = read_all(self._reply)  # end-of-file: the child has exited
            _kill_group(self._pid)  # a share it left running, had it died (not yet reaped)
            _, status = os.waitpid(self._pid, 0)
            self._pid = None
        finally:
            self.close()
        code = os.waitstatus_to_exitcode(status)
        reply = json.loads(data) if data else {}
        if code != 0 or "paths" not in reply:
            how = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
            details = reply.get("error", "")
            last = details.strip().splitlines()[-1] if details.strip() else how
            raise FiguresFailed(
                f"drawing the figures failed in a plotting process ({how}): {last}", details)
        paths = [Path(p) for p in reply["paths"]]
        missing = [p.name for p in paths if not p.is_file()]
        if missing:
            raise FiguresFailed("drawing the figures failed: the plotting processes did not "
                                f"write {', '.join(missing)}")
        return paths

    def close(self, wait=0.0):
        """End the child and its shares' processes, before the caller removes what they
        write into: its group is killed, after up to ``wait`` seconds for a child not given a
        run to exit on end-of-file by itself (not killed in the middle of writing matplotlib's
        font cache). Safe to call again."""
        for name in ("_request", "_reply"):
            if getattr(self, name) is not None:
                os.close(getattr(self, name))
                setattr(self, name, None)
        if self._pid is None:
            return
        if not self._submitted:  # no run to draw: the child reaps its shares and exits
            deadline = time.monotonic() + wait
            while time.monotonic() < deadline:
                if os.waitpid(self._pid, os.WNOHANG)[0] != 0:
                    self._pid = None
                    return
                time.sleep(0.005)
        _kill_group(self._pid)  # before the reaping, so the group's id is still the child's
        os.waitpid(self._pid, 0)
        self._pid = None


def _kill_group(pid):
    """Kill the process group led by the unreaped child ``pid``."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(pid, signal.SIGKILL)
