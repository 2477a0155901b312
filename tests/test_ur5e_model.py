"""The UR5e URDF (``package://smclab/ur5e/ur5e.urdf``) against its DH table, recomputed here.

The table of ``shared/reference/ur5e.md`` (standard DH, masses, centres of mass in DH frame i)
and the URDF's stated inertia choice (a solid cylinder of radius 0.05 m along each link's DH
segment, about its centre of mass) give an independent model: DH matrices for the kinematics
and a Newton-Euler recursion in base coordinates for the dynamics. Drake's parse of the URDF
must agree with it in forward kinematics, inverse dynamics with gravity, the mass matrix and
the centre of mass, and carry the table's limits and one actuator per joint.
"""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import MultibodyForces

from smclab.models import configure_parser, model_url

JOINTS = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
#: Drake's frame of each moving link: on joint i's axis, F_(i-1) Rz(q_i).
LINKS = ("shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link",
         "wrist_3_link")
#: (d, a, alpha) of each joint, standard DH.
DH = ((0.1625, 0.0, np.pi / 2), (0.0, -0.425, 0.0), (0.0, -0.3922, 0.0),
      (0.1333, 0.0, np.pi / 2), (0.0997, 0.0, -np.pi / 2), (0.0996, 0.0, 0.0))
MASS = (3.761, 8.058, 2.846, 1.37, 1.3, 0.365)
#: Centre of mass of link i in DH frame i.
COM = np.array([[0.0, -0.02561, 0.00193], [0.2125, 0.0, 0.11336], [0.15, 0.0, 0.0265],
                [0.0, -0.0018, 0.01634], [0.0, 0.0018, 0.01634], [0.0, 0.0, -0.001159]])
RADIUS = 0.05
GRAVITY = 9.81
EFFORT = (150.0, 150.0, 150.0, 28.0, 28.0, 28.0)
POSITION = (2 * np.pi, 2 * np.pi, np.pi, 2 * np.pi, 2 * np.pi, 2 * np.pi)


def dh_transform(theta, d, a, alpha):
    """Return the standard DH matrix ``Rz(theta) Tz(d) Tx(a) Rx(alpha)``."""
    ct, st, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    return np.array([[ct, -st * ca, st * sa, a * ct],
                     [st, ct * ca, -ct * sa, a * st],
                     [0.0, sa, ca, d],
                     [0.0, 0.0, 0.0, 1.0]])


def dh_frames(q):
    """Return the poses ``T_0i`` of DH frames 0 to 6 in the base frame at joint angles ``q``."""
    frames = [np.eye(4)]
    for qi, (d, a, alpha) in zip(q, DH):
        frames.append(frames[-1] @ dh_transform(qi, d, a, alpha))
    return frames


def cylinder_inertia(i):
    """Return link ``i``'s rotational inertia about its centre of mass in DH frame ``i + 1``.

    The cylinder's axis is the link's DH segment from ``o_i`` to ``o_(i+1)``, which DH frame
    ``i + 1`` sees as ``(a, d sin(alpha), d cos(alpha))`` at every joint angle.
    """
    d, a, alpha = DH[i]
    segment = np.array([a, d * np.sin(alpha), d * np.cos(alpha)])
    length = np.linalg.norm(segment)
    u = segment / length
    axial = MASS[i] * RADIUS**2 / 2
    transverse = MASS[i] * (3 * RADIUS**2 + length**2) / 12
    return transverse * (np.eye(3) - np.outer(u, u)) + axial * np.outer(u, u)


