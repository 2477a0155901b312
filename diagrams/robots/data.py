"""A robot's data: its folder's ``robot.yaml``, read as :class:`RobotData`.

Every robot is one folder (``models/NAME/`` for smclab's own): its URDF, and ``robot.yaml``
with the Python description that drives it (``"module:Class"``; none for a robot described by
data alone, :class:`~smclab.diagrams.robots.data_robot.DataRobot`), the laws of its paper, its
default gains per law, named gain presets (a scenario's ``gains_preset``) and, for a data robot,
its periods, reference and tuning cost.
"""

import dataclasses
import math
from pathlib import Path

from pydrake.common.yaml import yaml_dump, yaml_load_data

from smclab.diagrams.typed_yaml import as_lists, load_typed

__all__ = ["DATA_FILE", "JointSines", "RobotData", "TuningData", "preset_gains",
           "read_robot_data"]

DATA_FILE = "robot.yaml"


@dataclasses.dataclass(frozen=True)
class JointSines:
    """``q_d,i(t) = offset_i + amplitude_i sin(frequency_i t + phase_i)`` (rad, rad/s)."""

    amplitude: list[float] = dataclasses.field(default_factory=list)
    frequency: list[float] = dataclasses.field(default_factory=list)
    phase: list[float] = dataclasses.field(default_factory=list)
    offset: list[float] = dataclasses.field(default_factory=list)


@dataclasses.dataclass(frozen=True)
class TuningData:
    """How ``smclab tune`` scores a run of the robot: ``cost`` (``mrse``: the mean tracking
    error norm over the samples from ``t_start`` s, ``inf`` on a fall; ``eq6``: the exo
    paper's eq. 6) over ``duration`` s; the default budget (``population`` x ``iterations``
    evaluations); whether a search starts at the defaults; the paper's best costs per law;
    ``bounds``, the robot's own search box, ``{law: {gain: [low, high]}}``, in place of the
    gains class's ``BOUNDS`` for those gains (validated here as finite ``0 <= low < high``; the
    law and gain names where a search reads it,
    :func:`smclab.tuning.tracking_cost.search_bounds`); ``figures``, the significant figures
    every candidate's gains are rounded to before it runs, and ``jitter``, ``jitter_points``,
    ``jitter_seed``, the neighbourhood each candidate is also scored at
    (:mod:`smclab.tuning.neighbourhood`; validated where a search reads them; ``None``: off,
    or the neighbourhood's seed 0); ``sum_limits``, ``{law: {"A+B": [limit per joint]}}``,
    sums of gains a candidate is projected under (:mod:`smclab.tuning.rules`, validated
    there)."""

    cost: str = "mrse"
    duration: float = 10.0
    t_start: float = 0.0
    population: int = 20
    iterations: int = 50
    start_at_defaults: bool = False
    paper_costs: dict[str, float] = dataclasses.field(default_factory=dict)
    bounds: dict[str, dict[str, list[float]]] = dataclasses.field(default_factory=dict)
    figures: int | None = None
    jitter: float | None = None
    jitter_points: int | None = None
    jitter_seed: int | None = None
    sum_limits: dict[str, dict[str, list[float]]] = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True)
