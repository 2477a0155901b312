"""The NAO's sensor options as data: its FSRs' and inertial unit's noise and range, and the
check of every sensor option a scenario sets (:class:`~smclab.diagrams.robots.nao_options.
NaoOptions`' ``fsr``, ``imu``, ``encoders``, ``sensor_delay``). The sensors themselves are
:mod:`~smclab.diagrams.robots.nao_sensing`'s.
"""

import dataclasses

from smclab.diagrams.sensors import check_sensors, finite_number
from smclab.systems.nao_sensors import FSR_RANGE

__all__ = ["Fsr", "Imu", "Observer", "check_sensing"]


@dataclasses.dataclass(frozen=True)
class Fsr:
    """The soles' eight FSRs: Gaussian noise ``std`` (N per FSR per cycle), range
    ``fsr_range`` (N; NAO V5: about 25)."""

    std: float = 0.0
    fsr_range: float = FSR_RANGE


@dataclasses.dataclass(frozen=True)
class Imu:
    """The torso's inertial unit: Gaussian noise per channel and cycle, ``gyro_std``
    (rad/s), ``accelerometer_std`` (m/s^2) and ``angle_std`` (rad)."""

    gyro_std: float = 0.0
    accelerometer_std: float = 0.0
    angle_std: float = 0.0


@dataclasses.dataclass(frozen=True)
class Observer:
    """The engine's estimates from its delayed sensors (:mod:`~smclab.diagrams.robots.
    nao_observer`: steady-state Kalman filters on the engine's cycle, carried ``predict``
    cycles on towards now).

    By default the joints are estimated at their sample's instant, the attitude and the FSRs
    read as they arrive. Carried over the delay, the joints move with their commands while
    the base's pose, which no sensor here predicts, stays the sample's: the feet the engine
    computes from both then move with its own corrections. The gyro, read once per cycle,
    aliases the torso's faster rocking, and a model of smooth angular motion lags a push.

    Attributes
    ----------
    joints : bool
        The joints' positions and rates from the encoders through the servo's model, driven
        by the engine's position reference (needs ``encoders``).
    load_change : float
        The joints' model: the standard deviation of the change of a joint's load
        acceleration over one cycle (rad/s^2, > 0).
    attitude : bool
        The torso's roll, pitch and the gyro's rates filtered (needs ``imu``).
    angular_jerk : float
        The attitude's model: the standard deviation of the change of the torso's angular
        acceleration over one cycle (rad/s^2, > 0).
    angle_std, gyro_std : float
        The attitude's model: the on-board angle's (rad) and the gyro's (rad/s) error, > 0;
        the gyro's as a measure of the angle's rate between two cycles' samples.
    fsr_cutoff : float or None
        The FSRs low-passed at this frequency (Hz, > 0; needs ``fsr``); ``None``: as read.
    predict : int
        The cycles the joints' and the attitude's estimates are carried on from their
        sample's instant, ``0 .. sensor_delay`` (``sensor_delay``: the estimate of now).
    """

    joints: bool = True
    load_change: float = 10.0
    attitude: bool = False
    angular_jerk: float = 2.0
    angle_std: float = 0.002
    gyro_std: float = 0.1
    fsr_cutoff: float | None = None
    predict: int = 0


def _check_observer(observer, fsr, imu, encoders):
    for name in ("load_change", "angular_jerk", "angle_std", "gyro_std"):
        value = getattr(observer, name)
        if not (finite_number(value) and value > 0):
            raise ValueError(f"observer.{name} must be a finite number > 0, got {value!r}")
    for name in ("joints", "attitude"):
        if not isinstance(getattr(observer, name), bool):
            raise ValueError(f"observer.{name} must be true or false, got "
                             f"{getattr(observer, name)!r}")
    cutoff = observer.fsr_cutoff
    if cutoff is not None and not (finite_number(cutoff) and cutoff > 0):
        raise ValueError(f"observer.fsr_cutoff must be a finite frequency > 0 (Hz) or None, "
                         f"got {cutoff!r}")
    for flag, sensor, needs in ((observer.joints, encoders, "encoders"),
                                (observer.attitude, imu, "imu"),
                                (cutoff is not None, fsr, "fsr")):
        if flag and sensor is None:
            field = {"encoders": "joints", "imu": "attitude", "fsr": "fsr_cutoff"}[needs]
            raise ValueError(f"observer.{field} estimates from the {needs}: set {needs}")


def check_sensing(fsr, imu, encoders, delay, observer=None):
    """``ValueError`` naming the culprit among the NAO's sensor options."""
    for name, model in (("fsr", fsr), ("imu", imu)):
        for field in dataclasses.fields(model) if model is not None else ():
            value = getattr(model, field.name)
            if not (finite_number(value) and value >= 0):
                raise ValueError(f"{name}.{field.name} must be a finite number >= 0, got "
                                 f"{value!r}")
    if fsr is not None and not fsr.fsr_range > 0:
        raise ValueError(f"fsr.fsr_range must be > 0 N, got {fsr.fsr_range!r}")
    if encoders is not None:
        try:
            check_sensors([encoders])
        except ValueError as error:
            raise ValueError(str(error).replace("sensors[0]", "encoders")) from None
    if isinstance(delay, bool) or not isinstance(delay, int) or delay < 0:
        raise ValueError(f"sensor_delay must be an integer >= 0 (cycles), got {delay!r}")
    if observer is not None:
        _check_observer(observer, fsr, imu, encoders)
        predict = observer.predict
        if isinstance(predict, bool) or not isinstance(predict, int) or not (
                0 <= predict <= delay):
            raise ValueError(f"observer.predict must be an integer in 0 .. sensor_delay "
                             f"({delay}), got {predict!r}")
