"""The implicit SMC and twisting: hand-computed ticks, the inclusion they solve, finite-time
convergence without switching on a double integrator, both back-ends, gain checks."""

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, make_scenario, run
from smclab.diagrams.scenario import EncoderQuantisation, JointNoise
from smclab.systems.controllers import (
    SlidingModeController,
    SlidingModeGains,
    TwistingController,
    TwistingGains,
)
from smclab.systems.controllers.implicit_smc import ImplicitSmcController, ImplicitSmcGains
from smclab.systems.controllers.implicit_twisting import (
    ImplicitTwistingController,
    ImplicitTwistingGains,
)
from smclab.systems.controllers.registry import get_law


def tick(system, x, x_desired, a_desired=None):
    """The control after one forced update of ``system`` with fixed inputs."""
    n = x.size // 2
    context = system.CreateDefaultContext()
    system.GetInputPort("state").FixValue(context, x)
    system.GetInputPort("desired_state").FixValue(context, x_desired)
    system.GetInputPort("desired_acceleration").FixValue(
        context, np.zeros(n) if a_desired is None else a_desired)
    state = system.AllocateDiscreteVariables()
    system.CalcForcedDiscreteVariableUpdate(context, state)
    context.SetDiscreteState(state)
    return system.GetOutputPort("control").Eval(context)


def both(law_class, n, gains, period, joint_inertia):
    return [law_class(n, gains, period, joint_inertia=joint_inertia),
            law_class.cpp(n, gains, period, joint_inertia=joint_inertia)]


def test_implicit_smc_tick_by_hand_inside_and_outside_the_projection():
    # m = rho / (M^-1)_ii = [0.2, 1.0], m / h = [20, 100]; h (1 - nu) lam = 0.05.
    gains = ImplicitSmcGains(lam=10.0, k=5.0, model_damping=0.5, inertia_share=0.5)
    x = np.array([0.01, 0.1, 0.02, 0.0])  # e = q - q_d = (0.01, 0.1), de/dt = (0.02, 0)
    # joint 0: S = 0.02 + 10 (0.01) = 0.12, S~ = 0.12 + 0.05 (0.02) = 0.121, m S~ / h = 2.42
    # inside K = 5; joint 1: S~ = 1.0, 100 > K: the sign, -K.
    for system in both(ImplicitSmcController, 2, gains, 0.01, [0.4, 2.0]):
        u = tick(system, x, np.zeros(4))
        np.testing.assert_allclose(u, [-2.42, -5.0], rtol=1e-14)
    # Inside, the predicted S at the next tick is zero: S~ + h u / m.
    assert abs(0.121 + 0.01 * -2.42 / 0.2) < 1e-15


def test_implicit_twisting_tick_by_hand_in_each_region():
    # rho = 1, m = 0.5, h = 0.01: u_e = 5000 (e + h de/dt), u_v = 50 de/dt, c1 - c2 = 2.
    gains = ImplicitTwistingGains(c1=3.0, c2=1.0, inertia_share=1.0)
    x_desired = np.array([0.2, 2e-4, -0.3, 0.0, -0.01, -1.0])  # q = v = 0: e = q_d
    expected = [
        2.0,   # e = 0.2, de/dt = 0: median(1000, 2, 0) = c1 - c2 (the explicit law: c1 = 3)
        0.5,   # e = 2e-4, de/dt = -0.01: median(0.5, 2, -0.5) = 0.5, the linear torque
        -4.0,  # e = -0.3, de/dt = -1: median(-1550, -2, -50) = -50, clipped to -(c1 + c2)
    ]
    for system in both(ImplicitTwistingController, 3, gains, 0.01, np.full(3, 0.5)):
        np.testing.assert_allclose(tick(system, np.zeros(6), x_desired), expected, rtol=1e-13)
    # The linear torque lands the law's prediction on e = 0: de/dt+ = -0.01 - 0.01 (0.5) / 0.5.
    assert abs(2e-4 + 0.01 * (-0.01 - 0.01 * 0.5 / 0.5)) < 1e-17
    explicit = TwistingController(3, gains=None, period=0.01)
    assert tick(explicit, np.zeros(6), x_desired)[0] == pytest.approx(32.0)  # c1 sgn(e) alone


