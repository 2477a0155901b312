"""The symbolic back-end: a law written once runs in Python and in C++ with one trajectory."""

import dataclasses

import numpy as np
import pydrake.symbolic as sym
import pytest

from smclab.diagrams import build_closed_loop, make_scenario, run
from smclab.systems.controllers import (
    Gains,
    JointController,
    RiseController,
    RiseGains,
    SymbolicLaw,
    TwistingController,
)
from smclab.systems.controllers import symbolic as backend
from smclab.systems.controllers.registry import LAWS, Law, get_law, register_law, unregister_law
from smclab.systems.controllers.twisting import TwistingGains

SymbolicController, sgn = backend.SymbolicController, backend.sgn

VALUES = np.array([-2.5, -1.0, -1e-300, 0.0, 1e-300, 0.3, 1.0, 4.0])


def evaluate(expressions, variable, value):
    return np.array([e.Evaluate({variable: value}) for e in np.ravel(expressions)])


@pytest.mark.parametrize("helper", [backend.sgn, backend.sat, backend.sqrt_abs, backend.exp,
                                    backend.abs_])
def test_helpers_agree_on_floats_and_expressions(helper):
    s = sym.Variable("s")
    symbolic = helper(np.array([s], dtype=object))
    assert backend.is_symbolic(symbolic) and not backend.is_symbolic(helper(VALUES))
    got = np.array([evaluate(symbolic, s, v)[0] for v in VALUES])
    np.testing.assert_array_equal(got, helper(VALUES))
    # A scalar expression works too.
    assert helper(sym.Expression(s)).Evaluate({s: 0.3}) == helper(0.3)


def test_sgn_of_zero_is_zero():
    s = sym.Variable("s")
    assert sgn(0.0) == 0.0
    assert sgn(sym.Expression(s)).Evaluate({s: 0.0}) == 0.0
    np.testing.assert_array_equal(sgn(np.array([-3.0, 0.0, 2.0])), [-1.0, 0.0, 1.0])


@pytest.mark.parametrize("law_class", [RiseController, TwistingController])
def test_cpp_ports_and_state_names_are_the_python_ones(law_class):
    python, cpp = law_class(3), law_class.cpp(3)
    assert isinstance(cpp, SymbolicController)
    for kind in ("input", "output"):
        count = getattr(python, f"num_{kind}_ports")()
        assert getattr(cpp, f"num_{kind}_ports")() == count
        for i in range(count):
            a, b = (getattr(s, f"get_{kind}_port")(i) for s in (python, cpp))
            assert (a.get_name(), a.size()) == (b.get_name(), b.size())
    assert not cpp.HasAnyDirectFeedthrough()  # a zero-order hold, as the Python law
    assert cpp.internal_state_names == python.internal_state_names
    assert cpp.period == python.period and cpp.num_joints == 3


def fixed_context(system, x, x_desired):
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("desired_state").FixValue(context, x_desired)
    system.GetInputPort("desired_acceleration").FixValue(context, np.zeros(system.num_joints))
    return context


def step(system, context):
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context).copy()


def test_rise_stepped_by_hand_latch_and_state_agree():
    gains = RiseGains(ks=4.0, beta1=2.0, alpha1=3.0, alpha2=5.0)
    python = RiseController(2, gains, period=0.01)
    cpp = backend.make_symbolic_controller(RiseController, 2, gains, period=0.01)
    x0, x_desired = np.array([0.1, -0.2, 0.5, 0.0]), np.array([0.3, -0.2, 0.0, 1.0])
    contexts = [fixed_context(s, x0, x_desired) for s in (python, cpp)]
    python.ExecuteInitializationEvents(contexts[0])  # latch e2(0) from the first inputs
    assert np.isnan(cpp.internal_state(contexts[1], "e2_initial")).all()  # not latched yet
    cpp.latch(contexts[1])  # what its hold does at t = 0
    np.testing.assert_array_equal(cpp.internal_state(contexts[1]),
                                  python.internal_state(contexts[0]))
    rng = np.random.default_rng(1)
    for _ in range(5):
        x = x0 + 0.1 * rng.standard_normal(4)
        for system, context in zip((python, cpp), contexts):
            system.GetInputPort("state").FixValue(context, x)
        np.testing.assert_allclose(step(cpp, contexts[1]), step(python, contexts[0]),
                                   rtol=1e-14, atol=1e-15)
        np.testing.assert_allclose(cpp.internal_state(contexts[1]),
                                   python.internal_state(contexts[0]), rtol=1e-14, atol=1e-15)
    e2_initial = cpp.internal_state(contexts[1], "e2_initial")
    # Latched, then kept; the C++ form's e2 is one matrix product (another rounding order).
    np.testing.assert_allclose(e2_initial, [0.1, 1.0], rtol=1e-14)
    cpp.set_internal_state(contexts[1], [7.0, 8.0], name="integral")
    np.testing.assert_array_equal(cpp.internal_state(contexts[1]), [7.0, 8.0, *e2_initial])


