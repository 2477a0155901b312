"""Walk quality of the NAO (issue 10): every scenario over carpet seeds, against the targets.

``python -m smclab.experiments.nao_walk [--controller pd] [--seeds 0 1 2 3 4] [--out DIR]``
runs each scenario on each carpet seed, writes ``walk_quality.json`` and prints the Markdown
table that the NAO report section carries. Measures: :mod:`smclab.analysis.walk_quality`.

What limits the targets that do not hold (diagnosed on ``straight``, carpet seed 0, stock PD):

- ZMP within 20 mm RMS. The plan is not the limit (its multibody ZMP is 1.4 mm RMS from the
  reference after the Kajita correction), nor is the CoM's path: it stays within 1-2 mm of
  the plan. A 25 mm ZMP error is 0.9 m/s^2 of CoM acceleration, about 1 mm of CoM motion
  within 40 ms: the error is fast, mm-sized motion at the contact events. Folded over the
  step cycle (straight, carpet seed 0, stock PD, before the swing-foot levelling), 9 mm (x)
  and 17 mm (y) RMS of it repeats every step and 6 and 11 mm does not. What repeats: at each
  lift-off the trailing foot leaves the ground 20-40 ms late, still loaded (the ZMP 14-26 mm
  short of the new stance sole just before), and its release throws the CoP about 33 mm out
  to the stance sole's outer edge for 40-60 ms (30 % of the samples in the first 80 ms of
  single support miss the CoP target); at each touch-down the foot lands 10-30 ms early,
  heel first (15 mrad toe-up: the swing ankle pitch lags its 1.4 rad/s by ``Kd v / Kp`` with
  ``Kp`` 100, and the knee's planned peak, 6.24 rad/s, is 97 % of its 6.40 rad/s limit) and
  rolled with the torso (5.3 mrad SD, now levelled: ``k_level``), and the impact rocks the
  body onto the old stance sole's outer edge (+37 mm) for 30-50 ms; in between, the lateral
  CoM sways 1.5-2.5 mm less than planned, which at the sway's 1 Hz puts the ZMP 5-8 mm
  inwards in single support. Measured by
  taking one cause away at a time (seed 0, straight / right, from 22.2 / 26.5 mm): a flat
  floor instead of the carpet, 18.2 / 18.5 mm; the engine's feedback and the command at
  1 ms instead of the NAO's 10 ms cycle, 18.7 / 20.5 mm; a slower landing
  (``swing_land`` 0.5), 21.0 / 24.9 mm, but the slower foot meets a tall tile earlier and
  the CoP share inside the sole drops 1-2 points (below 90 % in 6 of the 15 runs, with
  the levelling and the 80 ms ramp; 2 without the slower landing), so it is not the
  default. Tried and rejected by measurement: a CoM
  position gain (``k_com`` 0.5: worse on ``right`` and ``kicks``); a lead of the joint
  references on the servo's lag (25 ms, or ``Kd / Kp`` per joint on all joints or the swing
  leg: 0.6-4 mm worse); the servo's sag compensated with the measured torques (1-3 mm
  worse); a 1 ms plan with the feedback held at 10 ms (1-1.5 mm worse); d_ankle 0 or 0.1,
  d_hip 0.05, d_com 0.035 or 0.075 (worse), d_ankle 0.025 (1.3 mm better on ``right``, 0.7
  worse on ``straight``), k_ankle 1.5 (within 0.5 mm); double support
  0.10 or 0.20 s, a minimum-jerk transfer, the ZMP settled on the stance sole 30-50 ms before
  lift-off, hip height 0.175 m (all worse or within 0.5 mm); stiffer servos (``kp`` 600-1000,
  much worse); no ankle-roll feedback in double support (CoP worse).
- Kicks: the 1.0 N s ball impulse 0.36 m above the soles gives the 5.3 kg body about 1 rad/s
  of pitch rate (``I ~ m h^2 = 0.36 kg m^2``); with the CoP at the toe the largest restoring
  moment is about ``52 N x 0.075 m = 3.9 N m``, so even a rigid ankle strategy turns the body
  ``omega^2 I / (2 M) ~ 2.7 deg`` before it stops. The torso pitches 5-7 deg and the stance
  foot tips onto its toe; a capture step (not in this engine) would be needed.
- Heading: the engine puts the feet back on their planned footholds, which holds the heading
  in most runs; what is left is a slow yaw creep of the feet while both stand (``right``
  seed 3: 0.7 deg in the final second of standing, both feet turning together), and the
  ``right`` walk covers only 0.3 m, so 1 deg of yaw is already 3.3 deg/m.
"""

