"""The closed-loop walk: the issue's 10 s acceptance run, ZMP-CoP agreement, the disturbance."""

import numpy as np
import pytest

from smclab.analysis.walk import foot_poses, steps, touchdowns
from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run, simulate
from smclab.diagrams.robots.exo import peak_nominal_torques
from smclab.experiments.exo import walk_metrics


@pytest.fixture(scope="module")
def walk():
    return run("exo", "pd", duration=10.0, progress=False)


@pytest.fixture(scope="module")
def metrics(walk):
    return walk_metrics(walk)


def footholds(result):
    """The touchdowns that count as steps (as ``analysis.walk.steps`` counts them):
    ``[(time, foot, x)]`` of each foot landing more than the robot's ``min_step`` from its
    previous counted foothold."""
    min_step = get_robot(result.metadata["setup"]).min_step
    first = foot_poses(result, [0])
    anchor = {foot: first[foot][1][0, :2] for foot in result.feet}
    out = []
    for t, foot, xy in touchdowns(result):
        if np.linalg.norm(np.asarray(xy) - anchor[foot]) > min_step:
            out.append((t, foot, xy[0]))
            anchor[foot] = np.asarray(xy)
    return out


def test_ten_second_walk(walk, metrics):
    m = metrics
    assert not walk.fell
    assert m["steps"] >= 8
    assert m["distance"] > 1.0
    # The hip stays near its planned height (0.88 m).
    assert np.all(np.abs(walk.base_position[:, 2] - 0.88) < 0.03)
    assert np.max(np.sqrt(np.mean(walk.error**2, axis=0))) < 0.05
    # Each foothold lands within 3 cm of its plan (footholds at multiples of the step length).
    step = walk.metadata["gait"]["step_length"]
    holds = footholds(walk)
    assert len(holds) == m["steps"]
    xs = np.array([x for _, _, x in holds])
    np.testing.assert_allclose(xs, step * np.arange(2, 2 + xs.size), atol=0.03)


def test_zmp_and_cop_agree_while_a_foot_is_flat(walk, metrics):
    m = metrics
    assert m["flat_samples"] > 0.6 * walk.time.size
    assert m["zmp_cop_gap_mean"] < 1e-3
    assert m["zmp_cop_gap_p95"] < 2e-3


def test_result_round_trip(walk, metrics, tmp_path):
    walk.save(tmp_path / "run.npz")
    from smclab.diagrams.result import RunResult

    loaded = RunResult.load(tmp_path / "run.npz")
    np.testing.assert_array_equal(loaded.zmp, walk.zmp)
    np.testing.assert_array_equal(loaded.cop, walk.cop)
    np.testing.assert_array_equal(loaded.plant_q, walk.plant_q)
    np.testing.assert_array_equal(loaded.foot_contacts, walk.foot_contacts)
    # The walk is re-measured from the file alone, to the same numbers.
    assert steps(loaded) == steps(walk)
    assert walk_metrics(loaded) == metrics


def test_disturbance_is_a_percentage_of_peak_nominal_torque():
    def loop():
        # The plan of a 10 s walk (its peak torques size the disturbance), simulated briefly.
        return build_closed_loop(make_scenario("exo", "pd", duration=10.0, disturbance=20.0,
                                               seed=4))

    setup = loop()
    result = simulate(setup, 0.5, progress=False)
    assert result.time[-1] == pytest.approx(0.5)
    peaks = peak_nominal_torques(setup.plan.source, get_robot("exo").nominal_model())
    level = np.max(np.abs(result.disturbance), axis=0)
    assert np.all(level > 0)
    assert np.all(level <= 0.2 * peaks + 1e-9)
    again = simulate(loop(), 0.2, progress=False)
    np.testing.assert_array_equal(again.disturbance, result.disturbance[:again.time.size])