def test_twisting_stepped_by_hand_agrees():
    gains = TwistingGains(c1=[10.0, 5.0], c2=[4.0, 2.0])
    # e = (0.1, 0), de/dt = (-1, -1): sgn(0) = 0 on both back-ends.
    x, x_desired = [0.0, 0.3, 1.0, 0.0], [0.1, 0.3, 0.0, -1.0]
    for system in (TwistingController(2, gains), TwistingController.cpp(2, gains)):
        np.testing.assert_array_equal(step(system, fixed_context(system, x, x_desired)),
                                      [10.0 - 4.0, -2.0])


def both(robot, law, duration, **options):
    results = {b: run(robot, law, duration=duration, backend=b, progress=False, **options)
               for b in ("python", "cpp")}
    for name, result in results.items():
        assert result.metadata["backend"] == name
    return results["python"], results["cpp"]


@pytest.mark.parametrize("law", ["rise", "twisting"])
def test_arm_trajectories_agree_to_round_off(law):
    python, cpp = both("arm", law, 2.0)
    assert python.q.shape == cpp.q.shape == (2001, 3)
    assert np.max(np.abs(python.q - cpp.q)) < 1e-10
    assert np.max(np.abs(python.v - cpp.v)) < 1e-8
    np.testing.assert_allclose(cpp.control, python.control, rtol=0, atol=1e-9)


@pytest.mark.parametrize("law", ["rise", "twisting"])
def test_nao_through_the_transformer_agrees(law):
    python, cpp = both("nao", law, 0.5)
    assert python.metadata["transmission"] == "servo via torque-to-position"
    assert np.max(np.abs(python.q - cpp.q)) < 1e-10


def test_default_backend_is_cpp_where_the_law_allows():
    assert build_closed_loop(make_scenario("arm", "rise")).metadata["backend"] == "cpp"
    exo = build_closed_loop(make_scenario("exo", "twisting", duration=1.0))
    assert exo.metadata["backend"] == "cpp"
    # The PD's own C++ form: Drake's InverseDynamics for the arm's fixed-base model.
    assert build_closed_loop(make_scenario("arm", "pd")).metadata["backend"] == "cpp"
    # ... and for the planar exo's stance-constrained one in single support.
    assert build_closed_loop(make_scenario("exo", "pd", duration=1.0)).metadata["backend"] == "cpp"
    # The servo is the law.
    assert build_closed_loop(make_scenario("nao", "pd")).metadata["backend"] is None
    with pytest.raises(ValueError, match="backend must be one of"):
        build_closed_loop(make_scenario("arm", "rise", backend="fortran"))


def test_registry_knows_the_symbolic_forms():
    assert get_law("rise").symbolic and get_law("twisting").symbolic
    assert not get_law("pd").symbolic
    assert isinstance(get_law("rise").controller.cpp(3), SymbolicController)
    with pytest.raises(ValueError, match="symbolic=True"):
        Law("bad", LAWS["pd"].controller, LAWS["pd"].gains, symbolic=True)


@dataclasses.dataclass(frozen=True)
class AdaptiveGains(Gains):
    """Gains of the test's adaptive law."""

    k0: float = 2.0
    rate: float = 5.0
    BOUNDS = {"k0": (0.0, 10.0), "rate": (0.0, 10.0)}
    TUNABLE = ("k0",)


class Adaptive(SymbolicLaw, JointController):
    """A law written in a test, exercising every kind of internal entry: ``gain`` evolves from
    a nonzero default, ``offset`` evolves from a value latched at initialisation, ``start``
    is held (latched, never changed)."""

    def __init__(self, num_joints, gains=None, period=1e-3):
        gains = AdaptiveGains() if gains is None else gains
        super().__init__(num_joints, period, internal_layout={
            "gain": np.full(num_joints, gains.k0), "offset": num_joints,
            "start": np.full(num_joints, np.nan)})
        self._rate = self._set_gains(gains, AdaptiveGains).rate

    def _initialize(self, context, x, x_desired, internal):
        n = self._n
        internal[n:2 * n] = x_desired[:n] - x[:n]
        internal[2 * n:] = x[:n]

    def _is_initialized(self, internal):
        return not np.isnan(internal[2 * self._n])

    def next_state(self, x, x_desired, a_desired, internal):
        n = self._n
        gain, offset, start = internal[:n], internal[n:2 * n], internal[2 * n:]
        s = (x_desired[n:] - x[n:]) + 20.0 * (x_desired[:n] - x[:n] - offset)
        u = gain * backend.sat(s / 0.05) + 0.1 * backend.exp(-backend.abs_(start))
        return u, (gain + self.period * self._rate * backend.sqrt_abs(s), 0.99 * offset, start)


