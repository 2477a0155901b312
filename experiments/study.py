"""Studies as files: a paper's comparison is a YAML list of scenarios, run into one rows file.

A :class:`Study` (``experiments/studies/NAME.yaml``) names its measure function and lists
its runs; each run has a stable ``id``, a :class:`~smclab.diagrams.scenario.Scenario` mapping
(read with :func:`~smclab.diagrams.scenario_files.scenario_from_text`, so it is checked like any
scenario file), optional ``seeds`` expanding it, flags ``files`` (save ``run.npz`` and the
robot's figures; ``figures: false``: ``run.npz`` only, for a run whose figures the report does
not show), ``quick`` (the run is in the quick tier) and ``full`` (the run is in the full
tier only), and its own ``quick_duration`` in place of the study's. :data:`TIERS`: quick (the
``quick`` runs, shortened), default (the runs without ``full``), full (every run).
:func:`run_study` evaluates the runs on :func:`~smclab.tuning.executors.open_executor`
(in-process, local workers or Dask) and writes ``OUT/NAME/rows.json`` atomically, one row per
run holding the resolved scenario and its measures; the file is rewritten after every run, so
a study interrupted at any point resumes without re-running a run whose row is there, and a
run with the same requested scenario and measures as one already evaluated (``memo``) copies it.
"""

import concurrent.futures
import dataclasses
import datetime
import importlib
import json
import shutil
import time
import warnings
from importlib import resources
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data

from smclab.diagrams.io import atomic_folder, json_safe, write_text
from smclab.diagrams.scenario import Scenario, unknown_key_message
from smclab.diagrams.scenario_files import dump_scenario, scenario_from_text

__all__ = ["FIGURES", "LAYOUT", "MEASURES", "TIERS", "Run", "Study", "available_studies",
           "check_keys", "evaluate", "horizon", "load_study", "read_rows", "run_studies_on",
           "run_study", "run_study_on", "study_from_text"]

#: The rows file's layout; :func:`read_rows` refuses any other.
LAYOUT = 1
#: Measure name -> ``"module:function"``; the function takes the run's ``RunResult`` and
#: returns a JSON-friendly dict.
MEASURES = {
    "arm": "smclab.experiments.arm:study_measures",
    "matrix": "smclab.experiments.matrix:study_measures",
    "exo": "smclab.experiments.exo:study_measures",
    "nao": "smclab.experiments.nao:study_measures",
    "bench": "smclab.experiments.bench:study_measures",
    "implicit": "smclab.experiments.implicit:study_measures",
}
#: Measure name -> ``"module:function"`` drawing a study's cross-run figures into its folder,
#: ``function(rows, folder)``, after every run has its row.
FIGURES = {"arm": "smclab.experiments.arm:study_figures",
           "exo": "smclab.experiments.exo:study_figures",
           "nao": "smclab.experiments.nao:study_figures",
           "bench": "smclab.experiments.report_bench:bench_figures"}
_STUDY_KEYS = ("name", "title", "measures", "quick_duration", "grid", "runs")
_GRID_KEYS = ("robots", "laws")
_RUN_KEYS = ("id", "scenario", "seeds", "files", "figures", "quick", "full", "quick_duration")
#: The study tiers, smallest first: quick (the ``quick`` runs, shortened), default (the runs
#: without ``full``), full (every run).
TIERS = ("quick", "default", "full")


@dataclasses.dataclass
class Run:
    """One run of a study: ``id`` (stable, the row's key), its scenario, its seed (``None``:
    the scenario's own), whether it saves its files (and, of them, its figures), belongs to
    the quick tier or to the full tier only, and its horizon in a quick study (``None``: the
    study's ``quick_duration``)."""

    id: str
    scenario: Scenario
    seed: int | None = None
    files: bool = False
    quick: bool = True
    quick_duration: float | None = None
    full: bool = False
    figures: bool = True

    @property
    def folder(self):
        """The run's folder inside the study's (``id``, or ``id/seed-N``)."""
        return self.id if self.seed is None else f"{self.id}/seed-{self.seed}"


