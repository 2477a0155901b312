"""One collect for every closed loop: its declared logs -> a :class:`RunResult`."""

import json

import numpy as np

from smclab.diagrams.result import RunResult
from smclab.diagrams.versions import versions

__all__ = ["collect"]


def collect(loop, context):
    """Assemble the :class:`RunResult` of a finished run of ``loop`` (a ``ClosedLoop``).

    Rows are the log samples, at the controller period: row ``k`` holds the state at
    ``t_k``, the law's output computed from it, which the plant applies over
    ``[t_k, t_k + period)`` (measured on a free rotor: ``v_{k+1} - v_k = T u_k / I`` exactly),
    or, behind a servo, the servo's torque as it acts at ``t_k``. Row 0 is logged at
    initialisation, before the law's first update (its control is the initial zero).
    """
    plant, robot = loop.plant, loop.robot
    times, logs = loop.logs.read(context)
    nq = plant.num_positions()
    state = logs["plant_state"]
    plant_q, plant_v = state[:, :nq], state[:, nq:]
    joints = [plant.GetJointByName(name) for name in loop.joint_names]
    q = plant_q[:, [j.position_start() for j in joints]]
    v = plant_v[:, [j.velocity_start() for j in joints]]
    n = len(joints)
    control = logs["control"]
    disturbance = logs.get("disturbance", np.zeros((times.size, n)))
    fell_mask = robot.fallen(plant_q) if robot.is_walker else np.zeros(times.size, bool)
    fell = bool(np.any(fell_mask))
    fall_time = float(times[np.argmax(fell_mask)]) if fell else float("nan")
    metadata = dict(loop.metadata, **versions())
    walker = {}
    if robot.is_walker:
        fast = None
        if loop.plant_rate_logs is not None:
            fast = loop.plant_rate_logs.read(context)[1]
        metadata["result"] = robot.diagnostics(plant_q, loop.plan, fast, plant.time_step())
        missing = np.full((times.size, 2), np.nan)
        contact = logs.get("ground_contact")  # [cop x, cop y, normal force, per-foot counts]
        zmp = logs.get("zmp", missing)
        zmp = np.where(np.isfinite(zmp), zmp, np.nan)  # the C++ ZMP is +inf where undefined
        walker = {
            "zmp": zmp,
            # (the C++ CoP, like the ZMP, is +inf where undefined)
            "cop": (np.where(np.isfinite(contact[:, :2]), contact[:, :2], np.nan)
                    if contact is not None else missing),
            "base_position": robot.base_position(plant_q),
            "plant_q": plant_q, "plant_v": plant_v,
            "plant_position_names": plant.GetPositionNames(add_model_instance_prefix=False),
            "plant_velocity_names": plant.GetVelocityNames(add_model_instance_prefix=False),
            "zmp_desired": loop.plan.zmp_desired(times), "stance": logs.get("stance"),
            "foot_contacts": contact[:, 3:] if contact is not None else None,
            "normal_force": contact[:, 2:3] if contact is not None else None,
            "feet": robot.feet,
        }
    json.dumps(metadata)  # fail here, not at save time, if something is not serialisable
    return RunResult(time=times, q=q, v=v, q_desired=logs["desired_state"][:, :n],
                     v_desired=logs["desired_state"][:, n:], control=control,
                     disturbance=disturbance, joint_names=loop.joint_names, fell=fell,
                     fall_time=fall_time, metadata=metadata, **walker)
