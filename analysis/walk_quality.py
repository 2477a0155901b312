"""How well a walker walks, against the walk-quality :data:`TARGETS`, from a run alone.

Each measure reads the saved run: the plant's full state (``plant_q``), the plan's stance
schedule and ZMP reference, the measured ZMP and contact CoP, and the foot poses by forward
kinematics of the robot's own plant (:func:`smclab.analysis.walk.foot_poses`). Samples count
from ``t_start`` (the standing start is not walking) to the end, or to the fall.

- ``zmp_rms``: RMS distance of the measured ZMP from the plan's ZMP reference (m), and the
  same over planned single (``zmp_rms_single``) and double support (``zmp_rms_double``);
- ``cop_inside_share``: share of planned single support with the CoP at least ``inside`` (m)
  within the stance sole's contact hull (a loaded swing foot or a rocking stance foot: outside);
- ``stance_tilt_p95``: 95th percentile of the planned stance feet's tilt from level (rad);
- ``torso_roll_max``, ``torso_pitch_max``: largest ``|roll|``, ``|pitch|`` of the floating
  base (rad);
- ``heading_drift_per_metre``: ``|yaw change| / planar travel`` (rad/m);
- ``clearance_min``, ``clearance_median``: lowest sole point above the ground under it at
  each planned swing's middle instant, smallest and median over the swings (m);
- ``scuff_share``: share of planned swing samples in which the swing sole slides (its origin
  faster than :data:`SLIDE` horizontally) within :data:`SCUFF` of the ground;
- ``zmp_reference_offset``: median lateral distance of the ZMP reference from the measured
  stance sole's centre line during planned single support (m; the plan's own offset is
  :func:`smclab.planning.nao.walk.reference_offset`);
- ``steps``: steps from detected touchdowns (:func:`smclab.analysis.walk.steps`).

:func:`stance_cop` gives the samples behind ``cop_inside_share``.
"""

import numpy as np

from smclab.analysis.walk import _robot, foot_poses, steps
from smclab.models.terrain import Carpet
from smclab.systems.support import stability_margin, support_polygon

__all__ = ["SCUFF", "SLIDE", "TARGETS", "meets_targets", "stance_cop", "torso_roll_pitch",
           "walk_quality"]

#: A swing sole this close to the ground (m) scuffs the carpet.
SCUFF = 1.5e-3
#: Horizontal speed (m/s) above which a swing foot near the ground slides over it.
SLIDE = 0.05
#: The walk-quality targets: measure -> (bound, "max" or "min").
TARGETS = {
    "zmp_rms": (0.02, "max"),
    "cop_inside_share": (0.90, "min"),
    "stance_tilt_p95": (np.radians(2.0), "max"),
    "torso_roll_max": (np.radians(3.0), "max"),
    "torso_pitch_max": (np.radians(3.0), "max"),
    "heading_drift_per_metre": (np.radians(3.0), "max"),
    "clearance_min": (0.010, "min"),
}


def torso_roll_pitch(plant_q):
    """Roll and pitch (rad, ZYX Euler angles) of the floating base: ``(N,), (N,)``.

    ``plant_q`` starts with the base quaternion ``(w, x, y, z)``.
    """
    w, x, y, z = np.atleast_2d(plant_q)[:, :4].T
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x**2 + y**2))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    return roll, pitch


def _ground(result):
    """Ground height under ``(x, y)``: the run's carpet (``metadata["carpet"]``), else 0."""
    carpet = result.metadata.get("carpet")
    if not carpet:
        return lambda x, y: np.zeros_like(np.asarray(x, float))
    return Carpet(seed=int(carpet["seed"]), max_height=float(carpet["max_height"]),
                  tile=float(carpet["tile"])).height_at


def _swings(stance):
    """``[(foot column, first row, last row)]`` of each run of a foot planned off the ground."""
    out = []
    for j in range(stance.shape[1]):
        air = np.concatenate([[False], stance[:, j] < 0.5, [False]])
        starts = np.flatnonzero(air[1:] & ~air[:-1])
        ends = np.flatnonzero(~air[1:] & air[:-1]) - 1
        out += [(j, int(a), int(b)) for a, b in zip(starts, ends)]
    return sorted(out, key=lambda s: s[1])


def _window(result, t_start):
    end = result.fall_time if result.fell else result.time[-1]
    return np.flatnonzero((result.time >= t_start) & (result.time <= end))


def _stance_cop_margins(result, rows, stance, corners):
    """``(single, feet, margins)``: the indices into ``rows`` of planned single support, the
    stance foot of each, and the CoP's signed margin (m, > 0 inside; NaN where the CoP is
    undefined) in that foot's measured sole hull (``corners``: world sole corners per foot,
    one per row)."""
    single = np.flatnonzero(stance.sum(axis=1) == 1)
    feet = [result.feet[int(np.flatnonzero(stance[i])[0])] for i in single]
    margins = np.full(single.size, np.nan)
    for n, (i, foot) in enumerate(zip(single, feet)):
        cop = result.cop[rows[i]]
        if np.all(np.isfinite(cop)):
            margins[n] = stability_margin(cop, support_polygon(corners[foot][i][:, :2]))
    return single, feet, margins


def _stance_geometry(result, t_start, what):
    """``(rows, stance, poses, corners)`` from ``t_start``: the sample indices, the stance
    flags, each foot's world pose and its measured sole corners in the world; ``what`` names
    the measure in the error of a result without a stance schedule."""
    robot = _robot(result)
    if result.stance is None:
        raise ValueError(f"{what} needs the plan's stance schedule in the result")
    rows = _window(result, t_start)
    poses = foot_poses(result, rows)
    corners = {f: np.einsum("nij,kj->nki", R, robot.sole_corners[f]) + p[:, None, :]
               for f, (R, p) in poses.items()}
    return rows, result.stance[rows] > 0.5, poses, corners


