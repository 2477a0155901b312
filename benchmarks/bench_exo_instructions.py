"""Instructions per plant step of the exo's loops inside ``AdvanceTo``, against its bare plant
and against the cheapest C++ closed loop of its URDF (the floor).

Rows (loop specs, :func:`parse_spec`): ``bare``, ``bench_exo.py``'s bare plant; ``floor``, a
discrete joint PD (one ``MatrixGain`` on ``[x_d; plant state]`` behind a ``ZeroOrderHold`` at
the law's period), the gait's joint trajectory as one Drake ``TrajectorySource`` and one
multiplexed logger, to which ``floor@PART,...`` adds parts of the walks; ``LAW``, the walk as
``build_closed_loop`` wires it (ZMP and CoP logged, as ``bench_exo.py``), ``LAW@OPTION,...``
with parts removed or changed. Each loop runs in its own process under Valgrind's callgrind,
which counts only inside ``Simulator::AdvanceTo``: instrumentation off up to ``--start``
(standing, weight shift, the first steps), on over ``--duration`` more (by default one step
period of the steady walk: one double and one single support); that count over its steps is
the loop's cost per step. Inclusive counts of a few functions split it (:data:`PARTS`), and
``py_self`` is what the Python interpreter and numpy execute themselves. Instruction counts
do not depend on the machine's load; they do not weigh cache misses or branch
mispredictions, which process CPU time (``bench_exo.py``) does.

Usage::

    python benchmarks/bench_exo_instructions.py [--start 1.55] [--duration 0.9] [--jobs 2]
                                                [--keep DIR] [SPEC ...]
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

import numpy as np

ADVANCE = "drake::systems::Simulator<double>::AdvanceTo(double const&)"
DEFAULT = ("bare", "floor", "floor@zmp,cop", "pd", "smc", "astsmc")
#: Inclusive counts reported per loop, each (column, a regular expression matching one function
#: of callgrind's output). They overlap: the logger's includes what only it evaluates (the ZMP
#: and CoP), Python's the C++ chains a Python switch evaluates.
PARTS = (
    ("plant", r"MultibodyPlant<double>::CalcStepUnrestricted\("),
    ("python", r"Objects/call\.c:_PyObject_Call \["),
    ("inv_dyn", r"controllers::InverseDynamics<double>::CalcOutputForce\("),
    ("symbolic", r"SymbolicVectorSystem<double>::CalcOutput\("),
    ("logger", r"VectorLogSink<double>::WriteToLog\("),
)
FLOOR_PARTS = ("zmp", "cop", "reference", "stance", "selector")
WALK_OPTIONS = ("nobalance", "dscpp", "python")


def parse_spec(spec):
    """``(kind, options)`` of a loop spec: ``kind`` ``bare``, ``floor`` or a law; ``options``
    the set after ``@`` (``dist=P`` as itself).

    ``floor`` parts: ``zmp`` and ``cop`` (the walks' logs: both, ``add_balance_logs``'s one
    formula; either alone, its own Diagram), ``reference`` (the walks' reference, its two
    ``TrajectorySource`` added flat by ``add_reference``), ``stance`` (the stance
    ``TrajectorySource``, logged), ``selector`` (the ``joint_state`` ``MatrixGain`` before the
    PD). A law's options: ``nobalance`` (no ZMP and CoP), ``dscpp``
    (``ExoOptions.double_support: cpp``), ``python`` (the Python back-end), ``dist=P`` (the
    disturbance at ``P`` %, seed 0).
    """
    kind, _, rest = spec.partition("@")
    options = {o for o in rest.split(",") if o}
    valid = (() if kind == "bare" else FLOOR_PARTS if kind == "floor" else WALK_OPTIONS)
    bad = [o for o in options if o not in valid and not (
        kind not in ("bare", "floor") and re.fullmatch(r"dist=[0-9.]+", o))]
    if bad:
        raise SystemExit(f"bench_exo_instructions: bad option(s) {', '.join(bad)} in {spec!r}")
    return kind, options


def walk_loop(law, options, duration):
    """``(diagram, context)`` of the walk ``law`` as ``build_closed_loop`` wires it."""
    from smclab.diagrams import build_closed_loop, make_scenario
    from smclab.diagrams.robots.exo import ExoOptions

    dist = [float(o[5:]) for o in options if o.startswith("dist=")]
    loop = build_closed_loop(make_scenario(
        "exo", law, duration=max(duration, 10.0), log_balance="nobalance" not in options,
        backend="python" if "python" in options else None,
        disturbance=dist[0] if dist else None,
        options=ExoOptions(double_support="cpp" if "dscpp" in options else "python")))
    return loop.diagram, loop.initial_context()


def floor_loop(parts, duration):
    """``(diagram, context)`` of the floor (module docstring) with ``parts`` of the walks."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import (
        MatrixGain,
        Multiplexer,
        TrajectorySource,
        ZeroOrderHold,
    )

    from smclab.diagrams import get_robot, make_scenario
    from smclab.diagrams.logs import LogLayout
    from smclab.diagrams.loop_logs import add_balance_logs
    from smclab.diagrams.resolve import resolve
    from smclab.systems.references import add_reference

    robot, _, gains, _ = resolve(make_scenario("exo", "pd", duration=max(duration, 10.0)))
    exo = get_robot("exo")
    builder = DiagramBuilder()
    plant, terrain = robot.add_plant(builder, "", 0, exo.plant_time_step)
    plan = robot.plan("", max(duration, 10.0), terrain)
    joints = [plant.get_joint_actuator(a).joint() for a in plant.GetJointActuatorIndices()]
    n = len(joints)
    select = plant.MakeStateSelectorMatrix([j.index() for j in joints])
    if "reference" in parts:
        reference = add_reference(builder, plan.make_reference())
        desired = reference.GetOutputPort("desired_state")
    else:
        desired = builder.AddSystem(TrajectorySource(
            plan.source.trajectory, output_derivative_order=1)).get_output_port()
    K = np.hstack([np.diag(gains.kp), np.diag(gains.kd)])
    state = plant.get_state_output_port()
    if "selector" in parts:
        selector = builder.AddSystem(MatrixGain(select))
        builder.Connect(state, selector.get_input_port())
        state, gain = selector.get_output_port(), np.hstack([K, -K])
    else:
        gain = np.hstack([K, -K @ select])
    stack = builder.AddSystem(Multiplexer([2 * n, state.size()]))
    pd = builder.AddSystem(MatrixGain(gain))
    hold = builder.AddSystem(ZeroOrderHold(exo.period, n))
    builder.Connect(desired, stack.get_input_port(0))
    builder.Connect(state, stack.get_input_port(1))
    builder.Connect(stack.get_output_port(), pd.get_input_port())
    builder.Connect(pd.get_output_port(), hold.get_input_port())
    builder.Connect(hold.get_output_port(), plant.get_actuation_input_port())
    logs = LogLayout(builder, exo.period)
    logs.add("plant_state", plant.get_state_output_port())
    logs.add("desired_state", desired)
    logs.add("control", hold.get_output_port())
    if "stance" in parts:
        stance = builder.AddSystem(TrajectorySource(plan.stance))
        logs.add("stance", stance.get_output_port())
    if "zmp" in parts or "cop" in parts:
        _add_balance_parts(builder, plant, robot, logs, terrain, parts, add_balance_logs)
    logs.finish()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    robot.set_initial_state(plant, plant.GetMyContextFromRoot(context), plan, terrain)
    return diagram, context


