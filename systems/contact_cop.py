"""The contact centre of pressure on a ground plane (flat, or a slope), with no Python per
sample.

A discrete plant's contact forces act over the step that starts at ``q0 = q - h v`` (its
positions and velocities advance as ``q = q0 + h v`` for prismatic, revolute and planar
coordinates, and for a floating base's translation), and its ``generalized_contact_forces``
output holds ``J(q0)^T f``: on the floating base's rows, the contact wrench moved to the base
origin as it stood at ``q0``. Moved to the world origin, the point of the plane ``z = 0`` about
which that wrench has no horizontal moment is the centre of pressure, exactly the sums of
:func:`smclab.systems.ground_reaction.center_of_pressure` over the contact points
(``x = sum(x_i f_zi - z_i f_xi) / sum f_zi``); ``tests/test_contact_cop.py`` checks it against
the Python :class:`~smclab.systems.ground_reaction.CenterOfPressure` (any ground, from
``contact_results``, one Python call per sample) to round-off. Each foot's number of point
contacts is the number of its collision spheres that penetrate the ground at ``q0``: for a
planar chain decided by short height expressions (the offsets turned by the summed joint
angles), and by the symbolic kinematics' own only within 1 nm of the threshold, so the count
is the kinematics' at a fraction of its cost.

A planar (sagittal) walker's base has no lateral rows: its lateral CoP is 0, as its ZMP's.
"""

import numpy as np
from pydrake.geometry import Sphere
from pydrake.symbolic import Expression, MakeVectorVariable, cos, if_then_else, sin
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

from smclab.systems.zmp_dynamics import _base_maps, _floating_base, _linear, ground_point

__all__ = ["FlatGroundCenterOfPressure", "contact_count", "cop_expressions", "foot_spheres"]


def foot_spheres(plant, scene_graph, feet):
    """``{foot: [(center in the foot frame, radius), ...]}`` of each foot's collision spheres.

    Raises
    ------
    ValueError
        For a foot without collision geometry, or with a shape other than a sphere.
    """
    inspector = scene_graph.model_inspector()
    spheres = {}
    for foot in feet:
        ids = plant.GetCollisionGeometriesForBody(plant.GetBodyByName(foot))
        if not ids:
            raise ValueError(f"foot {foot!r} has no collision geometry")
        spheres[foot] = []
        for geometry in ids:
            shape = inspector.GetShape(geometry)
            if not isinstance(shape, Sphere):
                raise ValueError(f"foot {foot!r}: collision shape {type(shape).__name__} is not "
                                 "a sphere (count contacts with CenterOfPressure)")
            spheres[foot].append((inspector.GetPoseInFrame(geometry).translation(),
                                  shape.radius()))
    return spheres


def _check_qdot_is_v(plant):
    """Every position's rate is its velocity (``q0 = q - h v`` is exact)."""
    context = plant.CreateDefaultContext()
    nq, nv = plant.num_positions(), plant.num_velocities()
    v = np.random.default_rng(0).normal(size=nv)
    if nq != nv or not np.allclose(plant.MapVelocityToQDot(context, v), v, atol=0.0):
        raise ValueError("FlatGroundCenterOfPressure needs q' = v (prismatic, revolute and "
                         "planar joints only); use CenterOfPressure")


class FlatGroundCenterOfPressure(Diagram):
    """Contact CoP, normal force and contacts per foot on a ground plane, ``z = 0`` or the
    slope ``z = rise x`` (C++ only).

    Input ports ``state`` and ``generalized_contact_forces`` (the plant's outputs of those
    names, the latter of the robot's model instance); output ``summary``: ``[cop x, cop y,
    normal force, contacts per foot]``, the layout of
    :class:`~smclab.systems.ground_reaction.CenterOfPressure`'s ``summary``. Where nothing
    presses on the ground the CoP is ``+inf`` (symbolic expressions cannot hold a NaN;
    readers store NaN).

    Parameters
    ----------
    plant : MultibodyPlant
        Discrete, finalized, gravity along -z, a floating base as
        :class:`~smclab.systems.zmp_dynamics.InverseDynamicsZmp` covers it, ``q' = v``, all
        velocities in one model instance, and ground contacts only with the ground plane.
    spheres : dict
        :func:`foot_spheres`: each foot's collision spheres.
    rise : float
        The ground plane's slope along +x, ``tan`` of its angle (0: the plane ``z = 0``). The
        CoP is that plane's point (:func:`~smclab.systems.zmp_dynamics.ground_point`), and a
        sphere counts where its centre is less than its radius from the plane.

    Raises
    ------
    ValueError
        For a continuous plant, a base or joints this closed form does not cover.
    """

    def __init__(self, plant, spheres, rise=0.0):
        super().__init__()
        nq, nv = plant.num_positions(), plant.num_velocities()
        w = MakeVectorVariable(nv + nq + nv, "w")  # [contact forces, q, v]
        summary = cop_expressions(plant, spheres, w[:nv], w[nv:nv + nq], w[nv + nq:], rise)
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("forces_and_state", Multiplexer([nv, nq + nv]))
        formula = builder.AddNamedSystem("cop_formula", SymbolicVectorSystem(
            state=[], input=w, output=summary, time_period=0.0))
        builder.Connect(mux.get_output_port(), formula.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "generalized_contact_forces")
        builder.ExportInput(mux.get_input_port(1), "state")
        builder.ExportOutput(formula.get_output_port(), "summary")
        builder.BuildInto(self)


