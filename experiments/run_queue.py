"""The run queue: the runs of several studies on one executor, longest first, into rows files.

:class:`RunQueue` takes studies, each at its tier (:meth:`RunQueue.add`), and side jobs
(:meth:`RunQueue.side`: a function run on the executor beside the runs, such as the
diagrams); :meth:`RunQueue.run` hands every pending run to the executor at once, the longest
horizon first (:func:`horizon`), so no worker waits for another study's last run. Each study's
rows file (:mod:`smclab.experiments.rows`) is rewritten as each of its runs ends, so an
interrupted study resumes: a run whose (id, seed, requested scenario) has a row computed by
the same :func:`~smclab.experiments.rows.code_version` is not run again. Within one queue a
run whose (requested scenario, measures) another run evaluates copies that outcome and its
files (``memo``). When a study's last run ends its rows file is completed and its cross-run
figures drawn.
"""

import concurrent.futures
import shutil
from pathlib import Path

from smclab.diagrams.io import atomic_folder
from smclab.diagrams.resolve import resolve
from smclab.diagrams.scenario_files import dump_scenario
from smclab.experiments.rows import code_version, previous_rows, write_rows
from smclab.experiments.study_run import evaluate, measure_function, now
from smclab.experiments.study_spec import FIGURES, load_study

__all__ = ["RunQueue", "horizon"]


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
    ``workers``: what the rows files record as the executor's size.
    """

    def __init__(self, executor, out_dir, *, checkpoint=None, progress=None, memo=None,
                 workers=None):
        self.executor, self.out_dir, self.checkpoint = executor, Path(out_dir), checkpoint
        self.say = progress or (lambda line: None)
        self.memo = {} if memo is None else memo
        self.workers = workers
        self.jobs, self.sides = [], []

    def add(self, study, *, quick=False, full=True):
        """Queue ``study`` (a :class:`~smclab.experiments.study_spec.Study` or a name) at a
        tier (:meth:`~smclab.experiments.study_spec.Study.selected`); returns the path of
        its rows file."""
        study = load_study(study) if isinstance(study, str) else study
        job = _StudyJob(study, self, quick, full)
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
                if key in self.memo and _copy(self.memo[key], job.folder(i), job.figures(i)):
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
        if self.executor is None:
            for members in todo:
                self._finish(members, evaluate(*_call(members)))
            for function, args in self.sides:
                function(*args)
        else:
            sides = [self.executor.submit(function, *args) for function, args in self.sides]
            futures = {self.executor.submit(evaluate, *_call(members)): members
                       for members in todo}
            for future in concurrent.futures.as_completed(futures):
                self._finish(futures[future], future.result())
            for future in sides:
                future.result()
        return [job.path for job in self.jobs]

    def _finish(self, members, out):
        """Store ``out``, the outcome of ``members``' one simulation, in each of them."""
        (job, i), names = members[0], _measure_names(members)
        job.store(i, _outcome_of(out, names, job.study.measures))
        lead = f"{job.study.name}/{job.runs[i].folder}"
        for other, j in members[1:]:
            mine = _outcome_of(out, names, other.study.measures)
            if _copy((mine, job.folder(i), lead), other.folder(j), other.figures(j)):
                other.store(j, mine, lead)
            else:
                other.store(j, other.evaluate(j))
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