def _in_inclusion(u, c1, c2, e_next, rate_next, tol):
    """Whether ``u`` is in ``c1 Sgn(e_next) + c2 Sgn(rate_next)`` (an interval sum)."""
    low = high = 0.0
    for c, value in ((c1, e_next), (c2, rate_next)):
        if abs(value) <= tol:
            low, high = low - c, high + c
        else:
            low, high = low + c * np.sign(value), high + c * np.sign(value)
    return low - 1e-9 <= u <= high + 1e-9


def test_implicit_twisting_solves_its_inclusion():
    # The closed form against the definition: with u the law's torque, the predicted
    # de/dt+ = de/dt - h u / m and e+ = e + h de/dt+ put u in c1 Sgn(e+) + c2 Sgn(de/dt+).
    rng = np.random.default_rng(7)
    h, m, c1, c2 = 1e-3, 0.3, 5.0, 2.0
    law = ImplicitTwistingController(1, ImplicitTwistingGains(c1=c1, c2=c2, inertia_share=1.0),
                                     h, joint_inertia=[m])
    inside = 0
    for scale in (1e-5, 1e-3, 1e-1):
        for e, rate in rng.normal(0.0, scale, (300, 2)) * [1.0, 100.0]:
            u = law.next_state(np.zeros(2), np.array([e, rate]), None, np.zeros(0))[0][0]
            rate_next = rate - h * u / m
            e_next = e + h * rate_next
            assert _in_inclusion(u, c1, c2, e_next, rate_next, tol=1e-12), (e, rate, u)
            inside += abs(u) < c1 + c2
    assert inside > 100  # the draws reach the set-valued region, not only the saturation


def _double_integrator(law, model_term, plant_step, x0, d, ticks):
    """Controls and states of a unit-joint double integrator ``m q'' = u + d`` under ``law``'s
    ``next_state`` (reference at rest at 0) plus ``model_term(x)``, stepped by ``plant_step``."""
    x, controls, states = np.array(x0, dtype=float), [], []
    for _ in range(ticks):
        u = law.next_state(x, np.zeros(2), np.zeros(1), np.zeros(0))[0][0] + model_term(x)
        x = plant_step(x, u + d)
        controls.append(u)
        states.append(x.copy())
    return np.array(controls), np.array(states)


def test_implicit_smc_reaches_s_zero_in_finite_ticks_without_switching():
    # On q+ = q + h v, v+ = v + h (u + d) / m, the law's own one-tick model (nu = 0, rho = 1):
    # S+ = S~ + h u / m exactly, so from S~ = 2 the projection saturates for
    # m S~ / (h K) = 2 (0.5) / (0.01 * 20) = 5 ticks at most, then lands S on zero (round-off)
    # and applies the equivalent control u = m lam^2 e (de/dt = -lam e on the surface).
    h, m, lam, k = 0.01, 0.5, 4.0, 20.0
    gains = ImplicitSmcGains(lam=lam, k=k, model_damping=0.0, inertia_share=1.0)
    law = ImplicitSmcController(1, gains, h, joint_inertia=[m])
    euler = lambda x, f: np.array([x[0] + h * x[1], x[1] + h * f / m])  # noqa: E731
    controls, states = _double_integrator(law, lambda x: 0.0, euler, [0.5, 0.0], 0.0, 300)
    s = states[:, 1] + lam * states[:, 0]
    reached = int(np.argmax(np.abs(s) < 1e-12))
    assert 0 < reached <= 5 and np.all(np.abs(s[reached:]) < 1e-12)
    after = controls[reached + 1:]
    np.testing.assert_allclose(after, m * lam ** 2 * states[reached:-1, 0], rtol=1e-9,
                               atol=1e-12)
    assert np.count_nonzero(np.diff(np.sign(after))) == 0  # one sign, a monotone decay
    # The explicit sgn law (phi = 0) on the same plant keeps switching between +-K (a 4-tick
    # cycle: a sign change every other tick).
    explicit = SlidingModeController(1, SlidingModeGains(lam=lam, k=k, phi=0.0), h)
    controls, _ = _double_integrator(explicit, lambda x: 0.0, euler, [0.5, 0.0], 0.0, 300)
    assert np.all(np.abs(controls[-100:]) == k)
    assert np.count_nonzero(np.diff(np.sign(controls[-100:]))) >= 45


