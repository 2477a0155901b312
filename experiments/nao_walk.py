"""Walk quality of the NAO: every plan over carpet seeds, against the targets.

``python -m smclab.experiments.nao_walk [--controller pd] [--seeds 0 1 2 3 4] [--sensed DELAY]
[--observer YAML] [--options YAML] [--speeds] [--out DIR]`` runs each plan on each carpet seed
(``--sensed``: the engine on the NAO's sensors at that delay with its gains for it,
:func:`~smclab.diagrams.robots.nao_options.sensed_options`; ``--observer``: reading their
estimates, an ``Observer``'s fields over its defaults), writes ``walk_quality.json`` and
prints the Markdown table (:func:`smclab.experiments.report_nao.quality_table`); with
``--speeds``, the speed plans instead (:data:`SPEEDS`, each for :data:`SPEED_DURATION`), into
``speeds.json`` and the speed table (:func:`~smclab.experiments.report_nao.speed_table`). Measures:
:mod:`smclab.analysis.walk_quality`, plus the joint torques' use (:func:`torque_use`: the worst
RMS torque over the motors' nominal torque, and the share of samples at an effort limit). The
NAO study (``experiments/studies/nao.yaml``) measures its runs with the same functions.
"""

import argparse
import dataclasses
import functools
from pathlib import Path

import numpy as np

from smclab.analysis.walk import distance
from smclab.analysis.walk_quality import walk_quality
from smclab.diagrams import get_robot, run
from smclab.diagrams.io import write_json
from smclab.diagrams.robots.nao_options import sensed_options
from smclab.diagrams.robots.nao_sensor_options import Observer
from smclab.diagrams.typed_yaml import load_typed
from smclab.experiments.nao_speeds import turned_angle
from smclab.experiments.report_nao import quality_table, speed_table
from smclab.planning.nao.speed import SPEED_PLANS, planned_speed

__all__ = ["NOMINAL_TORQUE", "SEEDS", "SPEEDS", "SPEED_DURATION", "T_START", "quality_rows",
           "speed_measures", "speed_rows", "torque_use"]

NAO = get_robot("nao")
#: Standing before the first lift-off is not walking (s).
T_START = 1.0
#: The carpet seeds of the table.
SEEDS = (0, 1, 2, 3, 4)
#: The motors' nominal (continuous) torque at the joint, N m (2.47 N m at reduction 201.3,
#: 1.61 N m at 130.85).
NOMINAL_TORQUE = {"HipYawPitch": 2.47, "HipRoll": 2.47, "AnkleRoll": 2.47, "HipPitch": 1.61,
                  "KneePitch": 1.61, "AnklePitch": 1.61}
def _nominal(joint_names):
    return np.array([next(v for k, v in NOMINAL_TORQUE.items() if name.endswith(k))
                     for name in joint_names])


@functools.cache
def _effort_limits(joint_names):
    plant = NAO.kinematics_plant()
    return np.array([plant.GetJointActuatorByName(f"{name}_motor").effort_limit()
                     for name in joint_names])


def torque_use(result, t_start=T_START):
    """``(worst RMS / nominal, its joint, largest share of samples at the effort limit)``."""
    rows = result.time >= t_start
    rms = np.sqrt(np.mean(result.control[rows] ** 2, axis=0))
    ratio = rms / _nominal(result.joint_names)
    limits = _effort_limits(tuple(result.joint_names))
    saturated = np.mean(np.abs(result.control[rows]) >= limits - 1e-6, axis=0)
    worst = int(np.argmax(ratio))
    return float(ratio[worst]), result.joint_names[worst], float(saturated.max())


#: The speed plans (:data:`~smclab.planning.nao.speed.SPEED_PLANS`): their own table.
SPEEDS = tuple(SPEED_PLANS)
#: A speed run's duration (s): the standing start, 6 s of stepping and the standing end.
SPEED_DURATION = 8.0
#: The walking plans of the walk-quality table (``stand`` has no single support to measure;
#: ``speed`` walks at a command an option gives).
WALKS = tuple(p for p in NAO.scenarios if p not in ("stand", "speed", *SPEEDS))


def speed_measures(result, params=None):
    """Commanded, planned and achieved speed of a speed plan's run (m/s), over its stepping
    time (:func:`~smclab.planning.nao.speed.planned_speed`): the achieved one from the floating
    base's travel, forward for a forward plan, to the right for a sideways one. ``params``:
    the run's ``WalkParameters`` (default: the robot's)."""
    command = SPEED_PLANS[result.metadata["scenario"]]
    stepping, planned = planned_speed(command, NAO.options.walk if params is None else params)
    forward, right = distance(result)
    travel = right if command.sideways > 0 else forward
    if command.turn:  # deg and deg/s
        travel = turned_angle(result)
    return {"commanded_speed": command.turn or command.sideways or command.forward,
            "planned_speed": planned / stepping, "achieved_speed": travel / stepping,
            "travel": travel, "stepping_time": stepping}