class _StudyJob:
    """One study's runs of a tier and its rows file, filled in as the runs end."""

    def __init__(self, study, queue, quick, full):
        self.study, self.quick, self.queue = study, quick, queue
        self.path = queue.out_dir / study.name / "rows.json"
        self.runs = study.selected(quick, full)
        self.requests = [dump_scenario(run.scenario) for run in self.runs]
        previous = previous_rows([self.path, queue.checkpoint])
        code = code_version()
        self.rows = [_same_code(previous.get((run.id, run.seed, text)), code)
                     for run, text in zip(self.runs, self.requests)]
        self.kept = [] if quick else _outside(study, self.runs, previous)
        self.closed = False
        for i, row in enumerate(self.rows):
            if row is not None:
                _remember(queue.memo, self.key(i), (_outcome(row), self.folder(i),
                                                    f"{study.name}/{self.runs[i].folder}"))

    def key(self, i):
        return self.requests[i], self.study.measures

    def folder(self, i):
        run = self.runs[i]
        return self.queue.out_dir / self.study.name / run.folder if run.files else None

    def figures(self, i):
        return self.runs[i].files and self.runs[i].figures

    def evaluate(self, i):
        return evaluate(self.requests[i], self.study.measures, self.folder(i), self.figures(i))

    def simulation(self, i):
        """What identifies run ``i``'s simulation: its resolved scenario's text (the request
        and measures of one that does not resolve)."""
        try:
            return dump_scenario(resolve(self.runs[i].scenario)[3])
        except ValueError:
            return self.key(i)

    def pending(self):
        return [i for i, row in enumerate(self.rows) if row is None]

    def facts(self):
        """The rows file's ``tier`` (the widest tier all of whose runs have rows; default for
        a study without full-tier runs; quick; else partial) and ``workers``."""
        study, rows = self.study, [*self.rows, *self.kept]
        have = {(r["id"], r["seed"], r["request"]) for r in rows if r is not None}
        tiers = (("full", True), ("default", False)) if any(r.full for r in study.runs) \
            else (("default", False),)
        tier = "quick" if self.quick else next(
            (t for t, wide in tiers if all((r.id, r.seed, dump_scenario(r.scenario)) in have
                                           for r in study.selected(False, wide))), "partial")
        return {"tier": tier, "workers": self.queue.workers}

    def write(self, done, complete):
        checkpoint = Path(self.queue.checkpoint) if self.queue.checkpoint else self.path
        for target in {self.path, checkpoint}:
            write_rows(target, self.study, self.quick, [*done, *self.kept], complete,
                       self.facts())

    def store(self, i, out, copied=None):
        run, name = self.runs[i], self.study.name
        _remember(self.queue.memo, self.key(i), (out, self.folder(i), f"{name}/{run.folder}"))
        out = out | {"wall_s": 0.0, "cpu_s": 0.0, "started": now()} if copied else out
        self.rows[i] = {"id": run.id, "seed": run.seed, "request": self.requests[i], **out,
                        "folder": f"{name}/{run.folder}" if run.files and out["measures"]
                        is not None else None, "finished": now(), "copied_from": copied,
                        "code": code_version()}
        done = [r for r in self.rows if r is not None]
        self.write(done, len(done) == len(self.rows))
        self.queue.say(f"{name}: {run.folder} ({len(done)}/{len(self.rows)}) "
                       f"{out['wall_s']:.1f} s" + (f" (copied from {copied})" if copied else ""))

    def close_if_done(self):
        """Once every run has its row: the rows file complete, then the study's figures."""
        if self.closed or self.pending():
            return
        self.closed = True
        self.write(self.rows, True)
        if self.study.measures in FIGURES:
            measure_function(FIGURES[self.study.measures])([*self.rows, *self.kept],
                                                           self.path.parent)


_OUTCOME = ("scenario", "measures", "diverged", "failure", "wall_s", "cpu_s", "started")


def _same_code(row, code):
    """``row`` if the code that computed it is ``code``, else ``None`` (run it again)."""
    return row if row is not None and row.get("code") == code else None


def _outcome(row):
    """What :func:`~smclab.experiments.study_run.evaluate` returned, from a row or an
    outcome."""
    return {key: row.get(key) for key in _OUTCOME}


def _remember(memo, key, entry):
    """Put ``entry`` in ``memo`` unless it holds one for ``key`` with files already."""
    if key not in memo or (memo[key][1] is None and entry[1] is not None):
        memo[key] = entry


def _copy(entry, target, figures=False):
    """Whether ``entry`` (an outcome, the folder its files went to and its run's name) can
    stand for a run saving its files to ``target`` (``None``: none), with its figures if
    ``figures`` (a run that diverged has none to give); the files are copied there."""
    source = entry[1]
    if target is None:
        return True
    if source is None or not (Path(source) / "run.npz").exists():
        return False
    if figures and entry[0]["diverged"] is None and not any(Path(source).glob("*.png")):
        return False
    if Path(source) != Path(target):
        with atomic_folder(Path(target)) as stage:
            shutil.copytree(source, stage, dirs_exist_ok=True)
    return True


def _outside(study, runs, previous):
    """The rows in ``previous`` of ``study``'s runs (every tier but quick) not in ``runs``,
    whatever code computed them (the report says when each ran)."""
    chosen = {(run.id, run.seed) for run in runs}
    out = []
    for run in study.selected(False, True):
        if (run.id, run.seed) in chosen:
            continue
        row = previous.get((run.id, run.seed, dump_scenario(run.scenario)))
        if row is not None:
            out.append(row)
    return out