def _add_balance_parts(builder, plant, robot, logs, terrain, parts, add_balance_logs):
    """The walks' ZMP and CoP logs, or one of them (the other's systems left out)."""
    if {"zmp", "cop"} <= parts:
        add_balance_logs(builder, plant, robot, logs, terrain)
        return
    from pydrake.geometry import SceneGraph

    from smclab.systems.contact_cop import FlatGroundCenterOfPressure, foot_spheres
    from smclab.systems.zmp_dynamics import InverseDynamicsZmp
    if "zmp" in parts:
        zmp = builder.AddSystem(InverseDynamicsZmp(plant, 0.0))
        builder.Connect(plant.get_state_output_port(), zmp.GetInputPort("state"))
        builder.Connect(plant.get_generalized_acceleration_output_port(),
                        zmp.GetInputPort("generalized_acceleration"))
        logs.add("zmp", zmp.GetOutputPort("zmp"))
        return
    scene_graph = next(s for s in builder.GetSystems() if isinstance(s, SceneGraph))
    cop = builder.AddSystem(FlatGroundCenterOfPressure(
        plant, foot_spheres(plant, scene_graph, robot.feet), 0.0))
    builder.Connect(plant.get_state_output_port(), cop.GetInputPort("state"))
    instance = plant.GetBodyByName(robot.feet[0]).model_instance()
    builder.Connect(plant.get_generalized_contact_forces_output_port(instance),
                    cop.GetInputPort("generalized_contact_forces"))
    logs.add("ground_contact", cop.GetOutputPort("summary"))


