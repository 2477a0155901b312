"""RISE and twisting control laws: outputs and discrete state against hand computations."""

import numpy as np
import pytest

from smclab.systems.controllers import RiseController, RiseGains, TwistingController, TwistingGains


def update(system, context):
    """Run one discrete update on ``context`` in place and return the new control."""
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context)


def fixed_context(system, x, x_desired):
    context = system.CreateDefaultContext()
    n = system.num_joints
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("desired_state").FixValue(context, x_desired)
    system.GetInputPort("desired_acceleration").FixValue(context, np.zeros(n))
    return context


def test_ports_follow_the_contract():
    for system in (RiseController(3), TwistingController(3)):
        assert system.GetInputPort("state").size() == 6
        assert system.GetInputPort("desired_state").size() == 6
        assert system.GetInputPort("desired_acceleration").size() == 3
        assert system.GetOutputPort("control").size() == 3
        # A zero-order hold: the output never depends directly on an input.
        assert not system.HasAnyDirectFeedthrough()


def test_twisting_output_by_hand():
    gains = TwistingGains(c1=[10.0, 5.0, 3.0], c2=[4.0, 2.0, 1.0])
    system = TwistingController(3, gains)
    # e = q_d - q = (+0.1, -0.2, 0); de = v_d - v = (-1, -1, +0.5)
    x = np.array([0.0, 0.3, 0.5, 1.0, 0.0, 0.0])
    x_desired = np.array([0.1, 0.1, 0.5, 0.0, -1.0, 0.5])
    context = fixed_context(system, x, x_desired)
    u = update(system, context)
    np.testing.assert_array_equal(u, [10.0 - 4.0, -5.0 - 2.0, 0.0 + 1.0])


def test_twisting_holds_between_updates():
    system = TwistingController(1, TwistingGains(c1=2.0, c2=1.0))
    context = fixed_context(system, [0.0, 0.0], [1.0, 1.0])
    assert system.GetOutputPort("control").Eval(context)[0] == 0.0  # before the first tick
    assert update(system, context)[0] == 3.0


def test_rise_first_update_latches_e2_and_outputs_zero():
    gains = RiseGains(ks=4.0, beta1=2.0, alpha1=3.0, alpha2=5.0)
    system = RiseController(2, gains, period=0.01)
    x = np.array([0.1, -0.2, 0.5, 0.0])
    x_desired = np.array([0.3, -0.2, 0.0, 1.0])
    context = fixed_context(system, x, x_desired)
    u = update(system, context)
    e1 = np.array([0.2, 0.0])
    e2 = np.array([-0.5, 1.0]) + 3.0 * e1  # (0.1, 1.0)
    np.testing.assert_allclose(u, 0.0, atol=1e-15)  # (ks+1)(e2 - e2(0)) + I(0) = 0
    internal = system.internal_state(context)
    assert system.internal_state_names == ("integral", "e2_initial")
    np.testing.assert_allclose(internal[2:4], e2)  # e2(0) latched by the forced update
    np.testing.assert_array_equal(system.internal_state(context, "e2_initial"), internal[2:4])
    # I advanced by one forward-Euler step of (ks+1) alpha2 e2 + beta1 sgn(e2).
    np.testing.assert_allclose(internal[:2], 0.01 * (5.0 * 5.0 * e2 + 2.0 * np.sign(e2)))


def test_rise_second_update_by_hand_and_latch_kept():
    gains = RiseGains(ks=4.0, beta1=2.0, alpha1=3.0, alpha2=5.0)
    system = RiseController(2, gains, period=0.01)
    context = fixed_context(system, [0.1, -0.2, 0.5, 0.0], [0.3, -0.2, 0.0, 1.0])
    update(system, context)
    e2_0 = np.array([0.1, 1.0])
    integral_1 = system.internal_state(context)[:2].copy()
    # New measurement: e1 = (0.1, -0.1), de1 = (0.2, -0.5) -> e2 = (0.5, -0.8)
    system.GetInputPort("state").FixValue(context, [0.2, -0.1, -0.2, 1.5])
    u = update(system, context)
    e2 = np.array([0.5, -0.8])
    np.testing.assert_allclose(u, 5.0 * (e2 - e2_0) + integral_1, rtol=1e-14)
    internal = system.internal_state(context)
    np.testing.assert_allclose(internal[2:4], e2_0)  # latch unchanged
    np.testing.assert_allclose(
        internal[:2], integral_1 + 0.01 * (25.0 * e2 + 2.0 * np.sign(e2)), rtol=1e-14)


def test_rise_sign_of_zero_is_zero():
    system = RiseController(1, RiseGains(ks=1.0, beta1=7.0, alpha1=1.0, alpha2=1.0),
                            period=0.1)
    context = fixed_context(system, [0.0, 0.0], [0.0, 0.0])
    update(system, context)
    update(system, context)
    np.testing.assert_array_equal(system.internal_state(context)[:1], [0.0])


@pytest.mark.parametrize("field,value", [
    ("ks", -1.0), ("beta1", float("nan")), ("alpha2", 0.0), ("alpha1", [1.0, -2.0]),
    ("ks", float("inf")), ("beta1", "abc"),
])
def test_bad_rise_gain_names_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        RiseGains(**{field: value})


