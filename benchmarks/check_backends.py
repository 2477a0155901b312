"""Both back-ends of every law on every robot over a full run: the largest gap between them.

For each registered law with a C++ form and each robot, runs ``smclab.diagrams.run`` on the
``cpp`` and the ``python`` back-end (same gains, scenario, disturbance and seed) and prints the
largest ``|q_cpp - q_python|`` over every logged sample of the plant's positions, the largest
control gap, and the wall time of each back-end. A law that cannot run on C++ for a robot (it
reads a stance-constrained model of a non-planar walker, for example) is listed with the reason.
The suite checks short horizons (``tests/test_symbolic_backend.py``); this is the 10 s check.

Usage::

    python benchmarks/check_backends.py [--duration 10] [--robots arm exo nao] [--laws ...]
"""

import argparse
import time

import numpy as np

from smclab.diagrams import SimulationDiverged, build_closed_loop, make_scenario, robot_names, run
from smclab.systems.controllers.registry import LAWS


def gap(robot, law, duration):
    """``(max |dq|, max |du|, cpp wall s, python wall s)`` of one law on one robot, over the
    samples both back-ends logged (a diverged run keeps its logs up to the divergence)."""
    results, walls = {}, {}
    for backend in ("cpp", "python"):
        start = time.perf_counter()
        try:
            results[backend] = run(robot, law, duration=duration, backend=backend,
                                   progress=False)
        except SimulationDiverged as error:
            print(f"  ({robot} {law} on {backend}: {error})")
            results[backend] = error.result
        walls[backend] = time.perf_counter() - start
    cpp, python = results["cpp"], results["python"]
    if cpp is None or python is None:
        return float("nan"), float("nan"), walls["cpp"], walls["python"]
    rows = min(cpp.time.size, python.time.size)
    q = (cpp.plant_q, python.plant_q) if cpp.plant_q is not None else (cpp.q, python.q)
    return (float(np.max(np.abs(q[0][:rows] - q[1][:rows]))),
            float(np.max(np.abs(cpp.control[:rows] - python.control[:rows]))), walls["cpp"],
            walls["python"])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--robots", nargs="+", default=robot_names())
    parser.add_argument("--laws", nargs="+", default=list(LAWS))
    args = parser.parse_args(argv)
    print(f"{args.duration:g} s per run; max over every logged sample")
    print(f"{'robot':6s} {'law':10s} {'max |dq|':>10s} {'max |du|':>10s} {'cpp s':>7s} "
          f"{'python s':>9s}")
    for robot in args.robots:
        for law in args.laws:
            try:
                build_closed_loop(make_scenario(robot, law, duration=min(args.duration, 1.0),
                                                backend="cpp"))
            except ValueError as error:
                print(f"{robot:6s} {law:10s} python only: {str(error).split(': it ')[-1]}")
                continue
            dq, du, wall_cpp, wall_python = gap(robot, law, args.duration)
            print(f"{robot:6s} {law:10s} {dq:10.1e} {du:10.1e} {wall_cpp:7.2f} "
                  f"{wall_python:9.2f}")


if __name__ == "__main__":
    main()
