"""What a build computes once per process: cached objects are read-only, and a build from the
cache equals one from scratch bitwise."""

import numpy as np
import pytest
from pydrake.symbolic import Expression, Variable, if_then_else
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams.robots import get_robot
from smclab.models.plants import make_exo_plant, make_nao_plant
from smclab.planning.nao.schedule import support_share
from smclab.planning.nao.turning import yaw_jacobian
from smclab.planning.nao.walk import WalkParameters, _cached_plan, plan_walk
from smclab.systems.contact_cop import _sphere_heights, contact_count, foot_spheres
from smclab.tuning.costs import tracking_cost

_SHORT = WalkParameters(num_steps=2)


def _arrays(plan):
    return {name: value for name, value in vars(plan).items() if isinstance(value, np.ndarray)}


def test_a_cached_walk_plan_is_read_only_and_equals_a_fresh_one():
    plan_walk.cache_clear()
    first = plan_walk("straight", _SHORT, ground_height=0.0015)
    second = plan_walk("straight", _SHORT, ground_height=0.0015)
    assert second is not first and second.trajectory is not first.trajectory
    for name, value in _arrays(second).items():
        assert value is _arrays(first)[name]  # shared, so no caller may write it
        with pytest.raises(ValueError, match="read-only"):
            value[...] = 0.0
    plan_walk.cache_clear()
    fresh = plan_walk("straight", _SHORT, ground_height=0.0015)
    for name, value in _arrays(fresh).items():
        np.testing.assert_array_equal(value, _arrays(first)[name], strict=True)
    t = np.linspace(0.0, fresh.duration, 57)
    np.testing.assert_array_equal(np.hstack([first.trajectory.value(s) for s in t]),
                                  np.hstack([fresh.trajectory.value(s) for s in t]))
    other = plan_walk("straight", _SHORT, ground_height=0.0)  # another key: its own plan
    assert not np.array_equal(other.torso, first.torso)


def test_plan_walk_refuses_params_that_are_not_walk_parameters():
    with pytest.raises(ValueError, match="params must be a WalkParameters"):
        plan_walk("straight", {"num_steps": 2})


def test_a_cached_yaw_jacobian_is_read_only_and_equals_a_fresh_one():
    walk = plan_walk("straight", _SHORT)
    plant = make_nao_plant(None, 1e-3)
    share = support_share(walk.times, walk.swing)
    yaw_jacobian.cache_clear()
    first = yaw_jacobian(walk, plant, share)
    assert yaw_jacobian(walk, plant, share) is first
    with pytest.raises(ValueError, match="read-only"):
        first[0, 0] = 1.0
    again = yaw_jacobian(walk, make_nao_plant(None, 1e-3), share)  # another plant: computed
    assert again is not first
    np.testing.assert_array_equal(again, first, strict=True)
    shifted = yaw_jacobian(walk, plant, np.clip(share + 0.25, 0.0, 1.0))  # another share
    assert not np.array_equal(shifted, first)


def test_the_contact_count_chain_equals_the_sum_of_its_spheres():
    builder = DiagramBuilder()
    plant = make_exo_plant(1e-3, builder)
    scene_graph = next(s for s in builder.GetSystems() if "SceneGraph" in type(s).__name__)
    spheres = foot_spheres(plant, scene_graph, get_robot("exo").feet)
    q = [Variable(f"q{k}") for k in range(plant.num_positions())]
    rng = np.random.default_rng(1)
    for heights in _sphere_heights(plant, spheres, q):
        chain = contact_count(heights, 5e-5)
        total = sum((if_then_else(z < r - 5e-5, 1.0, 0.0) for z, r in heights), Expression(0.0))
        seen = set()
        for _ in range(200):
            env = dict(zip(q, rng.normal(scale=0.4, size=len(q))))
            env[q[1]] = 0.0  # q[1] is the base height, which every sphere height adds
            low = np.mean([z.Evaluate(env) for z, _ in heights])
            env[q[1]] = 0.015 - low + rng.normal(scale=0.03)  # spheres above and below
            value = chain.Evaluate(env)
            assert value == total.Evaluate(env)
            assert value == sum(z.Evaluate(env) < r - 5e-5 for z, r in heights)
            seen.add(value)
        assert seen == {0.0, 1.0, 2.0}


def test_the_second_nao_evaluation_in_a_process_equals_the_first():
    cost = tracking_cost("nao", "pd", duration=0.3)
    x = get_robot("nao").gains("pd").to_vector(cost.names)
    plan_walk.cache_clear()
    yaw_jacobian.cache_clear()
    first = cost(x)
    misses = _cached_plan.cache_info().misses
    second = cost(x)
    assert _cached_plan.cache_info().misses == misses  # the second build planned nothing
    assert second == first
