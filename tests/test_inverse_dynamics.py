"""NominalModel: fixed base against Drake's inverse dynamics; stance-constrained against the
exact constrained dynamics of the floating plant (Gauss's principle) and against a fixed-base
variant of exo7 built with its stance foot welded to the world."""

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import MultibodyForces

from smclab.diagrams import get_robot
from smclab.diagrams.robots.exo import FEET, SOLE_OFFSET
from smclab.models.plants import make_arm_plant, make_exo_plant, make_nao_plant
from smclab.systems.inverse_dynamics import NominalModel


def test_fixed_base_matches_calc_inverse_dynamics():
    plant = make_arm_plant(0.0)
    model = NominalModel(plant)
    context = plant.CreateDefaultContext()
    rng = np.random.default_rng(7)
    for _ in range(20):
        x, a = rng.normal(0, 1.5, 6), rng.normal(0, 3, 3)
        plant.SetPositionsAndVelocities(context, x)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(context, forces)  # gravity
        expected = plant.CalcInverseDynamics(context, a, forces)
        np.testing.assert_allclose(model(x, a), expected, rtol=1e-12, atol=1e-10)


def test_fixed_base_requires_actuated_velocities():
    with pytest.raises(ValueError, match="actuated"):
        NominalModel(make_exo_plant(0.0, ground=False))


def stance_state(plant, model, rng, foot):
    """A random state with the stance foot's sole frame at rest."""
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.8, 0.9), rng.uniform(-0.2, 0.2)],
                        rng.uniform(-0.4, 0.6, 6)])
    q[[4, 7]] = np.abs(q[[4, 7]])  # knees flexed
    v = rng.normal(0, 1, 9)
    model.set_state(np.concatenate([q, v]))
    stance = [k == foot for k in range(2)]
    J, _ = model.constraint(stance)
    v[:3] = np.linalg.lstsq(J[:, :3], -J[:, 3:] @ v[3:], rcond=None)[0]
    return np.concatenate([q, v]), stance


@pytest.mark.parametrize("foot", [0, 1])
def test_constrained_model_gives_desired_accelerations_with_foot_pinned(foot):
    model = get_robot("exo").nominal_model()
    plant, ctx = model.plant, model.context
    rng = np.random.default_rng(8 + foot)
    B = plant.MakeActuationMatrix()
    for _ in range(10):
        x, stance = stance_state(plant, model, rng, foot)
        a_star = rng.normal(0, 3, 6)
        tau = model(x, a_star, stance)
        # Exact dynamics of the plant with the foot pinned (Gauss's principle).
        model.set_state(x)
        J, bias = model.constraint(stance)
        np.testing.assert_allclose(J @ x[9:], 0.0, atol=1e-12)
        M = plant.CalcMassMatrix(ctx)
        h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx)
        free = np.linalg.solve(M, B @ tau - h)
        Minv_Jt = np.linalg.solve(M, J.T)
        lam = np.linalg.lstsq(J @ Minv_Jt, -bias - J @ free, rcond=None)[0]
        vdot = free + Minv_Jt @ lam
        np.testing.assert_allclose(vdot[3:], a_star, atol=1e-8)
        np.testing.assert_allclose(J @ vdot + bias, 0.0, atol=1e-8)



