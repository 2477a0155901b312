"""``connect_generalized_force``: every source connected to the plant's generalized-force
input adds into it, however many there are."""

import numpy as np
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import RevoluteJoint, SpatialInertia, UnitInertia
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams.robots.disturbances import connect_generalized_force


def test_three_sources_add_into_the_plants_generalized_force():
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    link = plant.AddRigidBody("link", SpatialInertia(1.0, np.zeros(3), UnitInertia(1, 1, 1)))
    plant.AddJoint(RevoluteJoint("joint", plant.world_frame(), link.body_frame(),
                                 [0.0, 0.0, 1.0]))
    plant.Finalize()
    forces = (1.5, -0.25, 4.0)
    for force in forces:
        source = builder.AddSystem(ConstantVectorSource([force]))
        connect_generalized_force(builder, plant, source.get_output_port())
    names = {system.get_name() for system in builder.GetSystems()}
    assert {"generalized_forces", "generalized_forces_2"} <= names
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    applied = plant.get_applied_generalized_force_input_port().Eval(
        plant.GetMyContextFromRoot(context))
    assert applied[0] == sum(forces)
