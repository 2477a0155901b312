"""``smclab tune exo``: the eq. 6 cost, its gains plus torso parameters, a tiny HS search."""

import json
import pickle

import numpy as np
import pytest

from smclab.diagrams import run
from smclab.experiments.cli import main
from smclab.planning.exo.torso import TorsoTrajectory
from smclab.tuning.costs import FALL_COST_PER_SECOND, eq6_cost, exo_cost


def test_eq6_by_hand_on_a_short_walk():
    torso = TorsoTrajectory(period=1.0)
    result = run("exo", "pd", duration=0.3, progress=False)
    dt = result.metadata["controller_period"]
    gap = result.zmp[:, 0] - result.zmp_desired[:, 0]
    assert np.mean(np.isfinite(gap)) > 0.9  # undefined (NaN) samples add nothing
    zmp = np.nansum(gap ** 2) * dt
    joints = np.sum((result.q_desired - result.q) ** 2) * dt
    pitch = np.sum((torso(result.time)[0] - result.plant_q[:, 2]) ** 2) * dt
    assert eq6_cost(result, torso, 0.3) == pytest.approx(zmp + joints + pitch, rel=1e-12)
    # A fall is charged for the horizon it did not walk.
    result.fell, result.fall_time = True, 0.1
    assert eq6_cost(result, torso, 0.3) == pytest.approx(
        zmp + joints + pitch + FALL_COST_PER_SECOND * 0.2, rel=1e-12)


def test_cost_pickles_and_maps_x_to_gains_and_torso():
    cost = pickle.loads(pickle.dumps(exo_cost("astsmc", ["a0", "mu"], duration=0.5)))
    assert cost.all_names == ("a0", "mu", "torso_offset", "torso_amplitude", "torso_phase")
    gains, torso = cost.split([70.0, 0.4, 0.1, 0.02, 0.5])
    assert (gains.a0, gains.mu, gains.a_m) == (70.0, 0.4, 50.0)  # a_m: the exo's default
    assert (torso.offset, torso.amplitude, torso.phase) == (0.1, 0.02, 0.5)
    lower, upper = cost.bounds()
    assert lower.size == upper.size == 5 and np.all(lower < upper)
    with pytest.raises(ValueError, match="torso"):
        exo_cost("smc", torso=("tilt",))


def test_tiny_harmony_search_from_the_cli_writes_result_json(tmp_path):
    out = tmp_path / "hs"
    assert main(["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--population",
                 "2", "--iterations", "2", "--duration", "0.3", "--quiet", "--out",
                 str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert result["setup"] == "exo" and result["evaluations"] == 4
    assert set(result["x"]) == {"lam", "k", "phi", "torso_offset", "torso_amplitude",
                                "torso_phase"}
    assert result["cost"] > 0 and result["reference"]["cost"] > 0
    assert result["reference"]["paper_cost"] is None
    assert (out / "convergence.png").exists()
