"""Implicit against explicit sliding modes on the arm: the ``implicit`` study's measure,
summary and section.

The study (``experiments/studies/implicit.yaml``, measured by :func:`study_measures`) runs
each explicit law and its implicit twin on one scenario: sensors ``clean``, ``quantised``
(4096 counts, velocity by difference) or ``noisy`` (those encoders plus 0.1 rad/s velocity
noise), at a 1 ms and a 10 ms law period. :func:`implicit_rows` reduces its rows to one line
per run id (mean over the seeds); :func:`comparisons` pairs each explicit law with its
implicit twin; :func:`render_implicit` is the report section. ``python -m
smclab.experiments.implicit --out DIR`` runs the study and writes ``DIR/implicit.md``.
"""

import argparse
import sys
from pathlib import Path

import numpy as np

__all__ = ["SETTLING_TIME", "TARGET_RATIO", "TRACKING_SLACK", "TWINS", "comparisons",
           "implicit_rows", "main", "render_implicit", "study_measures"]

#: Seconds before the window the measures are read over (the bench arm's settling time; a
#: run shorter than twice this is read over its second half).
SETTLING_TIME = 2.0
#: The issue's target: the implicit law's total variation at least this many times lower.
TARGET_RATIO = 10.0
#: "Equal or better tracking": the implicit law's worst-joint RMS at most this share above
#: the explicit law's.
TRACKING_SLACK = 0.1

#: Each explicit law's implicit twin, in the order the verdicts are written.
TWINS = {"twisting": "twisting_implicit", "smc": "smc_implicit",
         "astsmc": "super_twisting_implicit"}
#: How the verdicts name a law.
_NAMES = {"twisting": "twisting", "smc": "smc", "astsmc": "super-twisting"}

_MEASURES = ("chattering", "chattering_power_share", "sign_changes_per_s")


def _split(run_id):
    """``(sensors, period, law, gains)`` of a run id ``SENSORS-PERIOD-LAW[-GAINS]``."""
    parts = run_id.split("-")
    if len(parts) not in (3, 4):
        raise ValueError(f"implicit study: run id {run_id!r} is not SENSORS-PERIOD-LAW[-GAINS]")
    return (*parts[:3], parts[3] if len(parts) == 4 else "defaults")


def study_measures(result):
    """Over ``t >= min(SETTLING_TIME, horizon / 2)``: ``start`` (s), every joint's RMS error
    ``rms`` (rad) and the three chattering measures of the control (total variation per
    second, power share above the arm's bandwidth, sign changes per second)."""
    from smclab.analysis.metrics import compute_metrics, result_bandwidth

    start = min(SETTLING_TIME, 0.5 * float(result.time[-1]))
    m = compute_metrics(result, start, result_bandwidth(result))
    return {"start": start, "rms": [float(v) for v in m["rms"].values()],
            **{name: m[name] for name in _MEASURES}}


def implicit_rows(rows):
    """One summary per run id, in the rows' order: ``sensors``, ``period``, ``law``,
    ``gains``, ``seeds`` (counted), ``failed`` (seeds that diverged or could not be built),
    ``rms`` (per joint, rad), ``rms_max`` and the three chattering measures, each the mean
    over the seeds that ran (``None`` where none did)."""
    groups = {}
    for row in rows:
        groups.setdefault(row["id"], []).append(row)
    out = []
    for run_id, group in groups.items():
        sensors, period, law, gains = _split(run_id)
        ok = [r["measures"] for r in group
              if r.get("measures") and not (r.get("diverged") or r.get("failure"))]
        line = {"id": run_id, "sensors": sensors, "period": period, "law": law,
                "gains": gains, "seeds": len(group), "failed": len(group) - len(ok)}
        if ok:
            rms = np.mean([w["rms"] for w in ok], axis=0)
            line.update(rms=rms.tolist(), rms_max=float(np.max(rms)),
                        **{m: float(np.mean([w[m] for w in ok])) for m in _MEASURES})
        else:
            line.update(rms=None, rms_max=None, **dict.fromkeys(_MEASURES))
        out.append(line)
    return out


