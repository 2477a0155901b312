"""Where a benchmark's CPU goes: this process by thread, each worker, the rows' own, the tree.

:func:`run_bench` runs a bench study on :func:`~smclab.tuning.executors.open_executor` in one
:class:`~smclab.experiments.run_queue.RunQueue` and returns its usage (:func:`usage_line` says
it in one line): the wall and CPU seconds of this process (by thread on Linux: the main
thread's rows bookkeeping, a Dask cluster's event loop with its scheduler and nannies, a process
pool's manager), each worker process's CPU seconds as it reported them at its last run's end,
beside its runs' own (the rows' ``cpu_s``: building, simulating, measuring, saving), and the
whole process tree's (this process and every child it waited for, as ``/usr/bin/time`` counts
them). ``smclab bench`` prints the line and writes the usage to ``usage.json`` beside the rows.
"""

import os
import resource
import threading
import time
from pathlib import Path

__all__ = ["run_bench", "thread_cpu", "usage_line"]


def _tree_cpu():
    """CPU seconds of this process and of its children that have ended and been waited for."""
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                          resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def thread_cpu():
    """``{thread name: CPU seconds}`` of this process's live threads (Linux's
    ``/proc/self/task``; ``{}`` elsewhere); threads of one name are summed."""
    names = {thread.native_id: thread.name for thread in threading.enumerate()}
    tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100
    out = {}
    try:
        tasks = os.listdir("/proc/self/task")
    except OSError:
        return out
    for task in tasks:
        try:
            stat = Path(f"/proc/self/task/{task}/stat").read_text()
        except OSError:
            continue  # the thread ended meanwhile
        fields = stat.rpartition(")")[2].split()  # after the command name, which may hold spaces
        seconds = (int(fields[11]) + int(fields[12])) / tick  # utime, stime
        # A thread started by a library's C++ code has no Python name.
        name = names.get(int(task), "other")
        name = name.split("-")[0] if name.startswith(("Thread-", "Dask-")) else name
        out[name] = round(out.get(name, 0.0) + seconds, 2)
    return out


def run_bench(study, out_dir, *, quick=False, workers=None, dask=None, progress=None):
    """Run the bench ``study`` into ``out_dir`` on ``open_executor(workers=workers,
    dask=dask)`` and return ``(rows path, usage)``.

    ``usage``: ``wall_s``; ``process_cpu_s`` (this process, from before the executor opens to
    after it closes) and ``threads`` (:func:`thread_cpu` from before it opens to before it
    closes);
    ``workers``, ``{"host:pid": {"cpu_s", "rows_cpu_s", "runs"}}``
    (:attr:`~smclab.experiments.run_queue.RunQueue.processes`); ``rows_cpu_s``, the sum of this
    run's evaluations' own CPU seconds; ``tree_cpu_s``, this process and its ended children.
    """
    from smclab.experiments.run_queue import RunQueue
    from smclab.tuning.executors import open_executor

    wall, cpu, tree, before = time.perf_counter(), time.process_time(), _tree_cpu(), thread_cpu()
    size = (workers or 1) if dask is None else "dask"
    with open_executor(workers=workers, dask=dask) as executor:
        queue = RunQueue(executor, out_dir, progress=progress, workers=size)
        path = queue.add(study, quick=quick)
        queue.run()
        threads = {name: round(seconds - before.get(name, 0.0), 2)
                   for name, seconds in thread_cpu().items()}
    processes = {key: {"cpu_s": round(p["cpu_s"], 2), "rows_cpu_s": round(p["rows_cpu_s"], 2),
                       "runs": p["runs"]} for key, p in sorted(queue.processes.items())}
    usage = {"executor": size, "wall_s": round(time.perf_counter() - wall, 2),
             "process_cpu_s": round(time.process_time() - cpu, 2), "threads": threads,
             "workers": processes, "rows_cpu_s": round(queue.rows_cpu_s, 2),
             "tree_cpu_s": round(_tree_cpu() - tree, 2)}
    return path, usage


def usage_line(usage):
    """``usage`` (:func:`run_bench`'s) in one line."""
    workers = usage["workers"]
    parts = [f"wall {usage['wall_s']:.1f} s", f"CPU: this process {usage['process_cpu_s']:.1f} s"]
    if usage["threads"]:
        top = sorted(usage["threads"].items(), key=lambda item: -item[1])[:3]
        parts[-1] += " (" + ", ".join(f"{name} {seconds:.1f}" for name, seconds in top) + ")"
    if workers:
        parts.append(f"{len(workers)} workers {sum(w['cpu_s'] for w in workers.values()):.1f} s"
                     f" (their runs' own {sum(w['rows_cpu_s'] for w in workers.values()):.1f})")
    parts += [f"rows {usage['rows_cpu_s']:.1f} s", f"tree {usage['tree_cpu_s']:.1f} s"]
    return ", ".join(parts)
