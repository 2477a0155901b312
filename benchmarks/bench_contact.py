"""Where the NAO walk's contact step goes: the carpet's geometry query and the plant's outputs.

Two measurements, each side by side in one run:

- the carpet's point-contact query (``QueryObject.ComputePointPairPenetration`` after a pose
  change, the NAO's soles in the tiles) in CPU time per call, on carpets of 425,
  117 and 35 tiles of the same area: the broad phase makes it independent of the tile count;
- the stock-PD walk (``bench_nao.py``'s ``right`` on carpet seed ``TDE_SEED``, and
  ``straight``) on the NAO's plant (``sampled_outputs=True``, :func:`smclab.models.plants.
  plant_config`, on the tiles near the plan's soles, ``robot.yaml``'s ``carpet_margin``), on
  the same plant on every tile of the carpet, on the NAO's plant with Drake's output ports
  unsampled, and on the NAO's plant stepped at :data:`COARSE_STEP` (the scenario's
  ``plant_time_step``; the servo acts at every plant step): CPU seconds of the build
  (``build_closed_loop`` and ``initial_context``) and of ``AdvanceTo`` (the minimum over the
  repeats, the configurations alternating, so a loaded machine weighs on all alike), and the
  walk measures of each (ZMP RMS from the plan, falls, steps, and whether the logs equal the
  NAO's bitwise). The other plants are ``Nao`` subclasses registered here for the run only
  (:func:`smclab.diagrams.robots.register_robot`).

``--solvers``: the NAO's plant beside the SAP settings of :data:`SOLVERS` instead, with the
same measures (Drake's TAMSI takes no coupler constraint; SAP's tolerances are not bound in
Python). Usage: ``python benchmarks/bench_contact.py [--duration 14] [--repeats 3] [--quick]
[--solvers]``.
"""

import argparse
import time

import numpy as np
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
#: The names the unsampled-output NAO and the NAO on the whole carpet are registered under.
UNSAMPLED = "nao_unsampled_outputs"
WHOLE = "nao_whole_carpet"
#: The coarser plant step (s) timed beside the NAO's 1 ms.
COARSE_STEP = 2e-3
#: ``--solvers``: the SAP settings timed beside the NAO's (lagged, near-rigid threshold 1),
#: each ``make_nao_plant`` keywords under the name registered for it.
SOLVERS = {"similar": {"approximation": "similar"}, "sap": {"approximation": "sap"},
           "near-rigid 0": {"near_rigid_threshold": 0.0},
           "near-rigid 0.5": {"near_rigid_threshold": 0.5}}


def plant_variant(**plant_keywords):
    """A ``Nao`` subclass whose plant is ``make_nao_plant(..., **plant_keywords)``."""

    class PlantVariant(Nao):
        def add_plant(self, builder, scenario, seed, time_step, duration=None, visual=True):
            carpet = Carpet(seed=seed)
            return make_nao_plant(builder, time_step, carpet,
                                  carpet_tiles=self.carpet_tiles(scenario, carpet, duration),
                                  carpet_visual=visual, **plant_keywords), carpet

    return PlantVariant


#: The NAO with its plant's output ports unsampled (``sampled_outputs=False``).
UnsampledNao = plant_variant(sampled_outputs=False)


class WholeCarpetNao(Nao):
    """The NAO on every tile of its carpet."""

    def carpet_margin(self):
        return None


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


def walk_cpu(robot, plan, seed, duration, fields=None):
    """CPU seconds ``(build, AdvanceTo)`` of the stock-PD ``plan`` walk of ``robot`` (other
    scenario ``fields``: a mapping): the build is ``build_closed_loop`` and
    ``initial_context``, what every evaluation pays."""
    start = time.process_time()
    loop = build_closed_loop(make_scenario(robot, "pd", plan=plan, duration=duration,
                                           seed=seed, **(fields or {})))
    context = loop.initial_context()
    built = time.process_time()
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    start_advance = time.process_time()
    simulator.AdvanceTo(duration)
    return built - start, time.process_time() - start_advance


def walk_measures(robot, plan, seed, duration, fields=None):
    """``(ZMP RMS from the plan (m), fell, steps, result)`` of the stock-PD walk."""
    result = simulate(build_closed_loop(make_scenario(robot, "pd", plan=plan,
                                                      duration=duration, seed=seed,
                                                      **(fields or {}))),
                      progress=False)
    quality = walk_quality(result, T_START)
    return quality["zmp_rms"], bool(result.fell), quality["steps"], result


def same_logs(a, b):
    """Whether two runs' logs are bitwise equal."""
    return all(np.array_equal(getattr(a, name), getattr(b, name), equal_nan=True)
               for name in ("plant_q", "plant_v", "control", "zmp", "cop", "foot_contacts"))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=14.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    parser.add_argument("--solvers", action="store_true", help="time the SAP settings of "
                        "SOLVERS beside the NAO's instead (speed-up over the NAO's)")
    args = parser.parse_args(argv)
    duration, repeats = (2.0, 1) if args.quick else (args.duration, args.repeats)
    if not args.solvers:
        print("carpet point-contact query, NAO standing:")
        for tile in (0.06, 0.12, 0.24):
            seconds, tiles, pairs = query_seconds(tile, 200 if args.quick else 2000)
            print(f"  {tiles:4d} tiles of {100 * tile:g} cm: {1e6 * seconds:6.1f} us per query "
                  f"({pairs} point pairs)")
    variants = {UNSAMPLED: UnsampledNao, WHOLE: WholeCarpetNao}
    if args.solvers:
        variants = {f"nao_{name}": plant_variant(**keywords) for name, keywords in SOLVERS.items()}
        robots = {"the NAO's": ("nao",), **{name: (f"nao_{name}",) for name in SOLVERS}}
        base_label, base_name = "the NAO's", "the NAO's"
    else:
        robots = {"the NAO's": ("nao",), "whole carpet": (WHOLE,), "unsampled": (UNSAMPLED,),
                  f"step {1e3 * COARSE_STEP:g} ms": ("nao", {"plant_time_step": COARSE_STEP})}
        base_label, base_name = "whole carpet", "the whole carpet's"
    for name, robot in variants.items():
        register_robot(name, robot)
    try:
        walks = [("right", TDE_SEED), ("straight", 0)]
        cpu = {(name, walk): [] for name in robots for walk in walks}
        for _ in range(repeats):
            for walk in walks:
                for name, robot in robots.items():
                    cpu[name, walk].append(walk_cpu(robot[0], *walk, duration, *robot[1:]))
        print(f"stock-PD walk, {duration:g} simulated s, CPU s of the build and of AdvanceTo, "
              f"min of {repeats}; speed-up: of AdvanceTo over {base_name}:")
        for walk in walks:
            base = min(c[1] for c in cpu[base_label, walk])
            reference = None
            for name, robot in robots.items():
                zmp, fell, steps, result = walk_measures(robot[0], *walk, duration, *robot[1:])
                reference = result if reference is None else reference
                build = min(c[0] for c in cpu[name, walk])
                best = min(c[1] for c in cpu[name, walk])
                print(f"  {walk[0]:8s} seed {walk[1]}  {name:14s} build {build:5.2f} s  "
                      f"cpu {best:6.2f} s  real-time factor {duration / best:5.2f}  speed-up "
                      f"{base / best:4.2f}  ZMP RMS {1e3 * zmp:6.2f} mm  fell {fell}  steps "
                      f"{steps}  logs equal the NAO's {same_logs(result, reference)}")
    finally:
        for name in variants:
            unregister_robot(name)


if __name__ == "__main__":
    main()
