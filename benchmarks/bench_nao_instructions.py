"""Instructions per plant step of the NAO TDE walk, the PD walk and their replays.

The walks and replays are ``bench_nao_replay.py``'s (the split it prints: the law's own cost,
the different walk's, the table's). The script runs itself under Valgrind's callgrind,
instrumentation off while it builds the loops and records each walk's servo commands (its
own arithmetic: under Valgrind the last bits may differ from a native run's, so the replays
are recorded there), then on (``callgrind_control``), counting inside
``Simulator::AdvanceTo`` only, a dump after each call: each walk advances ``WARM_UP`` first
(its first steps allocate caches), then to ``--duration``, the second dump its count. Per
plant step it prints the instructions, those of the functions of :data:`FUNCTIONS`
(inclusive), the calls of :data:`COUNTS` (SAP's solves, Newton iterations and line-search
costs, the ``SymbolicVectorSystem`` evaluations), and the objects' self instructions
(``libpython``: the interpreter). Instruction counts do not depend on the machine's load.
``--contacts`` adds, per walk (natively), the contact points per plant step and how many slip.

Usage: ``python benchmarks/bench_nao_instructions.py [--duration 2] [--walks tde10,tde1]
[--contacts]``.
"""

import argparse
import collections
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from pydrake.systems.analysis import Simulator

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from _callgrind import read_profile  # noqa: E402
from bench_nao_replay import (  # noqa: E402
    SLIP,
    TDE_SEED,
    WALKS,
    deviation,
    parse_walks,
    record_commands,
    replay_loop,
    split,
    walk_scenario,
)

from smclab.diagrams import build_closed_loop  # noqa: E402

#: The functions whose inclusive instructions per step this prints (name prefixes, Drake's
#: demangled names; a row holds what its functions call, so rows nest and may overlap: the
#: plant step evaluates its actuation, which evaluates the law's output).
_DRAKE = "drake::multibody::"
_SYMBOLIC = "drake::systems::SymbolicVectorSystem<double>::"
FUNCTIONS = {
    "plant step": (f"{_DRAKE}internal::DiscreteUpdateManager<double>::CalcDiscreteValues(",),
    "  contact pairs": (f"{_DRAKE}internal::DiscreteUpdateManager<double>::"
                        "CalcDiscreteContactPairs(",),
    "    geometry": ("drake::geometry::QueryObject<double>::ComputePointPairPenetration(",),
    "  SAP solve": (f"{_DRAKE}contact_solvers::internal::SapSolver<double>::SolveWithGuess(",),
    "SymbolicVectorSystem": (f"{_SYMBOLIC}CalcOutput(", f"{_SYMBOLIC}CalcDiscreteUpdate("),
    "  its outputs": (f"{_SYMBOLIC}CalcOutput(",),
    "  its updates": (f"{_SYMBOLIC}CalcDiscreteUpdate(",),
}
#: Rows of the calls from one group of functions into another (callers, callees): of a
#: ``SymbolicVectorSystem``'s evaluation, its inputs' (upstream systems: for a law, the
#: reference), its variable table's (filled, copied, freed) and its expressions'.
_EVALUATE = (f"{_SYMBOLIC}EvaluateWithContext(", f"void {_SYMBOLIC}PopulateFromContext<")
EDGES = {"  its inputs": (_EVALUATE, ("std::_Function_handler<drake::AbstractValue const* "
                                      "(drake::systems::ContextBase const&)",)),
         "  its variable table": (_EVALUATE, ("drake::symbolic::Environment::", "0x")),
         "  its expressions": (_EVALUATE, ("drake::symbolic::Expression::Evaluate(",))}
_SAP = f"{_DRAKE}contact_solvers::internal::SapSolver<double>::"
#: The calls counted per step: SAP solves, Newton iterations (one search
#: direction each), cost evaluations along the line searches.
COUNTS = {"SAP solves": (f"{_SAP}SolveWithGuess(",),
          "Newton iterations": (f"{_SAP}CalcSearchDirectionData(",),
          "line-search costs": (f"{_SAP}CalcCostAlongLine(",),
          "symbolic outputs": (f"{_SYMBOLIC}CalcOutput(",),
          "symbolic updates": (f"{_SYMBOLIC}CalcDiscreteUpdate(",)}