@dataclasses.dataclass
class Study:
    """A named list of runs measured by one measure function (:data:`MEASURES`)."""

    name: str
    measures: str
    runs: list
    title: str = ""
    quick_duration: float | None = None

    def selected(self, quick=False, full=True):
        """The runs of a tier: ``quick`` the quick runs, shortened to their own
        ``quick_duration``, else the study's (never lengthened); else every run (``full``) or
        the runs without ``full`` (the default tier)."""
        if not quick:
            return [run for run in self.runs if full or not run.full]
        out = []
        for run in self.runs:
            if not run.quick:
                continue
            scenario = run.scenario
            horizon = self.quick_duration if run.quick_duration is None else run.quick_duration
            if horizon is not None:
                scenario = scenario.replace(duration=min(horizon, scenario.duration or horizon))
            out.append(dataclasses.replace(run, scenario=scenario))
        return out


def check_keys(data, valid, where):
    """``ValueError`` unless ``data`` is a mapping whose keys are all in ``valid`` (one line
    naming the first other key and the nearest valid one)."""
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a mapping, got {type(data).__name__}")
    for key in data:
        if key not in valid:
            raise ValueError(unknown_key_message(key, valid, where))


def study_from_text(text, where="study"):
    """A :class:`Study` from YAML ``text``; ``ValueError`` with one line naming the culprit."""
    try:
        data = yaml_load_data(text)
    except Exception as error:  # noqa: BLE001 - PyYAML's scanner and parser errors
        raise ValueError(f"{where} is not valid YAML: {str(error).splitlines()[0]}") from None
    check_keys(data, _STUDY_KEYS, where)
    for key in ("name", "measures"):
        if key not in data:
            raise ValueError(f"{where} has no {key!r}")
    if "runs" not in data and "grid" not in data:
        raise ValueError(f"{where} has neither 'runs' nor 'grid'")
    if data["measures"] not in MEASURES:
        raise ValueError(f"{where}: unknown measures {data['measures']!r}; valid: "
                         f"{', '.join(MEASURES)}")
    runs, seen = [], set()
    items = [*_grid(data.get("grid"), f"{where}.grid"), *(data.get("runs") or [])]
    for i, item in enumerate(items):
        here = f"{where}.runs[{i}]"
        check_keys(item, _RUN_KEYS, here)
        run_id = str(item.get("id", ""))
        if not run_id or run_id in seen or "/" in run_id:
            raise ValueError(f"{here}: id must be unique, non-empty and without '/', got "
                             f"{run_id!r}")
        seen.add(run_id)
        scenario = scenario_from_text(yaml_dump(item.get("scenario") or {}),
                                      where=f"{here}.scenario")
        flags = {"files": _flag(item, "files", False, here),
                 "figures": _flag(item, "figures", True, here),
                 "quick": _flag(item, "quick", not item.get("full", False), here),
                 "full": _flag(item, "full", False, here),
                 "quick_duration": _duration(item.get("quick_duration"), f"{here}.quick_duration")}
        if flags["quick"] and flags["full"]:
            raise ValueError(f"{here}: a run cannot be both quick and full (full: true is the "
                             "full tier only)")
        seeds = item.get("seeds")
        if seeds is None:
            runs.append(Run(run_id, scenario, None, **flags))
        else:
            runs += [Run(run_id, scenario.replace(seed=int(s)), int(s), **flags) for s in seeds]
    return Study(name=str(data["name"]), measures=data["measures"], runs=runs,
                 title=str(data.get("title", "")),
                 quick_duration=_duration(data.get("quick_duration"), f"{where}.quick_duration"))


def _flag(item, key, default, where):
    """``item[key]`` as a flag (``default`` when absent); ``ValueError`` naming ``where``
    unless it is true or false."""
    value = item.get(key, default)
    if not isinstance(value, bool):
        raise ValueError(f"{where}.{key} must be true or false, got {value!r}")
    return value


def _duration(value, where):
    """``value`` as a horizon in seconds (``None`` stays ``None``); ``ValueError`` naming
    ``where`` unless it is a finite number > 0."""
    import math

    if value is None:
        return None
    try:
        seconds = float(value)
    except (TypeError, ValueError):
        seconds = float("nan")
    if isinstance(value, bool) or not math.isfinite(seconds) or seconds <= 0:
        raise ValueError(f"{where} must be a number of seconds > 0, got {value!r}")
    return seconds


