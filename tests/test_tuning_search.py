"""The shared search loop: failed candidates, checkpoints and resuming to the same result."""

import json
import math

import numpy as np
import pytest

from smclab.tuning import evaluate_batch, harmony, pso
from smclab.tuning.checkpoint import CHECKPOINT_FORMAT

OPTIMIZERS = {
    "pso": lambda cost, **kw: pso.minimize(cost, ([-2.0, -2.0], [2.0, 2.0]), population=5,
                                           iterations=6, vmax=0.5, progress=False, **kw),
    "hs": lambda cost, **kw: harmony.minimize(cost, ([-2.0, -2.0], [2.0, 2.0]), memory_size=5,
                                              improvisations=25, batch=5, progress=False, **kw),
}


def bowl(x):
    return float((x[0] - 0.3) ** 2 + (x[1] + 0.4) ** 2)


class Flaky:
    """Raises for ``x[0] > 0.5``, returns NaN for ``x[0] < -1``; records every call."""

    def __init__(self):
        self.calls = []

    def __call__(self, x):
        self.calls.append(np.array(x))
        if x[0] > 0.5:
            raise RuntimeError("simulated divergence")
        if x[0] < -1.0:
            return math.nan
        return bowl(x)


class Interrupted(BaseException):
    """Stands for a kill: not an ``Exception``, so the search does not swallow it."""


class StopAfter:
    def __init__(self, calls):
        self.left = calls

    def __call__(self, x):
        if self.left == 0:
            raise Interrupted
        self.left -= 1
        return bowl(x)


def test_evaluate_batch_maps_failures_to_inf():
    batch = evaluate_batch(Flaky(), np.array([[0.0, 0.0], [1.0, 0.0], [-1.5, 0.0]]))
    assert batch.costs.tolist() == [bowl([0.0, 0.0]), math.inf, math.inf]
    assert batch.failures == [None, "RuntimeError", "non-finite"]
    assert batch.failed == 2


@pytest.mark.parametrize("name", sorted(OPTIMIZERS))
def test_failed_candidates_cost_inf_and_search_goes_on(name):
    cost = Flaky()
    result = OPTIMIZERS[name](cost, seed=3)
    calls = np.array(cost.calls)
    raised = int(np.sum(calls[:, 0] > 0.5))
    nonfinite = int(np.sum(calls[:, 0] < -1.0))
    assert raised > 0 and nonfinite > 0
    assert result.failed == raised + nonfinite
    assert result.failure_kinds == {"RuntimeError": raised, "non-finite": nonfinite}
    assert result.evaluations == len(calls)
    assert result.x[0] <= 0.5 and math.isfinite(result.cost)
    good = [bowl(x) for x in calls if -1.0 <= x[0] <= 0.5]
    assert result.cost == min(good)


def test_all_failing_gives_inf_not_a_crash():
    def always(x):
        raise ValueError("bad")

    result = pso.minimize(always, ([0.0], [1.0]), seed=0, population=2, iterations=2,
                          progress=False)
    assert result.cost == math.inf and result.failed == 4 == result.evaluations
    assert result.to_dict()["cost"] is None and result.to_dict()["history"] == [None, None]


@pytest.mark.parametrize("name", sorted(OPTIMIZERS))
def test_interrupted_search_resumes_to_the_same_result(name, tmp_path):
    reference = OPTIMIZERS[name](bowl, seed=11)
    path = tmp_path / "search.ckpt"
    with pytest.raises(Interrupted):
        OPTIMIZERS[name](StopAfter(13), seed=11, checkpoint=path)  # dies in iteration 3
    saved = json.loads(path.read_text())
    assert saved["format"] == CHECKPOINT_FORMAT
    assert saved["state"]["iteration"] == 2 and saved["state"]["evaluations"] == 10
    resumed = OPTIMIZERS[name](bowl, seed=11, checkpoint=path)
    assert resumed.to_dict() == reference.to_dict()
    assert [p.name for p in tmp_path.iterdir()] == ["search.ckpt"]  # no temporary left behind
    # A finished checkpoint returns the result without evaluating anything.
    again = OPTIMIZERS[name](StopAfter(0), seed=11, checkpoint=path)
    assert again.to_dict() == reference.to_dict()


def test_checkpoint_of_another_search_is_refused(tmp_path):
    path = tmp_path / "c.json"
    OPTIMIZERS["pso"](bowl, seed=1, checkpoint=path)
    with pytest.raises(ValueError, match="different search \\(differs in: seed\\)"):
        OPTIMIZERS["pso"](bowl, seed=2, checkpoint=path)
    with pytest.raises(ValueError, match="differs in: optimizer, parameters"):
        OPTIMIZERS["hs"](bowl, seed=1, checkpoint=path)
    with pytest.raises(ValueError, match="differs in: problem"):
        OPTIMIZERS["pso"](bowl, seed=1, checkpoint=path, problem={"controller": "rise"})
    junk = tmp_path / "junk.json"
    junk.write_text("{not json")
    with pytest.raises(ValueError, match="not readable JSON"):
        OPTIMIZERS["pso"](bowl, seed=1, checkpoint=junk)


def test_same_seed_same_result_other_seed_differs():
    a, b = OPTIMIZERS["pso"](bowl, seed=5), OPTIMIZERS["pso"](bowl, seed=5)
    assert a.to_dict() == b.to_dict()
    assert OPTIMIZERS["pso"](bowl, seed=6).to_dict() != a.to_dict()
