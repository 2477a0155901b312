"""Meshcat: a live view of a closed loop while it runs, and a self-contained replay of a run.

Nothing here runs unless asked: ``build_closed_loop(scenario, meshcat=...)`` adds the live
``MeshcatVisualizer`` (:func:`add_live_view`), and :func:`record_replay` turns a finished
``RunResult`` into a Meshcat recording. The replay is the logged plant positions played back
through the robot's own plant (the run's resolved scenario, ``metadata["scenario_file"]``: same
robot, options, plan and seed, so the NAO stands on the same carpet),
with the walkers' ZMP, CoP and support polygon drawn frame by frame from the log.
:func:`write_replay` saves ``Meshcat.StaticHtml()``: one HTML file with meshcat's JavaScript
and the whole animation inlined, which opens from disk with no network.
"""

import numpy as np
from pydrake.geometry import (
    Cylinder,
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Rgba,
    Role,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams.io import write_text
from smclab.diagrams.resolve import robot_of
from smclab.diagrams.robots import get_robot
from smclab.diagrams.scenario_files import scenario_from_text
from smclab.systems.support import support_polygon

__all__ = ["MARKERS", "add_live_view", "new_meshcat", "record_replay", "write_replay"]

#: Marker colours: the measured ZMP, the contact CoP and the support polygon of the feet in
#: contact (translucent, just above the ground).
MARKERS = {"zmp": Rgba(0.9, 0.1, 0.9, 1.0), "cop": Rgba(0.1, 0.8, 0.8, 1.0),
           "support": Rgba(0.2, 0.8, 0.2, 0.5)}
#: Half width (m) of the strip drawn for a planar walker's support interval (its soles have no
#: y extent): the exo's hips are 0.09 m either side, its feet 0.10 m wide.
PLANAR_HALF_WIDTH = 0.14


def new_meshcat():
    """A Meshcat server (prints nothing; its address is ``meshcat.web_url()``)."""
    return Meshcat()


def add_live_view(builder, meshcat):
    """Add a ``MeshcatVisualizer`` of the builder's ``scene_graph`` (illustration geometry)."""
    scene_graph = builder.GetSubsystemByName("scene_graph")
    return MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat,
                                          MeshcatVisualizerParams(role=Role.kIllustration))


def _replayed(meta):
    """``(robot, plan name, seed, plant step)`` of a run from its metadata: its resolved
    scenario (``scenario_file``), or for a run saved without one its ``setup`` and fields."""
    text = meta.get("scenario_file")
    if text:
        scenario = scenario_from_text(text, where="the run's scenario_file")
        return (robot_of(scenario), scenario.plan or None, scenario.seed,
                scenario.plant_time_step)
    robot = get_robot(meta["setup"])
    return (robot, meta.get("scenario"), meta.get("seed", 0),
            meta.get("plant_time_step", robot.plant_time_step))


def _plant_positions(result, plant):
    """(N, nq) positions of ``plant`` along the run: the walkers' logged ``plant_q``, else the
    joint columns of a fixed-base robot put in the plant's order."""
    if result.plant_q is not None:
        return result.plant_q
    q = np.zeros((result.time.size, plant.num_positions()))
    for i, name in enumerate(result.joint_names):
        q[:, plant.GetJointByName(name).position_start()] = result.q[:, i]
    return q


def _height(q, robot):
    """The walker's typical base height (m) along the run."""
    return float(np.median(robot.base_position(q)[:, 2]))


def _camera(meshcat, robot, q):
    """Frame the whole run from the robot's left (-y): the arm's reach, or the walk."""
    if not robot.is_walker:
        meshcat.SetCameraPose([0.3, -2.4, 0.5], [0.3, 0.0, 0.0])
        return
    base = robot.base_position(q)
    low, high = base.min(axis=0), base.max(axis=0)
    height = _height(q, robot)
    span = max(float(np.max(high[:2] - low[:2])), 2.0 * height)
    target = np.array([(low[0] + high[0]) / 2, (low[1] + high[1]) / 2, 0.5 * height])
    meshcat.SetCameraPose(target + [0.3 * span, -1.0 * span, 0.6 * span], target)


def _sole_points(robot, plant, context, foot):
    """World (x, y) of ``foot``'s sole corners at the plant's current positions."""
    X = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot))
    corners = X.rotation().matrix() @ robot.sole_corners[foot].T + X.translation()[:, None]
    points = corners[:2].T
    if robot.planar:  # a heel-toe segment: widen it into a strip for display
        points = np.vstack([points + [0.0, PLANAR_HALF_WIDTH], points - [0.0, PLANAR_HALF_WIDTH]])
    return points