def _grid(grid, where):
    """Run entries ``ROBOT-LAW`` for every pair of ``grid``'s robots and laws; each is a list
    of names or ``registered``, every robot (law) registered when the study is read."""
    if grid is None:
        return []
    from smclab.diagrams.robots import robot_names
    from smclab.systems.controllers.registry import laws

    check_keys(grid, _GRID_KEYS, where)
    axes = {}
    for key, registered in (("robots", robot_names), ("laws", lambda: list(laws()))):
        value = grid.get(key, "registered")
        if value == "registered":
            value = registered()
        if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
            raise ValueError(f"{where}.{key} must be 'registered' or a list of names, got "
                             f"{value!r}")
        unknown = [v for v in value if v not in registered()]
        if unknown:
            raise ValueError(f"{where}.{key}: unknown {key[:-1]} {unknown[0]!r}; valid: "
                             f"{', '.join(registered())}")
        axes[key] = value
    return [{"id": f"{robot}-{law}", "scenario": {"robot": robot, "law": law}}
            for robot in axes["robots"] for law in axes["laws"]]


def available_studies():
    """Names of the studies shipped in ``experiments/studies``, sorted."""
    folder = resources.files("smclab.experiments") / "studies"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def load_study(name_or_path):
    """The shipped study ``name`` or the study file at a path."""
    path = Path(name_or_path)
    if path.suffix != ".yaml":
        if name_or_path not in available_studies():
            raise ValueError(f"unknown study {name_or_path!r}; valid: "
                             f"{', '.join(available_studies())}")
        text = (resources.files("smclab.experiments") / "studies"
                / f"{name_or_path}.yaml").read_text()
        return study_from_text(text, where=f"studies/{name_or_path}.yaml")
    return study_from_text(path.read_text(), where=str(path))


def _function(spec):
    module, _, attr = spec.partition(":")
    return getattr(importlib.import_module(module), attr)


def evaluate(scenario_text, measures, folder=None, figures=True):
    """Simulate one run and measure it (a top-level function, so workers can run it).

    ``folder`` (a path, or ``None``): where the run's ``run.npz`` and, if ``figures``, its
    robot's figures go, as one set.
    Returns ``{"scenario": resolved YAML text, "measures", "diverged", "failure", "wall_s"}``:
    ``diverged`` is the divergence's description (the measures then cover what was logged),
    ``failure`` one line when the scenario could not be built (no measures).
    """
    from smclab.diagrams import SimulationDiverged, build_closed_loop, simulate
    from smclab.experiments.setups import get_setup

    start = time.perf_counter()
    scenario = scenario_from_text(scenario_text)
    out = {"scenario": scenario_text, "measures": None, "diverged": None, "failure": None}
    try:
        loop = build_closed_loop(scenario)
    except ValueError as error:
        out["failure"] = str(error).splitlines()[0]
        return out | {"wall_s": time.perf_counter() - start}
    out["scenario"] = loop.metadata["scenario_file"]
    try:
        result = simulate(loop, progress=False)
    except SimulationDiverged as error:
        out["diverged"] = error.describe()
        result = error.result
    if result is not None:
        with warnings.catch_warnings():
            if out["diverged"] is not None:
                warnings.simplefilter("ignore", RuntimeWarning)
            try:
                out["measures"] = json_safe(_function(MEASURES[measures])(result))
            except Exception:  # noqa: BLE001 - a diverged run's samples may defeat a measure
                if out["diverged"] is None:
                    raise
        if folder is not None:
            with atomic_folder(Path(folder)) as stage:
                result.save(stage / "run.npz")
                if figures and out["diverged"] is None:
                    get_setup(scenario.robot).plots(result, stage)
    return out | {"wall_s": time.perf_counter() - start}


def read_rows(path):
    """The rows file at ``path`` (a rows.json or the study folder holding one).

    Raises
    ------
    ValueError
        One line: no such file, not JSON, or written by another layout.
    """
    path = Path(path)
    if path.is_dir():
        path = path / "rows.json"
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path} is not readable JSON: {error}") from None
    if not isinstance(data, dict) or data.get("layout") != LAYOUT:
        layout = data.get("layout") if isinstance(data, dict) else None
        raise ValueError(f"{path} was written by {'another' if layout else 'no'} rows layout "
                         f"({layout!r}, this smclab reads {LAYOUT}); run the study again")
    return data


