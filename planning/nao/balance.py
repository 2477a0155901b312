"""The walking engine's online part: torso-attitude and CoM feedback on the joint references.

The plan keeps the torso level. A position-servoed NAO that rocks on its sole edges tilts as
one rigid body with its stance foot, which the joint servos cannot see (the joint angles stay
on the plan). Aldebaran's and B-Human's NAO walks close that loop in the engine with the
torso's inertial unit; so does this one. Every law runs behind it alike: it changes the joint
*references* (``desired_state``) that any law tracks, never a law's torque.

With the torso's roll and pitch (the inertial unit's angles) and its angular velocity (the
gyro), :class:`WalkFeedback` gives each leg planned on the ground, weighted by its ramped stance
share, the ankle and hip strategies against the tilt (the legs sharing the gyro terms when both
are down); shifts the torso against the CoM's error
from the plan; puts the feet down on their planned footholds and heading; and keeps the swing
foot level. :class:`BalanceGains` states each term and its sign.

The feedback reads the plant's state, or the state its sensors give
(:mod:`smclab.diagrams.robots.nao_sensing`), and, for its FSR terms, the soles' FSRs: in
:class:`BalancedReference` with a ``period``, at the instants of that cycle, held (or
extrapolated) between them, optionally with the attitude terms at every sample in C++
(:class:`AttitudeFeedback`); without one, at every sample of the law. Its only state is the
optional held sample of the plant's state for the averaged rates (:func:`averaged_rates`).
"""

import dataclasses

from pydrake.systems.framework import Diagram, DiagramBuilder
from pydrake.systems.primitives import Adder, Multiplexer

from smclab.planning.nao.attitude import ATTITUDE_TERMS, AttitudeFeedback
from smclab.planning.nao.averaged_rates import averaged_rates
from smclab.planning.nao.balance_gains import MAX_SHIFT, BalanceGains
from smclab.planning.nao.force_difference import ForceDifference
from smclab.planning.nao.step_adjustment import add_step_adjustment
from smclab.planning.nao.torso_jacobian import torso_jacobian
from smclab.planning.nao.walk_feedback import WalkFeedback
from smclab.systems.references import TrajectoryReference
from smclab.systems.sampled import GridSampled

__all__ = ["MAX_SHIFT", "AttitudeFeedback", "BalanceGains", "BalancedReference", "WalkFeedback",
           "averaged_rates", "torso_jacobian"]


