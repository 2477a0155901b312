"""The exo paper's comparison (its section 4): boundary-layer SMC vs adaptive
super-twisting, under disturbances of 0-30 % with the controllers' model 20 % heavier.

It runs on the flat-footed, crouched gait by default; ``gait="huang"`` is the gait of the
paper's Fig. 1 (the exo's ``huang`` scenario: heel strike, toe-off, a hip that rises and falls).
As the paper compares them, the laws can walk with their tuned gains and trunk pitch (``tuned``,
``--tuned FILE``: a ``smclab tune exo`` result or a tuned set such as ``exo_tuned_huang.json``).

Measures per law and disturbance level: the RMS tracking error over the six joints, the
chattering index, the minimum margin of the measured ZMP to the measured support polygon, and
whether (when) it fell. Figures like the paper's: control signals (Fig. 2), the ZMP against
the support polygon (Fig. 3), the RMS error against the disturbance (Fig. 4).
"""

import json
import sys

import numpy as np

from smclab.analysis.metrics import chattering_index
from smclab.analysis.plots import save_figure, subplots
from smclab.analysis.walk import support_extent, zmp_margin
from smclab.diagrams import SimulationDiverged, run
from smclab.diagrams.robots.exo import ExoOptions
from smclab.tuning.costs import default_torso, eq6_terms

__all__ = ["GAITS", "LAWS", "MODEL_MASS_ERROR", "compare", "comparison_markdown", "overall_rms"]

#: The laws compared: the paper's two, and the nominal-model PD baseline.
LAWS = ("smc", "astsmc", "pd")
#: The controllers' model error in the comparison: every segment 20 % heavier than the plant.
MODEL_MASS_ERROR = 0.2
LABELS = {"smc": "SMC (boundary layer)", "astsmc": "ASTSMC", "pd": "PD + model"}
#: The gaits: name -> the exo's scenario. The first, the default, is the flat-footed gait;
#: ``huang`` is the gait of the paper's Fig. 1 (toe-off 0.1 rad).
GAITS = {"flat": None, "huang": "huang"}


def overall_rms(result):
    """RMS of the tracking error over every sample and the six joints (rad)."""
    return float(np.sqrt(np.mean(result.error ** 2)))


def compare(out_dir, *, duration=10.0, levels=(0.0, 10.0, 20.0, 30.0), laws=LAWS,
            model_mass_error=MODEL_MASS_ERROR, seed=0, gait="flat", tuned=None, progress=None):
    """Walk every law at every level on ``gait`` (a key of :data:`GAITS`); return
    ``(rows, runs)``.

    ``tuned`` maps a law to its :class:`~smclab.experiments.exo_tuned.TunedLaw`: that law
    walks with the tuned gains and trunk pitch reference (it must have been tuned on
    ``gait``), the others with the exo's defaults. ``rows`` is a list of dicts (law, tuned,
    level, rms, rms per joint, chattering, zmp_margin_min, peak torque, eq6, fell, fall_time,
    diverged: a diverged run counts as a fall at the time it diverged); ``runs`` maps ``(law,
    level)`` to the ``RunResult`` of the lowest and highest levels (for the figures). Each run
    is saved as ``out_dir/LAW_dLEVEL/run.npz``.
    """
    if gait not in GAITS:
        raise ValueError(f"gait must be one of {', '.join(GAITS)}, got {gait!r}")
    tuned = {} if tuned is None else tuned
    for law, entry in tuned.items():
        if entry.scenario != GAITS[gait]:
            raise ValueError(f"--tuned {entry.source}: {law} was tuned on the "
                             f"{entry.scenario or 'flat'} gait, the comparison walks {gait}")
    rows, runs = [], {}
    for law in laws:
        torso, gains = ((tuned[law].torso, tuned[law].gains) if law in tuned
                        else (default_torso(), None))
        options = ExoOptions(torso=torso)
        for level in levels:
            try:
                result = run("exo", law, gains, options=options, duration=duration,
                             disturbance=level,
                             seed=seed, scenario=GAITS[gait],
                             model_mass_error=model_mass_error, progress=progress)
                diverged = None
            except SimulationDiverged as error:  # counted as a fall, at the divergence
                result, diverged = error.result, float(error.time)
            folder = out_dir / f"{law}_d{level:g}"
            folder.mkdir(parents=True, exist_ok=True)
            result.save(folder / "run.npz")
            margin = zmp_margin(result, every=10)
            finite = margin[np.isfinite(margin)]
            eq6 = eq6_terms(result, torso, duration)
            rows.append({
                "law": law, "tuned": law in tuned, "level": level, "rms": overall_rms(result),
                "rms_joints": dict(zip(result.joint_names,
                                       np.sqrt(np.mean(result.error ** 2, axis=0)).tolist())),
                "chattering": chattering_index(result),
                "zmp_margin_min": float(finite.min()) if finite.size else float("nan"),
                "peak_torque": float(np.abs(result.control).max()),
                "eq6": eq6["cost"], "eq6_skipped": eq6["zmp_skipped"],
                "fell": bool(result.fell) or diverged is not None,
                "fall_time": float(result.fall_time) if diverged is None else diverged,
                "diverged": diverged is not None,
                "walked": float(result.time[-1])})
            if level in (min(levels), max(levels)):
                runs[(law, level)] = result
    return rows, runs


