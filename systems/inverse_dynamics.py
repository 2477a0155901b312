"""The nominal model term ``tau_hat`` of the model-based laws.

``NominalModel`` wraps a ``MultibodyPlant`` (the controller's own copy, which may carry deliberate
parameter errors) and its own context, and returns the actuator torques that produce the
requested joint accelerations ``a*``:

- fixed base: ``tau_hat = M a* + C v - tau_g``, one inverse-dynamics pass (Drake's
  ``CalcInverseDynamics`` with the plant's gravity forces, or without forces minus
  ``CalcGravityGeneralizedForces`` when the plant has other force elements or joint damping);
- floating, unactuated base with feet on the ground: every stance foot is a constraint
  ``J_c vdot + Jdot_c v = 0`` on its contact frame. With the joint accelerations fixed to
  ``a*``, the constraint gives the base accelerations (least squares when two feet over-determine
  them), the unactuated rows of ``M vdot + h = B tau + J_c^T lambda`` give the contact wrenches
  (minimum norm when two feet share the load), and the actuated rows give ``tau``;
- a foot rolling on its toe or heel edge (stance codes of :mod:`~smclab.systems.foot_contact`)
  constrains only the edge sphere's rolling (two planar rows) and leaves its pitch free. Alone on
  the ground it leaves the base one degree of freedom, which the dynamics settle: the KKT system
  ``[M_uu, -J_u^T; J_u, 0] [vdot_u; lambda] = [-(M_uj a* + h_u); -(Jdot_c v + J_j a*)]``.

It mixes in the feet's constraints (:class:`~smclab.systems.stance_constraints.StanceConstraints`)
and its mass edits (:class:`~smclab.systems.model_masses.ModelMasses`).
The stance solve runs at every tick of a walker's law, so it makes few Drake calls: ``M vdot +
h`` comes from one ``CalcInverseDynamics`` (no mass matrix), and the base accelerations and the
wrenches share one pseudo-inverse ``P = (J_u^T J_u)^-1 J_u^T`` of the constraint's base columns
(``J_u^-1`` in single support). A planar plant keeps only its three in-plane constraint rows.
"""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable, JointIndex, MultibodyForces

from smclab.systems.foot_contact import FLAT, HEEL, TOE, FootContact
from smclab.systems.model_masses import ModelMasses, set_body_masses
from smclab.systems.stance_constraints import _PLANAR_ROWS, StanceConstraints

__all__ = ["NominalModel", "set_body_masses"]


def _index(indices):
    """``indices`` as a slice when contiguous (a view, cheaper than fancy indexing)."""
    indices = np.asarray(indices, dtype=int)
    if indices.size and np.array_equal(indices, np.arange(indices[0], indices[-1] + 1)):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    return indices


def _inverse3(A):
    """Inverse of a 3x3 matrix by its adjugate: at this size several times cheaper than
    LAPACK's call overhead. Raises ``LinAlgError`` when (nearly) singular."""
    a, b, c, d, e, f, g, h, i = values = A.ravel().tolist()
    cof_a, cof_b, cof_c = e * i - f * h, f * g - d * i, d * h - e * g
    det = a * cof_a + b * cof_b + c * cof_c
    if not abs(det) > 1e-12 * max(map(abs, values)) ** 3:  # also catches NaN
        raise np.linalg.LinAlgError("singular 3x3 matrix")
    inverse = np.array([[cof_a, c * h - b * i, b * f - c * e],
                        [cof_b, a * i - c * g, c * d - a * f],
                        [cof_c, b * g - a * h, a * e - b * d]])
    inverse /= det
    return inverse