def cop_expressions(plant, spheres, forces, q, v, rise=0.0):
    """:class:`FlatGroundCenterOfPressure`'s ``summary`` as expressions of the robot's
    ``generalized_contact_forces`` (nv variables) and the plant's state ``q`` (nq), ``v``
    (nv).

    Raises
    ------
    ValueError
        As :class:`FlatGroundCenterOfPressure`.
    """
    h = plant.time_step()
    if not h > 0:
        raise ValueError("FlatGroundCenterOfPressure needs a discrete plant (time_step > 0)")
    _check_qdot_is_v(plant)
    base, u = _floating_base(plant)
    pinv, A, b = _base_maps(plant, base, u)
    weight = -plant.gravity_field().gravity_vector()[2] * plant.CalcTotalMass(
        plant.CreateDefaultContext())
    q0 = [q[k] - h * v[k] for k in range(plant.num_positions())]
    wrench = _linear(pinv, np.asarray(forces)[u])  # the contact wrench at the base origin
    rise = float(rise)
    cop = ground_point(wrench, _linear(A, q0, b), weight, rise)
    quick = _planar_heights(plant, spheres, q0, rise)
    counts = [contact_count(heights, quick=None if quick is None else quick[k])
              for k, heights in enumerate(_sphere_heights(plant, spheres, q0, rise))]
    return [*cop, wrench[5], *counts]


def contact_count(heights, margin=0.0, quick=None, tolerance=1e-9):
    """The number of spheres whose centre is less than ``radius - margin`` above the ground.

    With ``quick`` (one expression per sphere, within ``tolerance`` of its height wherever it
    is evaluated, and cheaper to evaluate), a sphere whose quick height is more than
    ``tolerance`` from ``radius - margin`` is decided by it, and only one within that band
    by its height itself: the count is the one of ``heights`` alone, at the cost of the quick
    heights nearly everywhere.

    The count is a chain of ``if_then_else`` (``z_k < r_k - margin ? 1 + rest : rest``), not a
    sum of them: Drake orders a sum's terms by comparing them structurally, and each time it
    derives a diagram's feedthrough it substitutes into the outputs and rebuilds that sum,
    comparing the sphere-height trees of the same foot node by node. The chain has the same
    value (a small integer, exact in either form) and substitutes without comparisons.

    Parameters
    ----------
    heights : sequence of (Expression, float)
        ``(height of a sphere centre, radius)``, as :func:`_sphere_heights` gives one foot's.
    margin : float
        The penetration (m) from which a sphere counts.

    quick : sequence of Expression, optional
        The quick heights, in the order of ``heights``.
    tolerance : float
        Bound on ``|quick - height|`` (m).

    Returns
    -------
    Expression
    """
    count = Expression(0.0)
    quick = [None] * len(heights) if quick is None else list(quick)
    if len(quick) != len(heights):
        raise ValueError(f"quick has {len(quick)} heights for {len(heights)} spheres")
    for (z, radius), fast in zip(reversed(heights), reversed(quick)):
        below = radius - margin
        touches = z < below
        if fast is not None:  # 1 or 0 from the quick height, unless it is within the band
            touches = if_then_else(fast < below - tolerance, 1.0, if_then_else(
                fast >= below + tolerance, 0.0, if_then_else(z < below, 1.0, 0.0))) > 0.5
        count = if_then_else(touches, 1.0 + count, count)
    return count


