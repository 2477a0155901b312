"""TDE sliding mode (NAO paper eqs. 6-11): the estimate, the gain functions, a hand computation,
both back-ends, a short run on every robot, and bad input."""

import math
import subprocess
import sys

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.systems.controllers import TdeSlidingModeController, TdeSmcGains
from smclab.systems.controllers.registry import get_law
from smclab.systems.controllers.tde_inertia import servo_hold_inertia

PERIOD = 0.01


def fix(system, context, x, x_desired, a_desired):
    system.GetInputPort("state").FixValue(context, np.asarray(x, float))
    system.GetInputPort("desired_state").FixValue(context, np.asarray(x_desired, float))
    system.GetInputPort("desired_acceleration").FixValue(context, np.asarray(a_desired, float))


def step(system, context):
    """One forced update; returns the new held control."""
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context).copy()


# -- the estimate on a 1-DOF system with known dynamics ---------------------------------------
A0, MGL, DAMPING = 0.05, 0.3, 0.1  # A0 qdd + F(q, v) = tau, F = MGL sin q + DAMPING v


def lumped(q, v, tau, abar):
    """``H = (A0 - Abar) qdd + F`` (eq. 5) and ``qdd``, at one instant."""
    qdd = (tau - MGL * math.sin(q) - DAMPING * v) / A0
    return (A0 - abar) * qdd + MGL * math.sin(q) + DAMPING * v, qdd


def hold(q, v, tau, abar, substeps=400):
    """Integrate the 1-DOF plant over one period under the held ``tau`` (RK4); return the
    new ``(q, v)`` and the period's mean of the true ``H``."""
    h = PERIOD / substeps
    total = 0.0
    for _ in range(substeps):
        def f(q_, v_):
            return v_, lumped(q_, v_, tau, abar)[1]
        k1 = f(q, v)
        k2 = f(q + h / 2 * k1[0], v + h / 2 * k1[1])
        k3 = f(q + h / 2 * k2[0], v + h / 2 * k2[1])
        k4 = f(q + h * k3[0], v + h * k3[1])
        q_next = q + h / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
        v_next = v + h / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
        # Simpson on each substep: H is smooth inside the hold.
        mid = lumped(q + h / 2 * k2[0], v + h / 2 * k2[1], tau, abar)[0]
        total += h / 6 * (lumped(q, v, tau, abar)[0] + 4 * mid
                          + lumped(q_next, v_next, tau, abar)[0])
        q, v = q_next, v_next
    return q, v, total / PERIOD


def track_one_dof(current_acceleration, ticks=25):
    """Run the law on the 1-DOF plant; per tick, its estimate before the update, the torque
    it then held, and the true mean ``H`` over the period that torque was held."""
    gains = TdeSmcGains(abar=0.02, current_acceleration=current_acceleration)
    law = TdeSlidingModeController(1, gains, period=PERIOD)
    context = law.CreateDefaultContext()
    q, v = 0.2, 0.0
    estimates, torques, means = [], [], []
    for k in range(ticks):
        t = k * PERIOD
        fix(law, context, [q, v], [math.sin(t), math.cos(t)], [-math.sin(t)])
        estimates.append(law.estimate(np.array([v]), law.internal_state(context))[0])
        torques.append(step(law, context)[0])
        q, v, mean = hold(q, v, torques[-1], gains.abar)
        means.append(mean)
    return np.array(estimates), np.array(torques), np.array(means)


def test_estimate_is_the_lumped_dynamics_one_period_back():
    # (v(t) - v(t - delta)) / delta: the mean of the true H over the last period, to the
    # integration's round-off; the first tick has no acceleration yet, and tau(-delta) = 0.
    estimates, torques, means = track_one_dof(1.0)
    assert estimates[0] == 0.0
    np.testing.assert_allclose(estimates[1:], means[:-1], rtol=1e-9, atol=1e-10)
    assert np.ptp(means) > 0.1  # H really changes over the run