class _SupportPolygons:
    """The support polygon as animated visibility: one translucent mesh per distinct polygon
    (rounded to ``resolution`` m), shown while it is the current one. Meshcat animates poses
    and properties, not vertices, so a changing polygon is a sequence of objects."""

    def __init__(self, meshcat, height, resolution=0.005):
        self.meshcat, self.height, self.resolution = meshcat, height, resolution
        self.paths, self.shown = {}, None

    def show(self, polygon, t):
        key = None
        if polygon is not None and len(polygon) >= 3:
            key = tuple(np.round(np.asarray(polygon) / self.resolution).astype(int).ravel())
        if key == self.shown:
            return
        if self.shown is not None:
            self.meshcat.SetProperty(self.paths[self.shown], "visible", False, t)
        if key is not None and key not in self.paths:
            path = f"/replay/support/{len(self.paths)}"
            k = len(polygon)
            vertices = np.vstack([np.asarray(polygon).T, np.full(k, self.height)])
            faces = np.array([[0, i, i + 1] for i in range(1, k - 1)], dtype=np.int32).T
            self.meshcat.SetTriangleMesh(path, vertices, faces, MARKERS["support"])
            if t > 0:  # hidden until now
                self.meshcat.SetProperty(path, "visible", False, 0.0)
            self.paths[key] = path
        if key is not None:
            self.meshcat.SetProperty(self.paths[key], "visible", True, t)
        self.shown = key


def record_replay(result, meshcat, *, frames_per_second=30.0):
    """Replace ``meshcat``'s scene with an animated replay of ``result`` (a ``RunResult``).

    Parameters
    ----------
    result : RunResult
        A run of a registered robot (``metadata["setup"]``), as ``simulate`` returns it or
        ``RunResult.load`` reads it.
    meshcat : Meshcat
        Where to draw and record; its scene is cleared first.
    frames_per_second : float
        Replay frames per simulated second (log rows are picked, not interpolated).

    Returns
    -------
    int
        The number of frames recorded.
    """
    robot, plan_name, seed, time_step = _replayed(result.metadata)
    builder = DiagramBuilder()
    plant, terrain = robot.add_plant(builder, plan_name, seed, time_step)
    meshcat.Delete()  # "/drake", where visualizers draw
    meshcat.Delete("/replay")
    meshcat.DeleteRecording()
    meshcat.SetProperty("/Axes", "visible", False)  # its red/green/blue would read as robot
    visualizer = add_live_view(builder, meshcat)
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    q = _plant_positions(result, plant)
    _camera(meshcat, robot, q)
    t_end = float(result.time[-1])
    frames = np.arange(0.0, t_end + 1e-9, 1.0 / frames_per_second)
    rows = np.minimum(np.searchsorted(result.time, frames), result.time.size - 1)
    ground = terrain.max_height if terrain is not None else 0.0
    walker = robot.is_walker and result.zmp is not None
    if walker:
        size = _height(q, robot)
        for name in ("zmp", "cop"):  # a ball on the ground and a pin above it, seen past feet
            meshcat.SetObject(f"/replay/{name}/ball", Sphere(0.03 * size), MARKERS[name])
            meshcat.SetObject(f"/replay/{name}/pin", Cylinder(0.008 * size, 0.3 * size),
                              MARKERS[name])
            meshcat.SetTransform(f"/replay/{name}/pin", RigidTransform([0, 0, 0.15 * size]))
        support = _SupportPolygons(meshcat, ground + 1e-3)
    visualizer.StartRecording(set_transforms_while_recording=True)
    for t, k in zip(frames, rows):
        context.SetTime(float(t))
        plant.SetPositions(plant_context, q[k])
        diagram.ForcedPublish(context)
        if not walker:
            continue
        for name in ("zmp", "cop"):
            point = getattr(result, name)[k]
            seen = bool(np.all(np.isfinite(point)))
            meshcat.SetProperty(f"/replay/{name}", "visible", seen, float(t))
            if seen:
                p = [point[0], 0.0 if robot.planar else point[1], ground + 2e-3]
                meshcat.SetTransform(f"/replay/{name}", RigidTransform(p), float(t))
        feet = [f for j, f in enumerate(result.feet) if result.foot_contacts[k, j] > 0]
        points = [_sole_points(robot, plant, plant_context, f) for f in feet]
        support.show(support_polygon(np.vstack(points)) if points else None, float(t))
    visualizer.StopRecording()
    visualizer.PublishRecording()
    return len(frames)


def write_replay(result, path, meshcat=None, *, frames_per_second=30.0):
    """Record ``result`` (see :func:`record_replay`) and write the self-contained HTML to
    ``path`` atomically; a new Meshcat is started if none is given. Returns ``path``."""
    meshcat = new_meshcat() if meshcat is None else meshcat
    record_replay(result, meshcat, frames_per_second=frames_per_second)
    write_text(path, meshcat.StaticHtml())
    return path
