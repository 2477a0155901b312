"""The NAO's TDE sections in the report: the comparison with the stock PD and what limits TDE.

:func:`tde_section` renders the TDE variants against the stock servo on each plan, what limits
TDE (:func:`limits_verdict`, from the stock-PD run's measures), the best variant's walk quality
and figures (:func:`~smclab.experiments.report_nao_quality.tde_walk_quality`), the period study
and the variants' walk quality over the carpet seeds (:data:`WALK_GROUPS`) where the full
tier's rows are there, else a line naming the command that runs them.
"""

import numpy as np

from smclab.experiments.report_nao_quality import quality_table, tde_walk_quality
from smclab.experiments.report_nao_rows import (
    FULL,
    PLANS,
    carpets,
    cell,
    duration,
    fell,
    recovery,
    rms,
    seeds,
)

__all__ = ["WALK_GROUPS", "limits_verdict", "period_study", "tde_section", "why_lines"]

#: The TDE walk-quality tables: (variant id, id suffix of its runs).
WALK_GROUPS = (("tde_model", ""), ("tde_model_c1_alt", "-1ms"), ("tde_stiff", ""))


def limits_verdict(pd, scales=(0.5, 1.0), fast_period=1e-3):
    """The numbers behind what limits TDE, from the stock-PD run's measures ``pd`` (its
    ``model`` facts included): a dict of arrays and floats, and ``softer`` (the law at the
    paper's beta is softer than the stock servo on every joint at both periods).

    ``scales``: the ``abar_model`` values compared at the robot's period and at
    ``fast_period`` (s)."""
    model = pd["model"]
    period, paper = model["robot_period"], model["paper_tde"]
    kp = np.asarray(model["servo"]["kp_joints"])
    inertia, fast_inertia = np.asarray(model["inertia"]), np.asarray(model["inertia_1ms"])
    model_abar = scales[0] * inertia
    slow_kd = model_abar / period
    fast_kd = scales[1] * fast_inertia / fast_period
    out = {
        "median": np.asarray(pd["torque_steps_median"]), "p95": np.asarray(pd["torque_steps_p95"]),
        "speed": np.asarray(pd["speed_p95"]), "kp": kp, "model_abar": model_abar,
        "slow_kp": paper["beta"] * slow_kd, "slow_kd": slow_kd,
        "fast_kp": paper["beta"] * fast_kd, "fast_kd": fast_kd,
        "paper_kp": paper["beta"] * paper["abar"] / period,
        "matched": kp * fast_period / (scales[1] * fast_inertia),
        "limits": np.asarray(model["effort_limits"]),
    }
    out["pull"] = kp * out["speed"] * period / 2
    out["stiffest"] = max(float(np.max(out["slow_kp"])), float(np.max(out["fast_kp"])),
                          float(out["paper_kp"]))
    out["softer"] = out["stiffest"] < kp.min()
    return out


