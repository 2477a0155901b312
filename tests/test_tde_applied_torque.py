"""TDE fed the applied torque: the law's tick by hand, the plant's mean actuation over a hold,
and the closed loop on both back-ends."""

import math

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams import build_closed_loop, make_scenario, run
from smclab.diagrams.transmission import add_applied_torque
from smclab.systems.controllers import TdeSlidingModeController, TdeSmcGains

PERIOD = 0.01
APPLIED = {"applied_torque": 1.0}


def fix(system, context, x, x_desired, a_desired, applied):
    for name, value in (("state", x), ("desired_state", x_desired),
                        ("desired_acceleration", a_desired), ("applied_torque", applied)):
        system.GetInputPort(name).FixValue(context, np.asarray(value, float))


def step(system, context):
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context).copy()


def test_one_tick_takes_the_applied_torque_for_tau_of_t_minus_delta():
    gains = TdeSmcGains(beta=[7.0, 5.0], abar=[0.001, 0.01], current_acceleration=1.0,
                        applied_torque=1.0)
    law = TdeSlidingModeController(2, gains, PERIOD, effort_limits=[3.0, 0.6],
                                   initial_torque=[0.25, -0.1])
    assert law.internal_state_names == ("v_delayed", "v_delayed2", "armed", "ready")
    context = law.CreateDefaultContext()
    law.set_internal_state(context, [0.45, -1.2, 0.40, -1.0, 1.0, 1.0])
    x, x_desired, a_desired = [0.1, -0.3, 0.5, -1.3], [0.08, -0.2, 0.3, -1.0], [1.0, 2.0]
    fix(law, context, x, x_desired, a_desired, [0.7, 0.55])
    # joint 0: sigma = 0.2 + 7 (0.02) = 0.34; H_hat = applied - Abar (v(t) - v(t - delta)) / delta
    k1 = 20.0 * 1e-4 / (1e-4 + 0.34)
    D = 1.0 / (0.01 + 0.99 * math.exp(-0.34))
    tau0 = 0.001 * (1.0 - 7.0 * 0.2 - k1 * 0.34 - 3.0 * D) + 0.7 - 0.001 * (0.5 - 0.45) / PERIOD
    # joint 1: sigma = -0.3 - 0.5 = -0.8; clamped at 0.6
    k1 = 20.0 * 1e-4 / (1e-4 + 0.8)
    D = 1.0 / (0.01 + 0.99 * math.exp(-0.8))
    tau1 = 0.01 * (2.0 + 5.0 * 0.3 + k1 * 0.8 + 3.0 * D) + 0.55 - 0.01 * (-1.3 + 1.2) / PERIOD
    assert tau1 > 0.6
    np.testing.assert_allclose(step(law, context), [tau0, 0.6], rtol=1e-13)
    np.testing.assert_allclose(law.internal_state(context), [0.5, -1.3, 0.45, -1.2, 1.0, 1.0],
                               rtol=1e-15)


def test_first_tick_takes_the_initial_torque_not_the_input():
    law = TdeSlidingModeController(1, TdeSmcGains(applied_torque=1.0), PERIOD,
                                   initial_torque=[0.4])
    context = law.CreateDefaultContext()
    fix(law, context, [0.0, 0.0], [0.0, 0.0], [0.0], [9.0])  # sigma = 0: the sign is 0
    assert step(law, context)[0] == 0.4
    assert step(law, context)[0] == 9.0  # armed: the applied torque itself


