"""The report's "How long each section took" table, from the rows' clocks and reproduce.json."""

__all__ = ["timing_table"]


def _clock(stamp):
    """The time of day of an ISO 8601 ``stamp`` (``-`` for none)."""
    return stamp[11:19] if stamp else "-"


def _span(first, last):
    """Seconds from ISO 8601 ``first`` to ``last`` (``None`` unless both are given)."""
    import datetime

    if not (first and last):
        return None
    return (datetime.datetime.fromisoformat(last)
            - datetime.datetime.fromisoformat(first)).total_seconds()


def timing_table(timings, whole=None):
    """The "How long each section took" section from ``[(name, rows file data)]`` and
    ``whole``, the content of ``reproduce.json`` (``None``: not written by a reproduce)."""
    lines = ["## How long each section took", "",
             "Per section: the wall and CPU time summed over its runs (each as it ran, in "
             "whichever worker: building, simulating, measuring, saving; a run copied from an "
             "identical one counts 0), when its first run started and its last ended (UTC), "
             "the span between them, the workers, its tier (quick, default or full: `smclab "
             "reproduce --help`) and when its rows were written. The sections share one queue "
             "of runs, so their spans overlap.", "",
             "| section | wall time (s) | CPU time (s) | first start | last end | span (s) | "
             "workers | tier | runs | written |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    full = []
    for name, data in timings:
        rows = data["rows"]
        first = min((r["started"] for r in rows if r.get("started")), default=None)
        last = max((r["finished"] for r in rows if r.get("finished")), default=None)
        span = _span(first, last)
        note = "" if data.get("complete", True) else " (incomplete)"
        cpu = [r.get("cpu_s") for r in rows]
        cpu = "-" if None in cpu else f"{sum(cpu):.1f}"
        lines.append(f"| {name} | {sum(r.get('wall_s') or 0.0 for r in rows):.1f} | "
                     f"{cpu} | {_clock(first)} | "
                     f"{_clock(last)} | {'-' if span is None else f'{span:.0f}'} | "
                     f"{data.get('workers') or '-'} | {data.get('tier', '-')}{note} | "
                     f"{len(rows)} | {data.get('written', '-')} |")
        full.append(_full_tier(name, data))
    if whole:
        lines += ["", f"The whole `smclab reproduce` ({whole['tier']} tier, "
                  f"{whole['workers']} workers), started {whole['started']}: "
                  f"{whole['wall_s']:.1f} s wall up to this report, {whole['cpu_s']:.1f} s CPU "
                  "in its process and its workers (the runs, the diagrams, the figures)."]
    full = [line for line in full if line]
    if full:
        lines += ["", "Beyond the default tier (`smclab reproduce --full`, `smclab bench`): "
                  + "; ".join(full) + "."]
    return "\n".join(lines)


def _full_tier(name, data):
    """How many of study ``name``'s full-tier-only runs have rows here, and when the last
    finished; for a benchmark, whether its rows are `smclab bench`'s (empty for a study
    without such runs or not shipped)."""
    from smclab.experiments.study import available_studies, load_study

    rows = data["rows"]
    if name.startswith("bench-") and not data.get("quick", True):
        last = max((r.get("finished") or "" for r in rows), default="")
        return (f"{name}: {len(rows)} runs of `smclab bench`"
                + (f", the last finished {last}" if last else ""))
    if name not in available_studies() or any(r.get("request") is None for r in rows):
        return ""
    heavy = {(run.id, run.seed) for run in load_study(name).runs if run.full}
    if not heavy:
        return ""
    here = [r for r in rows if (r["id"], r["seed"]) in heavy]
    if not here:
        return f"{name} not run ({len(heavy)} runs)"
    last = max((r.get("finished") or "" for r in here), default="")
    return (f"{name} {len(here)} of {len(heavy)} runs"
            + (f", the last finished {last}" if last else ""))
