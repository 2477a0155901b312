"""Stability of the arm under RISE: the discrete closed-loop map, linearised, and its bound.

One controller period of the arm's closed loop is a map ``z_k -> z_{k+1}`` on
``z = [q, v, u, I]``: the plant's position and velocity, the control the law holds (its
zero-order hold) and the RISE integral. In the simulated diagram the discrete plant steps
first, on the held control, and the law then updates from the stepped state at the same
instant (see :class:`~smclab.systems.controllers.rise.RiseController`), so

- ``x_{k+1} = f(x_k, u_k)``: one 1 ms SAP step of ``make_arm_plant`` (its unrestricted update,
  forced on a context with the actuation fixed to ``u_k``);
- ``u_{k+1} = (ks+1) (e2(x_{k+1}) - e2(0)) + I_k`` and
  ``I_{k+1} = I_k + T ((ks+1) alpha2 e2(x_{k+1}) + beta1 sgn(e2(x_{k+1})))``: the law's own
  :meth:`~smclab.systems.controllers.rise.RiseController.next_state`.

The equilibrium is the arm at rest at ``q*`` with the reference held at ``q*`` (so
``e1 = e2 = 0``) and the run taken to have started there (``e2(0) = 0``, held, so not a state
of the map): the control and the integral both equal the torque that holds the arm against
gravity, ``u* = I* = -tau_g(q*)``. The map is linearised there by central finite differences,
with ``beta1 = 0``: the one non-smooth term, ``beta1 sgn(e2)``, has no derivative at ``e2 = 0``
and only adds a bounded switching torque about the equilibrium.

:func:`routh_bound` is the continuous bound of the ``RiseGains`` docstring. Joints can be
locked (Drake's ``Joint.Lock``): with joints 2 and 3 locked stretched out, joint 1 sees exactly
``M11``; with every joint free the coupled loop splits along the eigenvectors of ``M(q*)``, and
the mode that fails first is the one of the largest eigenvalue of ``M``, not ``M11``.
"""

import dataclasses

import numpy as np

from smclab.models.plants import make_arm_plant
from smclab.systems.controllers.rise import RiseController, RiseGains

__all__ = ["STRETCHED_OUT", "RiseMap", "linearize_rise", "rise_stability_summary", "routh_bound",
           "spectral_radius", "stability_bound"]

#: The arm stretched out horizontally: ``M11`` is largest (``cos q2 = cos q3 = 1``) and, the
#: gravity torque being ``cos``-shaped, its derivative is zero, so gravity adds no stiffness.
STRETCHED_OUT = np.zeros(3)


def _per_joint_subset(gains, joints):
    """``gains`` with every per-joint array cut to ``joints`` (scalars kept)."""
    changes = {field.name: np.asarray(getattr(gains, field.name))[joints]
               for field in dataclasses.fields(gains)
               if np.ndim(getattr(gains, field.name)) > 0}
    return dataclasses.replace(gains, **changes)