def pin_with_a_ramp(inertia=0.02, time_step=1e-3):
    """A free 1-DOF joint fed the torque ``u(t) = t``, its applied-torque mean and state
    sampled as a law at ``PERIOD`` reads them."""
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(time_step))
    body = plant.AddRigidBody("link", SpatialInertia(1.0, np.zeros(3),
                                                     UnitInertia(inertia, inertia, inertia)))
    joint = plant.AddJoint(RevoluteJoint("pin", plant.world_frame(), body.body_frame(),
                                         [0.0, 0.0, 1.0]))
    plant.AddJointActuator("motor", joint)
    plant.Finalize()
    ramp = builder.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(
        [0.0, 1.0], [[0.0, 1.0]])))
    builder.Connect(ramp.get_output_port(), plant.get_actuation_input_port())
    mean = builder.AddSystem(ZeroOrderHold(PERIOD, 1))
    state = builder.AddSystem(ZeroOrderHold(PERIOD, 2))
    builder.Connect(add_applied_torque(builder, plant, PERIOD), mean.get_input_port())
    builder.Connect(plant.get_state_output_port(), state.get_input_port())
    return builder.Build(), mean, state


def test_applied_torque_is_the_mean_actuation_of_the_steps_that_moved_the_joint():
    diagram, mean, state = pin_with_a_ramp()
    simulator = Simulator(diagram)
    root = simulator.get_context()
    # AdvanceTo(t) leaves the events at t pending: the samples hold the tick at t - PERIOD.
    v_before = None
    for k in range(2, 7):
        simulator.AdvanceTo(PERIOD * (k + 1))
        read = mean.get_output_port().Eval(mean.GetMyContextFromRoot(root))[0]
        v = state.get_output_port().Eval(state.GetMyContextFromRoot(root))[1]
        # The tick at t_k = k PERIOD reads the steps at t_{k-1} + 1 ms ... t_k, u = their times.
        assert read == pytest.approx(PERIOD * (k - 1) + (PERIOD + 1e-3) / 2, rel=1e-12)
        if v_before is not None:  # the same steps' torque, from the velocity change: J dv / PERIOD
            assert 0.02 * (v - v_before) / PERIOD == pytest.approx(read, rel=1e-10)
        v_before = v


def test_applied_torque_needs_a_period_of_whole_plant_steps():
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(1e-3))
    plant.Finalize()
    with pytest.raises(ValueError, match="multiple of the plant step"):
        add_applied_torque(builder, plant, 0.0025)


def test_nao_walk_with_the_applied_torque_agrees_on_both_backends():
    results = [run("nao", "tde", APPLIED, duration=0.3, backend=b, progress=False)
               for b in ("python", "cpp")]
    assert [r.metadata["backend"] for r in results] == ["python", "cpp"]
    assert np.max(np.abs(results[0].q - results[1].q)) < 1e-10
    own = run("nao", "tde", duration=0.3, backend="cpp", progress=False)
    assert np.max(np.abs(own.q - results[1].q)) > 1e-3  # the option changes the walk


def test_the_transformer_wires_the_plants_actuation_into_the_law():
    loop = build_closed_loop(make_scenario("nao", "tde", APPLIED, duration=0.1))
    assert loop.controller.HasInputPort("applied_torque")
    names = [loop.diagram.GetSystems()[i].get_name()
             for i in range(len(loop.diagram.GetSystems()))]
    assert "applied_torque" in names
    assert "tau_delayed" not in loop.controller.internal_state_names


def test_bad_applied_torque_gain_is_refused_by_name():
    with pytest.raises(ValueError, match="applied_torque"):
        TdeSmcGains(applied_torque=0.5)


def test_applied_torque_on_a_torque_robot_is_refused_naming_the_robot():
    with pytest.raises(ValueError, match="'arm' is torque-controlled"):
        build_closed_loop(make_scenario(robot="arm", law="tde", gains=APPLIED, duration=0.1))


def test_the_applied_form_is_one_subsystem_that_keeps_its_input_in_a_builder():
    from pydrake.systems.framework import DiagramBuilder

    from smclab.systems.controllers.tde_applied import AppliedTorqueTde

    law = TdeSlidingModeController(2, TdeSmcGains(**APPLIED), PERIOD)
    builder = DiagramBuilder()
    added = law.cpp_system(builder=builder, name="law")
    assert isinstance(added, AppliedTorqueTde) and added.get_name() == "law"
    assert added.HasInputPort("applied_torque")
    assert isinstance(law.cpp_system(), AppliedTorqueTde)
