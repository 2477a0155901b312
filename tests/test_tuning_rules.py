"""Search-space rules: twisting's c1 + c2 kept within each exo joint's effort limit."""

import dataclasses
import types

import numpy as np
import pytest

from smclab.diagrams import get_robot
from smclab.tuning.costs import exo_cost
from smclab.tuning.rules import parse_sum, project_sum_limits, sum_limits

EFFORT = [300.0, 300.0, 250.0, 300.0, 300.0, 250.0]  # the exo URDF's hip, knee, ankle limits


@dataclasses.dataclass
class Gains:
    c1: object
    c2: object

    def replace(self, **changes):
        return dataclasses.replace(self, **changes)


def test_the_exo_states_the_effort_limits_for_both_twistings():
    for law in ("twisting", "twisting_implicit"):
        [(names, limits)] = sum_limits(get_robot("exo"), law)
        assert names == ("c1", "c2")
        np.testing.assert_array_equal(limits, EFFORT)
    assert sum_limits(get_robot("exo"), "smc") == []


def test_a_sum_over_a_joints_limit_is_projected_onto_it_keeping_the_ratio():
    rules = [(("c1", "c2"), np.array([300.0, 250.0]))]
    at_limit = Gains([200.0, 150.0], [100.0, 100.0])
    assert project_sum_limits(rules, at_limit) is at_limit  # exactly at the limit: untouched
    # Joint 1 sums 160 + 100 = 260 > 250: both scaled by 250 / 260; joint 0 (300) stays. The
    # scalar c2 becomes per joint.
    projected = project_sum_limits(rules, Gains([200.0, 160.0], 100.0))
    np.testing.assert_allclose(projected.c1, [200.0, 160.0 * 250 / 260], rtol=1e-15)
    np.testing.assert_allclose(projected.c2, [100.0, 100.0 * 250 / 260], rtol=1e-15)


@pytest.mark.parametrize("key", ["c1", "c1+", "c1+c1", "+c2"])
def test_a_rule_key_must_name_distinct_gains(key):
    with pytest.raises(ValueError, match="two or more distinct gain names"):
        parse_sum(key)


def test_the_exo_cost_projects_a_twisting_candidate_over_the_limits_and_keeps_its_defaults():
    cost = exo_cost("twisting", ("c1", "c2"), torso=(), duration=0.1)
    default = cost.default_x()  # means of the per-joint defaults, their sums at the limits
    gains, _ = cost.split(default)
    base = get_robot("exo").gains("twisting")
    np.testing.assert_allclose(gains.c1, base.c1, rtol=1e-15)
    np.testing.assert_allclose(np.add(gains.c1, gains.c2), [299.7, 300.0, 249.8, 299.7, 299.6,
                                                            249.7])
    # Both means 1 % up put every joint over its limit (e.g. the first hip, 208 + 91.7 =
    # 299.7, at 302.697): each lands on it, c1 / c2 as in the defaults.
    gains, _ = cost.split(default * 1.01)
    np.testing.assert_allclose(np.add(gains.c1, gains.c2), EFFORT, rtol=1e-14)
    np.testing.assert_allclose(np.divide(gains.c1, gains.c2), np.divide(base.c1, base.c2),
                               rtol=1e-14)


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
