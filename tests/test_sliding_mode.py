"""Boundary-layer SMC (exo paper eq. 2): outputs by hand, the layer, bad gains, back-ends."""

import numpy as np
import pytest
from test_controllers_arm import fixed_context, update

from smclab.diagrams import get_robot, run
from smclab.experiments.cli import main
from smclab.systems.controllers.sliding_mode import SlidingModeController, SlidingModeGains


def smc_output(gains, x, x_desired, n=1):
    system = SlidingModeController(n, gains)
    return update(system, fixed_context(system, x, x_desired))


def test_output_by_hand_without_a_model():
    gains = SlidingModeGains(lam=[2.0, 3.0, 1.0], k=[10.0, 4.0, 6.0], phi=[0.5, 0.0, 2.0])
    # e = q - q_d = (0.1, -0.2, 0.3), de = v - v_d = (0.05, 0.4, -0.1)
    x = np.array([0.1, -0.2, 0.5, 0.05, 0.4, 0.0])
    x_desired = np.array([0.0, 0.0, 0.2, 0.0, 0.0, 0.1])
    # S = de + lam e = (0.25, -0.2, 0.2): joint 1 inside its layer, joint 2 the pure sgn,
    # joint 3 inside its layer.
    expected = [-10.0 * 0.25 / 0.5, -4.0 * -1.0, -6.0 * 0.2 / 2.0]
    np.testing.assert_allclose(smc_output(gains, x, x_desired, 3), expected, rtol=1e-12)


@pytest.mark.parametrize("s,expected", [
    (0.5, -8.0), (0.5 * (1 + 1e-9), -8.0), (0.75, -8.0), (-0.5, 8.0), (-3.0, 8.0),
    (0.25, -4.0), (0.5 * (1 - 1e-6), -8.0 * (1 - 1e-6)),
])
def test_boundary_layer_saturates_at_phi(s, expected):
    gains = SlidingModeGains(lam=1.0, k=8.0, phi=0.5)
    # S = de/dt + lam e with e = 0: S is the velocity error.
    u = smc_output(gains, [0.0, s], [0.0, 0.0])
    np.testing.assert_allclose(u, [expected], rtol=1e-12)


def test_phi_zero_is_the_sign_law():
    gains = SlidingModeGains(lam=1.0, k=8.0, phi=0.0)
    for s, expected in ((1e-9, -8.0), (-2.0, 8.0), (0.0, 0.0)):
        assert smc_output(gains, [0.0, s], [0.0, 0.0])[0] == expected


@pytest.mark.parametrize("nu", [1.0, 0.0])
def test_output_with_the_arm_model_is_tau_hat_minus_the_switching_term(nu):
    model = get_robot("arm").nominal_model()
    gains = SlidingModeGains(lam=4.0, k=5.0, phi=1.0, model_damping=nu)
    system = SlidingModeController(3, gains, model=model)
    q, v = np.array([0.3, -0.4, 0.9]), np.array([0.5, -1.0, 0.2])
    q_d, v_d, a_d = np.array([0.2, -0.3, 1.0]), np.array([0.4, -0.8, 0.0]), np.array([1.0, 2.0,
                                                                                      -3.0])
    context = fixed_context(system, np.concatenate([q, v]), np.concatenate([q_d, v_d]))
    system.GetInputPort("desired_acceleration").FixValue(context, a_d)
    system.GetInputPort("plant_state").FixValue(context, np.concatenate([q, v]))
    u = update(system, context)
    s = (v - v_d) + 4.0 * (q - q_d)
    # tau_hat by Drake's M, C v, tau_g (a second computation of the same inverse dynamics).
    plant = model.plant
    ctx = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(ctx, np.concatenate([q, v]))
    a_star = a_d - nu * 4.0 * (v - v_d)  # nu = 1: eq. 2 as printed; 0: the model at a_d
    tau_hat = (plant.CalcMassMatrix(ctx) @ a_star + plant.CalcBiasTerm(ctx)
               - plant.CalcGravityGeneralizedForces(ctx))
    np.testing.assert_allclose(u, tau_hat - 5.0 * np.clip(s / 1.0, -1, 1), rtol=1e-10,
                               atol=1e-10)


@pytest.mark.parametrize("field,value", [("phi", -0.1), ("lam", 0.0), ("k", np.nan),
                                         ("model_damping", 1.5)])
