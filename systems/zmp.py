"""The multibody ZMP of a walker, one of two independent measures of its balance.

:func:`zmp_from_accelerations` evaluates the multibody ZMP (the exo paper's eq. 5 in its
standard form) from the plant's per-body kinematics:

``x_zmp = [sum m_i (zdd_i + g) x_i - sum m_i xdd_i z_i - sum Hdot_iy] / sum m_i (zdd_i + g)``,
``y_zmp = [sum m_i (zdd_i + g) y_i - sum m_i ydd_i z_i + sum Hdot_ix] / sum m_i (zdd_i + g)``,

with ``p_i`` body i's CoM in world and ``Hdot_i = I_i w_dot_i + w_i x I_i w_i`` the rate of its
angular momentum about its CoM (world frame). The other measure, the centre of pressure of the
ground's contact forces from the plant's ``contact_results``, lives in
:mod:`smclab.systems.ground_reaction` (``CenterOfPressure``, ``center_of_pressure``,
``ground_contact_points``, re-exported here). With all external forces but gravity coming from
a flat ground the two are the same point; comparing them checks the model, the contact and the
logging together.

The support polygon is the convex hull of the ground contact points, and the stability margin is
the signed distance from the ZMP to its boundary (> 0 inside). Everything here works for any
``MultibodyPlant`` and any set of bodies.
"""

import operator

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialAcceleration, SpatialVelocity
from pydrake.multibody.tree import BodyIndex, JointIndex

from smclab.systems.ground_reaction import (
    CenterOfPressure,
    center_of_pressure,
    ground_contact_points,
)

__all__ = [
    "BodyMassData",
    "CenterOfPressure",
    "center_of_pressure",
    "ground_contact_points",
    "zmp_from_accelerations",
]

# Levi-Civita symbol: ``einsum("ijk,nj,nk->ni", _EPS, a, b)`` is the row-wise cross product in
# one numpy call (``np.cross`` costs several times more on a few rows).
_EPS = np.zeros((3, 3, 3))
_EPS[0, 1, 2] = _EPS[1, 2, 0] = _EPS[2, 0, 1] = 1.0
_EPS[0, 2, 1] = _EPS[2, 1, 0] = _EPS[1, 0, 2] = -1.0
_CROSS = "ijk,nj,nk->ni"
# Drake's per-body objects to numpy: unbound methods, mapped at C level over the bodies.
_POSE = RigidTransform.GetAsMatrix34
_VELOCITY = SpatialVelocity.get_coeffs
_ACCELERATION = SpatialAcceleration.get_coeffs


