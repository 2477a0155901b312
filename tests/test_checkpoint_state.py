"""A checkpoint of the same search with a malformed state is refused, clearly, and left as is."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

from smclab.experiments.cli import main
from smclab.tuning import harmony, pso

BOX = ([-1.0, -1.0], [1.0, 1.0])
PSO = {"seed": 2, "population": 3, "iterations": 2, "progress": False}
HS = {"seed": 2, "memory_size": 3, "improvisations": 3, "batch": 3, "progress": False}


def bowl(x):
    return float(np.sum(np.asarray(x) ** 2))


def spoil(state, change):
    kind, key, *rest = change
    target = state["strategy"] if key in state.get("strategy", {}) else state
    if kind == "drop":
        del target[key]
    else:
        target[key] = rest[0]


MUTATIONS = {
    "missing rng": ("drop", "rng"),
    "missing strategy array": ("drop", "pbest"),
    "iteration a string": ("set", "iteration", "2"),
    "iteration too far": ("set", "iteration", 7),
    "history short": ("set", "history", [0.5]),
    "history of text": ("set", "history", ["a", "b"]),
    "evaluations off": ("set", "evaluations", 5),
    "failure kinds not counts": ("set", "failure_kinds", {"ValueError": "x"}),
    "rng garbage": ("set", "rng", {"bit_generator": "PCG64", "state": 3}),
    "swarm wrong shape": ("set", "x", [[0.0, 0.0]]),
    "costs ragged": ("set", "pbest_cost", [[1.0], 2.0, 3.0]),
}
MESSAGES = {"missing rng": "missing rng", "missing strategy array": "strategy does not hold",
            "iteration a string": "iteration '2'", "iteration too far": "iteration 7",
            "history short": "history", "history of text": "history",
            "evaluations off": "evaluations 5", "failure kinds not counts": "failure_kinds",
            "rng garbage": "rng is not", "swarm wrong shape": r"strategy.x has shape \(1, 2\)",
            "costs ragged": "strategy.pbest_cost"}


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    path = tmp_path_factory.mktemp("ck") / "pso.json"
    pso.minimize(bowl, BOX, checkpoint=path, **PSO)
    return json.loads(path.read_text())


@pytest.mark.parametrize("name", MUTATIONS)
def test_a_malformed_state_is_refused_and_left_untouched(name, saved, tmp_path):
    data = json.loads(json.dumps(saved))
    spoil(data["state"], MUTATIONS[name])
    path = tmp_path / "ck.json"
    path.write_text(json.dumps(data))
    before = path.read_bytes()
    with pytest.raises(ValueError, match="matches this search but its state is malformed") as e:
        pso.minimize(bowl, BOX, checkpoint=path, **PSO)
    assert str(path) in str(e.value)
    assert re.search(MESSAGES[name], str(e.value)), str(e.value)
    assert path.read_bytes() == before


def test_a_well_formed_checkpoint_still_resumes(saved, tmp_path):
    path = tmp_path / "ck.json"
    path.write_text(json.dumps(saved))
    assert pso.minimize(bowl, BOX, checkpoint=path, **PSO).to_dict() == pso.minimize(
        bowl, BOX, **PSO).to_dict()


def test_harmony_checkpoints_are_checked_too(tmp_path):
    path = tmp_path / "hs.json"
    harmony.minimize(bowl, BOX, checkpoint=path, **HS)
    data = json.loads(path.read_text())
    data["state"]["strategy"]["memory"] = [[0.0, 0.0, 0.0]] * 3
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match=r"strategy.memory has shape \(3, 3\), not \(3, 2\)"):
        harmony.minimize(bowl, BOX, checkpoint=path, **HS)


def test_the_cli_refuses_it_in_one_line_exit_2(tmp_path, capsys):
    args = ["tune", "arm", "--controller", "rise", "--optimizer", "pso", "--population", "2",
            "--iterations", "1", "--duration", "0.1", "--quiet", "--out", str(tmp_path / "o"),
            "--checkpoint", str(tmp_path / "ck.json")]
    assert main(args) == 0
    data = json.loads((tmp_path / "ck.json").read_text())
    del data["state"]["history"]
    (tmp_path / "ck.json").write_text(json.dumps(data))
    before = (tmp_path / "ck.json").read_bytes()
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "missing history" in err, err
    assert (tmp_path / "ck.json").read_bytes() == before


def shifted(x):
    return float(np.sum((np.asarray(x) - 0.25) ** 2))


# Written by the code before starting points existed: a search on ``shifted`` stopped inside
# its third batch (*_checkpoint_before_start.json) and its uninterrupted result
# (*_result_before_start.json).
DATA = Path(__file__).parent / "data"
BEFORE_START = {
    "hs": (harmony, {"memory_size": 3, "improvisations": 9, "batch": 3}),
    "pso": (pso, {"population": 3, "iterations": 4}),
}


@pytest.mark.parametrize("name", BEFORE_START)
def test_a_checkpoint_from_before_starting_points_resumes_or_is_refused_clearly(name, tmp_path):
    module, settings = BEFORE_START[name]
    path = tmp_path / "ck.json"
    path.write_bytes((DATA / f"{name}_checkpoint_before_start.json").read_bytes())
    before = path.read_bytes()
    common = {"seed": 5, "progress": False, **settings}
    with pytest.raises(ValueError, match="differs in: parameters.*started at random.*"
                                         "--no-start-at-defaults"):
        module.minimize(shifted, ([-1.0] * 2, [1.0] * 2), checkpoint=path, start=[0.25, 0.25],
                        **common)
    assert path.read_bytes() == before
    calls = []
    resumed = module.minimize(lambda x: calls.append(x) or shifted(x), ([-1.0] * 2, [1.0] * 2),
                              checkpoint=path, **common)
    assert len(calls) == resumed.evaluations - 6  # it went on from the saved iteration 2
    # ... to the result the code before starting points gave uninterrupted (stored beside it).
    before_start = json.loads((DATA / f"{name}_result_before_start.json").read_text())
    assert resumed.to_dict() == before_start == module.minimize(
        shifted, ([-1.0] * 2, [1.0] * 2), **common).to_dict()
