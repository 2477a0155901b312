"""Named gain presets (``robot.yaml`` ``presets``, a scenario's ``gains_preset``) and the NAO's
default gains for every registered law."""

import numpy as np
import pytest

from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.resolve import resolve
from smclab.diagrams.robots.data import read_robot_data
from smclab.diagrams.scenario_files import dump_scenario, scenario_from_text
from smclab.experiments.cli import main
from smclab.experiments.nao_tde_limits import servo_matched_beta
from smclab.systems.controllers import TdeSmcGains
from smclab.systems.controllers.registry import laws


def test_every_law_builds_at_its_nao_defaults():
    nao = get_robot("nao")
    for law in laws():
        scenario = make_scenario("nao", law, duration=0.02)
        n = len(build_closed_loop(scenario).joint_names)  # per-joint gains of n entries
        gains = resolve(scenario)[2]
        for name, values in nao.data.gains.get(law, {}).items():
            # Each gain robot.yaml names is the law's: one value or one per joint.
            assert len(values) in (1, n), (law, name)
            np.testing.assert_array_equal(
                np.broadcast_to(getattr(gains, name), (len(values),)), values)


def test_the_paper_preset_is_the_papers_tde_and_differs_from_the_default():
    nao = get_robot("nao")
    assert nao.gain_presets == ("paper",)
    paper = nao.gains("tde", preset="paper")
    assert paper == TdeSmcGains()  # the class's defaults are the NAO paper's section 5
    default = nao.gains("tde")
    assert default.as_dict() != paper.as_dict()
    assert default.abar_model == 1.0 and default.current_acceleration == 1.0
    # The default's beta is the servo-matched rule at the NAO's 10 ms (robot.yaml, 3 decimals).
    np.testing.assert_allclose(default.beta, servo_matched_beta(nao.period, 1.0), rtol=2e-5)
    # Overrides apply over the preset, not over the default.
    assert nao.gains("tde", {"k2": 5.0}, preset="paper") == TdeSmcGains(k2=5.0)
    _, _, gains, resolved = resolve(make_scenario("nao", "tde", gains_preset="paper"))
    assert gains == paper and resolved.gains_preset == "paper"
    # The resolved scenario's file reproduces the preset's gains.
    again = scenario_from_text(dump_scenario(resolved))
    assert again.gains_preset == "paper" and resolve(again)[2] == paper


def test_an_unknown_preset_or_a_law_outside_it_is_refused_by_name():
    with pytest.raises(ValueError, match=r"unknown nao gains_preset 'papr'; valid: paper"):
        resolve(make_scenario("nao", "tde", gains_preset="papr"))
    with pytest.raises(ValueError, match=r"gains_preset 'paper' has no gains for law 'smc'; "
                                         r"it has: pd, tde"):
        resolve(make_scenario("nao", "smc", gains_preset="paper"))
    with pytest.raises(ValueError, match=r"unknown arm gains_preset 'paper'; valid: none"):
        resolve(make_scenario("arm", "pd", gains_preset="paper"))


def test_smclab_run_refuses_an_unknown_preset_in_one_line(capsys, tmp_path):
    code = main(["run", "nao", "--controller", "tde", "--gains-preset", "nope", "--duration",
                 "0.05", "--out", str(tmp_path / "x"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert "gains_preset 'nope'" in err and not (tmp_path / "x").exists()


def test_a_malformed_preset_in_robot_yaml_names_the_file(tmp_path):
    (tmp_path / "robot.yaml").write_text("presets:\n  paper:\n    pd: 3\n")
    with pytest.raises(ValueError, match=r"robot.yaml: presets.paper.pd must be a mapping"):
        read_robot_data(tmp_path)
    (tmp_path / "robot.yaml").write_text("presets:\n  paper:\n    pd: {kp: [100.0]}\n")
    assert read_robot_data(tmp_path).presets == {"paper": {"pd": {"kp": [100.0]}}}
