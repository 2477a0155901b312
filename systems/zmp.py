"""Two independent measures of a walker's balance: the ZMP and the centre of pressure.

``ZmpCalculator`` evaluates the multibody ZMP of DESIGN section 5 (the exo paper's eq. 5 in its
standard form) from the plant state and generalized accelerations:

``x_zmp = [sum m_i (zdd_i + g) x_i - sum m_i xdd_i z_i - sum Hdot_iy] / sum m_i (zdd_i + g)``,
``y_zmp = [sum m_i (zdd_i + g) y_i - sum m_i ydd_i z_i + sum Hdot_ix] / sum m_i (zdd_i + g)``,

with ``p_i`` body i's CoM in world and ``Hdot_i = I_i w_dot_i + w_i x I_i w_i`` the rate of its
angular momentum about its CoM (world frame). ``CenterOfPressure`` computes the point of the
ground plane ``z = 0`` about which the ground's contact forces have no horizontal moment, from the
plant's ``contact_results``. With all external forces but gravity coming from a flat ground the
two are the same point; comparing them checks the model, the contact and the logging together.

The support polygon is the convex hull of the ground contact points, and the stability margin is
the signed distance from the ZMP to its boundary (> 0 inside). Everything here works for any
``MultibodyPlant`` and any set of bodies.
"""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import LeafSystem

__all__ = [
    "BodyMassData",
    "CenterOfPressure",
    "ZmpCalculator",
    "center_of_pressure",
    "ground_contact_points",
    "zmp_from_accelerations",
]


class BodyMassData:
    """Constant per-body data of ``plant``: the bodies with mass, masses, CoMs, central inertias.

    Built once and passed to :func:`zmp_from_accelerations` to keep per-call work small.
    """

    def __init__(self, plant, bodies=None):
        if bodies is None:
            bodies = [plant.get_body(i) for i in _body_indices(plant)
                      if i != plant.world_body().index()]
        else:
            bodies = [plant.GetBodyByName(b) if isinstance(b, str) else b for b in bodies]
        context = plant.CreateDefaultContext()
        kept, mass, com, inertia = [], [], [], []
        for body in bodies:
            spatial = body.CalcSpatialInertiaInBodyFrame(context)
            if spatial.get_mass() > 0:
                kept.append(body)
                mass.append(spatial.get_mass())
                com.append(np.array(spatial.get_com()))
                inertia.append(spatial.Shift(spatial.get_com()).CalcRotationalInertia()
                               .CopyToFullMatrix3())
        if not kept:
            raise ValueError("no body with mass to compute a ZMP from")
        self.bodies, self.mass = kept, np.array(mass)
        self.p_BoBcm, self.I_Bcm = np.array(com), np.array(inertia)


def _body_indices(plant):
    from pydrake.multibody.tree import ModelInstanceIndex

    out = []
    for m in range(plant.num_model_instances()):
        out.extend(plant.GetBodyIndices(ModelInstanceIndex(m)))
    return out


def _gravity(plant):
    g = np.asarray(plant.gravity_field().gravity_vector())
    if not (g[0] == 0 and g[1] == 0 and g[2] < 0):
        raise ValueError(f"the ZMP needs gravity along -z, got {g.tolist()}")
    return -g[2]


