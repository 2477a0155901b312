"""The held-out pass of a robust search (``evaluate_seeds``) with a worker SIGKILLed mid-pass:
the lost walks run again and the rows are those of an undisturbed pass. No Drake here: the
pool's workers import this module to unpickle the cost."""

import dataclasses
import os
import signal

import pytest

from smclab.tuning import open_executor
from smclab.tuning.evaluate import WorkersLost
from smclab.tuning.robust import evaluate_seeds, robust_cost

#: Two points over three seeds each: six walks in one pass.
POINTS = [([0.5, -0.25], (0, 1, 2)), ([1.0, 0.0], (100, 101, 102))]


@dataclasses.dataclass(frozen=True)
class SeededKill:
    """A seeded bowl with ``details``, whose ``at``-th walk (counted over every process in
    ``counter``) SIGKILLs the process walking it; ``at=-1`` kills at every walk, ``0`` never."""

    counter: str
    at: int = 0
    seed: int = 0

    def details(self, x):
        fd = os.open(self.counter, os.O_WRONLY | os.O_APPEND | os.O_CREAT)
        try:
            os.write(fd, b"x")
            count = os.lseek(fd, 0, os.SEEK_CUR)  # this walk's own number
        finally:
            os.close(fd)
        if self.at == -1 or count == self.at:
            os.kill(os.getpid(), signal.SIGKILL)
        cost = (x[0] - 0.1 * self.seed) ** 2 + x[1] ** 2
        return {"cost": float(cost), "fell": self.seed == 101}


def test_a_worker_killed_in_the_held_out_pass_gives_the_undisturbed_rows(tmp_path):
    undisturbed = evaluate_seeds(robust_cost(SeededKill(str(tmp_path / "serial")), (0,)),
                                 POINTS)
    assert [[row["seed"] for row in rows] for rows in undisturbed] == [[0, 1, 2],
                                                                       [100, 101, 102]]
    assert undisturbed[1][0] == {"seed": 100, "cost": (1.0 - 10.0) ** 2, "fell": False}
    counter = tmp_path / "count"
    with open_executor(workers=2) as pool:
        rows = evaluate_seeds(robust_cost(SeededKill(str(counter), at=3), (0,)), POINTS, pool)
        assert pool.restarts == 1  # the broken pool was replaced once
    assert rows == undisturbed
    assert counter.stat().st_size > 6  # the lost walks were run again


def test_workers_lost_beyond_the_retries_in_the_held_out_pass_is_a_clear_error(tmp_path):
    cost = robust_cost(SeededKill(str(tmp_path / "count"), at=-1), (0,))
    with open_executor(workers=1) as pool:
        with pytest.raises(WorkersLost, match="lost 2 times in a row"):
            evaluate_seeds(cost, POINTS, pool, retries=1)
