"""The stance-constrained nominal model in C++ for single support: the walker re-rooted at its
stance foot.

In single support :class:`~smclab.systems.inverse_dynamics.NominalModel` holds the stance foot's
contact frame still (``J_c vdot + Jdot_c v = 0``) and returns the joint torques that give the
desired joint accelerations ``a*``. The same tree re-rooted at that frame
(:func:`~smclab.systems.rerooted_tree.rerooted_plant`: each leg joint reversed, so its angle and its
torque keep their values) has the contact frame's motion as its root coordinates, so the constraint
is ``vdot_root = 0`` and the torques are that tree's plain inverse dynamics, Drake's C++
``InverseDynamics``. Its state is a constant linear map of the walker's: the root's pitch and pitch
rate are sums of the walker's, the joints are the same joints, and the root's position and
translational velocity can be zero (uniform gravity and a Galilean change of frame leave the torques
unchanged). ``tests/test_stance_dynamics.py`` checks the torques against ``NominalModel`` to
round-off.

:class:`StanceFeedForward` is the walker's ``tau_hat(x, a*, stance)``: the re-rooted inverse
dynamics of the foot on the ground in single support (one Python switch per tick reads the
stance and evaluates only that foot's C++ chain), ``NominalModel`` itself in double support
and flight.

A foot rolling alone on its toe or heel edge (toe-off, heel strike) is the same tree rooted at the
edge sphere's centre, :class:`EdgeSupportInverseDynamics`. There the root's pitch is free and
rolling ties its x to it, ``vdot_root = s (r, 0, 1)``, and the root's rows of the torques are
the contact's (``tau_pitch + r tau_x = 0``). Inverse dynamics is affine in ``s``, so two C++
``InverseDynamics`` passes (``s = 0`` and ``s = 1``) give ``s`` and the torques exactly.
"""

import functools

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    MatrixGain,
    Multiplexer,
    SymbolicVectorSystem,
)

from smclab.systems.foot_contact import FLAT
from smclab.systems.rerooted_tree import inverse_dynamics, rerooted_plant, tree_maps

__all__ = ["EdgeSupportInverseDynamics", "SingleSupportInverseDynamics", "StanceFeedForward",
           "rerooted_plant"]

class SingleSupportInverseDynamics(Diagram):
    """``tau_hat`` with ``foot`` held on the ground, in C++ (see the module docstring).

    Input ports ``plant_state`` (the walker's, ``nq + nv``) and ``desired_acceleration``
    (``a*``, actuator order); output ``tau`` (actuator order). Three ``MatrixGain`` maps around
    Drake's ``InverseDynamics`` of :func:`rerooted_plant`.

    Parameters
    ----------
    plant : MultibodyPlant
        The walker's nominal (continuous, ground-free) plant, a planar floating base.
    foot : str
        The stance foot's body.
    contact_offset : array_like
        Its contact frame's origin in the foot frame (as ``NominalModel``'s contacts).
    context : Context, optional
        ``plant``'s context whose body inertias the tree takes (a model's own, e.g. with
        its masses scaled); default ``plant``'s default context.
    """

    def __init__(self, plant, foot, contact_offset, context=None):
        super().__init__()
        builder = DiagramBuilder()
        self.tree, state, acceleration, to_actuators = tree_maps(builder, plant, foot,
                                                                   contact_offset, context)
        dynamics = builder.AddNamedSystem("inverse_dynamics", inverse_dynamics(self.tree))
        torque = builder.AddNamedSystem("to_actuators", MatrixGain(to_actuators))
        builder.Connect(state.get_output_port(), dynamics.get_input_port_estimated_state())
        builder.Connect(acceleration.get_output_port(),
                        dynamics.get_input_port_desired_acceleration())
        builder.Connect(dynamics.get_output_port_generalized_force(), torque.get_input_port())
        builder.ExportInput(state.get_input_port(), "plant_state")
        builder.ExportInput(acceleration.get_input_port(), "desired_acceleration")
        builder.ExportOutput(torque.get_output_port(), "tau")
        builder.BuildInto(self)


