"""``smclab tune exo``: the eq. 6 cost, its gains plus torso parameters, a tiny HS search."""

import json
import pickle

import numpy as np
import pytest

from smclab.diagrams import get_robot, run
from smclab.experiments.cli import main
from smclab.experiments.tune import tune
from smclab.experiments.tuned_tables import exo_tuned_table_markdown
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.systems.controllers import SlidingModeGains
from smclab.tuning.costs import FALL_COST_PER_SECOND, eq6_cost, exo_cost


def test_eq6_by_hand_on_a_short_walk():
    torso = TorsoTrajectory(period=1.0)
    result = run("exo", "pd", duration=0.3, progress=False)
    dt = result.metadata["controller_period"]
    gap = result.zmp[:, 0] - result.zmp_desired[:, 0]
    assert np.mean(np.isfinite(gap)) > 0.9  # undefined (NaN) samples add nothing
    # ... nor do samples whose total normal ground force is under 5 % of the body weight.
    plant = get_robot("exo").kinematics_plant()
    weight = 9.81 * plant.CalcTotalMass(plant.CreateDefaultContext())
    counted = np.isfinite(gap) & (result.normal_force[:, 0] >= 0.05 * weight)
    zmp = np.sum(gap[counted] ** 2) * dt
    joints = np.sum((result.q_desired - result.q) ** 2) * dt
    pitch = np.sum((torso(result.time)[0] - result.plant_q[:, 2]) ** 2) * dt
    assert eq6_cost(result, torso, 0.3) == pytest.approx(zmp + joints + pitch, rel=1e-12)
    # A fall is charged for the horizon it did not walk.
    result.fell, result.fall_time = True, 0.1
    assert eq6_cost(result, torso, 0.3) == pytest.approx(
        zmp + joints + pitch + FALL_COST_PER_SECOND * 0.2, rel=1e-12)


def test_cost_pickles_and_maps_x_to_gains_and_torso():
    cost = pickle.loads(pickle.dumps(exo_cost("astsmc", ["a0", "mu"], duration=0.5)))
    assert cost.all_names == ("a0", "mu", "torso_offset", "torso_amplitude", "torso_phase")
    gains, torso = cost.split([70.0, 0.4, 0.1, 0.02, 0.5])
    assert (gains.a0, gains.a_m) == (70.0, 50.0)  # a_m: the exo's default
    # mu is per joint by default (0.5, 0.5, 1.0 per leg, mean 2/3): its profile, scaled to 0.4.
    np.testing.assert_allclose(gains.mu, [0.3, 0.3, 0.6] * 2, rtol=1e-15)
    assert (torso.offset, torso.amplitude, torso.phase) == (0.1, 0.02, 0.5)
    lower, upper = cost.bounds()
    assert lower.size == upper.size == 5 and np.all(lower < upper)
    with pytest.raises(ValueError, match="torso"):
        exo_cost("smc", torso=("tilt",))


@pytest.mark.parametrize("law", ["smc", "astsmc"])
def test_the_default_vector_is_exactly_the_exo_defaults(law):
    cost = exo_cost(law)
    gains, torso = cost.split(cost.default_x())
    default = get_robot("exo").gains(law)
    for name, value in default.as_dict().items():  # per-joint k (SMC) and mu (ASTSMC) too
        assert np.array_equal(getattr(gains, name), value), name
    assert torso == TorsoTrajectory(period=torso.period)


def test_a_default_outside_the_search_box_is_refused_naming_it(monkeypatch, tmp_path):
    monkeypatch.setattr(SlidingModeGains, "BOUNDS", {**SlidingModeGains.BOUNDS,
                                                     "k": (0.0, 100.0)})
    with pytest.raises(ValueError, match=r"start value 258.333 of 'k' lies outside its search "
                                         r"bounds \[0, 100\]"):
        tune("exo", "smc", "hs", population=2, iterations=2, duration=0.3, progress=False,
             out=tmp_path / "o")
    assert not (tmp_path / "o").exists()  # refused before any walk or file


