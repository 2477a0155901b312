"""One study in a run queue: its runs of a tier and its rows file, filled in as they end.

:class:`StudyJob` reads the study's rows file (and the queue's checkpoint) and keeps a row for
a run of the same (id, seed, request) computed by this
:func:`~smclab.experiments.rows.code_version`; the rows of the study's other tiers that the
file holds are kept beside them (:func:`keep_outside`). Each run's row is stored as it ends and
appended to the rows journal (:func:`~smclab.experiments.rows.append_row`); the rows file is
rewritten whenever the rows stored have doubled since its last write, when the queue is
interrupted (:meth:`StudyJob.flush`) and, complete, when the last run ends, so its writes
cost a few times its final size in all rather than one whole file per run. The study's
cross-run figures are drawn when the last run ends.
"""

import shutil
from pathlib import Path

from smclab.diagrams.io import atomic_folder
from smclab.diagrams.resolve import resolve
from smclab.diagrams.scenario_files import dump_scenario
from smclab.experiments.rows import (
    append_row,
    code_version,
    journal_path,
    previous_rows,
    write_rows,
)
from smclab.experiments.study_run import measure_function, now
from smclab.experiments.study_spec import FIGURES

__all__ = ["StudyJob", "copy_files", "keep_outside"]


class StudyJob:
    """One study's runs of a tier and its rows file, filled in as the runs end: a run whose
    row is there under the same code, or whose outcome the memo holds, is not run again."""

    def __init__(self, study, queue, quick, full):
        """``study`` at a tier (``quick``, else ``full`` or the default) in ``queue`` (its
        results folder, checkpoint, memo, progress and workers)."""
        self.study, self.quick, self.queue = study, quick, queue
        self.path = queue.out_dir / study.name / "rows.json"
        self.runs = study.selected(quick, full)
        self.requests = [dump_scenario(run.scenario) for run in self.runs]
        self.dumps = {} if quick else {(r.id, r.seed): t for r, t in zip(self.runs,
                                                                           self.requests)}
        previous = previous_rows([self.path, queue.checkpoint])
        code = code_version()
        self.rows = [_same_code(previous.get((run.id, run.seed, text)), code)
                     for run, text in zip(self.runs, self.requests)]
        self.kept = [] if quick else keep_outside(study, self.runs, previous)
        self.closed = False
        self.done = sum(row is not None for row in self.rows)
        self.written = self.done  # rows stored at the rows file's last write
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

    def request(self, i):
        """The arguments of :func:`~smclab.experiments.study_run.evaluate` for run ``i``."""
        return self.requests[i], self.study.measures, self.folder(i), self.figures(i)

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
            (t for t, wide in tiers if all((r.id, r.seed, self._request_of(r)) in have
                                           for r in study.selected(False, wide))), "partial")
        return {"tier": tier, "workers": self.queue.workers}

    def _request_of(self, run):
        """``run``'s request text, dumped once per run of the study."""
        key = (run.id, run.seed)
        if key not in self.dumps:
            self.dumps[key] = dump_scenario(run.scenario)
        return self.dumps[key]

    def targets(self):
        """The rows files this job writes: its own and the queue's checkpoint."""
        checkpoint = Path(self.queue.checkpoint) if self.queue.checkpoint else self.path
        return sorted({self.path, checkpoint})

    def write(self, complete):
        """Rewrite the rows files with every row stored (and the kept ones)."""
        done = [r for r in self.rows if r is not None]
        for target in self.targets():
            write_rows(target, self.study, self.quick, [*done, *self.kept], complete,
                       self.facts())
        self.written = self.done

    def flush(self):
        """Rewrite the rows files if a row was stored since their last write (an interrupted
        queue leaves them holding every row that ended)."""
        if not self.closed and self.done > self.written:
            self.write(False)

    def store(self, i, out, copied=None):
        run, name = self.runs[i], self.study.name
        _remember(self.queue.memo, self.key(i), (out, self.folder(i), f"{name}/{run.folder}"))
        out = out | {"wall_s": 0.0, "cpu_s": 0.0, "started": now()} if copied else out
        self.done += self.rows[i] is None
        self.rows[i] = {"id": run.id, "seed": run.seed, "request": self.requests[i], **out,
                        "folder": f"{name}/{run.folder}" if run.files and out["measures"]
                        is not None else None, "finished": now(), "copied_from": copied,
                        "code": code_version()}
        for target in self.targets():
            append_row(target, self.rows[i])
        if self.done >= 2 * self.written and self.done < len(self.rows):
            self.write(False)
        self.queue.say(f"{name}: {run.folder} ({self.done}/{len(self.rows)}) "
                       f"{out['wall_s']:.1f} s" + (f" (copied from {copied})" if copied else ""))

    def close_if_done(self):
        """Once every run has its row: the rows file complete, then the study's figures."""
        if self.closed or self.pending():
            return
        self.closed = True
        self.write(True)
        for target in self.targets():  # the rows file holds every row now
            journal_path(target).unlink(missing_ok=True)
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


def copy_files(entry, target, figures=False):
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


def keep_outside(study, runs, previous):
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
