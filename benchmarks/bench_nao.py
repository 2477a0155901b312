"""Real-time factor of the NAO walk (simulated seconds per wall second).

The plant steps at 1 ms (SAP, point contact) under C++ servo, hold and kick; the reference is
the plan plus the engine's feedback (``planning/nao/balance.py``), the log every 10 ms with the
ZMP and the carpet's contact CoP. Configurations timed, each from the same initial state:

- ``walk``, ``walk, no ZMP/CoP loggers``, ``kicks``: ``straight`` as ``smclab run`` builds it,
  without the ZMP and CoP systems, and the ``kicks`` scenario;
- ``walk, right``: the stock servo on ``right`` (carpet seed :data:`TDE_SEED`), the base of the
  ratios printed; ``..., PD at 1 ms`` its command at 1 ms, which separates a law's cost from
  its period's; ``..., TDE`` the TDE law of :data:`TDE_VARIANT` (C++ back-end, through the
  transformer); ``..., TDE, log at 1 ms`` the same logged at the law's period;
- ``walk, sensors``, ``..., CoP feedback``: ``straight`` on :data:`SENSED`, :data:`SENSED_COP`;
- ``walk, right, TDE servo beta``: ``experiments/nao_tde.py``'s variant with beta matched to the
  stock servo's stiffness (2 ms), the engine's feedback at every tick; ``..., engine at 10 ms``
  with the feedback at the NAO's 10 ms cycle, held between its instants; ``..., extrapolated,
  attitude live`` the NAO's default (:data:`SPLIT_ENGINE`).

``--options YAML`` adds ``walk, options`` (``straight`` on those ``NaoOptions`` fields over the
defaults); ``--cpu`` times process CPU seconds, not wall. A run that falls times a fallen
robot's contacts: compare only runs that stay up. ``--laws`` times the TDE walk against the
stock PD walk at the same period (:func:`law_ratios`; CPU, interleaved). Usage: ``python
benchmarks/bench_nao.py [--duration 14] [--repeats 3] [--quick] [--only "NAME;..."]
[--options YAML] [--cpu]``, or ``... --laws``.
"""

import argparse
import dataclasses
import statistics
import time

from _timing import time_advance
from pydrake.systems.analysis import Simulator

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.diagrams.robots.nao import NaoOptions
from smclab.diagrams.robots.nao_sensor_options import Fsr, Imu
from smclab.diagrams.sensors import EncoderQuantisation
from smclab.diagrams.typed_yaml import load_typed
from smclab.experiments.nao_tde import STIFF, VARIANT_PERIODS, variant_gains

GOAL = 3.0  # the project's speed goal: at least 3 simulated seconds per wall second


#: The TDE walk timed: (gains, period (s)), ``experiments/nao_tde.py``'s
#: "TDE, model Abar c=1, v(t)-v(t-d)" at 1 ms.
TDE_VARIANT = ({"abar_model": 1.0, "current_acceleration": 1.0}, 1e-3)
#: The NAO's options with the engine at 10 ms, held between its instants.
HELD_ENGINE = NaoOptions(feedback_period=0.01, feedback_hold="zero", live_attitude=False)
#: The NAO's options with the engine at 10 ms, extrapolated between its instants, with the
#: torso-attitude terms in C++ at every read (``planning/nao/balance.py``
#: ``AttitudeFeedback``).
SPLIT_ENGINE = NaoOptions(feedback_period=0.01, feedback_hold="extrapolate", live_attitude=True)
#: The engine on the NAO's sensors, and with its FSR terms as well.
SENSED = NaoOptions(fsr=Fsr(), imu=Imu(), encoders=EncoderQuantisation(4096))
SENSED_COP = dataclasses.replace(SENSED, balance=dataclasses.replace(
    SENSED.balance, k_cop_pitch=0.4, k_cop_roll=0.15))
#: The carpet seed of the ``right`` walks.
TDE_SEED = 2


def _stiff():
    """``(gains, period)`` of ``experiments/nao_tde.py``'s servo-stiffness-beta variant: beta
    matched to the stock servo's stiffness, K2 from eq. 12."""
    law, gains = variant_gains(STIFF)
    return gains, VARIANT_PERIODS[STIFF]