def newton_euler(q, v, vdot, gravity=GRAVITY):
    """Return the joint torques that give accelerations ``vdot`` at ``(q, v)``.

    Recursive Newton-Euler in base coordinates over the DH frames; gravity enters as an upward
    acceleration ``gravity`` of the base.
    """
    frames = dh_frames(q)
    omega, omega_dot = np.zeros(3), np.zeros(3)
    accel = np.array([0.0, 0.0, gravity])  # of the origin of the current DH frame
    links = []
    for i in range(6):
        z, o_prev = frames[i][:3, 2], frames[i][:3, 3]
        rotation, o = frames[i + 1][:3, :3], frames[i + 1][:3, 3]
        omega_dot = omega_dot + z * vdot[i] + np.cross(omega, z * v[i])
        omega = omega + z * v[i]
        r = o - o_prev  # o_prev is on joint i's axis, a point of both links
        accel = accel + np.cross(omega_dot, r) + np.cross(omega, np.cross(omega, r))
        c = o + rotation @ COM[i]
        accel_c = accel + np.cross(omega_dot, c - o) + np.cross(omega, np.cross(omega, c - o))
        inertia = rotation @ cylinder_inertia(i) @ rotation.T
        links.append((z, o_prev, o, c, accel_c, omega, omega_dot, inertia))
    tau = np.zeros(6)
    force, moment = np.zeros(3), np.zeros(3)  # on link i + 1 from link i, moment about o_i
    for i in reversed(range(6)):
        z, o_prev, o, c, accel_c, w, w_dot, inertia = links[i]
        force_in = force + MASS[i] * accel_c
        moment = (moment + np.cross(c - o_prev, force_in) + np.cross(o - c, force)
                  + inertia @ w_dot + np.cross(w, inertia @ w))
        force = force_in
        tau[i] = moment @ z
    return tau


@pytest.fixture(scope="module")
def plant():
    """The URDF through the package map, base welded to the world, continuous, finalized."""
    plant = MultibodyPlant(0.0)
    configure_parser(Parser(plant)).AddModels(url=model_url("ur5e/ur5e.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base_link"))
    plant.Finalize()
    return plant


@pytest.fixture(scope="module")
def samples():
    """Twenty random ``(q, v, vdot)``: angles and rates within the limits, vdot up to 10."""
    rng = np.random.default_rng(20250518)
    return [(rng.uniform(-np.pi, np.pi, 6), rng.uniform(-np.pi, np.pi, 6),
             rng.uniform(-10.0, 10.0, 6)) for _ in range(20)]


def joint_order(plant):
    """Return the plant's velocity index of each joint of ``JOINTS``."""
    return np.array([plant.GetJointByName(name).velocity_start() for name in JOINTS])


def set_state(plant, context, q, v):
    """Set the plant's state from joint-ordered ``q`` and ``v``."""
    order = joint_order(plant)
    q_plant, v_plant = np.zeros(6), np.zeros(6)
    q_plant[order], v_plant[order] = q, v
    plant.SetPositions(context, q_plant)
    plant.SetVelocities(context, v_plant)


def test_url_resolves_and_structure(plant):
    assert model_url("ur5e/ur5e.urdf") == "package://smclab/ur5e/ur5e.urdf"
    assert plant.num_positions() == plant.num_velocities() == 6
    assert plant.num_actuators() == 6
    actuated = [plant.get_joint_actuator(index).joint().name()
                for index in plant.GetJointActuatorIndices()]
    assert sorted(actuated) == sorted(JOINTS)
    np.testing.assert_array_equal(plant.gravity_field().gravity_vector(), [0, 0, -GRAVITY])
    context = plant.CreateDefaultContext()
    assert plant.CalcTotalMass(context) == pytest.approx(sum(MASS), rel=1e-15)
    for name in JOINTS:
        assert plant.GetJointByName(name).GetDamping(context) == 0.0


def test_centres_of_mass_lie_on_their_links():
    # Frame 2 sits at the elbow and frame 3 at wrist 1: the arm's two long links run from
    # x = 0 to x = -a, and their centres of mass lie between, the upper arm's half-way.
    for i in (1, 2):
        assert 0.0 < COM[i][0] < -DH[i][1]
    assert COM[1][0] == pytest.approx(-DH[1][1] / 2, abs=1e-15)


