"""``smclab reproduce``: run every study (:mod:`smclab.experiments.study`), draw the diagrams,
then render ``report.md`` (:mod:`smclab.experiments.report`) from the rows.

Three tiers (:data:`~smclab.experiments.study.TIERS`): ``quick`` (the runs flagged quick, short
horizons), the default (every run without ``full: true``: each paper's main comparison) and
``full`` (every run: the NAO's carpet-seed walk-quality tables and period study, the exo's PD
under the heavier model). The runs of every study are evaluated together, the longest first,
in ``workers`` spawned processes (or on a Dask scheduler). Re-running into the same folder
resumes: a run whose row is already there is not run again, and within one reproduce a run
whose requested scenario and measures another run already evaluated copies that outcome.
Every tier also runs the robustness benchmark's quick ladders
(:func:`~smclab.experiments.bench.run_quick_benches`).
"""

from pathlib import Path

__all__ = ["reproduce"]


def reproduce(out, *, quick=False, full=False, workers=2, dask=None, quiet=False):
    """Run every study's tier (``quick``, ``full``, else the default) into ``out``, draw the
    diagrams and write ``out/report.md``; return its path. ``workers`` 1 (and no ``dask``):
    in this process."""
    from smclab.experiments.bench import run_quick_benches
    from smclab.experiments.pictures import draw_diagrams
    from smclab.experiments.report import write_report
    from smclab.experiments.study import available_studies, run_studies_on
    from smclab.tuning.executors import open_executor

    if not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if quick and full:
        raise ValueError("quick and full are two tiers: choose one")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = (lambda line: None) if quiet else (lambda line: print(line, flush=True))
    pool = {"workers": workers} if dask is None and workers > 1 else {"dask": dask}
    size = workers if dask is None else "dask"
    names = available_studies()
    with open_executor(**pool) as executor:
        say(f"studies {', '.join(names)} ...")
        run_studies_on(executor, names, out, quick=quick, full=full, progress=say,
                       workers=size)
        say("bench: the quick ladders ...")
        run_quick_benches(executor, out, progress=say, workers=size)
    draw_diagrams(out)
    path = write_report(out)
    say(f"wrote {path}")
    return path
