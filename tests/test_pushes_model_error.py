"""Pushes, centre-of-mass model error and joint damping (scenario fields), each against a hand
computation with every other perturbation off."""

import math

import numpy as np
import pytest

from smclab.diagrams.closed_loop import build_closed_loop
from smclab.diagrams.model_error import shift_centres_of_mass
from smclab.diagrams.robots import get_robot
from smclab.diagrams.robots.disturbances import push_draws
from smclab.diagrams.scenario import Pushes, make_scenario
from smclab.diagrams.scenario_files import scenario_from_text

LENGTHS = np.array([0.5, 0.4, 0.3])  # the arm's links (models/arm/arm.urdf)
MASSES = np.array([1.2, 1.5, 3.0])
COMS = np.array([0.25, 0.2, 0.15])  # mid-link, along each link's x axis


def _arm_jacobian(q):
    """The arm's tip Jacobian (3 x 3, world x, y, z rows): joint axes -y, so link i points
    along (cos phi_i, 0, sin phi_i) with phi_i = q_1 + ... + q_i."""
    phi = np.cumsum(q)
    J = np.zeros((3, 3))
    for j in range(3):
        J[0, j] = -np.sum(LENGTHS[j:] * np.sin(phi[j:]))
        J[2, j] = np.sum(LENGTHS[j:] * np.cos(phi[j:]))
    return J


def _step_mean(impulse, duration, s, h):
    """The half-sine pulse's mean over [s, s + h) (s from the push's start)."""
    def cumulative(u):
        u = min(max(u, 0.0), duration)
        return 0.5 * impulse * (1.0 - math.cos(math.pi * u / duration))
    return (cumulative(s + h) - cumulative(s)) / h


def _arm_push_loop(pushes, disturbance=None):
    return build_closed_loop(make_scenario("arm", "pd", disturbance=disturbance,
                                           pushes=pushes, duration=3.0))


def test_push_draws_are_seeded_in_window_and_normal_to_the_plane():
    pushes = Pushes(count=5, start=0.5, end=2.5, normal=[0.0, 1.0, 0.0])
    times, directions = push_draws(pushes, seed=3)
    again, _ = push_draws(pushes, seed=3)
    other, _ = push_draws(pushes, seed=4)
    assert times == again and times != other
    assert times == sorted(times) and all(0.5 <= t <= 2.5 for t in times)
    for d in directions:
        assert abs(np.linalg.norm(d) - 1.0) < 1e-12 and abs(d[1]) < 1e-12


def test_arm_push_is_the_tip_force_through_the_jacobian_transpose():
    pushes = Pushes(count=1, impulse=2.0, duration=0.05, start=1.0, end=1.0,
                    point=[0.3, 0.0, 0.0], normal=[0.0, 1.0, 0.0])
    loop = _arm_push_loop(pushes)
    (time,), (direction,) = push_draws(pushes, loop.scenario.seed)
    system = loop.diagram.GetSubsystemByName("pushes")
    context = loop.initial_context()
    q = np.array([0.3, -0.7, 1.1])
    loop.plant.SetPositions(loop.plant.GetMyMutableContextFromRoot(context), q)
    h = loop.plant.time_step()
    k = round((time + 0.02) / h)  # a plant step inside the pulse
    context.SetTime(k * h)
    sub = system.GetMyContextFromRoot(context)
    force = _step_mean(2.0, 0.05, k * h - time, h) * direction
    np.testing.assert_allclose(system.GetOutputPort("force").Eval(sub), force, atol=1e-9)
    np.testing.assert_allclose(system.GetOutputPort("generalized_force").Eval(sub),
                               _arm_jacobian(q).T @ force, atol=1e-9)
    # The plant receives it: the push is the only generalized force (no disturbance).
    plant_context = loop.plant.GetMyContextFromRoot(context)
    np.testing.assert_allclose(
        loop.plant.get_applied_generalized_force_input_port().Eval(plant_context),
        _arm_jacobian(q).T @ force, atol=1e-9)
    # Summed over the plant's steps, the world force is the impulse along the direction.
    total = np.zeros(3)
    for step in range(int((time - 0.01) / h), int((time + 0.07) / h)):
        context.SetTime(step * h)
        total += system.GetOutputPort("force").Eval(sub) * h
    np.testing.assert_allclose(total, 2.0 * direction, atol=1e-9)


def test_push_adds_to_the_joint_torque_disturbance():
    pushes = Pushes(count=1, impulse=1.0, duration=0.05, start=1.0, end=1.0,
                    point=[0.3, 0.0, 0.0], normal=[0.0, 1.0, 0.0])
    loop = _arm_push_loop(pushes, disturbance="default")
    context = loop.initial_context()
    context.SetTime(1.02)
    plant_context = loop.plant.GetMyContextFromRoot(context)
    push = loop.diagram.GetSubsystemByName("pushes")
    disturbance = loop.diagram.GetSubsystemByName("disturbance_force")  # -tau_d
    expected = (push.GetOutputPort("generalized_force").Eval(push.GetMyContextFromRoot(context))
                + disturbance.get_output_port(0).Eval(
                    disturbance.GetMyContextFromRoot(context)))
    assert np.linalg.norm(push.GetOutputPort("force").Eval(
        push.GetMyContextFromRoot(context))) > 1.0
    np.testing.assert_allclose(
        loop.plant.get_applied_generalized_force_input_port().Eval(plant_context), expected,
        atol=1e-12)


