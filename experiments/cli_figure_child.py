"""The processes that draw ``smclab run``'s figures: the forked child and its shares.

:class:`~smclab.experiments.cli_figures.ForkedFigures` forks the child before the simulation;
the child runs :func:`child_main`. It imports matplotlib, draws one small figure, lays out the
run's joint figure (:func:`_warm_up`) and then forks the other shares' processes from itself,
so each starts with matplotlib loaded and the joint figure laid out, all while the parent
simulates. When the run's request comes (the path of its ``run.npz`` and the folder to draw
into), the child passes it on to every share's process, and each loads the run and draws its
share of the setup's figures (:func:`~smclab.analysis.plots.figure_share`). The child
gathers their paths, or the first failure, and answers the parent.

Every process here leaves by ``os._exit``, so no ``finally`` of the parent's and no ``atexit``
hook runs twice. A share's process exits by itself when its request reads end-of-file with
nothing in it (the parent had no run to draw), and the child reaps its shares before it
exits.
"""

import contextlib
import gc
import io
import json
import os
import signal
import traceback
from pathlib import Path

__all__ = ["FiguresFailed", "child_main", "read_all", "write_all"]


class FiguresFailed(RuntimeError):
    """A plotting process failed; ``details`` holds its traceback (or how it died)."""

    def __init__(self, message, details=""):
        super().__init__(message)
        self.details = details


def child_main(setup, count, panels, requests, replies, close):
    """The plotting child's whole life; leaves by ``os._exit``.

    Parameters
    ----------
    setup : Setup
        Whose ``plots(result, out_dir)`` each share's process runs.
    count : int
        How many shares; the child draws share 0 and forks ``count - 1`` processes.
    panels : int
        The run's joint count, whose joint figure is laid out ahead (0: none).
    requests, replies : int
        The file descriptors of the parent's request (read) and of the answer (written):
        ``{"paths": [...]}`` when done, ``{"error": traceback}`` when a share failed.
    close : tuple of int
        The parent's ends of those pipes, closed here.

    Notes
    -----
    The exit status is 0 when done or not asked to draw, 1 when a share failed.
    """
    status, shares = 1, []  # shares: [pid, request fd, reply fd]
    try:
        os.setpgid(0, 0)
        signal.signal(signal.SIGINT, signal.SIG_DFL)
        for fd in close:
            os.close(fd)
        gc.freeze()  # the parent's heap stays out of this process's collections
        _warm_up(panels)
        for index in range(1, count):
            shares.append(_fork_share(setup, index, count,
                                      close=(requests, replies, *_fds(shares))))
        data = read_all(requests)
        for share in shares:  # every share gets the request, or end-of-file alone
            with contextlib.suppress(BrokenPipeError):
                write_all(share[1], data)
            os.close(share[1])
            share[1] = None
        if data:
            request = json.loads(data)
            paths = _draw_share(setup, request["run"], Path(request["out"]), 0, count)
            _gather(shares, paths)
            write_all(replies, json.dumps({"paths": paths}).encode())
        status = 0
    except BaseException as error:  # noqa: BLE001 - reported to the parent, which raises it
        details = getattr(error, "details", "") or traceback.format_exc()
        with contextlib.suppress(BaseException):
            write_all(replies, json.dumps({"error": details}).encode())
    finally:
        with contextlib.suppress(BaseException):
            _reap(shares, kill=status != 0)
        os._exit(status)


def _fds(shares):
    """The open pipe ends of the shares' processes ``shares`` (``[pid, request, reply]``)."""
    return [fd for _, *fds in shares for fd in fds if fd is not None]


def _fork_share(setup, index, count, close):
    """Fork the process of share ``index`` (it closes the fds ``close``); returns ``[pid,
    request write fd, reply read fd]``."""
    request_read, request_write = os.pipe()
    reply_read, reply_write = os.pipe()
    pid = os.fork()
    if pid == 0:
        _share_main(setup, index, count, request_read, reply_write,
                    close=(*close, request_write, reply_read))
    os.close(request_read)
    os.close(reply_write)
    return [pid, request_write, reply_read]


def _gather(shares, paths):
    """Wait for every share's process; each must answer the same ``paths``.

    Raises
    ------
    FiguresFailed
        When a share's process failed (its traceback in ``details``).
    """
    for index, share in enumerate(shares, start=1):
        data = read_all(share[2])
        _, status = os.waitpid(share[0], 0)
        share[0] = None
        code = os.waitstatus_to_exitcode(status)
        reply = json.loads(data) if data else {}
        if code != 0 or reply.get("paths") != paths:
            how = f"killed by signal {-code}" if code < 0 else f"exit status {code}"
            raise FiguresFailed(f"figure share {index} ({how})",
                                reply.get("error") or f"figure share {index}: {how}")


def _reap(shares, kill):
    """Close the shares' pipes and reap their processes, killed first if ``kill``."""
    for share in shares:
        for k in (1, 2):
            if share[k] is not None:
                os.close(share[k])
                share[k] = None
        if share[0] is not None:
            if kill:
                with contextlib.suppress(ProcessLookupError):
                    os.kill(share[0], signal.SIGKILL)
            os.waitpid(share[0], 0)
            share[0] = None


def _share_main(setup, index, count, request, reply, close):
    """A share's process: wait for the request, draw its share, write its paths (or
    traceback) to ``reply`` and leave by ``os._exit`` (at once, on an empty request)."""
    status = 1
    try:
        for fd in close:
            os.close(fd)
        data = read_all(request)
        if data:
            run = json.loads(data)
            paths = _draw_share(setup, run["run"], Path(run["out"]), index, count)
            write_all(reply, json.dumps({"paths": paths}).encode())
        status = 0
    except BaseException:  # noqa: BLE001 - reported to the child, which raises it
        with contextlib.suppress(BaseException):
            write_all(reply, json.dumps({"error": traceback.format_exc()}).encode())
    finally:
        os._exit(status)


def _draw_share(setup, run_path, out, index, count):
    """Load the run saved at ``run_path`` and draw share ``index`` of ``count`` of its
    figures into ``out``; returns every figure's path as a string."""
    from smclab.analysis.plots import figure_share
    from smclab.diagrams.result import RunResult

    result = RunResult.load(run_path)
    with figure_share(index, count):
        return [str(p) for p in setup.plots(result, out)]


def _warm_up(panels=0):
    """Import matplotlib and draw one small figure to PNG in memory: its font, renderer, PNG
    writer and the mathtext parser (a log axis's labels) are then loaded when the run's
    figures are drawn. Then lay out the joint figure of ``panels`` joints (0: none), which the
    shares' processes, forked from this one, inherit."""
    from smclab.analysis.plots import prepare_joint_figure, subplots

    fig, ax = subplots(figsize=(2.0, 1.5))
    ax.semilogy([0.0, 1.0], [1e-3, 1.0], label="warm-up")
    ax.set_title("warm-up")
    ax.set_xlabel("time (s)")
    ax.legend()
    fig.savefig(io.BytesIO(), format="png")
    if panels:
        prepare_joint_figure(panels)


def write_all(fd, data):
    """Write all of the bytes ``data`` to the file descriptor ``fd``."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]


def read_all(fd):
    """Read the file descriptor ``fd`` to end-of-file; returns the bytes."""
    chunks = []
    while chunk := os.read(fd, 65536):
        chunks.append(chunk)
    return b"".join(chunks)