def _now():
    return datetime.datetime.now(datetime.timezone.utc).isoformat(timespec="seconds")


def _write_rows(path, study, quick, rows, complete, facts=None):
    data = {"study": study.name, "layout": LAYOUT, "title": study.title, "written": _now(),
            "quick": bool(quick), "complete": complete, **(facts or {}), "rows": rows}
    write_text(path, json.dumps(json_safe(data), indent=1, allow_nan=False) + "\n")


def _previous(paths):
    """``{(id, seed, request): row}`` of the rows files among ``paths`` that can be read."""
    found = {}
    for path in paths:
        if path is None or not Path(path).exists():
            continue
        try:
            data = read_rows(path)
        except ValueError:
            continue
        for row in data["rows"]:
            found[(row["id"], row["seed"], row.get("request"))] = row
    return found


def run_study(study, out_dir, *, quick=False, full=True, workers=None, dask=None,
              checkpoint=None, progress=None):
    """Run ``study`` (a :class:`Study` or a name) into ``out_dir/NAME/rows.json``.

    ``quick``: the quick tier; else every run (``full``) or the default tier (see
    :meth:`Study.selected`). The runs are evaluated on ``open_executor(workers=workers,
    dask=dask)``. Runs whose (id, seed, requested scenario) already have a row in that file,
    or in ``checkpoint`` (a rows file the partial rows are also written to), are not run
    again. ``progress(line)`` is called as each run ends. Returns the rows file's path.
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
    full-tier runs), ``workers`` and ``elapsed_s`` (from the start to its last run's end).
    """
    return run_studies_on(executor, [study], out_dir, quick=quick, full=full,
                          checkpoint=checkpoint, progress=progress, memo=memo,
                          workers=workers)[0]


def run_studies_on(executor, studies, out_dir, *, quick=False, full=True, checkpoint=None,
                   progress=None, memo=None, workers=None):
    """:func:`run_study_on` for every study of ``studies`` at once; returns their rows files.

    All their runs go to ``executor`` together, the longest horizon first (:func:`horizon`),
    so no worker waits for another study's last run; each study's rows file is written as its
    runs end and completed, with its figures, when its last run ends. A run whose (requested
    scenario, measures) another run of any of them evaluates, or is evaluating, copies that
    outcome (``memo``, as in :func:`run_study_on`).
    """
    memo = {} if memo is None else memo
    say = progress or (lambda line: None)
    jobs = [_StudyJob(load_study(s) if isinstance(s, str) else s, Path(out_dir), quick, full,
                      checkpoint, memo, say, workers) for s in studies]
    waiting, todo = {}, []
    for job in jobs:
        for i in job.pending():
            key = job.key(i)
            if key in memo and _copy(memo[key], job.folder(i), job.figures(i)):
                job.store(i, memo[key][0], memo[key][2])
            elif key in waiting:
                waiting[key].append((job, i))
            else:
                waiting[key] = [(job, i)]
                todo.append((job, i))
    todo.sort(key=lambda item: -horizon(item[0].runs[item[1]].scenario))

    def finish(job, i, out):
        job.store(i, out)
        for other, j in waiting[job.key(i)][1:]:
            if _copy(memo[job.key(i)], other.folder(j), other.figures(j)):
                other.store(j, out, f"{job.study.name}/{job.runs[i].folder}")
            else:
                other.store(j, evaluate(other.requests[j], other.study.measures, other.folder(j),
                                        other.figures(j)))
        for done in {id(j): j for j, _ in waiting[job.key(i)]}.values():
            done.close_if_done()

    for job in jobs:
        job.close_if_done()
    if executor is None:
        for job, i in todo:
            finish(job, i, evaluate(job.requests[i], job.study.measures, job.folder(i),
                                    job.figures(i)))
    else:
        futures = {executor.submit(evaluate, job.requests[i], job.study.measures,
                                   job.folder(i), job.figures(i)): (job, i) for job, i in todo}
        for future in concurrent.futures.as_completed(futures):
            finish(*futures[future], future.result())
    return [job.path for job in jobs]