def pinned_plant(floating, X_WF):
    """Fixed-base variant of exo7 standing on its left foot: the same bodies and inertias, the
    left leg's joints reversed (foot -> shank -> thigh -> torso), the foot welded at ``X_WF``.

    A reversed revolute joint keeps its angle when its axis is flipped. Joint order: left
    ankle, knee, hip, then right hip, knee, ankle.
    """
    from pydrake.math import RigidTransform
    from pydrake.multibody.tree import FixedOffsetFrame, RevoluteJoint

    plant = MultibodyPlant(0.0)
    ctx = floating.CreateDefaultContext()
    names = ["torso"] + [f"{s}_{b}" for s in ("left", "right") for b in ("thigh", "shank", "foot")]
    bodies = {n: plant.AddRigidBody(n, floating.GetBodyByName(n).CalcSpatialInertiaInBodyFrame(
        ctx)) for n in names}
    plant.WeldFrames(plant.world_frame(), bodies["left_foot"].body_frame(), X_WF)

    def joint(name, parent, p_parent, child, p_child, axis):
        frames = []
        for body, p in ((parent, p_parent), (child, p_child)):
            frames.append(plant.AddFrame(FixedOffsetFrame(f"{name}_{body}", bodies[body]
                                                          .body_frame(), RigidTransform(p))))
        j = plant.AddJoint(RevoluteJoint(name, frames[0], frames[1], axis))
        plant.AddJointActuator(name, j)

    joint("left_ankle", "left_foot", [0, 0, 0], "left_shank", [0, 0, -0.4305], [0, 1, 0])
    joint("left_knee", "left_shank", [0, 0, 0], "left_thigh", [0, 0, -0.42875], [0, -1, 0])
    joint("left_hip", "left_thigh", [0, 0, 0], "torso", [0, 0.09, 0], [0, 1, 0])
    joint("right_hip", "torso", [0, -0.09, 0], "right_thigh", [0, 0, 0], [0, -1, 0])
    joint("right_knee", "right_thigh", [0, 0, -0.42875], "right_shank", [0, 0, 0], [0, 1, 0])
    joint("right_ankle", "right_shank", [0, 0, -0.4305], "right_foot", [0, 0, 0], [0, -1, 0])
    plant.Finalize()
    return plant


def test_constrained_model_drives_a_fixed_base_plant_pinned_at_the_foot():
    """``tau_hat`` of the floating model, fed to the foot-pinned fixed-base plant, produces
    exactly the desired joint accelerations, and equals that plant's inverse dynamics."""
    from pydrake.math import RigidTransform

    model = get_robot("exo").nominal_model()
    floating = model.plant
    X_WF = RigidTransform([0.3, 0.0, 0.06825])
    plant = pinned_plant(floating, X_WF)
    ctx = plant.CreateDefaultContext()
    order = [2, 1, 0, 3, 4, 5]  # pinned-plant joint k is exo actuator order[k]
    rng = np.random.default_rng(12)
    torso = plant.GetBodyByName("torso")
    for _ in range(10):
        q_j = np.array([rng.uniform(-0.3, 0.6), rng.uniform(0.1, 1.0), rng.uniform(-0.4, 0.4),
                        rng.uniform(-0.3, 0.6), rng.uniform(0.1, 1.0), rng.uniform(-0.4, 0.4)])
        v_j, a_star = rng.normal(0, 1, 6), rng.normal(0, 3, 6)
        plant.SetPositions(ctx, q_j[order])
        plant.SetVelocities(ctx, v_j[order])
        X_WT = plant.EvalBodyPoseInWorld(ctx, torso)
        V_WT = plant.EvalBodySpatialVelocityInWorld(ctx, torso)
        R = X_WT.rotation().matrix()
        base_q = [X_WT.translation()[0], X_WT.translation()[2], np.arctan2(R[0, 2], R[0, 0])]
        base_v = [V_WT.translational()[0], V_WT.translational()[2], V_WT.rotational()[1]]
        x = np.concatenate([base_q, q_j, base_v, v_j])
        tau = model(x, a_star, [True, False])
        # Forward dynamics of the pinned plant under tau.
        M = plant.CalcMassMatrix(ctx)
        rhs = tau[order] + plant.CalcGravityGeneralizedForces(ctx) - plant.CalcBiasTerm(ctx)
        np.testing.assert_allclose(np.linalg.solve(M, rhs), a_star[order], atol=1e-8)
        forces = MultibodyForces(plant)
        plant.CalcForceElementsContribution(ctx, forces)
        np.testing.assert_allclose(plant.CalcInverseDynamics(ctx, a_star[order], forces),
                                   tau[order], rtol=1e-9, atol=1e-8)


# --- Speed-up check: the optimised solve against the straightforward one ---------------------