def test_eq7_pairing_lags_the_acceleration_by_one_more_period():
    # Eq. 7 as printed pairs tau(t - delta) with the acceleration tau(t - 2 delta) produced:
    # H_hat(t) = mean H over [t - 2 delta, t - delta] + tau(t - delta) - tau(t - 2 delta).
    estimates, torques, means = track_one_dof(0.0)
    assert estimates[0] == 0.0
    assert estimates[1] == pytest.approx(torques[0], abs=1e-15)  # no acceleration yet
    np.testing.assert_allclose(estimates[2:], means[:-2] + torques[1:-1] - torques[:-2],
                               rtol=1e-9, atol=1e-10)


def test_torque_entering_the_estimate_is_clamped():
    law = TdeSlidingModeController(2, period=PERIOD, effort_limits=[1.5, np.inf])
    context = law.CreateDefaultContext()
    law.set_internal_state(context, [10.0, 10.0], name="tau_delayed")
    fix(law, context, [0, 0, 0, 0], [0, 0, 0, 0], [0, 0])
    np.testing.assert_array_equal(step(law, context), [1.5, 10.0])
    np.testing.assert_array_equal(law.internal_state(context, "tau_delayed"), [1.5, 10.0])


# -- eq. 9's gain functions, and one tick by hand ---------------------------------------------
def test_reaching_gain_runs_from_one_to_one_over_d():
    law = TdeSlidingModeController(1, TdeSmcGains(d=0.01, l=1.0))
    sigma = np.array([0.0, -0.5, 3.0, 50.0, -1e3])
    _, D = law.gain_functions(sigma)
    assert D[0] == 1.0
    assert D[1] == pytest.approx(1 / (0.01 + 0.99 * math.exp(-0.5)), rel=1e-15)
    np.testing.assert_allclose(D[3:], 100.0, rtol=1e-12)
    assert np.all(np.diff(law.gain_functions(np.linspace(0, 20, 50))[1]) > 0)
    # l shapes the transition: |sigma|^l.
    _, D2 = TdeSlidingModeController(1, TdeSmcGains(d=0.1, l=2.0)).gain_functions(np.array([2.0]))
    assert D2[0] == pytest.approx(1 / (0.1 + 0.9 * math.exp(-4.0)), rel=1e-15)


def test_linear_gain_halves_at_sigma0():
    law = TdeSlidingModeController(1, TdeSmcGains(k1=20.0, sigma0=1e-4))
    K1, _ = law.gain_functions(np.array([0.0, 1e-4, -1e-4, 1.0]))
    np.testing.assert_allclose(K1[:3], [20.0, 10.0, 10.0], rtol=1e-14)
    assert K1[3] * 1.0 <= 20.0 * 1e-4  # |K1(sigma) sigma| <= K1 sigma0


def test_one_tick_against_a_hand_computation():
    gains = TdeSmcGains(beta=[7.0, 5.0], abar=[0.001, 0.01], k1=20.0, sigma0=1e-4, k2=3.0,
                        d=0.01, l=1.0)
    law = TdeSlidingModeController(2, gains, period=PERIOD, effort_limits=[3.0, 0.6])
    context = law.CreateDefaultContext()
    law.set_internal_state(context, [0.7, 0.55, 0.45, -1.2, 0.40, -1.0, 1.0, 1.0])
    x, x_desired, a_desired = [0.1, -0.3, 0.5, -1.3], [0.08, -0.2, 0.3, -1.0], [1.0, 2.0]
    fix(law, context, x, x_desired, a_desired)
    # joint 0: q~ = 0.02, dq~ = 0.2, sigma = 0.2 + 7 (0.02) = 0.34
    k1 = 20.0 * 1e-4 / (1e-4 + 0.34)
    D = 1.0 / (0.01 + 0.99 * math.exp(-0.34))
    h = 0.7 - 0.001 * (0.45 - 0.40) / PERIOD  # tau(t - delta) - Abar qdd(t - delta)
    tau0 = 0.001 * (1.0 - 7.0 * 0.2 - k1 * 0.34 - 3.0 * D) + h
    # joint 1: q~ = -0.1, dq~ = -0.3, sigma = -0.3 - 0.5 = -0.8; clamped at 0.6
    k1 = 20.0 * 1e-4 / (1e-4 + 0.8)
    D = 1.0 / (0.01 + 0.99 * math.exp(-0.8))
    h = 0.55 - 0.01 * (-1.2 + 1.0) / PERIOD
    tau1 = 0.01 * (2.0 + 5.0 * 0.3 + k1 * 0.8 + 3.0 * D) + h
    assert tau1 > 0.6
    control = step(law, context)
    np.testing.assert_allclose(control, [tau0, 0.6], rtol=1e-13)
    np.testing.assert_allclose(law.internal_state(context),
                               [tau0, 0.6, 0.5, -1.3, 0.45, -1.2, 1.0, 1.0], rtol=1e-13)


