"""The arm's tuning cost: MRSE of a run with the candidate gains, picklable, named bounds."""

import math
import pickle

import numpy as np
import pytest

from smclab.analysis.metrics import mrse
from smclab.diagrams import SimulationDiverged, run
from smclab.systems.controllers import RiseGains, TwistingGains
from smclab.tuning.costs import TrackingCost, tracking_cost


def test_cost_is_the_mrse_of_the_run_with_those_gains():
    cost = tracking_cost("arm", "rise", ("ks", "alpha2"), duration=0.3)
    expected = mrse(run("arm", "rise", RiseGains().replace(ks=12.0, alpha2=7.5), duration=0.3,
                        progress=False))
    assert cost([12.0, 7.5]) == expected
    assert pickle.loads(pickle.dumps(cost)) == cost
    lower, upper = cost.bounds()
    np.testing.assert_array_equal(lower, [RiseGains.BOUNDS["ks"][0], RiseGains.BOUNDS["alpha2"][0]])
    np.testing.assert_array_equal(upper, [35.0, 35.0])


def test_a_run_checked_ten_times_is_the_run_checked_a_hundred_times():
    cost = tracking_cost("arm", "rise", duration=2.0)
    x = [20.0, 10.0, 25.0]
    checked = cost.run(x)
    default = run(cost.run_scenario(x), progress=False)  # simulate's 100 checks
    np.testing.assert_array_equal(checked.q, default.q)
    np.testing.assert_array_equal(checked.control, default.control)
    assert cost(x) == mrse(default)


def test_a_diverging_candidate_still_diverges_with_fewer_checks():
    cost = tracking_cost("arm", "rise", duration=1.0)
    unstable = [25.32 * 1.3, 16.7 * 1.3, 29.3 * 1.3]  # its torque passes 1e4 N m at t = 0.03 s
    with pytest.raises(SimulationDiverged) as diverged:
        cost(unstable)
    assert diverged.value.time <= 0.1  # stopped by the first check (or Drake's NaN) at the latest
    assert cost.safe(unstable) == math.inf


def test_default_names_are_the_papers():
    assert tracking_cost("arm", "rise").names == RiseGains.TUNABLE == ("ks", "beta1", "alpha2")
    assert tracking_cost("arm", "twisting").names == TwistingGains.TUNABLE == ("c1", "c2")
    assert tracking_cost("arm", "twisting").duration == 10.0


def test_invalid_candidate_raises_and_safe_gives_inf():
    cost = tracking_cost("arm", "twisting", duration=0.2)
    with pytest.raises(ValueError, match="c1"):
        cost([10.0, 20.0])  # twisting needs c1 > c2
    assert cost.safe([10.0, 20.0]) == math.inf
    assert math.isfinite(cost.safe([20.0, 10.0]))


@pytest.mark.parametrize("args, kwargs, message", [
    (("pid",), {}, "unknown controller 'pid'; valid: pd, rise, twisting"),
    (("rise", ("ks", "gamma")), {}, "unknown gain\\(s\\) gamma"),
    (("rise", ("ks", "ks")), {}, "repeat"),
    (("rise", ()), {}, "no gains"),
    (("rise",), {"duration": 0.0}, "duration"),
    (("rise",), {"duration": 1.0, "t_start": 1.0}, "t_start"),
])
def test_bad_arguments(args, kwargs, message):
    with pytest.raises(ValueError, match=message):
        tracking_cost("arm", *args, **kwargs)


def test_describe_is_json_friendly():
    assert TrackingCost("rise", ("ks",), 2.0).describe() == {
        "setup": "arm", "controller": "rise", "gains": ["ks"], "duration": 2.0, "t_start": 0.0}