def horizon(scenario):
    """The simulated seconds of ``scenario`` (its robot's default duration when it has none):
    the order in which :func:`run_studies_on` hands runs out, longest first."""
    if scenario.duration is not None:
        return float(scenario.duration)
    from smclab.diagrams.robots import get_robot

    return float(get_robot(scenario.robot).default_duration)


class _StudyJob:
    """One study's runs of a tier and its rows file, filled in as the runs end."""

    def __init__(self, study, out_dir, quick, full, checkpoint, memo, say, workers):
        self.start = time.perf_counter()
        self.study, self.quick, self.memo, self.say = study, quick, memo, say
        self.checkpoint, self.workers, self.out_dir = checkpoint, workers, out_dir
        self.path = out_dir / study.name / "rows.json"
        self.runs = study.selected(quick, full)
        self.requests = [dump_scenario(run.scenario) for run in self.runs]
        previous = _previous([self.path, checkpoint])
        self.rows = [previous.get((run.id, run.seed, text))
                     for run, text in zip(self.runs, self.requests)]
        self.kept = [] if quick else _outside(study, self.runs, previous)
        self.closed = False
        for i, row in enumerate(self.rows):
            if row is not None:
                _remember(memo, self.key(i), (_outcome(row), self.folder(i),
                                              f"{study.name}/{self.runs[i].folder}"))

    def key(self, i):
        return self.requests[i], self.study.measures

    def folder(self, i):
        run = self.runs[i]
        return self.out_dir / self.study.name / run.folder if run.files else None

    def figures(self, i):
        return self.runs[i].files and self.runs[i].figures

    def pending(self):
        return [i for i, row in enumerate(self.rows) if row is None]

    def facts(self):
        study, rows = self.study, [*self.rows, *self.kept]
        have = {(r["id"], r["seed"], r["request"]) for r in rows if r is not None}
        tiers = (("full", True), ("default", False)) if any(r.full for r in study.runs) \
            else (("default", False),)
        tier = "quick" if self.quick else next(
            (t for t, wide in tiers if all((r.id, r.seed, dump_scenario(r.scenario)) in have
                                           for r in study.selected(False, wide))), "partial")
        return {"tier": tier, "workers": self.workers,
                "elapsed_s": round(time.perf_counter() - self.start, 3)}

    def write(self, done, complete):
        checkpoint = Path(self.checkpoint) if self.checkpoint else self.path
        for target in {self.path, checkpoint}:
            _write_rows(target, self.study, self.quick, [*done, *self.kept], complete,
                        self.facts())

    def store(self, i, out, copied=None):
        run, name = self.runs[i], self.study.name
        _remember(self.memo, self.key(i), (out, self.folder(i), f"{name}/{run.folder}"))
        out = out | {"wall_s": 0.0} if copied else out
        self.rows[i] = {"id": run.id, "seed": run.seed, "request": self.requests[i], **out,
                        "folder": f"{name}/{run.folder}" if run.files and out["measures"]
                        is not None else None, "finished": _now(), "copied_from": copied}
        done = [r for r in self.rows if r is not None]
        self.write(done, len(done) == len(self.rows))
        self.say(f"{name}: {run.folder} ({len(done)}/{len(self.rows)}) {out['wall_s']:.1f} s"
                 + (f" (copied from {copied})" if copied else ""))

    def close_if_done(self):
        """Once every run has its row: the rows file complete, then the study's figures."""
        if self.closed or self.pending():
            return
        self.closed = True
        self.write(self.rows, True)
        if self.study.measures in FIGURES:
            _function(FIGURES[self.study.measures])([*self.rows, *self.kept], self.path.parent)


_OUTCOME = ("scenario", "measures", "diverged", "failure", "wall_s")


def _outcome(row):
    """What :func:`evaluate` returned, from a row or an outcome."""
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
    """The rows in ``previous`` of ``study``'s runs (every tier but quick) not in ``runs``."""
    chosen = {(run.id, run.seed) for run in runs}
    out = []
    for run in study.selected(False, True):
        if (run.id, run.seed) in chosen:
            continue
        row = previous.get((run.id, run.seed, dump_scenario(run.scenario)))
        if row is not None:
            out.append(row)
    return out
