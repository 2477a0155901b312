"""Standing on the ground: contact points, support polygon, CoP and ZMP inside it."""

import numpy as np
from pydrake.systems.analysis import Simulator

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.planning.exo.leg_ik import EXO7_LEG
from smclab.systems.support import stability_margin, support_polygon
from smclab.systems.zmp import ground_contact_points


def test_standing_contacts_and_margins():
    setup = build_closed_loop(make_scenario("exo", "pd", duration=10.0))
    context = setup.diagram.CreateDefaultContext()
    plant_context = setup.plant.GetMyContextFromRoot(context)
    # The plan's first pose, lowered onto the ground (soles at z = 0).
    setup.robot.set_initial_state(setup.plant, plant_context, setup.plan, setup.terrain)
    Simulator(setup.diagram, context).AdvanceTo(0.25)  # still standing (start_hold 0.3 s)
    results = setup.plant.get_contact_results_output_port().Eval(plant_context)
    points = ground_contact_points(setup.plant, results)
    assert points.shape == (4, 2)  # heel and toe of both feet
    expected_x = sorted([-EXO7_LEG.heel, EXO7_LEG.toe, 0.3 - EXO7_LEG.heel, 0.3 + EXO7_LEG.toe])
    np.testing.assert_allclose(np.sort(points[:, 0]), expected_x, atol=2e-3)
    polygon = support_polygon(points)
    # The ZMP and CoP formula (add_zmp_and_cop): [zmp (2), cop (2), force, counts].
    balance = setup.diagram.GetSubsystemByName("balance_formula")
    values = balance.get_output_port().Eval(balance.GetMyContextFromRoot(context))
    zmp, summary = values[:2], values[2:]
    cop = summary[:2]
    np.testing.assert_array_equal(summary[3:], [2, 2])  # heel and toe of both feet
    assert stability_margin(cop, polygon) > 0.01  # inside the staggered feet's hull
    assert abs(zmp[0] - cop[0]) < 1e-3
    # Standing still: the ZMP is the CoM's ground projection.
    com = setup.plant.CalcCenterOfMassPositionInWorld(plant_context)
    assert abs(zmp[0] - com[0]) < 2e-3
