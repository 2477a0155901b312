"""benchmarks/bench_nao_replay.py: the stock PD walk's diagram, its servo's command played back
from a table of the 1 ms TDE walk's recorded commands, follows that walk bitwise."""

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from bench_nao_replay import (  # noqa: E402
    WALKS,
    advance,
    deviation,
    record_commands,
    replay_loop,
    walk_scenario,
)

from smclab.diagrams import build_closed_loop  # noqa: E402

DURATION = 0.06


def test_replayed_commands_give_the_tde_walk_bitwise():
    tde = build_closed_loop(walk_scenario("tde", *WALKS["tde1"], duration=DURATION))
    times, commands, _ = record_commands(tde, DURATION)
    assert np.allclose(times, 1e-3 * np.arange(times.size), rtol=0, atol=1e-12)
    assert times.size == round(DURATION / 1e-3) + 1
    assert np.all(np.any(np.diff(commands, axis=0) != 0, axis=1))  # a new command each step
    replay = replay_loop(times, commands, DURATION)
    assert replay.metadata["transmission"] == "servo"  # the stock servo's diagram, no law
    _, tde_context = advance(tde, DURATION)
    _, replay_context = advance(replay, DURATION)
    assert deviation(tde, tde_context, replay, replay_context) == (0.0, 0.0)
    state = tde.plant.GetPositionsAndVelocities(tde.plant.GetMyContextFromRoot(tde_context))
    assert np.array_equal(state, replay.plant.GetPositionsAndVelocities(
        replay.plant.GetMyContextFromRoot(replay_context)))
    # A table one step late is another walk: the check sees a misaligned replay.
    late = replay_loop(times + 1e-3, commands, DURATION)
    _, late_context = advance(late, DURATION)
    assert deviation(tde, tde_context, late, late_context)[1] > 1e-6
