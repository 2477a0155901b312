"""Each shipped exo tuned set states an eq. 6 cost per law: walking its gains and torso again
gives that number (a seed-robust record: its first training seed's walk, and the stated
aggregate is the aggregate of its stated seeds, falls first where its search ranked so)."""

import json

import pytest

from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_SEEDS, HUANG_TUNED
from smclab.tuning.costs import exo_cost
from smclab.tuning.robust import aggregate

CASES = [(path, law) for path in (HUANG_TUNED, HUANG_ROBUST, HUANG_SEEDS)
         for law in json.loads(path.read_text())["laws"]]


@pytest.mark.parametrize("path, law", CASES, ids=[f"{p.stem}-{law}" for p, law in CASES])
def test_a_shipped_cost_re_walks_to_its_number(path, law):
    record = json.loads(path.read_text())["laws"][law]
    setup = record["cost_setup"]
    robust = record.get("robust")
    # Scored by today's eq. 6 (else regenerate the file with its record's command).
    assert setup.get("zmp_min_normal_force") == 0.05, record["command"]
    seed = setup["seeds"][0] if robust else setup["seed"]
    cost = exo_cost(law, setup["gains"], duration=setup["duration"], torso=setup["torso"],
                    disturbance=setup["disturbance"], model_mass_error=setup["model_mass_error"],
                    seed=seed, backend=setup["backend"], scenario=setup.get("scenario"))
    walked = cost([record["x"][n] for n in cost.all_names])
    if robust is None:
        assert walked == pytest.approx(record["cost"], rel=1e-9)
        return
    rows = robust["training"]["per_seed"]
    assert [r["seed"] for r in rows] == setup["seeds"]
    assert walked == pytest.approx(rows[0]["cost"], rel=1e-9)
    costs, how = [r["cost"] for r in rows], robust["seeds"]
    falls = [r["fell"] for r in rows] if setup.get("falls_first") else None
    assert record["cost"] == aggregate(costs, how["robust"], how.get("cvar_alpha", 0.5), falls)
    assert robust["training"]["score"] == aggregate(costs, how["robust"],
                                                    how.get("cvar_alpha", 0.5))
