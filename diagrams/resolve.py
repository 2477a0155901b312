"""A :class:`~smclab.diagrams.scenario.Scenario` checked and its defaults filled from its robot.

Everything :func:`~smclab.diagrams.closed_loop.build_closed_loop` would hand to Drake is
checked here first, so a bad value is a ``ValueError`` naming the field, never a Drake abort.
The disturbance stays as given: it is made physical on the built plan
(``Robot.resolve_disturbance``).
"""

import copy

import numpy as np

from smclab.diagrams import checks
from smclab.diagrams.disturbance import check_pushes
from smclab.diagrams.ground import check_ground
from smclab.diagrams.hardware import check_actuators, check_sensors
from smclab.diagrams.model_error import (
    check_com_shift,
    check_joint_damping,
    check_joint_friction,
    check_plant_mass_error,
)
from smclab.diagrams.robots import get_robot
from smclab.diagrams.scenario import (
    PHYSICAL,
    Percent,
    RobotDefault,
    Scenario,
    gains_overrides,
    gains_values,
)
from smclab.diagrams.stance import STANCE_SOURCES
from smclab.models.plants import check_time_step
from smclab.systems.controllers.registry import BACKENDS, get_law

__all__ = ["resolve", "robot_of"]


def robot_of(scenario):
    """The robot description of ``scenario``: its registered robot with its options."""
    return get_robot(scenario.robot).with_options(scenario.options)


def resolve(scenario):
    """``(robot, law, gains, resolved)`` of ``scenario``: the robot with its options, the
    registry's law, its full gains and a copy of ``scenario`` with every robot default filled
    in (law, plan, options, gains, duration, periods, stance source).

    Raises
    ------
    ValueError
        Naming the field: an unknown robot, law, plan or gains preset, a bad gain, seed,
        duration, period, back-end, stance source, body mass, mass error, disturbance, sensor
        or actuator.
    """
    if not isinstance(scenario, Scenario):
        raise ValueError(f"build_closed_loop takes a Scenario (smclab.diagrams.scenario; "
                         f"make_scenario builds one from keywords), got "
                         f"{type(scenario).__name__}")
    robot = robot_of(scenario)
    out = copy.deepcopy(scenario)
    out.options = robot.options
    spec = get_law(scenario.law or robot.paper_laws[0])
    out.law = spec.name
    out.plan = robot.check_scenario(scenario.plan or None) or ""
    gains = robot.gains(spec.name, gains_values(scenario.gains), scenario.gains_preset)
    out.gains = gains_overrides(gains)
    if getattr(gains, "applied_torque", 0.0) and robot.servo is None:
        # The applied torque is the servo's: a torque-controlled robot applies the law's own.
        raise ValueError(f"gain 'applied_torque' = 1 reads a servo's applied torque; robot "
                         f"{robot.name!r} is torque-controlled (has no servo)")
    out.seed = checks.check_seed(scenario.seed)
    out.duration = checks.check_duration(robot, scenario.duration)
    out.period = (robot.period if scenario.period is None
                  else checks.check_period(scenario.period, out.duration))
    if scenario.log_period is None:
        out.log_period = out.period if robot.log_period is None else robot.log_period
    else:
        out.log_period = checks.check_period(scenario.log_period, out.duration)
    out.plant_time_step = (robot.plant_time_step if scenario.plant_time_step is None
                           else check_time_step(scenario.plant_time_step, "plant_time_step",
                                                discrete=robot.needs_discrete_plant))
    if scenario.backend:
        checks.check_choice("backend", scenario.backend, BACKENDS)
    out.stance_source = (checks.check_choice("stance_source", scenario.stance_source,
                                             STANCE_SOURCES) if scenario.stance_source
                         else robot.stance_source(out.plan or None))
    out.model_mass_error = checks.check_mass_error(scenario.model_mass_error)
    disturbance = scenario.disturbance
    if isinstance(disturbance, Percent):
        checks.check_level(disturbance.percent)
    elif not (disturbance is None or isinstance(disturbance, (RobotDefault, *PHYSICAL))):
        raise ValueError(f"disturbance must be RobotDefault, Percent, SineTorque, "
                         f"MultiSineTorque, BallKicks or None, got {type(disturbance).__name__}")
    out.masses = _check_masses(scenario.masses)
    out.sensors = check_sensors(scenario.sensors)
    out.actuators = check_actuators(scenario.actuators)
    out.pushes = check_pushes(scenario.pushes)
    out.plant_mass_error = check_plant_mass_error(scenario.plant_mass_error)
    out.model_com_shift = check_com_shift(scenario.model_com_shift)
    out.joint_damping = check_joint_damping(scenario.joint_damping)
    out.joint_friction = check_joint_friction(scenario.joint_friction)
    out.ground = check_ground(scenario.ground, robot)
    if not isinstance(out.log_balance, (bool, np.bool_)):
        raise ValueError(f"log_balance must be true or false, got {out.log_balance!r}")
    return robot, spec, gains, out


def _check_masses(masses):
    if not isinstance(masses, dict):
        raise ValueError(f"masses must be a mapping of body names to kg, got {masses!r}")
    for name, mass in masses.items():
        if isinstance(mass, bool) or not isinstance(mass, (int, float)) \
                or not np.isfinite(mass) or mass <= 0:
            raise ValueError(f"masses.{name} must be a finite mass > 0 (kg), got {mass!r}")
    return {str(name): float(mass) for name, mass in masses.items()}
