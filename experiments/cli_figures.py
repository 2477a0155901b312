"""``smclab run``'s figures, drawn beside the simulation.

On Linux with more than one usable CPU, :func:`start_figures` forks two children before the
simulation (:class:`ForkedFigures`). Each imports matplotlib and draws one small figure while
the parent simulates, so fonts, renderer and PNG writer are loaded by the time the run ends.
The parent then writes ``run.npz`` and hands its path to them (:meth:`ForkedFigures.submit`);
each loads it and draws its share of the setup's figures
(:func:`~smclab.analysis.plots.figure_share`), each written atomically, while the parent
computes the metrics, and :meth:`ForkedFigures.collect` waits for both. A child that fails
raises :class:`FiguresFailed` with its traceback and exit status. Elsewhere, and with one CPU,
:class:`InProcessFigures` draws them in the process, after the metrics, as before.

A child never returns into the caller's stack: it leaves by ``os._exit``, so no ``finally`` of
the parent's (an atomic folder's clean-up) and no ``atexit`` hook runs twice. It dies with
Ctrl-C (``SIGINT`` at its default), and it exits on its own when the parent goes away (its
request pipe reads end-of-file).
"""

import contextlib
import gc
import io
import json
import os
import signal
import sys
import time
import traceback
from pathlib import Path

__all__ = ["FiguresFailed", "ForkedFigures", "InProcessFigures", "figure_processes",
           "start_figures"]

#: Seconds :meth:`ForkedFigures.close` waits for an idle child to exit before killing it.
_GRACE = 5.0


class FiguresFailed(RuntimeError):
    """A plotting process failed; ``details`` holds its traceback (or how it died)."""

    def __init__(self, message, details=""):
        super().__init__(message)
        self.details = details


def figure_processes():
    """How many processes draw ``smclab run``'s figures: 2 on Linux with more than one usable
    CPU (a run has 3 or 4 figures: two shares halve their wall time, and a third process would
    pay matplotlib's import once more), else 0 (in the process itself)."""
    if not (sys.platform.startswith("linux") and hasattr(os, "fork")):
        return 0
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return 2 if (cpus or 1) > 1 else 0


def start_figures(setup, processes=None):
    """The figure drawer of ``setup`` (an :class:`~smclab.experiments.setups.Setup`):
    :class:`ForkedFigures` of ``processes`` children (default :func:`figure_processes`), or
    :class:`InProcessFigures` when that is 0."""
    processes = figure_processes() if processes is None else processes
    if processes == 0:
        return InProcessFigures(setup)
    return ForkedFigures(setup, processes)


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

    def close(self):
        """Nothing to release."""


