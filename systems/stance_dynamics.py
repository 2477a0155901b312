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
(or, with the model's ``cpp_double_support``, :mod:`~smclab.systems.double_support`) and flight.

A foot rolling alone on its toe or heel edge (toe-off, heel strike) is the same tree rooted at the
edge sphere's centre, :class:`EdgeSupportInverseDynamics`. There the root's pitch is free and
rolling ties its x to it, ``vdot_root = s (r, 0, 1)``, and the root's rows of the torques are
the contact's (``tau_pitch + r tau_x = 0``). Inverse dynamics is affine in ``s``, so two C++
``InverseDynamics`` passes (``s = 0`` and ``s = 1``) give ``s`` and the torques exactly.
"""

import numpy as np
import pydrake.symbolic as sym
from pydrake.systems.framework import BasicVector, Diagram, DiagramBuilder, LeafSystem
from pydrake.systems.primitives import (
    AffineSystem,
    MatrixGain,
    Multiplexer,
    SymbolicVectorSystem,
)

from smclab.systems.double_support import add_double_support
from smclab.systems.foot_contact import FLAT
from smclab.systems.rerooted_tree import (
    inverse_dynamics,
    rerooted_plant,
    tree_maps,
    tree_matrices,
)

__all__ = ["EdgeSupportInverseDynamics", "SingleSupportInverseDynamics", "StanceFeedForward",
           "add_edge_torques", "rerooted_plant"]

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
        torques = add_edge_torques(builder, self.tree, radius, to_actuators,
                                   state.get_output_port(), acceleration.get_output_port())
        builder.ExportInput(state.get_input_port(), "plant_state")
        builder.ExportInput(acceleration.get_input_port(), "desired_acceleration")
        builder.ExportOutput(torques, "tau")
        builder.BuildInto(self)


def add_edge_torques(builder, tree, radius, to_actuators, tree_state, tree_acceleration,
                     prefix=""):
    """Add the edge support's passes to ``builder``: two C++ ``InverseDynamics`` of ``tree``
    (rooted at the edge sphere's centre) at ``s = 0`` and ``s = 1`` from the output ports
    ``tree_state`` and ``tree_acceleration``, and the ``SymbolicVectorSystem`` that solves for
    ``s``; returns its output port, the torques in actuator order (``to_actuators`` maps the
    tree's generalized forces to them)."""
    start = {name: tree.GetJointByName(name).velocity_start()
             for name in ("root_x", "root_z", "root_pitch")}
    n = tree.num_velocities()
    unit = np.zeros(n)
    unit[start["root_x"]], unit[start["root_pitch"]] = radius, 1.0  # s = 1, rolling
    # y = unit + I a: the tree's accelerations at s = 1, as an adder of a constant would sum.
    shifted = builder.AddNamedSystem(f"{prefix}shifted_acceleration", AffineSystem(
        np.zeros((0, 0)), np.zeros((0, n)), np.zeros(0), np.zeros((n, 0)), np.eye(n), unit))
    builder.Connect(tree_acceleration, shifted.get_input_port())
    # tau(s) = tau0 + s (tau1 - tau0); the contact leaves no torque about the root:
    # f(s) = tau_pitch + r tau_x = 0.
    tau0, tau1 = sym.MakeVectorVariable(n, "tau0"), sym.MakeVectorVariable(n, "tau1")
    pitch, x = start["root_pitch"], start["root_x"]
    f0, f1 = tau0[pitch] + radius * tau0[x], tau1[pitch] + radius * tau1[x]
    s = -f0 / (f1 - f0)
    # (to_actuators is a selection: one 1 per row)
    torques = [tau0[i] + s * (tau1[i] - tau0[i]) for i in np.argmax(to_actuators, axis=1)]
    combine = builder.AddNamedSystem(f"{prefix}edge_torques", SymbolicVectorSystem(
        input=np.concatenate([tau0, tau1]), output=np.array(torques, dtype=object)))
    stack = builder.AddNamedSystem(f"{prefix}both_passes", Multiplexer([n, n]))
    for k, source in enumerate((tree_acceleration, shifted.get_output_port())):
        dynamics = builder.AddNamedSystem(f"{prefix}inverse_dynamics_{k}",
                                          inverse_dynamics(tree))
        builder.Connect(tree_state, dynamics.get_input_port_estimated_state())
        builder.Connect(source, dynamics.get_input_port_desired_acceleration())
        builder.Connect(dynamics.get_output_port_generalized_force(), stack.get_input_port(k))
    builder.Connect(stack.get_output_port(), combine.get_input_port())
    return combine.get_output_port()


class _SupportSwitch(LeafSystem):
    """``tau_hat`` by the stance: the C++ chain of the feet on the ground (only that input is
    evaluated), else ``NominalModel``.

    ``chains`` maps the feet on the ground (as ``NominalModel._feet_on`` gives them) to the
    chain's input size and the entries of its output that are the torques (``None``: all)."""

    def __init__(self, model, chains):
        super().__init__()
        n, nx = model.num_actuators, model.plant.num_positions() + model.plant.num_velocities()
        self._model = model
        self._state = self.DeclareVectorInputPort("plant_state", nx)
        self._acceleration = self.DeclareVectorInputPort("desired_acceleration", n)
        self._stance = self.DeclareVectorInputPort("stance", model.num_contacts)
        self._chains = {feet: (self.DeclareVectorInputPort(_port_name(feet), size), select)
                        for feet, (size, select) in chains.items()}
        self._by_stance = {}  # the stance's raw bytes -> (chain port, selection, feet)
        # No state: the torques depend on the inputs alone (not on time).
        self.DeclareVectorOutputPort("tau", BasicVector(n), self._calc,
                                     prerequisites_of_calc={self.all_input_ports_ticket()})

    def _lookup(self, stance):
        feet = self._model._feet_on(stance)
        port, select = self._chains.get(feet, (None, None))
        if len(self._by_stance) < 64:  # a schedule of a few codes; never grow without bound
            self._by_stance[stance.tobytes()] = port, select, feet
        return port, select, feet

    def _calc(self, context, output):
        stance = self._stance.Eval(context)
        entry = self._by_stance.get(stance.tobytes())
        port, select, feet = self._lookup(stance) if entry is None else entry
        if port is not None:
            value = port.Eval(context)
            output.SetFromVector(value if select is None else value[select])
            return
        output.SetFromVector(self._model._solve_feet(self._state.Eval(context),
                                                     self._acceleration.Eval(context), feet)[0])


def _port_name(feet):
    return "tau_" + "_".join(f"{k}_{code}" for k, code in feet)


class StanceFeedForward(Diagram):
    """A walker's ``tau_hat(plant_state, a*, stance)`` with single support in C++.

    Input ports ``plant_state``, ``desired_acceleration`` and ``stance`` (one entry per foot,
    > 0.5 on the ground); output ``tau``. Equal to ``model(plant_state, a*, stance)`` to
    round-off.

    Per foot, one pair of ``MatrixGain`` maps into its re-rooted trees (the same for the flat
    sole and the edges) feeds the flat support's ``InverseDynamics`` and the edges' passes
    (:func:`add_edge_torques`); an edge is built only when the model expects its code
    (``NominalModel.expect_stances``). Every system in a diagram costs time at every step,
    evaluated or not, so the chains share what they can.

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
        self._trees = []  # the plants of the InverseDynamics systems must outlive them
        builder = DiagramBuilder()
        outputs, maps, per_foot = {}, [], []
        for k, contact in enumerate(model.contacts):
            state, acceleration, chains = self._add_foot(builder, k, contact)
            maps += [("plant_state", state.get_input_port()),
                     ("desired_acceleration", acceleration.get_input_port())]
            per_foot.append((state, acceleration))
            outputs.update(chains)
        if (model.cpp_double_support and model.num_contacts == 2
                and (model.expected_stances is None or FLAT in model.expected_stances)):
            chains, rest = self._add_double_support(builder, *per_foot[0])
            outputs.update(chains)
            maps.append(("plant_state", rest))
        switch = builder.AddNamedSystem("support_switch", _SupportSwitch(model, {
            feet: (port.size(), select) for feet, (port, select) in outputs.items()}))
        for feet, (port, _) in outputs.items():
            builder.Connect(port, switch.GetInputPort(_port_name(feet)))
        for name in ("plant_state", "desired_acceleration", "stance"):
            builder.ExportInput(switch.GetInputPort(name), name)
        for name, port in maps:
            builder.ConnectInput(name, port)
        builder.ExportOutput(switch.GetOutputPort("tau"), "tau")
        builder.BuildInto(self)

    def _add_double_support(self, builder, state, acceleration):
        """Both feet flat, in C++ on the first foot's flat tree and maps; returns ``{feet:
        (output port, None)}`` and the input that takes the walker's state."""
        model = self.model
        a, b = model.contacts[:2]
        tau, rest, probe = add_double_support(
            builder, model.plant, self._trees[0], (a.body, b.body),
            (a.point(FLAT), b.point(FLAT)), model.context, self._state_map,
            state.get_output_port(), acceleration.get_output_port(), self._to_actuators,
            prefix="double_")
        self._trees.append(probe)
        return {((0, FLAT), (1, FLAT)): (tau, None)}, rest

    def _add_foot(self, builder, k, contact):
        """Foot ``k``'s maps (state, acceleration) and its chains, ``{feet: (output port,
        selection)}``."""
        model, body = self.model, contact.body
        tree = rerooted_plant(model.plant, body, contact.point(FLAT), model.context)
        S, A, T = tree_matrices(model.plant, tree, body)
        if k == 0:  # the double support's tree is this one
            self._state_map, self._to_actuators = S, T
        state = builder.AddNamedSystem(f"{body}_tree_state", MatrixGain(S))
        acceleration = builder.AddNamedSystem(f"{body}_tree_acceleration", MatrixGain(A))
        self._trees.append(tree)
        flat = builder.AddNamedSystem(f"{body}_flat_inverse_dynamics", inverse_dynamics(tree))
        builder.Connect(state.get_output_port(), flat.get_input_port_estimated_state())
        builder.Connect(acceleration.get_output_port(),
                        flat.get_input_port_desired_acceleration())
        select = np.argmax(T, axis=1)  # T is a selection: one 1 per row
        if not np.array_equal(T, np.eye(T.shape[1])[select]):
            raise ValueError(f"foot {body!r}: the tree's actuators are not a selection")
        chains = {((k, FLAT),): (flat.get_output_port_generalized_force(), select)}
        for code, (_, centre, radius) in model._edges[k].items():
            if model.expected_stances is not None and code not in model.expected_stances:
                continue  # never asked for: NominalModel's solve covers it anyway
            edge_tree = rerooted_plant(model.plant, body, centre.ravel(), model.context)
            if not all(np.array_equal(a, b) for a, b in zip(
                    tree_matrices(model.plant, edge_tree, body), (S, A, T))):
                raise ValueError(f"foot {body!r}: its edge tree's layout differs from its "
                                 "flat tree's")
            self._trees.append(edge_tree)
            chains[((k, code),)] = (add_edge_torques(
                builder, edge_tree, radius, T, state.get_output_port(),
                acceleration.get_output_port(), prefix=f"{body}_{code}_"), None)
        return state, acceleration, chains