class RiseMap:
    """The one-period closed-loop map of the arm under RISE, about its equilibrium at ``q*``.

    Parameters
    ----------
    gains : RiseGains, optional
        The law's gains (the class defaults if omitted). ``beta1`` is set to zero: see the
        module docstring.
    q_star : array_like, optional
        Equilibrium configuration (rad), also the held reference; :data:`STRETCHED_OUT` if
        omitted.
    period : float
        Controller period and plant step (s), default 1 ms.
    free_joints : sequence of int, optional
        Joints left free (default all); the others are locked at ``q*``.

    Attributes
    ----------
    z_star : ndarray
        The equilibrium ``[q, v, u, I]`` of the free joints.
    """

    def __init__(self, gains=None, q_star=None, period=1e-3, free_joints=None):
        self._plant = make_arm_plant(period)
        plant = self._plant
        n = plant.num_velocities()
        self._q_star = (STRETCHED_OUT if q_star is None else np.asarray(q_star, float)).copy()
        self._free = np.arange(n) if free_joints is None else np.asarray(free_joints, int)
        nf = self._free.size
        self._context = plant.CreateDefaultContext()
        self._next = plant.CreateDefaultContext()
        for index in plant.GetJointIndices():
            joint = plant.get_joint(index)
            if joint.num_velocities() == 1 and joint.velocity_start() not in self._free:
                joint.Lock(self._context)
        plant.SetPositions(self._context, self._q_star)
        self._u_star = -plant.CalcGravityGeneralizedForces(self._context)
        self._actuation = plant.get_actuation_input_port().FixValue(self._context, self._u_star)
        gains = RiseGains() if gains is None else gains
        self._law = RiseController(nf, dataclasses.replace(
            _per_joint_subset(gains, self._free), beta1=0.0), period)
        self._x_desired = np.concatenate([self._q_star[self._free], np.zeros(nf)])
        self._e2_initial = np.zeros(nf)
        u_star = self._u_star[self._free]
        self.z_star = np.concatenate([self._q_star[self._free], np.zeros(nf), u_star, u_star])

    def __call__(self, z):
        """``z_{k+1}`` from ``z_k = [q, v, u, I]`` of the free joints."""
        f, nf, plant = self._free, self._free.size, self._plant
        q, v = self._q_star.copy(), np.zeros_like(self._q_star)
        u = self._u_star.copy()
        q[f], v[f], u[f] = z[:nf], z[nf:2 * nf], z[2 * nf:3 * nf]
        plant.SetPositionsAndVelocities(self._context, np.concatenate([q, v]))
        self._actuation.GetMutableData().set_value(u)
        plant.CalcForcedUnrestrictedUpdate(self._context, self._next.get_mutable_state())
        x_next = self._next.get_discrete_state(0).value()
        n = q.size
        x_free = np.concatenate([x_next[:n][f], x_next[n:][f]])
        u_next, (integral_next, _) = self._law.next_state(
            x_free, self._x_desired, np.zeros(nf), np.concatenate([z[3 * nf:], self._e2_initial]))
        return np.concatenate([x_free, u_next, integral_next])

    def jacobian(self, step=1e-6):
        """``dz_{k+1}/dz_k`` at :attr:`z_star`, by central differences of ``step``."""
        z_star = self.z_star
        columns = []
        for i in range(z_star.size):
            dz = np.zeros_like(z_star)
            dz[i] = step
            columns.append((self(z_star + dz) - self(z_star - dz)) / (2.0 * step))
        return np.column_stack(columns)


def linearize_rise(gains=None, q_star=None, period=1e-3, *, free_joints=None, step=1e-6):
    """The arm's one-period closed-loop map under RISE, linearised at rest at ``q_star``.

    Parameters
    ----------
    gains : RiseGains, optional
        The law's gains (class defaults if omitted); ``beta1`` is not linearised (taken as 0).
    q_star : array_like, optional
        Equilibrium configuration and held reference (rad); :data:`STRETCHED_OUT` if omitted.
    period : float
        Controller period and plant step (s).
    free_joints : sequence of int, optional
        Joints left free (default all); the others are locked at ``q_star``.
    step : float
        Central finite-difference step.

    Returns
    -------
    A : ndarray
        ``(4 nf, 4 nf)`` Jacobian of ``z_{k+1}`` on ``z_k = [q, v, u, I]`` of the ``nf`` free
        joints.
    eigenvalues : ndarray
        Eigenvalues of ``A``; the loop is stable while all lie inside the unit circle.
    """
    A = RiseMap(gains, q_star, period, free_joints).jacobian(step)
    return A, np.linalg.eigvals(A)


def spectral_radius(gains=None, q_star=None, period=1e-3, *, free_joints=None):
    """Largest eigenvalue modulus of :func:`linearize_rise`'s map (stable below 1)."""
    _, eigenvalues = linearize_rise(gains, q_star, period, free_joints=free_joints)
    return float(np.max(np.abs(eigenvalues)))