def stance_cop(result, t_start=1.0):
    """The contact CoP in planned single support, as :func:`walk_quality` measures it.

    Returns
    -------
    dict
        ``rows`` (sample indices from ``t_start`` to the end or the fall), ``feet`` (the
        stance foot's name per row), ``cop`` (N, 2) world (m), ``margin`` (N,) the signed
        distance (m, > 0 inside; NaN where undefined) to that foot's measured sole hull,
        ``rotation`` (N, 3, 3) and ``position`` (N, 3), the stance foot's world pose.
    """
    rows, stance, poses, corners = _stance_geometry(result, t_start, "the stance CoP")
    single, feet, margins = _stance_cop_margins(result, rows, stance, corners)
    rotation = np.array([poses[f][0][i] for i, f in zip(single, feet)]).reshape(-1, 3, 3)
    position = np.array([poses[f][1][i] for i, f in zip(single, feet)]).reshape(-1, 3)
    return {"rows": rows[single], "feet": feet, "cop": result.cop[rows[single]],
            "margin": margins, "rotation": rotation, "position": position}


def walk_quality(result, t_start=1.0, inside=0.01):
    """Every walk-quality measure of ``result`` (see the module docstring) as a dict.

    Parameters
    ----------
    result : RunResult
        A walker's run with ``plant_q``, ``stance``, ``zmp``, ``zmp_desired`` and ``cop``.
    t_start : float
        Samples before this time (s) are left out.
    inside : float
        How far inside the stance sole the CoP must lie (m).

    Returns
    -------
    dict
        Angles in rad, lengths in m, shares in [0, 1]; NaN where a measure has no samples.
    """
    rows, stance, poses, corners = _stance_geometry(result, t_start, "walk quality")
    robot = _robot(result)
    out = {"fell": bool(result.fell),
           "fall_time": float(result.fall_time) if result.fell else None}
    error = np.linalg.norm(result.zmp[rows] - result.zmp_desired[rows], axis=1)
    support = stance.sum(axis=1)
    for key, keep in (("zmp_rms", support >= 0), ("zmp_rms_single", support == 1),
                      ("zmp_rms_double", support == 2)):
        part = error[keep & np.isfinite(error)]
        out[key] = float(np.sqrt(np.mean(part**2))) if part.size else float("nan")
    # Planned single support: the CoP against the stance sole, the reference against its line.
    single, feet, margins = _stance_cop_margins(result, rows, stance, corners)
    offsets = []
    for i, foot in zip(single, feet):
        sole = corners[foot][i]
        lateral = poses[foot][0][i][:2, 1]
        lateral = lateral / np.linalg.norm(lateral)
        offsets.append(abs((result.zmp_desired[rows[i]] - sole[:, :2].mean(axis=0)) @ lateral))
    inside_count = int(np.count_nonzero(margins >= inside))
    out["cop_inside_share"] = inside_count / single.size if single.size else float("nan")
    out["zmp_reference_offset"] = float(np.median(offsets)) if offsets else float("nan")
    tilts = [np.arccos(np.clip(poses[f][0][stance[:, j], 2, 2], -1.0, 1.0))
             for j, f in enumerate(result.feet)]
    tilts = np.concatenate(tilts)
    out["stance_tilt_p95"] = float(np.percentile(tilts, 95)) if tilts.size else float("nan")
    roll, pitch = torso_roll_pitch(result.plant_q[rows])
    out["torso_roll_max"] = float(np.max(np.abs(roll))) if rows.size else float("nan")
    out["torso_pitch_max"] = float(np.max(np.abs(pitch))) if rows.size else float("nan")
    last = rows[-1] if rows.size else 0
    yaw = robot.base_yaw(result.plant_q[[0, last]])
    travel = float(np.linalg.norm(result.base_position[last, :2] - result.base_position[0, :2]))
    drift = abs(float(np.angle(np.exp(1j * (yaw[1] - yaw[0])))))
    out["heading_drift"] = drift
    out["heading_drift_per_metre"] = drift / travel if travel > 0.01 else float("nan")
    ground = _ground(result)
    clearance, swinging, scuffing = [], 0, 0
    for j, first, end in _swings(stance):
        points = corners[result.feet[j]][first:end + 1]
        height = np.min(points[..., 2] - ground(points[..., 0], points[..., 1]), axis=1)
        clearance.append(float(height[(end - first) // 2]))
        origin = poses[result.feet[j]][1][first:end + 1, :2]
        times = result.time[rows[first:end + 1]]
        speed = (np.linalg.norm(np.gradient(origin, times, axis=0), axis=1) if times.size > 1
                 else np.zeros(times.size))
        swinging += height.size
        scuffing += int(np.sum((height < SCUFF) & (speed > SLIDE)))
    out["scuff_share"] = scuffing / swinging if swinging else float("nan")
    out["clearance_min"] = float(min(clearance)) if clearance else float("nan")
    out["clearance_median"] = float(np.median(clearance)) if clearance else float("nan")
    out["swings"] = len(clearance)
    out["steps"] = steps(result)
    return out


def meets_targets(measures):
    """``{measure: bool}`` against :data:`TARGETS`, and ``"no_fall"``; NaN never meets."""
    out = {"no_fall": not measures["fell"]}
    for name, (bound, kind) in TARGETS.items():
        value = measures.get(name)
        ok = value is not None and np.isfinite(value)
        out[name] = bool(ok and (value <= bound if kind == "max" else value >= bound))
    return out