def time_run(scenario, duration, log_balance=True, law="pd", variant=(None, None), seed=0,
             overrides=None, cpu=False):
    """Wall seconds (``cpu``: process CPU seconds) to simulate ``duration`` of ``scenario``
    (building excluded); ``overrides``: other scenario fields for this run (``{"log_period":
    1e-3}``: log at a 1 ms law's period rather than the NAO's 10 ms; ``{"options":
    NaoOptions(feedback_period=None)}``: the walking engine at every read of the law)."""
    gains, period = variant
    loop = build_closed_loop(make_scenario(
        "nao", law, gains, scenario=scenario, duration=duration, log_balance=log_balance,
        period=period, seed=seed, **(overrides or {})))
    context = loop.diagram.CreateDefaultContext()
    loop.robot.set_initial_state(loop.plant, loop.plant.GetMyContextFromRoot(context), loop.plan,
                                 loop.terrain)
    if not cpu:
        return time_advance(loop.diagram, context, duration)
    simulator = Simulator(loop.diagram, context)
    simulator.Initialize()
    start = time.process_time()
    simulator.AdvanceTo(duration)
    return time.process_time() - start


#: The TDE walks :func:`law_ratios` times, each beside the stock PD at its period: the NAO's
#: TDE (``robot.yaml``'s gains, the NAO's 10 ms), :data:`TDE_VARIANT` (1 ms; it falls at
#: 7.3 s of ``right``, so time it over less) and the servo-stiffness-beta variant (2 ms).
LAW_WALKS = {"TDE, robot gains": (None, None), "TDE variant": TDE_VARIANT,
             "TDE servo beta": None}


def law_ratios(duration, repeats):
    """``(ratios, cpu)``: process CPU seconds of ``AdvanceTo`` (building and ``Initialize``
    excluded) of each TDE walk of :data:`LAW_WALKS` on ``right`` (carpet seed
    :data:`TDE_SEED`), of the stock PD walk at the TDE's period and at the NAO's 10 ms
    (``cpu[name, law]``, ``cpu["stock", "pd"]``), the walks interleaved so the load of a busy
    machine falls on all alike; ``ratios[name] = (TDE / PD at its period, TDE / stock PD)``
    per repeat."""
    walks = {("stock", "pd"): build_closed_loop(make_scenario(
        "nao", "pd", scenario="right", duration=duration, seed=TDE_SEED))}
    for name, variant in LAW_WALKS.items():
        gains, period = variant if variant is not None else _stiff()
        for law, law_gains in (("pd", None), ("tde", gains)):
            walks[name, law] = build_closed_loop(make_scenario(
                "nao", law, law_gains, scenario="right", duration=duration, period=period,
                seed=TDE_SEED))
    cpu = {key: [] for key in walks}
    for _ in range(repeats):
        for key, loop in walks.items():
            simulator = Simulator(loop.diagram, loop.initial_context())
            simulator.Initialize()
            start = time.process_time()
            simulator.AdvanceTo(duration)
            cpu[key].append(time.process_time() - start)
    stock = cpu["stock", "pd"]
    return {name: [(t / p, t / s) for t, p, s in zip(cpu[name, "tde"], cpu[name, "pd"], stock)]
            for name in LAW_WALKS}, cpu


