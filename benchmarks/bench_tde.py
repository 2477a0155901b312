"""Cost of the TDE sliding mode (NAO paper) per tick, and the NAO walk it drives.

Per tick, for 11 joints (the NAO's legs), each in the same run:

- ``next_state`` alone: the law's arithmetic on numpy arrays;
- the Python ``TdeSlidingModeController`` stepped by a ``Simulator`` (inputs from constant
  C++ sources): what a tick costs in a diagram, pydrake's per-event overhead included;
- its C++ form (``SymbolicVectorSystem``) in the same diagram;
- beside them, the stance-constrained ``NominalModel`` of the NAO (single and double
  support alternating), which a model-based law would call every tick.

Then the NAO walk with the stock PD servo and with TDE on both back-ends: wall times and
real-time factors, and TDE's wall time as a ratio of the PD's. The walk is ``bench_nao.py``'s:
the ``right`` scenario on carpet seed ``TDE_SEED`` with ``TDE_VARIANT`` (``abar_model = 1``,
the ``(v(t) - v(t - delta)) / delta`` pairing, a 1 ms period). Compare only walks that stay up:
a fallen robot's many contacts time the ground, not the law.

Usage::

    python benchmarks/bench_tde.py [--ticks 5000] [--duration 14] [--repeats 3] [--quick]

The walks alternate within each repeat and the medians are reported, so a busy machine
weighs on all of them alike.
"""

import argparse
import statistics
import time

import numpy as np
from _timing import time_advance
from bench_nao import TDE_SEED, TDE_VARIANT
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.diagrams.robots.nao import SOLE_DEPTH
from smclab.models.plants import make_nao_plant
from smclab.systems.controllers import TdeSlidingModeController
from smclab.systems.inverse_dynamics import NominalModel

N = 11
PERIOD = 0.01
TICK_GOAL = 50e-6  # the project's goal: under 50 microseconds per tick for 11 joints
RTF_GOAL = 3.0  # the project's goal: the NAO walk with TDE at a real-time factor of 3 or more
LIMITS = np.full(N, 3.0)


def inputs(rng):
    return rng.normal(size=2 * N), rng.normal(size=2 * N), rng.normal(size=N)


def time_next_state(ticks, rng):
    law = TdeSlidingModeController(N, period=PERIOD, effort_limits=LIMITS)
    internal = np.ones(3 * N + 2)  # flags set: the full formula
    x, x_desired, a_desired = inputs(rng)
    start = time.perf_counter()
    for _ in range(ticks):
        _, parts = law.next_state(x, x_desired, a_desired, internal)
    return (time.perf_counter() - start) / ticks


def time_in_diagram(law, ticks, rng):
    """Seconds per tick of ``law`` advanced by a Simulator on constant C++ inputs."""
    builder = DiagramBuilder()
    system = builder.AddSystem(law)
    for value, port in zip(inputs(rng), ("state", "desired_state", "desired_acceleration")):
        source = builder.AddSystem(ConstantVectorSource(value))
        builder.Connect(source.get_output_port(), system.GetInputPort(port))
    diagram = builder.Build()
    return time_advance(diagram, diagram.CreateDefaultContext(), ticks * PERIOD) / ticks


def time_nominal_model(calls, rng):
    plant = make_nao_plant(None, 1e-3)
    model = NominalModel(plant, contacts=[(foot, [0.0, 0.0, -SOLE_DEPTH])
                                          for foot in ("l_ankle", "r_ankle")])
    context = plant.CreateDefaultContext()
    state = plant.GetPositionsAndVelocities(context)
    state[plant.num_positions():] = 0.1 * rng.normal(size=plant.num_velocities())
    a_star = rng.normal(size=model.num_actuators)
    stances = (np.array([1.0, 1.0]), np.array([1.0, 0.0]), np.array([0.0, 1.0]))
    start = time.perf_counter()
    for k in range(calls):
        model(state, a_star, stances[k % 3])
    return (time.perf_counter() - start) / calls


def time_walk(law, duration, backend=None, variant=(None, None), scenario="right"):
    gains, period = variant
    loop = build_closed_loop(make_scenario(
        "nao", law, gains, scenario=scenario, duration=duration, backend=backend,
        period=period, seed=TDE_SEED))
    context = loop.diagram.CreateDefaultContext()
    loop.robot.set_initial_state(loop.plant, loop.plant.GetMyContextFromRoot(context),
                                 loop.plan, loop.terrain)
    return time_advance(loop.diagram, context, duration)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=5000)
    parser.add_argument("--duration", type=float, default=14.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="500 ticks, one 2 s walk each")
    args = parser.parse_args(argv)
    ticks, duration, repeats = ((500, 2.0, 1) if args.quick
                                else (args.ticks, args.duration, args.repeats))
    rng = np.random.default_rng(0)
    python = TdeSlidingModeController(N, period=PERIOD, effort_limits=LIMITS)
    cpp = TdeSlidingModeController.cpp(N, period=PERIOD, effort_limits=LIMITS)
    rows = [("next_state on numpy (the law's arithmetic)", time_next_state(ticks, rng)),
            ("Python LeafSystem in a Simulator", time_in_diagram(python, ticks, rng)),
            ("C++ SymbolicVectorSystem in a Simulator", time_in_diagram(cpp, ticks, rng)),
            ("NominalModel, stance-constrained (NAO)", time_nominal_model(ticks, rng))]
    print(f"TDE sliding mode, {N} joints, per tick (mean over {ticks} ticks):")
    for name, seconds in rows:
        print(f"  {name:45s} {1e6 * seconds:8.1f} us")
    best = min(seconds for _, seconds in rows[1:3])
    print(f"goal: < {1e6 * TICK_GOAL:g} us per tick in a diagram: "
          f"{'met' if best < TICK_GOAL else 'NOT met'} ({1e6 * best:.1f} us)")
    walks = {"pd (stock servo)": ("pd", None, (None, None)),
             "tde, C++ law": ("tde", "cpp", TDE_VARIANT),
             "tde, Python law": ("tde", "python", TDE_VARIANT)}
    times = {name: [] for name in walks}
    for _ in range(repeats):
        for name, (law, backend, variant) in walks.items():
            times[name].append(time_walk(law, duration, backend, variant))
    walls = {name: statistics.median(values) for name, values in times.items()}
    print(f"NAO walk, right, carpet seed {TDE_SEED}, {duration:g} simulated s (plant step 1 ms; "
          f"TDE {TDE_VARIANT[0]} at {1e3 * TDE_VARIANT[1]:g} ms), median of {repeats}:")
    for name, wall in walls.items():
        print(f"  {name:22s} wall {wall:6.2f} s  real-time factor {duration / wall:5.2f}  "
              f"x PD {wall / walls['pd (stock servo)']:5.2f}")
    rtf = duration / walls["tde, C++ law"]
    print(f"goal: >= {RTF_GOAL:g} with TDE: {'met' if rtf >= RTF_GOAL else 'NOT met'} "
          f"({rtf:.2f}; PD {duration / walls['pd (stock servo)']:.2f} on this machine)")


if __name__ == "__main__":
    main()
