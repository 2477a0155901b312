"""The tuner's round-off-robust score: candidates rounded to the figures they ship at, and
scored over a seeded neighbourhood of relative perturbations with the seeds' aggregate."""

import dataclasses
import json
import math

import numpy as np
import pytest

from smclab.experiments.cli import main
from smclab.tuning import evaluate_batch
from smclab.tuning.costs import exo_cost
from smclab.tuning.neighbourhood import (
    Neighbourhood,
    check_figures,
    neighbourhood,
    round_figures,
)
from smclab.tuning.robust import robust_cost


@dataclasses.dataclass(frozen=True)
class Ramp:
    """A seeded pure cost: ``x0 + 2 x1 + 10 seed``; it "falls" (``inf``) where ``x0 > edge``."""

    seed: int = 0
    edge: float = math.inf

    def __call__(self, x):
        return math.inf if x[0] > self.edge else float(x[0] + 2.0 * x[1] + 10.0 * self.seed)

    def describe(self):
        return {"toy": "ramp", "seed": self.seed}


@pytest.mark.parametrize("value, figures, expected", [
    (198.16666666666666, 3, 198.0), (84.91666666666666, 3, 84.9), (0.0012345, 3, 0.00123),
    (-1234.5, 2, -1200.0), (0.0, 3, 0.0), (157.44322960470984, 3, 157.0),
    (26.25, 3, 26.2),  # 26.25 is exact in binary: printf rounds the half to even
    (26.2501, 3, 26.3), (0.6116, 1, 0.6),
])
def test_rounding_to_significant_figures_by_hand(value, figures, expected):
    assert round_figures(value, figures) == expected
    assert round_figures(value, None) == value


def test_a_per_joint_gain_is_rounded_joint_by_joint_as_it_ships():
    # Twisting's exo c1 profile [208, 203, 183, 208, 204, 183] (mean 198.1667) scaled to mean
    # 150: 208 * 150 / 198.1667 = 157.443 -> 157, 203 -> 153.66 -> 154, 183 -> 138.52 -> 139,
    # 204 -> 154.41 -> 154; c2 (mean 84.9167) to 50: 91.7 * 50 / 84.9167 = 53.994 -> 54.0.
    rounded = exo_cost("twisting", torso=(), figures=3).gains([150.0, 50.0])
    np.testing.assert_array_equal(rounded.c1, [157.0, 154.0, 139.0, 157.0, 154.0, 139.0])
    assert rounded.c2[0] == 54.0 and rounded.c2[2] == round(66.8 * 50 / 84.91666666666666, 1)
    full = exo_cost("twisting", torso=()).gains([150.0, 50.0])
    assert full.c1[0] == pytest.approx(157.44322960470984, rel=1e-15)
    # At the defaults' means the rounded set is the shipped defaults, bitwise.
    cost = exo_cost("twisting", torso=(), figures=3)
    np.testing.assert_array_equal(cost.gains(cost.default_x()).c1, [208, 203, 183, 208, 204, 183])


def test_neighbours_are_seeded_relative_perturbations_the_same_for_every_candidate():
    around = neighbourhood(0.05, 3, 7)
    offsets = around.offsets(2)
    draws = np.random.Generator(np.random.PCG64(7)).random((3, 2))
    np.testing.assert_array_equal(offsets, 0.05 * (2.0 * draws - 1.0))
    assert np.all(np.abs(offsets) <= 0.05)
    x = np.array([10.0, 4.0])
    points = around.around(x)
    np.testing.assert_array_equal(points[0], x)
    np.testing.assert_array_equal(points[1:], x * (1.0 + offsets))
    np.testing.assert_array_equal(neighbourhood(0.05, 3, 7).around(x), points)  # reproducible
    assert not np.array_equal(neighbourhood(0.05, 3, 8).around(x), points)
    assert neighbourhood() is None


@pytest.mark.parametrize("robust, alpha", [("mean", 0.5), ("worst", 0.5), ("cvar", 0.5)])
def test_the_neighbourhood_score_by_hand_from_a_pure_cost(robust, alpha):
    around = Neighbourhood(jitter=0.1, points=2, seed=0)
    cost = robust_cost(Ramp(), (0, 1), robust, alpha, around)
    x = np.array([1.0, 2.0])
    (o1a, o1b), (o2a, o2b) = around.offsets(2)
    # Each seed walks x = (1, 2) and its two neighbours: Ramp is x0 + 2 x1 + 10 seed.
    centre = 1.0 + 4.0
    near = [1.0 * (1 + o1a) + 4.0 * (1 + o1b), 1.0 * (1 + o2a) + 4.0 * (1 + o2b)]
    values = [centre, *near, centre + 10, near[0] + 10, near[1] + 10]
    expected = {"mean": sum(values) / 6, "worst": max(values),
                "cvar": sum(sorted(values)[3:]) / 3}[robust]  # the worst ceil(0.5 * 6) = 3
    batch = evaluate_batch(cost, [x, 2 * x])
    assert batch.per_seed.shape == (2, 6)
    np.testing.assert_allclose(batch.per_seed[0], values, rtol=1e-15)
    assert batch.costs[0] == pytest.approx(expected, rel=1e-15)
    assert cost(x) == batch.costs[0]
    assert cost.describe() == {"toy": "ramp", "seeds": [0, 1], "robust": robust,
                               **({"cvar_alpha": 0.5} if robust == "cvar" else {}),
                               "jitter": 0.1, "jitter_points": 2, "jitter_seed": 0,
                               "falls_first": True}


