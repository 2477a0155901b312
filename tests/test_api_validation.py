"""Every public entry point refuses a bad argument with a ``ValueError`` naming it, before Drake
sees it (Drake answers a failed condition by aborting the caller's process)."""

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run, simulate
from smclab.diagrams.robots import register_robot, robot_names
from smclab.models.plants import make_arm_plant, make_exo_plant, make_nao_plant
from smclab.tuning.costs import tracking_cost


def _build(robot, law=None, gains=None, **fields):
    """``build_closed_loop`` of the scenario ``make_scenario`` makes of the keywords."""
    return build_closed_loop(make_scenario(robot, law, gains, **fields))


CASES = {
    "arm negative step": (lambda: make_arm_plant(-1e-3), "time_step must be finite and >= 0"),
    "arm NaN step": (lambda: make_arm_plant(float("nan")), "time_step"),
    "arm text step": (lambda: make_arm_plant("fast"), "time_step must be a number"),
    "arm builder": (lambda: make_arm_plant(1e-3, builder=3), "builder must be a DiagramBuilder"),
    "exo ground without builder": (lambda: make_exo_plant(0.0), "ground needs a builder"),
    "exo ground not bool": (lambda: make_exo_plant(1e-3, DiagramBuilder(), ground="no"),
                            "ground must be True or False"),
    "nao continuous": (lambda: make_nao_plant(time_step=0.0), "time_step must be finite and > 0"),
    "nao negative step": (lambda: make_nao_plant(DiagramBuilder(), -1.0), "time_step"),
    "loop negative plant step": (lambda: _build("arm", "pd", plant_time_step=-1e-3),
                                 "plant_time_step must be finite and >= 0"),
    "loop NaN plant step": (lambda: _build("arm", "pd", plant_time_step=np.nan),
                            "plant_time_step"),
    "loop nao continuous": (lambda: _build("nao", "pd", plant_time_step=0.0, duration=1.0),
                            "plant_time_step .* > 0"),
    "loop period zero": (lambda: _build("arm", "pd", period=0.0), "period must be"),
    "loop period beyond duration": (lambda: _build("arm", "pd", period=2.0, duration=1.0),
                                    "period"),
    "loop period text": (lambda: _build("arm", "pd", period="1ms"), "period must be"),
    "loop duration text": (lambda: _build("arm", "pd", duration="x"), "duration"),
    "loop duration beyond ceiling": (lambda: _build("arm", "pd", duration=1e9),
                                     "at most 600 s"),
    "loop negative seed": (lambda: _build("arm", "pd", seed=-1), "seed must be"),
    "loop fractional seed": (lambda: _build("arm", "pd", seed=1.5), "seed must be"),
    "loop robot object": (lambda: _build(3, "pd"), "robot must be"),
    "loop disturbance text": (lambda: _build("arm", "pd", disturbance="big"),
                              "disturbance must be a percentage"),
    "loop gain wrongly sized": (lambda: _build("arm", "pd", {"kp": [1.0, 2.0]}),
                                "gain 'kp' has 2 entries"),
    "loop not a scenario": (lambda: build_closed_loop("arm"), "takes a Scenario"),
    "simulate not a loop": (lambda: simulate("loop", 1.0), "loop must be a ClosedLoop"),
    "simulate negative duration": (lambda: simulate(_build("arm", "pd", duration=0.1), -1.0),
                                   "duration must be"),
    "simulate beyond the ceiling": (lambda: simulate(_build("arm", "pd", duration=0.1), 1e9),
                                    "duration must be at most 600 s"),
    "simulate check period": (lambda: simulate(_build("exo", "pd", duration=0.1),
                                               0.1, check_period=0.0), "check_period"),
    "run negative plant step": (lambda: run("arm", "pd", duration=0.1, plant_time_step=-1.0),
                                "plant_time_step"),
    "tuning horizon beyond the ceiling": (lambda: tracking_cost("arm", "rise", duration=1e9),
                                          "at most 600 s per run"),
    "robot class not a Robot": (lambda: register_robot("toy", dict),
                                "robot must be a robot folder, a Robot subclass"),
    "robot without a name": (lambda: register_robot("", dict), "non-empty name"),
    "nominal state wrongly sized": (lambda: get_robot("arm").nominal_model().set_state(
        np.zeros(3)), "plant_state must have 6 entries"),
}


@pytest.mark.parametrize("name", CASES)
def test_bad_arguments_are_value_errors_naming_them(name):
    call, message = CASES[name]
    with pytest.raises(ValueError, match=message):
        call()


def test_refused_robots_are_not_registered():
    assert "toy" not in robot_names() and "" not in robot_names()


def test_good_arguments_still_build_and_run():
    plant = make_exo_plant(1e-3, DiagramBuilder())
    assert plant.num_positions() > 0
    result = run("arm", "pd", duration=0.05, plant_time_step=0.0, seed=np.int64(2),
                 progress=False)
    assert result.time[-1] == pytest.approx(0.05)
