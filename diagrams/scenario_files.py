"""Scenario files: a :class:`~smclab.diagrams.scenario.Scenario` read from and written to YAML.

Files are read with ``pydrake.common.yaml``'s ``yaml_load_typed`` and written with
``yaml_dump_typed``; the robot's ``options`` with the robot's own schema. An unknown key is
refused with the nearest valid one, a wrong type or a non-finite number with the field's
name, each in one line.
"""

import dataclasses
import math
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data, yaml_load_typed

from smclab.diagrams.disturbance import PHYSICAL, Percent, RobotDefault
from smclab.diagrams.hardware import TAGGED
from smclab.diagrams.scenario import Scenario, unknown_key_message
from smclab.diagrams.typed_yaml import as_lists, dump_typed

__all__ = ["dump_scenario", "load_scenario", "scenario_from_text"]

# The part of a scenario Drake's loader reads directly: everything but the robot's options,
# whose schema is the robot's own.
_FileSchema = dataclasses.make_dataclass(
    "Scenario", [(f.name, f.type, dataclasses.field(default_factory=f.default_factory)
                  if f.default_factory is not dataclasses.MISSING
                  else dataclasses.field(default=f.default))
                 for f in dataclasses.fields(Scenario) if f.name != "options"])
_HINTS = typing.get_type_hints(Scenario)
_DISTURBANCES = {cls.__name__: cls for cls in (RobotDefault, Percent, *PHYSICAL)}
_TAGGED = _DISTURBANCES | TAGGED


def _check_keys(data, schema, where):
    """Unknown keys of ``data`` (yaml_load_data's output) against dataclass ``schema``,
    recursively, named with the nearest valid key."""
    if not isinstance(data, dict) or not dataclasses.is_dataclass(schema):
        return
    hints = typing.get_type_hints(schema)
    names = [f.name for f in dataclasses.fields(schema)]
    for key, value in data.items():
        if key == "_tag":
            continue
        if key not in names:
            raise ValueError(unknown_key_message(key, names, where))
        kind = hints[key]
        if isinstance(value, list) and typing.get_origin(kind) is list:
            for i, item in enumerate(value):
                _check_keys(item, _tagged(item, typing.get_args(kind)[0], f"{where}.{key}[{i}]"),
                            f"{where}.{key}[{i}]")
            continue
        _check_keys(value, _tagged(value, kind, f"{where}.{key}"), f"{where}.{key}")


def _tagged(value, kind, where):
    """The dataclass a YAML value stands for: its ``!Tag``'s, else ``kind`` (a union of
    dataclasses: its first)."""
    if not (isinstance(value, dict) and "_tag" in value):
        args = typing.get_args(kind)
        members = [k for k in args if dataclasses.is_dataclass(k)]
        if len(members) == 1 and set(args) == {members[0], type(None)}:
            return members[0]  # an optional mapping (pushes)
        return members[0] if members and len(members) == len(args) else kind
    found = _TAGGED.get(value["_tag"].lstrip("!"))
    if found is None:
        raise ValueError(f"{where}: unknown type {value['_tag']}; valid: "
                         + ", ".join(f"!{n}" for n in _TAGGED) + ", null")
    return found


def _check_finite(data, where):
    """NaN and infinities are refused wherever a number is given."""
    if isinstance(data, dict):
        for key, value in data.items():
            _check_finite(value, f"{where}.{key}")
    elif isinstance(data, list):
        for i, value in enumerate(data):
            _check_finite(value, f"{where}[{i}]")
    elif isinstance(data, float) and not math.isfinite(data):
        raise ValueError(f"{where} must be finite, got {data}")


def scenario_from_text(text, defaults=None, where="scenario"):
    """A :class:`Scenario` from YAML ``text``, on top of ``defaults`` (default: the
    :class:`Scenario` defaults); the robot's ``options`` are read with the robot's schema.

    Raises
    ------
    ValueError
        One line naming the culprit: an unknown key (with the nearest valid one), a wrong
        type, a non-finite number, an unknown robot.
    """
    from smclab.diagrams.robots import get_robot

    defaults = Scenario() if defaults is None else defaults
    try:
        data = yaml_load_data(text) if text.strip() else {}
    except Exception as error:  # noqa: BLE001 - PyYAML's scanner and parser errors
        raise ValueError(f"{where} is not valid YAML: {str(error).splitlines()[0]}") from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ValueError(f"{where} must be a mapping of scenario fields, got "
                         f"{type(data).__name__}")
    _check_keys({k: v for k, v in data.items() if k != "options"}, _FileSchema, where)
    _check_finite(data, where)
    options = data.pop("options", None)
    for key in ("sensors", "actuators"):
        first = typing.get_args(typing.get_args(_HINTS[key])[0])[0].__name__
        for item in data.get(key) or []:
            if isinstance(item, dict) and item.get("_tag", "").lstrip("!") == first:
                item.pop("_tag")  # a union's first type is read untagged
    if "gains" in data:
        data["gains"] = as_lists(data["gains"], f"{where}.gains")
    base = {f.name: getattr(defaults, f.name) for f in dataclasses.fields(_FileSchema)}
    try:
        loaded = yaml_load_typed(schema=_FileSchema, data=yaml_dump(data) if data else "{}",
                                 defaults=_FileSchema(**_copy(base)))
    except (RuntimeError, ValueError, TypeError) as error:
        raise ValueError(f"{where}{_culprit(data, base)}: {str(error).splitlines()[0]}") from None
    scenario = Scenario(**{f.name: getattr(loaded, f.name)
                           for f in dataclasses.fields(_FileSchema)}, options=None)
    robot = get_robot(scenario.robot)
    same_robot = scenario.robot == defaults.robot
    if options is not None:
        base_options = defaults.options if same_robot else None
        scenario.options = robot.read_options(options, base_options, f"{where}.options")
    elif same_robot:  # no options given: the defaults' (None stays None: the robot's)
        scenario.options = defaults.options
    return scenario


def _culprit(data, base):
    """``".key"`` of the first field of ``data`` that fails to load alone, else ``""``: Drake's
    loader names the bad value but not its key."""
    for key, value in data.items():
        try:
            yaml_load_typed(schema=_FileSchema, data=yaml_dump({key: value}),
                            defaults=_FileSchema(**_copy(base)))
        except (RuntimeError, ValueError, TypeError):
            return f".{key}"
    return ""


def _copy(fields):
    import copy

    return copy.deepcopy(fields)


def load_scenario(path, overrides=None):
    """The :class:`Scenario` in the YAML file ``path``, then ``overrides`` (YAML text) on top.

    Raises
    ------
    ValueError
        For a file that cannot be read or any bad content (see :func:`scenario_from_text`).
    """
    path = Path(path)
    try:
        text = path.read_text()
    except OSError as error:
        raise ValueError(f"scenario file {path} cannot be read: {error.strerror}") from None
    scenario = scenario_from_text(text, where=str(path))
    if overrides:
        scenario = scenario_from_text(overrides, scenario, where="override")
    return scenario


def dump_scenario(scenario):
    """YAML text of ``scenario`` (``yaml_dump_typed``; the robot's options as the robot's)."""
    fields = {f.name: getattr(scenario, f.name) for f in dataclasses.fields(_FileSchema)}
    text = dump_typed(_FileSchema(**fields))
    if scenario.options is not None:  # untyped, so that a None is written, not left out
        text += yaml_dump({"options": dataclasses.asdict(scenario.options)})
    return text
