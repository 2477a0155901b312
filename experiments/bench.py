"""The robustness benchmark: per robot, ladders of perturbations, each law scored on them.

The ladder file (:class:`Ladder`, :func:`load_ladder`) is :mod:`~smclab.experiments.bench_ladder`'s,
the scores (:func:`score`) :mod:`~smclab.experiments.bench_score`'s, the measures
:mod:`~smclab.experiments.bench_measures`'; all are importable from here.
:func:`bench_study` turns a ladder into a :class:`~smclab.experiments.study.Study` whose runs
are ``LAW-CATEGORY-LEVEL`` on every held-out seed, measured by
:func:`~smclab.experiments.bench_measures.study_measures`; :func:`quick_bench_studies` gives
the quick ladders ``smclab reproduce`` runs.
"""

from pathlib import Path

from pydrake.common.yaml import yaml_dump

from smclab.diagrams.scenario_files import scenario_from_text
from smclab.experiments.bench_ladder import (
    Criterion,
    Ladder,
    available_ladders,
    ladder_from_text,
    ladder_text,
    load_ladder,
)
from smclab.experiments.bench_measures import (
    WALK_MEASURES,
    WINDOW_STEP,
    row_success,
    study_measures,
    window,
)
from smclab.experiments.bench_score import score, split_id

__all__ = ["WALK_MEASURES", "WINDOW_STEP", "Criterion", "Ladder", "available_ladders",
           "bench_study", "ladder_from_text", "ladder_text", "load_ladder", "quick_bench",
           "quick_bench_studies", "row_success", "run_quick_benches", "score", "split_id",
           "study_measures", "window"]


def bench_study(ladder, laws=None, categories=None, seeds=None, levels=None):
    """The :class:`~smclab.experiments.study.Study` ``bench-ROBOT`` of ``ladder``.

    Parameters
    ----------
    ladder : Ladder
    laws : list of str, optional
        Default: the ladder's ``laws``, else every registered law.
    categories : list of str, optional
        Default: every category of the ladder.
    seeds : int, optional
        The first ``seeds`` held-out seeds (default: all of them).
    levels : int or list of int, optional
        The first ``levels`` levels of each category, or those of the given indices (default:
        all).
    """
    from smclab.experiments.study import Run, Study
    from smclab.systems.controllers.registry import laws as registered

    laws = list(ladder.laws or registered()) if laws is None else list(laws)
    unknown = [law for law in laws if law not in registered()]
    if unknown or not laws:
        raise ValueError(f"unknown law {unknown[0] if unknown else ''!r}; valid: "
                         f"{', '.join(registered())}")
    categories = list(ladder.categories) if categories is None else list(categories)
    unknown = [c for c in categories if c not in ladder.categories]
    if unknown or not categories:
        raise ValueError(f"unknown category {unknown[0] if unknown else ''!r}; valid: "
                         f"{', '.join(ladder.categories)}")
    chosen = ladder.heldout_seeds
    if seeds is not None:
        if not 1 <= seeds <= len(chosen):
            raise ValueError(f"--seeds must be in 1..{len(chosen)} (the ladder's held-out "
                             f"seeds), got {seeds}")
        chosen = chosen[:seeds]
    runs = []
    for law in laws:
        for category in categories:
            count = len(ladder.categories[category]["levels"])
            chosen_levels = (range(count) if levels is None else range(min(levels, count))
                             if isinstance(levels, int) else [i for i in levels if i < count])
            for level in chosen_levels:
                scenario = scenario_from_text(yaml_dump(ladder.scenario_data(
                    law, category, level)), where=f"{category}.levels[{level}]")
                runs += [Run(f"{law}-{category}-{level}", scenario.replace(seed=int(s)),
                             int(s)) for s in chosen]
    return Study(name=f"bench-{ladder.robot}", measures="bench", runs=runs,
                 title=ladder.title or f"Robustness benchmark: {ladder.robot}",
                 quick_duration=ladder.quick_duration)


def quick_bench(ladder):
    """The study of ``ladder``'s quick ladder (``ladder.quick``), or ``None``; its runs are
    shortened to the ladder's ``quick_duration`` by the quick tier."""
    if not ladder.quick:
        return None
    q = ladder.quick
    return bench_study(ladder, laws=q.get("laws"), categories=q.get("categories"),
                       seeds=q.get("seeds"), levels=q.get("levels"))


def quick_bench_studies(out_dir, *, progress=None):
    """The quick-ladder studies (:func:`quick_bench`) of every shipped ladder that has one,
    for ``out_dir/bench-ROBOT`` (its ``ladder.yaml`` written there), to run at the quick tier.

    A robot whose folder already holds benchmark rows of another tier (``smclab bench``'s)
    is left out, so those rows stay and the report renders them; ``progress(line)`` says so.
    """
    from smclab.diagrams.io import write_text
    from smclab.experiments.rows import read_rows

    say = progress or (lambda line: None)
    studies = []
    for name in available_ladders():
        text, where = ladder_text(name)
        study = quick_bench(ladder_from_text(text, where=where))
        if study is None:
            continue
        folder = Path(out_dir) / study.name
        try:
            held = read_rows(folder)
        except ValueError:
            held = None
        if held is not None and not held["quick"]:
            say(f"{study.name}: {len(held['rows'])} rows of `smclab bench` (written "
                f"{held['written']}) are there; its quick ladder is not run")
            continue
        folder.mkdir(parents=True, exist_ok=True)
        write_text(folder / "ladder.yaml", text)
        studies.append(study)
    return studies


def run_quick_benches(executor, out_dir, *, progress=None, memo=None, workers=None):
    """Run :func:`quick_bench_studies` into ``out_dir``, in the quick tier, on ``executor``
    (one :class:`~smclab.experiments.run_queue.RunQueue`); returns the rows paths."""
    from smclab.experiments.run_queue import RunQueue

    queue = RunQueue(executor, out_dir, progress=progress, memo=memo, workers=workers)
    for study in quick_bench_studies(out_dir, progress=progress):
        queue.add(study, quick=True)
    return queue.run()