class ForkedFigures:
    """``processes`` forked children that draw the setup's figures between them (module doc).

    Parameters
    ----------
    setup : Setup
        Whose ``plots(result, out_dir)`` each child runs in its share.
    processes : int
        How many children, at least 1.
    """

    def __init__(self, setup, processes):
        if not (isinstance(processes, int) and processes >= 1):
            raise ValueError(f"processes must be an int >= 1, got {processes!r}")
        self._children = []  # [pid, request fd, reply fd]; an fd is None once closed
        self._submitted = False
        try:
            for index in range(processes):
                self._children.append(self._fork(setup, index, processes))
        except BaseException:
            self.close()
            raise

    def _fork(self, setup, index, count):
        request_read, request_write = os.pipe()
        reply_read, reply_write = os.pipe()
        try:
            pid = os.fork()
        except BaseException:
            for fd in (request_read, request_write, reply_read, reply_write):
                os.close(fd)
            raise
        if pid == 0:  # the child keeps its own two ends, so its request reads EOF with us gone
            inherited = [fd for child in self._children for fd in child[1:] if fd is not None]
            _child(setup, index, count, request_read, reply_write,
                   close=(request_write, reply_read, *inherited))
        os.close(request_read)
        os.close(reply_write)
        return [pid, request_write, reply_read]

    def submit(self, result, run_path, out):
        """Have the children draw the run saved at ``run_path`` into the folder ``out``
        (``result`` itself stays here: each child loads the file)."""
        message = json.dumps({"run": str(run_path), "out": str(out)}).encode()
        self._submitted = True
        for child in self._children:
            _write_all(child[1], message)
            os.close(child[1])
            child[1] = None

    def collect(self):
        """Wait for every child; returns the figures' paths.

        Raises
        ------
        FiguresFailed
            When a child raised (its traceback in ``details``), died or exited non-zero, or a
            figure it returned is missing. Every child has been reaped by then.
        """
        replies, failure = [], None
        try:
            for child in self._children:
                data = _read_all(child[2])
                os.close(child[2])
                child[2] = None
                _, status = os.waitpid(child[0], 0)
                child[0] = None
                code = os.waitstatus_to_exitcode(status)
                reply = json.loads(data) if data else {}
                if failure is None and (code != 0 or "paths" not in reply):
                    how = (f"killed by signal {-code}" if code < 0 else f"exit status {code}")
                    details = reply.get("error", "")
                    last = details.strip().splitlines()[-1] if details.strip() else how
                    failure = FiguresFailed(
                        f"drawing the figures failed in a plotting process ({how}): {last}",
                        details)
                replies.append(reply)
        finally:
            self.close()
        if failure is not None:
            raise failure
        paths = [Path(p) for p in replies[0]["paths"]]
        missing = [p.name for p in paths if not p.is_file()]
        if missing or any(r["paths"] != replies[0]["paths"] for r in replies):
            raise FiguresFailed("drawing the figures failed: the plotting processes did not "
                                f"write {', '.join(missing) or 'the same figures'}")
        return paths

    def close(self):
        """Reap every child still running, before the caller removes what they write into:
        a child still waiting for a run gets end-of-file and exits (killed after a few
        seconds); one drawing a run is killed. Safe to call more than once."""
        for child in self._children:
            for k in (1, 2):
                if child[k] is not None:
                    os.close(child[k])
                    child[k] = None
        deadline = time.monotonic() + (0.0 if self._submitted else _GRACE)
        for child in self._children:
            if child[0] is None:
                continue
            while os.waitpid(child[0], os.WNOHANG)[0] == 0:
                if time.monotonic() >= deadline:
                    with contextlib.suppress(ProcessLookupError):
                        os.kill(child[0], signal.SIGKILL)
                    os.waitpid(child[0], 0)
                    break
                time.sleep(0.005)
            child[0] = None


def _child(setup, index, count, requests, replies, close):
    """A plotting child's whole life; leaves by ``os._exit`` (status 0 when done or not asked
    to draw, 1 when it failed, its traceback written to ``replies``)."""
    status = 1
    try:
        signal.signal(signal.SIGINT, signal.SIG_DFL)  # Ctrl-C ends it with the parent
        for fd in close:
            os.close(fd)
        gc.freeze()  # the parent's heap stays out of this process's collections
        _warm_up()
        data = _read_all(requests)
        if data:
            from smclab.analysis.plots import figure_share
            from smclab.diagrams.result import RunResult

            request = json.loads(data)
            result = RunResult.load(request["run"])
            with figure_share(index, count):
                paths = setup.plots(result, Path(request["out"]))
            _write_all(replies, json.dumps({"paths": [str(p) for p in paths]}).encode())
        status = 0
    except BaseException:  # noqa: BLE001 - reported to the parent, which raises it
        with contextlib.suppress(BaseException):
            _write_all(replies, json.dumps({"error": traceback.format_exc()}).encode())
    finally:
        os._exit(status)


def _warm_up():
    """Import matplotlib and draw one small figure to PNG in memory: its font, renderer and
    PNG writer are then loaded when the run's figures are drawn."""
    from smclab.analysis.plots import subplots

    fig, ax = subplots(figsize=(2.0, 1.5))
    ax.plot([0.0, 1.0], [0.0, 1.0], label="warm-up")
    ax.set_title("warm-up")
    ax.set_xlabel("time (s)")
    ax.legend()
    fig.savefig(io.BytesIO(), format="png")


def _write_all(fd, data):
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def _read_all(fd):
    chunks = []
    while chunk := os.read(fd, 65536):
        chunks.append(chunk)
    return b"".join(chunks)
