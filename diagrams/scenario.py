"""A run as data: the :class:`Scenario`, read and written as YAML.

A scenario names the robot (with overrides of its description, ``options``), the law and its
gain overrides, the robot's plan, the disturbance in physical units, the seed, the periods,
the duration and the back-end. :func:`~smclab.diagrams.closed_loop.build_closed_loop` builds
the whole closed loop from it and from nothing else. Fields left at their defaults mean "the
robot's": :func:`resolve` (called by the builder) fills them in, and the resolved scenario is
what a run's ``scenario.yaml`` holds, so the file alone reproduces the run.

Files are read with ``pydrake.common.yaml``'s ``yaml_load_typed``; an unknown key is refused
with the nearest valid one, a wrong type or a non-finite number with the field's name.
"""

import dataclasses
import difflib
import math
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data, yaml_load_typed

from smclab.diagrams.hardware import (
    TAGGED,
    ActuationDelay,
    EncoderQuantisation,
    JointNoise,
    SensingDelay,
    TorqueNoise,
    TorqueStep,
)
from smclab.diagrams.typed_yaml import as_lists, dump_typed

__all__ = ["BACKENDS", "ActuationDelay", "BallKicks", "EncoderQuantisation", "JointNoise",
           "MultiSineTorque", "Percent", "RobotDefault", "Scenario", "SensingDelay",
           "SineTorque", "TorqueNoise", "TorqueStep", "dump_scenario", "load_scenario",
           "make_scenario", "scenario_from_text"]

BACKENDS = ("cpp", "python")


@dataclasses.dataclass
class RobotDefault:
    """The robot's own default disturbance (the arm paper's ``tau_d``; the exo: none; the
    NAO: its ball kicks in the ``kicks`` plan)."""


@dataclasses.dataclass
class Percent:
    """A disturbance as the robot's paper sizes it: ``percent`` of the arm paper's ``tau_d``,
    of each exo joint's peak nominal torque along the plan, of the NAO's ball speed.
    :func:`resolve` turns it into the physical disturbance."""

    percent: float = 100.0


@dataclasses.dataclass
class SineTorque:
    """``tau_d,i(t) = amplitude_i sin(frequency_i t + phase_i)`` on each actuated joint."""

    amplitude: list[float] = dataclasses.field(default_factory=list)  # N m
    frequency: list[float] = dataclasses.field(default_factory=list)  # rad/s
    phase: list[float] = dataclasses.field(default_factory=list)  # rad


@dataclasses.dataclass
class MultiSineTorque:
    """Per joint, ``terms`` sines whose amplitudes sum to ``amplitude_i``; their weights,
    frequencies (0.5-3 Hz) and phases are drawn from the scenario's seed."""

    amplitude: list[float] = dataclasses.field(default_factory=list)  # N m
    terms: int = 3


@dataclasses.dataclass
class BallKicks:
    """A ball hitting ``body`` at ``times``: impulse ``ball_mass (1 + restitution) speed``
    as a half-sine force over ``duration``, along ``direction`` at ``point`` (body frame)."""

    times: list[float] = dataclasses.field(default_factory=list)  # s
    ball_mass: float = 0.45  # kg
    speed: float = 1.5  # m/s
    restitution: float = 0.5
    duration: float = 0.01  # s
    body: str = "torso"
    point: list[float] = dataclasses.field(default_factory=lambda: [0.0, 0.0, 0.0])  # m
    direction: list[float] = dataclasses.field(default_factory=lambda: [1.0, 0.0, 0.0])


Disturbance = RobotDefault | Percent | SineTorque | MultiSineTorque | BallKicks | None
#: A sensor and an actuator model; in YAML, every type but the first is tagged (``!Name``).
Sensor = JointNoise | EncoderQuantisation | SensingDelay
Actuator = ActuationDelay | TorqueNoise | TorqueStep
#: The physical disturbances a resolved scenario holds (or ``None``).
PHYSICAL = (SineTorque, MultiSineTorque, BallKicks)


