"""``smclab reproduce``: every paper's section, the law x robot matrix and the diagrams, run in
parallel worker processes, then one ``report.md``."""

import concurrent.futures
import functools
import multiprocessing
import time

from smclab.diagrams.io import write_text
from smclab.diagrams.versions import versions
from smclab.experiments.setups import available_setups, get_setup

__all__ = ["reproduce"]


def _timed(job):
    """``(section text, wall seconds)`` of one section (run in a worker process)."""
    start = time.perf_counter()
    return job(), time.perf_counter() - start


def _jobs(out, quick, progress):
    from smclab.experiments.matrix import matrix_section
    from smclab.experiments.pictures import diagrams_section

    jobs = [(name, functools.partial(get_setup(name).reproduce, out / name, quick=quick,
                                     progress=progress)) for name in available_setups()]
    jobs.append(("matrix", functools.partial(matrix_section, out, quick=quick,
                                             progress=progress)))
    jobs.append(("diagrams", functools.partial(diagrams_section, out)))
    return jobs


def reproduce(out, *, quick=False, workers=2, quiet=False):
    """Run every section into ``out`` and write ``out/report.md``; return its path.

    The sections are independent (each writes its own folder), so ``workers`` processes run
    them side by side (1: in this process, one after the other). A progress line is printed
    as each section starts and ends unless ``quiet``; ``report.md`` lists each section's wall
    time and the whole run's.
    """
    if not (isinstance(workers, int) and workers >= 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    out.mkdir(parents=True, exist_ok=True)
    jobs = _jobs(out, quick, False if quiet or workers > 1 else None)
    say = (lambda line: None) if quiet else (lambda line: print(line, flush=True))
    start = time.perf_counter()
    texts, timings = {}, {}
    if workers == 1:
        for i, (name, job) in enumerate(jobs, 1):
            say(f"[{i}/{len(jobs)}] {name} ...")
            texts[name], timings[name] = _timed(job)
            say(f"[{i}/{len(jobs)}] {name} done in {timings[name]:.1f} s")
    else:
        context = multiprocessing.get_context("spawn")  # no forked Drake state in the workers
        with concurrent.futures.ProcessPoolExecutor(workers, mp_context=context) as pool:
            futures = {}
            for i, (name, job) in enumerate(jobs, 1):
                futures[pool.submit(_timed, job)] = name
                say(f"[{i}/{len(jobs)}] {name} queued")
            for done, future in enumerate(concurrent.futures.as_completed(futures), 1):
                name = futures[future]
                texts[name], timings[name] = future.result()
                say(f"[{done}/{len(jobs)}] {name} done in {timings[name]:.1f} s")
    total = time.perf_counter() - start
    names = [name for name, _ in jobs]
    table = "\n".join([
        "## How long each section took", "",
        f"Sections ran in {workers} worker process{'es' if workers > 1 else ''}.", "",
        "| section | wall time (s) |", "|---|---|",
        *(f"| {n} | {timings[n]:.1f} |" for n in names), f"| whole run | {total:.1f} |"])
    v = versions()
    header = (f"# smclab reproduction report\n\nsmclab {v['smclab_version']}, drake "
              f"{v['drake_version']}{' (quick mode: short horizons)' if quick else ''}.\n"
              f"Figures are relative to this file.\n")
    path = out / "report.md"
    write_text(path, header + "\n" + "\n\n".join([*(texts[n] for n in names), table]) + "\n")
    say(f"wrote {path}")
    return path
