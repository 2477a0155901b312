"""The NAO standing still: the CoP against the plan and the torso's roll rate, two engines.

``python -m smclab.experiments.nao_stand [--duration 4] [--seed 0] [--out DIR]`` runs the
``stand`` plan with the PD law twice: with the walking engine's defaults, whose stance legs share
the gyro terms, and with ``d_ankle`` doubled, which on two feet (both stance weights 1) is the
engine whose legs each take the whole gyro term. It saves ``stand_stillness.png`` (the CoP's y
and the planned ZMP's, the torso's roll rate, against time) and prints the stillness measures
(:func:`smclab.analysis.standing.stillness`) after ``T_START``.
"""

import argparse
import dataclasses
from pathlib import Path

from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.standing import stillness
from smclab.diagrams import get_robot, run

__all__ = ["T_START", "stand_figure", "stand_runs"]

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


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--duration", type=float, default=4.0)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, default=Path("results/nao-stand"))
    args = parser.parse_args(argv)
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
