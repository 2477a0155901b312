"""Constriction particle swarm optimisation, as the arm paper (eqs. 11-14, Table 2).

Per particle ``i`` and dimension ``d`` (eq. 11)::

    v_id <- w v_id + k1 r1_id (pBest_id - x_id) + k2 r2_id (gBest_d - x_id)
    v_id <- clip(v_id, -vmax_d, vmax_d)
    x_id <- clip(x_id + v_id, lower_d, upper_d)

with ``r1, r2 ~ U[0, 1)`` drawn afresh each iteration and the constriction coefficients of
eqs. 13-14, ``w = chi``, ``k1 = chi phi1``, ``k2 = chi phi2`` (see :func:`constriction`). The
paper does not say how positions leaving the box are treated; here they are clipped to it (the
velocity is kept). Positions start uniform in the box and velocities uniform in
``[-vmax, vmax]`` (the paper: "random vectors"); given a ``start`` point, the first particle
starts there instead (its velocity stays random), so gBest is never worse than the start.
Iteration 1 evaluates the initial swarm, each later one the moved swarm, so
``population * iterations`` evaluations in all (Table 2: 20 x 50).
"""

import math

import numpy as np

from smclab.tuning.evaluate import check_bounds, check_start
from smclab.tuning.search import check_count, run_search

__all__ = ["PAPER", "ParticleSwarm", "constriction", "minimize", "pso_step"]

#: The arm paper's PSO settings (Table 2); bounds [0, 35] come with the gains.
PAPER = {"population": 20, "iterations": 50, "vmax": 3.0, "w": 0.7298, "k1": 1.4962,
         "k2": 1.4962}


def constriction(phi1=2.05, phi2=2.05):
    """``(w, k1, k2)`` of Clerc's constriction (arm paper eqs. 13-14) for ``phi1 + phi2 > 4``.

    ``chi = 2 / (phi - 2 + sqrt(phi^2 - 4 phi))``, ``w = chi``, ``k1 = chi phi1``,
    ``k2 = chi phi2``; ``phi1 = phi2 = 2.05`` give Table 2's 0.7298, 1.4962, 1.4962.
    """
    phi = float(phi1) + float(phi2)
    if not phi > 4:
        raise ValueError(f"constriction needs phi1 + phi2 > 4, got {phi!r}")
    chi = 2.0 / (phi - 2.0 + math.sqrt(phi * phi - 4.0 * phi))
    return chi, chi * float(phi1), chi * float(phi2)


def pso_step(x, v, pbest, gbest, r1, r2, *, w, k1, k2, vmax, lower, upper):
    """One velocity and position update (eq. 11) of a whole swarm; returns ``(x, v)``.

    ``x, v, pbest, r1, r2`` are ``(population, d)``; ``gbest, vmax, lower, upper`` broadcast.
    """
    v = w * v + k1 * r1 * (pbest - x) + k2 * r2 * (gbest - x)
    v = np.clip(v, -vmax, vmax)
    x = np.clip(x + v, lower, upper)
    return x, v


def _finite(name, value, minimum=None, strict=False):
    array = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if minimum is not None and (np.any(array <= minimum) if strict else np.any(array < minimum)):
        raise ValueError(f"{name} must be {'>' if strict else '>='} {minimum}, got {value!r}")
    return array