def plot_controls(runs, level, path):
    """Fig. 2: each joint's torque under both sliding-mode laws at ``level`` %."""
    fig, axes = subplots(3, 2, figsize=(10, 7), sharex=True)
    for law in ("smc", "astsmc"):
        result = runs.get((law, level))
        if result is None:
            continue
        for j, ax in enumerate(axes.T.ravel()):
            ax.plot(result.time, result.control[:, j], lw=0.6, label=LABELS[law])
            ax.set_title(result.joint_names[j], fontsize="small")
    for ax in axes.ravel():
        ax.grid(True, alpha=0.3)
        ax.set_ylabel("N m")
    axes[0, 0].legend(fontsize="small")
    fig.suptitle(f"exo: control signals at {level:g} % disturbance, model 20 % heavier")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_zmp(runs, level, path):
    """Fig. 3: the measured ZMP (x) of both laws against the measured support interval."""
    fig, axes = subplots(2, 1, figsize=(9, 6), sharex=True)
    for ax, law in zip(axes, ("smc", "astsmc")):
        result = runs.get((law, level))
        if result is None:
            continue
        rows, low, high = support_extent(result, every=5)
        t = result.time[rows]
        ax.fill_between(t, low, high, color="0.85", label="support polygon (contacts)")
        ax.plot(t, result.zmp[rows, 0], "C3-", lw=0.8, label="ZMP (multibody)")
        ax.plot(t, result.zmp_desired[rows, 0], "k--", lw=0.6, label="ZMP desired (plan)")
        ax.set_title(f"{LABELS[law]}, {level:g} % disturbance", fontsize="small")
        ax.set_ylabel("x (m)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small", loc="upper left")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    return save_figure(fig, path)


def plot_rms(rows, path):
    """Fig. 4: RMS tracking error against the disturbance level, per law (x: fell)."""
    fig, ax = subplots(figsize=(6.4, 4))
    for i, law in enumerate(dict.fromkeys(r["law"] for r in rows)):
        mine = [r for r in rows if r["law"] == law]
        levels = [r["level"] for r in mine]
        ax.plot(levels, [r["rms"] for r in mine], f"C{i}o-", label=LABELS[law])
        fell = [r for r in mine if r["fell"]]
        ax.plot([r["level"] for r in fell], [r["rms"] for r in fell], f"C{i}x", ms=12)
    ax.set_xlabel("disturbance (% of peak nominal torque)")
    ax.set_ylabel("RMS tracking error (rad)")
    ax.set_title("exo: RMS error vs disturbance (x: fell), model 20 % heavier")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return save_figure(fig, path)