class NominalModel(ModelMasses, StanceConstraints):
    """Inverse dynamics of ``plant`` for the controllers' ``tau_hat``.

    Parameters
    ----------
    plant : MultibodyPlant
        Finalized; its actuators define the order of ``a*`` and of the returned torques.
    contacts : list of FootContact or (str, array_like), optional
        Walkers: per foot, the body and the flat contact frame's origin in it (e.g. the middle
        of the sole), and optionally its edge spheres. ``stance[k]`` then says how foot ``k``
        is held on the ground (:func:`~smclab.systems.foot_contact.stance_code`). Without
        ``contacts`` every velocity must be actuated (a fixed-base robot).
    planar : bool, optional
        Keep only the planar constraint rows. Default: detected once, at construction, by
        checking that the other three rows of every foot's Jacobian and bias acceleration
        vanish at a few random states (they do identically for a sagittal-plane walker).
    cpp_double_support : bool, optional
        For the C++ form (``StanceFeedForward``): solve two flat feet in C++ too, equal to
        this model's solve to round-off only (default ``False``: this model's solve).

    Raises
    ------
    ValueError
        For a fixed-base model whose velocities are not all actuated, or edge contacts on a
        model that is not planar.
    """

    def __init__(self, plant, contacts=None, *, planar=None, cpp_double_support=False):
        self.plant = plant
        #: Whether the C++ form solves two flat feet in C++ (see the class parameters).
        self.cpp_double_support = bool(cpp_double_support)
        self.context = plant.CreateDefaultContext()
        #: Whether the model's context holds its plant's default parameters (no mass changed).
        self.default_parameters = True
        B = plant.MakeActuationMatrix()
        self._B = B
        self._actuated = np.array([int(np.flatnonzero(B[:, k])[0]) for k in range(B.shape[1])])
        self._unactuated = np.setdiff1d(np.arange(plant.num_velocities()), self._actuated)
        self._j, self._u = _index(self._actuated), _index(self._unactuated)
        self.contacts = [c if isinstance(c, FootContact) else FootContact(
            c[0] if isinstance(c[0], str) else c[0].name(), c[1]) for c in contacts or ()]
        self._frames = []  # per foot: (frame, flat contact point (3 x 1))
        self._edges = []  # per foot: {code: (frame, sphere centre (3 x 1), radius)}
        for contact in self.contacts:
            frame = plant.GetBodyByName(contact.body).body_frame()
            self._frames.append((frame, contact.point(FLAT).reshape(3, 1)))
            self._edges.append({code: (frame, contact.point(code).reshape(3, 1), contact.radius)
                                for code, point in ((TOE, contact.toe), (HEEL, contact.heel))
                                if point is not None})
        if not self._frames and self._unactuated.size:
            raise ValueError(f"a fixed-base NominalModel needs every velocity actuated; "
                             f"{self._unactuated.size} are not (give contacts for a walker)")
        self._world = plant.world_frame()
        self._kv = JacobianWrtVariable.kV
        self._no_forces = MultibodyForces(plant)  # stays zero: ID(vdot) = M vdot + C v
        # With gravity the only force element and no joint damping, the plant's force elements
        # are exactly -tau_g: one CalcForceElementsContribution + one inverse dynamics give
        # M vdot + C v - tau_g, a tree pass cheaper than ID minus CalcGravityGeneralizedForces.
        self._forces = MultibodyForces(plant)
        self._gravity_only = plant.num_force_elements() == 1 and not any(
            np.any(plant.get_joint(JointIndex(i)).GetDampingVector(self.context))
            for i in range(plant.num_joints()))
        self._vdot = np.zeros(plant.num_velocities())
        self.planar = bool(self._frames) and (self._is_planar() if planar is None
                                              else bool(planar))
        if any(self._edges) and not self.planar:
            raise ValueError("edge contacts (toe, heel) need a planar model")
        self._rows = _PLANAR_ROWS if self.planar else slice(0, 6)
        self._rows_per_foot = 3 if self.planar else 6
        self._stances = {}  # stance pattern -> feet on the ground (tuple of indices)
        #: Stance codes the model will be asked for (None: any); see :meth:`expect_stances`.
        self.expected_stances = None

    @property
    def num_actuators(self):
        """Length of ``a*`` and of ``tau``."""
        return self._actuated.size

    @property
    def num_contacts(self):
        """Number of feet (entries of ``stance``)."""
        return len(self._frames)

    def expect_stances(self, codes):
        """Declare the stance codes (``systems.foot_contact``) a run will ask for; return self.

        Only a hint for the C++ form (``StanceFeedForward``), which then builds a single-support
        chain only for those codes: every chain in a diagram costs time at every step, even
        when it is not evaluated. A code outside them still gets this model's exact solve."""
        self.expected_stances = frozenset(int(c) for c in codes)
        return self

    def set_state(self, plant_state):
        """Load the plant state ``(q, v)`` into the model's context (``ValueError`` for a state
        of the wrong size, which Drake would answer by aborting the process)."""
        plant_state = np.asarray(plant_state, dtype=float)
        size = self.plant.num_multibody_states()
        if plant_state.shape != (size,):
            raise ValueError(f"plant_state must have {size} entries (q, v), got shape "
                             f"{plant_state.shape}")
        self.plant.SetPositionsAndVelocities(self.context, plant_state)

    def fixed_base(self, plant_state, a_star):
        """``M a* + C v - tau_g`` in actuator order (every velocity actuated)."""
        self.set_state(plant_state)
        vdot = self._vdot
        vdot[self._j] = a_star
        return self._dynamics(vdot)[self._j]

    def _dynamics(self, vdot):
        """``M vdot + h`` with ``h = C v - tau_g``: two Drake calls, no mass matrix."""
        plant, ctx = self.plant, self.context
        if self._gravity_only:
            plant.CalcForceElementsContribution(ctx, self._forces)
            return plant.CalcInverseDynamics(ctx, vdot, self._forces)
        return (plant.CalcInverseDynamics(ctx, vdot, self._no_forces)
                - plant.CalcGravityGeneralizedForces(ctx))

    def solve(self, plant_state, a_star, stance=None):
        """Torques, generalized accelerations and contact wrenches for joint accelerations ``a*``.

        Returns
        -------
        tau : ndarray (num_actuators,)
        vdot : ndarray (nv,)
        wrenches : ndarray (6 per stance foot: torque then force, world frame, at the contact
            frame's origin, for a foot on an edge at the sphere's ground point, where it has
            no torque; for a planar model the out-of-plane entries are zero)
        """
        return self._solve(plant_state, a_star, stance, True)

    def _solve(self, plant_state, a_star, stance, with_wrenches):
        return self._solve_feet(plant_state, np.asarray(a_star, dtype=float),
                                self._feet_on(stance), with_wrenches)

    def _solve_feet(self, plant_state, a_star, feet, with_wrenches=False):
        """:meth:`solve` for ``a_star`` a float array and ``feet`` as :meth:`_feet_on` gives
        them: the hot path (every controller tick), few Drake calls, views, no per-call setup."""
        plant, ctx = self.plant, self.context
        plant.SetPositionsAndVelocities(ctx, plant_state)
        u, j = self._u, self._j
        vdot = np.empty(self._vdot.size)
        vdot[j] = a_star
        if self._unactuated.size == 0:
            return self._dynamics(vdot)[j], vdot, np.zeros(0)
        if not feet:  # flight: the base moves as the free dynamics dictate
            M = plant.CalcMassMatrix(ctx)
            h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx)
            vdot[u] = -np.linalg.solve(M[u][:, u], M[u][:, j] @ a_star + h[u])
            return (M @ vdot + h)[j], vdot, np.zeros(0)
        if len(feet) == 1:
            J, bias = self._rows_of(*feet[0])
        else:
            (J0, b0), (J1, b1), *rest = [self._rows_of(k, code) for k, code in feet]
            J = np.concatenate([J0, J1, *(J for J, _ in rest)])
            bias = np.concatenate([b0, b1, *(b for _, b in rest)])
        J_u, J_j = J[:, u], J[:, j]
        rows, columns = J_u.shape
        if rows < self._unactuated.size and feet[0][1] != FLAT:  # alone on an edge
            tau, lam = self._underconstrained(vdot, a_star, J_u, J_j, bias)
        else:
            try:  # J_u^+: a planar base's closed-form 3x3 inverse, else the SVD
                if columns != 3 or rows < 3:
                    raise np.linalg.LinAlgError
                P = (_inverse3(J_u) if rows == 3
                     else _inverse3(J_u.T.dot(J_u)).dot(J_u.T))
            except np.linalg.LinAlgError:
                P = np.linalg.pinv(J_u)
            # (ndarray.dot: half the call overhead of @ on these few-element arrays)
            vdot[u] = -P.dot(bias + J_j.dot(a_star))  # least-squares base accelerations
            generalized = self._dynamics(vdot)  # M vdot + h
            lam = generalized[u].dot(P)  # minimum-norm J_u^T lam = (M vdot + h)_u
            tau = generalized[j] - lam.dot(J_j)
        if not with_wrenches or not self.planar:
            return tau, vdot, lam
        return tau, vdot, self._wrenches(feet, lam)

    def _underconstrained(self, vdot, a_star, J_u, J_j, bias):
        """Fewer constraint rows than base velocities (one foot on an edge): the KKT system of
        the module docstring gives ``vdot_u`` and ``lambda``; fills ``vdot``, returns
        ``(tau, lambda)``."""
        u, j = self._u, self._j
        vdot[u] = 0.0
        g0 = self._dynamics(vdot)  # M_:j a* + h
        M = self.plant.CalcMassMatrix(self.context)
        nu, m = J_u.shape[1], J_u.shape[0]
        K = np.zeros((nu + m, nu + m))
        K[:nu, :nu], K[:nu, nu:], K[nu:, :nu] = M[u][:, u], -J_u.T, J_u
        solution = np.linalg.solve(K, -np.concatenate([g0[u], bias + J_j.dot(a_star)]))
        vdot[u], lam = solution[:nu], solution[nu:]
        return g0[j] + M[j][:, u].dot(vdot[u]) - lam.dot(J_j), lam

    def __call__(self, plant_state, a_star, stance=None):
        """``tau_hat``: fixed base when the model has no contacts, else stance-constrained."""
        if not self._frames:
            return self.fixed_base(plant_state, a_star)
        return self._solve(plant_state, a_star, stance, False)[0]