import argparse
import functools
from pathlib import Path

import numpy as np

from smclab.analysis.walk_quality import TARGETS, meets_targets, walk_quality
from smclab.diagrams import get_robot, run
from smclab.diagrams.io import write_json
from smclab.planning.nao.walk import plan_walk, reference_offset

__all__ = ["COLUMNS", "NOMINAL_TORQUE", "SEEDS", "quality_rows", "quality_table", "torque_use",
           "walk_quality_section"]

NAO = get_robot("nao")
#: Standing before the first lift-off is not walking (s).
T_START = 1.0
#: The carpet seeds of the table.
SEEDS = (0, 1, 2, 3, 4)
#: The motors' nominal (continuous) torque at the joint, N m (nao_v5.md "Motors": 2.47 N m at
#: reduction 201.3, 1.61 N m at 130.85).
NOMINAL_TORQUE = {"HipYawPitch": 2.47, "HipRoll": 2.47, "AnkleRoll": 2.47, "HipPitch": 1.61,
                  "KneePitch": 1.61, "AnklePitch": 1.61}
#: Table columns: (measure, header, scale, format).
COLUMNS = (
    ("zmp_rms", "ZMP RMS from plan (mm)", 1e3, "{:.1f}"),
    ("cop_inside_share", "CoP >= 1 cm inside sole (% of SS)", 100.0, "{:.1f}"),
    ("stance_tilt_p95", "stance tilt p95 (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_roll_max", "max abs torso roll (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_pitch_max", "max abs torso pitch (deg)", np.degrees(1.0), "{:.2f}"),
    ("heading_drift_per_metre", "heading drift (deg/m)", np.degrees(1.0), "{:.2f}"),
    ("clearance_min", "min mid-swing clearance (mm)", 1e3, "{:.1f}"),
    ("scuff_share", "scuffing (% of swing)", 100.0, "{:.1f}"),
    ("steps", "steps (touchdowns)", 1.0, "{:.0f}"),
)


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


def quality_rows(controller="pd", seeds=SEEDS, scenarios=None, duration=None, progress=None,
                 results=None, gains=None, period=None):
    """Measures of every (scenario, seed) run: a list of dicts (plus ``scenario``, ``seed``,
    ``torque_rms_ratio``, ``torque_rms_joint``, ``saturated_share``).

    ``results`` maps ``(scenario, seed)`` to runs already made (reused, not run again);
    ``gains`` (overrides of the law's NAO defaults) and ``period`` (s) pick a law's variant.
    """
    results = {} if results is None else results
    rows = []
    for scenario in scenarios or NAO.scenarios:
        for seed in seeds:
            result = results.get((scenario, seed))
            if result is None:
                result = run("nao", controller, gains, scenario=scenario, seed=seed,
                             duration=duration, progress=progress, period=period)
            measures = walk_quality(result, T_START)
            ratio, joint, saturated = torque_use(result)
            measures.update(scenario=scenario, seed=int(seed), torque_rms_ratio=ratio,
                            torque_rms_joint=joint, saturated_share=saturated)
            rows.append(measures)
    return rows


def _cell(value, scale, fmt):
    if value is None or not np.isfinite(value):
        return "-"
    return fmt.format(value * scale)