def quality_rows(controller="pd", seeds=SEEDS, scenarios=None, duration=None, progress=None,
                 results=None, gains=None, period=None, options=None):
    """Measures of every (scenario, seed) run: a list of dicts (plus ``scenario``, ``seed``,
    ``torque_rms_ratio``, ``torque_rms_joint``, ``saturated_share``).

    ``results`` maps ``(scenario, seed)`` to runs already made (reused, not run again);
    ``gains`` (overrides of the law's NAO defaults) and ``period`` (s) pick a law's variant;
    ``options`` (a ``NaoOptions``) the robot's.
    """
    results = {} if results is None else results
    rows = []
    for scenario in scenarios or WALKS:
        for seed in seeds:
            result = results.get((scenario, seed))
            if result is None:
                result = run("nao", controller, gains, scenario=scenario, seed=seed,
                             duration=duration, progress=progress, period=period,
                             options=options)
            measures = walk_quality(result, T_START)
            ratio, joint, saturated = torque_use(result)
            measures.update(scenario=scenario, seed=int(seed), torque_rms_ratio=ratio,
                            torque_rms_joint=joint, saturated_share=saturated)
            rows.append(measures)
    return rows


def speed_rows(controller="pd", seeds=SEEDS, scenarios=SPEEDS, **kwargs):
    """:func:`quality_rows` of the speed plans, each with its :func:`speed_measures`
    (``kwargs``: :func:`quality_rows`'; ``duration`` defaults to :data:`SPEED_DURATION`)."""
    unknown = [s for s in scenarios if s not in SPEEDS]
    if unknown:
        raise ValueError(f"{unknown[0]!r} is not a speed plan; valid: {', '.join(SPEEDS)}")
    results = kwargs.pop("results", None)
    results = {} if results is None else results
    kwargs["duration"] = kwargs.get("duration") or SPEED_DURATION
    rows = []
    for scenario in scenarios:
        for seed in seeds:
            if (scenario, seed) not in results:
                results[(scenario, seed)] = run(
                    "nao", controller, kwargs.get("gains"), scenario=scenario, seed=seed,
                    duration=kwargs["duration"], progress=kwargs.get("progress"),
                    period=kwargs.get("period"), options=kwargs.get("options"))
            row = quality_rows(controller, [seed], [scenario], results=results)[0]
            walk = None if kwargs.get("options") is None else kwargs["options"].walk
            rows.append(dict(row, **speed_measures(results[(scenario, seed)], walk)))
    return rows


def _gains(parser, pairs):
    """``{name: float}`` from ``NAME=VALUE`` strings (exit 2 naming a malformed one)."""
    out = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        try:
            out[name] = float(value)
        except ValueError:
            sep = ""
        if not sep or not name:
            parser.error(f"--gain {pair!r} is not NAME=VALUE with a number")
    return out or None


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--controller", default="pd")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--scenarios", nargs="+", default=None)
    parser.add_argument("--duration", type=float, default=None)
    parser.add_argument("--gain", action="append", default=[], metavar="NAME=VALUE",
                        help="override a gain of the law's NAO default (repeatable)")
    parser.add_argument("--period", type=float, default=None, help="controller period (s)")
    parser.add_argument("--sensed", type=int, default=None, metavar="DELAY",
                        help="the engine on the NAO's sensors, DELAY cycles late, with its "
                             "gains for that delay (under --options)")
    parser.add_argument("--observer", default=None, metavar="YAML",
                        help="with --sensed: the engine reads the observer's estimates, "
                             "Observer fields over its defaults, e.g. '{}' (under --options)")
    parser.add_argument("--options", default=None, metavar="YAML",
                        help="NaoOptions fields over the defaults, e.g. '{fsr: {}, imu: {}}'")
    parser.add_argument("--speeds", action="store_true",
                        help="the speed plans and their speed table")
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    gains = _gains(parser, args.gain)
    try:
        base = None if args.sensed is None else sensed_options(args.sensed)
        if args.observer is not None:
            if base is None:
                parser.error("--observer estimates from the sensors: set --sensed")
            base = dataclasses.replace(base, observer=load_typed(Observer, args.observer))
        options = base if args.options is None else load_typed(
            NAO.options_class, args.options, defaults=base or NAO.options_class())
        if args.speeds:
            rows = speed_rows(args.controller, args.seeds, args.scenarios or SPEEDS,
                              duration=args.duration, gains=gains, period=args.period,
                              options=options)
        else:
            rows = quality_rows(args.controller, args.seeds, args.scenarios, args.duration,
                                gains=gains, period=args.period, options=options)
    except ValueError as error:  # an unknown law, scenario or gain, found at the first build
        parser.error(str(error).splitlines()[0])
    lines = speed_table(rows) if args.speeds else quality_table(rows)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        write_json(args.out / ("speeds.json" if args.speeds else "walk_quality.json"), rows)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
