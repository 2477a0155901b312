"""A study as a file: a paper's comparison as a YAML list of scenarios, read and checked.

A :class:`Study` (``experiments/studies/NAME.yaml``) names its measure function
(:data:`MEASURES`) and lists its runs; each run has a stable ``id``, a
:class:`~smclab.diagrams.scenario.Scenario` mapping (read with
:func:`~smclab.diagrams.scenario_files.scenario_from_text`, so it is checked like any scenario
file), optional ``seeds`` expanding it, flags ``files`` (save ``run.npz`` and the robot's
figures; ``figures: false``: ``run.npz`` only, for a run whose figures the report does not
show), ``quick`` (the run is in the quick tier) and ``full`` (the run is in the full tier
only), and its own ``quick_duration`` in place of the study's. :data:`TIERS`: quick (the
``quick`` runs, shortened), default (the runs without ``full``), full (every run).
"""

import dataclasses
import math
from importlib import resources
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data

from smclab.diagrams.scenario import Scenario, unknown_key_message
from smclab.diagrams.scenario_files import scenario_from_text

__all__ = ["FIGURES", "MEASURES", "TIERS", "Run", "Study", "available_studies", "check_keys",
           "load_study", "study_from_text"]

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