class EdgeSupportInverseDynamics(Diagram):
    """``tau_hat`` with ``foot`` alone on the ground, rolling on the edge sphere at ``centre``
    (radius ``radius``, in the foot frame), its pitch free; in C++ (module docstring).

    Ports and ``context`` as :class:`SingleSupportInverseDynamics`'s.
    """

    def __init__(self, plant, foot, centre, radius, context=None):
        super().__init__()
        builder = DiagramBuilder()
        self.tree, state, acceleration, to_actuators = tree_maps(builder, plant, foot, centre,
                                                                   context)
        tree = self.tree
        start = {name: tree.GetJointByName(name).velocity_start()
                 for name in ("root_x", "root_z", "root_pitch")}
        unit = np.zeros(tree.num_velocities())
        unit[start["root_x"]], unit[start["root_pitch"]] = radius, 1.0  # s = 1, rolling
        offset = builder.AddNamedSystem("unit_pitch", ConstantVectorSource(unit))
        shifted = builder.AddNamedSystem("shifted_acceleration", Adder(2, unit.size))
        builder.Connect(acceleration.get_output_port(), shifted.get_input_port(0))
        builder.Connect(offset.get_output_port(), shifted.get_input_port(1))
        # tau(s) = tau0 + s (tau1 - tau0); the contact leaves no torque about the root:
        # f(s) = tau_pitch + r tau_x = 0.
        n = unit.size
        tau0, tau1 = sym.MakeVectorVariable(n, "tau0"), sym.MakeVectorVariable(n, "tau1")
        pitch, x = start["root_pitch"], start["root_x"]
        f0, f1 = tau0[pitch] + radius * tau0[x], tau1[pitch] + radius * tau1[x]
        s = -f0 / (f1 - f0)
        # (to_actuators is a selection: one 1 per row)
        torques = [tau0[i] + s * (tau1[i] - tau0[i]) for i in np.argmax(to_actuators, axis=1)]
        combine = builder.AddNamedSystem("edge_torques", SymbolicVectorSystem(
            input=np.concatenate([tau0, tau1]), output=np.array(torques, dtype=object)))
        stack = builder.AddNamedSystem("both_passes", Multiplexer([n, n]))
        for k, source in enumerate((acceleration, shifted)):
            dynamics = builder.AddNamedSystem(f"inverse_dynamics_{k}", inverse_dynamics(tree))
            builder.Connect(state.get_output_port(), dynamics.get_input_port_estimated_state())
            builder.Connect(source.get_output_port(),
                            dynamics.get_input_port_desired_acceleration())
            builder.Connect(dynamics.get_output_port_generalized_force(), stack.get_input_port(k))
        builder.Connect(stack.get_output_port(), combine.get_input_port())
        builder.ExportInput(state.get_input_port(), "plant_state")
        builder.ExportInput(acceleration.get_input_port(), "desired_acceleration")
        builder.ExportOutput(combine.get_output_port(), "tau")
        builder.BuildInto(self)


def _single_supports(model):
    """``{(foot, code): (port name, system factory)}`` of every single support in C++."""
    supports = {}
    for k, contact in enumerate(model.contacts):
        supports[(k, FLAT)] = (f"tau_{k}", functools.partial(
            SingleSupportInverseDynamics, model.plant, contact.body, contact.point(FLAT),
            model.context))
        for code, (_, centre, radius) in model._edges[k].items():
            if model.expected_stances is not None and code not in model.expected_stances:
                continue  # never asked for: NominalModel's solve covers it anyway
            supports[(k, code)] = (f"tau_{k}_{code}", functools.partial(
                EdgeSupportInverseDynamics, model.plant, contact.body, centre.ravel(), radius,
                model.context))
    return supports


class _SupportSwitch(LeafSystem):
    """``tau_hat`` by the stance: the single-support chain of the foot on the ground, flat or on
    an edge (only that input is evaluated), else ``NominalModel``."""

    def __init__(self, model):
        super().__init__()
        n, nx = model.num_actuators, model.plant.num_positions() + model.plant.num_velocities()
        self._model = model
        self._state = self.DeclareVectorInputPort("plant_state", nx)
        self._acceleration = self.DeclareVectorInputPort("desired_acceleration", n)
        self._stance = self.DeclareVectorInputPort("stance", model.num_contacts)
        self._single = {support: self.DeclareVectorInputPort(name, n)
                        for support, (name, _) in _single_supports(model).items()}
        self.DeclareVectorOutputPort("tau", BasicVector(n), self._calc)

    def _calc(self, context, output):
        stance = self._stance.Eval(context)
        feet = self._model._feet_on(stance)  # ((foot, code), ...) on the ground (cached)
        if len(feet) == 1:
            output.SetFromVector(self._single[feet[0]].Eval(context))
            return
        output.SetFromVector(self._model(self._state.Eval(context),
                                         self._acceleration.Eval(context), stance))


class StanceFeedForward(Diagram):
    """A walker's ``tau_hat(plant_state, a*, stance)`` with single support in C++.

    Input ports ``plant_state``, ``desired_acceleration`` and ``stance`` (one entry per foot,
    > 0.5 on the ground); output ``tau``. Equal to ``model(plant_state, a*, stance)`` to
    round-off.

    Parameters
    ----------
    model : NominalModel
        A walker's model (with contacts), planar, every contact's foot a body of its plant.
    """

    def __init__(self, model):
        super().__init__()
        if not model.num_contacts or not model.planar:
            raise ValueError("StanceFeedForward needs a planar walker's NominalModel")
        self.model = model
        builder = DiagramBuilder()
        switch = builder.AddNamedSystem("support_switch", _SupportSwitch(model))
        builder.ExportInput(switch.GetInputPort("plant_state"), "plant_state")
        builder.ExportInput(switch.GetInputPort("desired_acceleration"), "desired_acceleration")
        builder.ExportInput(switch.GetInputPort("stance"), "stance")
        for (k, code), (name, make) in _single_supports(model).items():
            single = builder.AddNamedSystem(f"single_support_{model.contacts[k].body}_{code}",
                                            make())
            builder.ConnectInput("plant_state", single.GetInputPort("plant_state"))
            builder.ConnectInput("desired_acceleration",
                                 single.GetInputPort("desired_acceleration"))
            builder.Connect(single.GetOutputPort("tau"), switch.GetInputPort(name))
        builder.ExportOutput(switch.GetOutputPort("tau"), "tau")
        builder.BuildInto(self)