def why_lines(pd, scales, fast_period, period_study):
    """Markdown lines: what limits TDE, from the PD run's model facts ``pd`` and
    :func:`limits_verdict` at ``scales`` and ``fast_period``; ``period_study`` says whether
    the period study's rows are there to point to."""
    v = limits_verdict(pd, scales, fast_period)
    model = pd["model"]
    paper, kp, period = model["paper_tde"], v["kp"], model["robot_period"]
    softer = (f"at the paper's beta the law is softer than the stock servo on every joint at "
              f"both periods (stiffest {v['stiffest']:.0f} N m/rad against the servo's "
              f"{kp.min():g}-{kp.max():g})." if v["softer"] else
              f"at the paper's beta the law is as stiff as {v['stiffest']:.0f} N m/rad, against "
              f"the stock servo's {kp.min():g}-{kp.max():g}.")
    both = " (the period study below has both)" if period_study else ""
    return [
        "Eq. 12 asks `K2 Abar > |Delta H|`. Under the stock servo the joint torques of this "
        f"walk change by {v['median'].min():.2f} to {v['median'].max():.2f} N m per "
        f"{1e3 * period:g} ms (median over joints' ticks; 95th percentile {v['p95'].min():.2f} "
        f"to {v['p95'].max():.2f}), and `Delta H` changes alike. The switching term gives "
        f"`K2 Abar` per tick at small sigma: {paper['k2'] * paper['abar']:.3f} N m with the "
        f"paper's Abar, {paper['k2'] * v['model_abar'].min():.3f} to "
        f"{paper['k2'] * v['model_abar'].max():.3f} N m with the model's; it only grows (up to "
        "`1/d` = 100 times) once |sigma| is of order 1 rad/s, i.e. once the error is already "
        "large.",
        "",
        "Behind the transformer the servo returns the law's torque at each sample, then pulls "
        "the joint back to the sampled position over the hold: moving at `v` costs about "
        "`Kp |v| delta / 2` of torque on average over a hold. At the walk's joint speeds (95th "
        f"percentile {v['speed'].min():.2f} to {v['speed'].max():.2f} rad/s) that is "
        f"{v['pull'].min():.2f} to {v['pull'].max():.2f} N m against effort limits of "
        f"{v['limits'].min():.2f}-{v['limits'].max():.2f} N m; at a 1 ms period the hold is one "
        f"plant step and there is no pull{both}.",
        "",
        "The law's stiffness: with the alternative pairing TDE is a PD, `Kp = beta Abar / "
        "delta`, `Kd = Abar / delta` (plus the summed switching term). The paper's Abar at "
        f"{1e3 * period:g} ms gives Kp = {v['paper_kp']:.2f} N m/rad; the model Abar "
        f"({scales[0]:g} A_i) at {1e3 * period:g} ms Kp = {v['slow_kp'].min():.0f}-"
        f"{v['slow_kp'].max():.0f} N m/rad, Kd = {v['slow_kd'].min():.1f}-"
        f"{v['slow_kd'].max():.1f} N m s/rad; {scales[1]:g} A_i at {1e3 * fast_period:g} ms "
        f"Kp = {v['fast_kp'].min():.0f}-{v['fast_kp'].max():.0f}, Kd = "
        f"{v['fast_kd'].min():.1f}-{v['fast_kd'].max():.1f}. The stock servo has Kp = "
        f"{kp.min():g}-{kp.max():g} and Kd = {model['servo']['kd']:g}. Leaning over its "
        f"ankles, the whole robot's gravity gives {model['body_stiffness']:.1f} N m/rad; the "
        f"law's `Kd / Kp = 1 / beta` = {1e3 / paper['beta']:.0f} ms makes every joint error "
        "decay that slowly. Eq. 4 caps Abar near twice the lightest inertia the joint sees; "
        + softer +
        " The non-paper variant below sets beta per joint so that Kp is the stock servo's, "
        f"`beta_i = Kp_i delta / Abar_i`: {v['matched'].min():.0f}-{v['matched'].max():.0f} "
        f"with {scales[1]:g} A_i at {1e3 * fast_period:g} ms; and K2 per joint so that eq. 12 "
        "holds at the 95th percentile above (`K2_i Abar_i` = that step, scaled to the law's "
        "period)."]


def _abar_model(runs, run_id, default):
    m = runs.m(run_id)
    return float(m["gains"].get("abar_model", default)) if m else default


def period_study(runs, labels, links):
    """Markdown lines: every variant (``labels``: id -> name) at 1 ms against 10 ms on the
    plans whose 1 ms runs are in ``runs``, with their error figures, or a line naming the full
    tier that runs them."""
    plans = [p for p in PLANS if runs.m(f"pd-{p}-1ms")]
    if not plans:
        return ["Period study (every variant at 1 ms against 10 ms): not in these results; "
                + FULL.format(what="it"), ""]
    lines = ["Period study: the law, its hold and the log at 10 ms (above) and at 1 ms (the "
             "model Abar re-derived for the period):", "",
             "| scenario | period (ms) | variant | fell | mean RMS (mrad) | "
             "kick recovery (s) |", "|---|---|---|---|---|---|"]
    figures = []
    for plan in plans:
        for ms in (10, 1):
            for v in labels:
                run_id = f"{v}-{plan}-1ms" if ms == 1 else (
                    f"{v}-{plan}-10ms" if runs.m(f"{v}-{plan}-10ms") else f"{v}-{plan}")
                m = runs.m(run_id)
                if m is None or abs(m["period"] - ms / 1e3) > 1e-9:
                    continue
                values, _ = rms(m)
                lines.append(f"| {plan} | {ms} | {labels[v]} | {fell(m)} | "
                             f"{1e3 * values.mean():.1f} | {recovery(m, plan)} |")
        if (links.root / "nao" / "tde" / f"{plan}_1ms_error.png").exists():
            figures.append(f"![{plan} error, 1 ms](nao/tde/{plan}_1ms_error.png)")
    return lines + [""] + figures + [""]


