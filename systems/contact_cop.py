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
contacts is the number of its collision spheres that penetrate the ground at ``q0``.

A planar (sagittal) walker's base has no lateral rows: its lateral CoP is 0, as its ZMP's.
"""

import numpy as np
from pydrake.geometry import Sphere
from pydrake.symbolic import Expression, MakeVectorVariable, if_then_else
from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Multiplexer, SymbolicVectorSystem

from smclab.systems.zmp_dynamics import _base_maps, _floating_base, _linear, ground_point

__all__ = ["FlatGroundCenterOfPressure", "contact_count", "foot_spheres"]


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
        h = plant.time_step()
        if not h > 0:
            raise ValueError("FlatGroundCenterOfPressure needs a discrete plant (time_step > 0)")
        _check_qdot_is_v(plant)
        base, u = _floating_base(plant)
        pinv, A, b = _base_maps(plant, base, u)
        nq, nv = plant.num_positions(), plant.num_velocities()
        weight = -plant.gravity_field().gravity_vector()[2] * plant.CalcTotalMass(
            plant.CreateDefaultContext())
        w = MakeVectorVariable(nv + nq + nv, "w")  # [contact forces, q, v]
        q0 = [w[nv + k] - h * w[nv + nq + k] for k in range(nq)]
        wrench = _linear(pinv, w[u])  # the contact wrench at the base origin (tau, f)
        rise = float(rise)
        cop = ground_point(wrench, _linear(A, q0, b), weight, rise)
        counts = [contact_count(heights)
                  for heights in _sphere_heights(plant, spheres, q0, rise)]
        builder = DiagramBuilder()
        mux = builder.AddNamedSystem("forces_and_state", Multiplexer([nv, nq + nv]))
        formula = builder.AddNamedSystem("cop_formula", SymbolicVectorSystem(
            state=[], input=w, output=[*cop, wrench[5], *counts], time_period=0.0))
        builder.Connect(mux.get_output_port(), formula.get_input_port())
        builder.ExportInput(mux.get_input_port(0), "generalized_contact_forces")
        builder.ExportInput(mux.get_input_port(1), "state")
        builder.ExportOutput(formula.get_output_port(), "summary")
        builder.BuildInto(self)


def contact_count(heights, margin=0.0):
    """The number of spheres whose centre is less than ``radius - margin`` above the ground.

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

    Returns
    -------
    Expression
    """
    count = Expression(0.0)
    for z, radius in reversed(heights):
        count = if_then_else(z < radius - margin, 1.0 + count, count)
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