def quality_table(rows):
    """Markdown lines: one row per run, a median row per scenario, and the targets' count."""
    header = ["scenario", "seed", "fell"] + [c[1] for c in COLUMNS] + ["worst RMS torque / "
                                                                       "nominal"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    met = {name: 0 for name in ["no_fall", *TARGETS]}
    for scenario in dict.fromkeys(r["scenario"] for r in rows):
        group = [r for r in rows if r["scenario"] == scenario]
        for r in group:
            fell = f"at {r['fall_time']:.2f} s" if r["fell"] else "no"
            cells = [_cell(r.get(c[0]), c[2], c[3]) for c in COLUMNS]
            lines.append(f"| {scenario} | {r['seed']} | {fell} | " + " | ".join(cells)
                         + f" | {r['torque_rms_ratio']:.2f} ({r['torque_rms_joint']}) |")
            for name, ok in meets_targets(r).items():
                met[name] += int(ok)
        medians = [_cell(float(np.nanmedian([np.nan if r.get(c[0]) is None else r[c[0]]
                                             for r in group])), c[2], c[3]) for c in COLUMNS]
        falls = sum(r["fell"] for r in group)
        lines.append(f"| **{scenario}, median** | {len(group)} seeds | {falls} fell | "
                     + " | ".join(medians) + f" | {max(r['torque_rms_ratio'] for r in group):.2f}"
                     " (worst) |")
    count = len(rows)
    lines += ["", "Runs meeting each target (of " + f"{count}): " + ", ".join(
        f"{name} {n}" for name, n in met.items()) + "."]
    return lines


def _median(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None and np.isfinite(r[key])]
    return float(np.median(values)) if values else float("nan")


def walk_quality_section(controller="pd", seeds=SEEDS, duration=None, results=None,
                         progress=None, gains=None, period=None, rows=None):
    """The report's walk-quality lines (Markdown): the table and what limits each target.

    ``rows`` (from :func:`quality_rows`) are measured here when not given."""
    if rows is None:
        rows = quality_rows(controller, seeds, None, duration, progress, results, gains, period)
    offsets = {s: reference_offset(plan_walk(s)) for s in NAO.scenarios}
    balance = NAO.options.balance
    worst = max(rows, key=lambda r: r["torque_rms_ratio"])
    return [
        f"### Walk quality ({controller}, carpet seeds {', '.join(map(str, seeds))})",
        "",
        "Targets (issue 10): no fall; ZMP within 20 mm RMS of the plan; CoP at least 1 cm inside "
        "the stance sole for 90 % of single support; stance-foot tilt under 2 deg (95th "
        "percentile); torso roll and pitch within 3 deg; heading drift under 3 deg/m; mid-swing "
        "clearance at least 10 mm; the ZMP reference on the sole's centre line. Measures: "
        "`smclab.analysis.walk_quality`, from 1 s on. The walking engine's feedback "
        f"(`planning/nao/balance.py`): ankles k = {balance.k_ankle:g} rad/rad, d = "
        f"{balance.d_ankle:g} rad/(rad/s) on the torso's attitude; torso shift d = "
        f"{balance.d_com:g} s on the CoM velocity error; footholds k = {balance.k_foot:g} (the "
        "share of each foot's measured offset from its plan that the next swing puts back); "
        f"swing ankles turned back by {balance.k_level:g} rad/rad of the torso's tilt (the "
        "swing foot lands level); every law runs behind it.",
        "",
        *quality_table(rows),
        "",
        "ZMP reference's largest distance from the stance sole's centre line (plan): "
        + ", ".join(f"{s} {1e3 * v:.2f} mm" for s, v in offsets.items()) + ".",
        "",
        f"ZMP error, medians over the runs: {1e3 * _median(rows, 'zmp_rms_single'):.1f} mm RMS "
        f"in single support, {1e3 * _median(rows, 'zmp_rms_double'):.1f} mm in double support. "
        "Torques: a joint may give its URDF effort limit (3.0-3.35 N m, Aldebaran's maximum "
        "torque, about twice the motors' nominal torque at the joint) for short peaks, and no "
        "more than its nominal torque as an RMS over the walk (the winding's thermal rating). "
        f"Worst RMS torque: {worst['torque_rms_ratio']:.2f} x nominal "
        f"({worst['torque_rms_joint']}, {worst['scenario']} seed {worst['seed']}); largest "
        f"share of samples at an effort limit: {100 * max(r['saturated_share'] for r in rows):.1f}"
        " %.",
    ]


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
    parser.add_argument("--out", type=Path, default=None)
    args = parser.parse_args(argv)
    gains = _gains(parser, args.gain)
    try:
        rows = quality_rows(args.controller, args.seeds, args.scenarios, args.duration,
                            gains=gains, period=args.period)
    except ValueError as error:  # an unknown law, scenario or gain, found at the first build
        parser.error(str(error).splitlines()[0])
    if args.scenarios:
        lines = quality_table(rows)
    else:
        lines = walk_quality_section(args.controller, args.seeds, rows=rows)
    if args.out is not None:
        args.out.mkdir(parents=True, exist_ok=True)
        write_json(args.out / "walk_quality.json", rows)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
