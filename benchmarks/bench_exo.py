"""Cost of the exo walk against its bare plant, in CPU time, as ratios inside one run.

Times the closed-loop walker as ``smclab.diagrams.build_closed_loop("exo", LAW)`` wires it
(discrete SAP plant at 1 ms, the law with the stance-constrained nominal model on its default
``cpp`` back-end, the C++ ZMP and CoP, one multiplexed logger at 1 ms) and, inside the same
run, the bare plant with the controller, ZMP and CoP left out (zero torque: the walker
collapses, and its contacts are still solved every step), as a rough floor for what the C++
contact simulation alone costs. Each repeat times every walk and the bare plant once, in turn
(the order of the walks alternating), and the ratios are taken per repeat, so a load that
drifts over the run moves the ratios less than the times. ``--double-support python,cpp``
times each law with both :class:`~smclab.diagrams.robots.exo.ExoOptions` settings.

Usage::

    python benchmarks/bench_exo.py [--controllers pd,smc,astsmc] [--double-support python]
                                   [--model-mass-error 0.2] [--scenario huang]
                                   [--duration 10] [--repeats 3] [--python-backend] [--quick]
"""

import argparse
import os
import statistics
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.robots.exo import DOUBLE_SUPPORT, ExoOptions
from smclab.models.plants import make_exo_plant

EXO = get_robot("exo")


def cpu_advance(diagram, context, duration):
    """CPU seconds of this process for a fresh ``Simulator`` to advance ``context`` to
    ``duration`` (``Initialize`` before the clock starts)."""
    simulator = Simulator(diagram, context)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start


def time_walk(duration, controller, double_support="python", model_mass_error=0.0,
              backend=None, scenario=None):
    """CPU seconds of the closed-loop walk with its ZMP and CoP (building excluded), whether
    it stayed up, and its plan. The plan is one of at least 10 s, so a short run times
    walking, not stopping."""
    loop = build_closed_loop(make_scenario(
        "exo", controller, duration=max(duration, 10.0), log_balance=True,
        model_mass_error=model_mass_error, backend=backend, scenario=scenario,
        options=ExoOptions(double_support=double_support)))
    context = loop.initial_context()
    seconds = cpu_advance(loop.diagram, context, duration)
    fallen = loop.robot.fallen(loop.plant.GetPositions(loop.plant.GetMyContextFromRoot(
        context)))[0]
    return seconds, not fallen, loop.plan


def bare_plant_diagram():
    """``(diagram, plant)``: the exo's plant on its floor under a constant zero torque."""
    builder = DiagramBuilder()
    plant = make_exo_plant(EXO.plant_time_step, builder)
    source = builder.AddSystem(ConstantVectorSource(np.zeros(plant.num_actuators())))
    builder.Connect(source.get_output_port(), plant.get_actuation_input_port())
    return builder.Build(), plant


def time_plant_only(duration, plan):
    """CPU seconds of the bare plant (contact, SAP) under zero torque, from the walk's start."""
    diagram, plant = bare_plant_diagram()
    context = diagram.CreateDefaultContext()
    EXO.set_initial_state(plant, plant.GetMyContextFromRoot(context), plan, None)
    return cpu_advance(diagram, context, duration)


def _names(text, valid, what):
    names = [n for n in text.split(",") if n]
    bad = [n for n in names if valid is not None and n not in valid]
    if not names or bad:
        raise SystemExit(f"bench_exo: bad {what} {text!r} (valid: {', '.join(valid)})")
    return names


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controllers", default="pd,smc,astsmc",
                        help="comma-separated registered laws (default pd,smc,astsmc)")
    parser.add_argument("--double-support", default="python",
                        help="comma-separated ExoOptions.double_support values (python, cpp)")
    parser.add_argument("--model-mass-error", type=float, default=0.0,
                        help="the law's model this much heavier (0.2: +20 %%)")
    parser.add_argument("--scenario", default=None, help="the exo's scenario (default: the "
                        "flat gait; huang: heel strike and toe-off)")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--python-backend", action="store_true",
                        help="also each law on --backend python")
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    args = parser.parse_args(argv)
    if args.quick:
        args.duration, args.repeats = 2.0, 1
    laws = _names(args.controllers, None, "controllers")
    settings = _names(args.double_support, DOUBLE_SUPPORT, "--double-support")
    walks = [(law, ds, None) for law in laws for ds in settings]
    if args.python_backend:
        walks += [(law, "python", "python") for law in laws]
    seconds = {walk: [] for walk in walks}
    bare, upright = [], True
    load = [os.getloadavg()[0]]
    for repeat in range(args.repeats):
        for walk in walks if repeat % 2 == 0 else walks[::-1]:
            law, ds, backend = walk
            cpu, up, plan = time_walk(args.duration, law, ds, args.model_mass_error, backend,
                                      args.scenario)
            seconds[walk].append(cpu)
            upright &= bool(up)
        bare.append(time_plant_only(args.duration, plan))
        load.append(os.getloadavg()[0])
    print(f"{args.duration:g} s simulated ({args.scenario or 'flat'} gait, model mass error "
          f"{args.model_mass_error:g}), plant step 1 ms, controller 1 ms, CPU time, "
          f"{args.repeats} interleaved repeats; 1-min load average {min(load):.1f}-"
          f"{max(load):.1f}; walkers upright at the end: {upright}")
    print(f"{'diagram':40s} {'CPU (s)':>8s} {'ratio to plant, median [range]':>32s}")
    print(f"{'plant only (C++)':40s} {statistics.median(bare):8.3f}")
    for walk, values in seconds.items():
        law, ds, backend = walk
        name = f"walk {law}, double support {ds}" + (", backend python" if backend else "")
        ratios = [value / base for value, base in zip(values, bare)]
        print(f"{name:40s} {statistics.median(values):8.3f} {statistics.median(ratios):14.2f} "
              f"[{min(ratios):.2f}, {max(ratios):.2f}]")


if __name__ == "__main__":
    main()
