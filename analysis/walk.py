"""Walker measures, as functions of a :class:`RunResult` alone (and our robot descriptions).

Everything here re-measures a saved walk from its ``run.npz``: the plant's full state
(``plant_q``), the measured foot contacts, the ZMP and CoP and the plan's stance. Foot poses
come from forward kinematics of the robot the run describes: its scenario
(``metadata["scenario_file"]``) names it and holds its options.
"""

import functools

import numpy as np

from smclab.diagrams.robots import get_robot
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.systems.support import planar_margin, stability_margin, support_polygon

__all__ = ["cop_in_sole_share", "result_robot", "distance", "foot_poses", "heading_drift",
           "plant_weight", "steps", "touchdowns", "walk_measures", "zmp_cop_gap", "zmp_margin"]


@functools.lru_cache(maxsize=8)
def _described(name, scenario_text):
    """The robot ``name`` as the scenario ``scenario_text`` describes it (``""``: its
    defaults) and its kinematics plant, parsed once per description."""
    robot = get_robot(name)
    if scenario_text:
        robot = robot.with_options(scenario_from_text(scenario_text).options)
    return robot, robot.kinematics_plant()


def result_robot(result):
    """``(robot, kinematics plant)`` of the description ``result`` ran on: rebuilt from the
    result's scenario (``metadata["scenario_file"]``), options included."""
    return _described(result.metadata["setup"], result.metadata.get("scenario_file") or "")


def _robot(result):
    if result.plant_q is None or not result.feet:
        raise ValueError("a walker's measures need plant_q and feet in the result")
    return result_robot(result)[0]


def foot_poses(result, rows=None):
    """World poses of each foot, ``{foot: (R (N, 3, 3), p (N, 3))}`` at ``rows``."""
    _robot(result)
    plant = result_robot(result)[1]
    context = plant.CreateDefaultContext()
    rows = np.arange(result.time.size) if rows is None else np.asarray(rows, int)
    bodies = [plant.GetBodyByName(f) for f in result.feet]
    out = {f: (np.empty((rows.size, 3, 3)), np.empty((rows.size, 3))) for f in result.feet}
    for i, k in enumerate(rows):
        plant.SetPositions(context, result.plant_q[k])
        for foot, body in zip(result.feet, bodies):
            X = plant.EvalBodyPoseInWorld(context, body)
            out[foot][0][i], out[foot][1][i] = X.rotation().matrix(), X.translation()
    return out


def distance(result):
    """``(forward, right)`` travel of the floating base (m): +x, and -y."""
    base = result.base_position
    return float(base[-1, 0] - base[0, 0]), float(base[0, 1] - base[-1, 1])


def heading_drift(result):
    """Change of the base's heading (yaw) over the run (rad)."""
    yaw = _robot(result).base_yaw(result.plant_q[[0, -1]])
    return float(np.angle(np.exp(1j * (yaw[1] - yaw[0]))))


def touchdowns(result):
    """Detected touchdowns: ``[(time, foot, (x, y))]`` in time order (contacts 0 -> > 0)."""
    on = result.foot_contacts > 0
    rows, cols = np.nonzero(on[1:] & ~on[:-1])
    order = np.argsort(rows, kind="stable")
    rows, cols = rows[order] + 1, cols[order]
    poses = foot_poses(result, rows)
    out = []
    for i, (k, f) in enumerate(zip(rows, cols)):
        foot = result.feet[f]
        out.append((float(result.time[k]), foot, tuple(poses[foot][1][i, :2].tolist())))
    return out


def steps(result, min_step=None):
    """Steps: touchdowns at least ``min_step`` (m; default the robot's) from the same foot's
    previous counted foothold (a foot that only re-lands in place does not step)."""
    robot = _robot(result)
    min_step = robot.min_step if min_step is None else float(min_step)
    first = foot_poses(result, [0])
    anchor = {f: first[f][1][0, :2] for f in result.feet}
    count = 0
    for _, foot, xy in touchdowns(result):
        if np.linalg.norm(np.asarray(xy) - anchor[foot]) > min_step:
            count += 1
            anchor[foot] = np.asarray(xy)
    return count


def _soles(result, robot, rows):
    """World (x, y) of each foot's sole corners at ``rows``: ``{foot: (N, k, 2)}``."""
    poses = foot_poses(result, rows)
    return {f: (np.einsum("nij,kj->nki", R, robot.sole_corners[f]) + p[:, None, :])[..., :2]
            for f, (R, p) in poses.items()}


def _margin(robot, point, corners):
    """Signed margin of ``point`` in the hull of ``corners`` (the sagittal interval for a
    planar walker, whose soles are heel-toe segments)."""
    if robot.planar:
        return planar_margin(point[0], corners[:, 0])
    return stability_margin(point, support_polygon(corners))


