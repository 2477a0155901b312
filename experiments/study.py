"""Studies: a paper's comparison as a YAML list of scenarios, run into one rows file.

The pieces live in their own modules and are importable from here:
:mod:`~smclab.experiments.study_spec` (the study file: :class:`Study`, :class:`Run`,
:data:`TIERS`, :data:`MEASURES`), :mod:`~smclab.experiments.study_run` (one run simulated and
measured: :func:`evaluate`), :mod:`~smclab.experiments.rows` (the rows file: :func:`read_rows`,
:data:`LAYOUT`, the code key :func:`code_version`) and :mod:`~smclab.experiments.run_queue`
(the runs of several studies on one executor: :class:`RunQueue`). :func:`run_study` evaluates
one study on :func:`~smclab.tuning.executors.open_executor` (in-process, local workers or
Dask) into ``OUT/NAME/rows.json``; each run's row is journaled as it ends, so a study
interrupted at any point resumes without re-running a run whose row is there under the same
code, and a run with the same requested scenario and measures as one already evaluated
(``memo``) copies it.
"""

from smclab.experiments.rows import LAYOUT, code_version, read_rows
from smclab.experiments.run_queue import RunQueue, horizon
from smclab.experiments.study_run import evaluate
from smclab.experiments.study_spec import (
    FIGURES,
    MEASURES,
    TIERS,
    Run,
    Study,
    available_studies,
    check_keys,
    load_study,
    study_from_text,
)

__all__ = ["FIGURES", "LAYOUT", "MEASURES", "TIERS", "Run", "RunQueue", "Study",
           "available_studies", "check_keys", "code_version", "evaluate", "horizon",
           "load_study", "read_rows", "run_studies_on", "run_study", "run_study_on",
           "study_from_text"]


def run_study(study, out_dir, *, quick=False, full=True, workers=None, dask=None,
              checkpoint=None, progress=None):
    """Run ``study`` (a :class:`Study` or a name) into ``out_dir/NAME/rows.json``.

    ``quick``: the quick tier; else every run (``full``) or the default tier (see
    :meth:`Study.selected`). The runs are evaluated on ``open_executor(workers=workers,
    dask=dask)``. Runs whose (id, seed, requested scenario) already have a row computed by
    this code in that file, or in ``checkpoint`` (a rows file the partial rows are also
    written to), are not run again. ``progress(line)`` is called as each run ends. Returns
    the rows file's path.
    """
    from smclab.tuning.executors import open_executor

    with open_executor(workers=workers, dask=dask) as executor:
        return run_study_on(executor, study, out_dir, quick=quick, full=full,
                            checkpoint=checkpoint, progress=progress,
                            workers=workers or 1 if dask is None else "dask")


def run_study_on(executor, study, out_dir, *, quick=False, full=True, checkpoint=None,
                 progress=None, memo=None, workers=None):
    """:func:`run_study` on an open ``executor`` (``None``: in this process).

    ``memo``: a dict shared between calls (one per reproduce): a run whose (requested
    scenario, measures) another run already evaluated copies that run's outcome (and its
    files) instead of simulating it again. ``workers``: what the rows file records as the
    executor's size. The rows file also keeps the rows of the study's runs outside this tier
    that it holds (a default run after a full one keeps the full tier's rows), and records
    ``tier`` (the widest tier all of whose runs have rows; default for a study without
    full-tier runs) and ``workers``; each row its ``started``, ``finished``, ``wall_s``,
    ``cpu_s`` and ``code``.
    """
    return run_studies_on(executor, [study], out_dir, quick=quick, full=full,
                          checkpoint=checkpoint, progress=progress, memo=memo,
                          workers=workers)[0]


def run_studies_on(executor, studies, out_dir, *, quick=False, full=True, checkpoint=None,
                   progress=None, memo=None, workers=None):
    """:func:`run_study_on` for every study of ``studies`` at once, at one tier, in one
    :class:`RunQueue` (longest horizon first); returns their rows files."""
    queue = RunQueue(executor, out_dir, checkpoint=checkpoint, progress=progress, memo=memo,
                     workers=workers)
    for study in studies:
        queue.add(study, quick=quick, full=full)
    return queue.run()
