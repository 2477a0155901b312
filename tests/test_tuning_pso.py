"""Constriction PSO (arm paper eqs. 11-14): coefficients, one update by hand, convergence."""

import numpy as np
import pytest

from smclab.tuning import pso


def sphere(x):
    return float(np.sum((np.asarray(x) - 0.7) ** 2))


def rosenbrock(x):
    return float(100.0 * (x[1] - x[0] ** 2) ** 2 + (1.0 - x[0]) ** 2)


def test_constriction_gives_table_2():
    w, k1, k2 = pso.constriction(2.05, 2.05)
    assert w == pytest.approx(0.7298, abs=5e-5)
    assert k1 == pytest.approx(1.4962, abs=5e-5)
    assert k2 == pytest.approx(1.4962, abs=5e-5)
    assert pso.PAPER == {"population": 20, "iterations": 50, "vmax": 3.0, "w": 0.7298,
                         "k1": 1.4962, "k2": 1.4962}
    with pytest.raises(ValueError, match="phi1 \\+ phi2 > 4"):
        pso.constriction(2.0, 2.0)


def test_step_against_hand_computation():
    x = np.array([[1.0, 34.0]])
    v = np.array([[0.5, 2.0]])
    pbest = np.array([[2.0, 30.0]])
    gbest = np.array([4.0, 10.0])
    r1 = np.array([[0.25, 0.5]])
    r2 = np.array([[0.75, 0.1]])
    x_new, v_new = pso.pso_step(x, v, pbest, gbest, r1, r2, w=0.7298,
                                k1=1.4962, k2=1.4962, vmax=3.0,
                                lower=0.0, upper=35.0)
    # dimension 0: 0.7298*0.5 + 1.4962*0.25*(2-1) + 1.4962*0.75*(4-1) = 3.9805... -> vmax 3
    # dimension 1: 0.7298*2 + 1.4962*0.5*(30-34) + 1.4962*0.1*(10-34) = -5.0856... -> -3
    v0 = 0.7298 * 0.5 + 1.4962 * 0.25 * 1.0 + 1.4962 * 0.75 * 3.0
    v1 = 0.7298 * 2.0 + 1.4962 * 0.5 * -4.0 + 1.4962 * 0.1 * -24.0
    assert v0 > 3.0 and v1 < -3.0
    np.testing.assert_allclose(v_new, [[3.0, -3.0]])
    np.testing.assert_allclose(x_new, [[4.0, 31.0]])
    # Unclamped velocity, and a position clipped to the box.
    x_new, v_new = pso.pso_step(np.array([[34.0]]), np.array([[1.0]]), np.array([[34.0]]),
                                np.array([34.0]), np.array([[0.3]]), np.array([[0.3]]),
                                w=0.7298, k1=1.4962, k2=1.4962, vmax=3.0, lower=0.0, upper=35.0)
    np.testing.assert_allclose(v_new, [[0.7298]])
    np.testing.assert_allclose(x_new, [[34.7298]])
    x_new, _ = pso.pso_step(np.array([[34.0]]), np.array([[2.0]]), np.array([[34.0]]),
                            np.array([34.0]), np.array([[0.3]]), np.array([[0.3]]),
                            w=0.7298, k1=1.4962, k2=1.4962, vmax=3.0, lower=0.0, upper=35.0)
    np.testing.assert_allclose(x_new, [[35.0]])


class Recorder:
    """A cost that records what it was asked (in-process only)."""

    def __init__(self):
        self.calls = []

    def __call__(self, x):
        self.calls.append(np.array(x))
        return sphere(x)


def test_minimize_follows_eq_11_with_its_generator():
    lower, upper = np.array([0.0, -1.0]), np.array([35.0, 2.0])
    cost = Recorder()
    result = pso.minimize(cost, (lower, upper), seed=7, population=3, iterations=2,
                          progress=False)
    rng = np.random.Generator(np.random.PCG64(7))
    x0 = lower + rng.random((3, 2)) * (upper - lower)
    v0 = rng.uniform(-3.0, 3.0, (3, 2))
    f0 = np.array([sphere(x) for x in x0])
    gbest = x0[np.argmin(f0)]
    r1, r2 = rng.random((3, 2)), rng.random((3, 2))
    v1 = np.clip(0.7298 * v0 + 1.4962 * r1 * (x0 - x0) + 1.4962 * r2 * (gbest - x0), -3, 3)
    x1 = np.clip(x0 + v1, lower, upper)
    np.testing.assert_array_equal(np.array(cost.calls), np.vstack([x0, x1]))
    f1 = np.array([sphere(x) for x in x1])
    assert result.history == [f0.min(), min(f0.min(), f1.min())]
    assert result.evaluations == 6 and result.failed == 0
    all_x, all_f = np.vstack([x0, x1]), np.concatenate([f0, f1])
    np.testing.assert_array_equal(result.x, all_x[np.argmin(all_f)])


def test_finds_quadratic_and_rosenbrock_minimum():
    result = pso.minimize(sphere, ([-5.0] * 3, [5.0] * 3), seed=1, vmax=1.0, progress=False)
    np.testing.assert_allclose(result.x, 0.7, atol=1e-2)
    assert result.cost < 1e-4
    assert result.evaluations == 20 * 50 and len(result.history) == 50
    assert all(a >= b for a, b in zip(result.history, result.history[1:]))
    result = pso.minimize(rosenbrock, ([-2.0, -2.0], [2.0, 2.0]), seed=2, vmax=0.5,
                          iterations=150, progress=False)
    np.testing.assert_allclose(result.x, [1.0, 1.0], atol=2e-2)


@pytest.mark.parametrize("kwargs, message", [
    ({"bounds": ([1.0], [0.0])}, "not below upper"),
    ({"bounds": ([0.0], [np.inf])}, "finite"),
    ({"bounds": ([0.0, 1.0], [2.0])}, "equally long"),
    ({"population": 1}, "population must be an integer >= 2"),
    ({"iterations": 0}, "iterations must be an integer >= 1"),
    ({"vmax": 0.0}, "vmax must be > 0"),
    ({"w": np.nan}, "w must be finite"),
    ({"seed": -1}, "seed must be a non-negative integer"),
])
def test_bad_input_raises_before_evaluating(kwargs, message):
    cost = Recorder()
    args = {"bounds": ([0.0], [1.0]), "seed": 0, "progress": False} | kwargs
    with pytest.raises(ValueError, match=message):
        pso.minimize(cost, **args)
    assert cost.calls == []


def test_a_start_at_the_optimum_is_the_first_particle_and_the_result():
    start = np.array([0.7, 0.7])
    cost, random = Recorder(), Recorder()
    result = pso.minimize(cost, ([-1.0] * 2, [1.0] * 2), seed=3, population=4, iterations=3,
                          progress=False, start=start)
    pso.minimize(random, ([-1.0] * 2, [1.0] * 2), seed=3, population=4, iterations=3,
                 progress=False)
    np.testing.assert_array_equal(cost.calls[0], start)
    np.testing.assert_array_equal(cost.calls[1:4], random.calls[1:4])  # others as unseeded
    assert result.cost == 0.0 and np.array_equal(result.x, start)
    assert result.parameters["start"] == [0.7, 0.7]
    assert "start" not in pso.ParticleSwarm(([0.0], [1.0])).settings()


def test_a_start_outside_the_box_is_refused():
    with pytest.raises(ValueError, match=r"start value -2 of dimension 0 lies outside"):
        pso.minimize(sphere, ([-1.0], [1.0]), seed=0, progress=False, start=[-2.0])