def test_huang_scenario_plans_heel_strike_and_a_rising_hip():
    from smclab.diagrams import build_closed_loop, make_scenario
    from smclab.diagrams.robots.exo import HUANG_GAIT

    loop = build_closed_loop(make_scenario("exo", "pd", scenario="huang", duration=4.0))
    gait = loop.metadata["gait"]
    assert gait["strike_angle"] == HUANG_GAIT["strike_angle"] > 0
    assert gait["hip_rise"] == HUANG_GAIT["hip_rise"] > 0
    assert gait["lift_off_angle"] == HUANG_GAIT["lift_off_angle"] > 0
    plan = loop.plan.source
    middle = plan.single_support_starts[0] + 0.5 * plan.parameters.single_support
    assert plan.hip([middle])[0][0, 1] == pytest.approx(gait["hip_height"] + gait["hip_rise"])
    # The default stays the flat-footed, crouched gait.
    flat = build_closed_loop(make_scenario("exo", "pd", duration=4.0))
    assert flat.metadata["gait"]["hip_rise"] == 0.0


def test_huang_gait_walks_through_its_toe_offs_with_bounded_torques():
    """End to end: the PD (model 20 % heavier) walks 4 s of the Huang gait, two toe-offs and
    heel strikes, with its model on the edges; on the plan's stance alone it peaked at 13.0 kN m
    in a 10 s walk."""
    from smclab.diagrams import run

    result = run("exo", "pd", duration=4.0, scenario="huang", model_mass_error=0.2,
                 progress=False)
    assert not result.fell
    assert {2.0, 3.0} <= set(np.unique(result.stance))  # toe and heel supports in the log
    assert np.abs(result.control).max() < 1000.0
    assert result.plant_q[-1, 0] - result.plant_q[0, 0] > 0.5


def test_tde_defaults_keep_their_rules_profiles_on_the_pd_walk(walk):
    """``Exo``'s TDE gains have the per-joint profiles of ``exo_tde``'s rules on this walk (a
    PD of the baseline's ``kp`` at ``Abar = 0.5 A_i``, eq. 12 at its torque step per tick):
    the tuner scales a profile to its searched mean, so each gain is its rule times one
    factor (three significant figures)."""
    from smclab.experiments.exo_tde import derived_gains, joint_inertia
    from smclab.experiments.nao_tde_limits import equivalent_pd, torque_steps

    stored = get_robot("exo").gains("tde")
    rule = derived_gains(steps=torque_steps(walk)[1])
    assert (stored.abar_model, stored.current_acceleration) == (0.5, 1.0)
    for name in ("beta", "k2"):
        ratio = np.asarray(getattr(stored, name)) / np.asarray(getattr(rule, name))
        np.testing.assert_allclose(ratio, ratio.mean(), rtol=5e-3, err_msg=name)
    kp, _ = equivalent_pd(0.5 * joint_inertia(), 1e-3, rule.beta)
    np.testing.assert_allclose(kp, get_robot("exo").gains("pd").kp)


def test_tde_walks_where_the_class_defaults_fall():
    from smclab.systems.controllers import TdeSmcGains

    paper = run("exo", "tde", TdeSmcGains(), duration=3.0, progress=False)
    assert paper.fell and paper.fall_time < 2.5  # 2.02 s measured
    result = run("exo", "tde", duration=3.0, model_mass_error=0.2, progress=False)
    assert not result.fell
    assert np.sqrt(np.mean(result.error ** 2)) < 0.03  # rad (0.014 over 10 s, measured)


def test_the_stance_hold_breaks_only_where_the_stance_changes():
    # The same value as the per-sample hold at every sample, between samples and past its
    # end, with a break at each change only.
    from smclab.diagrams.robots.exo import changes_only

    for scenario in ("", "huang"):
        sampled = get_robot("exo").plan(scenario, 10.0, None).source.stance_trajectory(1e-3)
        hold = get_robot("exo").plan(scenario, 10.0, None).stance
        times = np.asarray(sampled.get_segment_times())
        probe = np.concatenate([times, times[:-1] + 4e-4, [-1.0, times[-1] + 3.0]])
        values = [sampled.value(t).ravel() for t in probe]
        np.testing.assert_array_equal([hold.value(t).ravel() for t in probe], values)
        changes = 1 + np.count_nonzero(np.any(np.diff(values[:times.size - 1], axis=0) != 0,
                                              axis=1))
        assert hold.get_number_of_segments() == changes < 40
        assert hold.end_time() == sampled.end_time()
    assert changes_only(sampled.slice(0, 1)).get_number_of_segments() == 1
