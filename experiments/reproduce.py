"""``smclab reproduce``: run every study (:mod:`smclab.experiments.study`), draw the diagrams,
then render ``report.md`` (:mod:`smclab.experiments.report`) from the rows.

Three tiers (:data:`~smclab.experiments.study.TIERS`): ``quick`` (the runs flagged quick, short
horizons), the default (every run without ``full: true``: each paper's main comparison) and
``full`` (every run: the NAO's other TDE variants, carpet-seed walk-quality tables, speed plans and
period study, the arm on a continuous plant, the exo's PD under the heavier model). Every
tier also runs the robustness benchmark's quick ladders
(:func:`~smclab.experiments.bench.quick_bench_studies`; the full benchmark is ``smclab
bench``'s, and its rows, when there, are kept and rendered). Every run of every study, and the
diagrams, go to one :class:`~smclab.experiments.run_queue.RunQueue`, the longest first, in
``workers`` spawned processes (or on a Dask scheduler). Re-running into the same folder
resumes: a run whose row is there, computed by the same code, is not run again, and within one
reproduce a run whose requested scenario and measures another run already evaluated copies
that outcome. ``OUT/reproduce.json`` records the tier, the workers, when it started and ended,
its wall time and the CPU time of this process and its workers, for the report.
"""

import resource
import time
from pathlib import Path

__all__ = ["reproduce"]


def _cpu_seconds():
    """User and system CPU seconds of this process and of its children that have ended."""
    own, children = (resource.getrusage(who) for who in (resource.RUSAGE_SELF,
                                                          resource.RUSAGE_CHILDREN))
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _check_tier(out, quick):
    """``ValueError`` for a ``quick`` reproduce into a folder of a longer tier: the quick runs
    share their ids with the longer ones at shorter horizons, so they would replace them."""
    import json

    record = out / "reproduce.json"
    if not quick or not record.is_file():
        return
    tier = json.loads(record.read_text()).get("tier")
    if tier in ("default", "full"):
        raise ValueError(f"{out} holds a {tier} reproduce ({record.name}); a quick one would "
                         f"replace its rows with short-horizon runs: choose another --out")


def reproduce(out, *, quick=False, full=False, workers=2, dask=None, quiet=False):
    """Run every study's tier (``quick``, ``full``, else the default) into ``out``, draw the
    diagrams and write ``out/report.md``; return its path. ``workers`` 1 (and no ``dask``):
    in this process. A quick reproduce into the folder of a default or full one is refused
    (``ValueError``): its rows would replace the longer runs'."""
    from smclab.diagrams.io import write_json
    from smclab.experiments.bench import quick_bench_studies
    from smclab.experiments.pictures import draw_diagrams
    from smclab.experiments.report import write_report
    from smclab.experiments.run_queue import RunQueue
    from smclab.experiments.study import available_studies
    from smclab.experiments.study_run import now
    from smclab.tuning.executors import open_executor

    if not (isinstance(workers, int) and not isinstance(workers, bool) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if quick and full:
        raise ValueError("quick and full are two tiers: choose one")
    out = Path(out)
    _check_tier(out, quick)
    start, cpu, started = time.perf_counter(), _cpu_seconds(), now()
    out.mkdir(parents=True, exist_ok=True)
    say = (lambda line: None) if quiet else (lambda line: print(line, flush=True))
    pool = {"workers": workers} if dask is None and workers > 1 else {"dask": dask}
    size = workers if dask is None else "dask"
    names = available_studies()
    with open_executor(**pool) as executor:
        queue = RunQueue(executor, out, progress=say, workers=size)
        for name in names:
            queue.add(name, quick=quick, full=full)
        benches = quick_bench_studies(out, progress=say)
        for study in benches:
            queue.add(study, quick=True)
        queue.side(draw_diagrams, out)
        say(f"studies {', '.join([*names, *(s.name for s in benches)])} and the diagrams ...")
        queue.run()
    tier = "quick" if quick else "full" if full else "default"
    write_json(out / "reproduce.json", {
        "tier": tier, "workers": size, "started": started, "finished": now(),
        "wall_s": round(time.perf_counter() - start, 1),
        "cpu_s": round(_cpu_seconds() - cpu, 1)})
    path = write_report(out)
    say(f"wrote {path}")
    return path