def reference_solve(model, plant_state, a_star, stance):
    """The stance-constrained solve written plainly (as NominalModel had it before it was
    optimised): mass matrix, all six rows per stance foot, least squares by ``lstsq``."""
    plant, ctx = model.plant, model.context
    plant.SetPositionsAndVelocities(ctx, plant_state)
    B = plant.MakeActuationMatrix()
    j = np.array([int(np.flatnonzero(B[:, k])[0]) for k in range(B.shape[1])])
    u = np.setdiff1d(np.arange(plant.num_velocities()), j)
    M = plant.CalcMassMatrix(ctx)
    h = plant.CalcBiasTerm(ctx) - plant.CalcGravityGeneralizedForces(ctx)
    vdot = np.zeros(plant.num_velocities())
    vdot[j] = a_star
    J, bias = model.constraint(np.asarray(stance) > 0.5)
    if J.shape[0] == 0:
        vdot[u] = -np.linalg.solve(M[np.ix_(u, u)], M[np.ix_(u, j)] @ a_star + h[u])
        wrenches = np.zeros(0)
    else:
        vdot[u] = np.linalg.lstsq(J[:, u], -bias - J[:, j] @ a_star, rcond=None)[0]
        wrenches = np.linalg.lstsq(J[:, u].T, M[u] @ vdot + h[u], rcond=None)[0]
    generalized = M @ vdot + h - (J.T @ wrenches if J.shape[0] else 0.0)
    return generalized[j], vdot, wrenches


def random_walker_state(rng, nq, nv):
    q = np.concatenate([[rng.uniform(-1, 1), rng.uniform(0.7, 1.0), rng.uniform(-0.3, 0.3)],
                        rng.uniform(-0.6, 0.8, nq - 3)])
    return np.concatenate([q, rng.normal(0, 1.5, nv)])


@pytest.mark.parametrize("planar", [None, False])
def test_optimised_solve_equals_the_reference(planar):
    """Random states, accelerations and stance patterns (flight, either foot, both): tau,
    vdot and the wrenches agree to 1e-9 with the reference, planar rows or all six."""
    model = get_robot("exo").nominal_model()
    if planar is not None:
        model = NominalModel(model.plant, contacts=[(f, SOLE_OFFSET) for f in FEET],
                             planar=planar)
    assert model.planar == (planar is None)  # the exo is detected as planar
    rng = np.random.default_rng(21)
    patterns = [[0, 0], [1, 0], [0, 1], [1, 1]]
    for k in range(80):
        x = random_walker_state(rng, 9, 9)
        a_star = rng.normal(0, 5, 6)
        stance = np.array(patterns[k % 4], float) * rng.uniform(0.6, 1.0)  # > 0.5 = on
        expected = reference_solve(model, x, a_star, stance)
        got = model.solve(x, a_star, stance)
        for name, e, g in zip(("tau", "vdot", "wrenches"), expected, got):
            np.testing.assert_allclose(g, e, rtol=0, atol=1e-9, err_msg=name)
        np.testing.assert_allclose(model(x, a_star, stance), expected[0], rtol=0, atol=1e-9)
        np.testing.assert_allclose(model(x, a_star, list(stance)), expected[0], rtol=0,
                                   atol=1e-9)


def test_optimised_solve_equals_the_reference_in_3d():
    """A 3-D floating base (the NAO, whose coupled hip adds a seventh unactuated velocity):
    not planar, so the general pseudo-inverse path; same results as the reference."""

    plant = make_nao_plant()
    model = NominalModel(plant, contacts=[("l_ankle", [0.02, 0.0, -0.045]),
                                          ("r_ankle", [0.02, 0.0, -0.045])])
    assert not model.planar
    rng = np.random.default_rng(22)
    nq, nv = plant.num_positions(), plant.num_velocities()
    for k in range(12):
        q = plant.GetDefaultPositions() + rng.normal(0, 0.2, nq)
        q[:4] /= np.linalg.norm(q[:4])
        x = np.concatenate([q, rng.normal(0, 1, nv)])
        a_star = rng.normal(0, 3, model.num_actuators)
        stance = [[0, 0], [1, 0], [0, 1], [1, 1]][k % 4]
        for name, e, g in zip(("tau", "vdot", "wrenches"),
                              reference_solve(model, x, a_star, stance),
                              model.solve(x, a_star, stance)):
            np.testing.assert_allclose(g, e, rtol=0, atol=1e-9, err_msg=name)