@dataclasses.dataclass
class Scenario:
    """One run, as data. Empty strings and ``None`` mean "the robot's default".

    Attributes
    ----------
    robot : str
        A registered robot (``smclab list``).
    law : str
        A registered law; ``""``: the first law of the robot's paper.
    gains : dict of str to list of float
        Overrides of the robot's default gains for the law (one value: a scalar gain).
    plan : str
        One of the robot's plans (NAO: ``straight``, ``right``, ``kicks``; exo: ``huang``).
    options : object
        Overrides of the robot's description: an instance of the robot's ``Options``
        dataclass (``None``: its defaults). In YAML, a mapping of the fields to change.
    masses : dict of str to float
        Bodies of the robot with another mass (kg), their rotational inertia scaled alike,
        in the plant and in the law's nominal model: the robot itself is different.
    disturbance : RobotDefault, Percent, SineTorque, MultiSineTorque, BallKicks or None
        ``None``: no disturbance.
    seed : int
        Seeds the disturbance and the terrain.
    duration, period, log_period, plant_time_step : float or None
        Seconds: the run's length, the law's period, the log's period, the plant's step
        (0: continuous).
    backend : str
        ``cpp``, ``python`` or ``""`` (C++ wherever the law allows).
    model_mass_error : float
        The law's nominal model has every body's mass and inertia scaled by ``1 + this``.
    stance_source : str
        Walkers: ``plan``, ``contact`` or ``""`` (the robot's choice for the plan).
    log_balance : bool
        Walkers: log the ZMP and the contact CoP.
    sensors : list of JointNoise, EncoderQuantisation or SensingDelay
        Sensor models on the joint state the law reads (:mod:`smclab.diagrams.sensors`).
    actuators : list of ActuationDelay, TorqueNoise or TorqueStep
        Actuator models on the command between the law and the plant
        (:mod:`smclab.diagrams.actuators`).
    """

    robot: str = "arm"
    law: str = ""
    gains: dict[str, list[float]] = dataclasses.field(default_factory=dict)
    plan: str = ""
    options: object = None
    masses: dict[str, float] = dataclasses.field(default_factory=dict)
    disturbance: Disturbance = dataclasses.field(default_factory=RobotDefault)
    seed: int = 0
    duration: float | None = None
    period: float | None = None
    log_period: float | None = None
    plant_time_step: float | None = None
    backend: str = ""
    model_mass_error: float = 0.0
    stance_source: str = ""
    log_balance: bool = True
    sensors: list[Sensor] = dataclasses.field(default_factory=list)
    actuators: list[Actuator] = dataclasses.field(default_factory=list)

    def replace(self, **changes):
        """A copy with ``changes``; ``ValueError`` for an unknown field."""
        unknown = [n for n in changes if n not in _FIELDS]
        if unknown:
            raise ValueError(_unknown_message(unknown[0], _FIELDS, "scenario"))
        return dataclasses.replace(self, **changes)


_FIELDS = tuple(f.name for f in dataclasses.fields(Scenario))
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


def _unknown_message(name, valid, where):
    near = difflib.get_close_matches(name, valid, n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    return f"unknown {where} key {name!r}{hint}; valid: {', '.join(valid)}"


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
            raise ValueError(_unknown_message(key, names, where))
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
        members = [k for k in typing.get_args(kind) if dataclasses.is_dataclass(k)]
        return members[0] if members and len(members) == len(typing.get_args(kind)) else kind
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


def make_scenario(robot="arm", law=None, gains=None, *, scenario=None, disturbance="default",
                  options=None, **fields):
    """A :class:`Scenario` from keyword arguments (the keyword form of a run).

    ``gains`` is a ``{name: value}`` dict or a gains instance; ``scenario`` the robot's plan;
    ``disturbance`` a disturbance dataclass, ``None``, ``"default"`` (the robot's) or a
    number (percent, :class:`Percent`); ``options`` the robot's ``Options`` (or a dict of its
    fields). Other ``fields`` are :class:`Scenario` fields.
    """
    from smclab.diagrams.robots import get_robot

    if not isinstance(robot, str):
        raise ValueError(f"robot must be a registered robot's name, got {type(robot).__name__}")
    if isinstance(disturbance, str):
        if disturbance != "default":
            raise ValueError(f"disturbance must be a percentage, a disturbance or None, got "
                             f"{disturbance!r}")
        disturbance = RobotDefault()
    elif disturbance is not None and not isinstance(disturbance, (RobotDefault, Percent,
                                                                  *PHYSICAL)):
        disturbance = Percent(_percent(disturbance))
    if isinstance(options, dict):
        options = get_robot(robot).options_class(**options)
    out = Scenario(robot=robot, law=law or "", gains=gains_overrides(gains),
                   plan=scenario or "", disturbance=disturbance, options=options)
    return out.replace(**{k: ("" if v is None and isinstance(getattr(out, k), str) else v)
                          for k, v in fields.items()})


def _percent(value):
    try:
        level = float(value)
    except (TypeError, ValueError):
        level = float("nan")
    if isinstance(value, bool) or not math.isfinite(level) or level < 0:
        raise ValueError(f"disturbance must be a percentage >= 0, got {value!r}")
    return level


def gains_overrides(gains):
    """``{name: [values]}`` of ``gains`` (``None``, a dict or a gains instance)."""
    if gains is None:
        return {}
    if hasattr(gains, "as_dict"):
        gains = gains.as_dict()
    if not isinstance(gains, dict):
        raise ValueError(f"gains must be a dict or a gains instance, got "
                         f"{type(gains).__name__}")
    out = {}
    for name, value in gains.items():
        try:
            values = [float(v) for v in (value if hasattr(value, "__len__") else [value])]
        except (TypeError, ValueError):
            raise ValueError(f"gain {name!r} must be a number or a list of numbers, got "
                             f"{value!r}") from None
        out[str(name)] = values
    return out


def gains_values(overrides):
    """The ``{name: float or list}`` a gains class takes, from :attr:`Scenario.gains`."""
    return {name: values[0] if len(values) == 1 else list(values)
            for name, values in overrides.items()}
