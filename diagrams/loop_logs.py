"""What a closed loop logs beyond its ports: the reference as the law was given it, and the
walkers' balance signals (multibody ZMP, contact CoP, foot contact counts)."""

import math

from pydrake.geometry import SceneGraph
from pydrake.systems.primitives import ZeroOrderHold

from smclab.models.terrain import Slope
from smclab.systems.contact_cop import foot_spheres
from smclab.systems.ground_reaction import CenterOfPressure
from smclab.systems.zmp_cop import add_zmp_and_cop
from smclab.systems.zmp_dynamics import InverseDynamicsZmp

__all__ = ["add_balance_logs", "log_reference"]


def log_reference(builder, logs, reference):
    """Log ``desired_state`` as the law was given it.

    A walking engine's feedback (a ``plant_state`` input) reads the plant, whose step at
    ``t_k`` runs before the law samples the reference. Read by the logger, which publishes
    before either, it would be evaluated a second time per tick and on another state. A C++
    hold sampling at the log's instants (each one a law tick too) logs the law's own value,
    from the same cached evaluation."""
    desired = reference.GetOutputPort("desired_state")
    if not reference.HasInputPort("plant_state"):
        logs.add("desired_state", desired)
        return
    hold = builder.AddNamedSystem("desired_state_sample",
                                  ZeroOrderHold(logs.period, desired.size()))
    builder.Connect(desired, hold.get_input_port())
    logs.add("desired_state", hold.get_output_port(), held=True)


def add_balance_logs(builder, plant, robot, logs, terrain=None):
    """Log the multibody ZMP (floating-base inverse dynamics, C++), contact CoP, foot counts,
    on the ground plane: ``z = 0``, or a :class:`~smclab.models.terrain.Slope` ``terrain``'s.

    On flat ground (``robot.flat_ground``) both come from one C++ formula added flat
    (:func:`~smclab.systems.zmp_cop.add_zmp_and_cop`); elsewhere the CoP reads the plant's
    ``contact_results`` in Python (:class:`~smclab.systems.ground_reaction.CenterOfPressure`)."""
    rise = math.tan(math.radians(terrain.angle)) if isinstance(terrain, Slope) else 0.0
    if robot.flat_ground:  # one formula, one multiplexer input for both
        scene_graph = next(s for s in builder.GetSystems() if isinstance(s, SceneGraph))
        port, (zmp, summary) = add_zmp_and_cop(
            builder, plant, foot_spheres(plant, scene_graph, robot.feet), rise,
            instance=plant.GetBodyByName(robot.feet[0]).model_instance())
        logs.add_parts(port, [("zmp", zmp), ("ground_contact", summary)])
        return
    zmp = builder.AddNamedSystem("zmp", InverseDynamicsZmp(plant, rise))
    builder.Connect(plant.get_state_output_port(), zmp.GetInputPort("state"))
    builder.Connect(plant.get_generalized_acceleration_output_port(),
                    zmp.GetInputPort("generalized_acceleration"))
    cop = builder.AddNamedSystem("cop", CenterOfPressure(plant, feet=robot.feet, rise=rise))
    builder.Connect(plant.get_contact_results_output_port(),
                    cop.GetInputPort("contact_results"))
    logs.add("zmp", zmp.GetOutputPort("zmp")).add("ground_contact", cop.GetOutputPort("summary"))
