"""Per-tick cost of each law's C++ form alone, fed constant inputs, in microseconds per tick.

Each symbolic law (its registry defaults, no nominal model) is built as a
``SymbolicController`` twice: with its linear signals split off into a ``MatrixGain``
(``shared``, the default) and as one ``SymbolicVectorSystem`` on the raw inputs
(``unsplit``). Against them: the cheapest C++ controller, a joint PD as a ``MatrixGain`` on
``[x_d; x]`` behind a ``ZeroOrderHold``. Every system's input ports are fixed to the same
random values, a ``Simulator`` advances it ``--ticks`` periods, and the process CPU time is
divided by the ticks; the repeats are interleaved so a loaded machine's noise mostly cancels.
The table gives the median and the range over the repeats, and the ratio to the PD's median.

Usage::

    python benchmarks/bench_laws.py [--joints 3,24] [--ticks 20000] [--repeats 5] [--quick]
"""

import argparse
import os
import statistics
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, ZeroOrderHold

from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic import make_symbolic_controller

PERIOD = 1e-3


def pd_floor(n, kp=100.0, kd=20.0):
    """The cheapest C++ joint PD, with the laws' three input ports and ``control``."""
    builder = DiagramBuilder()
    stack = builder.AddSystem(Multiplexer([2 * n, 2 * n]))
    K = np.hstack([kp * np.eye(n), kd * np.eye(n)])
    pd = builder.AddSystem(MatrixGain(np.hstack([-K, K])))
    hold = builder.AddSystem(ZeroOrderHold(PERIOD, n))
    unused = builder.AddSystem(MatrixGain(np.zeros((1, n))))
    builder.Connect(stack.get_output_port(), pd.get_input_port())
    builder.Connect(pd.get_output_port(), hold.get_input_port())
    builder.ExportInput(stack.get_input_port(0), "state")
    builder.ExportInput(stack.get_input_port(1), "desired_state")
    builder.ExportInput(unused.get_input_port(), "desired_acceleration")
    builder.ExportOutput(hold.get_output_port(), "control")
    return builder.Build()


def law_data(n):
    """Robot data for laws that need it: NAO-like torque limits and joint inertias."""
    return {"effort_limits": np.full(n, 5.0), "joint_inertia": np.full(n, 0.05),
            "initial_torque": np.zeros(n)}


def controllers(n):
    """``{label: system}``: the PD floor, then every symbolic law shared and unsplit."""
    systems = {"floor: MatrixGain PD + hold": pd_floor(n)}
    data = law_data(n)
    for name, spec in LAWS.items():
        if not spec.symbolic:
            continue
        law = spec.controller(n, None, PERIOD, **{k: data[k] for k in spec.needs})
        for shared in (False, True):
            label = f"{name} ({'shared' if shared else 'unsplit'})"
            systems[label] = make_symbolic_controller(law, shared_signals=shared)
    return systems


def fixed_context(system, n, rng):
    """A context of ``system`` with its inputs fixed to one random (but shared) draw."""
    context = system.CreateDefaultContext()
    values = {"state": rng.normal(0, 0.1, 2 * n), "desired_state": rng.normal(0, 0.1, 2 * n),
              "desired_acceleration": rng.normal(0, 1.0, n)}
    for name, value in values.items():
        system.GetInputPort(name).FixValue(context, value)
    return context


def time_ticks(system, n, ticks, seed):
    """Process CPU seconds per tick over ``ticks`` periods (``Initialize`` excluded)."""
    simulator = Simulator(system, fixed_context(system, n, np.random.default_rng(seed)))
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(ticks * PERIOD)
    return (time.process_time() - start) / ticks


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--joints", default="3,24", help="comma-separated joint counts")
    parser.add_argument("--ticks", type=int, default=20000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--quick", action="store_true", help="2000 ticks, 2 repeats")
    args = parser.parse_args(argv)
    if args.quick:
        args.ticks, args.repeats = 2000, 2
    try:
        sizes = [int(j) for j in args.joints.split(",")]
    except ValueError:
        parser.error(f"--joints must be comma-separated integers, got {args.joints!r}")
    if any(n < 1 for n in sizes):
        parser.error(f"--joints must be positive, got {args.joints!r}")
    for n in sizes:
        systems = controllers(n)
        times = {label: [] for label in systems}
        for repeat in range(args.repeats):
            for label, system in systems.items():
                times[label].append(time_ticks(system, n, args.ticks, repeat))
        floor = statistics.median(times["floor: MatrixGain PD + hold"])
        print(f"{n} joints, {args.ticks} ticks, median of {args.repeats}, "
              f"load average {os.getloadavg()[0]:.2f}")
        print(f"{'controller':30s} {'us/tick':>8s} {'range':>13s} {'ratio':>6s}")
        for label, values in times.items():
            median = statistics.median(values)
            print(f"{label:30s} {1e6 * median:8.2f} {1e6 * min(values):6.2f}-"
                  f"{1e6 * max(values):<6.2f} {median / floor:6.2f}")


if __name__ == "__main__":
    main()