class BalancedReference(Diagram):
    """The plan's joint reference plus :class:`WalkFeedback`.

    Input port ``plant_state`` (and ``fsr``, the soles' eight FSRs, when ``gains`` read
    them); output ports ``desired_state`` (2n) and
    ``desired_acceleration`` (n, the plan's). Parameters as :class:`WalkFeedback`, and
    ``rate_period`` (s, optional): given, the feedback reads the plant's velocities (the gyro,
    the CoM's rate) as their mean over the latest two instants of that grid
    (:func:`averaged_rates`), its positions as they are; and ``period`` (s, optional): the
    engine's cycle. Given, the feedback runs at the instants
    ``k period`` and is held between them (:class:`~smclab.systems.sampled.GridSampled`,
    ``hold`` its way between the instants: ``"zero"``, ``"ramp"`` or ``"extrapolate"``) while
    the plan moves at the law's rate; with ``hold="zero"`` at those instants the reference is
    the one without a period. Default: the feedback at every read. With a period and
    ``live_attitude``, only the CoM and foot terms (the kinematics, the costly Python) go on
    the grid; the torso-attitude terms run at every read in C++ (:class:`AttitudeFeedback`),
    and the sum at the grid instants is the whole engine's to round-off (with ``"zero"`` or
    ``"extrapolate"``). With ``step_adjustment`` (a :class:`~smclab.planning.nao.
    step_adjustment.StepAdjustment`; needs a ``period``), the step adjustment's joint
    corrections are added and the grid feedback refers to the plan it moves. ``lag`` (s): the
    age of the state and FSRs the engine reads (a sensor delay; :class:`WalkFeedback`'s).
    With ``gains.k_force_rate`` (needs a ``period``), the foot-force-difference control's
    corrections (:class:`~smclab.planning.nao.force_difference.ForceDifference`) are added.
    """

    def __init__(self, walk, gains, plant, period=None, hold="zero", live_attitude=False,
                 rate_period=None, step_adjustment=None, lag=0.0):
        super().__init__()
        if step_adjustment is not None and period is None:
            raise ValueError("step_adjustment runs on the engine's cycle: set feedback_period")
        if gains.k_force_rate and period is None:
            raise ValueError("balance.k_force_rate runs on the engine's cycle: set "
                             "feedback_period")
        n = walk.trajectory.rows()
        builder = DiagramBuilder()
        plan = builder.AddNamedSystem("plan", TrajectoryReference(walk.trajectory))
        systems, grid_gains = [], gains
        if period is not None and live_attitude:  # the attitude terms at every read, in C++
            systems.append(builder.AddNamedSystem(
                "attitude_feedback", AttitudeFeedback(walk, gains, plant)))
            grid_gains = dataclasses.replace(gains, **{f: 0.0 for f in ATTITUDE_TERMS})
        feedback = WalkFeedback(walk, grid_gains, plant, offsets=step_adjustment is not None,
                                lag=lag)
        if period is not None:
            feedback = GridSampled(feedback, period, hold)
        systems.append(builder.AddNamedSystem("walk_feedback", feedback))
        corrections = [system.get_output_port() for system in systems]
        nx = plant.num_positions() + plant.num_velocities()
        state_ports, fsr_ports, offsets = [], [], None
        if step_adjustment is not None:
            state, fsr, correction, offsets = add_step_adjustment(
                builder, walk, step_adjustment, plant, period, torso_jacobian(walk))
            corrections.append(correction)
            state_ports.append(state)
            fsr_ports.extend([fsr] if fsr is not None else [])
        if gains.k_force_rate:
            force = builder.AddNamedSystem("force_difference", ForceDifference(
                walk, gains.k_force_rate, gains.force_decay, period, lag))
            corrections.append(force.GetOutputPort("correction"))
            fsr_ports.append(force.GetInputPort("fsr"))
        adder = builder.AddNamedSystem("add_correction", Adder(1 + len(corrections), 2 * n))
        builder.Connect(plan.GetOutputPort("desired_state"), adder.get_input_port(0))
        for k, correction in enumerate(corrections):
            builder.Connect(correction, adder.get_input_port(1 + k))
        for feedback in systems:
            port = feedback.GetInputPort("plant_state")
            if port.size() > nx:  # the grid feedback reads the state, the FSRs, the offsets
                sizes = [nx] + ([8] if grid_gains.reads_fsr else []) + ([6] if offsets else [])
                mux = builder.AddNamedSystem("state_and_fsr", Multiplexer(sizes))
                builder.Connect(mux.get_output_port(), port)
                port = mux.get_input_port(0)
                if grid_gains.reads_fsr:
                    fsr_ports.append(mux.get_input_port(1))
                if offsets is not None:
                    builder.Connect(offsets, mux.get_input_port(len(sizes) - 1))
            if feedback.HasInputPort("fsr"):
                fsr_ports.append(feedback.GetInputPort("fsr"))
            state_ports.append(port)
        if rate_period is not None:
            inputs, read = averaged_rates(builder, plant, rate_period)
            for port in state_ports:
                builder.Connect(read, port)
            state_ports = list(inputs)
        for name, ports in (("plant_state", state_ports), ("fsr", fsr_ports)):
            for k, port in enumerate(ports):
                if k:
                    builder.ConnectInput(name, port)
                else:
                    builder.ExportInput(port, name)
        builder.ExportOutput(adder.get_output_port(), "desired_state")
        builder.ExportOutput(plan.GetOutputPort("desired_acceleration"), "desired_acceleration")
        builder.BuildInto(self)
