"""Real-time factor of the exo walk (simulated seconds per CPU second of the process).

Times the closed-loop walker as ``smclab.diagrams.build_closed_loop("exo", "pd")`` wires it
(discrete SAP plant at 1 ms, the PD with the stance-constrained nominal model on its default
``cpp`` back-end, once more with double support left to ``NominalModel``'s Python solve, and on
``python``, the C++ ZMP and CoP, one multiplexed logger at 1 ms) and,
inside the same run, the bare plant with the controller, ZMP and CoP left out (zero torque:
the walker collapses, and its contacts are still solved every step), as a rough floor for
what the C++ contact simulation alone costs. A second floor, the plant walking: the same plant
driven open loop by the walk's own logged torques (held per 1 ms step), which retraces the walk
(its final state is printed against the walk's), so its contacts are the walk's.

Usage::

    python benchmarks/bench_exo.py [--controller pd|smc|astsmc] [--model-mass-error 0.2]
                                   [--scenario huang] [--duration 10] [--repeats 1] [--quick]
"""

import argparse
import contextlib
import functools
import os
import statistics
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.models.plants import make_exo_plant
from smclab.systems.controllers import feed_forward
from smclab.systems.stance_dynamics import StanceFeedForward

EXO = get_robot("exo")


@contextlib.contextmanager
def _python_double_support():
    """Build the C++ feed-forward with double support left to ``NominalModel``."""
    original = feed_forward.StanceFeedForward
    feed_forward.StanceFeedForward = functools.partial(StanceFeedForward, double_support=False)
    try:
        yield
    finally:
        feed_forward.StanceFeedForward = original


def time_advance(diagram, context, duration):
    """Process CPU seconds for a fresh ``Simulator`` to advance ``context`` to ``duration``
    (``Initialize`` excluded): on a loaded machine wall time also counts the waits for a core."""
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start


def time_walk(duration, plan_duration, controller="pd", model_mass_error=0.0, backend=None,
              scenario=None, double_support=True):
    """CPU seconds of the closed-loop walk with its ZMP and CoP (building excluded), whether
    it stayed up, and its plan. ``double_support=False``: the C++ feed-forward leaves two flat
    feet to ``NominalModel``'s Python solve."""
    with contextlib.nullcontext() if double_support else _python_double_support():
        loop = build_closed_loop(make_scenario(
            "exo", controller, duration=plan_duration, log_balance=True,
            model_mass_error=model_mass_error, backend=backend, scenario=scenario))
    context = loop.diagram.CreateDefaultContext()
    plant_context = loop.plant.GetMyContextFromRoot(context)
    loop.robot.set_initial_state(loop.plant, plant_context, loop.plan, loop.terrain)
    wall = time_advance(loop.diagram, context, duration)
    fallen = loop.robot.fallen(loop.plant.GetPositions(plant_context))[0]
    return wall, not fallen, loop.plan


def time_plant_only(duration, plan):
    """CPU seconds of the bare plant (contact, SAP) under zero torque, from the walk's start."""
    builder = DiagramBuilder()
    plant = make_exo_plant(EXO.plant_time_step, builder)
    source = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    EXO.set_initial_state(plant, plant.GetMyContextFromRoot(context), plan, None)
    return time_advance(diagram, context, duration)


def time_replay(duration, plan, controller="pd", model_mass_error=0.0, scenario=None):
    """CPU seconds of the bare plant driven by the walk's logged torques, and the largest
    difference of its final positions from the walk's."""
    walk = run("exo", controller, duration=duration, model_mass_error=model_mass_error,
               scenario=scenario, progress=False)
    builder = DiagramBuilder()
    plant = make_exo_plant(EXO.plant_time_step, builder)
    torques = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(
        np.asarray(walk.time), np.asarray(walk.control).T)))
    builder.Connect(torques.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    EXO.set_initial_state(plant, plant_context, plan, None)
    cpu = time_advance(diagram, context, duration)
    k = int(round(duration / EXO.plant_time_step))
    return cpu, float(np.max(np.abs(plant.GetPositions(plant_context) - walk.plant_q[k])))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default="pd", help="any registered law (default pd)")
    parser.add_argument("--model-mass-error", type=float, default=0.0,
                        help="the law's model this much heavier (0.2: +20 %%)")
    parser.add_argument("--scenario", default=None, help="the exo's scenario (default: the "
                        "flat gait; huang: heel strike and toe-off)")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    args = parser.parse_args(argv)
    if args.quick:
        args.duration, args.repeats = 2.0, 1
    variants = {f"closed-loop walk ({args.controller})": dict(),
                "  ... double support in Python": dict(double_support=False),
                "  ... on --backend python": dict(backend="python")}
    walls, bare, replay, upright = {name: [] for name in variants}, [], [], True
    for _ in range(args.repeats):  # interleaved, so a change of load hits every variant
        for name, options in variants.items():
            # The plan of a walk of at least 10 s, so a short run times walking, not stopping.
            wall, up, plan = time_walk(args.duration, max(args.duration, 10.0),
                                       args.controller, args.model_mass_error,
                                       scenario=args.scenario, **options)
            walls[name].append(wall)
            upright &= bool(up)
        bare.append(time_plant_only(args.duration, plan))
        cpu, retrace = time_replay(args.duration, plan, args.controller, args.model_mass_error,
                                   args.scenario)
        replay.append(cpu)
    base = statistics.median(bare)
    print(f"{args.duration:g} s simulated, plant step 1 ms, controller 1 ms, median of "
          f"{args.repeats}; walker upright at the end: {upright}; load average "
          f"{os.getloadavg()[0]:.2f}")
    print(f"{'diagram':32s} {'cpu (s)':>9s} {'real-time factor':>17s} {'ratio':>6s} "
          f"{'ratio range':>12s}")
    print(f"{'plant only (C++)':32s} {base:9.3f} {args.duration / base:17.3f} {1.0:6.2f}")
    walking = statistics.median(replay)
    print(f"{'  ... walking (logged torques)':32s} {walking:9.3f} "
          f"{args.duration / walking:17.3f} {walking / base:6.2f}   final |q - walk's q| = "
          f"{retrace:.1e}")
    for name, values in walls.items():
        value = statistics.median(values)
        ratios = [v / b for v, b in zip(values, bare)]  # each against its own repeat's floor
        print(f"{name:32s} {value:9.3f} {args.duration / value:17.3f} {value / base:6.2f} "
              f"{min(ratios):5.2f}-{max(ratios):4.2f}")


if __name__ == "__main__":
    main()