def test_exo_push_on_the_torso_moves_the_base_joints_only():
    pushes = Pushes(count=1, impulse=10.0, duration=0.1, start=1.0, end=1.0,
                    normal=[0.0, 1.0, 0.0])
    loop = build_closed_loop(make_scenario("exo", "pd", pushes=pushes, duration=2.0))
    (time,), (direction,) = push_draws(pushes, loop.scenario.seed)
    system = loop.diagram.GetSubsystemByName("pushes")
    context = loop.initial_context()
    context.SetTime(time + 0.05)
    sub = system.GetMyContextFromRoot(context)
    force = system.GetOutputPort("force").Eval(sub)
    np.testing.assert_allclose(force, _step_mean(10.0, 0.1, 0.05, 0.001) * direction,
                               atol=1e-9)
    tau = system.GetOutputPort("generalized_force").Eval(sub)
    plant = loop.plant
    x = plant.GetJointByName("base_x").velocity_start()
    z = plant.GetJointByName("base_z").velocity_start()
    legs = [i for i in range(plant.num_velocities())
            if i not in (x, z, plant.GetJointByName("base_pitch").velocity_start())]
    assert tau[x] == pytest.approx(force[0], abs=1e-9)
    assert tau[z] == pytest.approx(force[2], abs=1e-9)
    np.testing.assert_allclose(tau[legs], 0.0, atol=1e-12)


def test_model_com_shift_gravity_torque_matches_the_hand_formula():
    shift = np.array([0.03, 0.0, -0.02])
    model = shift_centres_of_mass(get_robot("arm").nominal_model(), list(shift))
    q = np.array([0.4, -0.9, 1.3])
    model.plant.SetPositions(model.context, q)
    phi = np.cumsum(q)
    # z of link i's CoM: the links before it, then (c_i + dx) along its x axis
    # (cos, 0, sin phi_i) and dz along its z axis (-sin, 0, cos phi_i); tau_g = -dV/dq.
    tau = np.zeros(3)
    for j in range(3):
        for i in range(j, 3):
            dz = sum(LENGTHS[k] * math.cos(phi[k]) for k in range(j, i))
            dz += (COMS[i] + shift[0]) * math.cos(phi[i]) - shift[2] * math.sin(phi[i])
            tau[j] -= MASSES[i] * 9.81 * dz
    np.testing.assert_allclose(model.plant.CalcGravityGeneralizedForces(model.context), tau,
                               rtol=1e-12, atol=1e-12)
    assert not model.default_parameters
    unshifted = get_robot("arm").nominal_model()
    unshifted.plant.SetPositions(unshifted.context, q)
    np.testing.assert_allclose(  # the mass matrix about each CoM is kept: only M changes by
        model.plant.CalcMassMatrix(model.context)[2, 2]  # the parallel-axis term of link 3
        - unshifted.plant.CalcMassMatrix(unshifted.context)[2, 2],
        MASSES[2] * ((COMS[2] + shift[0]) ** 2 + shift[2] ** 2 - COMS[2] ** 2), rtol=1e-12)


def test_model_com_shift_reaches_the_law_and_not_the_plant():
    shifted = build_closed_loop(make_scenario("arm", "smc", disturbance=None,
                                              model_com_shift=[0.05, 0.0, 0.0]))
    assert shifted.scenario.backend == "python"  # the C++ feed-forward reads defaults
    exact = build_closed_loop(make_scenario("arm", "smc", disturbance=None, backend="python"))
    q = np.array([0.4, -0.9, 1.3])
    outputs, gravity = [], []
    for loop in (shifted, exact):
        context = loop.initial_context()
        plant_context = loop.plant.GetMyMutableContextFromRoot(context)
        loop.plant.SetPositions(plant_context, q)
        gravity.append(loop.plant.CalcGravityGeneralizedForces(plant_context))
        controller_context = loop.controller.GetMyMutableContextFromRoot(context)
        events = loop.controller.AllocateDiscreteVariables()
        loop.controller.CalcForcedDiscreteVariableUpdate(controller_context, events)
        outputs.append(events.get_vector(0).CopyToVector()[:3])
    np.testing.assert_array_equal(gravity[0], gravity[1])  # the plant is unchanged
    # The law's model has another gravity torque at q, and the law's next command differs.
    model = shift_centres_of_mass(get_robot("arm").nominal_model(), [0.05, 0.0, 0.0])
    model.plant.SetPositions(model.context, q)
    plain = get_robot("arm").nominal_model()
    plain.plant.SetPositions(plain.context, q)
    delta_g = (model.plant.CalcGravityGeneralizedForces(model.context)
               - plain.plant.CalcGravityGeneralizedForces(plain.context))
    assert np.max(np.abs(delta_g)) > 0.5
    assert np.max(np.abs(outputs[0] - outputs[1])) > 0.1