def _rolling_constraint(plant, context, foot, centre, radius):
    """``g(q) = [x_c - r pitch, z_c]`` of a sphere rolling on ``z = 0`` (constant while it
    rolls), from the foot's pose alone."""
    X = plant.EvalBodyPoseInWorld(context, plant.GetBodyByName(foot))
    R = X.rotation().matrix()
    c = X @ np.asarray(centre, float)
    return np.array([c[0] - radius * np.arctan2(R[0, 2], R[0, 0]), c[2]])


@pytest.mark.parametrize("stance", [[2, 0], [0, 3]])
def test_edge_contact_against_finite_differences_and_forward_dynamics(stance):
    """A foot alone on its toe (heel) edge: the constraint rows by finite differences of the
    foot's pose, the forward dynamics under the model's torques solved as one KKT system, give
    back ``a*``; the pitch is free, so the contact passes no moment (the rows are the force)."""
    from smclab.diagrams.robots.exo import HEEL_CENTRE, SPHERE_RADIUS, TOE_CENTRE

    model = get_robot("exo").nominal_model()
    plant, context = model.plant, model.plant.CreateDefaultContext()
    k = int(np.flatnonzero(stance)[0])
    foot = ("left_foot", "right_foot")[k]
    centre = TOE_CENTRE if stance[k] == 2 else HEEL_CENTRE
    rng = np.random.default_rng(7 + stance[k])
    B = plant.MakeActuationMatrix()
    for _ in range(3):
        q = np.concatenate([[0.1, 0.9, rng.uniform(-0.2, 0.2)], rng.uniform(-0.3, 0.6, 6)])
        v, a_star = rng.normal(0, 1, 9), rng.normal(0, 3, 6)
        tau, vdot, wrenches = model.solve(np.concatenate([q, v]), a_star, np.array(stance, float))

        def g(qq):
            plant.SetPositions(context, qq)
            return _rolling_constraint(plant, context, foot, centre, SPHERE_RADIUS)

        eps = 1e-5
        J = np.column_stack([(g(q + eps * e) - g(q - eps * e)) / (2 * eps) for e in np.eye(9)])
        bias = (g(q + 1e-4 * v) - 2 * g(q) + g(q - 1e-4 * v)) / 1e-8  # Jdot v (q' = v)
        plant.SetPositionsAndVelocities(context, np.concatenate([q, v]))
        M = plant.CalcMassMatrix(context)
        h = plant.CalcBiasTerm(context) - plant.CalcGravityGeneralizedForces(context)
        K = np.block([[M, -J.T], [J, np.zeros((2, 2))]])
        solution = np.linalg.solve(K, np.concatenate([B @ tau - h, -bias]))
        np.testing.assert_allclose(solution[3:9], a_star, atol=1e-5)
        np.testing.assert_allclose(vdot, solution[:9], atol=1e-5)
        # The model's wrench is that force (x, z), with no moment, at the sphere's ground point.
        np.testing.assert_allclose(wrenches[[3, 5]], solution[9:], rtol=1e-5, atol=1e-3)
        np.testing.assert_array_equal(wrenches[[0, 1, 2, 4]], 0.0)


def test_edge_codes_are_checked():
    from smclab.systems.foot_contact import FootContact, stance_code

    with pytest.raises(ValueError, match="stance entry"):
        stance_code(4.0)
    with pytest.raises(ValueError, match="radius"):
        FootContact("left_foot", [0, 0, 0], radius=-1.0)
    with pytest.raises(ValueError, match="'toe'"):
        FootContact("left_foot", [0, 0, 0], toe=[0, 0])
    model = NominalModel(make_exo_plant(0.0, ground=False),
                         contacts=[("left_foot", [0.078, 0, -0.06825])])
    with pytest.raises(ValueError, match="no such edge"):
        model(np.concatenate([model.plant.GetPositions(model.context), np.zeros(9)]),
              np.zeros(6), np.array([2.0]))