def test_implicit_twisting_holds_a_constant_disturbance_with_a_constant_torque():
    # On v+ = v + h (u + d) / m, q+ = q + h v+ (the law's own model), a constant |d| < c1 - c2
    # is met by the constant torque u = -d from a finite tick on, at q = h^2 d / m (e = -q):
    # no switching at all. The explicit law on the same plant keeps switching.
    h, m, c1, c2, d = 1e-3, 0.2, 3.0, 1.0, 0.7
    law = ImplicitTwistingController(1, ImplicitTwistingGains(c1=c1, c2=c2, inertia_share=1.0),
                                     h, joint_inertia=[m])

    def semi_implicit(x, f):
        v = x[1] + h * f / m
        return np.array([x[0] + h * v, v])

    controls, states = _double_integrator(law, lambda x: 0.0, semi_implicit, [0.05, 0.0], d,
                                          2000)
    steady = controls[-1000:]
    np.testing.assert_allclose(steady, -d, rtol=1e-9)
    np.testing.assert_allclose(states[-1], [h ** 2 * d / m, 0.0], atol=1e-12)
    explicit = TwistingController(1, TwistingGains(c1=c1, c2=c2), h)
    controls, _ = _double_integrator(explicit, lambda x: 0.0, semi_implicit, [0.05, 0.0], d,
                                     2000)
    assert np.sum(np.abs(np.diff(controls[-1000:]))) > 100 * (c1 + c2)


@pytest.mark.parametrize("law", ["smc_implicit", "twisting_implicit", "super_twisting_implicit"])
def test_both_back_ends_give_one_trajectory_under_quantisation_and_noise(law):
    sensors = [EncoderQuantisation(4096), JointNoise(0.0, 0.05)]
    results = [run("arm", law, duration=0.3, backend=backend, sensors=sensors, seed=3,
                   progress=False) for backend in ("cpp", "python")]
    assert np.max(np.abs(results[0].control)) > 1.0
    np.testing.assert_allclose(results[0].control, results[1].control, rtol=0, atol=1e-9)


def test_registered_with_the_joint_inertia_and_built_in_cpp():
    for name in ("smc_implicit", "twisting_implicit", "super_twisting_implicit"):
        assert get_law(name).needs == ("joint_inertia",) and get_law(name).symbolic
        loop = build_closed_loop(make_scenario("arm", name, duration=0.1))
        assert loop.metadata["backend"] == "cpp"


@pytest.mark.parametrize("make, message", [
    (lambda: ImplicitSmcGains(inertia_share=1.5), "gain 'inertia_share' must be in"),
    (lambda: ImplicitSmcGains(inertia_share=0.0), "gain 'inertia_share' must be > 0"),
    (lambda: ImplicitSmcGains(model_damping=2.0), "gain 'model_damping' must be in"),
    (lambda: ImplicitSmcGains(lam=0.0), "gain 'lam' must be > 0"),
    (lambda: ImplicitTwistingGains(c1=1.0, c2=2.0), "gain 'c1' must exceed 'c2'"),
    (lambda: ImplicitTwistingGains(inertia_share=[0.5, 2.0]), "gain 'inertia_share' must be"),
    (lambda: ImplicitTwistingController(2), "twisting_implicit needs joint_inertia"),
    (lambda: ImplicitSmcController(2, joint_inertia=[0.1, -0.1]), "joint_inertia must be 2"),
    (lambda: ImplicitTwistingController(2, joint_inertia=[0.1, 0.2, 0.3]),
     "joint_inertia must be 2"),
])
def test_bad_gains_and_data_are_refused_by_name(make, message):
    with pytest.raises(ValueError, match=message):
        make()


