"""Robust tuning: a candidate scored over seeds (mean, worst, CVaR), its walks on the executors,
checkpoints that resume, held-out scores, and eq. 6 without undefined-ZMP samples."""

import concurrent.futures
import dataclasses
import json
import math

import numpy as np
import pytest

from smclab.diagrams.result import RunResult
from smclab.experiments.cli import main
from smclab.tuning import evaluate_batch, harmony
from smclab.tuning.costs import exo_cost
from smclab.tuning.eq6 import eq6_terms
from smclab.tuning.robust import (
    FALL_RANK,
    aggregate,
    check_alpha,
    held_out_seeds,
    robust_cost,
    seed_summary,
)


@dataclasses.dataclass(frozen=True)
class Shifted:
    """A seeded toy cost: a bowl whose centre moves with the seed; raises at seed 13."""

    seed: int = 0

    def __call__(self, x):
        if self.seed == 13:
            raise RuntimeError("simulated divergence")
        return float((x[0] - 0.1 * self.seed) ** 2 + x[1] ** 2)

    def describe(self):
        return {"toy": "shifted bowl", "seed": self.seed}


@dataclasses.dataclass(frozen=True)
class StopAfter:
    """:class:`Shifted` that dies (not an ``Exception``) once ``left[0]`` walks are done; every
    seed's copy shares the one counter."""

    left: list
    seed: int = 0

    def __call__(self, x):
        if self.left[0] == 0:
            raise KeyboardInterrupt
        self.left[0] -= 1
        return Shifted(self.seed)(x)


@pytest.mark.parametrize("robust, alpha, expected", [
    ("mean", 0.5, 2.5), ("worst", 0.5, 4.0),
    ("cvar", 0.5, 3.5),    # the worst ceil(0.5 * 4) = 2: (4 + 3) / 2
    ("cvar", 0.3, 3.5),    # ceil(1.2) = 2 as well
    ("cvar", 0.25, 4.0),   # ceil(1) = 1: the worst
    ("cvar", 1.0, 2.5),    # every seed: the mean
])
def test_aggregates_by_hand(robust, alpha, expected):
    assert aggregate([1.0, 4.0, 2.0, 3.0], robust, alpha) == expected
    assert aggregate([1.0, math.inf, 2.0], robust, alpha) == math.inf


@dataclasses.dataclass(frozen=True)
class Falling:
    """A seeded toy walk that reports its falls: ``x[0]`` is its cost, and it falls on the
    seeds listed in ``x[1:]`` (eq. 6's charge for a late fall is small: 0.3 here)."""

    seed: int = 0

    def outcome(self, x):
        fell = self.seed in x[1:]
        return float(x[0]) + (0.3 if fell else 0.0), fell

    def __call__(self, x):
        return self.outcome(x)[0]

    def describe(self):
        return {"toy": "falling", "seed": self.seed}


@pytest.mark.parametrize("robust, alpha, walked", [
    ("mean", 0.5, 2.5), ("worst", 0.5, 4.0), ("cvar", 0.5, 3.5)])
def test_falls_rank_first_under_every_aggregate(robust, alpha, walked):
    values = [1.0, 4.0, 2.0, 3.0]
    assert aggregate(values, robust, alpha, [False] * 4) == walked
    # One fall (on the cheapest seed) adds FALL_RANK to the same aggregate; two add twice it.
    assert aggregate(values, robust, alpha, [True, False, False, False]) == walked + FALL_RANK
    assert aggregate(values, robust, alpha, [True, True, False, False]) == walked + 2 * FALL_RANK
    # A late fall scoring 2.03 against a walk whose worst is 4.13 (the exo's case): the walk
    # ranks first.
    assert (aggregate([0.5, 2.03], robust, alpha, [False, True])
            > aggregate([4.13, 4.13], robust, alpha, [False, False]))
    assert aggregate([1.0, math.inf], robust, alpha, [True, False]) == math.inf
    with pytest.raises(ValueError, match=r"one flag per value \(2\), got 3"):
        aggregate([1.0, 2.0], robust, alpha, [False] * 3)