def comparisons(summary):
    """Each explicit law beside its implicit twin (:data:`TWINS`) on the same sensors, period
    and gains label:
    ``{"sensors", "period", "law", "gains", "ratio"`` (explicit total variation over the
    implicit's), ``"rms_explicit", "rms_implicit"`` (worst joint), ``"tracks"`` (the implicit
    RMS within :data:`TRACKING_SLACK` of the explicit's or below) and ``"meets"`` (both that
    and ``ratio >= TARGET_RATIO``)``}``; a pair with a run missing or failed is left out."""
    lines = {(s["sensors"], s["period"], s["law"], s["gains"]): s for s in summary}
    out = []
    for (sensors, period, law, gains), explicit in lines.items():
        implicit = lines.get((sensors, period, TWINS.get(law), gains))
        if implicit is None or explicit["rms_max"] is None or implicit["rms_max"] is None:
            continue
        ratio = (np.inf if implicit["chattering"] == 0 else
                 explicit["chattering"] / implicit["chattering"])
        tracks = implicit["rms_max"] <= (1.0 + TRACKING_SLACK) * explicit["rms_max"]
        out.append({"sensors": sensors, "period": period, "law": law, "gains": gains,
                    "ratio": float(ratio), "rms_explicit": explicit["rms_max"],
                    "rms_implicit": implicit["rms_max"], "tracks": bool(tracks),
                    "meets": bool(tracks and ratio >= TARGET_RATIO)})
    return out


def _explicit_failures(summary):
    """``"SENSORS PERIOD LAW (GAINS)"`` of each explicit run that failed on every seed while
    its implicit twin ran."""
    lines = {(s["sensors"], s["period"], s["law"], s["gains"]): s for s in summary}
    out = []
    for (sensors, period, law, gains), explicit in lines.items():
        implicit = lines.get((sensors, period, TWINS.get(law), gains))
        if implicit is not None and explicit["rms_max"] is None and implicit["rms_max"] is not None:
            out.append(f"{sensors} {period} {law} ({gains})")
    return out


def _number(value, spec):
    return "-" if value is None else format(value, spec)


def _verdict(pairs, sensors, law):
    """The sentence on the issue's target for ``law`` with ``sensors``."""
    chosen = [p for p in pairs if p["sensors"] == sensors and p["law"] == law
              and p["gains"] != "paper"]
    name = _NAMES.get(law, law)
    if not chosen:
        return f"No {name} pair ran with {sensors} sensors."
    held = [p for p in chosen if p["meets"]]
    # A pair at other than the defaults names its gains label beside the period.
    where = {id(p): p["period"] if p["gains"] == "defaults" else f"{p['period']} ({p['gains']})"
             for p in chosen}
    parts = [f"{where[id(p)]}: explicit / implicit total variation {p['ratio']:.1f}, worst-joint "
             f"RMS {p['rms_implicit']:.4f} against {p['rms_explicit']:.4f} rad" for p in chosen]
    if len(held) == len(chosen):
        head = f"With {sensors} sensors the implicit {name} meets the target at every period"
    elif held:
        head = (f"With {sensors} sensors the implicit {name} meets the target only at "
                f"{', '.join(where[id(p)] for p in held)}")
    else:
        head = f"With {sensors} sensors the implicit {name} misses the target at every period"
    return f"{head} ({'; '.join(parts)})."


