"""The flat-ground ZMP and CoP as one formula against the two systems it replaces, bitwise."""

import numpy as np
import pytest
from pydrake.geometry import SceneGraph
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams import get_robot
from smclab.models.plants import make_exo_plant
from smclab.systems.contact_cop import FlatGroundCenterOfPressure, foot_spheres
from smclab.systems.zmp_cop import add_zmp_and_cop
from smclab.systems.zmp_dynamics import InverseDynamicsZmp


def test_one_formula_gives_the_zmp_and_cop_systems_bits_while_the_exo_falls():
    exo = get_robot("exo")
    builder = DiagramBuilder()
    plant = make_exo_plant(exo.plant_time_step, builder)
    torque = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(torque.get_output_port(), plant.get_actuation_input_port())
    scene_graph = next(s for s in builder.GetSystems() if isinstance(s, SceneGraph))
    spheres = foot_spheres(plant, scene_graph, exo.feet)
    instance = plant.GetBodyByName(exo.feet[0]).model_instance()
    both, sizes = add_zmp_and_cop(builder, plant, spheres)
    zmp = builder.AddSystem(InverseDynamicsZmp(plant))
    builder.Connect(plant.get_state_output_port(), zmp.GetInputPort("state"))
    builder.Connect(plant.get_generalized_acceleration_output_port(),
                    zmp.GetInputPort("generalized_acceleration"))
    cop = builder.AddSystem(FlatGroundCenterOfPressure(plant, spheres))
    builder.Connect(plant.get_state_output_port(), cop.GetInputPort("state"))
    builder.Connect(plant.get_generalized_contact_forces_output_port(instance),
                    cop.GetInputPort("generalized_contact_forces"))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plan = exo.plan("", 1.0, None)
    exo.set_initial_state(plant, plant.GetMyContextFromRoot(context), plan, None)
    simulator = Simulator(diagram, context)
    assert sizes == (2, cop.GetOutputPort("summary").size())
    loaded = 0
    for t in (0.0, 0.05, 0.2, 0.35, 0.5):  # standing, then collapsing under zero torque
        simulator.AdvanceTo(t)
        expected = np.concatenate([
            zmp.GetOutputPort("zmp").Eval(zmp.GetMyContextFromRoot(context)),
            cop.GetOutputPort("summary").Eval(cop.GetMyContextFromRoot(context))])
        value = both.Eval(both.get_system().GetMyContextFromRoot(context))
        np.testing.assert_array_equal(value, expected)
        loaded += bool(np.isfinite(value[2]) and value[4] > 0)
    assert loaded >= 3  # the feet carry the walker at most of these instants


def test_a_plant_the_formulas_refuse_is_refused():
    exo = get_robot("exo")
    builder = DiagramBuilder()
    plant = make_exo_plant(0.0, builder)  # continuous: its contact forces are not a step's
    spheres = foot_spheres(plant, next(s for s in builder.GetSystems()
                                       if isinstance(s, SceneGraph)), exo.feet)
    with pytest.raises(ValueError, match="discrete plant"):
        add_zmp_and_cop(builder, plant, spheres)
