"""Scenarios are values: two runs with different robot options in one process stay apart."""

import dataclasses

import numpy as np

from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.robots.nao import NaoOptions
from smclab.planning.nao.walk import WalkParameters


def _desired(loop, t):
    """The loop's reference (the walking engine) output at time ``t`` from the initial state."""
    context = loop.initial_context()
    context.SetTime(t)
    reference = loop.diagram.GetSubsystemByName("reference")
    return reference.GetOutputPort("desired_state").Eval(
        reference.GetMyContextFromRoot(context)).copy()


def test_engine_options_of_one_scenario_do_not_reach_another():
    default = get_robot("nao").options
    short = NaoOptions(walk=WalkParameters(step_length=0.02), feedback_period=None,
                       feedback_hold="zero", live_attitude=False)
    first = build_closed_loop(make_scenario("nao", "pd", scenario="straight", duration=3.0))
    other = build_closed_loop(make_scenario("nao", "pd", scenario="straight", duration=3.0,
                                            options=short))
    again = build_closed_loop(make_scenario("nao", "pd", scenario="straight", duration=3.0))
    # Each loop's robot carries its own options; the registered NAO keeps its defaults.
    assert other.robot.options == short and other.metadata["walk"]["step_length"] == 0.02
    assert first.robot.options == again.robot.options == default == get_robot("nao").options
    assert first.metadata == again.metadata
    assert first.robot is not other.robot and get_robot("nao") is not other.robot
    # The engine the other scenario built walks its own steps; the first's is unchanged.
    np.testing.assert_array_equal(_desired(first, 2.0), _desired(again, 2.0))
    assert not np.array_equal(_desired(first, 2.0), _desired(other, 2.0))
    # Changing a copy of a scenario's options changes nothing that was built from it.
    copied = dataclasses.replace(first.scenario.options, feedback_period=None)
    assert first.scenario.options.feedback_period == 0.01 and copied.feedback_period is None