def test_tiny_harmony_search_from_the_cli_writes_result_json(tmp_path):
    out = tmp_path / "hs"
    assert main(["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--population",
                 "2", "--iterations", "2", "--duration", "0.3", "--quiet", "--out",
                 str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["setup"] == "exo" and result["evaluations"] == 4
    assert set(result["x"]) == {"lam", "k", "phi", "torso_offset", "torso_amplitude",
                                "torso_phase"}
    assert result["cost"] > 0 and result["reference"]["cost"] > 0
    assert result["reference"]["paper_cost"] is None
    assert (out / "convergence.png").exists()
    # On by default for the exo: the defaults are the memory's first harmony, and their walk's
    # cost is the reference's to the last bit (the same walk).
    assert result["start_at_defaults"] and result["parameters"]["start"] == list(
        result["reference"]["x"].values())
    assert result["history"][0] <= result["reference"]["cost"]
    assert result["reference"]["gains"]["k"] == [300.0, 300.0, 175.0] * 2
    row = exo_tuned_table_markdown([out / "result.json"]).splitlines()[2]
    assert row.startswith("| smc | harmony search (4 evals, 2 iterations, 0 failed, seed 0, "
                          "from the defaults) |")
    assert "k = 300/300/175 per leg" in row  # the defaults, per joint as set
    assert f"{result['cost']:.6f}" in row and f"{result['reference']['cost']:.6f}" in row


def test_no_start_at_defaults_keeps_a_random_memory(tmp_path):
    assert main(["tune", "exo", "--controller", "astsmc", "--optimizer", "hs", "--population",
                 "2", "--iterations", "2", "--duration", "0.1", "--quiet", "--out",
                 str(tmp_path / "hs"), "--no-start-at-defaults"]) == 0
    result = json.loads((tmp_path / "hs" / "result.json").read_text())
    assert not result["start_at_defaults"] and "start" not in result["parameters"]


def test_a_value_pitch_reaches_the_search_and_its_identity(tmp_path):
    result = tune("exo", "smc", "hs", population=2, iterations=2, duration=0.1, progress=False,
                  pitch="value")
    assert result["parameters"]["pitch"] == "value"
    assert "pitch" not in tune("exo", "smc", "hs", population=2, iterations=2, duration=0.1,
                               progress=False)["parameters"]
    with pytest.raises(ValueError, match="pitch is for hs, not pso"):
        tune("exo", "smc", "pso", population=2, iterations=2, duration=0.1, progress=False,
             pitch="value", out=tmp_path / "o")
    assert not (tmp_path / "o").exists()


def test_the_huang_scenario_walks_the_huang_gait():
    cost = exo_cost("smc", duration=0.3, scenario="huang")
    assert pickle.loads(pickle.dumps(cost)) == cost and cost.describe()["scenario"] == "huang"
    walk = run("exo", "smc", duration=0.3, scenario="huang", model_mass_error=0.2,
               progress=False)
    assert walk.metadata["gait"]["lift_off_angle"] > 0  # the toe-off gait, not the flat one
    torso = TorsoTrajectory(period=walk.metadata["torso"]["period"])
    assert cost.evaluate() == pytest.approx(eq6_cost(walk, torso, 0.3), rel=1e-12)
    assert cost.evaluate() != exo_cost("smc", duration=0.3).evaluate()
    with pytest.raises(ValueError, match="unknown exo scenario 'hill'; valid: huang"):
        exo_cost("smc", scenario="hill")


def test_a_flat_checkpoint_is_not_resumed_for_huang(tmp_path, capsys):
    tiny = ["tune", "exo", "--controller", "astsmc", "--optimizer", "hs", "--population", "2",
            "--iterations", "2", "--duration", "0.1", "--quiet",
            "--checkpoint", str(tmp_path / "ck.json")]
    assert main(tiny + ["--out", str(tmp_path / "flat")]) == 0
    flat = json.loads((tmp_path / "flat" / "result.json").read_text())
    # The flat gait's identity is the one written before scenarios existed: those resume.
    assert "scenario" not in flat["cost_setup"]
    capsys.readouterr()
    assert main(tiny + ["--scenario", "huang", "--out", str(tmp_path / "huang")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "belongs to a different search" in err, err
    assert not (tmp_path / "huang" / "result.json").exists()


@pytest.mark.parametrize("setup, scenario, message", [
    ("exo", "hill", "unknown exo scenario 'hill'; valid: huang"),
    ("arm", "huang", "unknown arm scenario 'huang'"),
])
def test_a_bad_scenario_exits_2_with_one_line(setup, scenario, message, tmp_path, capsys):
    law = "smc" if setup == "exo" else "rise"
    assert main(["tune", setup, "--controller", law, "--optimizer", "hs", "--iterations", "2",
                 "--scenario", scenario, "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("smclab: error: ") and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


def test_the_disturbance_is_scored_and_is_part_of_the_identity(tmp_path, capsys):
    tiny = ["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--population", "2",
            "--iterations", "2", "--duration", "0.3", "--scenario", "huang", "--quiet",
            "--checkpoint", str(tmp_path / "ck.json")]
    assert main(tiny + ["--disturbance", "30", "--out", str(tmp_path / "d30")]) == 0
    result = json.loads((tmp_path / "d30" / "result.json").read_text())
    assert result["cost_setup"]["disturbance"] == 30.0
    # The reference is the defaults' walk under the disturbance, not the undisturbed one.
    disturbed = exo_cost("smc", duration=0.3, scenario="huang", disturbance=30)
    assert result["reference"]["cost"] == pytest.approx(disturbed.safe_default(), rel=1e-12)
    assert result["reference"]["cost"] != pytest.approx(
        exo_cost("smc", duration=0.3, scenario="huang").safe_default(), rel=1e-6)
    capsys.readouterr()
    # A 30 % search's checkpoint is not resumed for the undisturbed one.
    assert main(tiny + ["--out", str(tmp_path / "d0")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "belongs to a different search" in err, err
    # Without the flag the description is the one written before the flag existed.
    assert exo_cost("smc").describe()["disturbance"] == 0.0


@pytest.mark.parametrize("setup, value, message", [
    ("exo", "-1", "--disturbance must be finite and >= 0, got '-1'"),
    ("exo", "nan", "--disturbance must be finite and >= 0, got 'nan'"),
    ("exo", "ten", "--disturbance must be a number, got 'ten'"),
    ("arm", "5", "--disturbance is for the exo's tuning"),
])
def test_a_bad_disturbance_exits_2_with_one_line(setup, value, message, tmp_path, capsys):
    law = "smc" if setup == "exo" else "rise"
    assert main(["tune", setup, "--controller", law, "--optimizer", "hs", "--iterations", "2",
                 "--disturbance", value, "--quiet", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("smclab: error: ") and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("value, message", [(-0.5, "finite and >= 0"),
                                            (float("inf"), "finite and >= 0"),
                                            ("x", "a number")])
def test_exo_cost_refuses_a_bad_disturbance_naming_it(value, message):
    with pytest.raises(ValueError, match=f"disturbance must be {message}"):
        exo_cost("astsmc", disturbance=value)


def test_the_tuning_table_reads_the_shipped_tuned_sets_law_by_law():
    from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_TUNED

    rows = exo_tuned_table_markdown([HUANG_TUNED, HUANG_ROBUST]).splitlines()[2:6]
    for row, path in zip(rows, [HUANG_TUNED] * 2 + [HUANG_ROBUST] * 2):
        laws = json.loads(path.read_text())["laws"]
        law = row.split(" | ")[0].lstrip("| ")
        record = laws[law]
        assert f"{record['cost']:.6f}" in row and f"{record['reference']['cost']:.6f}" in row
        level = record["cost_setup"]["disturbance"]
        assert row.endswith(f"10 s, {level:g} % disturbance, model +20 %, huang gait |")
    assert [r.split(" | ")[0] for r in rows] == ["| smc", "| astsmc"] * 2
