"""The NAO standing still: the CoP against the plan and the torso's roll rate, two engines.

``python -m smclab.experiments.nao_stand [--duration 4] [--seed 0] [--out DIR]`` runs the
``stand`` plan with the PD law twice: with the walking engine's defaults, whose stance legs share
the gyro terms, and with ``d_ankle`` doubled, which on two feet (both stance weights 1) is the
engine whose legs each take the whole gyro term. It saves ``stand_stillness.png`` (the CoP's y
and the planned ZMP's, the torso's roll rate, against time) and prints the stillness measures
(:func:`smclab.analysis.standing.stillness`) after ``T_START``.

With ``--start [--plan straight]`` it runs a walk's standing start instead, with the legs
lengthening at the walk's constant torso height (the default), keeping their length as they
tilt (``WalkParameters.keep_leg_length``), and keeping it with the weight shift slowed
(:func:`~smclab.planning.nao.standing_start.still_start`), and saves ``start_stillness.png``
(:func:`start_figure`) with the start window's measures
(:func:`smclab.analysis.standing.standing_measures`).
"""

import argparse
import dataclasses
from pathlib import Path

import numpy as np

from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.standing import STILLNESS_TARGETS, standing_measures, stillness
from smclab.diagrams import get_robot, run
from smclab.planning.nao.standing_start import still_start

__all__ = ["START_VARIANTS", "STILL_START", "T_START", "stand_figure", "stand_runs", "start_figure",
           "start_runs"]

#: The stillness window starts here (s): the servo settling on the carpet comes first.
T_START = 0.2


def stand_runs(duration=4.0, seed=0):
    """``{label: RunResult}`` of the ``stand`` plan: the engine's defaults, and the gyro terms
    taken whole by each leg (``d_ankle`` doubled)."""
    balance = get_robot("nao").options.balance
    whole = dataclasses.replace(balance, d_ankle=2 * balance.d_ankle, d_hip=2 * balance.d_hip)
    variants = {"gyro terms taken whole by each leg": {"balance": whole},
                "gyro terms shared by the stance legs": {}}
    return {label: run("nao", "pd", scenario="stand", duration=duration, seed=seed,
                       options=options, progress=False)
            for label, options in variants.items()}


def stand_figure(runs, path):
    """CoP y with the planned ZMP's y (top) and the torso's roll rate (bottom), per run."""
    fig, (top, bottom) = subplots(2, 1, figsize=(8, 6), sharex=True)
    for k, (label, result) in enumerate(runs.items()):
        top.plot(result.time, result.cop[:, 1], f"C{k}-", lw=0.8, label=f"CoP ({label})")
        bottom.plot(result.time, result.plant_v[:, 0], f"C{k}-", lw=0.8, label=label)
    first = next(iter(runs.values()))
    top.plot(first.time, first.zmp_desired[:, 1], "k--", lw=1.0, label="ZMP reference (plan)")
    top.set_ylabel("y (m)")
    top.legend(fontsize=8)
    top.set_title("nao/stand: on two feet, each leg taking the whole gyro term doubles the "
                  "gyro loop's gain:\na limit cycle at the 10 ms cycle's Nyquist frequency; "
                  "against the stance legs sharing it", fontsize=9)
    bottom.set_ylabel("torso roll rate (rad/s)")
    bottom.set_xlabel("time (s)")
    bottom.legend(fontsize=8)
    fig.tight_layout()
    return save_figure(fig, path)


#: The standing start's two plans of the study's runs: label -> ``WalkParameters.keep_leg_length``.
START_VARIANTS = {"legs lengthen (torso at the walk's height)": False,
                  "legs keep their length (torso lowers)": True}
#: The label of the still start (:func:`~smclab.planning.nao.standing_start.still_start`).
STILL_START = "legs keep their length, the shift slowed (still_start)"


def start_runs(plan="straight", seed=0, still=True):
    """``{label: (RunResult, RunResult logged every 1 ms)}`` of the PD's standing start of
    ``plan`` up to just after the first lift-off, for each of :data:`START_VARIANTS` and, with
    ``still``, :data:`STILL_START`."""
    walk = get_robot("nao").options.walk
    variants = {label: dataclasses.replace(walk, keep_leg_length=keep)
                for label, keep in START_VARIANTS.items()}
    if still:
        variants[STILL_START] = still_start(walk)
    out = {}
    for label, params in variants.items():
        duration = params.timing.initial + 0.05
        out[label] = tuple(run("nao", "pd", scenario=plan, duration=duration, seed=seed,
                               options={"walk": params}, progress=False, log_period=period)
                           for period in (None, 1e-3))
    return out


