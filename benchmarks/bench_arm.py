"""Cost of the closed-loop arm per simulated step, as a ratio to Drake's C++ PidController.

Every diagram shares the plant (``arm3.urdf``, discrete), the paper's reference and disturbance,
and the same logging (one multiplexed sink at the 1 ms control period); only the controller
differs: each registered law as ``smclab.diagrams.build_closed_loop`` wires it, on each of its
back-ends (``python``: a ``JointController``, one Python callback per control tick: the PD with
the nominal model's feed-forward, RISE, twisting; ``cpp``: the same law as Drake's C++
``SymbolicVectorSystem``, for the laws with a symbolic form), against
``pydrake.systems.controllers.PidController`` (all C++). The ratio is measured inside one run,
alternating the diagrams, so machine noise cancels. For each law with both back-ends, the
largest joint-angle difference between them over the run is printed (round-off expected).

Usage::

    python benchmarks/bench_arm.py [--duration 10] [--repeats 5] [--plant-step 1e-3] [--quick]
"""

import argparse
import statistics
import time

import numpy as np
from _timing import time_advance
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.logs import LogLayout
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers.registry import LAWS
from smclab.systems.disturbances import arm_paper_disturbance
from smclab.systems.references import arm_paper_reference

ARM = get_robot("arm")


def make_pid_diagram(plant_time_step):
    """Same plant, reference and disturbance, closed by Drake's C++ PID."""
    builder = DiagramBuilder()
    plant = make_arm_plant(plant_time_step, builder)
    reference = builder.AddSystem(arm_paper_reference())
    pid = builder.AddSystem(PidController(kp=np.full(3, 100.0), ki=np.full(3, 20.0),
                                          kd=np.full(3, 10.0)))
    disturbance = builder.AddSystem(arm_paper_disturbance())
    builder.Connect(plant.get_state_output_port(), pid.get_input_port_estimated_state())
    builder.Connect(reference.GetOutputPort("desired_state"),
                    pid.get_input_port_desired_state())
    builder.Connect(pid.get_output_port_control(), plant.get_actuation_input_port())
    builder.Connect(disturbance.GetOutputPort("generalized_force"),
                    plant.get_applied_generalized_force_input_port())
    # The same instrumentation as the smclab diagram: one sink at the 1 ms control period.
    logs = LogLayout(builder, ARM.period)
    logs.add("plant_state", plant.get_state_output_port())
    logs.add("desired_state", reference.GetOutputPort("desired_state"))
    logs.add("control", pid.get_output_port_control())
    logs.add("disturbance", disturbance.GetOutputPort("disturbance")).finish()
    return builder.Build(), plant


def initial_context(diagram, plant):
    """A root context of ``diagram`` with the arm at rest at ``q = 0`` (the runs' start)."""
    context = diagram.CreateDefaultContext()
    ARM.set_initial_state(plant, plant.GetMyContextFromRoot(context), None, None)
    return context


def time_run(diagram, plant, duration):
    """Wall seconds to simulate ``duration`` (diagram building excluded)."""
    return time_advance(diagram, initial_context(diagram, plant), duration)


def backends(law):
    """The back-ends ``law`` runs on for the arm: ``python``, and ``cpp`` where it has one."""
    try:
        build_closed_loop(make_scenario("arm", law, backend="cpp"))
    except ValueError:
        return ("python",)
    return ("python", "cpp")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--plant-step", type=float, default=ARM.plant_time_step)
    parser.add_argument("--quick", action="store_true", help="1 s, 2 repeats (a CI smoke run)")
    args = parser.parse_args(argv)
    if args.quick:
        args.duration, args.repeats = 1.0, 2
    steps = round(args.duration / args.plant_step)
    diagrams = {"pid (C++)": make_pid_diagram(args.plant_step)}
    for law in LAWS:
        for backend in backends(law):
            loop = build_closed_loop(make_scenario(
                "arm", law, plant_time_step=args.plant_step, backend=backend))
            diagrams[f"{law} ({backend})"] = (loop.diagram, loop.plant)
    times = {name: [] for name in diagrams}
    for _ in range(args.repeats):
        for name, (diagram, plant) in diagrams.items():
            times[name].append(time_run(diagram, plant, args.duration))
    base = statistics.median(times["pid (C++)"])
    print(f"{args.duration:g} s simulated, plant step {args.plant_step:g} s ({steps} steps), "
          f"median of {args.repeats}")
    print(f"{'diagram':18s} {'wall (s)':>9s} {'us/step':>8s} {'ratio':>6s}")
    for name, values in times.items():
        wall = statistics.median(values)
        print(f"{name:18s} {wall:9.3f} {1e6 * wall / steps:8.1f} {wall / base:6.2f}")
    for law in LAWS:
        results = {}
        for backend in backends(law):
            start = time.perf_counter()
            results[backend] = run("arm", law, duration=args.duration,
                                   plant_time_step=args.plant_step, progress=False,
                                   backend=backend)
            print(f"run('arm', {law!r}, duration={args.duration:g}, backend={backend!r}) end to "
                  f"end (build, simulate, RunResult): {time.perf_counter() - start:.3f} s")
        if len(results) == 2:  # one law, two back-ends: the same trajectory to round-off
            dq = np.max(np.abs(results["python"].q - results["cpp"].q))
            print(f"  {law}: max |q_python - q_cpp| over {args.duration:g} s = {dq:.1e} rad")


if __name__ == "__main__":
    main()