def test_joint_damping_adds_minus_d_v_to_the_plant_dynamics():
    fields = {"disturbance": None, "plant_time_step": 0.0, "duration": 1.0}
    damped = build_closed_loop(make_scenario("arm", "pd", joint_damping=[0.5, 0.3, 0.2],
                                             **fields))
    plain = build_closed_loop(make_scenario("arm", "pd", **fields))
    v = np.array([0.7, -1.2, 2.0])
    derivatives = []
    for loop in (damped, plain):
        context = loop.initial_context()
        plant_context = loop.plant.GetMyMutableContextFromRoot(context)
        loop.plant.SetVelocities(plant_context, v)
        derivatives.append(loop.plant.EvalTimeDerivatives(plant_context).CopyToVector()[3:])
        mass = loop.plant.CalcMassMatrix(plant_context)
    np.testing.assert_allclose(mass @ (derivatives[0] - derivatives[1]),
                               -np.array([0.5, 0.3, 0.2]) * v, atol=1e-10)


@pytest.mark.parametrize("text,culprit", [
    ("pushes: {count: 0}", "pushes.count"),
    ("pushes: {impulse: -1.0}", "pushes.impulse"),
    ("pushes: {start: 2.0, end: 1.0}", "pushes.start"),
    ("pushes: {normal: [0, 0, 0]}", "pushes.normal"),
    ("pushes: {body: nope}", "pushes.body"),
    ("model_com_shift: [0.1]", "model_com_shift"),
    ("joint_damping: [-1.0]", "joint_damping"),
    ("joint_damping: [1.0, 2.0]", "joint_damping"),
])
def test_bad_push_and_model_error_fields_raise_naming_them(text, culprit):
    with pytest.raises(ValueError, match=culprit):
        build_closed_loop(scenario_from_text(text)).initial_context()


def test_plant_mass_error_scales_the_plant_and_not_the_law_data():
    fields = {"disturbance": None, "backend": "python"}
    heavy = build_closed_loop(make_scenario("arm", "tde", plant_mass_error=0.5, **fields))
    exact = build_closed_loop(make_scenario("arm", "tde", **fields))
    q = np.array([0.2, 0.5, -0.4])
    gravity, mass = [], []
    for loop in (heavy, exact):
        context = loop.initial_context()
        plant_context = loop.plant.GetMyMutableContextFromRoot(context)
        loop.plant.SetPositions(plant_context, q)
        gravity.append(loop.plant.CalcGravityGeneralizedForces(plant_context))
        mass.append(loop.plant.CalcMassMatrix(plant_context))
    np.testing.assert_allclose(gravity[0], 1.5 * gravity[1], rtol=1e-12)
    np.testing.assert_allclose(mass[0], 1.5 * mass[1], rtol=1e-12)
    # TDE's Abar comes from the robot's joint inertias, which keep the description's masses.
    np.testing.assert_array_equal(heavy.controller._abar, exact.controller._abar)


def test_nao_pushes_are_the_summed_forces_on_its_floating_torso():
    pushes = Pushes(count=2, impulse=0.5, duration=0.05, start=1.0, end=1.02)
    loop = build_closed_loop(make_scenario("nao", "pd", scenario="straight", pushes=pushes,
                                           duration=2.0))
    times, directions = push_draws(pushes, loop.scenario.seed)
    system = loop.diagram.GetSubsystemByName("pushes")
    context = loop.initial_context()
    h = loop.plant.time_step()
    k = round((times[1] + 0.01) / h)  # inside both pulses
    context.SetTime(k * h)
    sub = system.GetMyContextFromRoot(context)
    force = sum(_step_mean(0.5, 0.05, k * h - t, h) * d
                for t, d in zip(times, directions, strict=True))
    np.testing.assert_allclose(system.GetOutputPort("force").Eval(sub), force, atol=1e-9)
    torso = loop.plant.GetBodyByName("torso")
    v0 = torso.floating_velocities_start_in_v()
    tau = system.GetOutputPort("generalized_force").Eval(sub)
    np.testing.assert_allclose(tau[v0 + 3:v0 + 6], force, atol=1e-9)  # at the torso's origin
    np.testing.assert_allclose(tau[v0:v0 + 3], 0.0, atol=1e-9)
    assert np.count_nonzero(tau) <= 3


def test_the_exo_c_plus_plus_feed_forward_reads_the_shifted_model():
    from smclab.diagrams.simulate import run

    fields = {"duration": 0.05, "disturbance": None}
    exact = run("exo", "smc", **fields)
    shifted = run("exo", "smc", model_com_shift=[0.02, 0.0, 0.0], **fields)
    assert exact.metadata["backend"] == shifted.metadata["backend"] == "cpp"
    assert np.abs(exact.control - shifted.control).max() > 1.0  # N m