# -- both back-ends, and the registry ---------------------------------------------------------
@pytest.mark.parametrize("current", [0.0, 1.0])
def test_cpp_stepped_by_hand_agrees_with_python(current):
    gains = TdeSmcGains(beta=[7.0, 4.0, 9.0], abar=[0.002, 0.01, 0.05], l=[1.0, 0.5, 2.0],
                        current_acceleration=current)
    limits = [0.5, np.inf, 2.0]
    python = TdeSlidingModeController(3, gains, PERIOD, effort_limits=limits)
    cpp = TdeSlidingModeController.cpp(3, gains, PERIOD, effort_limits=limits)
    contexts = [s.CreateDefaultContext() for s in (python, cpp)]
    rng = np.random.default_rng(3)
    clamped = False
    for _ in range(12):
        x, x_desired, a_desired = rng.normal(size=6), rng.normal(size=6), rng.normal(size=3)
        outputs = []
        for system, context in zip((python, cpp), contexts):
            fix(system, context, x, x_desired, a_desired)
            outputs.append(step(system, context))
        np.testing.assert_allclose(outputs[1], outputs[0], rtol=1e-13, atol=1e-15)
        np.testing.assert_allclose(cpp.internal_state(contexts[1]),
                                   python.internal_state(contexts[0]), rtol=1e-13, atol=1e-15)
        clamped |= bool(np.any(np.abs(outputs[0][[0, 2]]) == [0.5, 2.0]))
    assert clamped  # the clamp was exercised on both back-ends


def test_cpp_form_holds_the_delayed_torque_once():
    # tau(t - delta) is the held control: the C++ state is the control, the two delayed
    # velocities and the two flags (no second copy of the torque to evaluate each tick).
    cpp = TdeSlidingModeController.cpp(4, period=PERIOD, effort_limits=np.full(4, 2.0))
    context = cpp.CreateDefaultContext()
    sizes = [context.get_discrete_state(i).size()
             for i in range(context.num_discrete_state_groups())]
    assert sum(sizes) == 4 + 2 * 4 + 2
    cpp.set_internal_state(context, [0.5, -0.5, 1.0, 9.0], name="tau_delayed")
    np.testing.assert_array_equal(cpp.internal_state(context, "tau_delayed"),
                                  [0.5, -0.5, 1.0, 9.0])
    fix(cpp, context, np.zeros(8), np.zeros(8), np.zeros(4))
    np.testing.assert_allclose(step(cpp, context), [0.5, -0.5, 1.0, 2.0], rtol=1e-15)


def test_nao_trajectories_agree_on_both_backends():
    results = [run("nao", "tde", duration=0.3, backend=b, progress=False)
               for b in ("python", "cpp")]
    assert [r.metadata["backend"] for r in results] == ["python", "cpp"]
    assert np.max(np.abs(results[0].q - results[1].q)) < 1e-10


