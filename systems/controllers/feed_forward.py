"""The nominal model's feed-forward ``tau_hat(plant_state, a*, stance)`` as C++ systems.

The C++ forms of the model-based laws (the PD, SMC, adaptive super-twisting) add this to their
model-free part: Drake's ``InverseDynamics`` for a fixed-base model (the arm), and
:class:`~smclab.systems.stance_dynamics.StanceFeedForward` for a planar walker's
stance-constrained one (the exo).
"""

import numpy as np
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.primitives import MatrixGain

from smclab.systems.stance_dynamics import StanceFeedForward

__all__ = ["add_feed_forward", "feed_forward_reasons"]


def feed_forward_reasons(model):
    """Why ``model`` has no C++ feed-forward (an empty list when it has one)."""
    if model is not None and model.num_contacts and not model.planar:
        return ["takes a stance-constrained nominal model of a non-planar walker"]
    if model is not None and not model.num_contacts and not model.default_parameters:
        # Drake's InverseDynamics evaluates its plant at the default parameters.
        return ["takes a nominal model with changed masses (C++ InverseDynamics reads the "
                "plant's default ones)"]
    return []


def add_feed_forward(builder, model, prefix="model"):
    """Add ``tau_hat`` of ``model`` to ``builder``.

    Returns
    -------
    output : OutputPort
        ``tau_hat`` in actuator order.
    inputs : dict
        Input ports to export, by name: ``desired_acceleration`` (``a*``, actuator order),
        ``plant_state`` and, for a walker, ``stance``.
    """
    if feed_forward_reasons(model):
        raise ValueError(f"no C++ feed-forward: it {feed_forward_reasons(model)[0]}")
    if model.num_contacts:
        feed_forward = builder.AddNamedSystem(f"{prefix}_stance_feed_forward",
                                              StanceFeedForward(model))
        return feed_forward.GetOutputPort("tau"), {
            name: feed_forward.GetInputPort(name)
            for name in ("desired_acceleration", "plant_state", "stance")}
    B = np.asarray(model.plant.MakeActuationMatrix())  # actuator order <-> velocity order
    dynamics = builder.AddNamedSystem(f"{prefix}_inverse_dynamics", InverseDynamics(
        model.plant, InverseDynamics.InverseDynamicsMode.kInverseDynamics))
    if B.shape[0] == B.shape[1] and np.array_equal(B, np.eye(B.shape[0])):
        # Actuators in velocity order (the arm): no reordering, two systems fewer per step.
        return dynamics.get_output_port_generalized_force(), {
            "desired_acceleration": dynamics.get_input_port_desired_acceleration(),
            "plant_state": dynamics.get_input_port_estimated_state()}
    to_velocities = builder.AddNamedSystem(f"{prefix}_a_to_vdot", MatrixGain(B))
    to_actuators = builder.AddNamedSystem(f"{prefix}_to_actuators", MatrixGain(B.T))
    builder.Connect(to_velocities.get_output_port(),
                    dynamics.get_input_port_desired_acceleration())
    builder.Connect(dynamics.get_output_port_generalized_force(), to_actuators.get_input_port())
    return to_actuators.get_output_port(), {
        "desired_acceleration": to_velocities.get_input_port(),
        "plant_state": dynamics.get_input_port_estimated_state()}