def tde_section(runs, links):
    """The TDE comparison, what limits TDE, the period study and the TDE walk quality."""
    from smclab.experiments.nao_tde import LABELS, STIFF

    pd = runs.m("pd-straight")
    model = pd["model"]
    inertia = np.asarray(model["inertia"])
    paper = model["paper_tde"]
    ratio = paper["abar"] / inertia
    stiff = next((runs.m(f"{STIFF}-{p}") for p in PLANS if runs.m(f"{STIFF}-{p}")), None)
    stiff_text = (f" ({LABELS[STIFF]}: {1e3 * stiff['period']:g} ms)" if stiff else "")
    scales = (_abar_model(runs, "tde_model-straight", 0.5),
              _abar_model(runs, "tde_model_c1_alt-straight-1ms", 1.0))
    studied = any(runs.m(f"pd-{p}-1ms") for p in PLANS)
    lines = [
        "## nao: TDE sliding mode against the stock PD servo (seed 001, second half)",
        "",
        f"Carpet seed {pd['seed']}, horizon {duration(runs.get('pd-straight')):g} s, "
        f"controller period {1e3 * model['robot_period']:g} ms{stiff_text}, logged at 10 ms, "
        "the walking engine at its 10 ms cycle (CoM and foot terms extrapolated between its "
        "instants, torso-attitude terms at every tick of the law). RMS after 1 s (up to the "
        "fall). The TDE law sees joint inertias A_i (apparent, loaded by the servo over one "
        f"hold) of {inertia.min():.3f} to {inertia.max():.3f} kg m^2, so the paper's Abar = "
        f"{paper['abar']:g} corrects {100 * ratio.min():.1f} to {100 * ratio.max():.1f} % of "
        f"the estimate's acceleration error per tick; model Abar = {scales[0]:g} A_i corrects "
        f"{100 * scales[0]:g} % where A_i is smallest, less in stance.",
        "",
        *why_lines(pd, scales, 1e-3, studied),
        "",
        "| scenario | variant | fell | mean RMS (mrad) | worst RMS (mrad) | forward (m) | "
        "left (m) | saturated (%) | kick recovery (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    per_joint = []
    for plan in PLANS:
        found = {v: runs.m(f"{v}-{plan}") for v in LABELS if runs.m(f"{v}-{plan}")}
        if not found:
            continue
        for v, m in found.items():
            values, worst = rms(m)
            lines.append(f"| {plan} | {LABELS[v]} | {fell(m)} | {1e3 * values.mean():.1f} | "
                         f"{1e3 * values.max():.1f} ({worst}) | {m['base_forward']:.3f} | "
                         f"{m['base_left']:.3f} | {cell(m['saturated'], 100.0, '{:.1f}')} | "
                         f"{recovery(m, plan)} |")
        per_joint += [f"**{plan}**, RMS per joint (mrad):", "",
                      "| joint | " + " | ".join(LABELS[v] for v in found) + " |",
                      "|---|" + "---|" * len(found)]
        for joint in next(iter(found.values()))["joint_names"]:
            per_joint.append(f"| {joint} | " + " | ".join(
                f"{1e3 * m['rms'][joint]:.1f}" for m in found.values()) + " |")
        per_joint.append("")
        for kind in ("tracking", "error"):
            name = f"{plan}_{kind}.png"
            if (links.root / "nao" / "tde" / name).exists():
                per_joint.append(f"![{plan} {kind}](nao/tde/{name})")
        per_joint.append("")
    lines += ["", "Kick recovery: seconds after each kick until the joint-error norm stays "
              "for 0.5 s inside its largest value of the second before the kick; - where the "
              "run ended or fell first.", ""]
    lines += tde_walk_quality(runs, LABELS, links)
    lines += period_study(runs, LABELS, links)
    missing = []
    for v, suffix in WALK_GROUPS:
        rows = runs.walk(v, suffix)
        if not carpets(rows):
            missing.append(f"{LABELS[v]}{' at 1 ms' if suffix == '-1ms' else ''}")
            continue
        period = runs.m(f"{v}-{rows[0]['scenario']}{suffix}")["period"]
        lines += [f"Walk quality, {LABELS[v]}, period {1e3 * period:g} ms, carpet seeds "
                  f"{seeds(rows)} (measured up to the fall):", "", *quality_table(rows), ""]
    if missing:
        lines += ["Walk quality over carpet seeds 0-4 of " + "; ".join(missing)
                  + ": not in these results; " + FULL.format(what="them"), ""]
    return lines + per_joint