def zmp_from_accelerations(plant, context, vdot, bodies=None, *, planar=False, mass_data=None):
    """The multibody ZMP ``(x, y)`` for the state in ``context`` and accelerations ``vdot``.

    Parameters
    ----------
    plant : MultibodyPlant
    context : Context
        The plant's context holding the state.
    vdot : array_like
        Generalized accelerations.
    bodies : list of str or Body, optional
        Bodies to include (default: every body with mass).
    planar : bool
        Motion in the x-z plane only: ``Hdot_iy = I_iyy w_dot_iy`` (the exo paper's literal
        ``I_iy theta_iy''``) and ``Hdot_ix = 0``; exact for planar motion and cheaper.
    mass_data : BodyMassData, optional
        Precomputed body data (default: built from ``bodies``).

    Returns
    -------
    ndarray, shape (2,)
    """
    data = BodyMassData(plant, bodies) if mass_data is None else mass_data
    g = _gravity(plant)
    accelerations = plant.CalcSpatialAccelerationsFromVdot(context, np.asarray(vdot, float))
    k = len(data.bodies)
    R, p_o = np.empty((k, 3, 3)), np.empty((k, 3))
    w, alpha, a_o = np.empty((k, 3)), np.empty((k, 3)), np.empty((k, 3))
    for i, body in enumerate(data.bodies):
        X_WB = plant.EvalBodyPoseInWorld(context, body)
        V_WB = plant.EvalBodySpatialVelocityInWorld(context, body)
        A_WB = accelerations[int(body.index())]
        R[i], p_o[i] = X_WB.rotation().matrix(), X_WB.translation()
        w[i], alpha[i], a_o[i] = V_WB.rotational(), A_WB.rotational(), A_WB.translational()
    r = np.einsum("kij,kj->ki", R, data.p_BoBcm)
    p = p_o + r
    a = a_o + _cross(alpha, r) + _cross(w, _cross(w, r))
    I_W = np.einsum("kij,kjl,kml->kim", R, data.I_Bcm, R)
    if planar:
        hdot_x, hdot_y = np.zeros(k), I_W[:, 1, 1] * alpha[:, 1]
    else:
        hdot = np.einsum("kij,kj->ki", I_W, alpha) + _cross(w, np.einsum("kij,kj->ki", I_W, w))
        hdot_x, hdot_y = hdot[:, 0], hdot[:, 1]
    m = data.mass
    weight = m * (a[:, 2] + g)
    den = weight.sum()
    if den <= 0:  # free fall: no ground reaction, no ZMP
        return np.full(2, np.nan)
    num_x = np.sum(weight * p[:, 0] - m * a[:, 0] * p[:, 2] - hdot_y)
    num_y = np.sum(weight * p[:, 1] - m * a[:, 1] * p[:, 2] + hdot_x)
    return np.array([num_x / den, num_y / den])


def _cross(a, b):
    """Row-wise cross product of (k, 3) arrays (``np.cross`` is slow for small arrays)."""
    return np.column_stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1],
                            a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                            a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]])


class ZmpCalculator(LeafSystem):
    """LeafSystem: the multibody ZMP (DESIGN section 5) of ``plant``.

    Input ports ``state`` (the plant's state) and ``generalized_acceleration`` (the plant's
    output of that name); output ``zmp`` (2: world x, y). The system keeps its own plant context,
    created once.

    Parameters
    ----------
    plant : MultibodyPlant
        A finalized plant with gravity along -z.
    bodies : list of str or Body, optional
        Bodies to sum over (default every body with mass).
    planar : bool
        Use the planar (x-z) form; see :func:`zmp_from_accelerations`.
    """

    def __init__(self, plant, bodies=None, planar=False):
        super().__init__()
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        self._data = BodyMassData(plant, bodies)
        self._planar = bool(planar)
        _gravity(plant)
        self._state = self.DeclareVectorInputPort(
            "state", plant.num_positions() + plant.num_velocities())
        self._vdot = self.DeclareVectorInputPort("generalized_acceleration",
                                                 plant.num_velocities())
        self.DeclareVectorOutputPort("zmp", 2, self._calc)

    def _calc(self, context, output):
        self._plant.SetPositionsAndVelocities(self._context, self._state.Eval(context))
        output.SetFromVector(zmp_from_accelerations(
            self._plant, self._context, self._vdot.Eval(context), planar=self._planar,
            mass_data=self._data))