def comparison_markdown(rows, *, duration, model_mass_error=MODEL_MASS_ERROR, gait="flat"):
    """The comparison's heading, table (one line per row of :func:`compare`'s shape) and
    notes, as Markdown lines."""
    shape = ("Huang gait (heel strike, toe-off)" if gait == "huang"
             else "flat-footed gait")
    lines = [
        f"### SMC vs ASTSMC (exo paper section 4), {shape}, {duration:g} s walks, controller "
        f"model {100 * model_mass_error:g} % heavier than the plant",
        "",
        "| law | disturbance | RMS error (rad) | chattering (N m/s) | min ZMP margin (mm) | "
        "peak torque (N m) | eq. 6 (ZMP samples skipped) | fell |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        fell = f"at {r['fall_time']:.2f} s" if r["fell"] else "no"
        fell += " (diverged)" if r.get("diverged") else ""
        law = f"{r['law']} (tuned)" if r.get("tuned") else r["law"]
        skipped = f" ({r['eq6_skipped']})" if r.get("eq6_skipped") is not None else ""
        lines.append(f"| {law} | {r['level']:g} % | {r['rms']:.4f} | "
                     f"{r['chattering']:.0f} | {1e3 * r['zmp_margin_min']:.1f} | "
                     f"{r['peak_torque']:.0f} | {r['eq6']:.4f}{skipped} | {fell} |")
    lines += ["", "RMS over every sample and the six joints; chattering is the control's "
              "total variation per second summed over joints; the margin is the signed "
              "distance of the measured ZMP to the hull of the soles in contact (negative: "
              "outside), subsampled every 10 ms; eq. 6 is the tuning's cost over the walk "
              "(a fall adds 1 per second not walked), with the samples whose ZMP it skipped "
              "(undefined, or under 5 % of body weight of normal force). A fallen run's "
              "numbers cover the time it walked. \"(tuned)\": the law's gains and trunk "
              "pitch from its Harmony Search on this gait (eq. 6), the others at the exo's "
              "defaults.", ""]
    return lines


def _levels(text):
    """``--levels 0,30`` as a tuple of percentages (``ValueError`` naming the option)."""
    try:
        levels = tuple(float(x) for x in text.split(","))
    except ValueError:
        raise ValueError(f"--levels expects PERCENT,PERCENT, got {text!r}") from None
    if not all(np.isfinite(x) and x >= 0 for x in levels):
        raise ValueError(f"--levels must be finite and >= 0, got {text!r}")
    return levels


def main(argv=None):
    """``python -m smclab.experiments.exo_compare [--gait flat|huang] [--tuned FILE] --out
    DIR``: the table (``DIR/table.md``) and Figs. 2-4 of one gait; returns the exit status.

    ``--tuned`` (repeatable) reads tuned laws from a ``smclab tune exo`` ``result.json`` or a
    tuned set (``experiments/exo_tuned_huang.json`` for the Huang gait); bad input exits 2
    with one line.
    """
    import argparse
    import pathlib

    from smclab.experiments.exo_tuned import load_tuned

    parser = argparse.ArgumentParser(prog="python -m smclab.experiments.exo_compare",
                                     description=main.__doc__)
    parser.error = lambda message: sys.exit(_usage_error(parser.prog, message))
    parser.add_argument("--gait", choices=tuple(GAITS), default="flat")
    parser.add_argument("--duration", type=float, default=10.0)
    parser.add_argument("--levels", default="0,10,20,30", help="disturbance levels (%%)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--laws", default=",".join(LAWS), help="laws to walk (default: all)")
    parser.add_argument("--tuned", type=pathlib.Path, action="append", default=[],
                        metavar="FILE", help="tuned laws (result.json or a tuned set)")
    parser.add_argument("--out", type=pathlib.Path, required=True)
    args = parser.parse_args(argv)
    try:
        if not (np.isfinite(args.duration) and args.duration > 0):
            raise ValueError(f"--duration must be > 0, got {args.duration!r}")
        if args.seed < 0:
            raise ValueError(f"--seed must be >= 0, got {args.seed}")
        levels = _levels(args.levels)
        laws = tuple(args.laws.split(","))
        unknown = [law for law in laws if law not in LAWS]
        if unknown:
            raise ValueError(f"--laws: unknown {', '.join(unknown)}; valid: {', '.join(LAWS)}")
        tuned = {}
        for path in args.tuned:
            tuned.update(load_tuned(path))
        args.out.mkdir(parents=True, exist_ok=True)
        rows, runs = compare(args.out, duration=args.duration, levels=levels, laws=laws,
                             gait=args.gait, seed=args.seed, tuned=tuned, progress=False)
    except (ValueError, OSError) as error:
        return _usage_error(parser.prog, error)
    top = max(levels)
    plot_controls(runs, top, args.out / f"controls_d{top:g}.png")
    plot_zmp(runs, top, args.out / f"zmp_d{top:g}.png")
    plot_rms(rows, args.out / "rms.png")
    text = "\n".join(comparison_markdown(rows, duration=args.duration, gait=args.gait))
    (args.out / "table.md").write_text(text + "\n")
    (args.out / "rows.json").write_text(json.dumps(rows, indent=1) + "\n")
    print(text)
    return 0


def _usage_error(prog, message):
    """Print ``message`` as one line on stderr; return the exit status, 2."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    raise SystemExit(main())