def test_forward_kinematics(plant, samples):
    context = plant.CreateDefaultContext()
    for q, _, _ in [(np.zeros(6), None, None)] + samples:
        set_state(plant, context, q, np.zeros(6))
        frames = dh_frames(q)
        for i, name in enumerate(LINKS):
            expected = frames[i] @ dh_transform(q[i], 0.0, 0.0, 0.0)
            pose = plant.GetFrameByName(name).CalcPoseInWorld(context).GetAsMatrix4()
            np.testing.assert_allclose(pose, expected, rtol=0, atol=1e-12)
        flange = plant.GetFrameByName("flange").CalcPoseInWorld(context).GetAsMatrix4()
        np.testing.assert_allclose(flange, frames[6], rtol=0, atol=1e-12)
        masses = np.array(MASS)
        com = sum(m * (f[:3, :3] @ c + f[:3, 3]) for m, c, f in zip(masses, COM, frames[1:]))
        np.testing.assert_allclose(plant.CalcCenterOfMassPositionInWorld(context),
                                   com / masses.sum(), rtol=0, atol=1e-12)
    # The DH zero pose stretches the arm out along -x at the shoulder's height.
    frames = dh_frames(np.zeros(6))
    np.testing.assert_allclose(frames[2][:3, 3], [-0.425, 0, 0.1625], atol=1e-15)
    np.testing.assert_allclose(frames[3][:3, 3], [-0.8172, 0, 0.1625], atol=1e-15)


def test_inverse_dynamics_with_gravity(plant, samples):
    context = plant.CreateDefaultContext()
    order = joint_order(plant)
    forces = MultibodyForces(plant)
    for q, v, vdot in samples:
        set_state(plant, context, q, v)
        forces.SetZero()
        plant.CalcForceElementsContribution(context, forces)
        vdot_plant = np.zeros(6)
        vdot_plant[order] = vdot
        tau = plant.CalcInverseDynamics(context, vdot_plant, forces)[order]
        expected = newton_euler(q, v, vdot)
        np.testing.assert_allclose(tau, expected, rtol=1e-9,
                                   atol=1e-9 * np.linalg.norm(expected))


def test_gravity_alone(plant, samples):
    context = plant.CreateDefaultContext()
    order = joint_order(plant)
    for q, _, _ in samples:
        set_state(plant, context, q, np.zeros(6))
        tau_g = plant.CalcGravityGeneralizedForces(context)[order]
        expected = -newton_euler(q, np.zeros(6), np.zeros(6))
        np.testing.assert_allclose(tau_g, expected, rtol=1e-9,
                                   atol=1e-9 * np.linalg.norm(expected))
    # Joint 1's axis is vertical: gravity never loads it.
    assert abs(newton_euler(samples[0][0], np.zeros(6), np.zeros(6))[0]) < 1e-12


def test_mass_matrix(plant, samples):
    context = plant.CreateDefaultContext()
    order = joint_order(plant)
    for q, _, _ in samples:
        set_state(plant, context, q, np.zeros(6))
        mass = plant.CalcMassMatrix(context)[np.ix_(order, order)]
        np.testing.assert_allclose(mass, mass.T, rtol=0, atol=1e-14 * np.abs(mass).max())
        assert np.linalg.eigvalsh(mass).min() > 0.0
        columns = np.column_stack([newton_euler(q, np.zeros(6), e, gravity=0.0)
                                   for e in np.eye(6)])
        np.testing.assert_allclose(np.diag(mass), np.diag(columns), rtol=1e-9)
        np.testing.assert_allclose(mass, columns, rtol=0, atol=1e-9 * np.abs(mass).max())


def test_limits(plant):
    for name, effort, position in zip(JOINTS, EFFORT, POSITION):
        joint = plant.GetJointByName(name)
        np.testing.assert_array_equal(joint.position_lower_limits(), [-position])
        np.testing.assert_array_equal(joint.position_upper_limits(), [position])
        np.testing.assert_array_equal(joint.velocity_lower_limits(), [-np.pi])
        np.testing.assert_array_equal(joint.velocity_upper_limits(), [np.pi])
        (actuator,) = [plant.get_joint_actuator(index)
                       for index in plant.GetJointActuatorIndices()
                       if plant.get_joint_actuator(index).joint().name() == name]
        assert actuator.effort_limit() == effort
