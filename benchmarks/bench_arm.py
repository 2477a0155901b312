"""Cost of the closed-loop arm per simulated step, as a ratio to the cheapest C++ closed loop.

Every diagram shares the plant (``arm3.urdf``, discrete), the paper's reference and disturbance,
and the same logging (one multiplexed sink at the 1 ms control period); only the controller
differs: each registered law as ``smclab.diagrams.build_closed_loop`` wires it, on each of its
back-ends (``python``: a ``JointController``, one Python callback per control tick: the PD with
the nominal model's feed-forward, RISE, twisting; ``cpp``: the same law as Drake's C++
``SymbolicVectorSystem``, for the laws with a symbolic form), against the cheapest C++ loop: a
discrete joint PD, a ``MatrixGain`` on the state error behind a 1 ms ``ZeroOrderHold``, with
Drake ``Sine`` reference and disturbance. ``pydrake.systems.controllers.PidController`` (all
C++, a continuous integrator stepped by the integrator) is listed too. Every diagram is timed
in process CPU time, the repeats interleaved, so a loaded machine's noise mostly cancels; the
ratio column is the median, the range spans the repeats' ratios. For each law with both
back-ends, the largest joint-angle difference between them over the run is printed
(round-off expected).

Usage::

    python benchmarks/bench_arm.py [--duration 10] [--repeats 5] [--plant-step 1e-3] [--ablate]
                                   [--quick]
"""

import argparse
import os
import statistics
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.controllers import PidController
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import MatrixGain, Multiplexer, Sine, ZeroOrderHold

from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.logs import LogLayout
from smclab.models.plants import make_arm_plant
from smclab.systems.controllers.law_ports import connect_law_input, law_output_port
from smclab.systems.controllers.pd import PdController, PdGains
from smclab.systems.controllers.registry import LAWS
from smclab.systems.controllers.symbolic import make_symbolic_controller
from smclab.systems.disturbances import arm_paper_disturbance
from smclab.systems.references import add_reference, arm_paper_reference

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


def make_floor_diagram(plant_time_step, period=1e-3, kp=100.0, kd=20.0, *, controller=None,
                       smclab_disturbance=False):
    """The cheapest C++ closed loop of the arm: ``u = kp (q_d - q) + kd (v_d - v)``, one
    ``MatrixGain`` on ``[x_d; x]`` held by a ``ZeroOrderHold`` at ``period``, Drake ``Sine``
    reference (added flat, as the runs add it) and disturbance, and the same logging.

    For ablation, one part swapped: ``controller`` (a law system with ports ``state``,
    ``desired_state``, ``desired_acceleration``, ``control``, or ``make(builder)`` adding a
    law flat and returning its ``LawPorts``, as the runs do) in place of the PD, or
    ``smclab_disturbance`` the ``SineDisturbance`` as a nested Diagram in place of the
    ``Sine`` (the runs add its sines flat, as the floor does)."""
    builder = DiagramBuilder()
    plant = make_arm_plant(plant_time_step, builder)
    n = plant.num_actuators()
    reference = add_reference(builder, arm_paper_reference())
    truth = arm_paper_disturbance()
    if smclab_disturbance:
        disturbance = builder.AddSystem(truth)
        logged, applied = (disturbance.GetOutputPort(name)
                           for name in ("disturbance", "generalized_force"))
    else:
        disturbance = builder.AddSystem(Sine(-truth.amplitudes[0], truth.frequencies[0],
                                             truth.phases[0]))
        logged = applied = disturbance.get_output_port(0)
    if controller is None:
        stack = builder.AddSystem(Multiplexer([2 * n, 2 * n]))
        K = np.hstack([kp * np.eye(n), kd * np.eye(n)])
        pd = builder.AddSystem(MatrixGain(np.hstack([K, -K])))
        hold = builder.AddSystem(ZeroOrderHold(period, n))
        builder.Connect(reference.GetOutputPort("desired_state"), stack.get_input_port(0))
        builder.Connect(plant.get_state_output_port(), stack.get_input_port(1))
        builder.Connect(stack.get_output_port(), pd.get_input_port())
        builder.Connect(pd.get_output_port(), hold.get_input_port())
        control = hold.get_output_port()
    else:
        law = controller(builder) if callable(controller) else builder.AddSystem(controller)
        connect_law_input(builder, plant.get_state_output_port(), law, "state")
        for name in ("desired_state", "desired_acceleration"):
            connect_law_input(builder, reference.GetOutputPort(name), law, name)
        control = law_output_port(law, "control")
    builder.Connect(control, plant.get_actuation_input_port())
    builder.Connect(applied, plant.get_applied_generalized_force_input_port())
    logs = LogLayout(builder, ARM.period)
    logs.add("plant_state", plant.get_state_output_port())
    logs.add("desired_state", reference.GetOutputPort("desired_state"))
    logs.add("control", control)
    logs.add("disturbance", logged).finish()
    return builder.Build(), plant