def _row(run_id, tv, rms, seed=None, diverged=None):
    measures = {"start": 2.0, "rms": [rms, rms / 2, rms / 4], "chattering": tv,
                "chattering_power_share": 0.5, "sign_changes_per_s": 10.0}
    return {"id": run_id, "seed": seed, "measures": measures, "diverged": diverged,
            "failure": None}


def test_the_implicit_section_says_what_the_rows_say():
    from smclab.experiments.implicit import comparisons, implicit_rows, render_implicit

    rows = [_row("clean-1ms-twisting-load", 1000.0, 0.01),
            _row("clean-1ms-twisting_implicit-load", 50.0, 0.0105),  # 20x, within 10 %
            _row("noisy-1ms-twisting-load", 1000.0, 0.01, seed=1),
            _row("noisy-1ms-twisting-load", 3000.0, 0.03, seed=2),
            _row("noisy-1ms-twisting_implicit-load", 400.0, 0.01, seed=1),
            _row("noisy-1ms-twisting_implicit-load", 0.0, 0.0, seed=2, diverged="at 1 s")]
    summary = implicit_rows(rows)
    noisy = summary[2]
    assert (noisy["seeds"], noisy["failed"], noisy["chattering"]) == (2, 0, 2000.0)
    assert summary[3]["failed"] == 1 and summary[3]["chattering"] == 400.0
    pairs = comparisons(summary)
    assert [(p["sensors"], p["ratio"], p["meets"]) for p in pairs] == [
        ("clean", 20.0, True), ("noisy", 5.0, False)]
    text = render_implicit(rows)
    assert "With clean sensors the implicit twisting meets the target at every period" in text
    assert "With noisy sensors the implicit twisting misses the target at every period" in text
    assert "not the chattering the sensor makes" in text
    # Tracking 20 % worse than the explicit law's fails the target whatever the ratio.
    rows[1] = _row("clean-1ms-twisting_implicit-load", 50.0, 0.012)
    assert "With clean sensors the implicit twisting misses" in render_implicit(rows)
    assert "not the chattering the sensor makes" not in render_implicit(rows)


def test_the_section_pairs_astsmc_with_the_implicit_super_twisting_at_each_gains_label():
    from smclab.experiments.implicit import comparisons, implicit_rows, render_implicit

    rows = [_row("clean-1ms-astsmc", 300.0, 0.002),
            _row("clean-1ms-super_twisting_implicit", 30.0, 0.001),  # 10x, better tracking
            _row("clean-1ms-astsmc-a20", 45000.0, 0.012),
            _row("clean-1ms-super_twisting_implicit-a20", 30.0, 0.001),
            _row("clean-10ms-astsmc", 0.0, 0.0, diverged="at 0.4 s"),
            _row("clean-10ms-super_twisting_implicit", 29.0, 0.04)]
    pairs = comparisons(implicit_rows(rows))
    assert [(p["law"], p["period"], p["gains"], p["ratio"], p["meets"]) for p in pairs] == [
        ("astsmc", "1ms", "defaults", 10.0, True), ("astsmc", "1ms", "a20", 1500.0, True)]
    text = render_implicit(rows)
    assert ("With clean sensors the implicit super-twisting meets the target at every period "
            "(1ms: explicit / implicit total variation 10.0") in text
    assert "1ms (a20): explicit / implicit total variation 1500.0" in text
    assert ("the explicit law failed (diverged or could not be built) on every seed where its "
            "implicit twin ran: clean 10ms astsmc (defaults).") in text
    rows[1] = _row("clean-1ms-super_twisting_implicit", 31.0, 0.001)  # 9.7x: missed
    assert ("the implicit super-twisting meets the target only at 1ms (a20)"
            in render_implicit(rows))
