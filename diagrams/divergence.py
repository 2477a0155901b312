"""Divergence: when a run has left physics, and the error that says where.

A run *diverges* when its plant state or the torque it applies is non-finite, or passes the
physical bounds of :func:`physical_bounds`: a joint faster than ``SPEED_FACTOR`` times its URDF
velocity limit, or a torque above ``TORQUE_FACTOR`` times its actuator's effort limit (where
the URDF gives none: the robot's ``max_joint_speed``, ``max_joint_torque``). The bounds are
checked by :func:`smclab.diagrams.simulate.simulate`.
"""

import numpy as np

__all__ = ["SPEED_FACTOR", "TORQUE_FACTOR", "SimulationDiverged", "physical_bounds", "violation"]

#: A joint speed above this multiple of the URDF velocity limit is divergence.
SPEED_FACTOR = 10.0
#: A joint torque above this multiple of the actuator's effort limit is divergence.
TORQUE_FACTOR = 100.0


class SimulationDiverged(RuntimeError):
    """The run became non-finite or passed a physical bound.

    Attributes
    ----------
    time : float or None
        Simulated time (s) at which it was detected.
    joints : tuple of str
        The joints concerned (empty when unknown, e.g. a NaN refused inside Drake).
    reason : str
        ``"non-finite"``, ``"joint speed"``, ``"torque"`` or ``"state bound"``.
    result : RunResult or None
        What was logged until then (set by :func:`simulate`).
    """

    def __init__(self, message, *, time=None, joints=(), reason="non-finite", result=None):
        super().__init__(message)
        self.time = None if time is None else float(time)
        self.joints = tuple(joints)
        self.reason = reason
        self.result = result

    def describe(self):
        """JSON-friendly ``{"time", "joints", "reason", "message"}`` (metrics.json's
        ``diverged``)."""
        return {"time": self.time, "joints": list(self.joints), "reason": self.reason,
                "message": str(self)}


def physical_bounds(loop):
    """``(speed, torque)``: per actuated joint (``loop.joint_names`` order), the largest sane
    joint speed (rad/s or m/s) and torque (N m or N), see the module docstring."""
    plant, robot = loop.plant, loop.robot
    speed, torque = [], []
    for index, name in zip(plant.GetJointActuatorIndices(), loop.joint_names):
        limit = float(np.min(np.abs(plant.GetJointByName(name).velocity_upper_limits())))
        speed.append(SPEED_FACTOR * limit if 0 < limit < np.inf else robot.max_joint_speed)
        effort = float(plant.get_joint_actuator(index).effort_limit())
        torque.append(TORQUE_FACTOR * effort if 0 < effort < np.inf else robot.max_joint_torque)
    return np.array(speed), np.array(torque)


def violation(t, speed, torque, bounds, names):
    """A :class:`SimulationDiverged` if the joint ``speed`` or ``torque`` row at ``t`` is
    non-finite or out of ``bounds``, else ``None``."""
    for values, bound, what, unit in ((torque, bounds[1], "torque", "N m"),
                                      (speed, bounds[0], "joint speed", "rad/s")):
        bad = ~np.isfinite(values) | (np.abs(values) > bound)
        if np.any(bad):
            joints = [n for n, b in zip(names, bad) if b]
            worst = int(np.flatnonzero(bad)[0])
            if not np.all(np.isfinite(values)):
                return SimulationDiverged(f"non-finite {what} on {', '.join(joints)} at t = "
                                          f"{t:.3f} s", time=t, joints=joints)
            return SimulationDiverged(
                f"{what} {values[worst]:.3g} {unit} beyond the bound {bound[worst]:.3g} on "
                f"{', '.join(joints)} at t = {t:.3f} s", time=t, joints=joints, reason=what)
    return None