class BodyMassData:
    """Constant per-body data of ``plant``: the rigid bodies with mass, masses, CoMs, inertias.

    Bodies welded to one another move as one rigid body, so each welded group is merged into a
    composite on the group's inboard body (its rigid root): the ZMP sums are unchanged up to
    round-off and the per-evaluation work shrinks (the NAO's welded head and arms: 25 massive
    bodies become 13). Built once and passed to :func:`zmp_from_accelerations` to keep per-call
    work small.

    Attributes
    ----------
    bodies : list of Body
        The rigid root of each composite (a body of ``plant``; possibly massless itself).
    index : ndarray of int
        Their ``BodyIndex`` values: positions in the plant's per-body port vectors.
    mass : ndarray (k,)
        Composite masses (kg).
    p_BoBcm : ndarray (k, 3)
        Composite CoM in the root body's frame (m).
    I_Bcm : ndarray (k, 3, 3)
        Composite rotational inertia about that CoM, root body frame (kg m^2).
    """

    def __init__(self, plant, bodies=None):
        if bodies is None:
            world = plant.world_body().index()
            bodies = [plant.get_body(BodyIndex(i)) for i in range(plant.num_bodies())
                      if BodyIndex(i) != world]
        else:
            bodies = [plant.GetBodyByName(b) if isinstance(b, str) else b for b in bodies]
        context = plant.CreateDefaultContext()  # construction only: default parameters, poses
        roots = _rigid_roots(plant)
        groups = {}  # root index -> [(mass, com in root frame, central inertia in root frame)]
        for body in bodies:
            spatial = body.CalcSpatialInertiaInBodyFrame(context)
            if spatial.get_mass() <= 0:
                continue
            root = roots[body.index()]
            # Welded: the body's pose in its root's frame is the same in every configuration.
            X_RB = plant.CalcRelativeTransform(context, plant.get_body(root).body_frame(),
                                               body.body_frame())
            R_RB = X_RB.rotation().matrix()
            groups.setdefault(root, []).append((
                spatial.get_mass(), X_RB @ np.asarray(spatial.get_com()),
                R_RB @ spatial.Shift(spatial.get_com()).CalcRotationalInertia()
                .CopyToFullMatrix3() @ R_RB.T))
        if not groups:
            raise ValueError("no body with mass to compute a ZMP from")
        roots_kept = sorted(groups, key=int)
        mass, com, inertia = zip(*(_composite(groups[root]) for root in roots_kept))
        self.bodies = [plant.get_body(root) for root in roots_kept]
        self.mass, self.p_BoBcm, self.I_Bcm = np.array(mass), np.array(com), np.array(inertia)
        self.index = np.array([int(root) for root in roots_kept])
        self._com_column = self.p_BoBcm[:, :, np.newaxis]
        # itemgetter picks the kept bodies out of a per-body list in C; with one body it would
        # return the element itself, so wrap that case to keep a sequence.
        getter = operator.itemgetter(*self.index.tolist())
        self.pick = getter if len(roots_kept) > 1 else (lambda values: (getter(values),))

    def zmp(self, g, planar, poses, velocities, accelerations):
        """The ZMP from per-body lists indexed by ``BodyIndex`` (as the plant's ports give them).

        Parameters
        ----------
        g : float
            Gravity magnitude (m/s^2), along -z.
        planar : bool
            See :func:`zmp_from_accelerations`.
        poses, velocities, accelerations : sequence
            ``X_WB`` (RigidTransform), ``V_WB`` (SpatialVelocity) and ``A_WB``
            (SpatialAcceleration) of every body of the plant.

        Returns
        -------
        ndarray, shape (2,)
        """
        pick = self.pick
        X = np.array(list(map(_POSE, pick(poses))))
        V = np.array(list(map(_VELOCITY, pick(velocities))))
        A = np.array(list(map(_ACCELERATION, pick(accelerations))))
        return (_zmp_planar if planar else _zmp_spatial)(self, g, X, V, A)


def _composite(parts):
    """Mass, CoM and central inertia of rigidly joined ``(mass, com, central inertia)`` parts."""
    m = np.array([part[0] for part in parts])
    c = np.array([part[1] for part in parts])
    total = m.sum()
    centre = m @ c / total
    inertia = sum(part[2] for part in parts)
    for m_i, d in zip(m, c - centre):  # parallel-axis theorem, each part to the composite CoM
        inertia = inertia + m_i * (d @ d * np.eye(3) - np.outer(d, d))
    return total, centre, inertia


def _rigid_roots(plant):
    """``{BodyIndex: BodyIndex}``: each body's nearest ancestor not welded to it (or itself)."""
    parent_weld = {}
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        if joint.num_velocities() == 0:  # a weld
            parent_weld[joint.child_body().index()] = joint.parent_body().index()
    roots = {}
    for i in range(plant.num_bodies()):
        root = BodyIndex(i)
        while root in parent_weld:
            root = parent_weld[root]
        roots[BodyIndex(i)] = root
    return roots


# The kernels: X (k, 3, 4) = [R_WB | p_WBo], V = (w, v_Bo) and A = (w_dot, a_Bo), (k, 6) each,
# of the k composites. r is Bo -> Bcm in world, p the CoM, a its acceleration
# a_Bo + w_dot x r + w x (w x r).