def test_registered_without_a_model_and_fed_the_robots_limits():
    law = get_law("tde")
    assert law.model == "none" and law.symbolic
    loop = build_closed_loop(make_scenario("nao", "tde", duration=0.5, backend="python",
                                           gains_preset="paper"))
    nao = get_robot("nao")
    np.testing.assert_array_equal(loop.controller.effort_limits, nao.effort_limits(loop.plant))
    assert np.all(np.isfinite(loop.controller.effort_limits))
    assert loop.controller.period == 0.01
    np.testing.assert_array_equal(loop.controller.abar, 0.001)
    model = build_closed_loop(make_scenario("nao", "tde", {"abar_model": 0.5}, duration=0.5,
                                            backend="python")).controller
    bare = nao.joint_inertia(loop.plant, loop.plan, loop.terrain)
    loaded = nao.joint_inertia(loop.plant, loop.plan, loop.terrain, 0.01)
    np.testing.assert_allclose(model.abar, 0.5 * loaded, rtol=1e-14)
    assert 1e-3 < bare.min() and bare.max() < 0.03  # kg m^2: the legs, rotors included
    assert np.all(loaded > 2 * bare)  # the servo's pull over a 10 ms hold


def test_servo_hold_inertia_matches_a_simulated_hold():
    # J x'' + Kd x' + Kp x = 1 from rest, integrated finely: T / v(T) is the inertia seen.
    J, kp, kd, T = 0.004, 300.0, 1.5, 0.01
    x = v = 0.0
    h = T / 20000
    for _ in range(20000):  # semi-implicit Euler, fine enough for 1e-3
        v += h * (1.0 - kd * v - kp * x) / J
        x += h * v
    assert servo_hold_inertia([J], kp, kd, T)[0] == pytest.approx(T / v, rel=1e-3)
    assert servo_hold_inertia([J], 0.0, 0.0, T)[0] == pytest.approx(J, rel=1e-12)
    # A double root (Kd^2 = 4 J Kp) takes the limit form.
    assert servo_hold_inertia([0.01], 225.0, 3.0, T)[0] == pytest.approx(
        T / (T * math.exp(-150.0 * T) / 0.01), rel=1e-9)


def test_arm_has_no_limits_and_its_apparent_inertia_is_below_the_diagonal():
    loop = build_closed_loop(make_scenario("arm", "tde", {"abar_model": 0.5}))
    assert loop.metadata["backend"] == "cpp"
    law = loop.controller.law
    assert np.all(np.isinf(law.effort_limits))
    arm = get_robot("arm")
    context = loop.plant.CreateDefaultContext()
    M = loop.plant.CalcMassMatrix(context)  # q = 0, the arm's initial pose
    apparent = arm.joint_inertia(loop.plant, loop.plan, loop.terrain, 1e-3)
    np.testing.assert_allclose(apparent, 1 / np.diag(np.linalg.inv(M)), rtol=1e-12)
    assert np.all(apparent < np.diag(M))  # the coupled joints: M_ii overstates it
    np.testing.assert_allclose(law.abar, 0.5 * apparent, rtol=1e-14)


def test_alternative_pairing_telescopes_into_a_pd_on_the_summed_law():
    """With ``current_acceleration = 1`` the estimate telescopes: ``tau_k = tau(-delta) +
    Abar sum_{j<=k} u_j - (Abar / delta)(v_k - v_0)``, ``u_j`` eq. 11's bracket. So the law
    is a PD on the sampled error, ``Kd = Abar / delta`` and ``Kp = beta Abar / delta`` (on the
    summed error rate), plus the summed switching term: the stiffness behind the NAO report."""
    n, rng = 3, np.random.default_rng(5)
    gains = TdeSmcGains(abar=[0.004, 0.01, 0.03], current_acceleration=1.0)
    start = np.array([0.3, -0.2, 0.1])
    law = TdeSlidingModeController(n, gains, period=PERIOD, initial_torque=start)
    context = law.CreateDefaultContext()
    abar, beta = np.asarray(gains.abar), gains.beta
    total, v0 = np.zeros(n), None
    for _ in range(30):
        x, x_d, a_d = rng.normal(size=2 * n), rng.normal(size=2 * n), rng.normal(size=n)
        fix(law, context, x, x_d, a_d)
        tau = step(law, context)
        e, e_rate = x[:n] - x_d[:n], x[n:] - x_d[n:]
        sigma = e_rate + beta * e
        total += (a_d - beta * e_rate - gains.k1 * gains.sigma0 * sigma / (gains.sigma0
                  + np.abs(sigma)) - gains.k2 * np.sign(sigma) / (gains.d + (1 - gains.d)
                                                                 * np.exp(-np.abs(sigma))))
        v0 = x[n:] if v0 is None else v0
        np.testing.assert_allclose(tau, start + abar * total - abar / PERIOD * (x[n:] - v0),
                                   rtol=1e-12, atol=1e-12)