def bare_loop(duration):
    """``(diagram, context)`` of ``bench_exo.py``'s bare plant, from the walk's start."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench_exo import EXO, bare_plant_diagram
    diagram, plant = bare_plant_diagram()
    context = diagram.CreateDefaultContext()
    EXO.set_initial_state(plant, plant.GetMyContextFromRoot(context),
                          EXO.plan("", max(duration, 10.0), None), None)
    return diagram, context


def advance_all(specs, start, duration):
    """Build each loop and advance it to ``start``, then ``duration`` more (run under
    callgrind by :func:`main`)."""
    from pydrake.systems.analysis import Simulator

    for spec in specs:
        kind, options = parse_spec(spec)
        total = start + duration
        diagram, context = (bare_loop(total) if kind == "bare" else
                            floor_loop(options, total) if kind == "floor" else
                            walk_loop(kind, options, total))
        simulator = Simulator(diagram, context)
        simulator.Initialize()
        simulator.AdvanceTo(start)
        instrument(True)
        simulator.AdvanceTo(total)
        instrument(False)


def instrument(on):
    """Turn callgrind's instrumentation of this process on or off (``callgrind_control``):
    off, the imports, building and warm-up run several times faster and count nothing."""
    subprocess.run(["callgrind_control", "-i", "on" if on else "off", str(os.getpid())],
                   check=True, capture_output=True)


def dump_files(folder, prefix, pid):
    """The dump files ``prefix.PID.N`` of process ``pid`` in ``folder``, in dump order."""
    dumps = sorted((int(f.rsplit(".", 1)[1]), f) for f in os.listdir(folder)
                   if re.fullmatch(rf"{prefix}\.{pid}\.\d+", f))
    return [os.path.join(folder, name) for _, name in dumps]


def dump_counts(path):
    """``(total, {part: inclusive count, "py_self": ...})`` of one callgrind dump
    (:data:`PARTS`)."""
    with open(path) as handle:
        total = next(int(line.split()[1]) for line in handle if line.startswith("summary:"))
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100",
                           path], capture_output=True, text=True, check=True).stdout
    parts = dict.fromkeys((name for name, _ in PARTS), 0)
    parts["py_self"] = sum(_self_counts(path, ("libpython", "/numpy/")))
    for line in text.splitlines():
        match = re.match(r"\s*([\d,]+)\s+\(", line)
        if match is None or re.search(r"'\d+ \[", line):  # a cycle's inner level (NAME'2)
            continue
        for name, pattern in PARTS:
            if re.search(pattern, line):
                parts[name] += int(match.group(1).replace(",", ""))
    return total, parts


def _self_counts(path, objects):
    """The exclusive count of each function in dump ``path`` whose object file's path holds
    one of ``objects``."""
    text = subprocess.run(["callgrind_annotate", "--threshold=100", path],
                          capture_output=True, text=True, check=True).stdout
    for line in text.splitlines():
        match = re.match(r"\s*([\d,]+)\s+\(.*\[([^\]]+)\]\s*$", line)
        if match and any(name in match.group(2) for name in objects):
            yield int(match.group(1).replace(",", ""))


def count_loops(specs, args, folder):
    """``{spec: (total, parts)}`` of each loop's counted call, one callgrind process per loop,
    ``args.jobs`` at a time, dumps in ``folder``."""
    pending, running, counts = list(enumerate(specs)), [], {}
    while pending or running:
        while pending and len(running) < args.jobs:
            k, spec = pending.pop(0)
            prefix = os.path.join(folder, f"loop{k}")
            running.append((spec, prefix, subprocess.Popen(
                ["valgrind", "--tool=callgrind", "--instr-atstart=no",
                 f"--callgrind-out-file={prefix}.%p",
                 f"--toggle-collect={ADVANCE}", f"--dump-after={ADVANCE}", sys.executable,
                 os.path.abspath(__file__), "--inner", "--start", str(args.start),
                 "--duration", str(args.duration), spec],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)))
        spec, prefix, process = running.pop(0)
        stderr = process.communicate()[1]
        pid = re.search(r"==(\d+)==", stderr)
        if process.returncode or pid is None:
            sys.exit(f"bench_exo_instructions: the callgrind run of {spec!r} failed:\n{stderr}")
        files = dump_files(folder, os.path.basename(prefix), pid.group(1))
        if len(files) != 1:
            sys.exit(f"bench_exo_instructions: {len(files)} dumps for {spec!r}")
        counts[spec] = dump_counts(files[0])
    return {spec: counts[spec] for spec in specs}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("specs", nargs="*", help=f"loops (default: {' '.join(DEFAULT)})")
    parser.add_argument("--start", type=float, default=1.55, help="seconds advanced first "
                        "(default: the second step's double support begins)")
    parser.add_argument("--duration", type=float, default=0.9, help="seconds counted per loop")
    parser.add_argument("--jobs", type=int, default=2, help="callgrind processes at a time")
    parser.add_argument("--keep", metavar="DIR", help="write the callgrind dumps here (kept, "
                        "for callgrind_annotate) instead of a temporary folder")
    parser.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    specs = args.specs or list(DEFAULT)
    for spec in specs:
        parse_spec(spec)
    if args.inner:
        advance_all(specs, args.start, args.duration)
        return
    if not all(shutil.which(t) for t in ("valgrind", "callgrind_annotate", "callgrind_control")):
        sys.exit("bench_exo_instructions: valgrind, callgrind_annotate and callgrind_control "
                 "must be on PATH")
    with tempfile.TemporaryDirectory() as scratch:
        folder = args.keep or scratch
        os.makedirs(folder, exist_ok=True)
        counts = count_loops(specs, args, folder)
    steps = round(args.duration / 1e-3)
    base = {name: counts[name][0] / steps for name in ("bare", "floor") if name in counts}
    print(f"instructions per plant step inside AdvanceTo over {steps} steps (after "
          f"{args.start:g} s), callgrind; parts: inclusive, per step")
    header = f"{'loop':22s} {'instructions':>12s} {'/bare':>6s} {'/floor':>6s}"
    names = [name for name, _ in PARTS] + ["py_self"]
    print(header + "".join(f" {name:>9s}" for name in names))
    for spec, (total, parts) in counts.items():
        value = total / steps
        ratios = "".join(f" {value / base[b]:6.3f}" if b in base else f" {'':>6s}"
                         for b in ("bare", "floor"))
        print(f"{spec:22s} {value:12.0f}{ratios}"
              + "".join(f" {parts[name] / steps:9.0f}" for name in names))


if __name__ == "__main__":
    main()
