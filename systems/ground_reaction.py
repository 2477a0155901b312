"""The ground reaction read from a plant's ``contact_results``: its point contacts and their CoP.

``CenterOfPressure`` computes the point of the ground plane (``z = 0``, or a slope ``z = rise x``)
about which the ground's
contact forces have no horizontal moment (:func:`center_of_pressure`), from the plant's
``contact_results`` output, for any set of ground bodies (point contacts only, one Python call
per sample). :func:`ground_contact_points` gives the loaded contact points, the corners of the
support polygon (:mod:`smclab.systems.support`).

Not to be confused with :mod:`smclab.systems.contact_cop`: that one is the same CoP on flat
ground from the plant's ``generalized_contact_forces``, in C++ (``FlatGroundCenterOfPressure``),
checked against this one to round-off. With all external forces but gravity coming from a flat
ground this CoP is the multibody ZMP of :mod:`smclab.systems.zmp`.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem, ValueProducer

__all__ = ["CenterOfPressure", "center_of_pressure", "ground_contact_points"]


def _ground_forces(contact_results, ground):
    """``(points, forces, bodies)`` of point contacts with ``ground``: force on the other body.

    ``ground`` is a set of ``int(BodyIndex)``. ``points`` and ``forces`` are ``(k, 3)`` arrays,
    ``bodies`` a ``(k,)`` int array.
    """
    points, forces, bodies = [], [], []
    for i in range(contact_results.num_point_pair_contacts()):
        info = contact_results.point_pair_contact_info(i)
        a, b = int(info.bodyA_index()), int(info.bodyB_index())
        if b in ground and a not in ground:
            force, body = -info.contact_force(), a
        elif a in ground and b not in ground:
            force, body = info.contact_force(), b
        else:
            continue
        points.append(info.contact_point())
        forces.append(force)
        bodies.append(body)
    return (np.reshape(np.array(points, float), (-1, 3)),
            np.reshape(np.array(forces, float), (-1, 3)), np.array(bodies, int))


def center_of_pressure(points, forces, rise=0.0):
    """``[x, y]`` of the point of the ground plane ``z = rise x`` about which the contact
    forces have no moment along the plane; NaN if unloaded (no force across the plane).

    Flat ground: ``x = sum(x_i f_zi - z_i f_xi) / sum f_zi``, ``y = sum(y_i f_zi - z_i
    f_yi) / sum f_zi``. On the slope the denominator is the force across the plane, ``n =
    sum(f_zi - rise f_xi)``, and ``y`` gains ``rise`` times the moment about z (see
    :func:`smclab.systems.zmp_dynamics.ground_point`).
    """
    points = np.reshape(np.asarray(points, float), (-1, 3))
    forces = np.reshape(np.asarray(forces, float), (-1, 3))
    fz = forces[:, 2].sum()
    across = fz if rise == 0.0 else fz - rise * forces[:, 0].sum()
    if points.shape[0] == 0 or across <= 0:
        return np.full(2, np.nan)
    x = np.sum(points[:, 0] * forces[:, 2] - points[:, 2] * forces[:, 0]) / across
    moment_x = np.sum(points[:, 1] * forces[:, 2] - points[:, 2] * forces[:, 1])
    if rise != 0.0:
        moment_x += rise * np.sum(points[:, 0] * forces[:, 1] - points[:, 1] * forces[:, 0])
    return np.array([x, moment_x / across])


def _ground_index_set(plant, ground):
    ground = [plant.world_body()] if ground is None else ground
    return {int((plant.GetBodyByName(b) if isinstance(b, str) else b).index()) for b in ground}


class CenterOfPressure(LeafSystem):
    """LeafSystem: the ground reaction's centre of pressure from ``contact_results``.

    Input port ``contact_results`` (the plant's output). Outputs ``cop`` (2: world x, y; NaN
    while nothing touches the ground), ``normal_force`` (1, N) and, when ``feet`` is given,
    ``contact_count`` (one entry per foot: the number of point contacts it has with the ground;
    a foot with heel and toe down counts 2), and ``summary`` (all of them in that order, for a
    logger). Point contacts only.

    The contact results are parsed once per context change into a cache entry
    ``[cop_x, cop_y, normal_force, counts...]`` that every output slices.

    Parameters
    ----------
    plant : MultibodyPlant
    ground : list of str or Body, optional
        The bodies that make up the ground (default the world body).
    feet : list of str or Body, optional
        Bodies whose contacts are counted in ``contact_count``.
    rise : float
        The ground plane ``z = rise x`` of the CoP (:func:`center_of_pressure`; 0: flat).
    """

    def __init__(self, plant, ground=None, feet=None, rise=0.0):
        super().__init__()
        self._plant = plant
        self._rise = float(rise)
        self._ground = _ground_index_set(plant, ground)
        self._feet = [int((plant.GetBodyByName(b) if isinstance(b, str) else b).index())
                      for b in (feet or ())]
        self._slots = {}  # foot body -> its entries of contact_count
        for k, foot in enumerate(self._feet):
            self._slots.setdefault(foot, []).append(k)
        self._results = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        size = 3 + len(self._feet)
        self._summary = self.DeclareCacheEntry(
            "ground contact summary [cop (2), normal force, contacts per foot]",
            ValueProducer(allocate=lambda: AbstractValue.Make(np.zeros(size)),
                          calc=self._calc_summary),
            {self.input_port_ticket(self._results.get_index())})
        self.DeclareVectorOutputPort("cop", 2, self._calc_cop)
        self.DeclareVectorOutputPort("normal_force", 1, self._calc_normal)
        if self._feet:
            self.DeclareVectorOutputPort("contact_count", len(self._feet), self._calc_count)
        # Everything in one port, computed in one callback without the cache: what a logger
        # reads every tick (one Python call per sample instead of three).
        self.DeclareVectorOutputPort("summary", size, self._calc_summary_port)

    def _calc_summary_port(self, context, output):
        self._summarize(context, output.get_mutable_value())

    def _calc_summary(self, context, value):
        self._summarize(context, value.get_mutable_value())

    def _summarize(self, context, summary):
        # One pass over the contacts in plain Python floats: with a handful of contacts the
        # pybind calls per contact dominate, and numpy arrays would only add their overhead.
        results = self._results.Eval(context)
        ground, slots = self._ground, self._slots
        counts = [0.0] * len(self._feet)
        loaded = False
        total = moment_x = moment_y = force_x = moment_z = 0.0
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            a, b = int(info.bodyA_index()), int(info.bodyB_index())
            if b in ground and a not in ground:
                sign, body = -1.0, a  # contact_force() acts on body B
            elif a in ground and b not in ground:
                sign, body = 1.0, b
            else:
                continue
            loaded = True
            fx, fy, fz = info.contact_force().tolist()
            x, y, z = info.contact_point().tolist()
            fx, fy, fz = sign * fx, sign * fy, sign * fz
            total += fz
            moment_x += x * fz - z * fx  # the sums of center_of_pressure
            moment_y += y * fz - z * fy
            force_x += fx
            moment_z += x * fy - y * fx
            for slot in slots.get(body, ()):
                counts[slot] += 1.0
        rise = self._rise
        across = total if rise == 0.0 else total - rise * force_x
        if rise != 0.0:
            moment_y += rise * moment_z
        if loaded and across > 0:
            summary[:3] = moment_x / across, moment_y / across, total
        else:
            summary[:3] = np.nan, np.nan, total
        summary[3:] = counts

    def _calc_cop(self, context, output):
        output.SetFromVector(self._summary.Eval(context)[:2])

    def _calc_normal(self, context, output):
        output.SetAtIndex(0, self._summary.Eval(context)[2])

    def _calc_count(self, context, output):
        output.SetFromVector(self._summary.Eval(context)[3:])


def ground_contact_points(plant, contact_results, ground=None):
    """World ``(x, y)`` of every loaded point contact with the ground, shape ``(k, 2)``."""
    points, forces, _ = _ground_forces(contact_results, _ground_index_set(plant, ground))
    return points[forces[:, 2] > 0, :2]
