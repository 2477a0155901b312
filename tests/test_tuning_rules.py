"""Search-space rules: twisting's c1 + c2 kept within each exo joint's effort limit."""

import dataclasses
import types

import numpy as np
import pytest

from smclab.diagrams import get_robot
from smclab.experiments.tune import tune
from smclab.tuning.costs import exo_cost
from smclab.tuning.rules import check_sum_limits, parse_sum, sum_limits

EFFORT = [300.0, 300.0, 250.0, 300.0, 300.0, 250.0]  # the exo URDF's hip, knee, ankle limits


@dataclasses.dataclass
class Gains:
    c1: object
    c2: object


def test_the_exo_states_the_effort_limits_for_both_twistings():
    for law in ("twisting", "twisting_implicit"):
        [(names, limits)] = sum_limits(get_robot("exo"), law)
        assert names == ("c1", "c2")
        np.testing.assert_array_equal(limits, EFFORT)
    assert sum_limits(get_robot("exo"), "smc") == []


def test_a_sum_over_a_joints_limit_is_refused_naming_the_joint_and_sum():
    rules = [(("c1", "c2"), np.array([300.0, 250.0]))]
    at_limit = Gains([200.0, 150.0], [100.0, 100.0])
    assert check_sum_limits(rules, at_limit) is at_limit  # exactly at the limit passes
    with pytest.raises(ValueError, match=r"c1 \+ c2 = 251 at joint 1 exceeds its limit 250"):
        check_sum_limits(rules, Gains([200.0, 151.0], 100.0))  # a scalar counts at every joint


@pytest.mark.parametrize("key", ["c1", "c1+", "c1+c1", "+c2"])
def test_a_rule_key_must_name_distinct_gains(key):
    with pytest.raises(ValueError, match="two or more distinct gain names"):
        parse_sum(key)


def test_the_exo_cost_refuses_a_twisting_candidate_over_the_limit_but_walks_its_defaults():
    cost = exo_cost("twisting", ("c1", "c2"), torso=(), duration=0.1)
    default = cost.default_x()  # means of the per-joint defaults, their sums at the limits
    gains, _ = cost.split(default)
    np.testing.assert_allclose(np.add(gains.c1, gains.c2), [299.7, 300.0, 249.8, 299.7, 299.6,
                                                            249.7])
    # Scaling both means by 1.01 puts the first hip (208 + 91.7 = 299.7) at 302.697 N m.
    with pytest.raises(ValueError, match=r"c1 \+ c2 = 302.697 at joint 0 exceeds its limit 300"):
        cost.split(default * 1.01)
    assert cost.safe(default * 1.01) == np.inf  # a search's failed candidate, no walk run


def test_tune_refuses_a_start_that_breaks_a_rule(tmp_path):
    start = tmp_path / "start.json"
    start.write_text('{"controller": "twisting", "x": {"c1": 250.0, "c2": 100.0}}')
    with pytest.raises(ValueError, match=r"c1 \+ c2 = .* exceeds its limit"):
        tune("exo", "twisting", "hs", gains=["c1", "c2"], torso=(), start=start,
             population=2, iterations=2, progress=False)


@pytest.mark.parametrize("rule, message", [
    ({"c1+c3": [300.0]}, r"tuning.sum_limits.twisting.c1\+c3 names unknown gain\(s\) c3"),
    ({"c1+c2": [300.0, -1.0]}, "must be positive finite limits"),
    ({"c1+c2": []}, "must be positive finite limits"),
])
def test_a_bad_rule_in_robot_yaml_is_refused_naming_it(rule, message):
    exo = get_robot("exo")
    tuning = dataclasses.replace(exo.data.tuning, sum_limits={"twisting": rule})
    robot = types.SimpleNamespace(name="exo", gains_class=exo.gains_class,
                                  data=dataclasses.replace(exo.data, tuning=tuning))
    with pytest.raises(ValueError, match=message):
        sum_limits(robot, "twisting")