def test_a_batch_ranks_a_candidate_that_fell_below_one_that_walked():
    cost = robust_cost(Falling(), (0, 1, 2), "worst")
    # Candidate 0 walks seeds 0 and 2 at 0.5 and falls late on seed 1 (0.5 + 0.3); candidate
    # 1 walks every seed at 4.13.
    candidates = np.array([[0.5, 1.0], [4.13, -1.0]])
    batch = evaluate_batch(cost, candidates)
    np.testing.assert_array_equal(batch.falls, [[False, True, False], [False] * 3])
    assert batch.costs.tolist() == [0.8 + FALL_RANK, 4.13]
    assert cost(candidates[0]) == cost.safe(candidates[0]) == 0.8 + FALL_RANK
    # Off, the late fall wins, as eq. 6 alone ranks it.
    plain = robust_cost(Falling(), (0, 1, 2), "worst", falls_first=False)
    assert evaluate_batch(plain, candidates).costs.tolist() == [0.8, 4.13]
    assert cost.describe()["falls_first"] and "falls_first" not in plain.describe()
    rows = [{"seed": 0, "cost": 0.5, "fell": False}, {"seed": 1, "cost": 0.8, "fell": True}]
    summary = seed_summary(rows, "worst", falls_first=True)
    assert summary["ranked"] == 0.8 + FALL_RANK and summary["score"] == 0.8  # eq. 6's worst
    assert summary["walked"] == 1 and "ranked" not in seed_summary(rows, "worst")


@pytest.mark.parametrize("alpha", [0.0, -0.1, 1.01, math.nan, "x"])
def test_alpha_outside_0_1_is_refused(alpha):
    with pytest.raises(ValueError, match=r"--cvar-alpha must be .*\(0, 1\]"):
        check_alpha(alpha)


def test_robust_cost_refuses_bad_input_naming_it():
    with pytest.raises(ValueError, match="unknown --robust aggregate 'median'"):
        robust_cost(Shifted(), (0, 1), "median")
    with pytest.raises(ValueError, match="--seeds repeat"):
        robust_cost(Shifted(), (0, 0))
    with pytest.raises(ValueError, match="no scenario seed"):
        robust_cost(lambda x: 0.0, (0, 1))
    assert held_out_seeds(3) == (100, 101, 102)


