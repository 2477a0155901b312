"""The NAO TDE walk's cost over the stock PD walk, split into the law's own and its walk's.

A TDE walk (``bench_nao.py``'s, on ``right``, carpet seed ``TDE_SEED``) is run once with the
servo's position command recorded at every plant step, as the plant's step of that instant
reads it (a simulator monitor sees the context after a step, before the next instant's
updates). The *replay* is the stock PD walk's diagram (``build_closed_loop`` of the PD: the
walking engine, the command hold, the loggers) with the servo's command read from a table of
those commands (a C++ ``TrajectorySource``, zero-order hold; the hold of the reference still
samples it, its output unread), so the plant follows the TDE walk's trajectory without the
law. The PD walk replayed from its own commands gives the table's own cost and checks the
replay: it follows the PD walk bitwise. Then::

    TDE walk / PD walk = (TDE walk / replayed TDE walk)                 the law's own cost
                       x (replayed TDE walk / replayed PD walk)           the different walk
                       x (replayed PD walk / PD walk)                     the table

Here the cost is the process CPU time of ``AdvanceTo``, the walks interleaved so that load
falls on all alike; ``bench_nao_instructions.py`` counts instructions instead (callgrind,
independent of load), with the contact solver's iterations. Usage: ``python
benchmarks/bench_nao_replay.py [--duration 5] [--repeats 3] [--walks tde10,tde1]``.
"""

import argparse
import os
import statistics
import sys
import time
from unittest import mock

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus
from pydrake.systems.primitives import MatrixGain, TrajectorySource, ZeroOrderHold
from pydrake.trajectories import PiecewisePolynomial

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_nao import TDE_SEED, TDE_VARIANT  # noqa: E402

from smclab.diagrams import build_closed_loop, closed_loop, make_scenario  # noqa: E402
from smclab.systems.actuators import PdServo  # noqa: E402

#: The TDE walks replayed: (gains, period (s)): the NAO's TDE (``robot.yaml``'s gains at the
#: NAO's 10 ms) and ``bench_nao.py``'s :data:`TDE_VARIANT` (1 ms).
WALKS = {"tde10": (None, None), "tde1": TDE_VARIANT}
#: A contact point slips when its tangential speed exceeds this (m/s).
SLIP = 1e-3


def walk_scenario(law, gains=None, period=None, duration=5.0):
    """The ``right`` walk on carpet seed :data:`TDE_SEED` of ``law``."""
    return make_scenario("nao", law, gains, scenario="right", duration=duration, period=period,
                         seed=TDE_SEED)


def record_commands(loop, duration, contacts=False):
    """Run ``loop`` for ``duration`` s and return ``(times, commands, contact)``: the servo's
    command at every instant the simulator stops at (each plant step's), as that step reads
    it, and with ``contacts`` per instant the point contacts (from the contact results of the
    step before), those slipping faster than :data:`SLIP`, those of the previous instant's
    that changed between stick and slip, and those made or broken (``None`` without)."""
    diagram = loop.diagram
    servo = diagram.GetSubsystemByName("servo")
    plant = loop.plant
    simulator = Simulator(diagram, loop.initial_context())
    root = simulator.get_context()
    port = servo.GetInputPort("command")
    servo_context = servo.GetMyContextFromRoot(root)
    plant_context = plant.GetMyContextFromRoot(root)
    results = plant.get_contact_results_output_port()
    times, commands, counts = [], [], []
    last = [{}]  # the previous instant's {geometry pair: slipping}

    def monitor(context):
        t = context.get_time()
        if times and t <= times[-1]:
            return EventStatus.Succeeded()
        times.append(t)
        commands.append(port.Eval(servo_context).copy())
        if contacts:
            info = results.Eval(plant_context)
            pairs = {}
            for i in range(info.num_point_pair_contacts()):
                contact = info.point_pair_contact_info(i)
                pair = contact.point_pair()
                pairs[pair.id_A, pair.id_B] = contact.slip_speed() > SLIP
            kept = pairs.keys() & last[0].keys()
            counts.append((len(pairs), sum(pairs.values()),
                           sum(pairs[k] != last[0][k] for k in kept),
                           len(pairs.keys() ^ last[0].keys())))
            last[0] = pairs
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    simulator.Initialize()
    simulator.AdvanceTo(duration)
    return np.array(times), np.array(commands), (np.array(counts) if contacts else None)


def command_table(times, commands):
    """A zero-order hold of ``commands[k]`` over ``[times[k] - h/2, times[k] + h/2)``, ``h``
    the plant step: each step reads its own command whatever the rounding of its time."""
    step = float(np.min(np.diff(times)))
    breaks = np.append(times - step / 2, times[-1] + step / 2)
    values = np.vstack([commands, commands[-1:]]).T
    return PiecewisePolynomial.ZeroOrderHold(breaks, values)