def test_an_inf_anywhere_in_the_neighbourhood_dominates_every_aggregate():
    around = Neighbourhood(jitter=0.1, points=4, seed=0)
    x = np.array([1.0, 0.0])
    edge = float(np.sort(around.around(x)[:, 0])[-2])  # only the largest x0 "falls"
    for robust in ("mean", "worst", "cvar"):
        cost = robust_cost(Ramp(edge=edge), (0,), robust, 0.5, around)
        batch = evaluate_batch(cost, [x])
        assert batch.costs[0] == math.inf and batch.failed == 1
        assert np.isfinite(evaluate_batch(robust_cost(Ramp(edge=edge), (0,), robust), [x])
                           .costs[0])  # the centre alone walks


@pytest.mark.parametrize("args, message", [
    ((0.0, 2), "--jitter must be in (0, 1)"), ((1.0, 2), "--jitter must be in (0, 1)"),
    ((math.nan, 2), "--jitter must be in (0, 1)"), ((-0.1, 2), "--jitter must be in (0, 1)"),
    (("x", 2), "--jitter must be a number"), ((0.1, 0), "--jitter-points must be an integer"),
    ((0.1, 1.5), "--jitter-points must be an integer"), ((0.1, None), "--jitter-points K is"),
    ((None, 2), "--jitter REL is missing"), ((0.1, 2, -1), "--jitter-seed must be"),
    ((None, None, 3), "--jitter-seed needs"),
])
def test_bad_neighbourhoods_are_refused_naming_the_option(args, message):
    with pytest.raises(ValueError) as error:
        neighbourhood(*args)
    assert message in str(error.value)


@pytest.mark.parametrize("figures", [0, -3, 2.5, True, "3"])
def test_bad_figures_are_refused(figures):
    with pytest.raises(ValueError, match="--figures must be an integer >= 1"):
        check_figures(figures)
    with pytest.raises(ValueError, match="figures must be an integer >= 1"):
        exo_cost("twisting", torso=(), figures=figures)


@pytest.mark.parametrize("extra, message", [
    (["--figures", "0"], "--figures must be >= 1, got '0'"),
    (["--jitter", "1.5", "--jitter-points", "2"], "--jitter must be in (0, 1)"),
    (["--jitter", "0.05"], "--jitter-points K is missing"),
    (["--jitter-points", "0"], "--jitter-points must be >= 1"),
    (["--jitter", "0.05", "--jitter-points", "2", "--held-out", "3"],
     "--held-out needs --seeds K"),
    (["--jitter-seed", "2"], "--jitter-seed needs"),
])
def test_bad_options_exit_2_with_one_line(extra, message, tmp_path, capsys):
    assert main(["tune", "exo", "--controller", "twisting", "--optimizer", "hs", "--quiet",
                 "--torso", "none", "--out", str(tmp_path / "o")] + extra) == 2
    err = capsys.readouterr().err
    assert err.startswith("smclab: error: ") and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


def test_an_exo_tune_scores_the_rounded_point_and_its_neighbours(tmp_path, capsys):
    out = tmp_path / "t"
    assert main(["tune", "exo", "--controller", "twisting", "--optimizer", "hs", "--torso",
                 "none", "--population", "2", "--iterations", "2", "--duration", "0.2",
                 "--figures", "3", "--jitter", "0.05", "--jitter-points", "1", "--robust",
                 "worst", "--out", str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["evaluations"] == 4 and result["cost_setup"]["figures"] == 3
    assert result["cost_setup"]["jitter"] == 0.05 and result["cost_setup"]["seeds"] == [0]
    for value in result["gains"]["c1"] + result["gains"]["c2"]:
        assert value == float(f"{value:.3g}")  # shipped as scored: three figures
    rows = result["robust"]["training"]["per_seed"]
    assert [r["point"] for r in rows] == [0, 1] and "held_out" not in result["robust"]
    x = list(result["x"].values())
    np.testing.assert_array_equal(rows[0]["x"], x)
    np.testing.assert_array_equal(rows[1]["x"], Neighbourhood(0.05, 1).around(x)[1])
    walk = exo_cost("twisting", torso=(), duration=0.2, figures=3)
    for row in rows:  # each row re-walks to its cost, and the score is the worst of them
        assert row["cost"] == walk(row["x"])
    assert result["cost"] == result["robust"]["training"]["score"] == max(
        r["cost"] for r in rows)
    reference = result["reference"]["robust"]
    assert [r["point"] for r in reference["per_seed"]] == [0, 1]
    assert reference["score"] == result["reference"]["cost"]
    assert reference["per_seed"][0]["cost"] == walk(list(result["reference"]["x"].values()))
    assert "training seeds 0: " in capsys.readouterr().out


def test_robot_yaml_tuning_sets_the_defaults_the_command_line_overrides(tmp_path, monkeypatch):
    from smclab.diagrams import get_robot
    from smclab.diagrams.robots.data import read_robot_data
    from smclab.experiments.tune import tune

    (tmp_path / "robot.yaml").write_text(
        "tuning: {cost: eq6, figures: 3, jitter: 0.02, jitter_points: 2, jitter_seed: 5}\n")
    tuning = read_robot_data(tmp_path).tuning
    assert (tuning.figures, tuning.jitter, tuning.jitter_points, tuning.jitter_seed) == (
        3, 0.02, 2, 5)
    robot = get_robot("exo")
    monkeypatch.setattr(robot, "data", dataclasses.replace(
        robot.data, tuning=dataclasses.replace(robot.data.tuning, figures=0, jitter=0.02)))
    with pytest.raises(ValueError, match=r"--figures must be an integer >= 1 \(significant"):
        tune("exo", "twisting", "hs", torso=(), progress=False)
    with pytest.raises(ValueError, match="--jitter-points K is missing"):
        tune("exo", "twisting", "hs", torso=(), figures=3, progress=False)