def zmp_margin(result, every=1, min_normal=None):
    """Signed distance (m) of the measured ZMP to the measured support polygon, per sample.

    The polygon is the hull of the sole corners of the feet in contact; NaN where no foot
    touches or the ZMP is undefined. ``every`` subsamples (forward kinematics per sample).
    With ``min_normal`` (a share of the robot's weight) the margin is also NaN where the total
    normal ground force is under ``min_normal`` times the weight: the rule by which eq. 6
    (:mod:`smclab.tuning.eq6`) treats the ZMP as undefined, since there a rounding-sized
    moment puts it metres from the feet (a touchdown's first tick, a lift-off, the first
    sample of a start whose contact force has not yet built up).

    Raises
    ------
    ValueError
        For a negative ``min_normal``, or ``min_normal`` on a result without ``normal_force``.
    """
    robot = _robot(result)
    rows = np.arange(0, result.time.size, max(1, int(every)))
    defined = np.all(np.isfinite(result.zmp[rows]), axis=1)
    if min_normal is not None:
        if not min_normal >= 0:
            raise ValueError(f"min_normal must be >= 0, got {min_normal!r}")
        if result.normal_force is None:
            raise ValueError("min_normal needs the run's normal_force (a walker's result)")
        weight = plant_weight(result_robot(result)[1])
        defined &= result.normal_force[rows, 0] >= min_normal * weight
    soles = _soles(result, robot, rows)
    margin = np.full(rows.size, np.nan)
    for i, k in enumerate(rows):
        feet = [f for j, f in enumerate(result.feet) if result.foot_contacts[k, j] > 0]
        if feet and defined[i]:
            margin[i] = _margin(robot, result.zmp[k], np.vstack([soles[f][i] for f in feet]))
    return margin


def plant_weight(plant):
    """The weight ``m g`` (N) of the bodies of ``plant``, a finalized ``MultibodyPlant``, in its
    gravity field."""
    gravity = -float(plant.gravity_field().gravity_vector()[2])
    return gravity * float(plant.CalcTotalMass(plant.CreateDefaultContext()))


def support_extent(result, every=1):
    """Sagittal extent of the measured support polygon: ``(rows, low, high)``, the sample
    indices (every ``every``-th) and the hull's smallest and largest x (m) over the soles in
    contact there (NaN where no foot touches)."""
    robot = _robot(result)
    rows = np.arange(0, result.time.size, max(1, int(every)))
    soles = _soles(result, robot, rows)
    low, high = np.full(rows.size, np.nan), np.full(rows.size, np.nan)
    for i, k in enumerate(rows):
        xs = [soles[f][i][:, 0] for j, f in enumerate(result.feet)
              if result.foot_contacts[k, j] > 0]
        if xs:
            low[i], high[i] = np.min(np.concatenate(xs)), np.max(np.concatenate(xs))
    return rows, low, high


def cop_in_sole_share(result, every=1, inside=1e-3):
    """Share of single-support samples (one foot in contact) whose CoP lies at least
    ``inside`` (m) within the hull of that sole's contact points.

    NaN when the run has no single support. With point contacts the CoP never leaves that
    hull; a foot rocking on an edge or a corner puts it on the boundary, so this measures how
    much of single support the stance foot spends flat.
    """
    robot = _robot(result)
    rows = np.arange(0, result.time.size, max(1, int(every)))
    contact = result.foot_contacts[rows] > 0
    single = np.flatnonzero(contact.sum(axis=1) == 1)
    if single.size == 0:
        return float("nan")
    soles = _soles(result, robot, rows[single])
    flat = 0
    for i, r in enumerate(single):
        foot = result.feet[int(np.flatnonzero(contact[r])[0])]
        cop = result.cop[rows[r]]
        if np.all(np.isfinite(cop)) and _margin(robot, cop, soles[foot][i]) > inside:
            flat += 1
    return flat / single.size


def walk_measures(result, every=10, min_normal=None):
    """Every walker measure as a dict (margins subsampled by ``every`` samples; ``min_normal``
    as in :func:`zmp_margin`)."""
    forward, right = distance(result)
    margin = zmp_margin(result, every, min_normal)
    finite = margin[np.isfinite(margin)]
    return {
        "distance": forward, "distance_forward": forward, "distance_right": right,
        "steps": steps(result), "heading_drift": heading_drift(result),
        "zmp_margin_min": float(finite.min()) if finite.size else None,
        "zmp_margin_median": float(np.median(finite)) if finite.size else None,
        "zmp_outside_share": float(np.mean(finite < 0)) if finite.size else None,
        "cop_in_sole_share": cop_in_sole_share(result, every),
    }


def zmp_cop_gap(result):
    """Sagittal ``|ZMP - CoP|`` over samples with a foot flat (two or more contacts) (m).

    Returns ``zmp_cop_gap_mean``, ``zmp_cop_gap_p95``, ``zmp_cop_gap_max`` and
    ``flat_samples``. On flat ground the multibody ZMP and the contact CoP are one point
    (:mod:`smclab.systems.ground_reaction`), so the gap checks the model, the contact and the
    logging together.
    """
    flat = np.any(result.foot_contacts >= 2, axis=1) & np.all(np.isfinite(result.cop), axis=1)
    flat &= np.all(np.isfinite(result.zmp), axis=1)
    gap = np.abs(result.zmp[flat, 0] - result.cop[flat, 0])
    stats = {"zmp_cop_gap_mean": np.mean, "zmp_cop_gap_p95": lambda g: np.percentile(g, 95),
             "zmp_cop_gap_max": np.max}
    out = {k: float(f(gap)) if gap.size else float("nan") for k, f in stats.items()}
    out["flat_samples"] = int(gap.size)
    return out