def start_figure(runs, path, zoom=(0.70, 0.76)):
    """The standing start (:func:`start_runs`): the torso's angular rate on the 10 ms cycle
    against the target (top); the roll rate logged every 1 ms over ``zoom`` (s), with the
    cycle's samples marked (middle); the knee's and the hip roll's speeds (bottom)."""
    fig, (top, middle, bottom) = subplots(3, 1, figsize=(8, 8))
    for k, (label, (cycle, fine)) in enumerate(runs.items()):
        rate = np.linalg.norm(cycle.plant_v[:, :3], axis=1)
        top.plot(cycle.time, rate, f"C{k}-", lw=0.9, label=label)
        near = (fine.time >= zoom[0]) & (fine.time <= zoom[1])
        middle.plot(fine.time[near], fine.plant_v[near, 0], f"C{k}-", lw=0.8)
        sampled = (cycle.time >= zoom[0]) & (cycle.time <= zoom[1])
        middle.plot(cycle.time[sampled], cycle.plant_v[sampled, 0], f"C{k}o", ms=4)
        speed = np.gradient(cycle.q, cycle.time, axis=0)
        for j, style in (("LKneePitch", "-"), ("LHipRoll", ":")):
            bottom.plot(cycle.time, speed[:, cycle.joint_names.index(j)], f"C{k}{style}", lw=0.9,
                        label=f"{j}, {label}")
    top.axhline(STILLNESS_TARGETS["rate_rms"], color="k", ls="--", lw=0.8,
                label="target (RMS over the window)")
    end = max(cycle.time[-1] for cycle, _ in runs.values())
    top.set(ylabel="torso rate (rad/s)", xlim=(0, end),
            title="standing start (PD): the torso's rate on the 10 ms cycle")
    top.legend(fontsize=7)
    middle.set(ylabel="torso roll rate (rad/s)", xlabel="time (s)",
               title="logged every 1 ms (lines) and on the 10 ms cycle (dots): each joint "
                     "command held 10 ms rocks the torso at 100 Hz", )
    middle.title.set_fontsize(8)
    bottom.set(ylabel="joint speed (rad/s)", xlabel="time (s)", xlim=(0, end))
    bottom.legend(fontsize=7)
    fig.tight_layout()
    return save_figure(fig, path)


def _start(args):
    runs = start_runs(args.plan, args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    print(start_figure(runs, args.out / "start_stillness.png"))
    for label, (result, _) in runs.items():
        w = standing_measures(result)["start"]
        print(f"{label}: {w['t0']:.2f}-{w['t1']:.2f} s, CoP deviation std x "
              f"{w['cop_std'][0] * 1e3:.2f} mm, y {w['cop_std'][1] * 1e3:.2f} mm; torso rate RMS "
              f"{w['rate_rms']:.4f} rad/s; alternating torques in "
              f"{100 * w['alternating_share']:.0f} % of cycles")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("results/nao-stand"))
    parser.add_argument("--start", action="store_true",
                        help="a walk's standing start, the legs keeping their length or not, "
                             "and the still start")
    parser.add_argument("--plan", default="straight", help="the walk of --start")
    args = parser.parse_args(argv)
    if args.start:
        return _start(args)
    runs = stand_runs(args.duration, args.seed)
    args.out.mkdir(parents=True, exist_ok=True)
    print(stand_figure(runs, args.out / "stand_stillness.png"))
    for label, result in runs.items():
        s = stillness(result, T_START, args.duration)
        print(f"{label}: CoP deviation std x {s.cop_std[0] * 1e3:.1f} mm, y "
              f"{s.cop_std[1] * 1e3:.1f} mm; torso rate RMS {s.rate_rms:.3f} rad/s; "
              f"alternating torques in {100 * s.alternating_share:.0f} % of cycles")


if __name__ == "__main__":
    main()
