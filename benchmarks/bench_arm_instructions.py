"""Instructions per plant step of each arm loop inside ``AdvanceTo``, as a ratio to the floor.

The loops are ``bench_arm.py``'s: the cheapest C++ closed loop (the floor: a discrete joint PD,
``MatrixGain`` behind a 1 ms ``ZeroOrderHold``, Drake ``Sine`` reference and disturbance, one
multiplexed logger) and each registered law as ``build_closed_loop`` wires it on the arm (its
default back-end, or ``LAW:BACKEND``). The script runs itself under Valgrind's callgrind,
counting only inside ``Simulator::AdvanceTo`` (``--toggle-collect``) and dumping the count
after each call (``--dump-after``): every loop advances 0.1 s first (its first steps allocate
caches), then ``--duration`` more, and the second count over its steps is the loop's cost per
step. Instruction counts do not depend on the machine's load, so a loaded machine gives the
same ratios as a quiet one; they do not weigh cache misses or branch mispredictions, which
process CPU time (``bench_arm.py``) does.

Usage::

    python benchmarks/bench_arm_instructions.py [--duration 0.3] [LAW[:BACKEND] ...]
"""

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

ADVANCE = "drake::systems::Simulator<double>::AdvanceTo(double const&)"
WARM_UP = 0.1  # s advanced before the counted call


def advance_all(names, duration):
    """Build each loop and advance it ``WARM_UP`` then ``duration`` seconds (run under
    callgrind by :func:`main`)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from bench_arm import initial_context, make_floor_diagram
    from pydrake.systems.analysis import Simulator

    from smclab.diagrams import build_closed_loop, make_scenario

    for name in names:
        if name == "floor":
            diagram, plant = make_floor_diagram(1e-3)
        else:
            law, _, backend = name.partition(":")
            loop = build_closed_loop(make_scenario("arm", law, backend=backend))
            diagram, plant = loop.diagram, loop.plant
        simulator = Simulator(diagram, initial_context(diagram, plant))
        simulator.Initialize()
        simulator.AdvanceTo(WARM_UP)
        simulator.AdvanceTo(WARM_UP + duration)


def dumped_counts(folder, pid):
    """The instruction count of each dump of process ``pid`` in ``folder``, in dump order."""
    dumps = sorted((int(f.rsplit(".", 1)[1]), f) for f in os.listdir(folder)
                   if re.fullmatch(rf"cg\.{pid}\.\d+", f))
    counts = []
    for _, name in dumps:
        with open(os.path.join(folder, name)) as handle:
            counts.append(next(int(line.split()[1]) for line in handle
                               if line.startswith("summary:")))
    return counts


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("loops", nargs="*", help="laws (LAW or LAW:BACKEND); default: every "
                        "registered law on its default back-end")
    parser.add_argument("--duration", type=float, default=0.3, help="seconds counted per loop")
    parser.add_argument("--inner", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.inner:
        advance_all(args.loops, args.duration)
        return
    if shutil.which("valgrind") is None:
        sys.exit("bench_arm_instructions: valgrind is not on PATH")
    loops = args.loops
    if not loops:
        from smclab.systems.controllers.registry import LAWS
        loops = list(LAWS)
    names = ["floor"] + loops
    with tempfile.TemporaryDirectory() as folder:
        process = subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={folder}/cg.%p",
             f"--toggle-collect={ADVANCE}", f"--dump-after={ADVANCE}", sys.executable,
             os.path.abspath(__file__), "--inner", "--duration", str(args.duration), *names],
            capture_output=True, text=True)
        pid = re.search(r"==(\d+)==", process.stderr)
        if process.returncode or pid is None:
            sys.exit(f"bench_arm_instructions: the callgrind run failed:\n{process.stderr}")
        counts = dumped_counts(folder, pid.group(1))
    if len(counts) != 2 * len(names):
        sys.exit(f"bench_arm_instructions: {len(counts)} dumps for {len(names)} loops")
    steps = round(args.duration / 1e-3)
    per_step = {name: counts[2 * k + 1] / steps for k, name in enumerate(names)}
    print(f"instructions per plant step inside AdvanceTo over {steps} steps (after "
          f"{WARM_UP:g} s), callgrind")
    print(f"{'loop':28s} {'instructions':>12s} {'ratio':>6s}")
    for name, value in per_step.items():
        print(f"{name:28s} {value:12.0f} {value / per_step['floor']:6.3f}")


if __name__ == "__main__":
    main()
