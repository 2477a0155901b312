"""The ``arm`` setup: RISE vs twisting on the arm paper's 3-DOF planar manipulator (seed 002).

``make_arm_diagram`` wires the plant (``arm3.urdf``), a reference, the paper's disturbance, a
controller and loggers; ``run_arm`` simulates it and returns a :class:`RunResult`.

Sampling: the controller and the loggers run at ``period`` (1 ms); the plant is a discrete
``MultibodyPlant`` stepped at ``plant_time_step`` (default 1 ms, one plant step per control tick,
each integrating the zero-order-held torque). With the paper's gains this moves RISE's MRSE by
0.2 % and twisting's by 2 % against a continuous plant (``plant_time_step=0``, error-controlled
RK3), at half to a third of its cost; ``smclab reproduce`` reports the comparison.
"""

import dataclasses
import json

import numpy as np
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, LogVectorOutput, Multiplexer

from smclab.analysis.result import RunResult
from smclab.analysis.versions import versions
from smclab.diagrams.simulation import simulate
from smclab.models import configure_parser, model_url
from smclab.systems.controllers import RiseController, RiseGains, TwistingController, TwistingGains
from smclab.systems.disturbances import arm_paper_disturbance
from smclab.systems.references import arm_paper_reference

__all__ = ["ARM_CONTROLLERS", "ArmDiagram", "make_arm_diagram", "make_arm_plant", "run_arm"]

#: Controller name -> (LeafSystem class, gains class).
ARM_CONTROLLERS = {
    "rise": (RiseController, RiseGains),
    "twisting": (TwistingController, TwistingGains),
}

PAPER_MRSE = {"twisting": 0.001629, "rise": 0.001139}  # arm paper Tables 3 and 4
DEFAULT_DURATION = 10.0
DEFAULT_PERIOD = 1e-3
DEFAULT_PLANT_TIME_STEP = 1e-3


@dataclasses.dataclass
class ArmDiagram:
    """A built arm diagram and handles to its parts."""

    diagram: object
    plant: object
    controller: object
    reference: object
    disturbance: object
    logger: object
    joint_names: tuple
    metadata: dict


def add_logger(builder, period, ports):
    """One ``VectorLogSink`` at ``period`` over the concatenation of ``ports``.

    A single sink behind a C++ ``Multiplexer`` costs one publish event per sample instead of
    one per signal. A ``None`` entry logs zeros of width 3 (an absent disturbance).
    """
    sizes = [3 if port is None else port.size() for port in ports]
    mux = builder.AddNamedSystem("log_mux", Multiplexer(sizes))
    for k, port in enumerate(ports):
        if port is None:
            port = builder.AddSystem(ConstantVectorSource(np.zeros(3))).get_output_port()
        builder.Connect(port, mux.get_input_port(k))
    return LogVectorOutput(mux.get_output_port(), builder, period)


def make_arm_plant(time_step=DEFAULT_PLANT_TIME_STEP, builder=None):
    """``MultibodyPlant`` of ``arm3.urdf`` with the base welded to the world.

    With ``builder`` the plant (and a scene graph) is added to it; returns the plant.
    """
    if builder is None:
        plant = MultibodyPlant(time_step=time_step)
    else:
        plant, _ = AddMultibodyPlantSceneGraph(builder, time_step=time_step)
    configure_parser(Parser(plant)).AddModels(url=model_url("arm3.urdf"))
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base"))
    plant.Finalize()
    return plant


def resolve_gains(controller, gains=None):
    """Gains object for ``controller`` from ``None``, a gains instance or ``{name: value}``."""
    if controller not in ARM_CONTROLLERS:
        raise ValueError(f"unknown arm controller {controller!r}; valid: "
                         f"{', '.join(ARM_CONTROLLERS)}")
    return ARM_CONTROLLERS[controller][1].coerce(gains)


