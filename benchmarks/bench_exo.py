"""Real-time factor of the exo walk (simulated seconds per wall second).

Times the closed-loop walker as ``smclab.diagrams.build_closed_loop("exo", "pd")`` wires it
(discrete SAP plant at 1 ms, the PD with the stance-constrained nominal model on its default
``cpp`` back-end and on ``python``, the C++ ZMP and CoP, one multiplexed logger at 1 ms) and,
inside the same run, the bare plant with the controller, ZMP and CoP left out (zero torque:
the walker collapses, and its contacts are still solved every step), as a rough floor for
what the C++ contact simulation alone costs.

Usage::

    python benchmarks/bench_exo.py [--controller pd|smc|astsmc] [--model-mass-error 0.2]
                                   [--scenario huang] [--duration 10] [--repeats 1] [--quick]
"""

import argparse
import statistics

import numpy as np
from _timing import time_advance
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.models.plants import make_exo_plant

EXO = get_robot("exo")


def time_walk(duration, plan_duration, controller="pd", model_mass_error=0.0, backend=None,
              scenario=None):
    """Wall seconds of the closed-loop walk with its ZMP and CoP (building excluded), whether
    it stayed up, and its plan."""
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
    """Wall seconds of the bare plant (contact, SAP) under zero torque, from the walk's start."""
    builder = DiagramBuilder()
    plant = make_exo_plant(EXO.plant_time_step, builder)
    source = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    EXO.set_initial_state(plant, plant.GetMyContextFromRoot(context), plan, None)
    return time_advance(diagram, context, duration)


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
    walks, python, bare, upright = [], [], [], True
    for _ in range(args.repeats):
        # The plan of a walk of at least 10 s, so a short run times walking, not stopping.
        wall, up, plan = time_walk(args.duration, max(args.duration, 10.0), args.controller,
                                   args.model_mass_error, scenario=args.scenario)
        walks.append(wall)
        upright &= bool(up)
        wall, up, _ = time_walk(args.duration, max(args.duration, 10.0), args.controller,
                                args.model_mass_error, "python", args.scenario)
        python.append(wall)
        upright &= bool(up)
        bare.append(time_plant_only(args.duration, plan))
    wall, base = statistics.median(walks), statistics.median(bare)
    print(f"{args.duration:g} s simulated, plant step 1 ms, controller 1 ms, median of "
          f"{args.repeats}; walker upright at the end: {upright}")
    print(f"{'diagram':28s} {'wall (s)':>9s} {'real-time factor':>17s} {'ratio':>6s}")
    print(f"{'plant only (C++)':28s} {base:9.3f} {args.duration / base:17.3f} {1.0:6.2f}")
    for name, value in ((f"closed-loop walk ({args.controller})", wall),
                        ("  ... on --backend python", statistics.median(python))):
        print(f"{name:28s} {value:9.3f} {args.duration / value:17.3f} {value / base:6.2f}")


if __name__ == "__main__":
    main()