class RobotData:
    """The content of a robot folder's ``robot.yaml``.

    Attributes
    ----------
    description : str
        ``"module:Class"`` of the robot's Python description; ``""``: a data robot.
    summary : str
        One line for ``smclab list``.
    paper_laws : list of str
        The laws its paper compares; the first is the default law.
    gains : dict
        Law name -> ``{gain: [value, ...]}``, over the law's gains class defaults.
    presets : dict
        Preset name -> law name -> ``{gain: [value, ...]}``: named gain sets (e.g. ``paper``,
        the paper's own), over the law's gains class defaults, chosen by a scenario's
        ``gains_preset`` in place of ``gains``.
    urdf : str
        Data robots: the URDF, relative to the folder (its first link welded to the world).
    period, plant_time_step, duration : float
        Data robots: the law's period, the plant's step and a run's default length (s).
    reference : JointSines
        Data robots: the joint reference.
    initial_positions : list of float
        Data robots: ``q(0)`` (rad; ``v(0) = 0``); empty: the reference's ``q_d(0)``.
    tuning : TuningData
        The tuning cost and the robot's search box.
    chattering_bandwidth : float
        Hz: the frequency above which the control's power counts as chattering
        (:func:`~smclab.analysis.metrics.chattering_power_share`), about ten times the
        highest frequency of the robot's reference and disturbance.
    carpet_margin : float or None
        Walkers on a tiled carpet (the NAO): the carpet holds the tiles within this distance
        (m) of the area the plan's soles cover, each sole's contact points included, the
        floor under the others; ``None``: every tile.
    """

    description: str = ""
    summary: str = ""
    paper_laws: list[str] = dataclasses.field(default_factory=lambda: ["pd"])
    gains: dict[str, dict[str, list[float]]] = dataclasses.field(default_factory=dict)
    presets: dict[str, dict[str, dict[str, list[float]]]] = dataclasses.field(
        default_factory=dict)
    urdf: str = ""
    period: float = 1e-3
    plant_time_step: float = 1e-3
    duration: float = 10.0
    reference: JointSines = dataclasses.field(default_factory=JointSines)
    initial_positions: list[float] = dataclasses.field(default_factory=list)
    tuning: TuningData = dataclasses.field(default_factory=TuningData)
    chattering_bandwidth: float = 10.0
    carpet_margin: float | None = None


def read_robot_data(folder):
    """The :class:`RobotData` of robot folder ``folder``; ``ValueError`` naming the file."""
    path = Path(folder) / DATA_FILE
    try:
        text = path.read_text()
    except OSError as error:
        raise ValueError(f"robot data {path} cannot be read: {error.strerror}") from None
    try:
        raw = yaml_load_data(text) or {}
        if isinstance(raw, dict) and isinstance(raw.get("gains"), dict):
            raw["gains"] = {law: as_lists(values, f"{path}: gains.{law}")
                            for law, values in raw["gains"].items()}
        if isinstance(raw, dict) and isinstance(raw.get("presets"), dict):
            raw["presets"] = {
                name: {law: as_lists(values, f"{path}: presets.{name}.{law}")
                       for law, values in laws.items()} if isinstance(laws, dict) else laws
                for name, laws in raw["presets"].items()}
        data = load_typed(RobotData, yaml_dump(raw))
        _check_bounds(data.tuning.bounds)
        return data
    except ValueError as error:
        raise ValueError(f"{path}: {error}") from None


def _check_bounds(bounds):
    """``ValueError`` naming ``tuning.bounds.LAW.GAIN`` unless it is ``[low, high]``, finite,
    ``0 <= low < high`` (every gain is non-negative)."""
    for law, gains in bounds.items():
        for gain, box in gains.items():
            where = f"tuning.bounds.{law}.{gain}"
            if len(box) != 2:
                raise ValueError(f"{where} must be [low, high], got {box!r}")
            low, high = box
            if not (math.isfinite(low) and math.isfinite(high)):
                raise ValueError(f"{where} must be finite, got {box!r}")
            if low < 0:
                raise ValueError(f"{where}'s low must be >= 0 (gains are non-negative), "
                                 f"got {box!r}")
            if low >= high:
                raise ValueError(f"{where} needs low < high, got {box!r}")


def preset_gains(data, preset, law, robot=""):
    """``{gain: [values]}`` of ``law`` in gain preset ``preset`` of :class:`RobotData`
    ``data`` (of the robot named ``robot``); ``ValueError`` naming an unknown preset, or a
    preset without the law."""
    if not isinstance(preset, str) or preset not in data.presets:
        valid = ", ".join(sorted(data.presets)) or "none"
        raise ValueError(f"unknown {robot} gains_preset {preset!r}; valid: {valid}")
    laws = data.presets[preset]
    if law not in laws:
        raise ValueError(f"{robot} gains_preset {preset!r} has no gains for law {law!r}; it "
                         f"has: {', '.join(sorted(laws)) or 'none'}")
    return laws[law]