@pytest.mark.parametrize("pool", [None, concurrent.futures.ThreadPoolExecutor])
def test_a_batch_sends_one_walk_per_candidate_and_seed_and_aggregates(pool):
    cost = robust_cost(Shifted(), (0, 10, 20), "worst")
    candidates = np.array([[0.0, 0.0], [1.0, 0.5]])
    executor = pool(max_workers=3) if pool is not None else None
    done = []
    try:
        batch = evaluate_batch(cost, candidates, executor, on_result=done.append)
    finally:
        if executor is not None:
            executor.shutdown()
    expected = np.array([[(x - 0.1 * s) ** 2 + y ** 2 for s in (0, 10, 20)]
                         for x, y in candidates])
    np.testing.assert_allclose(batch.per_seed, expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(batch.costs, expected.max(axis=1), rtol=0, atol=1e-15)
    assert len(done) == 6 and batch.failures == [None, None]
    # A candidate fails when one of its walks does: inf, with that walk's failure kind.
    failing = evaluate_batch(robust_cost(Shifted(), (0, 13), "mean"), candidates)
    assert np.all(np.isinf(failing.costs)) and failing.failures == ["RuntimeError"] * 2
    assert failing.per_seed[0, 0] == 0.0


def test_a_robust_search_minimises_the_aggregate_and_resumes(tmp_path):
    cost = robust_cost(Shifted(), (0, 5, 10), "mean")

    def search(c, **kw):
        return harmony.minimize(c, ([-2.0, -2.0], [2.0, 2.0]), memory_size=4,
                                improvisations=12, batch=4, seed=3, progress=False,
                                problem=cost.describe(), **kw)

    reference = search(cost)
    # The mean of (x - 0.1 s)^2 over s = 0, 5, 10 at the best x, by hand.
    x = reference.x
    assert reference.cost == pytest.approx(
        np.mean([(x[0] - 0.1 * s) ** 2 for s in (0, 5, 10)]) + x[1] ** 2, rel=1e-12)
    assert reference.evaluations == 16  # candidates, not walks
    path = tmp_path / "ck.json"
    dying = robust_cost(StopAfter([4 * 3 + 5]), (0, 5, 10))  # dies in the second batch
    with pytest.raises(KeyboardInterrupt):
        harmony.minimize(dying, ([-2.0, -2.0], [2.0, 2.0]), memory_size=4, improvisations=12,
                         batch=4, seed=3, progress=False, problem=cost.describe(),
                         checkpoint=path)
    assert json.loads(path.read_text())["state"]["iteration"] == 1
    assert search(cost, checkpoint=path).to_dict() == reference.to_dict()
    # Another seed set is another search: its checkpoint is refused.
    other = robust_cost(Shifted(), (0, 5), "mean")
    with pytest.raises(ValueError, match="different search"):
        harmony.minimize(other, ([-2.0, -2.0], [2.0, 2.0]), memory_size=4, improvisations=12,
                         batch=4, seed=3, progress=False, problem=other.describe(),
                         checkpoint=path)


def _log(zmp_x, force, *, dt=0.001):
    """A fabricated exo log: zero joint and pitch error, the plan's ZMP at 0."""
    n = len(zmp_x)
    time = np.arange(n) * dt
    zeros = np.zeros((n, 6))
    zmp = np.column_stack([zmp_x, np.zeros(n)])
    return RunResult(time=time, q=zeros, v=zeros, q_desired=zeros, v_desired=zeros,
                     control=zeros, disturbance=zeros, joint_names=[f"j{i}" for i in range(6)],
                     zmp=zmp, zmp_desired=np.zeros((n, 2)),
                     normal_force=np.reshape(force, (n, 1)), plant_q=np.zeros((n, 9)),
                     metadata={"controller_period": dt})


def test_eq6_skips_the_zmp_where_the_normal_force_is_under_5_percent_of_the_weight():
    weight = 1000.0  # N: the ZMP counts from 50 N up
    zmp_x = [0.02, -0.03, 61.0, np.nan, 0.01, 0.04]
    force = [900.0, 50.0, 3.0, 0.0, 49.9, 1200.0]

    def flat(t):
        return (np.zeros_like(t),)

    terms = eq6_terms(_log(zmp_x, force), flat, duration=0.006, weight=weight)
    # Counted: samples 0, 1 (50 N is the threshold itself) and 5.
    assert terms["zmp"] == pytest.approx((0.02 ** 2 + 0.03 ** 2 + 0.04 ** 2) * 0.001,
                                         rel=1e-12)
    assert terms["zmp_skipped"] == 3  # the 61 m one at 3 N, the flight one, the 49.9 N one
    assert terms["zmp_skipped_low_force"] == 2  # finite ZMPs skipped for the force alone
    assert terms["tracking"] == 0.0 and terms["fall"] == 0.0 and terms["cost"] == terms["zmp"]
    assert not terms["fell"] and terms["fall_time"] is None
    # Without the threshold the 61 m sample is the whole cost.
    unguarded = eq6_terms(_log(zmp_x, force), flat, duration=0.006, weight=weight, min_normal=0)
    assert unguarded["zmp"] == pytest.approx(terms["zmp"] + (61.0 ** 2 + 0.01 ** 2) * 0.001,
                                             rel=1e-12)
    assert unguarded["zmp_skipped"] == 1


def test_a_robust_exo_tune_scores_training_and_held_out_seeds(tmp_path, capsys):
    out = tmp_path / "robust"
    assert main(["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--population",
                 "2", "--iterations", "2", "--duration", "0.2", "--scenario", "huang",
                 "--disturbance", "30", "--seeds", "2", "--robust", "cvar", "--cvar-alpha",
                 "0.5", "--held-out", "2", "--workers", "2", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    result = json.loads((out / "result.json").read_text())
    robust = result["robust"]
    assert robust["seeds"] == {"training": [0, 1], "held_out": [100, 101], "robust": "cvar",
                               "cvar_alpha": 0.5}
    assert result["cost_setup"]["seeds"] == [0, 1] and "seed" not in result["cost_setup"]
    assert result["evaluations"] == 4  # candidates; each walked on both seeds
    # The tuned point re-walked seed by seed: its training aggregate, falls first, is the
    # search's cost (the same walks; none of these 0.2 s walks falls, so it is eq. 6's too),
    # and each seed's cost is that seed's walk, walked here again.
    assert robust["training"]["ranked"] == robust["training"]["score"] == result["cost"]
    per_seed = {r["seed"]: r["cost"] for part in ("training", "held_out")
                for r in robust[part]["per_seed"]}
    x = list(result["x"].values())
    for seed in (0, 101):
        walk = exo_cost("smc", duration=0.2, scenario="huang", disturbance=30, seed=seed)
        assert per_seed[seed] == pytest.approx(walk(x), rel=1e-12)
    assert per_seed[100] != per_seed[101]
    assert robust["held_out"]["score"] == max(per_seed[100], per_seed[101])  # cvar of 2: worst
    assert robust["held_out"]["walked"] == 2 and robust["held_out"]["of"] == 2
    assert "training seeds 0-1:" in printed and "held-out seeds 100-101:" in printed


@pytest.mark.parametrize("extra, message", [
    (["--seeds", "0"], "--seeds must be >= 1, got '0'"),
    (["--seeds", "2", "--robust", "median"], "unknown --robust aggregate 'median'"),
    (["--seeds", "2", "--robust", "cvar", "--cvar-alpha", "1.5"],
     "--cvar-alpha must be in (0, 1], got 1.5"),
    (["--seeds", "2", "--robust", "cvar", "--cvar-alpha", "0"], "--cvar-alpha must be finite"),
    (["--robust", "worst"], "--robust needs --seeds K"),
    (["--seeds", "2", "--cvar-alpha", "0.5"], "--cvar-alpha is for --robust cvar"),
])
def test_bad_robust_options_exit_2_with_one_line(extra, message, tmp_path, capsys):
    assert main(["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--quiet",
                 "--out", str(tmp_path / "o")] + extra) == 2
    err = capsys.readouterr().err
    assert err.startswith("smclab: error: ") and err.count("\n") == 1 and message in err, err
    assert list(tmp_path.iterdir()) == []


def test_the_seed_table_puts_training_and_held_out_side_by_side():
    from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_SEEDS
    from smclab.experiments.tuned_tables import exo_seed_table_markdown

    laws = json.loads(HUANG_SEEDS.read_text())["laws"]
    rows = exo_seed_table_markdown([HUANG_ROBUST, HUANG_SEEDS]).splitlines()[2:]
    assert [r.split(" | ")[0] for r in rows] == ["| smc", "| astsmc"]  # single-seed sets: none
    for row, record in zip(rows, laws.values()):
        robust = record["robust"]
        held = robust["held_out"]
        walked = sum(1 for r in held["per_seed"] if not r["fell"])
        assert held["walked"] == walked and held["of"] == 8
        assert (f"| worst case | 0-2 | {record['cost']:.6f} | {robust['training']['walked']} "
                f"of 3 | 100-107 | {held['score']:.6f} | {walked} of 8 |") in row
        assert held["score"] == max(r["cost"] for r in held["per_seed"])
    assert exo_seed_table_markdown([HUANG_ROBUST]) == ""