def stability_bound(parameter="alpha1", gains=None, q_star=None, period=1e-3, *,
                    free_joints=None, bracket=(1.0, 35.0), tol=1e-3):
    """The value of one gain where the linearised loop's spectral radius crosses 1.

    Bisection on ``parameter`` (the other gains kept) between the ends of ``bracket``, which
    must straddle the crossing; a single crossing in the bracket is assumed.

    Parameters
    ----------
    parameter : str
        A ``RiseGains`` field, e.g. ``"alpha1"``.
    gains : RiseGains, optional
        The other gains (class defaults if omitted).
    q_star, period, free_joints
        As in :func:`linearize_rise`.
    bracket : tuple of float
        ``(low, high)`` values of ``parameter`` on either side of the crossing.
    tol : float
        Width of the final interval.

    Returns
    -------
    float
        The crossing, to ``tol``.

    Raises
    ------
    ValueError
        If the bracket's ends are both stable or both unstable.
    """
    gains = RiseGains() if gains is None else gains

    def stable(value):
        trial = dataclasses.replace(gains, **{parameter: float(value)})
        return spectral_radius(trial, q_star, period, free_joints=free_joints) < 1.0

    low, high = bracket
    stable_low = stable(low)
    if stable_low == stable(high):
        raise ValueError(f"{parameter} in {bracket} does not straddle the stability bound")
    while high - low > tol:
        middle = 0.5 * (low + high)
        if stable(middle) == stable_low:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


def routh_bound(gains=None, inertia=4.22):
    """The continuous Routh bound on ``alpha1``: ``k (alpha1 + alpha2) > m alpha1 alpha2``.

    Parameters
    ----------
    gains : RiseGains, optional
        Supplies ``ks`` (``k = ks + 1``) and ``alpha2`` (class defaults if omitted).
    inertia : float
        The joint's inertia ``m`` (kg m^2); the default is the arm's largest ``M11``.

    Returns
    -------
    float
        ``k alpha2 / (m alpha2 - k)``, the largest stable ``alpha1`` (``inf`` if every
        ``alpha1`` is stable).
    """
    gains = RiseGains() if gains is None else gains
    k, alpha2 = float(gains.ks) + 1.0, float(gains.alpha2)
    denominator = inertia * alpha2 - k
    return np.inf if denominator <= 0.0 else k * alpha2 / denominator


def rise_stability_summary(gains=None, period=1e-3):
    """The arm report's paragraph: discrete and Routh bounds on ``alpha1``, stretched out.

    Parameters
    ----------
    gains : RiseGains, optional
        The law's gains (class defaults, the paper's ``ks, alpha2``, if omitted).
    period : float
        Controller period and plant step (s).

    Returns
    -------
    str
        One Markdown paragraph (a fraction of a second to compute).
    """
    gains = RiseGains() if gains is None else gains
    plant = make_arm_plant(period)
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, STRETCHED_OUT)
    mass = plant.CalcMassMatrix(context)
    m11, m_max = mass[0, 0], np.linalg.eigvalsh(mass)[-1]
    alone = stability_bound("alpha1", gains, period=period, free_joints=[0], bracket=(1.0, 35.0))
    coupled = stability_bound("alpha1", gains, period=period, bracket=(1.0, 35.0))
    radius = spectral_radius(gains, period=period)
    return (
        f"**RISE stability (`smclab.analysis.stability`).** The one-period closed-loop map "
        f"(the {period * 1e3:g} ms SAP plant step on the held control, then the law), "
        f"linearised by finite differences at rest with the arm stretched out and the "
        f"reference held there (`beta1 sgn(e2)` left out, not differentiable at `e2 = 0`), "
        f"turns unstable, by bisection on its spectral radius, at `alpha1 = {alone:.2f}` "
        f"with joints 2-3 locked (joint 1 alone, `M11 = {m11:.2f}` kg m^2; Routh's "
        f"continuous bound `k (alpha1 + alpha2) > m alpha1 alpha2`: {routh_bound(gains, m11):.2f}) "
        f"and at `alpha1 = {coupled:.2f}` with all three joints free: the mode of `M`'s largest "
        f"eigenvalue, {m_max:.2f} kg m^2, fails first (Routh at that inertia: "
        f"{routh_bound(gains, m_max):.2f}). The sampled loop loses a few per cent to the "
        f"hold and the forward-Euler integral. At `alpha1 = {float(gains.alpha1):g}` the "
        f"spectral radius is {radius:.5f}."
    )
