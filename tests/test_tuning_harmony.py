"""Harmony search: improvisation by hand, memory replacement, convergence, validation."""

import numpy as np
import pytest

from smclab.tuning import harmony


def sphere(x):
    return float(np.sum((np.asarray(x) - 0.7) ** 2))


def test_improvise_against_hand_computation():
    memory = np.array([[1.0, 2.0], [2.0, 20.0], [3.0, 30.0]])
    lower, upper = np.array([0.0, 0.0]), np.array([4.0, 40.0])
    # Row 0: both from memory (member 2 and 0), dim 0 pitch-adjusted by +0.5 * 0.1 * 4.
    # Row 1: dim 0 random (0.25 of the range), dim 1 from member 1, adjusted by -1 * 0.1 * 40,
    # inside the box; row 2 dim 1 (member 0) pushed to 2 - 4 < 0 and clipped to 0.
    consider = np.array([[0.1, 0.2], [0.95, 0.5], [0.0, 0.0]])
    member = np.array([[0.9, 0.1], [0.0, 0.5], [0.0, 0.0]])
    adjust = np.array([[0.1, 0.9], [0.0, 0.2], [0.9, 0.0]])
    step = np.array([[0.75, 0.0], [0.0, 0.0], [0.0, 0.0]])
    fresh = np.array([[0.0, 0.0], [0.25, 0.0], [0.0, 0.0]])
    out = harmony.improvise(memory, (consider, member, adjust, step, fresh), hmcr=0.9, par=0.3,
                            bandwidth=0.1, lower=lower, upper=upper)
    np.testing.assert_allclose(out, [[3.0 + 0.2, 2.0], [1.0, 20.0 - 4.0], [1.0, 0.0]])


def test_a_value_pitch_steps_by_the_value_not_the_range():
    memory = np.array([[5.0, -0.5], [0.0, 2.0]])
    lower, upper = np.array([0.0, -1.0]), np.array([2000.0, 3.0])
    # Every value from memory and pitch-adjusted; step 0.75 -> +0.5, step 0.0 -> -1. Row 0:
    # 5 + 0.5 * 0.1 * 5 and -0.5 - 1 * 0.1 * 0.5; row 1: member 1's 0 stays 0, 2 + 0.5 * 0.2.
    consider, adjust = np.zeros((2, 2)), np.zeros((2, 2))
    member = np.array([[0.0, 0.0], [0.9, 0.9]])
    step = np.array([[0.75, 0.0], [0.0, 0.75]])
    draws = (consider, member, adjust, step, np.zeros((2, 2)))
    out = harmony.improvise(memory, draws, hmcr=0.9, par=0.3, bandwidth=0.1, lower=lower,
                            upper=upper, pitch="value")
    np.testing.assert_allclose(out, [[5.25, -0.55], [0.0, 2.1]], rtol=0, atol=1e-15)
    # The range's step moves the gain of 5 by +0.5 * 0.1 * 2000, and member 1's 0 by -200,
    # clipped to the box's floor.
    ranged = harmony.improvise(memory, draws, hmcr=0.9, par=0.3, bandwidth=0.1, lower=lower,
                               upper=upper)
    np.testing.assert_allclose(ranged, [[105.0, -0.9], [0.0, 2.2]], rtol=0, atol=1e-15)


def test_the_pitch_is_range_by_default_and_named_only_when_not():
    bounds = ([0.0], [2.0])
    assert harmony.HarmonySearch(bounds).pitch == "range"
    assert "pitch" not in harmony.HarmonySearch(bounds).settings()
    assert harmony.HarmonySearch(bounds, pitch="value").settings()["pitch"] == "value"
    with pytest.raises(ValueError, match="pitch must be one of range, value, got 'box'"):
        harmony.HarmonySearch(bounds, pitch="box")


class Recorder:
    def __init__(self, fn=sphere):
        self.calls, self.fn = [], fn

    def __call__(self, x):
        self.calls.append(np.array(x))
        return self.fn(x)


def test_batch_replaces_worst_when_strictly_better():
    search = harmony.HarmonySearch(([0.0], [10.0]), memory_size=3, improvisations=3, batch=3)
    search.tell(np.array([[1.0], [2.0], [3.0]]), np.array([1.0, 5.0, 3.0]))
    search.tell(np.array([[4.0], [5.0], [6.0]]), np.array([4.0, 5.0, 0.5]))
    # 4.0 replaces the 5.0 member; 5.0 is not better than the worst (now 4.0); 0.5 replaces 4.0.
    np.testing.assert_array_equal(search.memory[:, 0], [1.0, 6.0, 3.0])
    np.testing.assert_array_equal(search.memory_cost, [1.0, 0.5, 3.0])
    assert search.best() == (pytest.approx([6.0]), 0.5)