# -- the initial torque: the robot's holding torque ---------------------------------------------
def test_arm_holding_torque_is_gravity_by_hand():
    # q = 0: every link horizontal; CoMs mid-link (DESIGN section 6, Table 1).
    m, a, g = np.array([1.2, 1.5, 3.0]), np.array([0.5, 0.4, 0.3]), 9.81
    reach = np.cumsum(a) - a / 2  # each CoM's distance from joint 1
    by_hand = [g * np.sum(m[i:] * (reach[i:] - (np.cumsum(a) - a)[i])) for i in range(3)]
    loop = build_closed_loop(make_scenario("arm", "tde", duration=1.0))
    torque = get_robot("arm").holding_torque(loop.plant, loop.plan, loop.terrain)
    np.testing.assert_allclose(torque, by_hand, rtol=1e-12)  # 44.145, 19.1295, 4.4145 N m
    np.testing.assert_allclose(loop.controller.law.internal_state(
        loop.controller.law.CreateDefaultContext())[:3], torque, rtol=1e-15)


@pytest.mark.parametrize("name", ["exo", "nao"])
def test_walker_holding_torque_balances_gravity_with_the_least_joint_torque(name):
    """Some foot wrenches balance ``B tau + tau_g`` exactly, and on the exo ``tau`` is smaller
    than another static solution, the nominal model's (the least contact wrench)."""
    from pydrake.multibody.tree import JacobianWrtVariable
    robot = get_robot(name)
    loop = build_closed_loop(make_scenario(name, "tde", duration=1.0, backend="python"))
    plant, context = loop.plant, loop.plant.CreateDefaultContext()
    robot.set_initial_state(plant, context, loop.plan, loop.terrain)
    torque = robot.holding_torque(plant, loop.plan, loop.terrain)
    np.testing.assert_array_equal(loop.controller.internal_state(
        loop.controller.CreateDefaultContext())[:torque.size], torque)
    world = plant.world_frame()
    J = np.vstack([plant.CalcJacobianSpatialVelocity(
        context, JacobianWrtVariable.kV, plant.GetBodyByName(foot).body_frame(), np.zeros(3),
        world, world) for foot in robot.feet])
    B, gravity = plant.MakeActuationMatrix(), plant.CalcGravityGeneralizedForces(context)
    wrench = np.linalg.lstsq(J.T, -gravity - B @ torque, rcond=None)[0]
    residual = B @ torque + J.T @ wrench + gravity
    if name == "nao":  # the coupled RHipYawPitch has no actuator: its row is the coupler's
        residual[plant.GetJointByName("RHipYawPitch").velocity_start()] = 0.0
    assert np.abs(residual).max() < 1e-9 * np.abs(gravity).max()
    if name == "exo":
        x = plant.GetPositionsAndVelocities(context)
        other = robot.nominal_model()(x, np.zeros(torque.size), [1.0, 1.0])
        assert np.linalg.norm(torque) < np.linalg.norm(other)  # 59 against 111 N m


def test_default_period_is_the_nao_cycle_and_any_positive_period_runs():
    assert TdeSlidingModeController(11).period == 0.01
    law = TdeSlidingModeController(1, period=0.0037)
    context = law.CreateDefaultContext()
    fix(law, context, [0.0, 0.0], [0.0, 0.0], [0.0])
    assert law.period == 0.0037 and np.isfinite(step(law, context)).all()


