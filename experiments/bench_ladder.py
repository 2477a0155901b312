"""A robot's benchmark ladder, ``experiments/bench/ROBOT.yaml``, read and checked.

A :class:`Ladder` states the robot's success criterion (:class:`Criterion`: no divergence;
joint RMS after a settling time under a threshold; a walker: no fall and walk measures within
bounds, :data:`~smclab.experiments.bench_measures.WALK_MEASURES`), the run's horizon, the seeds
(``tuning_seeds`` for tuning, ``heldout_seeds`` for scoring) and per category a list of
levels, each a partial :class:`~smclab.diagrams.scenario.Scenario` put on top of the ladder's
``base``; :func:`ladder_from_text` refuses a bad one in one line naming the culprit.
"""

import copy
import dataclasses
import math
import re
from importlib import resources
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data

from smclab.diagrams.scenario import unknown_key_message
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.experiments.bench_measures import WALK_MEASURES
from smclab.experiments.study_spec import check_keys

__all__ = ["Criterion", "Ladder", "available_ladders", "ladder_from_text", "ladder_text",
           "load_ladder"]

_LADDER_KEYS = ("robot", "title", "criterion", "duration", "quick_duration", "pass_share",
                "tuning_seeds", "heldout_seeds", "laws", "quick", "base", "categories",
                "chattering_categories")
_QUICK_KEYS = ("laws", "categories", "levels", "seeds")
_CRITERION_KEYS = ("description", "settling_time", "rms_threshold", "no_fall", "targets")
_CATEGORY_KEYS = ("description", "axis", "values", "levels")
_NAME = re.compile(r"^[a-z0-9_]+$")


@dataclasses.dataclass
class Criterion:
    """Success: no divergence; every joint's RMS error over ``t >= settling_time`` (s) at
    most ``rms_threshold`` (rad or m; ``None``: not tested); with ``no_fall``, no fall over
    the horizon; each walk measure of ``targets`` (``{name: [bound, "max" or "min"]}``,
    :data:`WALK_MEASURES`) finite and within its bound. ``description`` says it in words."""

    description: str
    settling_time: float
    rms_threshold: float | None
    no_fall: bool = False
    targets: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass
class Ladder:
    """A robot's benchmark: its criterion, horizon, seeds and categories.

    ``categories`` maps a category's name to ``{"description", "axis", "values", "levels"}``:
    ``levels`` are partial scenario mappings (YAML data, tags as ``_tag``), ``values`` their
    sizes on the axis ``axis`` (for the figures). ``chattering_categories``: those whose
    chattering against level the report draws (the noise-like ones). ``laws``: the laws a
    bench runs by default (empty: every registered law). ``quick``: the quick ladder
    ``smclab reproduce`` runs, ``{"laws", "categories", "levels" (indices), "seeds" (the
    first N held-out ones)}`` (empty: none).
    """

    robot: str
    criterion: Criterion
    duration: float
    tuning_seeds: list
    heldout_seeds: list
    categories: dict
    base: dict = dataclasses.field(default_factory=dict)
    title: str = ""
    quick_duration: float | None = None
    pass_share: float = 0.9
    chattering_categories: list = dataclasses.field(default_factory=list)
    laws: list = dataclasses.field(default_factory=list)
    quick: dict = dataclasses.field(default_factory=dict)

    def scenario_data(self, law, category, level):
        """The scenario mapping of ``law`` at ``level`` (an index) of ``category``: the robot,
        the law and the horizon, the ``base``, then the level; the ``sensors`` and
        ``actuators`` lists of the base and the level are joined."""
        data = {"robot": self.robot, "duration": self.duration, **copy.deepcopy(self.base)}
        if law is not None:
            data["law"] = law
        for key, value in copy.deepcopy(self.categories[category]["levels"][level]).items():
            if key in ("sensors", "actuators"):
                data[key] = list(data.get(key) or []) + list(value or [])
            else:
                data[key] = value
        return data


