"""The push-recovery study: kicks from each side, the bisection, the report lines."""

import json
import subprocess
import sys
import types

import numpy as np
import pytest

from smclab.diagrams.robots.nao_kicks import KICK, KICK_FROM, PAPER_SPEED, kick_from
from smclab.experiments import nao_push


def test_kick_from_each_side_is_the_default_ball_at_that_side():
    for side, (point, direction) in KICK_FROM.items():
        kick = kick_from(side, 2.4, times=(4.0,))
        assert kick.point == list(point) and kick.direction == list(direction)
        assert kick.speed == 2.4 and kick.times == [4.0]
        assert kick.ball_mass == KICK["ball_mass"] and kick.duration == KICK["duration"]
        # The ball strikes the side it comes from and pushes towards the other.
        assert np.dot(point[:2], direction[:2]) < 0
    assert kick_from("behind", KICK["speed"]).point == list(KICK["point"])
    assert nao_push.impulse(PAPER_SPEED) == pytest.approx(0.45 * 1.5 * 3.0, abs=1e-12)
    with pytest.raises(ValueError, match="side must be one of"):
        kick_from("above", 1.0)


def test_bisection_finds_each_curves_threshold(monkeypatch):
    thresholds = {("pd", "behind", False): 7, ("pd", "behind", True): 9,
                  ("pd", "left", False): 0, ("pd", "left", True): 12}
    calls = []

    def fake(request):
        calls.append(request)
        key = request["law"], request["side"], request["adjusted"]
        return dict(request, survived=request["level"] <= thresholds[key])

    monkeypatch.setattr(nao_push, "probe", fake)
    _, curves = nao_push.push_curves(laws=("pd",), sides=("behind", "left"), max_level=11)
    found = {(c["law"], c["side"], c["adjusted"]): c for c in curves}
    for key, level in thresholds.items():
        assert found[key]["level"] == min(level, 11)
        assert found[key]["fell_at"] == (None if level >= 11 else level + 1)
    assert found["pd", "left", True]["impulse"] == pytest.approx(
        nao_push.impulse(11 * nao_push.LEVEL * PAPER_SPEED))
    assert len(calls) <= 4 * 4  # ceil(log2(12)) probes per curve


def _links(tmp_path, curves):
    (tmp_path / "nao").mkdir(parents=True)
    (tmp_path / "nao" / "push_recovery.json").write_text(json.dumps(
        dict(duration=7.0, max_level=30, curves=curves)))
    return types.SimpleNamespace(root=tmp_path)


def test_report_lines_state_the_target_from_the_rows(tmp_path):
    assert nao_push.push_section(types.SimpleNamespace(root=tmp_path)) == []
    paper = nao_push.impulse(PAPER_SPEED)
    curve = dict(law="pd", side="behind", adjusted=True, speed=2.1,
                 impulse=nao_push.impulse(2.1), fell_at=8, level=7)
    text = "\n".join(nao_push.push_section(_links(tmp_path / "a", [curve])))
    assert "met by 0 of 1 curves." in text and f"{nao_push.impulse(2.1):.3f}" in text
    strong = dict(curve, speed=6.3, impulse=nao_push.impulse(6.3))
    assert strong["impulse"] >= 2 * paper
    text = "\n".join(nao_push.push_section(_links(tmp_path / "b", [strong])))
    assert "met by 1 of 1 curves (PD (stock servo) with step adjustment)." in text


def test_cli_refuses_an_unknown_law_in_one_line():
    done = subprocess.run([sys.executable, "-m", "smclab.experiments.nao_push", "--laws",
                           "pd,nope"], capture_output=True, text=True)
    assert done.returncode == 2
    assert done.stderr.strip().count("\n") == 0 and "'nope'" in done.stderr


def test_step_adjustment_catches_a_kick_the_plans_steps_do_not():
    """From behind at 2.1 m/s (70 % of the paper's ball, 1.42 N s), carpet seed 0: with the
    plan's footholds the robot falls (about 0.85 s after the hit); with the step adjustment
    the swing foot lands ahead and it walks on."""
    rows = {adjusted: nao_push.probe(dict(law="pd", side="behind", level=7, adjusted=adjusted,
                                          duration=5.2))
            for adjusted in (False, True)}
    assert not rows[False]["survived"]
    assert rows[True]["survived"]
    assert rows[True]["torso_pitch_max"] < 30.0