def test_iterations_and_evaluations_count():
    cost = Recorder()
    result = harmony.minimize(cost, ([-1.0], [1.0]), seed=0, memory_size=4, improvisations=10,
                              batch=4, progress=False)
    assert result.evaluations == 14 == len(cost.calls)
    assert len(result.history) == 4  # memory, then batches of 4, 4 and 2
    assert result.parameters["iterations"] == 4
    assert all(a >= b for a, b in zip(result.history, result.history[1:]))
    assert result.cost == min(sphere(x) for x in cost.calls)


def test_finds_quadratic_minimum():
    result = harmony.minimize(sphere, ([-5.0] * 3, [5.0] * 3), seed=3, bandwidth=0.01,
                              improvisations=3000, progress=False)
    np.testing.assert_allclose(result.x, 0.7, atol=0.05)
    assert result.cost < 2e-3


@pytest.mark.parametrize("kwargs, message", [
    ({"bounds": ([2.0, 0.0], [1.0, 1.0])}, "not below upper"),
    ({"bounds": ([np.nan], [1.0])}, "finite"),
    ({"memory_size": 1}, "memory_size \\(population\\) must be an integer >= 2"),
    ({"improvisations": 0}, "improvisations must be an integer >= 1"),
    ({"hmcr": 1.5}, "hmcr must be in \\[0, 1\\]"),
    ({"bandwidth": -0.1}, "bandwidth must be finite and > 0"),
])
def test_bad_input_raises_before_evaluating(kwargs, message):
    cost = Recorder()
    args = {"bounds": ([0.0], [1.0]), "seed": 0, "progress": False} | kwargs
    with pytest.raises(ValueError, match=message):
        harmony.minimize(cost, **args)
    assert cost.calls == []


def test_a_start_at_the_optimum_is_returned_exactly_and_is_in_the_first_batch():
    start = np.array([0.7, 0.7])
    cost = Recorder()
    result = harmony.minimize(cost, ([-1.0] * 2, [1.0] * 2), seed=1, memory_size=4,
                              improvisations=8, batch=4, progress=False, start=start)
    np.testing.assert_array_equal(cost.calls[0], start)  # the memory's first member
    assert result.cost == 0.0 and np.array_equal(result.x, start)
    assert result.history == [0.0] * 3 and result.parameters["start"] == [0.7, 0.7]
    # Only the first member changes: the rest of the memory is the unseeded search's.
    random = Recorder()
    harmony.minimize(random, ([-1.0] * 2, [1.0] * 2), seed=1, memory_size=4,
                     improvisations=8, batch=4, progress=False)
    np.testing.assert_array_equal(cost.calls[1:4], random.calls[1:4])
    assert not np.array_equal(random.calls[0], start) and "start" not in harmony.HarmonySearch(
        ([0.0], [1.0])).settings()


def test_a_start_is_never_beaten_by_a_worse_memory():
    # Far from the optimum the start may be replaced, but the best never rises above it.
    start = np.array([-0.9])
    result = harmony.minimize(sphere, ([-1.0], [1.0]), seed=0, memory_size=3,
                              improvisations=6, batch=3, progress=False, start=start)
    assert result.history[0] <= sphere(start) and result.cost <= sphere(start)


@pytest.mark.parametrize("start, message", [
    ([0.5, 1.5], r"start value 1.5 of dimension 1 lies outside its search bounds \[0, 1\]"),
    ([0.5, np.nan], "start value nan of dimension 1"),
    ([0.5], r"start must hold 2 values"),
])
def test_a_start_outside_the_box_is_refused_not_clipped(start, message):
    cost = Recorder()
    with pytest.raises(ValueError, match=message):
        harmony.minimize(cost, ([0.0, 0.0], [1.0, 1.0]), seed=0, progress=False, start=start)
    assert cost.calls == []


def test_a_spread_draws_the_initial_memory_around_the_start():
    lower, upper = np.array([0.0, -1.0]), np.array([10.0, 1.0])
    start = np.array([4.0, -0.5])
    search = harmony.HarmonySearch((lower, upper), memory_size=5, improvisations=1, batch=1,
                                   start=start, spread=0.25)
    memory = search.ask(np.random.Generator(np.random.PCG64(7)), 0)
    draws = np.random.Generator(np.random.PCG64(7)).random((5, 2))  # the same draws, by hand
    np.testing.assert_array_equal(memory[0], start)
    np.testing.assert_allclose(memory[1:], start * (1.0 + 0.25 * (2.0 * draws[1:] - 1.0)),
                               rtol=0, atol=1e-15)
    assert np.all(np.abs(memory / start - 1.0) <= 0.25)
    assert search.settings()["spread"] == 0.25
    assert "spread" not in harmony.HarmonySearch((lower, upper), start=start).settings()


@pytest.mark.parametrize("kwargs, message", [
    ({"spread": 0.2}, "spread needs a start point"),
    ({"spread": 0.0, "start": [1.0]}, r"spread must be in \(0, 1\], got 0.0"),
    ({"spread": 1.5, "start": [1.0]}, r"spread must be in \(0, 1\], got 1.5"),
])
def test_a_bad_spread_is_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        harmony.HarmonySearch(([0.0], [2.0]), **kwargs)