def _table_servo(table):
    """``transmission.add_servo`` with the servo's command read from ``table``: the stock
    servo's wiring otherwise, the hold of ``q_d`` kept (it samples the reference)."""

    def add_servo(builder, plant, names, gains, joint_state, period, desired_state):
        n = len(names)
        limits = np.array([plant.get_joint_actuator(a).effort_limit()
                           for a in plant.GetJointActuatorIndices()])
        servo = builder.AddNamedSystem("servo", PdServo(gains.kp_vector(names), gains.kd,
                                                        limits))
        positions = builder.AddNamedSystem("desired_positions", MatrixGain(
            np.hstack([np.eye(n), np.zeros((n, n))])))
        hold = builder.AddNamedSystem("command_hold", ZeroOrderHold(period, n))
        source = builder.AddNamedSystem("command_table", TrajectorySource(table))
        builder.Connect(desired_state, positions.get_input_port())
        builder.Connect(positions.get_output_port(), hold.get_input_port())
        builder.Connect(source.get_output_port(), servo.GetInputPort("command"))
        builder.Connect(joint_state, servo.GetInputPort("state"))
        return servo.GetOutputPort("control")

    return add_servo


def replay_loop(times, commands, duration):
    """The stock PD walk's loop with the servo's command played back from a table."""
    with mock.patch.object(closed_loop, "add_servo", _table_servo(
            command_table(times, commands))):
        return build_closed_loop(walk_scenario("pd", duration=duration))


def build_walks(names, duration, contacts=False):
    """``({walk: ClosedLoop}, {walk: contact counts})``: the stock PD walk (``pd``), each TDE
    walk of ``names`` (:data:`WALKS`), and each of them replayed (``NAME replayed``)."""
    loops = {"pd": build_closed_loop(walk_scenario("pd", duration=duration))}
    for name in names:
        loops[name] = build_closed_loop(walk_scenario("tde", *WALKS[name], duration=duration))
    counts = {}
    for name in list(loops):
        times, commands, counts[name] = record_commands(loops[name], duration, contacts)
        loops[f"{name} replayed"] = replay_loop(times, commands, duration)
    return loops, counts


def advance(loop, duration):
    """A fresh simulator of ``loop`` advanced ``duration`` s: ``(CPU seconds of AdvanceTo,
    the root context)``."""
    simulator = Simulator(loop.diagram, loop.initial_context())
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start, simulator.get_context()


def deviation(loop, context, other, other_context):
    """``(max |dq|, max |dv|)`` over the logged plant states of two runs (rows of both)."""
    _, logs = loop.logs.read(context)
    _, other_logs = other.logs.read(other_context)
    a, b = logs["plant_state"], other_logs["plant_state"]
    rows = min(len(a), len(b))
    nq = loop.plant.num_positions()
    diff = np.abs(a[:rows] - b[:rows])
    return float(np.max(diff[:, :nq])), float(np.max(diff[:, nq:]))


def cpu_ratios(names, duration, repeats):
    """Print the CPU seconds of each walk (median over ``repeats``, interleaved), how close
    each replay follows its walk, and the split of each TDE walk's ratio to the PD walk."""
    loops, _ = build_walks(names, duration)
    cpu = {key: [] for key in loops}
    contexts = {}
    for _ in range(repeats):
        for key, loop in loops.items():
            seconds, contexts[key] = advance(loop, duration)
            cpu[key].append(seconds)
    print(f"NAO right walk, carpet seed {TDE_SEED}, {duration:g} simulated s, CPU s of "
          f"AdvanceTo, median of {repeats} (interleaved)")
    for key in loops:
        extra = ""
        if key.endswith(" replayed"):
            base = key[:-len(" replayed")]
            dq, dv = deviation(loops[base], contexts[base], loops[key], contexts[key])
            extra = f"   vs {base}: max |dq| {dq:.3g}, max |dv| {dv:.3g}"
        print(f"  {key:14s} {statistics.median(cpu[key]):7.3f}{extra}")
    split(names, {key: statistics.median(values) for key, values in cpu.items()})


def split(names, cost):
    """Print each TDE walk's ratio to the PD walk and its three factors from ``cost``."""
    table = cost["pd replayed"] / cost["pd"]
    for name in names:
        total = cost[name] / cost["pd"]
        law = cost[name] / cost[f"{name} replayed"]
        walk = cost[f"{name} replayed"] / cost["pd replayed"]
        print(f"  {name}: TDE / PD {total:.3f} = law {law:.3f} x walk {walk:.3f} x table "
              f"{table:.3f}")


def parse_walks(parser, text):
    """The TDE walks of the comma-separated ``text`` (names of :data:`WALKS`); an unknown
    one is an argparse error naming it."""
    names = [name for name in text.split(",") if name]
    unknown = [name for name in names if name not in WALKS]
    if unknown:
        parser.error(f"unknown walk {unknown[0]!r} (choose from {', '.join(WALKS)})")
    return names


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=5.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--walks", default=",".join(WALKS),
                        help=f"comma-separated TDE walks of {', '.join(WALKS)}")
    args = parser.parse_args(argv)
    cpu_ratios(parse_walks(parser, args.walks), args.duration, args.repeats)


if __name__ == "__main__":
    main()
