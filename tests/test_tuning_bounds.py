"""A robot's own search box (``robot.yaml`` ``tuning.bounds``) and ``smclab tune exo --torso``
(the trunk pitch held at the gait's own, the law x robot matrix's walk)."""

import dataclasses
import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from smclab.diagrams import get_robot, run
from smclab.diagrams.robots import register_robot, unregister_robot
from smclab.diagrams.robots.data import read_robot_data
from smclab.experiments.cli import main
from smclab.experiments.tune import parse_torso
from smclab.systems.controllers import TwistingGains
from smclab.systems.controllers.registry import laws
from smclab.tuning.costs import default_torso, eq6_cost, exo_cost, tracking_cost
from smclab.tuning.evaluate import check_start

UR5E = Path(__file__).resolve().parents[1] / "models" / "ur5e"


@pytest.fixture
def boxed(tmp_path):
    """A copy of the UR5e as robot ``boxed``, its ``robot.yaml`` ending in ``tuning_text``
    (a function writing it and returning the folder)."""
    folder = tmp_path / "boxed"
    shutil.copytree(UR5E, folder)
    original = (folder / "robot.yaml").read_text()

    def write(tuning_text):
        (folder / "robot.yaml").write_text(original.replace(
            "tuning: {cost: mrse,", f"tuning: {{{tuning_text}, cost: mrse,"))
        register_robot("boxed", folder)
        return folder

    yield write
    unregister_robot("boxed")


def test_a_robots_box_replaces_the_gains_class_box_for_the_gains_it_names(boxed):
    boxed("bounds: {twisting: {c1: [1.0, 250.0]}}")
    lower, upper = tracking_cost("boxed", "twisting").bounds()  # c1, c2
    assert (lower[0], upper[0]) == (1.0, 250.0)
    assert (lower[1], upper[1]) == TwistingGains.BOUNDS["c2"]  # not named: the class's
    # Another law on the same robot keeps its class's box.
    lower, upper = tracking_cost("boxed", "rise").bounds()
    assert upper[0] == get_robot("arm").gains_class("rise").BOUNDS["ks"][1]


def test_the_exo_box_and_every_laws_exo_defaults_inside_it():
    lower, upper = exo_cost("twisting").bounds()
    np.testing.assert_array_equal(lower[:2], [0.0, 0.0])
    np.testing.assert_array_equal(upper[:2], [300.0, 150.0])
    limits = get_robot("exo").effort_limits(get_robot("exo").kinematics_plant())
    assert upper[0] == limits.max() and upper[1] == limits.max() / 2
    for law in laws():  # a search from the defaults starts inside the box
        cost = exo_cost(law)
        check_start(cost.default_x(), *cost.bounds(), cost.all_names)


@pytest.mark.parametrize("text, message", [
    ("bounds: {twisting: {c1: [5.0, 5.0]}}", r"tuning.bounds.twisting.c1 needs low < high"),
    ("bounds: {twisting: {c1: [9.0, 2.0]}}", r"tuning.bounds.twisting.c1 needs low < high"),
    ("bounds: {twisting: {c2: [0.0, .inf]}}", r"tuning.bounds.twisting.c2 must be finite"),
    ("bounds: {twisting: {c2: [.nan, 1.0]}}", r"tuning.bounds.twisting.c2 must be finite"),
    ("bounds: {twisting: {c1: [-1.0, 1.0]}}", r"c1's low must be >= 0"),
    ("bounds: {twisting: {c1: [1.0]}}", r"tuning.bounds.twisting.c1 must be \[low, high\]"),
])
def test_a_malformed_box_is_refused_naming_the_file_and_key(boxed, text, message):
    folder = boxed(text)
    with pytest.raises(ValueError, match=message) as error:
        read_robot_data(folder)
    assert str(folder / "robot.yaml") in str(error.value)