def test_bad_gains_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        SlidingModeGains(**{field: value})


def test_cli_bad_phi_exits_2_with_one_line(capsys):
    assert main(["run", "exo", "--controller", "smc", "--gain", "phi=-1", "--quiet"]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and "phi" in lines[0]


def test_backends_agree_on_a_sequence_of_inputs():
    gains = SlidingModeGains(lam=[2.0, 5.0], k=[3.0, 7.0], phi=[0.3, 0.0])
    python = SlidingModeController(2, gains)
    cpp = SlidingModeController.cpp(2, gains)
    contexts = [s.CreateDefaultContext() for s in (python, cpp)]
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, x_desired = rng.normal(0, 0.5, 4), rng.normal(0, 0.5, 4)
        outputs = []
        for system, context in zip((python, cpp), contexts):
            system.GetInputPort("state").FixValue(context, x)
            system.GetInputPort("desired_state").FixValue(context, x_desired)
            system.GetInputPort("desired_acceleration").FixValue(context, np.zeros(2))
            outputs.append(update(system, context))
        np.testing.assert_allclose(outputs[0], outputs[1], rtol=1e-14, atol=1e-14)


@pytest.mark.parametrize("robot,duration", [("arm", 0.3), ("exo", 0.3), ("nao", 0.3)])
def test_runs_on_every_robot(robot, duration):
    result = run(robot, "smc", duration=duration, progress=False)
    assert not result.fell
    assert np.all(np.isfinite(result.control))
    # C++ everywhere: the nominal model's C++ feed-forward on the arm and the exo (the NAO
    # has none).
    assert result.metadata["backend"] == "cpp"


@pytest.mark.parametrize("law", ["smc", "astsmc"])
def test_both_back_ends_walk_the_exo_alike(law):
    """The C++ form (the robust part's SymbolicVectorSystem plus the stance feed-forward,
    held at the ticks) against the Python law, through single and double support."""
    cpp = run("exo", law, duration=1.5, progress=False)
    python = run("exo", law, duration=1.5, backend="python", progress=False)
    assert cpp.metadata["backend"] == "cpp" and python.metadata["backend"] == "python"
    np.testing.assert_allclose(cpp.plant_q, python.plant_q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.control, python.control, rtol=0, atol=1e-8)


def test_model_error_makes_the_controllers_model_heavier_than_the_plant():
    from smclab.diagrams import build_closed_loop, make_scenario

    loop = build_closed_loop(make_scenario("exo", "smc", duration=1.0, model_mass_error=0.2))
    model = loop.controller.model
    plant_mass = loop.plant.CalcTotalMass(loop.plant.CreateDefaultContext())
    np.testing.assert_allclose(model.plant.CalcTotalMass(model.context), 1.2 * plant_mass,
                               rtol=1e-12)
    assert loop.metadata["model_mass_error"] == 0.2
    # On the arm, M, C and G are linear in the masses: tau_hat scales by exactly 1.2.
    arm = get_robot("arm")
    exact, heavy = arm.nominal_model(), arm.nominal_model().scale_masses(1.2)
    x, a = np.array([0.3, -0.2, 0.5, 0.1, 0.2, 0.3]), np.array([1.0, 2.0, 3.0])
    np.testing.assert_allclose(heavy(x, a), 1.2 * exact(x, a), rtol=1e-12)
    with pytest.raises(ValueError, match="model_mass_error"):
        build_closed_loop(make_scenario("arm", "smc", model_mass_error=-1.0))


def test_contact_gated_stance_follows_the_feet_on_the_ground():
    from pydrake.systems.analysis import Simulator

    from smclab.diagrams import build_closed_loop, make_scenario

    loop = build_closed_loop(make_scenario("exo", "smc", duration=1.0, stance_source="contact"))
    assert loop.metadata["stance_source"] == "contact"
    gate = loop.diagram.GetSubsystemByName("stance_gate")

    def stance_after(height, seconds=0.02):
        simulator = Simulator(loop.diagram)
        context = simulator.get_mutable_context()
        plant_context = loop.plant.GetMyContextFromRoot(context)
        loop.robot.set_initial_state(loop.plant, plant_context, loop.plan, loop.terrain)
        q = loop.plant.GetPositions(plant_context)
        q[1] += height
        loop.plant.SetPositions(plant_context, q)
        simulator.AdvanceTo(seconds)  # contact results are the last plant step's
        return gate.get_output_port().Eval(gate.GetMyContextFromRoot(context))

    # Standing (planned on both feet, heel and toe touching): both count.
    np.testing.assert_array_equal(stance_after(0.0), [1.0, 1.0])
    # Released 5 cm above the ground, still falling after 20 ms: no foot counts, whatever the
    # plan says.
    np.testing.assert_array_equal(stance_after(0.05), [0.0, 0.0])
    with pytest.raises(ValueError, match="stance_source"):
        build_closed_loop(make_scenario("exo", "smc", stance_source="sensed"))


def test_stance_gate_counts_what_each_stance_code_needs():
    """Flat (1) needs heel and toe, an edge (2 toe, 3 heel) one contact; the Huang gait's
    model follows the contacts by default, the flat gait's the plan."""
    import pydrake.symbolic as sym

    from smclab.diagrams import build_closed_loop, make_scenario
    from smclab.diagrams.stance import _gate

    plan, count = sym.Variable("plan"), sym.Variable("count")
    expression = _gate(plan, count)
    table = {(p, c): expression.Evaluate({plan: p, count: c})
             for p in (0.0, 1.0, 2.0, 3.0) for c in (0.0, 1.0, 2.0)}
    assert table == {(0.0, 0.0): 0, (0.0, 1.0): 0, (0.0, 2.0): 0,
                     (1.0, 0.0): 0, (1.0, 1.0): 0, (1.0, 2.0): 1,
                     (2.0, 0.0): 0, (2.0, 1.0): 2, (2.0, 2.0): 2,
                     (3.0, 0.0): 0, (3.0, 1.0): 3, (3.0, 2.0): 3}
    huang = build_closed_loop(make_scenario("exo", "smc", scenario="huang", duration=1.0))
    assert huang.metadata["stance_source"] == "contact"
    flat = build_closed_loop(make_scenario("exo", "smc", duration=1.0))
    assert flat.metadata["stance_source"] == "plan"


def test_the_cpp_form_with_a_model_steps_by_hand_as_the_python_law():
    """``tau_hat + w`` held by one forced update, both back-ends, the arm's nominal model."""
    gains = SlidingModeGains(lam=[2.0, 3.0, 1.0], k=[10.0, 4.0, 6.0], phi=[0.5, 0.0, 2.0])
    python = SlidingModeController(3, gains, model=get_robot("arm").nominal_model())
    cpp = python.cpp_system()
    x = np.array([0.1, -0.2, 0.5, 0.05, 0.4, 0.0])
    x_desired = np.array([0.0, 0.0, 0.2, 0.0, 0.0, 0.1])
    a_desired = np.array([1.0, -2.0, 0.5])
    controls = []
    for system in (python, cpp):
        context = system.CreateDefaultContext()
        for name, value in (("state", x), ("desired_state", x_desired),
                            ("desired_acceleration", a_desired), ("plant_state", x)):
            system.GetInputPort(name).FixValue(context, value)
        controls.append(update(system, context))
    w = np.array([-10.0 * 0.25 / 0.5, -4.0 * -1.0, -6.0 * 0.2 / 2.0])  # as without a model
    a_star = a_desired - np.array([2.0, 3.0, 1.0]) * (x[3:] - x_desired[3:])  # nu = 1
    tau_hat = get_robot("arm").nominal_model()(x, a_star)
    assert np.all(np.abs(tau_hat) > 1e-3)
    np.testing.assert_allclose(controls[0], tau_hat + w, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(controls[1], controls[0], rtol=1e-12, atol=1e-12)


def test_a_feed_forward_needs_whole_expressions_and_a_law_that_reads_no_held_control():
    from smclab.systems.controllers import RiseController
    from smclab.systems.controllers.symbolic import make_symbolic_controller

    def unused(builder, inputs):
        raise AssertionError("not reached")

    with pytest.raises(ValueError, match="feed_forward needs shared_signals=False"):
        make_symbolic_controller(SlidingModeController(2), feed_forward=unused)
    with pytest.raises(ValueError, match="latches its inputs"):
        make_symbolic_controller(RiseController(2), shared_signals=False, feed_forward=unused)