def _positive(value, where, allow_zero=False):
    ok = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
    if not ok or value < 0 or (value == 0 and not allow_zero):
        raise ValueError(f"{where} must be a finite number {'>=' if allow_zero else '>'} 0, "
                         f"got {value!r}")
    return float(value)


def _seeds(value, where):
    if not (isinstance(value, list) and value and all(
            isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in value)):
        raise ValueError(f"{where} must be a non-empty list of integers >= 0, got {value!r}")
    if len(set(value)) != len(value):
        raise ValueError(f"{where} repeats a seed: {value!r}")
    return list(value)


def _targets(targets, where):
    """``{measure: [bound, kind]}`` checked: known measures, finite bounds, max or min."""
    if not isinstance(targets, dict):
        raise ValueError(f"{where} must be a mapping of walk measures to [bound, max|min]")
    out = {}
    for name, target in targets.items():
        if name not in WALK_MEASURES:
            raise ValueError(unknown_key_message(name, WALK_MEASURES, where))
        ok = (isinstance(target, list) and len(target) == 2 and target[1] in ("max", "min")
              and isinstance(target[0], (int, float)) and not isinstance(target[0], bool)
              and math.isfinite(target[0]))
        if not ok:
            raise ValueError(f"{where}.{name} must be [bound, max] or [bound, min], got "
                             f"{target!r}")
        out[str(name)] = [float(target[0]), target[1]]
    return out


