"""``exo_compare`` with tuned laws: it walks exactly what the search scored, a tuned set
round-trips, and a result tuned on another gait or a broken file is refused."""

import json

import numpy as np
import pytest

from smclab.experiments import exo_compare
from smclab.experiments.cli import main as smclab
from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_TUNED, load_tuned, tuned_set


@pytest.fixture(scope="module")
def huang_result(tmp_path_factory):
    out = tmp_path_factory.mktemp("tune") / "smc"
    assert smclab(["tune", "exo", "--controller", "smc", "--optimizer", "hs", "--population",
                   "2", "--iterations", "2", "--duration", "0.3", "--scenario", "huang",
                   "--quiet", "--out", str(out)]) == 0
    return out / "result.json"


def test_the_tuned_walk_is_the_walk_the_search_scored(huang_result, tmp_path):
    result = json.loads(huang_result.read_text())
    tuned = load_tuned(huang_result)
    assert set(tuned) == {"smc"} and tuned["smc"].scenario == "huang"
    assert tuned["smc"].torso.offset == result["x"]["torso_offset"]
    rows, _ = exo_compare.compare(tmp_path, duration=0.3, levels=(0.0,), laws=("smc", "pd"),
                                  gait="huang", tuned=tuned)
    smc, pd = rows
    assert smc["tuned"] and not pd["tuned"]
    assert smc["eq6"] == pytest.approx(result["cost"], rel=1e-12)
    # The table puts the ZMP samples eq. 6 skipped beside it.
    assert isinstance(smc["eq6_skipped"], int) and smc["eq6_skipped"] >= 0
    table = "\n".join(exo_compare.comparison_markdown(rows, duration=0.3, gait="huang"))
    assert f"| {smc['eq6']:.4f} ({smc['eq6_skipped']}) |" in table


def test_a_tuned_set_round_trips(huang_result, tmp_path):
    result = json.loads(huang_result.read_text())
    path = tmp_path / "set.json"
    path.write_text(json.dumps(tuned_set([result], ["smclab tune exo ..."], [1.5])))
    again, direct = load_tuned(path)["smc"], load_tuned(huang_result)["smc"]
    assert again.record["command"] == "smclab tune exo ..." and again.record["wall_s"] == 1.5
    assert again.torso == direct.torso and again.cost == result["cost"]
    for name, value in direct.gains.as_dict().items():
        assert np.array_equal(getattr(again.gains, name), value), name


def test_the_huang_tuned_set_in_the_repo_rebuilds():
    laws = load_tuned(HUANG_TUNED)
    assert set(laws) == {"smc", "astsmc"}
    for law in laws.values():
        assert law.scenario == "huang" and law.record["command"].startswith("smclab tune exo")
        assert law.record["cost_setup"]["model_mass_error"] == exo_compare.MODEL_MASS_ERROR
        assert law.cost <= law.default_cost  # the search started from the defaults
        for name, value in law.record["gains"].items():  # as the search set them
            np.testing.assert_allclose(getattr(law.gains, name), value, rtol=1e-15)


def test_the_robust_huang_tuned_set_in_the_repo_rebuilds():
    laws, undisturbed = load_tuned(HUANG_ROBUST), load_tuned(HUANG_TUNED)
    assert laws and set(laws) <= {"smc", "astsmc"}
    for name, law in laws.items():
        setup = law.record["cost_setup"]
        assert law.scenario == "huang" and "--disturbance 30" in law.record["command"]
        # Scored under seed 0's 30 % disturbance (seeds 1-4 are held out), model 20 % heavier.
        assert setup["disturbance"] == 30.0 and setup["seed"] == 0
        assert setup["model_mass_error"] == exo_compare.MODEL_MASS_ERROR
        assert law.cost <= law.default_cost  # the search started from the defaults
        # Its reference is the defaults' disturbed walk, not the undisturbed one's.
        assert law.default_cost != undisturbed[name].default_cost
        for gain, value in law.record["gains"].items():  # as the search set them
            np.testing.assert_allclose(getattr(law.gains, gain), value, rtol=1e-15)


def test_refused_inputs(huang_result, tmp_path, capsys):
    with pytest.raises(ValueError, match="smc was tuned on the huang gait, the comparison "
                                         "walks flat"):
        exo_compare.compare(tmp_path, duration=0.1, laws=("smc",), gait="flat",
                            tuned=load_tuned(huang_result))
    broken = json.loads(huang_result.read_text())
    del broken["cost_setup"]["duration"]
    (tmp_path / "broken.json").write_text(json.dumps(broken))
    with pytest.raises(ValueError, match="missing field 'duration'"):
        load_tuned(tmp_path / "broken.json")
    for argv in (["--tuned", str(tmp_path / "broken.json")], ["--levels", "0,-5"],
                 ["--tuned", str(tmp_path / "none.json")], ["--laws", "smc,lqr"]):
        assert exo_compare.main(argv + ["--out", str(tmp_path / "o")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ": error: --" in err, err
    assert not (tmp_path / "o").exists()
