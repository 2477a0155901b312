"""``smclab reproduce``: run every study (:mod:`smclab.experiments.study`), draw the diagrams,
then render ``report.md`` (:mod:`smclab.experiments.report`) from the rows.

The studies' runs are evaluated in ``workers`` spawned processes (or on a Dask scheduler);
a setup whose comparison is not yet a study runs its section function in the same pool and
leaves its text as ``NAME/section.md``. Re-running into the same folder resumes: a run whose
row is already there is not run again.
"""

import concurrent.futures
import time
from pathlib import Path

from smclab.diagrams.io import write_text

__all__ = ["legacy_section", "reproduce"]


def legacy_section(name, out, quick):
    """Run the section function of setup ``name`` into ``out/name``; write its text to
    ``section.md`` and its wall time to ``wall_s.txt`` (a top-level function for workers)."""
    from smclab.experiments.setups import get_setup

    start = time.perf_counter()
    text = get_setup(name).reproduce(Path(out) / name, quick=quick, progress=False)
    write_text(Path(out) / name / "section.md", text + "\n")
    write_text(Path(out) / name / "wall_s.txt", f"{time.perf_counter() - start:.3f}\n")
    return name


def reproduce(out, *, quick=False, workers=2, dask=None, quiet=False):
    """Run every study and legacy section into ``out``, draw the diagrams and write
    ``out/report.md``; return its path. ``workers`` 1 (and no ``dask``): in this process."""
    from smclab.experiments.pictures import draw_diagrams
    from smclab.experiments.report import write_report
    from smclab.experiments.setups import available_setups, get_setup
    from smclab.experiments.study import available_studies, run_study_on
    from smclab.tuning.executors import open_executor

    if not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say = (lambda line: None) if quiet else (lambda line: print(line, flush=True))
    studies = available_studies()
    legacy = [n for n in available_setups() if n not in studies and get_setup(n).reproduce]
    pool = {"workers": workers} if dask is None and workers > 1 else {"dask": dask}
    with open_executor(**pool) as executor:
        pending = ([executor.submit(legacy_section, n, out, quick) for n in legacy]
                   if executor is not None else [])
        for name in studies:
            say(f"study {name} ...")
            run_study_on(executor, name, out, quick=quick, progress=say)
        if executor is None:
            for name in legacy:
                say(f"section {name} ...")
                legacy_section(name, out, quick)
        for future in concurrent.futures.as_completed(pending):
            say(f"section {future.result()} done")
    draw_diagrams(out)
    path = write_report(out)
    say(f"wrote {path}")
    return path