def test_every_kind_of_internal_entry_agrees_in_the_loop():
    cpp = Adaptive.cpp(2)
    # None starts at the state's zero; the held one is read from the latch, not stored.
    assert cpp._flagged == {"gain", "offset"} and cpp._constant == {"start"}
    unsplit = backend.make_symbolic_controller(Adaptive(2), shared_signals=False)
    assert unsplit._flagged == {"gain", "offset", "start"} and not unsplit._constant
    register_law("adaptive_test", Adaptive, AdaptiveGains, description="test law")
    try:
        assert get_law("adaptive_test").symbolic
        python, cpp = both("arm", "adaptive_test", 0.5)
        assert np.max(np.abs(python.q - cpp.q)) < 1e-10
        loop = build_closed_loop(make_scenario("arm", "adaptive_test"))
        context = loop.diagram.CreateDefaultContext()
        controller = loop.controller.GetMyMutableContextFromRoot(context)
        assert np.isnan(loop.controller.internal_state(controller, "start")).all()
        loop.controller.latch(controller)  # what the C++ hold does at t = 0
        # Before the first tick: the default gain and the latched offset and start.
        internal = loop.controller.internal_state(controller)
        np.testing.assert_array_equal(internal[:2], 2.0)
        assert np.all(np.isfinite(internal))
    finally:
        unregister_law("adaptive_test")


def test_a_continuous_plant_falls_back_to_the_python_law():
    loop = build_closed_loop(make_scenario("arm", "rise", duration=0.05, plant_time_step=0.0))
    assert loop.metadata["backend"] == "python"
    result = run("arm", "rise", duration=0.05, plant_time_step=0.0, progress=False)
    assert np.all(np.isfinite(result.q))
    with pytest.raises(ValueError, match="continuous-time"):
        build_closed_loop(make_scenario("arm", "rise", plant_time_step=0.0, backend="cpp"))


def test_the_pd_with_a_fixed_base_model_runs_in_cpp_and_matches_python():
    cpp = run("arm", "pd", duration=2.0, progress=False)
    python = run("arm", "pd", duration=2.0, backend="python", progress=False)
    assert cpp.metadata["backend"] == "cpp" and python.metadata["backend"] == "python"
    np.testing.assert_allclose(cpp.q, python.q, atol=1e-12)
    np.testing.assert_allclose(cpp.control, python.control, atol=1e-10)


def test_the_exo_pd_runs_in_cpp_and_matches_python():
    """The exo PD's C++ form (single support re-rooted at the stance foot, double support
    through NominalModel): the same walk as the Python law, across both support phases."""
    cpp = run("exo", "pd", duration=1.5, progress=False)
    python = run("exo", "pd", duration=1.5, backend="python", progress=False)
    assert cpp.metadata["backend"] == "cpp" and python.metadata["backend"] == "python"
    single = np.sum(cpp.stance, axis=1) == 1
    assert 100 < single.sum() < single.size - 100  # both phases are in the window
    np.testing.assert_allclose(cpp.plant_q, python.plant_q, rtol=0, atol=1e-12)
    np.testing.assert_allclose(cpp.control, python.control, rtol=0, atol=1e-8)


@pytest.mark.parametrize("law", ["pd", "rise", "twisting"])
def test_both_back_ends_give_the_arm_the_same_10_s_trajectory(law):
    cpp = run("arm", law, duration=10.0, progress=False)
    python = run("arm", law, duration=10.0, backend="python", progress=False)
    assert cpp.metadata["backend"] == "cpp"
    np.testing.assert_allclose(cpp.q, python.q, rtol=0, atol=1e-12)


@pytest.mark.parametrize("law", ["pd", "rise", "twisting"])
def test_both_back_ends_walk_the_exo_alike(law):
    cpp = run("exo", law, duration=0.3, progress=False)
    python = run("exo", law, duration=0.3, backend="python", progress=False)
    assert cpp.metadata["backend"] == "cpp"
    np.testing.assert_allclose(cpp.plant_q, python.plant_q, rtol=0, atol=1e-9)