def ladder_from_text(text, where="ladder"):
    """A :class:`Ladder` from YAML ``text``; ``ValueError`` with one line naming the culprit.

    Every level is read as a scenario (:func:`~smclab.diagrams.scenario_files.scenario_from_text`),
    so a bad field is refused here, not when the runs start.
    """
    try:
        data = yaml_load_data(text)
    except Exception as error:  # noqa: BLE001 - PyYAML's scanner and parser errors
        raise ValueError(f"{where} is not valid YAML: {str(error).splitlines()[0]}") from None
    check_keys(data, _LADDER_KEYS, where)
    for key in ("robot", "criterion", "duration", "heldout_seeds", "categories"):
        if key not in data:
            raise ValueError(f"{where} has no {key!r}")
    criterion = data["criterion"]
    check_keys(criterion, _CRITERION_KEYS, f"{where}.criterion")
    for key in _CRITERION_KEYS[:3]:
        if key not in criterion:
            raise ValueError(f"{where}.criterion has no {key!r}")
    no_fall = criterion.get("no_fall", False)
    if not isinstance(no_fall, bool):
        raise ValueError(f"{where}.criterion.no_fall must be true or false, got {no_fall!r}")
    targets = _targets(criterion.get("targets") or {}, f"{where}.criterion.targets")
    if criterion["rms_threshold"] is None and not (no_fall or targets):
        raise ValueError(f"{where}.criterion tests nothing: give rms_threshold, no_fall or "
                         "targets")
    duration = _positive(data["duration"], f"{where}.duration")
    settling = _positive(criterion["settling_time"], f"{where}.criterion.settling_time", True)
    if settling >= duration:
        raise ValueError(f"{where}.criterion.settling_time ({settling:g} s) must be shorter "
                         f"than the duration ({duration:g} s)")
    share = _positive(data.get("pass_share", 0.9), f"{where}.pass_share")
    if share > 1:
        raise ValueError(f"{where}.pass_share must be in (0, 1], got {share!r}")
    quick = data.get("quick_duration")
    tuning = _seeds(data.get("tuning_seeds", [0]), f"{where}.tuning_seeds")
    heldout = _seeds(data["heldout_seeds"], f"{where}.heldout_seeds")
    if set(tuning) & set(heldout):
        raise ValueError(f"{where}: seeds {sorted(set(tuning) & set(heldout))} are both tuning "
                         "and held-out seeds")
    base = data.get("base") or {}
    if not isinstance(base, dict):
        raise ValueError(f"{where}.base must be a mapping of scenario fields")
    categories = data["categories"]
    if not isinstance(categories, dict) or not categories:
        raise ValueError(f"{where}.categories must be a non-empty mapping")
    ladder = Ladder(robot=str(data["robot"]), title=str(data.get("title", "")),
                    criterion=Criterion(str(criterion["description"]), settling,
                                        None if criterion["rms_threshold"] is None else
                                        _positive(criterion["rms_threshold"],
                                                  f"{where}.criterion.rms_threshold"),
                                        no_fall, targets),
                    duration=duration, tuning_seeds=tuning, heldout_seeds=heldout,
                    categories={}, base=base, pass_share=share,
                    quick_duration=None if quick is None else _positive(
                        quick, f"{where}.quick_duration"))
    for name, category in categories.items():
        here = f"{where}.categories.{name}"
        if not _NAME.match(str(name)):
            raise ValueError(f"{here}: a category's name is lower case letters, digits and "
                             "'_'")
        check_keys(category, _CATEGORY_KEYS, here)
        levels = category.get("levels")
        if not isinstance(levels, list) or not levels:
            raise ValueError(f"{here}.levels must be a non-empty list of scenario mappings")
        values = category.get("values", list(range(len(levels))))
        if not isinstance(values, list) or len(values) != len(levels):
            raise ValueError(f"{here}.values must be a list of {len(levels)} numbers, one per "
                             "level")
        for i, value in enumerate(values):
            _positive(value, f"{here}.values[{i}]", allow_zero=True)
        ladder.categories[str(name)] = {"description": str(category.get("description", "")),
                                        "axis": str(category.get("axis", "level")),
                                        "values": [float(v) for v in values],
                                        "levels": [level or {} for level in levels]}
        for i, level in enumerate(levels):
            if not isinstance(level or {}, dict):
                raise ValueError(f"{here}.levels[{i}] must be a mapping of scenario fields")
            scenario_from_text(yaml_dump(ladder.scenario_data(None, str(name), i)),
                               where=f"{here}.levels[{i}]")
    chattering = data.get("chattering_categories", list(ladder.categories))
    unknown = [c for c in chattering if c not in ladder.categories] if isinstance(
        chattering, list) else [chattering]
    if unknown:
        raise ValueError(f"{where}.chattering_categories: unknown category {unknown[0]!r}; "
                         f"valid: {', '.join(ladder.categories)}")
    ladder.chattering_categories = list(chattering)
    laws = data.get("laws") or []
    if not (isinstance(laws, list) and all(isinstance(law, str) for law in laws)):
        raise ValueError(f"{where}.laws must be a list of law names, got {laws!r}")
    ladder.laws = list(laws)
    quick = data.get("quick") or {}
    check_keys(quick, _QUICK_KEYS, f"{where}.quick")
    if quick:
        from smclab.experiments.bench import bench_study

        bench_study(ladder, laws=quick.get("laws"), categories=quick.get("categories"),
                    seeds=quick.get("seeds"), levels=quick.get("levels"))  # names checked
    ladder.quick = dict(quick)
    return ladder


def available_ladders():
    """Names of the ladders shipped in ``experiments/bench`` (the robots), sorted."""
    folder = resources.files("smclab.experiments") / "bench"
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def ladder_text(name_or_path):
    """``(text, where)`` of the shipped ladder of robot ``name`` or of the ladder file at a
    path (``.yaml``); ``ValueError`` for an unknown robot or an unreadable file."""
    path = Path(str(name_or_path))
    if path.suffix != ".yaml":
        if str(name_or_path) not in available_ladders():
            raise ValueError(f"no benchmark ladder for {name_or_path!r}; valid: "
                             f"{', '.join(available_ladders())} or a ladder file (.yaml)")
        text = (resources.files("smclab.experiments") / "bench"
                / f"{name_or_path}.yaml").read_text()
        return text, f"bench/{name_or_path}.yaml"
    try:
        return path.read_text(), str(path)
    except OSError as error:
        raise ValueError(f"ladder file {path} cannot be read: {error.strerror}") from None


def load_ladder(name_or_path):
    """The shipped ladder of robot ``name``, or the ladder file at a path (``.yaml``)."""
    text, where = ladder_text(name_or_path)
    return ladder_from_text(text, where=where)