def test_wrongly_sized_gain_names_the_field():
    with pytest.raises(ValueError, match="ks"):
        RiseController(3, RiseGains(ks=[1.0, 2.0]))
    with pytest.raises(ValueError, match="c2"):
        TwistingController(2, TwistingGains(c1=[5.0, 5.0], c2=[1.0, 2.0, 3.0]))


def test_twisting_condition_enforced():
    with pytest.raises(ValueError, match="c1"):
        TwistingGains(c1=10.0, c2=12.0)


def test_bad_period_and_gain_type():
    with pytest.raises(ValueError, match="period"):
        RiseController(3, period=0.0)
    with pytest.raises(ValueError, match="period"):
        TwistingController(3, period=float("nan"))
    with pytest.raises(ValueError, match="RiseGains"):
        RiseController(3, TwistingGains())


def test_gains_vector_round_trip():
    gains = RiseGains(ks=3.0, beta1=4.0, alpha1=1.5, alpha2=6.0)
    x = gains.to_vector()
    np.testing.assert_array_equal(x, [3.0, 4.0, 6.0])  # TUNABLE: ks, beta1, alpha2
    back = RiseGains.from_vector(x, base=gains)
    assert back == gains or back.as_dict() == gains.as_dict()
    lower, upper = RiseGains.bounds(("ks", "alpha1"))
    np.testing.assert_array_equal(lower, [0.0, 0.0])
    np.testing.assert_array_equal(upper, [35.0, 35.0])
    with pytest.raises(ValueError, match="nope"):
        gains.replace(nope=1.0)
    with pytest.raises(ValueError, match="expected 3"):
        RiseGains.from_vector([1.0, 2.0])


def test_gains_are_immutable_copies():
    c1 = np.array([5.0, 6.0])
    gains = TwistingGains(c1=c1, c2=[1.0, 1.0])
    c1[0] = -1.0
    assert gains.c1[0] == 5.0
    with pytest.raises(ValueError):
        gains.c1[0] = 3.0


def test_rise_periodic_updates_in_a_simulator():
    """Three ticks (t = 0, 1, 2 ms) under constant inputs: I = 3 T (k alpha2 e2 + beta1)."""
    from pydrake.systems.analysis import Simulator

    gains = RiseGains(ks=1.0, beta1=0.5, alpha1=2.0, alpha2=3.0)
    system = RiseController(1, gains, period=1e-3)
    context = fixed_context(system, [0.0, 0.0], [0.25, 0.0])
    simulator = Simulator(system, context)
    simulator.AdvanceTo(0.0025)
    e2 = 2.0 * 0.25
    internal = system.internal_state(context)
    np.testing.assert_allclose(internal[0], 3 * 1e-3 * (2.0 * 3.0 * e2 + 0.5), rtol=1e-12)
    assert internal[1] == e2
    # control after the third tick = k (e2 - e2(0)) + I_2 (two Euler steps)
    np.testing.assert_allclose(system.control_state(context),
                               [2 * 1e-3 * (2.0 * 3.0 * e2 + 0.5)], rtol=1e-12)


def test_rise_initialization_event_latches_e2_from_the_initial_inputs():
    """A Simulator latches e2(0) in Initialize() (an initialization event), from the inputs
    at that moment; the periodic ticks then use it as it is."""
    from pydrake.systems.analysis import Simulator

    gains = RiseGains(ks=1.0, beta1=0.5, alpha1=2.0, alpha2=3.0)
    system = RiseController(1, gains, period=1e-3)
    context = fixed_context(system, [0.0, 0.0], [0.25, 0.0])
    assert np.isnan(system.internal_state(context, "e2_initial")).all()  # not latched yet
    simulator = Simulator(system, context)
    simulator.Initialize()
    e2_initial = 2.0 * 0.25
    np.testing.assert_array_equal(system.internal_state(context), [0.0, e2_initial])
    assert system.control_state(context)[0] == 0.0
    # Inputs that change before the first tick: u_0 = k (e2 - e2(0)) with the latched e2(0).
    system.GetInputPort("state").FixValue(context, [0.05, -0.1])
    simulator.AdvanceTo(0.0)
    e2 = 0.1 + 2.0 * 0.2
    np.testing.assert_allclose(system.control_state(context), [2.0 * (e2 - e2_initial)],
                               rtol=1e-14)
    assert system.internal_state(context, "e2_initial")[0] == e2_initial
    # Without a Simulator, Drake's ExecuteInitializationEvents does the same.
    other = fixed_context(system, [0.0, 0.0], [0.25, 0.0])
    system.ExecuteInitializationEvents(other)
    np.testing.assert_array_equal(system.internal_state(other), [0.0, e2_initial])


def test_internal_state_accessors():
    system = RiseController(2)
    context = system.CreateDefaultContext()
    system.set_internal_state(context, [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(system.internal_state(context, "integral"), [1.0, 2.0])
    system.set_internal_state(context, [5.0, 6.0], name="e2_initial")
    np.testing.assert_array_equal(system.internal_state(context), [1.0, 2.0, 5.0, 6.0])
    assert system.internal_slices == {"integral": slice(0, 2), "e2_initial": slice(2, 4)}
    with pytest.raises(ValueError, match="nope"):
        system.internal_state(context, "nope")
    assert TwistingController(2).internal_state_names == ()


def test_a_law_without_update_is_refused():
    from smclab.systems.controllers import JointController

    class Incomplete(JointController):
        pass

    with pytest.raises(TypeError, match="_update"):
        Incomplete(2, 1e-3)