def _ground_forces(contact_results, ground):
    """``(points, forces, bodies)`` of point contacts with ``ground``: force on the other body."""
    points, forces, bodies = [], [], []
    for i in range(contact_results.num_point_pair_contacts()):
        info = contact_results.point_pair_contact_info(i)
        a, b = info.bodyA_index(), info.bodyB_index()
        if b in ground and a not in ground:
            force, body = -np.asarray(info.contact_force()), a
        elif a in ground and b not in ground:
            force, body = np.asarray(info.contact_force()), b
        else:
            continue
        points.append(np.asarray(info.contact_point()))
        forces.append(force)
        bodies.append(body)
    return points, forces, bodies


def center_of_pressure(points, forces):
    """Point of ``z = 0`` where the contact forces have no horizontal moment; NaN if unloaded.

    ``x = sum(x_i f_zi - z_i f_xi) / sum f_zi``, ``y = sum(y_i f_zi - z_i f_yi) / sum f_zi``.
    """
    points = np.reshape(np.asarray(points, float), (-1, 3))
    forces = np.reshape(np.asarray(forces, float), (-1, 3))
    fz = forces[:, 2].sum()
    if points.shape[0] == 0 or fz <= 0:
        return np.full(2, np.nan)
    x = np.sum(points[:, 0] * forces[:, 2] - points[:, 2] * forces[:, 0]) / fz
    y = np.sum(points[:, 1] * forces[:, 2] - points[:, 2] * forces[:, 1]) / fz
    return np.array([x, y])


class CenterOfPressure(LeafSystem):
    """LeafSystem: the ground reaction's centre of pressure from ``contact_results``.

    Input port ``contact_results`` (the plant's output). Outputs ``cop`` (2: world x, y; NaN
    while nothing touches the ground), ``normal_force`` (1, N) and, when ``feet`` is given,
    ``contact_count`` (one entry per foot: the number of point contacts it has with the ground;
    a foot with heel and toe down counts 2). Point contacts only.

    Parameters
    ----------
    plant : MultibodyPlant
    ground : list of str or Body, optional
        The bodies that make up the ground (default the world body).
    feet : list of str or Body, optional
        Bodies whose contacts are counted in ``contact_count``.
    """

    def __init__(self, plant, ground=None, feet=None):
        super().__init__()
        self._plant = plant
        ground = [plant.world_body()] if ground is None else ground
        self._ground = {(plant.GetBodyByName(b) if isinstance(b, str) else b).index()
                        for b in ground}
        self._feet = [(plant.GetBodyByName(b) if isinstance(b, str) else b).index()
                      for b in (feet or ())]
        self._results = self.DeclareAbstractInputPort(
            "contact_results", AbstractValue.Make(ContactResults()))
        self.DeclareVectorOutputPort("cop", 2, self._calc_cop)
        self.DeclareVectorOutputPort("normal_force", 1, self._calc_normal)
        if self._feet:
            self.DeclareVectorOutputPort("contact_count", len(self._feet), self._calc_count)

    def _contacts(self, context):
        return _ground_forces(self._results.Eval(context), self._ground)

    def _calc_cop(self, context, output):
        points, forces, _ = self._contacts(context)
        output.SetFromVector(center_of_pressure(points, forces))

    def _calc_normal(self, context, output):
        _, forces, _ = self._contacts(context)
        output.SetAtIndex(0, float(sum(f[2] for f in forces)))

    def _calc_count(self, context, output):
        _, _, bodies = self._contacts(context)
        output.SetFromVector([float(sum(b == foot for b in bodies)) for foot in self._feet])


def ground_contact_points(plant, contact_results, ground=None):
    """World ``(x, y)`` of every loaded point contact with the ground, shape ``(k, 2)``."""
    ground = {plant.world_body().index()} if ground is None else {
        (plant.GetBodyByName(b) if isinstance(b, str) else b).index() for b in ground}
    points, forces, _ = _ground_forces(contact_results, ground)
    kept = [p[:2] for p, f in zip(points, forces) if f[2] > 0]
    return np.reshape(np.asarray(kept, float), (-1, 2))
