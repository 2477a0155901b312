"""The exo section of ``report.md``, rendered from the exo study's rows.

The rows are those of ``experiments/studies/exo.yaml``: the nominal-model PD walk at each
disturbance level (ids ``pd-dLEVEL``), then the SMC vs ASTSMC (vs PD) comparison on the flat
gait (``flat-LAW-dLEVEL``) and on the Huang gait with the tuned set (``huang-LAW-dLEVEL``).
The tables print the rows' numbers; the sentences that compare the laws (lower RMS error,
falls) are conditions evaluated on them (:func:`comparison_verdict`). PD under the heavier
model is in the full tier: without its rows the comparison says which command runs it.
"""

from smclab.experiments import exo_compare
from smclab.experiments.exo import FIGURES, comparison_rows, row_level

__all__ = ["comparison_verdict", "render_exo"]

def _pd_row(row):
    """One line of the PD table (a run without measures says why)."""
    level = row_level(row)
    m = row["measures"]
    if m is None:
        reason = row.get("failure") or "no measures"
        return f"| {level:g} % | | failed: {reason} | | | | | | | |"
    w, diverged = m["walk"], row.get("diverged")
    if diverged is not None:
        fell = f"diverged at t = {float(diverged['time']):.2f} s"
    else:
        fell = f"fell at t = {m['fall_time']:.2f} s" if m["fell"] else "no"
    return (f"| {level:g} % | {m['duration']:g} | {w['distance']:.3f} | {w['steps']} | {fell} | "
            f"{1e3 * w['zmp_cop_gap_mean']:.3f} | {1e3 * w['zmp_cop_gap_p95']:.3f} | "
            f"{w['flat_samples']} | {w['mrse']:.4f} | {w['chattering']:.0f} |")


def _pd_section(rows, links):
    """The PD walk's heading, setup, table, fixed notes and figures."""
    pd = [r for r in rows if r["id"].startswith("pd-")]
    first = next((r for r in pd if r["measures"] is not None), None)
    lines = ["## exo: the 7-link exoskeleton walker, nominal model + PD (seed 000)", ""]
    if first is not None:
        m = first["measures"]
        g = m["gait"]
        lines += [
            "`exo7.urdf` (Winter's segments for M = 70 kg, H = 1.75 m plus exoskeleton frame "
            f"masses), Huang-style gait: step length {g['step_length']} m, step period "
            f"{g['step_period']} s (DS {g['double_support']} s), D1 = {g['hip_start']} m, "
            f"D2 = {g['hip_end']} m, clearance {g['clearance']} m, {g['steps']} steps "
            f"planned. Discrete plant (SAP, {m['plant_time_step'] * 1e3:g} ms), controller "
            f"{m['period'] * 1e3:g} ms: stance-constrained inverse dynamics feed-forward plus "
            "joint PD. Disturbances: seeded multi-sines, a percentage of each joint's peak "
            "nominal torque along the plan.", ""]
    lines += [
        "| disturbance | horizon (s) | distance (m) | steps | fell | ZMP-CoP gap mean (mm) | "
        "gap 95th pct (mm) | flat-foot samples | MRSE (rad) | chattering (N m/s) |",
        "|---|---|---|---|---|---|---|---|---|---|",
        *(_pd_row(r) for r in pd),
        "",
        "The ZMP is the multibody formula on the plant's state and generalized accelerations; "
        "the CoP comes from the plant's contact forces. The gap is the sagittal (x) distance "
        "over samples where a foot has heel and toe loaded (the planar model's lateral moments "
        "are taken by its planar joint, not the ground, so y is not comparable). Steps count "
        "touchdowns at least half a step ahead of the same foot's previous foothold.",
        ""]
    nominal = next((r for r in pd if r["folder"] and row_level(r) == 0), None)
    if nominal is not None:
        lines += [" ".join(f"![{kind}]({links.file(nominal, kind + '.png')})"
                           for kind in ("zmp", "tracking", "control")), ""]
    return lines


def comparison_verdict(rows):
    """What one gait's comparison rows (:func:`~smclab.experiments.exo.comparison_rows`)
    say, per level: ``{level: {"lowest": (law, rms) or None, "fell": [(law, time), ...]}}``.

    ``lowest`` is the law with the lowest RMS error among the runs at that level that did not
    fall (``None`` when every one fell).
    """
    out = {}
    for level in dict.fromkeys(r["level"] for r in rows):
        here = [r for r in rows if r["level"] == level]
        walked = [r for r in here if not r["fell"]]
        best = min(walked, key=lambda r: r["rms"]) if walked else None
        out[level] = {"lowest": (best["law"], best["rms"]) if best else None,
                      "fell": [(r["law"], r["fall_time"]) for r in here if r["fell"]]}
    return out


