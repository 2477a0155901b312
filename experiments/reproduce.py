"""``smclab reproduce``: run every study (:mod:`smclab.experiments.study`), draw the diagrams,
then render ``report.md`` (:mod:`smclab.experiments.report`) from the rows.

The studies' runs are evaluated in ``workers`` spawned processes (or on a Dask scheduler).
Re-running into the same folder resumes: a run whose row is already there is not run again.
"""

from pathlib import Path

__all__ = ["reproduce"]


def reproduce(out, *, quick=False, workers=2, dask=None, quiet=False):
    """Run every study into ``out``, draw the diagrams and write ``out/report.md``; return
    its path. ``workers`` 1 (and no ``dask``): in this process."""
    from smclab.experiments.pictures import draw_diagrams
    from smclab.experiments.report import write_report
    from smclab.experiments.study import available_studies, run_study_on
    from smclab.tuning.executors import open_executor

    if not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = (lambda line: None) if quiet else (lambda line: print(line, flush=True))
    pool = {"workers": workers} if dask is None and workers > 1 else {"dask": dask}
    with open_executor(**pool) as executor:
        for name in available_studies():
            say(f"study {name} ...")
            run_study_on(executor, name, out, quick=quick, progress=say)
    draw_diagrams(out)
    path = write_report(out)
    say(f"wrote {path}")
    return path