WARM_UP = 0.1  # s advanced before the counted call (the first steps allocate caches)


def record_all(names, duration, contacts=False):
    """``{walk: (times, commands, contact counts)}`` of the PD walk and the TDE walks."""
    walks = {"pd": ("pd", None, None), **{name: ("tde", *WALKS[name]) for name in names}}
    return {name: record_commands(build_closed_loop(walk_scenario(*walk, duration=duration)),
                                  duration, contacts) for name, walk in walks.items()}


def counted_advances(folder, names, duration):
    """Run under callgrind by :func:`instruction_ratios`: build each walk, record its
    commands and build its replay, uninstrumented (the commands this process's arithmetic
    gives, which under Valgrind may differ from a native run's in the last bits); write this
    process's id to ``folder/ready`` and wait for ``folder/go`` (callgrind's instrumentation
    on by then); advance each walk ``WARM_UP`` then to ``duration`` s (two dumps per walk,
    in :func:`walk_order`); write each replay's deviation from its walk to
    ``folder/deviations.txt``."""
    loops = {"pd": build_closed_loop(walk_scenario("pd", duration=duration))}
    for name in names:
        loops[name] = build_closed_loop(walk_scenario("tde", *WALKS[name], duration=duration))
    for name in list(loops):
        times, commands, _ = record_commands(loops[name], duration)
        loops[f"{name} replayed"] = replay_loop(times, commands, duration)
    simulators = {}
    for key in walk_order(names):
        simulators[key] = Simulator(loops[key].diagram, loops[key].initial_context())
        simulators[key].Initialize()
    with open(os.path.join(folder, "ready.part"), "w") as handle:
        handle.write(str(os.getpid()))
    os.replace(os.path.join(folder, "ready.part"), os.path.join(folder, "ready"))
    while not os.path.exists(os.path.join(folder, "go")):
        time.sleep(0.05)
    for simulator in simulators.values():
        simulator.AdvanceTo(WARM_UP)
        simulator.AdvanceTo(duration)
    with open(os.path.join(folder, "deviations.txt"), "w") as handle:
        for name in ["pd", *names]:
            dq, dv = deviation(loops[name], simulators[name].get_context(),
                               loops[f"{name} replayed"],
                               simulators[f"{name} replayed"].get_context())
            handle.write(f"{name} {dq!r} {dv!r}\n")


def _instrumented(folder, command):
    """Run ``command`` (:func:`counted_advances` under callgrind, instrumentation off at the
    start) and switch callgrind's instrumentation on once it is ready; its process id."""
    with open(os.path.join(folder, "valgrind.txt"), "w+") as log:
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, text=True)
        ready = os.path.join(folder, "ready")
        while not os.path.exists(ready) and process.poll() is None:
            time.sleep(0.2)
        if process.poll() is None:
            with open(ready) as handle:
                pid = handle.read().strip()
            subprocess.run(["callgrind_control", "--instr=on", pid], check=True,
                           capture_output=True)
            open(os.path.join(folder, "go"), "w").close()
        process.wait()
        log.seek(0)
        output = log.read()
    pid = re.search(r"==(\d+)==", output)
    if process.returncode or pid is None:
        sys.exit(f"bench_nao_instructions: the callgrind run failed:\n{output}")
    return pid.group(1)


def walk_order(names):
    """The walks in the order they run: the PD walk, the TDE walks, then their replays."""
    walks = ["pd", *names]
    return walks + [f"{name} replayed" for name in walks]