def _verdict_text(rows):
    """The comparison's conclusions as one paragraph (empty without rows)."""
    verdict = comparison_verdict(rows)
    if not verdict:
        return []
    parts = []
    for level, v in verdict.items():
        others = [r for r in rows if r["level"] == level and not r["fell"]]
        if v["lowest"] is None:
            parts.append(f"at {level:g} % every law fell")
            continue
        law, rms = v["lowest"]
        if len(others) > 1:
            runner = min((r for r in others if r["law"] != law), key=lambda r: r["rms"])
            text = (f"at {level:g} % {law} has the lowest RMS error ({rms:.4f} rad; next "
                    f"{runner['law']}, {runner['rms']:.4f})")
        else:
            text = f"at {level:g} % only {law} walks the horizon (RMS {rms:.4f} rad)"
        if v["fell"]:
            text += "; " + ", ".join(f"{f} fell at {t:.2f} s" for f, t in v["fell"])
        parts.append(text)
    falls = any(v["fell"] for v in verdict.values())
    tail = "" if falls else " No run fell."
    return ["**Who tracks best.** Among the runs that did not fall, " + "; ".join(parts)
            + "." + tail, ""]


def _comparison(rows, gait):
    """One gait's comparison table, fixed notes and verdict (empty without rows)."""
    mine = comparison_rows(rows, gait)
    if not mine:
        return []
    lines = exo_compare.comparison_markdown(
        mine, duration=mine[0]["duration"], model_mass_error=mine[0]["model_mass_error"],
        gait=gait)
    if not any(r["id"].startswith(f"{gait}-pd-") for r in rows):
        lines += ["PD under the heavier model is not in these results: run `smclab reproduce "
                  "--full` for it (the full tier).", ""]
    failed = [r for r in rows if r["id"].startswith(f"{gait}-") and r["measures"] is None]
    if failed:
        lines += ["Not run: " + ", ".join(
            f"{r['id']} ({r.get('failure') or 'no measures'})" for r in failed) + ".", ""]
    return lines + _verdict_text(mine)


def _figures(rows, links):
    """The Figs. 2-4 line, for the figures beside the report."""
    flat = comparison_rows(rows, "flat")
    if not flat:
        return []
    top = max(r["level"] for r in flat)
    titles = {"fig2": "Fig. 2 control signals", "fig3": "Fig. 3 ZMP", "fig4": "Fig. 4 RMS"}
    names = {key: name.format(level=top) for key, name in FIGURES.items()}
    found = [(key, name) for key, name in names.items() if (links.root / "exo" / name).exists()]
    return [" ".join(f"![{titles[key]}](exo/{name})" for key, name in found), ""] if found else []


def _tuning(links):
    """The tuning table: the ``smclab tune exo`` results beside the report and the tuned
    sets shipped with smclab."""
    from smclab.experiments.exo_tuned import HUANG_ROBUST, HUANG_SEEDS, HUANG_TUNED
    from smclab.experiments.tuned_tables import exo_seed_table_markdown, exo_tuned_table_markdown

    tuned = [*links.glob("tune-exo-*/result.json"), HUANG_TUNED, HUANG_ROBUST, HUANG_SEEDS]
    seeds = exo_seed_table_markdown(tuned)
    held_out = ["", "**Training and held-out seeds** of the searches scored over seeds "
                "(`--seeds K`: every candidate walked on the scenario seeds 0..K-1, its score "
                "their aggregate; the result then walked on the held-out seeds 100..; a walk "
                "that falls costs 1 per second not walked):", "", seeds] if seeds else []
    return [
        "**Tuning (eq. 6, Harmony Search over the law's gains and the torso's offset, "
        "amplitude and phase; model 20 % heavier).** From every `smclab tune exo` result "
        "in `tune-exo-*/` beside this report (the default budget, for each law: `smclab tune "
        "exo --controller smc|astsmc --optimizer hs --workers 2`; its first batch holds the "
        "defaults, so the tuned cost is never above theirs), then the searches shipped with "
        f"smclab on the Huang gait (`experiments/{HUANG_TUNED.name}` at 0 % disturbance, the "
        f"set the comparison above walks, `experiments/{HUANG_ROBUST.name}` scored at "
        f"30 % on seed 0, and `experiments/{HUANG_SEEDS.name}` scored at 30 % by the worst of "
        "seeds 0-2; each file names its command):", "", exo_tuned_table_markdown(tuned), *held_out]


def render_exo(rows, links):
    """The exo section from the exo study's rows (:class:`~smclab.experiments.report.Links`
    for the figures and the tuning results beside the report)."""
    lines = [*_pd_section(rows, links), *_comparison(rows, "flat"), *_figures(rows, links),
             *_comparison(rows, "huang"), *_tuning(links)]
    return "\n".join(lines).rstrip()
