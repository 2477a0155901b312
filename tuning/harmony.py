"""Harmony search (Geem, Kim & Loganathan 2001), improvising a batch of harmonies at a time.

The harmony memory holds ``memory_size`` points and their costs, filled at random in the box by
the first iteration; given a ``start`` point, the first member is that point (the others
stay random), so the memory's best, which never gets worse, is at least as good as the start.
With a ``spread`` too, the other members are drawn around the start instead, each dimension
scaled by ``1 + spread * U(-1, 1)`` (clipped to the box): a search from a known good point
then improvises from its neighbours, not from random points that a small budget cannot repair.
Each later iteration improvises ``batch`` new harmonies from the current
memory, dimension by dimension: with probability ``hmcr`` (harmony memory considering rate) the
value is taken from a random member of the memory and, with probability ``par`` (pitch adjusting
rate), moved by ``bandwidth * (upper - lower) * U(-1, 1)``; otherwise it is drawn uniformly in
the box; the result is clipped to the box. With ``pitch = "value"`` the move is
``bandwidth * |value| * U(-1, 1)`` instead, the value scaled by ``1 + bandwidth * U(-1, 1)`` as
the spread scales the start: in a box far wider than the point (a gain of 5 in ``[0, 2000]``)
the range's step jumps across the neighbourhood a local search means to explore; a value of 0
then moves only by a random draw. The whole batch is evaluated at once, then each new
harmony, in order, replaces the worst member if it is strictly better. With ``batch = 1`` this is
Geem's sequential algorithm; a larger batch trades a little memory freshness for a batch that
parallel workers evaluate together.

Defaults: ``memory_size = 20``, ``hmcr = 0.9``, ``par = 0.3``, ``bandwidth = 0.05`` (of the
range), inside the usual ranges of Geem's papers (HMCR 0.7-0.95, PAR 0.1-0.5), and
``improvisations = 980`` in batches of 20, so the default search costs 1000 evaluations like the
arm paper's PSO (Table 2: 20 x 50).
"""

import math

import numpy as np

from smclab.tuning.evaluate import check_bounds, check_start
from smclab.tuning.search import check_count, run_search

__all__ = ["PITCHES", "HarmonySearch", "improvise", "minimize"]

#: What a pitch adjustment's step scales with: the dimension's range, or the value itself.
PITCHES = ("range", "value")


def improvise(memory, draws, *, hmcr, par, bandwidth, lower, upper, pitch="range"):
    """New harmonies from ``memory`` ((hms, d)) and uniform ``draws``; returns ``(m, d)``.

    ``draws`` holds five ``(m, d)`` arrays of ``U[0, 1)`` numbers: memory-or-random choice,
    member choice, pitch-adjust choice, pitch step and random value. ``pitch`` scales the
    pitch step by each dimension's range (``"range"``) or by the value's magnitude
    (``"value"``).
    """
    consider, member, adjust, step, fresh = draws
    hms, d = memory.shape
    span = upper - lower
    picks = np.minimum((member * hms).astype(int), hms - 1)
    from_memory = memory[picks, np.arange(d)]
    value = np.where(consider < hmcr, from_memory, lower + fresh * span)
    scale = span if pitch == "range" else np.abs(value)
    shift = bandwidth * scale * (2.0 * step - 1.0)
    value = np.where((consider < hmcr) & (adjust < par), value + shift, value)
    return np.clip(value, lower, upper)


def _rate(name, value):
    value = float(value)
    if not 0.0 <= value <= 1.0:
        raise ValueError(f"{name} must be in [0, 1], got {value!r}")
    return value


