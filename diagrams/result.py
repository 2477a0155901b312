"""``RunResult``: everything one simulation produced, sampled at the controller period."""

import dataclasses
import json

import numpy as np

from smclab.diagrams.io import atomic_path

__all__ = ["RunResult"]

_ARRAYS = ("time", "q", "v", "q_desired", "v_desired", "control", "disturbance")
_OPTIONAL = ("zmp", "cop", "base_position")
#: Walkers' extra samples (any width), saved when present: the plant's full state, the planned
#: ZMP, the planned stance per foot, the measured number of ground contacts per foot and the
#: total normal ground force.
_EXTRA = ("plant_q", "plant_v", "zmp_desired", "stance", "foot_contacts", "normal_force")
_NAMES = ("plant_position_names", "plant_velocity_names", "feet")


@dataclasses.dataclass
class RunResult:
    """Samples of one run, savable to ``.npz`` without loss.

    Attributes
    ----------
    time : ndarray, shape (N,)
        Sample times (s), at the controller period.
    q, v, q_desired, v_desired, control, disturbance : ndarray, shape (N, n)
        Joint positions, velocities, their references, the commanded joint torque and the
        disturbance torque ``tau_d``.
    joint_names : tuple of str
        The ``n`` joint names, in the columns' order.
    fell : bool
        Whether a walker fell (always ``False`` for a fixed-base arm).
    fall_time : float
        Time of the fall, NaN when it did not fall.
    zmp, cop : ndarray, shape (N, 2) or None
        Walkers: zero-moment point and centre of pressure, world x-y.
    base_position : ndarray, shape (N, 3) or None
        Walkers: floating-base position in world.
    plant_q, plant_v : ndarray, shape (N, nq), (N, nv) or None
        Walkers: the plant's full state, named by ``plant_position_names`` and
        ``plant_velocity_names`` (Drake's names), so a run can be re-measured from the file.
    zmp_desired : ndarray, shape (N, 2) or None
        Walkers: the plan's ZMP.
    stance : ndarray, shape (N, len(feet)) or None
        Walkers: 1 where the plan puts a foot on the ground, one column per foot of ``feet``.
    foot_contacts : ndarray, shape (N, len(feet)) or None
        Walkers: measured point contacts of each foot with the ground.
    normal_force : ndarray, shape (N, 1) or None
        Walkers: the total normal force of the ground on the robot (N).
    metadata : dict
        JSON-serialisable description: setup, controller, scenario, gains, periods, seed,
        versions.
    """

    time: np.ndarray
    q: np.ndarray
    v: np.ndarray
    q_desired: np.ndarray
    v_desired: np.ndarray
    control: np.ndarray
    disturbance: np.ndarray
    joint_names: tuple
    fell: bool = False
    fall_time: float = float("nan")
    zmp: np.ndarray | None = None
    cop: np.ndarray | None = None
    base_position: np.ndarray | None = None
    plant_q: np.ndarray | None = None
    plant_v: np.ndarray | None = None
    zmp_desired: np.ndarray | None = None
    stance: np.ndarray | None = None
    foot_contacts: np.ndarray | None = None
    normal_force: np.ndarray | None = None
    plant_position_names: tuple = ()
    plant_velocity_names: tuple = ()
    feet: tuple = ()
    metadata: dict = dataclasses.field(default_factory=dict)

    def __post_init__(self):
        self.time = np.asarray(self.time, dtype=float)
        self.joint_names = tuple(str(j) for j in self.joint_names)
        n, count = len(self.joint_names), self.time.shape[0]
        for name in _ARRAYS[1:]:
            array = np.asarray(getattr(self, name), dtype=float)
            if array.shape != (count, n):
                raise ValueError(f"RunResult.{name} must have shape ({count}, {n}), got "
                                 f"{array.shape}")
            setattr(self, name, array)
        for name, width in zip(_OPTIONAL, (2, 2, 3)):
            value = getattr(self, name)
            if value is not None:
                array = np.asarray(value, dtype=float)
                if array.shape != (count, width):
                    raise ValueError(f"RunResult.{name} must have shape ({count}, {width}), "
                                     f"got {array.shape}")
                setattr(self, name, array)
        widths = {"plant_q": len(self.plant_position_names) or None,
                  "plant_v": len(self.plant_velocity_names) or None, "zmp_desired": 2,
                  "stance": len(self.feet) or None, "foot_contacts": len(self.feet) or None,
                  "normal_force": 1}
        for name in _EXTRA:
            value = getattr(self, name)
            if value is not None:
                array = np.asarray(value, dtype=float)
                if array.ndim != 2 or array.shape[0] != count or (
                        widths[name] is not None and array.shape[1] != widths[name]):
                    raise ValueError(f"RunResult.{name} must have {count} rows of "
                                     f"{widths[name] or 'any number of'} columns, got "
                                     f"{array.shape}")
                setattr(self, name, array)
        for name in _NAMES:
            setattr(self, name, tuple(str(x) for x in getattr(self, name)))
        self.fell = bool(self.fell)
        self.fall_time = float(self.fall_time)

    @property
    def error(self):
        """Tracking error ``q_desired - q``, shape (N, n)."""
        return self.q_desired - self.q

    def save(self, path):
        """Write to ``path`` (``.npz``) atomically."""
        arrays = {name: getattr(self, name) for name in _ARRAYS}
        arrays.update({name: getattr(self, name) for name in _OPTIONAL + _EXTRA
                       if getattr(self, name) is not None})
        arrays.update({name: np.array(getattr(self, name)) for name in _NAMES
                       if getattr(self, name)})
        with atomic_path(path, suffix=".npz") as tmp:
            np.savez(tmp, joint_names=np.array(self.joint_names), fell=np.array(self.fell),
                     fall_time=np.array(self.fall_time),
                     metadata=np.array(json.dumps(self.metadata, sort_keys=True)), **arrays)

    @classmethod
    def load(cls, path):
        """Read a result written by :meth:`save`."""
        with np.load(path, allow_pickle=False) as data:
            kwargs = {name: data[name] for name in _ARRAYS}
            kwargs.update({name: data[name] for name in _OPTIONAL + _EXTRA
                           if name in data.files})
            kwargs.update({name: tuple(data[name].tolist()) for name in _NAMES
                           if name in data.files})
            return cls(joint_names=tuple(data["joint_names"].tolist()), fell=bool(data["fell"]),
                       fall_time=float(data["fall_time"]),
                       metadata=json.loads(str(data["metadata"])), **kwargs)