def ablations(plant_step):
    """The floor with one part swapped in: the ``SineDisturbance`` Diagram (the cost of
    nesting its sines, which the runs add flat); the floor's own PD as a law system
    (``PdController.cpp_system`` without a model: the same primitives inside a Diagram with
    the law's ports, ``desired_acceleration`` into a sink; and added flat, as the runs add a
    law), the cost of a law's packaging alone; and each model-free law's C++ form (its robot
    gains, added flat) in place of the PD, with its linear signals split off (the runs' form)
    and unsplit (one ``SymbolicVectorSystem`` on the raw inputs)."""
    pd = PdController(arm_paper_reference().num_joints, PdGains(kp=100.0, kd=20.0), ARM.period)
    diagrams = {"  floor, SineDisturbance Diagram": make_floor_diagram(
                    plant_step, smclab_disturbance=True),
                "  floor, PD as a law Diagram": make_floor_diagram(
                    plant_step, controller=pd.cpp_system()),
                "  floor, PD as a flat law": make_floor_diagram(
                    plant_step, controller=lambda builder: pd.cpp_system(builder=builder))}
    for law, spec in LAWS.items():
        if spec.model != "none" or "cpp" not in backends(law):
            continue
        python = build_closed_loop(make_scenario("arm", law, plant_time_step=plant_step,
                                                 backend="python")).controller
        for shared in (False, True):
            label = f"  floor, {law} law{'' if shared else ' (unsplit)'}"
            diagrams[label] = make_floor_diagram(
                plant_step, controller=lambda builder, law=python, shared=shared:
                make_symbolic_controller(law, shared_signals=shared, builder=builder))
    return diagrams


def initial_context(diagram, plant):
    """A root context of ``diagram`` with the arm at rest at ``q = 0`` (the runs' start)."""
    context = diagram.CreateDefaultContext()
    ARM.set_initial_state(plant, plant.GetMyContextFromRoot(context), None, None)
    return context


def time_run(diagram, plant, duration):
    """Process CPU seconds to simulate ``duration`` (building and ``Initialize`` excluded)."""
    simulator = Simulator(diagram, initial_context(diagram, plant))
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start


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
    parser.add_argument("--ablate", action="store_true", help="also time the floor with one "
                        "part of the loops swapped in (the disturbance, each model-free law)")
    args = parser.parse_args(argv)
    if args.quick:
        args.duration, args.repeats = 1.0, 2
    steps = round(args.duration / args.plant_step)
    diagrams = {"floor: joint PD (C++)": make_floor_diagram(args.plant_step),
                "pid (C++)": make_pid_diagram(args.plant_step)}
    for law in LAWS:
        for backend in backends(law):
            loop = build_closed_loop(make_scenario(
                "arm", law, plant_time_step=args.plant_step, backend=backend))
            diagrams[f"{law} ({backend})"] = (loop.diagram, loop.plant)
    if args.ablate:
        diagrams.update(ablations(args.plant_step))
    times = {name: [] for name in diagrams}
    for _ in range(args.repeats):
        for name, (diagram, plant) in diagrams.items():
            times[name].append(time_run(diagram, plant, args.duration))
    floor = times["floor: joint PD (C++)"]
    print(f"{args.duration:g} s simulated, plant step {args.plant_step:g} s ({steps} steps), "
          f"median of {args.repeats}, load average {os.getloadavg()[0]:.2f}")
    print(f"{'diagram':36s} {'cpu (s)':>9s} {'us/step':>8s} {'ratio':>6s} {'range':>10s}")
    for name, values in times.items():
        cpu = statistics.median(values)
        ratios = [v / f for v, f in zip(values, floor)]
        print(f"{name:36s} {cpu:9.3f} {1e6 * cpu / steps:8.1f} {statistics.median(ratios):6.2f} "
              f"{min(ratios):4.2f}-{max(ratios):4.2f}")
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
