"""Sensor and actuator models between the plant and the law, as scenario fields.

A scenario's ``sensors`` (:mod:`~smclab.diagrams.sensors`) act, in order, on the actuated
joints' ``(q, v)`` that the law (or the robot's servo) reads; its ``actuators``
(:mod:`~smclab.diagrams.actuators`) act, in order, on the command between the law and the
plant. Logs keep the plant's true state and the law's command. Every model is made of Drake's
C++ primitives, so it adds no Python to a simulation step, and an empty list adds no system.
Random models draw from the scenario's seed.
"""

from smclab.diagrams.actuators import (
    ActuationDelay,
    TorqueNoise,
    TorqueStep,
    add_actuators,
    check_actuators,
)
from smclab.diagrams.sensors import (
    EncoderQuantisation,
    JointNoise,
    SensingDelay,
    add_sensors,
    check_sensors,
    noise_samples,
)

__all__ = ["TAGGED", "ActuationDelay", "EncoderQuantisation", "JointNoise", "SensingDelay",
           "TorqueNoise", "TorqueStep", "add_actuators", "add_sensors", "check_actuators",
           "check_sensors", "noise_samples"]

#: Tag name -> class, for reading the scenario's lists.
TAGGED = {cls.__name__: cls for cls in (JointNoise, EncoderQuantisation, SensingDelay,
                                        ActuationDelay, TorqueNoise, TorqueStep)}