# -- a short run on each robot ----------------------------------------------------------------
def test_arm_tracks_with_the_model_abar():
    result = run("arm", "tde", {"abar_model": 0.5, "current_acceleration": 1.0},
                 duration=1.0, progress=False)
    late = result.time > 0.5
    assert np.all(np.isfinite(result.control))
    assert np.sqrt(np.mean(result.error[late] ** 2)) < 0.1  # rad (0.037 measured), from 1 rad


def test_exo_torques_stay_inside_the_motor_limits():
    result = run("exo", "tde", duration=0.3, progress=False)
    plant = build_closed_loop(make_scenario("exo", "pd", duration=1.0)).plant
    limits = get_robot("exo").effort_limits(plant)
    assert np.all(np.abs(result.control) <= limits + 1e-12)
    assert np.all(np.isfinite(result.q))


def test_nao_runs_through_the_transformer():
    result = run("nao", "tde", duration=0.5, scenario="kicks", progress=False)
    assert result.metadata["transmission"] == "servo via torque-to-position"
    assert not result.fell and np.all(np.isfinite(result.q))


def test_kicks_at_the_plant_step_period_are_logged_at_the_nao_cycle():
    # A 1 ms law is logged at the NAO's 10 ms cycle, beside the kick's 1 ms plant-rate log.
    result = run("nao", "tde", {"abar_model": 0.5}, scenario="kicks", period=1e-3,
                 duration=0.05, progress=False)
    np.testing.assert_allclose(np.diff(result.time), 0.01)
    assert result.metadata["controller_period"] == 1e-3
    assert result.metadata["log_period"] == 0.01
    assert np.all(np.isfinite(result.q))


# -- bad input ---------------------------------------------------------------------------------
@pytest.mark.parametrize("change,culprit", [
    ({"d": 0.0}, "'d'"), ({"d": 1.0}, "'d'"), ({"d": 1.5}, "'d'"), ({"abar": 0.0}, "'abar'"),
    ({"abar": -1e-3}, "'abar'"), ({"sigma0": 0.0}, "'sigma0'"), ({"l": 0.0}, "'l'"),
    ({"l": -1.0}, "'l'"), ({"current_acceleration": 0.5}, "'current_acceleration'"),
    ({"abar_model": [0.5, 0.5]}, "'abar_model'"), ({"abar_model": -0.5}, "'abar_model'")])
def test_bad_gains_raise_naming_the_field(change, culprit):
    with pytest.raises(ValueError, match=culprit):
        TdeSmcGains(**change)


@pytest.mark.parametrize("period", [0.0, -0.01, float("nan")])
def test_bad_period_raises(period):
    with pytest.raises(ValueError, match="period"):
        TdeSlidingModeController(2, period=period)


def test_model_abar_needs_the_joint_inertia():
    with pytest.raises(ValueError, match="joint_inertia"):
        TdeSlidingModeController(2, TdeSmcGains(abar_model=0.5))
    with pytest.raises(ValueError, match="joint_inertia"):
        TdeSlidingModeController(2, TdeSmcGains(abar_model=0.5), joint_inertia=[0.1, -0.1])


@pytest.mark.parametrize("gain,culprit", [("d=1.2", "'d'"), ("abar=0", "'abar'"),
                                          ("sigma0=-1", "'sigma0'"), ("l=0", "'l'")])
def test_cli_bad_gain_exits_2_with_one_line(gain, culprit, tmp_path):
    process = subprocess.run(
        [sys.executable, "-m", "smclab.experiments.cli", "run", "nao", "--controller", "tde",
         "--gain", gain, "--out", str(tmp_path / "x")], capture_output=True, text=True,
        timeout=120)
    assert process.returncode == 2
    lines = process.stderr.strip().splitlines()
    assert len(lines) == 1 and culprit in lines[0]
    assert not (tmp_path / "x").exists()
