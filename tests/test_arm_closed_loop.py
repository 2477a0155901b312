"""The arm setup closed loop: RISE tracks, twisting chatters, paper gains (seed 002)."""

import numpy as np
import pytest

from smclab.analysis.metrics import chattering_index, mrse
from smclab.diagrams import build_closed_loop, make_scenario, run
from smclab.experiments.arm import gravity_along_reference
from smclab.systems.controllers import RiseGains, TwistingGains


@pytest.fixture(scope="module")
def runs():
    return {name: run("arm", name, duration=10.0, progress=False) for name in ("rise", "twisting")}


def test_result_sampled_at_controller_period(runs):
    result = runs["rise"]
    assert result.time[0] == 0.0
    np.testing.assert_allclose(np.diff(result.time), 1e-3, atol=1e-12)
    assert result.time[-1] == pytest.approx(10.0)
    assert result.joint_names == ("joint1", "joint2", "joint3")
    np.testing.assert_allclose(result.q[0], 0.0)
    np.testing.assert_allclose(result.q_desired[:, 1], np.cos(result.time), atol=1e-12)
    np.testing.assert_allclose(result.disturbance[:, 0], 0.2 * np.sin(2 * result.time),
                               atol=1e-12)


def test_rise_tracks_under_the_paper_disturbance(runs):
    result = runs["rise"]
    late = result.time >= 3.0
    assert np.max(np.abs(result.error[late])) < 0.02  # rad, every joint
    assert mrse(result, t_start=1.0) < 0.015
    assert mrse(result, t_start=5.0) < 0.003


def test_rise_is_continuous_and_twisting_chatters(runs):
    rise, twisting = runs["rise"], runs["twisting"]
    assert chattering_index(twisting) > 50 * chattering_index(rise)
    # Twisting only ever outputs c1 +/- c2 (or c1, c2 on an exact zero) per joint.
    gains = TwistingGains()
    magnitudes = np.unique(np.round(np.abs(twisting.control[1:]), 9))
    assert set(magnitudes) <= {round(gains.c1 + gains.c2, 9), round(gains.c1 - gains.c2, 9),
                               gains.c1, gains.c2, 0.0}
    # The RISE control never jumps by more than a few N m between 1 ms samples.
    assert np.max(np.abs(np.diff(rise.control[1:], axis=0))) < 5.0


def test_twisting_cannot_hold_joint1_against_gravity(runs):
    twisting = runs["twisting"]
    gains = TwistingGains()
    g1 = gravity_along_reference(twisting.time)[:, 0]
    weak = np.abs(g1) > gains.c1 - gains.c2
    assert np.mean(weak) > 0.5  # gravity on joint 1 exceeds c1 - c2 over most of the reference
    late = twisting.time >= 1.0
    rms = np.sqrt(np.mean(twisting.error[late] ** 2, axis=0))
    assert rms[0] > 0.1  # rad: joint 1 lags ...
    assert max(rms[1], rms[2]) < 0.01  # ... while joints 2 and 3 track


def test_disturbance_enters_with_the_paper_sign():
    """M qdd + C v + G + tau_d = tau: tau_d changes qdd by exactly -M^-1 tau_d."""
    t = np.pi / 4
    accelerations = []
    for scale in (1.0, 0.0):
        loop = build_closed_loop(make_scenario("arm", "rise", plant_time_step=0.0,
                                               disturbance=100.0 * scale))
        context = loop.diagram.CreateDefaultContext()
        context.SetTime(t)
        plant_context = loop.plant.GetMyContextFromRoot(context)
        loop.plant.SetPositions(plant_context, [0.3, -0.5, 0.8])
        accelerations.append(loop.plant.EvalTimeDerivatives(plant_context).CopyToVector()[3:])
        mass = loop.plant.CalcMassMatrix(plant_context)
    tau_d = np.array([0.2 * np.sin(2 * t), 0.1 * np.cos(2 * t), 0.1 * np.sin(t)])
    np.testing.assert_allclose(accelerations[0] - accelerations[1],
                               -np.linalg.solve(mass, tau_d), atol=1e-12)


def test_large_alpha1_breaks_the_routh_bound():
    """The RiseGains docstring's stability bound: alpha1 = 4 stable, 10 unstable at M11 max."""
    gains = RiseGains()
    k, alpha2, inertia = gains.ks + 1.0, gains.alpha2, 4.22
    for alpha1, stable in ((gains.alpha1, True), (10.0, False)):
        roots = np.roots([inertia, k, k * (alpha1 + alpha2), k * alpha1 * alpha2])
        assert bool(np.max(roots.real) < 0) is stable
    bound = k * alpha2 / (inertia * alpha2 - k)
    assert 7.5 < bound < 8.3 and abs(gains.alpha1 - bound / 2) < 0.1


def test_required_torque_is_inverse_dynamics_of_the_reference():
    """Two independent computations: Drake's inverse dynamics vs the paper's closed forms."""
    from test_models_arm3 import paper_coriolis_matrix, paper_gravity, paper_mass_matrix

    from smclab.experiments.arm import required_torque_along_reference

    times = np.array([0.0, 0.7, 2.9])
    torque = required_torque_along_reference(times)
    for t, tau in zip(times, torque):
        phase = np.array([0.0, np.pi / 2, np.pi / 3])
        q, v, a = np.sin(t + phase), np.cos(t + phase), -np.sin(t + phase)
        tau_d = np.array([0.2 * np.sin(2 * t), 0.1 * np.cos(2 * t), 0.1 * np.sin(t)])
        expected = (paper_mass_matrix(q) @ a + paper_coriolis_matrix(q, v) @ v
                    + paper_gravity(q) + tau_d)
        np.testing.assert_allclose(tau, expected, atol=1e-10)


# -- the exo and NAO papers' laws at the arm's own defaults ---------------------------------------
def test_arm_defaults_keep_the_sampled_sliding_loops_stable():
    """The arm's SMC and ASTSMC defaults against the closed forms in ``Arm``'s docstring."""
    from smclab.diagrams import get_robot
    from smclab.models.plants import make_arm_plant

    plant = make_arm_plant(0.0)
    lam_max = 1.0 / np.linalg.eigvalsh(plant.CalcMassMatrix(plant.CreateDefaultContext())).min()
    gains = get_robot("arm").default_gains
    smc, astsmc = gains["smc"], gains["astsmc"]
    assert 1.0 - 1e-3 * lam_max * smc.k / smc.phi > -1.0  # boundary layer: stable pole
    assert (1e-3 * astsmc.a0 * lam_max / 2.0) ** 2 < astsmc.mu  # 2-cycle inside the band


@pytest.mark.parametrize("law", ["smc", "astsmc", "tde"])
def test_arm_tracks_with_each_new_law_at_its_defaults(law):
    result = run("arm", law, duration=3.0, progress=False)
    late = result.time > 1.0
    assert not result.fell and np.all(np.isfinite(result.q))
    rms = np.sqrt(np.mean(result.error[late] ** 2, axis=0))
    assert np.all(rms < 0.03), rms  # rad; at 10 s, 1 s transient: at most 0.0102 (SMC joint 1)
