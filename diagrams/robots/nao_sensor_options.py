"""The NAO's sensor options as data: its FSRs' and inertial unit's noise and range, and the
check of every sensor option a scenario sets (:class:`~smclab.diagrams.robots.nao_options.
NaoOptions`' ``fsr``, ``imu``, ``encoders``, ``sensor_delay``). The sensors themselves are
:mod:`~smclab.diagrams.robots.nao_sensing`'s.
"""

import dataclasses

from smclab.diagrams.sensors import check_sensors, finite_number
from smclab.systems.nao_sensors import FSR_RANGE

__all__ = ["Fsr", "Imu", "check_sensing"]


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


def check_sensing(fsr, imu, encoders, delay):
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