@pytest.mark.parametrize("text, message", [
    ("bounds: {twisting: {c1: [9.0, 2.0]}}", r"robot.yaml: tuning.bounds.twisting.c1 needs "),
    ("bounds: {twist: {c1: [0.0, 2.0]}}", r"boxed robot.yaml: tuning.bounds names unknown law "
                                          r"'twist'; valid: pd, rise, twisting"),
    ("bounds: {rise: {gamma: [0.0, 2.0]}}", r"boxed robot.yaml: tuning.bounds.rise names "
                                            r"unknown gain\(s\) gamma; valid: ks, beta1"),
])
def test_the_cli_refuses_a_bad_box_in_one_line(boxed, text, message, tmp_path, capsys):
    boxed(text)
    status = main(["tune", "boxed", "--controller", "twisting", "--optimizer", "hs",
                   "--population", "2", "--iterations", "2", "--duration", "0.1", "--quiet",
                   "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 2 and err.startswith("smclab: error: ") and err.count("\n") == 1
    assert len(re.findall(message, err)) == 1, err
    assert not (tmp_path / "out").exists()


def test_torso_none_holds_the_gaits_own_pitch_as_the_matrix_walks():
    cost = exo_cost("twisting", torso=parse_torso("none"), duration=0.3)
    assert cost.all_names == ("c1", "c2") and cost.describe()["torso"] == []
    x = cost.default_x()
    assert cost.run_scenario(x).options.torso == default_torso()
    # Two computations agree: the cost's walk and the matrix's (the exo's defaults, no torso
    # option), scored by eq. 6 at the gait's pitch.
    matrix = run("exo", "twisting", duration=0.3, progress=False)
    assert cost(x) == eq6_cost(matrix, default_torso(), 0.3)


def test_torso_names_pick_the_searched_pitch_parameters():
    assert parse_torso(None) is None and parse_torso("none") == ()
    assert parse_torso("offset, amplitude") == ("offset", "amplitude")
    cost = exo_cost("twisting", torso=parse_torso("amplitude"))
    assert cost.all_names == ("c1", "c2", "torso_amplitude")
    gains, torso = cost.split([200.0, 80.0, 0.05])
    assert (gains.c1.mean(), gains.c2.mean()) == pytest.approx((200.0, 80.0), rel=1e-12)
    assert torso == dataclasses.replace(default_torso(), amplitude=0.05)


@pytest.mark.parametrize("setup, torso, message", [
    ("exo", "tilt", r"--torso names unknown trunk pitch parameter\(s\) 'tilt'; valid: none"),
    ("exo", "offset,offset", r"--torso repeats a parameter"),
    ("exo", "", r"--torso names unknown trunk pitch parameter"),
    ("arm", "none", r"--torso is for the exo's tuning"),
])
def test_a_bad_torso_exits_2_with_one_line(setup, torso, message, tmp_path, capsys):
    status = main(["tune", setup, "--controller", "twisting", "--optimizer", "hs",
                   "--population", "2", "--iterations", "2", "--duration", "0.1", "--quiet",
                   "--torso", torso, "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert status == 2 and err.startswith("smclab: error: ") and err.count("\n") == 1
    assert re.search(message, err), err
    assert not (tmp_path / "out").exists()


def test_a_search_with_the_pitch_held_writes_the_gains_alone(tmp_path):
    out = tmp_path / "hs"
    assert main(["tune", "exo", "--controller", "twisting", "--optimizer", "hs",
                 "--population", "2", "--iterations", "2", "--duration", "0.2", "--quiet",
                 "--torso", "none", "--out", str(out)]) == 0
    result = json.loads((out / "result.json").read_text())
    assert set(result["x"]) == {"c1", "c2"} and result["cost_setup"]["torso"] == []
    assert result["bounds"] == {"c1": [0.0, 300.0], "c2": [0.0, 150.0]}
    assert result["history"][0] <= result["reference"]["cost"]  # the defaults start it