class ParticleSwarm:
    """The PSO strategy driven by :func:`smclab.tuning.search.run_search`.

    Parameters are those of :func:`minimize`.
    """

    name = "pso"

    def __init__(self, bounds, *, population=20, iterations=50, vmax=3.0, w=0.7298, k1=1.4962,
                 k2=1.4962, start=None):
        self.lower, self.upper = check_bounds(bounds)
        self.start = None if start is None else check_start(start, self.lower, self.upper)
        self.population = check_count("population", population, 2)
        self.iterations = check_count("iterations", iterations, 1)
        vmax = _finite("vmax", vmax, 0.0, strict=True)
        if vmax.ndim > 1 or vmax.size not in (1, self.lower.size):
            raise ValueError(f"vmax must be a scalar or one value per dimension "
                             f"({self.lower.size}), got {vmax.tolist()!r}")
        self.vmax = np.broadcast_to(vmax, self.lower.shape).astype(float)
        self.w = float(_finite("w", w, 0.0))
        self.k1 = float(_finite("k1", k1, 0.0))
        self.k2 = float(_finite("k2", k2, 0.0))
        self.x = self.v = self.pbest = self.pbest_cost = None

    def settings(self):
        """The parameters, JSON-friendly (``start`` only when given, as for harmony
        search)."""
        vmax = self.vmax.tolist()
        settings = {"population": self.population, "iterations": self.iterations,
                    "vmax": vmax[0] if len(set(vmax)) == 1 else vmax,
                    "w": self.w, "k1": self.k1, "k2": self.k2}
        if self.start is not None:
            settings["start"] = self.start.tolist()
        return settings

    def batch_size(self, iteration):
        """Candidates evaluated in ``iteration``: the whole swarm."""
        return self.population

    def ask(self, rng, iteration):
        """The swarm's positions for ``iteration`` (initial, then moved by eq. 11)."""
        shape = (self.population, self.lower.size)
        if iteration == 0:
            self.x = self.lower + rng.random(shape) * (self.upper - self.lower)
            self.v = rng.uniform(-self.vmax, self.vmax, shape)
            if self.start is not None:
                self.x[0] = self.start
        else:
            r1 = rng.random(shape)
            r2 = rng.random(shape)
            gbest = self.pbest[int(np.argmin(self.pbest_cost))]
            self.x, self.v = pso_step(self.x, self.v, self.pbest, gbest, r1, r2, w=self.w,
                                      k1=self.k1, k2=self.k2, vmax=self.vmax,
                                      lower=self.lower, upper=self.upper)
        return self.x.copy()

    def tell(self, candidates, costs):
        """Update each particle's best (strict improvement) from the batch's costs."""
        costs = np.asarray(costs, dtype=float)
        if self.pbest is None:
            self.pbest, self.pbest_cost = np.array(candidates, dtype=float), costs.copy()
            return
        better = costs < self.pbest_cost
        self.pbest[better] = candidates[better]
        self.pbest_cost[better] = costs[better]

    def best(self):
        """``(gBest, its cost)``; the first particle wins a tie."""
        i = int(np.argmin(self.pbest_cost))
        return self.pbest[i].copy(), float(self.pbest_cost[i])

    def get_state(self):
        """Arrays that, with the generator, determine the rest of the search."""
        return {"x": self.x, "v": self.v, "pbest": self.pbest, "pbest_cost": self.pbest_cost}

    def state_shapes(self):
        """The shape of each array of :meth:`get_state` (to check a checkpoint)."""
        swarm = (self.population, self.lower.size)
        return {"x": swarm, "v": swarm, "pbest": swarm, "pbest_cost": (self.population,)}

    def set_state(self, state):
        """Restore :meth:`get_state`'s arrays."""
        for key in ("x", "v", "pbest", "pbest_cost"):
            setattr(self, key, np.array(state[key], dtype=float))


def minimize(cost, bounds, *, seed, executor=None, checkpoint=None, progress=True, problem=None,
             population=20, iterations=50, vmax=3.0, w=0.7298, k1=1.4962, k2=1.4962,
             start=None):
    """Minimise ``cost`` over the box ``bounds`` with constriction PSO.

    Defaults are the arm paper's Table 2 (population 20, 50 iterations, ``vmax = 3``,
    ``w = 0.7298``, ``k1 = k2 = 1.4962``, i.e. ``chi = 0.7298``, ``phi1 = phi2 = 2.05``).

    Parameters
    ----------
    cost : callable
        ``cost(x) -> float`` for a 1-D array ``x``; a call that raises or returns a non-finite
        value costs ``inf`` and is counted in ``failed``. Picklable when ``executor`` runs it in
        other processes.
    bounds : (lower, upper)
        The search box, two equally long sequences of finite numbers, ``lower < upper``.
    seed : int
        Seeds the one random generator of the search.
    executor : concurrent.futures.Executor, optional
        Evaluates each iteration's swarm as one batch (``ProcessPoolExecutor``, a Dask client's
        ``get_executor()`` ...); ``None`` evaluates in this process. The result does not depend
        on it.
    checkpoint : path-like, optional
        Resume from this file if it exists; it is rewritten atomically after every iteration.
    progress : bool
        A progress bar per evaluation with the best cost, drawn only on a terminal.
    problem : JSON-serialisable, optional
        Describes the cost in the checkpoint, so a checkpoint of another problem is refused.
    population : int
        Particles, at least 2.
    iterations : int
        Swarm evaluations, at least 1 (the first is the initial swarm).
    vmax : float or array
        Velocity limit, per dimension or for all.
    w, k1, k2 : float
        Inertia weight and cognitive and social factors (:func:`constriction` derives them).
    start : array_like, optional
        Where the first particle starts (e.g. the untuned gains), so the result costs no more
        than it; inside ``bounds`` (else ``ValueError``). ``None``: every particle starts at
        random, as the paper's.

    Returns
    -------
    OptimizationResult

    Raises
    ------
    ValueError
        For bad bounds, counts, coefficients, seed or start, or a checkpoint of another search.
    """
    strategy = ParticleSwarm(bounds, population=population, iterations=iterations, vmax=vmax,
                             w=w, k1=k1, k2=k2, start=start)
    return run_search(strategy, cost, bounds, seed=seed, executor=executor,
                      checkpoint=checkpoint, progress=progress, problem=problem)
