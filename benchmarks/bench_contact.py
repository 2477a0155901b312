"""Where the NAO walk's contact step goes: the carpet's geometry query and the plant's outputs.

Two measurements, each side by side in one run:

- the carpet's point-contact query (``QueryObject.ComputePointPairPenetration`` after a pose
  change, the NAO's soles in the tiles) in CPU time per call, on carpets of 425,
  117 and 35 tiles of the same area: the broad phase makes it independent of the tile count;
- the stock-PD walk (``bench_nao.py``'s ``right`` on carpet seed ``TDE_SEED``, and
  ``straight``) on the NAO's plant (``sampled_outputs=True``, :func:`smclab.models.plants.
  plant_config`) and on the same plant with Drake's output ports unsampled: CPU seconds of
  ``AdvanceTo`` (building excluded; the minimum over the repeats, the configurations
  alternating, so a loaded machine weighs on both alike), and the walk measures of each
  (ZMP RMS from the plan, falls, steps). The unsampled plant is a ``Nao`` subclass registered
  here for the run only (:func:`smclab.diagrams.robots.register_robot`).

Usage::

    python benchmarks/bench_contact.py [--duration 14] [--repeats 3] [--quick]
"""

import argparse
import time

from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from smclab.analysis.walk_quality import walk_quality
from smclab.diagrams import build_closed_loop, make_scenario, simulate
from smclab.diagrams.robots import register_robot, unregister_robot
from smclab.diagrams.robots.nao import Nao
from smclab.experiments.nao_walk import T_START
from smclab.models.plants import make_nao_plant
from smclab.models.terrain import Carpet

#: The carpet seed of the ``right`` walk (``bench_nao.py``'s).
TDE_SEED = 2
#: The name the unsampled-output NAO is registered under for this run.
UNSAMPLED = "nao_unsampled_outputs"


class UnsampledNao(Nao):
    """The NAO with its plant's output ports unsampled (``sampled_outputs=False``)."""

    def add_plant(self, builder, scenario, seed, time_step):
        carpet = Carpet(seed=seed)
        return make_nao_plant(builder, time_step, carpet, sampled_outputs=False), carpet


def query_seconds(tile, calls):
    """CPU seconds per ``ComputePointPairPenetration`` call on a carpet of ``tile`` m tiles,
    and the number of tiles and of point pairs."""
    carpet = Carpet(seed=0, tile=tile)
    builder = DiagramBuilder()
    plant = make_nao_plant(builder, 1e-3, carpet)
    diagram = builder.Build()
    context = plant.GetMyContextFromRoot(diagram.CreateDefaultContext())
    port = plant.get_geometry_query_input_port()
    torso = plant.GetBodyByName("torso")
    start = time.process_time()
    for k in range(calls):  # a new pose each call, so nothing is served from the cache
        plant.SetFreeBodyPose(context, torso, RigidTransform([0.3, 0.0, 0.31 + 1e-9 * k]))
        pairs = port.Eval(context).ComputePointPairPenetration()
    nx, ny = carpet.shape
    return (time.process_time() - start) / calls, nx * ny, len(pairs)


def walk_cpu(robot, plan, seed, duration):
    """CPU seconds of ``AdvanceTo`` for the stock-PD ``plan`` walk of ``robot``."""
    loop = build_closed_loop(make_scenario(robot, "pd", plan=plan, duration=duration,
                                           seed=seed))
    context = loop.diagram.CreateDefaultContext()
    loop.robot.set_initial_state(loop.plant, loop.plant.GetMyContextFromRoot(context), loop.plan,
                                 loop.terrain)
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start


def walk_measures(robot, plan, seed, duration):
    """``(ZMP RMS from the plan (m), fell, steps)`` of the stock-PD walk."""
    result = simulate(build_closed_loop(make_scenario(robot, "pd", plan=plan,
                                                      duration=duration, seed=seed)),
                      progress=False)
    quality = walk_quality(result, T_START)
    return quality["zmp_rms"], bool(result.fell), quality["steps"]


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=14.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    args = parser.parse_args(argv)
    duration, repeats = (2.0, 1) if args.quick else (args.duration, args.repeats)
    print("carpet point-contact query, NAO standing:")
    for tile in (0.06, 0.12, 0.24):
        seconds, tiles, pairs = query_seconds(tile, 200 if args.quick else 2000)
        print(f"  {tiles:4d} tiles of {100 * tile:g} cm: {1e6 * seconds:6.1f} us per query "
              f"({pairs} point pairs)")
    register_robot(UNSAMPLED, UnsampledNao)
    try:
        walks = [("right", TDE_SEED), ("straight", 0)]
        robots = {"sampled (the NAO's)": "nao", "unsampled": UNSAMPLED}
        cpu = {(name, walk): [] for name in robots for walk in walks}
        for _ in range(repeats):
            for walk in walks:
                for name, robot in robots.items():
                    cpu[name, walk].append(walk_cpu(robot, *walk, duration))
        print(f"stock-PD walk, {duration:g} simulated s, CPU s of AdvanceTo, min of {repeats}:")
        for walk in walks:
            base = min(cpu["sampled (the NAO's)", walk])
            for name, robot in robots.items():
                zmp, fell, steps = walk_measures(robot, *walk, duration)
                best = min(cpu[name, walk])
                print(f"  {walk[0]:8s} seed {walk[1]}  {name:20s} cpu {best:6.2f} s  "
                      f"real-time factor {duration / best:5.2f}  speed-up {base / best:4.2f}  "
                      f"ZMP RMS {1e3 * zmp:5.1f} mm  fell {fell}  steps {steps}")
    finally:
        unregister_robot(UNSAMPLED)


if __name__ == "__main__":
    main()