def render_implicit(rows, links=None):
    """The report section of the ``implicit`` study from its rows (``links`` unused)."""
    summary = implicit_rows(rows)
    pairs = comparisons(summary)
    lines = ["## implicit: implicit against explicit sliding modes on the arm", "",
             "Each explicit law beside its implicit twin (the set-valued sign solved at the next "
             "tick) on the 3-DOF arm tracking the paper's reference under its disturbance, 5 s, "
             f"measured over t >= {SETTLING_TIME:g} s (a quick run: its second half), mean "
             "over the noise seeds. Sensors: "
             "`clean` (exact state), `quantised` (4096 counts per turn, velocity by difference "
             "of the counts), `noisy` (those plus 0.1 rad/s Gaussian velocity noise). Twisting "
             "at `load` gains (c1 = 3 G, c2 = 1.5 G, G a joint's largest gravity torque) or "
             "the `paper`'s; SMC at the arm's defaults; super-twisting as the adaptive `astsmc` "
             "at the arm's defaults (`defaults`) and with its gain fixed at A = 20, "
             "beta / 2 = 40 (`a20`), beside `super_twisting_implicit` at its defaults, "
             "k1 = 20, k2 = 40. Target: total variation at least "
             f"{TARGET_RATIO:g}x lower at a worst-joint RMS no more than "
             f"{TRACKING_SLACK:.0%} above the explicit law's.", "",
             "| sensors | period | law | gains | seeds (failed) | RMS per joint (rad) | "
             "TV (N m/s) | power share | sign changes/s |",
             "|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        rms = "-" if s["rms"] is None else ", ".join(f"{v:.4f}" for v in s["rms"])
        lines.append(f"| {s['sensors']} | {s['period']} | {s['law']} | {s['gains']} | "
                     f"{s['seeds']} ({s['failed']}) | {rms} | "
                     f"{_number(s['chattering'], '.0f')} | "
                     f"{_number(s['chattering_power_share'], '.3f')} | "
                     f"{_number(s['sign_changes_per_s'], '.0f')} |")
    lines += ["", "| sensors | period | law | gains | TV ratio (explicit / implicit) | "
              "worst RMS explicit | worst RMS implicit | target |",
              "|---|---|---|---|---|---|---|---|"]
    for p in pairs:
        lines.append(f"| {p['sensors']} | {p['period']} | {p['law']} | {p['gains']} | "
                     f"{p['ratio']:.1f} | {p['rms_explicit']:.4f} | {p['rms_implicit']:.4f} | "
                     f"{'met' if p['meets'] else 'missed'} |")
    sensors = list(dict.fromkeys(s["sensors"] for s in summary))
    lines.append("")
    lines += [_verdict(pairs, name, law) for name in sensors for law in TWINS]
    lost = _explicit_failures(summary)
    if lost:
        lines += ["", "Left out of the pairs, the explicit law failed (diverged or could not be "
                  f"built) on every seed where its implicit twin ran: {', '.join(lost)}."]
    noisy = [p for p in pairs if p["sensors"] != "clean" and not p["meets"]]
    clean = [p for p in pairs if p["sensors"] == "clean" and p["meets"]]
    if noisy and clean:
        lines += ["", "The implicit laws remove the chattering the sampling makes (the clean "
                  "rows), not the chattering the sensor makes: solved exactly, each is a "
                  "linear law of gain m / h (SMC, super-twisting) or m / h^2 and m / h "
                  "(twisting) inside its set-valued region, so a velocity read to a quantum of "
                  "2 pi / 4096 per tick "
                  "(1.5 rad/s at 1 ms) moves the torque across the region from tick to tick."]
    return "\n".join(lines)


def main(argv=None):
    """``python -m smclab.experiments.implicit [--out DIR] [--quick] [--workers N]``: run the
    study into ``DIR`` and write ``DIR/implicit.md``; bad input exits 2 with one line."""
    from smclab.diagrams.io import write_text
    from smclab.experiments.study import read_rows, run_study

    parser = argparse.ArgumentParser(prog="python -m smclab.experiments.implicit",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="results", help="results folder (default results)")
    parser.add_argument("--quick", action="store_true", help="the quick tier: short runs")
    parser.add_argument("--workers", type=int, default=1, help="worker processes (default 1)")
    args = parser.parse_args(argv)
    if args.workers < 1:
        print(f"error: --workers must be >= 1, got {args.workers}", file=sys.stderr)
        return 2
    try:
        path = run_study("implicit", args.out, quick=args.quick,
                         workers=None if args.workers == 1 else args.workers)
    except ValueError as error:
        print(f"error: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    text = render_implicit(read_rows(path)["rows"])
    write_text(Path(args.out) / "implicit.md", text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