def make_arm_diagram(controller="rise", gains=None, *, period=DEFAULT_PERIOD,
                     plant_time_step=DEFAULT_PLANT_TIME_STEP, disturbance=True,
                     reference=None):
    """Build plant + controller + reference + disturbance + loggers for the arm.

    Parameters
    ----------
    controller : {"rise", "twisting"}
    gains : RiseGains, TwistingGains or dict, optional
        Defaults are the paper's (Tables 3-4); a dict overrides single fields.
    period : float
        Controller and logging period (s).
    plant_time_step : float
        Discrete plant step (s).
    disturbance : bool or float
        Scale of the paper's ``tau_d`` (``True`` or 1.0: as in the paper; ``False`` or 0: none).
    reference : Diagram, optional
        A reference source with ``desired_state`` and ``desired_acceleration`` outputs
        (default: the paper's sinusoids).

    Returns
    -------
    ArmDiagram
    """
    gains = resolve_gains(controller, gains)
    controller_class = ARM_CONTROLLERS[controller][0]
    builder = DiagramBuilder()
    plant = builder.AddNamedSystem("plant", make_arm_plant(plant_time_step))
    n = plant.num_actuated_dofs()
    law = builder.AddNamedSystem("controller", controller_class(n, gains, period=period))
    reference = builder.AddNamedSystem(
        "reference", arm_paper_reference() if reference is None else reference)
    builder.Connect(plant.get_state_output_port(), law.GetInputPort("state"))
    builder.Connect(reference.GetOutputPort("desired_state"), law.GetInputPort("desired_state"))
    builder.Connect(reference.GetOutputPort("desired_acceleration"),
                    law.GetInputPort("desired_acceleration"))
    builder.Connect(law.GetOutputPort("control"), plant.get_actuation_input_port())
    source = None
    scale = float(disturbance)
    if scale:
        source = builder.AddNamedSystem("disturbance", arm_paper_disturbance(scale))
        builder.Connect(source.GetOutputPort("generalized_force"),
                        plant.get_applied_generalized_force_input_port())
    logger = add_logger(builder, period, [
        plant.get_state_output_port(), reference.GetOutputPort("desired_state"),
        law.GetOutputPort("control"),
        source.GetOutputPort("disturbance") if source is not None else None])
    diagram = builder.Build()
    diagram.set_name(f"arm_{controller}")
    joint_names = tuple(plant.get_joint(plant.get_joint_actuator(a).joint().index()).name()
                        for a in plant.GetJointActuatorIndices())
    metadata = {
        "setup": "arm",
        "controller": controller,
        "scenario": None,
        "gains": gains.as_dict(),
        "controller_period": period,
        "plant_time_step": plant_time_step,
        "disturbance_scale": scale,
    }
    return ArmDiagram(diagram, plant, law, reference, source, logger, joint_names, metadata)


def run_arm(controller="rise", gains=None, *, duration=DEFAULT_DURATION, period=DEFAULT_PERIOD,
            plant_time_step=DEFAULT_PLANT_TIME_STEP, disturbance=True, q0=None, v0=None,
            progress=None):
    """Simulate the arm from ``q(0) = q0, v(0) = v0`` (default zero) for ``duration`` seconds.

    Returns
    -------
    RunResult
        Sampled at ``period``; ``control`` at ``t_k`` is the torque held over
        ``[t_k, t_k + period)``.

    Raises
    ------
    ValueError
        For an unknown controller or bad gains, before anything is simulated.
    SimulationDiverged
        If the arm's state blew up.
    """
    setup = make_arm_diagram(controller, gains, period=period, plant_time_step=plant_time_step,
                             disturbance=disturbance)
    context = setup.diagram.CreateDefaultContext()
    plant_context = setup.plant.GetMyContextFromRoot(context)
    n = len(setup.joint_names)
    setup.plant.SetPositions(plant_context, np.zeros(n) if q0 is None else q0)
    setup.plant.SetVelocities(plant_context, np.zeros(n) if v0 is None else v0)
    simulate(setup.diagram, context, duration, plant=setup.plant, plant_context=plant_context,
             progress=progress, description=f"arm/{controller}")
    return collect_result(setup, context)


def collect_result(setup, context):
    """Assemble a :class:`RunResult` from an arm diagram's logger after a run."""
    log = setup.logger.FindLog(context)
    n = len(setup.joint_names)
    data = log.data().T  # columns: q, v, q_d, v_d, control, disturbance
    # The control logged at t_k is the value held *before* the update at t_k; shift by one
    # sample so row k is the torque applied over [t_k, t_k + period).
    control = data[:, 4 * n:5 * n]
    control = np.vstack([control[1:], control[-1:]])
    metadata = dict(setup.metadata, **versions())
    json.dumps(metadata)  # fail here, not at save time, if something is not serialisable
    return RunResult(time=log.sample_times(), q=data[:, :n], v=data[:, n:2 * n],
                     q_desired=data[:, 2 * n:3 * n], v_desired=data[:, 3 * n:4 * n],
                     control=control, disturbance=data[:, 5 * n:6 * n],
                     joint_names=setup.joint_names, metadata=metadata)