def _sphere_heights(plant, spheres, q, rise=0.0):
    """Per foot, ``[(height of the sphere centre above the ground plane z = rise x, along its
    normal, as an expression of q, radius), ...]``."""
    symbolic = plant.ToSymbolic()
    context = symbolic.CreateDefaultContext()
    symbolic.SetPositions(context, np.array(q, dtype=object))
    heights = []
    for foot, balls in spheres.items():
        frame = symbolic.GetBodyByName(foot).body_frame()
        centers = np.column_stack([c for c, _ in balls])
        p = symbolic.CalcPointsPositions(context, frame, centers, symbolic.world_frame())
        norm = float(np.hypot(1.0, rise))
        z = p[2] if rise == 0.0 else [(p[2, k] - rise * p[0, k]) / norm
                                      for k in range(len(balls))]
        heights.append([(z[k], r) for k, (_, r) in enumerate(balls)])
    return heights


def _planar_heights(plant, spheres, q, rise=0.0):
    """Per foot, the heights of :func:`_sphere_heights` through :func:`_planar_points` (a few
    sines and cosines per sphere, equal to round-off), or ``None`` for a plant whose chain
    to some foot is not planar."""
    norm = float(np.hypot(1.0, rise))
    heights = []
    for foot, balls in spheres.items():
        points = _planar_points(plant, foot, [c for c, _ in balls], q)
        if points is None:
            return None
        heights.append([pz if rise == 0.0 else (pz - rise * px) / norm for px, pz in points])
    return heights


def _pitch(rotation):
    """The angle of a rotation about +y, or ``None`` for any other rotation."""
    R = rotation.matrix()
    angle = float(np.arctan2(R[0, 2], R[0, 0]))
    c, s = np.cos(angle), np.sin(angle)
    exact = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return angle if np.allclose(R, exact, atol=1e-12) else None


def _planar_points(plant, body, points, q):
    """World ``(x, z)`` expressions of ``points`` (in ``body``'s frame) for positions ``q``,
    when every joint from the world to ``body`` is a revolute joint about ``y`` or a prismatic
    one in the x-z plane and every fixed frame turns about ``y`` only; else ``None``.

    A frame turned by ``theta`` about ``y`` takes ``(x, z)`` to ``(x cos theta + z sin theta,
    -x sin theta + z cos theta)``; the angles add along the chain."""
    inboard = {plant.get_joint(j).child_body().index(): plant.get_joint(j)
               for j in plant.GetJointIndices()}
    chain, current = [], plant.GetBodyByName(body)
    while current.index() != plant.world_body().index():
        joint = inboard.get(current.index())
        if joint is None:
            return None
        chain.append(joint)
        current = joint.parent_body()
    x, z, theta = Expression(0.0), Expression(0.0), Expression(0.0)

    def moved(offset, scale=1.0):
        """``(x, z)`` plus ``scale`` times ``offset`` (its x and z, in the current frame)."""
        dx, dz = float(offset[0]) * scale, float(offset[2]) * scale
        c, s = cos(theta), sin(theta)
        new_x, new_z = x, z
        if offset[0]:
            new_x, new_z = new_x + dx * c, new_z - dx * s
        if offset[2]:
            new_x, new_z = new_x + dz * s, new_z + dz * c
        return new_x, new_z

    for joint in reversed(chain):
        parent = joint.frame_on_parent().GetFixedPoseInBodyFrame()
        child = joint.frame_on_child().GetFixedPoseInBodyFrame().inverse()
        turns = [_pitch(parent.rotation()), _pitch(child.rotation())]
        if None in turns:
            return None
        x, z = moved(parent.translation())
        theta = theta + turns[0] if turns[0] else theta
        coordinate = q[joint.position_start()] if joint.num_positions() == 1 else None
        if joint.type_name() == "revolute":
            axis = joint.revolute_axis()
            if coordinate is None or not (axis[0] == 0 and axis[2] == 0):
                return None
            theta = theta + float(axis[1]) * coordinate
        elif joint.type_name() == "prismatic":
            axis = joint.translation_axis()
            if coordinate is None or axis[1] != 0:
                return None
            x, z = moved(axis, coordinate)
        elif joint.type_name() != "weld":
            return None
        x, z = moved(child.translation())
        theta = theta + turns[1] if turns[1] else theta
    return [moved(point) for point in points]
