"""The run queue: the runs of several studies on one executor, longest first, into rows files.

:class:`RunQueue` takes studies, each at its tier (:meth:`RunQueue.add`), and side jobs
(:meth:`RunQueue.side`: a function run on the executor beside the runs, such as the
diagrams); :meth:`RunQueue.run` hands every pending run to the executor at once, the longest
horizon first (:func:`horizon`), so no worker waits for another study's last run. Runs whose
scenarios resolve to the same one are one simulation, measured by each study's function. Each
study's rows (:class:`~smclab.experiments.study_job.StudyJob`) are journaled as each of its
runs ends, so an interrupted study resumes: a run whose (id, seed, requested scenario) has a
row computed by the same :func:`~smclab.experiments.rows.code_version` is not run again, and
one whose (requested scenario, measures) another run of the queue's ``memo`` evaluated copies
that outcome and its files. Each evaluation on an executor also reports the CPU seconds its
worker process has used so far (:func:`evaluate_reporting`); :attr:`RunQueue.processes` keeps
the latest of each worker.
"""

import os
import resource
import socket
from pathlib import Path

from smclab.experiments.study_job import StudyJob, copy_files
from smclab.experiments.study_run import evaluate
from smclab.experiments.study_spec import load_study
from smclab.tuning.evaluate import gather_retrying

__all__ = ["RunQueue", "evaluate_reporting", "horizon", "process_cpu"]