class HarmonySearch:
    """The harmony-search strategy driven by :func:`smclab.tuning.search.run_search`.

    Parameters are those of :func:`minimize`.
    """

    name = "hs"

    def __init__(self, bounds, *, memory_size=20, improvisations=980, batch=20, hmcr=0.9,
                 par=0.3, bandwidth=0.05, start=None, spread=None, pitch="range"):
        self.lower, self.upper = check_bounds(bounds)
        self.start = None if start is None else check_start(start, self.lower, self.upper)
        self.spread = None if spread is None else float(spread)
        if self.spread is not None:
            if self.start is None:
                raise ValueError("spread needs a start point (--start or --start-at-defaults)")
            if not (math.isfinite(self.spread) and 0 < self.spread <= 1):
                raise ValueError(f"spread must be in (0, 1], got {spread!r}")
        self.memory_size = check_count("memory_size (population)", memory_size, 2)
        self.improvisations = check_count("improvisations", improvisations, 1)
        self.batch = check_count("batch", batch, 1)
        self.hmcr = _rate("hmcr", hmcr)
        self.par = _rate("par", par)
        self.bandwidth = float(bandwidth)
        if not (math.isfinite(self.bandwidth) and self.bandwidth > 0):
            raise ValueError(f"bandwidth must be finite and > 0, got {bandwidth!r}")
        if pitch not in PITCHES:
            raise ValueError(f"pitch must be one of {', '.join(PITCHES)}, got {pitch!r}")
        self.pitch = pitch
        self.iterations = 1 + math.ceil(self.improvisations / self.batch)
        self.memory = self.memory_cost = None

    def settings(self):
        """The parameters, JSON-friendly (``start``, ``spread`` and a ``pitch`` other than
        ``"range"`` only when given: a search started at random has no ``start`` in its
        identity, and Geem's range-scaled pitch keeps the identity it always had)."""
        settings = {"memory_size": self.memory_size, "improvisations": self.improvisations,
                    "batch": self.batch, "hmcr": self.hmcr, "par": self.par,
                    "bandwidth": self.bandwidth, "iterations": self.iterations}
        if self.start is not None:
            settings["start"] = self.start.tolist()
        if self.spread is not None:
            settings["spread"] = self.spread
        if self.pitch != "range":
            settings["pitch"] = self.pitch
        return settings

    def batch_size(self, iteration):
        """Candidates of ``iteration``: the memory, then batches (the last may be short)."""
        if iteration == 0:
            return self.memory_size
        return min(self.batch, self.improvisations - (iteration - 1) * self.batch)

    def ask(self, rng, iteration):
        """The initial memory (its first member the start, if any, the others around it with
        a spread), or a batch improvised from the current memory."""
        d = self.lower.size
        if iteration == 0:
            # Draw every member, so a start changes no other member's draw.
            draws = rng.random((self.memory_size, d))
            memory = self.lower + draws * (self.upper - self.lower)
            if self.spread is not None:
                scale = 1.0 + self.spread * (2.0 * draws - 1.0)
                memory = np.clip(self.start * scale, self.lower, self.upper)
            if self.start is not None:
                memory[0] = self.start
            return memory
        draws = rng.random((5, self.batch_size(iteration), d))
        return improvise(self.memory, draws, hmcr=self.hmcr, par=self.par,
                         bandwidth=self.bandwidth, lower=self.lower, upper=self.upper,
                         pitch=self.pitch)

    def tell(self, candidates, costs):
        """Fill the memory, or let each new harmony replace the worst member if better."""
        costs = np.asarray(costs, dtype=float)
        if self.memory is None:
            self.memory, self.memory_cost = np.array(candidates, dtype=float), costs.copy()
            return
        for x, c in zip(candidates, costs):
            worst = int(np.argmax(self.memory_cost))
            if c < self.memory_cost[worst]:
                self.memory[worst] = x
                self.memory_cost[worst] = c

    def best(self):
        """``(best harmony, its cost)``; the first member wins a tie."""
        i = int(np.argmin(self.memory_cost))
        return self.memory[i].copy(), float(self.memory_cost[i])

    def get_state(self):
        """The memory and its costs."""
        return {"memory": self.memory, "memory_cost": self.memory_cost}

    def state_shapes(self):
        """The shape of each array of :meth:`get_state` (to check a checkpoint)."""
        return {"memory": (self.memory_size, self.lower.size),
                "memory_cost": (self.memory_size,)}

    def set_state(self, state):
        """Restore :meth:`get_state`'s arrays."""
        self.memory = np.array(state["memory"], dtype=float)
        self.memory_cost = np.array(state["memory_cost"], dtype=float)


def minimize(cost, bounds, *, seed, executor=None, checkpoint=None, progress=True, problem=None,
             memory_size=20, improvisations=980, batch=20, hmcr=0.9, par=0.3, bandwidth=0.05,
             start=None, spread=None, pitch="range"):
    """Minimise ``cost`` over the box ``bounds`` with harmony search.

    Parameters
    ----------
    cost, bounds, seed, executor, checkpoint, progress, problem
        As for :func:`smclab.tuning.pso.minimize`.
    memory_size : int
        Harmony memory size (HMS), at least 2; the first iteration evaluates it.
    improvisations : int
        New harmonies after the memory (at least 1); evaluations = memory_size + improvisations.
    batch : int
        Harmonies improvised from one memory state and evaluated together.
    hmcr, par : float
        Harmony memory considering rate and pitch adjusting rate, in [0, 1].
    bandwidth : float
        Pitch-adjustment half-width as a fraction of each dimension's range, or of the value
        with ``pitch = "value"``.
    start : array_like, optional
        A point the initial memory holds as its first member (e.g. the untuned gains), so the
        result costs no more than it; inside ``bounds`` (else ``ValueError``). ``None``: the
        whole memory is random (Geem's algorithm).
    spread : float, optional
        With ``start``: the other initial members are the start with each dimension scaled by
        ``1 + spread * U(-1, 1)``, clipped to ``bounds``; in ``(0, 1]``. ``None``: uniform in
        the box.
    pitch : {"range", "value"}
        What the pitch step scales with: each dimension's range (Geem's) or the value's
        magnitude.

    Returns
    -------
    OptimizationResult
        ``history`` holds the best cost after each batch (the memory's first).
    """
    strategy = HarmonySearch(bounds, memory_size=memory_size, improvisations=improvisations,
                             batch=batch, hmcr=hmcr, par=par, bandwidth=bandwidth, start=start,
                             spread=spread, pitch=pitch)
    return run_search(strategy, cost, bounds, seed=seed, executor=executor,
                      checkpoint=checkpoint, progress=progress, problem=problem)
