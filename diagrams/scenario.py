"""A run as data: the :class:`Scenario`, and :func:`make_scenario`, its keyword form.

A scenario names the robot (with overrides of its description, ``options``), the law and its
gain overrides, the robot's plan, the disturbance in physical units, the seed, the periods,
the duration and the back-end. :func:`~smclab.diagrams.closed_loop.build_closed_loop` builds
the whole closed loop from it and from nothing else. Fields left at their defaults mean "the
robot's": :func:`~smclab.diagrams.resolve.resolve` (called by the builder) fills them in, and
the resolved scenario is what a run's ``scenario.yaml`` holds, so the file alone reproduces the
run. :mod:`smclab.diagrams.scenario_files` reads and writes the files.
"""

import dataclasses
import difflib
import math

from smclab.diagrams.disturbance import (
    PHYSICAL,
    BallKicks,
    Disturbance,
    MultiSineTorque,
    Percent,
    Pushes,
    RobotDefault,
    SineTorque,
)
from smclab.diagrams.ground import Ground
from smclab.diagrams.hardware import (
    ActuationDelay,
    EncoderQuantisation,
    JointNoise,
    SensingDelay,
    TorqueNoise,
    TorqueStep,
)
from smclab.diagrams.model_error import JointFriction

__all__ = ["BACKENDS", "PHYSICAL", "ActuationDelay", "BallKicks", "EncoderQuantisation",
           "Ground", "JointFriction", "JointNoise", "MultiSineTorque", "Percent", "Pushes",
           "RobotDefault", "Scenario",
           "SensingDelay", "SineTorque", "TorqueNoise", "TorqueStep", "gains_overrides",
           "gains_values", "make_scenario", "unknown_key_message"]

BACKENDS = ("cpp", "python")


#: A sensor and an actuator model; in YAML, every type but the first is tagged (``!Name``).
Sensor = JointNoise | EncoderQuantisation | SensingDelay
Actuator = ActuationDelay | TorqueNoise | TorqueStep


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
    gains_preset : str
        One of the robot's named gain sets (``robot.yaml``'s ``presets``, e.g. the NAO's
        ``paper``) in place of its default gains for the law; ``""``: the defaults.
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
    plant_mass_error : float
        The plant has every body's mass and inertia scaled by ``1 + this``; the law's model
        and the robot data a law reads (joint inertias, holding torques) keep the robot's.
    pushes : Pushes or None
        Impulses on a body of the plant at seeded times and directions (``None``: none).
    model_com_shift : list of float
        ``[dx, dy, dz]`` (m): every body of the law's nominal model has its centre of mass
        moved by this in its own frame (empty: none).
    joint_damping : list of float
        Viscous damping (N m s/rad, N s/m) added to the plant's actuated joints, one value
        per joint or one for all (empty: none); the law's model does not know it.
    joint_friction : JointFriction or None
        Coulomb friction on the plant's actuated joints (``None``: none); the law's model does
        not know it.
    ground : Ground or None
        Walkers: the ground's slope or roughness (``None``: the robot's ground).
    """

    robot: str = "arm"
    law: str = ""
    gains: dict[str, list[float]] = dataclasses.field(default_factory=dict)
    gains_preset: str = ""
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
    plant_mass_error: float = 0.0
    pushes: Pushes | None = None
    model_com_shift: list[float] = dataclasses.field(default_factory=list)
    joint_damping: list[float] = dataclasses.field(default_factory=list)
    joint_friction: JointFriction | None = None
    ground: Ground | None = None

    def replace(self, **changes):
        """A copy with ``changes``; ``ValueError`` for an unknown field."""
        unknown = [n for n in changes if n not in _FIELDS]
        if unknown:
            raise ValueError(unknown_key_message(unknown[0], _FIELDS, "scenario"))
        return dataclasses.replace(self, **changes)


_FIELDS = tuple(f.name for f in dataclasses.fields(Scenario))


def unknown_key_message(name, valid, where):
    """One line naming the unknown key ``name`` of ``where``, its nearest valid key and the
    valid ones."""
    near = difflib.get_close_matches(str(name), valid, n=1)
    hint = f" (did you mean {near[0]!r}?)" if near else ""
    return f"unknown {where} key {name!r}{hint}; valid: {', '.join(valid)}"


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