def print_law_ratios(duration, repeats):
    """Print :func:`law_ratios`: the median ratios and their ranges per TDE walk."""
    ratios, cpu = law_ratios(duration, repeats)
    print(f"NAO right walk, {duration:g} simulated s, CPU time, median of {repeats}; stock PD "
          f"(10 ms) {statistics.median(cpu['stock', 'pd']):.2f} s")
    for name, values in ratios.items():
        pd, tde = (statistics.median(cpu[name, law]) for law in ("pd", "tde"))
        same, stock = ([v[k] for v in values] for k in (0, 1))
        print(f"  {name:18s} PD {pd:6.2f} s  TDE {tde:6.2f} s  TDE / PD at its period "
              f"{statistics.median(same):.2f} ({min(same):.2f}-{max(same):.2f}), "
              f"/ stock PD {statistics.median(stock):.2f} ({min(stock):.2f}-{max(stock):.2f})")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=None, help="14 s; 5 with --laws")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="2 s, 1 repeat (a CI smoke run)")
    parser.add_argument("--only", default=None,
                        help="semicolon-separated configurations to time (default: all)")
    parser.add_argument("--laws", action="store_true", help="time only the TDE walks against "
                        "the stock PD at the same period, in CPU time (law_ratios)")
    parser.add_argument("--options", default=None, metavar="YAML",
                        help="add 'walk, options': straight on these NaoOptions fields over "
                             "the defaults, e.g. '{fsr: {}}'")
    parser.add_argument("--cpu", action="store_true",
                        help="time process CPU seconds instead of wall seconds")
    args = parser.parse_args(argv)
    if args.duration is None:
        args.duration = 5.0 if args.laws else 14.0
    if args.laws:
        print_law_ratios(2.0 if args.quick else args.duration, 1 if args.quick else args.repeats)
        return
    duration, repeats = (2.0, 1) if args.quick else (args.duration, args.repeats)
    configurations = {  # name: time_run's arguments after the duration
        "walk": ("straight", True), "walk, no ZMP/CoP loggers": ("straight", False),
        "kicks": ("kicks", True),
        "walk, sensors": ("straight", True, "pd", (None, None), 0, {"options": SENSED}),
        "..., CoP feedback": ("straight", True, "pd", (None, None), 0, {"options": SENSED_COP}),
        "walk, right": ("right", True, "pd", (None, None), TDE_SEED),
        "walk, right, PD at 1 ms": ("right", True, "pd", (None, TDE_VARIANT[1]), TDE_SEED),
        "walk, right, TDE": ("right", True, "tde", TDE_VARIANT, TDE_SEED),
        "walk, right, TDE, log at 1 ms": ("right", True, "tde", TDE_VARIANT, TDE_SEED,
                                           {"log_period": TDE_VARIANT[1]}),
        "walk, right, TDE servo beta": ("right", True, "tde", _stiff(), TDE_SEED,
                                        {"options": NaoOptions(feedback_period=None)}),
        "..., engine at 10 ms": ("right", True, "tde", _stiff(), TDE_SEED,
                                 {"options": HELD_ENGINE}),
        "..., extrapolated, attitude live": ("right", True, "tde", _stiff(), TDE_SEED,
                                             {"options": SPLIT_ENGINE})}
    if args.options is not None:
        try:
            options = load_typed(NaoOptions, args.options, defaults=NaoOptions())
        except ValueError as error:
            parser.error(f"--options: {error}")
        configurations["walk, options"] = ("straight", True, "pd", (None, None), 0,
                                           {"options": options})
    if args.only:
        names = args.only.split(";")
        unknown = [name for name in names if name not in configurations]
        if unknown:
            parser.error(f"unknown configuration {unknown[0]!r}")
        configurations = {name: configurations[name] for name in names}
    walls = {name: [] for name in configurations}
    for _ in range(repeats):  # alternate the configurations so machine load affects all alike
        for name, (scenario, *rest) in configurations.items():
            walls[name].append(time_run(scenario, duration, *rest, cpu=args.cpu))
    clock = "CPU" if args.cpu else "wall"
    print(f"NAO walk, {duration:g} simulated s, median of {repeats} (plant step 1 ms), "
          f"{clock} seconds")
    wall = {name: statistics.median(values) for name, values in walls.items()}
    for name in configurations:
        print(f"  {name:30s} {clock} {wall[name]:6.2f} s   real-time factor "
              f"{duration / wall[name]:5.2f}")
    if "walk" in wall and "walk, options" in wall:
        print(f"options / defaults, straight: {clock} ratio "
              f"{wall['walk, options'] / wall['walk']:.2f}")
    if "walk" in wall and "walk, sensors" in wall:
        print(f"sensors / plant state, straight: wall ratio "
              f"{wall['walk, sensors'] / wall['walk']:.2f}"
              + (f", with CoP feedback {wall['..., CoP feedback'] / wall['walk']:.2f}"
                 if "..., CoP feedback" in wall else ""))
    if args.only:
        return
    gains, period = TDE_VARIANT
    print(f"TDE ({gains}, period {1e3 * period:g} ms) / stock PD, right, carpet seed "
          f"{TDE_SEED}: wall ratio {wall['walk, right, TDE'] / wall['walk, right']:.2f} "
          f"(PD at 10 ms), {wall['walk, right, TDE'] / wall['walk, right, PD at 1 ms']:.2f} "
          "(PD at the same period); logged at the law's period: "
          f"{wall['walk, right, TDE, log at 1 ms'] / wall['walk, right']:.2f}")
    stiff, held = wall["walk, right, TDE servo beta"], wall["..., engine at 10 ms"]
    split = wall["..., extrapolated, attitude live"]
    print(f"TDE, servo-stiffness beta, period {1e3 * VARIANT_PERIODS[STIFF]:g} ms / stock PD, "
          f"right: wall ratio {stiff / wall['walk, right']:.2f} (engine every tick), "
          f"{held / wall['walk, right']:.2f} (engine at 10 ms, held), "
          f"{split / wall['walk, right']:.2f} (engine at 10 ms, extrapolated, attitude live); "
          f"engine every tick / at 10 ms: {stiff / held:.2f} (held), {stiff / split:.2f} "
          "(extrapolated, attitude live)")
    for name in ("walk", "walk, right, TDE", "walk, right, TDE servo beta",
                 "..., engine at 10 ms", "..., extrapolated, attitude live"):
        rtf = duration / wall[name]
        print(f"goal: >= {GOAL:g} for '{name}': {'met' if rtf >= GOAL else 'NOT met'} "
              f"({rtf:.2f})")


if __name__ == "__main__":
    main()