def process_cpu():
    """User and system CPU seconds this process has used since it started."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def evaluate_reporting(*args):
    """:func:`~smclab.experiments.study_run.evaluate` of ``args``, and ``{"host", "pid",
    "cpu_s"}`` of the process that ran it, its CPU seconds up to the evaluation's end (its
    start-up, imports and every evaluation it ran)."""
    out = evaluate(*args)
    return out, {"host": socket.gethostname(), "pid": os.getpid(), "cpu_s": process_cpu()}


def _task(item):
    """A queue's task in a worker: ``("side", function, args)`` runs the side job,
    ``("run", k, args)`` evaluates simulation ``k`` (:func:`evaluate_reporting`)."""
    if item[0] == "side":
        return "side", item[1](*item[2])
    return ("run", item[1], *evaluate_reporting(*item[2]))


def horizon(scenario):
    """The simulated seconds of ``scenario`` (its robot's default duration when it has none):
    the order in which :class:`RunQueue` hands runs out, longest first."""
    if scenario.duration is not None:
        return float(scenario.duration)
    from smclab.diagrams.robots import get_robot

    return float(get_robot(scenario.robot).default_duration)


class RunQueue:
    """Studies' runs and side jobs for one ``executor`` (``None``: in this process).

    ``out_dir``: the results folder (``NAME/rows.json`` per study); ``checkpoint``: a rows
    file every study's partial rows are also written to and resumed from; ``progress(line)``
    is called as each run ends; ``memo``: a dict shared between queues (one per reproduce);
    ``workers``: what the rows files record as the executor's size. After :meth:`run`,
    ``rows_cpu_s`` is the sum of the evaluations' own CPU seconds (their rows' ``cpu_s``) and,
    on an executor, ``processes`` is ``{"host:pid": {"cpu_s", "rows_cpu_s", "runs"}}`` of each
    worker process that evaluated a run: its CPU seconds as it reported them at its last
    evaluation's end, the sum of its evaluations' own, and their count.
    """

    def __init__(self, executor, out_dir, *, checkpoint=None, progress=None, memo=None,
                 workers=None):
        self.executor, self.out_dir, self.checkpoint = executor, Path(out_dir), checkpoint
        self.say = progress or (lambda line: None)
        self.memo = {} if memo is None else memo
        self.workers = workers
        self.jobs, self.sides = [], []
        self.processes, self.rows_cpu_s = {}, 0.0

    def add(self, study, *, quick=False, full=True):
        """Queue ``study`` (a :class:`~smclab.experiments.study_spec.Study` or a name) at a
        tier (:meth:`~smclab.experiments.study_spec.Study.selected`); returns the path of
        its rows file."""
        study = load_study(study) if isinstance(study, str) else study
        job = StudyJob(study, self, quick, full)
        self.jobs.append(job)
        return job.path

    def side(self, function, *args):
        """Run ``function(*args)`` on the executor beside the runs (first in line; in this
        process after the runs without an executor)."""
        self.sides.append((function, args))

    def run(self):
        """Evaluate every pending run; returns the rows files' paths in the order added.

        Runs whose scenarios resolve to the same one (:func:`~smclab.diagrams.resolve.resolve`:
        the same simulation) are simulated once, measured by each one's measure function;
        the run that saves figures (else files) leads, and the others copy its files.
        """
        groups, todo = {}, []
        for job in self.jobs:
            for i in job.pending():
                key = job.key(i)
                if key in self.memo and copy_files(self.memo[key], job.folder(i), job.figures(i)):
                    job.store(i, self.memo[key][0], self.memo[key][2])
                    continue
                simulation = job.simulation(i)
                if simulation not in groups:
                    groups[simulation] = []
                    todo.append(simulation)
                groups[simulation].append((job, i))
        for members in groups.values():
            members.sort(key=lambda m: (not m[0].figures(m[1]), m[0].folder(m[1]) is None))
        todo = [groups[s] for s in todo]
        todo.sort(key=lambda members: -horizon(members[0][0].runs[members[0][1]].scenario))
        for job in self.jobs:
            job.close_if_done()
        try:
            self._evaluate(todo)
        except BaseException:
            for job in self.jobs:  # interrupted: the rows files hold every row that ended
                job.flush()
            raise
        return [job.path for job in self.jobs]

    def _evaluate(self, todo):
        """Simulate each simulation of ``todo`` (lists of members) and the side jobs."""
        if self.executor is None:
            for members in todo:
                self._finish(members, evaluate(*_call(members)))
            for function, args in self.sides:
                function(*args)
            return
        # Lost workers (a broken pool, a Dask KilledWorker) have the unfinished tasks submitted
        # again, after a restart of the pool; a finished one is never run again.
        tasks = [(_task, ("side", function, args)) for function, args in self.sides]
        tasks += [(_task, ("run", k, _call(members))) for k, members in enumerate(todo)]
        gather_retrying(self.executor, tasks, on_outcome=lambda outcome: self._record(
            todo, outcome))

    def _record(self, todo, outcome):
        """Account and store the outcome ``("run", k, out, process)`` of ``todo[k]``."""
        if outcome[0] != "run":
            return
        _, k, out, process = outcome
        entry = self.processes.setdefault(f"{process['host']}:{process['pid']}",
                                          {"cpu_s": 0.0, "rows_cpu_s": 0.0, "runs": 0})
        entry["cpu_s"] = max(entry["cpu_s"], process["cpu_s"])
        entry["rows_cpu_s"] += out.get("cpu_s", 0.0)
        entry["runs"] += 1
        self._finish(todo[k], out)

    def _finish(self, members, out):
        """Store ``out``, the outcome of ``members``' one simulation, in each of them."""
        self.rows_cpu_s += out.get("cpu_s", 0.0)
        (job, i), names = members[0], _measure_names(members)
        job.store(i, _outcome_of(out, names, job.study.measures))
        lead = f"{job.study.name}/{job.runs[i].folder}"
        for other, j in members[1:]:
            mine = _outcome_of(out, names, other.study.measures)
            if copy_files((mine, job.folder(i), lead), other.folder(j), other.figures(j)):
                other.store(j, mine, lead)
            else:
                other.store(j, evaluate(*other.request(j)))
        for done in {id(j): j for j, _ in members}.values():
            done.close_if_done()


def _measure_names(members):
    """The measure functions of ``members``, each once, in order."""
    return list(dict.fromkeys(job.study.measures for job, _ in members))


def _call(members):
    """The arguments of :func:`~smclab.experiments.study_run.evaluate` for ``members``' one
    simulation: the lead's request, folder and figures, and one measure name or several."""
    (job, i), names = members[0], _measure_names(members)
    return (job.requests[i], names[0] if len(names) == 1 else tuple(names), job.folder(i),
            job.figures(i))


def _outcome_of(out, names, name):
    """The outcome for measure function ``name`` of an evaluation of ``names``."""
    if len(names) == 1:
        return out
    return out | {"measures": (out["measures"] or {}).get(name)}
