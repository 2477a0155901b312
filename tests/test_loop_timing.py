"""What a tick reads: the discrete plant steps before the law and the walking engine sample.

Drake's discrete ``MultibodyPlant`` with sampled output ports (the default) steps in the
unrestricted-update phase, which runs before the discrete updates of the same instant. So the
law and the NAO's walking engine, sampling at ``t_k``, read the state after the plant's step of
``t_k``, while the logger, publishing before any update, logs the state before it. Row 0 of a
NAO run's ``q_desired`` is the engine's value on the state one plant step after t = 0, not on
the logged initial state.
"""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.diagrams.simulate import simulate


def _reference_at_start(loop, state):
    """The reference's desired positions at t = 0 with the plant in ``state``."""
    context = loop.initial_context()
    Simulator(loop.diagram, context).Initialize()
    loop.plant.SetPositionsAndVelocities(loop.plant.GetMyMutableContextFromRoot(context), state)
    reference = loop.diagram.GetSubsystemByName("reference")
    desired = reference.GetOutputPort("desired_state").Eval(
        reference.GetMyContextFromRoot(context))
    return desired[:len(loop.joint_names)].copy()


@pytest.fixture(scope="module")
def nao_start():
    scenario = make_scenario("nao", "pd", plan="straight", duration=0.02, seed=0)
    loop = build_closed_loop(scenario)
    context = loop.initial_context()
    plant_context = loop.plant.GetMyContextFromRoot(context)
    initial = loop.plant.GetPositionsAndVelocities(plant_context).copy()
    simulator = Simulator(loop.diagram, context)
    simulator.AdvanceTo(0.5 * loop.plant.time_step())
    after_step = loop.plant.GetPositionsAndVelocities(plant_context).copy()
    return loop, initial, after_step, simulate(build_closed_loop(scenario))


def test_the_logger_logs_the_state_before_the_first_step(nao_start):
    loop, initial, after_step, result = nao_start
    np.testing.assert_array_equal(result.plant_q[0], initial[:loop.plant.num_positions()])
    # The first plant step moves the robot (it settles onto the carpet), so the two differ.
    assert np.max(np.abs(after_step - initial)) > 1e-6


def test_the_engine_reads_the_state_after_the_plant_step(nao_start):
    loop, initial, after_step, result = nao_start
    np.testing.assert_array_equal(result.q_desired[0], _reference_at_start(loop, after_step))
    on_initial = _reference_at_start(loop, initial)
    # The engine's torso-attitude term reacts to the first step's pitch rate: on the logged
    # initial state it would command something else, by a measurable angle at the ankles.
    assert np.max(np.abs(result.q_desired[0] - on_initial)) > 1e-3
