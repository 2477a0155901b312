"""Real-time factor of the NAO walk (simulated seconds per wall second).

The walk diagram, as ``smclab.diagrams.build_closed_loop("nao", "pd", ...)`` wires it, keeps
Python out of the per-plant-step path: the plant steps at 1 ms (SAP, point contact, four corner
spheres per foot), the reference is a C++ ``TrajectorySource``, the DCM hold a C++
``ZeroOrderHold`` and the stock servo C++ primitives; the logger (with the ZMP and CoP it
reads) runs every 10 ms. Configurations timed, each from the same initial state:

- ``walk``: the ``straight`` scenario as ``smclab run`` builds it (ZMP and CoP logged);
- ``walk, no ZMP/CoP loggers``: the same without the 100 Hz Python ZMP and CoP systems;
- ``kicks``: the ``kicks`` scenario, whose ball force is one Python call per plant step.

Usage::

    python benchmarks/bench_nao.py [--duration 14] [--repeats 3] [--quick]
"""

import argparse
import statistics

from _timing import time_advance

from smclab.diagrams import build_closed_loop

GOAL = 3.0  # issue 5: at least 3 simulated seconds per wall second


def time_run(scenario, duration, log_balance=True):
    """Wall seconds to simulate ``duration`` of ``scenario`` (building excluded)."""
    loop = build_closed_loop("nao", "pd", scenario=scenario, duration=duration,
                             log_balance=log_balance)
    context = loop.diagram.CreateDefaultContext()
    loop.robot.set_initial_state(loop.plant, loop.plant.GetMyContextFromRoot(context), loop.plan,
                                 loop.terrain)
    return time_advance(loop.diagram, context, duration)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=14.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    args = parser.parse_args(argv)
    duration, repeats = (2.0, 1) if args.quick else (args.duration, args.repeats)
    configurations = [("walk", "straight", True), ("walk, no ZMP/CoP loggers", "straight", False),
                      ("kicks", "kicks", True)]
    walls = {name: [] for name, _, _ in configurations}
    for _ in range(repeats):  # alternate the configurations so machine load affects all alike
        for name, scenario, log_balance in configurations:
            walls[name].append(time_run(scenario, duration, log_balance))
    print(f"NAO walk, {duration:g} simulated s, median of {repeats} (plant step 1 ms)")
    for name, _, _ in configurations:
        wall = statistics.median(walls[name])
        print(f"  {name:22s} wall {wall:6.2f} s   real-time factor {duration / wall:5.2f}")
    rtf = duration / statistics.median(walls["walk"])
    print(f"goal: >= {GOAL:g} for the walk: {'met' if rtf >= GOAL else 'NOT met'} ({rtf:.2f})")


if __name__ == "__main__":
    main()