def instruction_ratios(names, duration, contacts=False):
    """Print the instructions per plant step inside ``AdvanceTo`` of each walk (callgrind,
    after ``WARM_UP``), the calls of :data:`COUNTS` per step, the split of
    :data:`FUNCTIONS`, the largest objects' self instructions, each replay's deviation, and
    the split of each TDE walk's ratio to the PD walk."""
    if shutil.which("valgrind") is None:
        sys.exit("bench_nao_instructions: valgrind is not on PATH")
    with tempfile.TemporaryDirectory() as folder:
        advance = "drake::systems::Simulator<double>::AdvanceTo(double const&)"
        pid = _instrumented(folder, [
            "valgrind", "--tool=callgrind", "--instr-atstart=no",
            f"--callgrind-out-file={folder}/cg.%p", f"--toggle-collect={advance}",
            f"--dump-after={advance}", sys.executable, os.path.abspath(__file__), "--inner",
            folder, "--duration", str(duration), "--walks", ",".join(names)])
        dumps = sorted((int(f.rsplit(".", 1)[1]), f) for f in os.listdir(folder)
                       if re.fullmatch(rf"cg\.{pid}\.\d+", f))
        order = walk_order(names)
        if len(dumps) != 2 * len(order):
            sys.exit(f"bench_nao_instructions: {len(dumps)} dumps for {len(order)} walks")
        profiles = {key: read_profile(os.path.join(folder, dumps[2 * k + 1][1]))
                    for k, key in enumerate(order)}
        with open(os.path.join(folder, "deviations.txt")) as handle:
            deviations = {name: (float(dq), float(dv)) for name, dq, dv in
                          (line.split() for line in handle)}
    steps = round((duration - WARM_UP) / 1e-3)
    print(f"NAO right walk, carpet seed {TDE_SEED}: instructions per plant step inside "
          f"AdvanceTo over {steps} steps (after {WARM_UP:g} s), callgrind")
    print(f"{'':22s}" + "".join(f"{key:>15s}" for key in order))
    rows = {"total": {key: p.total for key, p in profiles.items()}}
    rows.update({label: {key: p.inclusive(prefixes) for key, p in profiles.items()}
                 for label, prefixes in FUNCTIONS.items()})
    rows.update({label: {key: p.edge_cost(*groups) for key, p in profiles.items()}
                 for label, groups in EDGES.items()})
    for label, values in rows.items():
        print(f"{label:22s}" + "".join(f"{values[key] / steps:15.0f}" for key in order))
    for label, prefixes in COUNTS.items():
        print(f"{label + ' / step':22s}" + "".join(
            f"{profiles[key].call_count(prefixes) / steps:15.3f}" for key in order))
    objects = collections.Counter()
    for profile in profiles.values():
        objects.update(profile.self_by_object)
    print("self instructions per step by object:")
    for obj, _ in objects.most_common(6):
        print(f"  {os.path.basename(obj)[:20]:20s}" + "".join(
            f"{profiles[key].self_by_object.get(obj, 0) / steps:15.0f}" for key in order))
    for name, (dq, dv) in deviations.items():
        print(f"  {name} replayed vs {name}: max |dq| {dq:.3g}, max |dv| {dv:.3g} (logged "
              "plant states)")
    split(names, rows["total"])
    if contacts:
        print_contacts(record_all(names, duration, contacts=True), duration)


def print_contacts(records, duration):
    """Print per walk the means per plant step of the contact points, the slipping ones, the
    stick-slip switches and the contacts made or broken, and the histogram of contact points
    per step."""
    print(f"contacts per plant step over {duration:g} s (slipping: > {SLIP * 1e3:g} mm/s)")
    for name, (_, _, counts) in records.items():
        points, slipping, switches, changes = counts.T
        shares = ", ".join(f"{k}: {100 * c / points.size:.1f} %"
                           for k, c in enumerate(np.bincount(points)) if c)
        print(f"  {name:6s} points {points.mean():.3f}, slipping {slipping.mean():.3f}, "
              f"stick-slip switches {switches.mean():.3f}, made or broken {changes.mean():.3f};"
              f" points per step {shares}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=2.0)
    parser.add_argument("--walks", default=",".join(WALKS),
                        help=f"comma-separated TDE walks of {', '.join(WALKS)}")
    parser.add_argument("--contacts", action="store_true",
                        help="also the contact points per plant step of each walk")
    parser.add_argument("--inner", default=None, help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    names = parse_walks(parser, args.walks)
    if args.inner is not None:
        counted_advances(args.inner, names, args.duration)
    else:
        instruction_ratios(names, args.duration, args.contacts)


if __name__ == "__main__":
    main()