def _zmp_planar(data, g, X, V, A):
    """Planar (x-z) motion: ``w`` and ``w_dot`` along y, so the cross products are scalars."""
    R = X[:, :, :3]
    r = (R @ data._com_column)[:, :, 0]
    p = X[:, :, 3] + r
    rx, rz = r[:, 0], r[:, 2]
    wy, ay = V[:, 1], A[:, 1]
    w2 = wy * wy
    ax = A[:, 3] + ay * rz - w2 * rx
    az = A[:, 5] - ay * rx - w2 * rz
    # Hdot_y = (R I R^T)_yy w_dot_y (w x I w has no y part when w is along y).
    Ry = R[:, 1, :]
    hdot_y = np.einsum("ki,kij,kj,k->", Ry, data.I_Bcm, Ry, ay)
    m = data.mass
    weight = m * az + m * g
    den = weight.sum()
    if den <= 0:  # free fall: no ground reaction, no ZMP
        return np.full(2, np.nan)
    m_pz = m * p[:, 2]
    # (ndarray.dot: half the call overhead of @ on these few-element arrays)
    return np.array([(weight.dot(p[:, 0]) - m_pz.dot(ax) - hdot_y) / den,
                     (weight.dot(p[:, 1]) - m_pz.dot(A[:, 4])) / den])


def _zmp_spatial(data, g, X, V, A):
    """General 3-D motion; ``Hdot = I_W w_dot + w x I_W w`` with ``I_W = R I R^T``."""
    R = X[:, :, :3]
    k = R.shape[0]
    w, alpha = V[:, :3], A[:, :3]
    r = (R @ data._com_column)[:, :, 0]
    p = X[:, :, 3] + r
    I_W = R @ data.I_Bcm @ R.transpose(0, 2, 1)
    I_w = (I_W @ V[:, :3, np.newaxis])[:, :, 0]
    w_r = np.einsum(_CROSS, _EPS, w, r)
    # w_dot x r, w x (w x r) and w x I_W w in one call.
    c = np.einsum(_CROSS, _EPS, np.concatenate([alpha, w, w]), np.concatenate([r, w_r, I_w]))
    a = A[:, 3:] + c[:k] + c[k:2 * k]
    hdot = np.einsum("kij,kj->i", I_W, alpha) + c[2 * k:].sum(axis=0)
    m = data.mass
    weight = m * a[:, 2] + m * g
    den = weight.sum()
    if den <= 0:
        return np.full(2, np.nan)
    num = weight.dot(p[:, :2]) - (m * p[:, 2]).dot(a[:, :2])
    return np.array([(num[0] - hdot[1]) / den, (num[1] + hdot[0]) / den])


def _gravity(plant):
    g = np.asarray(plant.gravity_field().gravity_vector())
    if not (g[0] == 0 and g[1] == 0 and g[2] < 0):
        raise ValueError(f"the ZMP needs gravity along -z, got {g.tolist()}")
    return -g[2]


def zmp_from_accelerations(plant, context, vdot, bodies=None, *, planar=False, mass_data=None):
    """The multibody ZMP ``(x, y)`` for the state in ``context`` and accelerations ``vdot``.

    The body poses and velocities come from the plant's ``body_poses`` and
    ``body_spatial_velocities`` outputs for ``context``, the accelerations from
    ``CalcSpatialAccelerationsFromVdot``.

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
        Motion in the x-z plane only: every angular velocity and acceleration along y, so
        ``Hdot_iy = I_iyy w_dot_iy`` (the exo paper's literal ``I_iy theta_iy''``),
        ``Hdot_ix = 0`` and the CoM accelerations take their planar form; exact for planar
        motion and cheaper.
    mass_data : BodyMassData, optional
        Precomputed body data (default: built from ``bodies``).

    Returns
    -------
    ndarray, shape (2,)
    """
    data = BodyMassData(plant, bodies) if mass_data is None else mass_data
    return data.zmp(_gravity(plant), planar, plant.get_body_poses_output_port().Eval(context),
                    plant.get_body_spatial_velocities_output_port().Eval(context),
                    plant.CalcSpatialAccelerationsFromVdot(context, np.asarray(vdot, float)))
