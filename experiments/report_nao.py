"""The NAO section of ``report.md``, rendered from the NAO study's rows alone.

The study is ``experiments/studies/nao.yaml``; each row's measures come from
:func:`smclab.experiments.nao.study_measures`. A run id is ``VARIANT-PLAN[-PERIOD][-carpets]``
(``VARIANT`` one of :data:`~smclab.experiments.nao_tde.VARIANTS`). :func:`render_nao` writes
the stock-PD walk, its walk quality over the carpet seeds, its speed plans' table (figure:
:func:`smclab.experiments.nao_speeds.speed_figure`), the TDE comparison, what limits TDE
(:func:`limits_verdict`), the period study and the TDE variants' walk quality where their runs
(the full tier, :data:`FULL`) are there, else a line naming the command that runs them; every
table and sentence reads the rows it shows.
"""

import numpy as np

from smclab.analysis.walk_quality import TARGETS, meets_targets

__all__ = ["COLUMNS", "FULL", "SPEED_COLUMNS", "WALK_GROUPS", "limits_verdict", "quality_table",
           "render_nao", "speed_table"]

#: Walk-quality table columns: (measure, header, scale, format).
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
#: The TDE walk-quality tables: (variant id, id suffix of its runs).
WALK_GROUPS = (("tde_model", ""), ("tde_model_c1_alt", "-1ms"), ("tde_stiff", ""))
PLANS = ("straight", "right", "kicks")
#: What a section without the full tier's rows says in their place.
FULL = "run `smclab reproduce --full` for {what} (the full tier)."


def _cell(value, scale, fmt):
    if value is None or not np.isfinite(value):
        return "-"
    return fmt.format(value * scale)


def quality_table(rows):
    """Markdown lines: one row per run, a median row per plan, and the targets' count.

    ``rows``: walk-quality measures with ``scenario``, ``seed``, ``torque_rms_ratio`` and
    ``torque_rms_joint`` (:func:`smclab.experiments.nao_walk.quality_rows`)."""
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
        medians = [_cell(_median(group, c[0]), c[2], c[3]) for c in COLUMNS]
        falls = sum(bool(r["fell"]) for r in group)
        lines.append(f"| **{scenario}, median** | {len(group)} seeds | {falls} fell | "
                     + " | ".join(medians) + f" | {max(r['torque_rms_ratio'] for r in group):.2f}"
                     " (worst) |")
    count = len(rows)
    lines += ["", f"Runs meeting each target (of {count}): " + ", ".join(
        f"{name} {n}" for name, n in met.items()) + "."]
    falls = count - met["no_fall"]
    lines.append(f"No run fell in the {count} runs." if not falls
                 else f"{falls} of the {count} runs fell.")
    return lines


#: Speed table columns beside the speeds: (measure, header, scale, format).
SPEED_COLUMNS = (
    ("zmp_rms", "ZMP RMS (mm)", 1e3, "{:.1f}"),
    ("cop_inside_share", "CoP >= 1 cm inside (% SS)", 100.0, "{:.1f}"),
    ("torso_roll_max", "torso roll (deg)", np.degrees(1.0), "{:.2f}"),
    ("torso_pitch_max", "torso pitch (deg)", np.degrees(1.0), "{:.2f}"),
    ("clearance_min", "min clearance (mm)", 1e3, "{:.1f}"),
)


def speed_table(rows):
    """Markdown lines: one row per speed run, with the targets it meets.

    ``rows``: walk-quality measures with ``scenario``, ``seed``, ``commanded_speed``,
    ``planned_speed``, ``achieved_speed`` (m/s;
    :func:`smclab.experiments.nao_walk.speed_measures`), ``torque_rms_ratio``,
    ``torque_rms_joint`` and ``saturated_share``."""
    header = ["plan", "seed", "fell", "commanded (m/s)", "planned (m/s)", "achieved (m/s)",
              *(c[1] for c in SPEED_COLUMNS), "targets met", "worst RMS torque / nominal",
              "at an effort limit (% of samples)"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for r in rows:
        met = meets_targets(r)
        fell = f"at {r['fall_time']:.2f} s" if r["fell"] else "no"
        cells = [_cell(r.get(c[0]), c[2], c[3]) for c in SPEED_COLUMNS]
        lines.append(f"| {r['scenario']} | {r['seed']} | {fell} | {r['commanded_speed']:.3f} | "
                     f"{r['planned_speed']:.3f} | {r['achieved_speed']:.3f} | "
                     + " | ".join(cells) + f" | {sum(met.values())} of {len(met)} | "
                     f"{r['torque_rms_ratio']:.2f} ({r['torque_rms_joint']}) | "
                     f"{100 * r['saturated_share']:.1f} |")
    return lines


def _median(rows, key):
    values = [r[key] for r in rows if r.get(key) is not None and np.isfinite(r[key])]
    return float(np.median(values)) if values else float("nan")


class _Rows:
    """The rows with measures, by ``(id, seed)`` (seed 0 where the row's is ``None``)."""

    def __init__(self, rows):
        self.rows = {(r["id"], r["seed"] or 0): r for r in rows
                     if r is not None and r.get("measures") is not None}

    def get(self, run_id, seed=0):
        return self.rows.get((run_id, seed))

    def m(self, run_id, seed=0):
        row = self.get(run_id, seed)
        return None if row is None else row["measures"]

    def walk(self, variant, suffix=""):
        """Walk-quality rows of ``variant``'s runs ``VARIANT-PLAN{suffix}`` (carpets too)."""
        out = []
        for plan in PLANS:
            ids = (f"{variant}-{plan}{suffix}", f"{variant}-{plan}{suffix}-carpets")
            for seed, row in sorted((key[1], row) for key, row in self.rows.items()
                                    if key[0] in ids):
                out.append(dict(row["measures"]["quality"], scenario=plan, seed=seed))
        return out


def _duration(row):
    from pydrake.common.yaml import yaml_load_data

    return float(yaml_load_data(row["scenario"]).get("duration") or 0.0)


def _rms(m):
    values = np.array(list(m["rms"].values()), dtype=float)
    return values, max(m["rms"], key=m["rms"].get)


def _fell(m, yes="at"):
    return f"{yes} {m['fall_time']:.2f} s" if m["fell"] else "no"


def _recovery(m, plan):
    if plan != "kicks":
        return "-"
    return ", ".join("-" if x is None else f"{x:.2f}" for x in m["kick_recovery"])


def _pd_section(runs, links):
    straight = runs.m("pd-straight")
    model = straight["model"]
    servo, kick, carpet = model["servo"], model["kick"], straight["carpet"]
    table, figures = [], []
    for plan in PLANS:
        m = runs.m(f"pd-{plan}")
        if m is None:
            continue
        rms, worst = _rms(m)
        impulse = "-" if m["kick_impulse"] is None else f"{m['kick_impulse']:.3f}"
        table.append(f"| {plan} | {m['distance_forward']:.3f} | {m['distance_right']:.3f} | "
                     f"{m['steps']} / {m['planned_steps']} | {_fell(m, 'yes, at')} | "
                     f"{1e3 * rms.mean():.1f} | {1e3 * rms.max():.1f} ({worst}) | "
                     f"{m['coupler_max_error']:.1e} | {impulse} |")
        row = runs.get(f"pd-{plan}")
        if row["folder"]:
            figures.append(f"{plan}: " + " ".join(f"![{kind}]({links.file(row, kind + '.png')})"
                                                  for kind in ("walk", "tracking", "error")))
    checks = {p: runs.m(f"pd-{p}")["model"]["plan"] for p in ("straight", "right")
              if runs.m(f"pd-{p}")}
    check = ""
    if checks:
        check = ("Walking-engine checks: the preview controller's CoM agrees with Drake's "
                 "`ZmpPlanner` on the same ZMP reference to " + " and ".join(
                     f"{1e3 * c['com_deviation']:.2f} mm ({p})" for p, c in checks.items())
                 + "; the planned ZMP stays "
                 f"{1e3 * min(c['zmp_margin_min'] for c in checks.values()):.1f} mm or more "
                 "inside the support polygon.")
    carpet_text = (f"Carpet: tiles 0-{1e3 * carpet['max_height']:g} mm (seed {carpet['seed']}). "
                   if carpet else "")
    return [
        "## nao: NAO V5 walking with its stock PD servos (seed 001, first half)",
        "",
        "Our own walking engine replaces Aldebaran's: footsteps -> ZMP reference -> Kajita 2003 "
        "preview control on the cart-table model -> CoM; swing-foot arcs; analytic leg IK -> 11 "
        f"joint trajectories. Servo `tau = sat(Kp (q_cmd - q) - Kd v, tau_max)`, Kp = "
        f"{servo['kp']:g} N m/rad ({servo['kp_ankle_pitch']:g} on the ankle pitches), Kd = "
        f"{servo['kd']:g} N m s/rad, at the 1 ms plant step; `q_cmd = q_d` every "
        f"{1e3 * straight['period']:g} ms. {carpet_text}Horizon "
        f"{_duration(runs.get('pd-straight')):g} s.",
        "",
        "| scenario | forward (m) | right (m) | steps done / planned | fell | mean RMS (mrad) | "
        "worst RMS (mrad) | max coupler error (rad) | kick impulse (N s) |",
        "|---|---|---|---|---|---|---|---|---|",
        *table,
        "",
        check,
        "",
        f"Kicks: a {kick['ball_mass']} kg ball at {kick['speed']} m/s, restitution "
        f"{kick['restitution']} (J = m (1 + e) v), over {1e3 * kick['duration']:g} ms on the "
        f"torso's back at t = {', '.join(f'{t:g}' for t in kick['times'])} s.",
        "",
        *figures,
    ]


def _seeds(rows):
    return ", ".join(map(str, sorted({r["seed"] for r in rows})))


def _carpets(rows):
    """Whether walk-quality ``rows`` hold carpet seeds beside seed 0."""
    return any(r["seed"] for r in rows)


def _pd_walk_quality(runs):
    rows = runs.walk("pd")
    if not _carpets(rows):
        return ["### Walk quality (pd)", "", "Not in these results: " + FULL.format(
            what="the walk-quality table over carpet seeds 0-4")]
    model = runs.m("pd-straight")["model"]
    balance = model["balance"]
    offsets = {p: runs.m(f"pd-{p}")["model"]["plan"]["reference_offset"] for p in PLANS
               if runs.m(f"pd-{p}")}
    worst = max(rows, key=lambda r: r["torque_rms_ratio"])
    return [
        f"### Walk quality (pd, carpet seeds {_seeds(rows)})",
        "",
        "Targets: no fall; ZMP within 20 mm RMS of the plan; CoP at least 1 cm inside "
        "the stance sole for 90 % of single support; stance-foot tilt under 2 deg (95th "
        "percentile); torso roll and pitch within 3 deg; heading drift under 3 deg/m; mid-swing "
        "clearance at least 10 mm; the ZMP reference on the sole's centre line. Measures: "
        "`smclab.analysis.walk_quality`, from 1 s on. The walking engine's feedback "
        f"(`planning/nao/balance.py`): ankles k = {balance['k_ankle']:g} rad/rad, d = "
        f"{balance['d_ankle']:g} rad/(rad/s) on the torso's attitude; torso shift d = "
        f"{balance['d_com']:g} s on the CoM velocity error; footholds k = "
        f"{balance['k_foot']:g} (the share of each foot's measured offset from its plan that "
        f"the next swing puts back); swing ankles turned back by {balance['k_level']:g} "
        "rad/rad of the torso's tilt (the swing foot lands level); every law runs behind it.",
        "",
        *quality_table(rows),
        "",
        "ZMP reference's largest distance from the stance sole's centre line (plan): "
        + ", ".join(f"{p} {_cell(v, 1e3, '{:.2f}')} mm" for p, v in offsets.items()) + ".",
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


def _why_lines(pd, scales, fast_period, period_study):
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


def _period_study(runs, labels, links):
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
                rms, _ = _rms(m)
                lines.append(f"| {plan} | {ms} | {labels[v]} | {_fell(m)} | "
                             f"{1e3 * rms.mean():.1f} | {_recovery(m, plan)} |")
        if (links.root / "nao" / "tde" / f"{plan}_1ms_error.png").exists():
            figures.append(f"![{plan} error, 1 ms](nao/tde/{plan}_1ms_error.png)")
    return lines + [""] + figures + [""]


def _tde_section(runs, links):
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
    period_study = any(runs.m(f"pd-{p}-1ms") for p in PLANS)
    lines = [
        "## nao: TDE sliding mode against the stock PD servo (seed 001, second half)",
        "",
        f"Carpet seed {pd['seed']}, horizon {_duration(runs.get('pd-straight')):g} s, "
        f"controller period {1e3 * model['robot_period']:g} ms{stiff_text}, logged at 10 ms, "
        "the walking engine at its 10 ms cycle (CoM and foot terms extrapolated between its "
        "instants, torso-attitude terms at every tick of the law). RMS after 1 s (up to the "
        "fall). The TDE law sees joint inertias A_i (apparent, loaded by the servo over one "
        f"hold) of {inertia.min():.3f} to {inertia.max():.3f} kg m^2, so the paper's Abar = "
        f"{paper['abar']:g} corrects {100 * ratio.min():.1f} to {100 * ratio.max():.1f} % of "
        f"the estimate's acceleration error per tick; model Abar = {scales[0]:g} A_i corrects "
        f"{100 * scales[0]:g} % where A_i is smallest, less in stance.",
        "",
        *_why_lines(pd, scales, 1e-3, period_study),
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
            rms, worst = _rms(m)
            lines.append(f"| {plan} | {LABELS[v]} | {_fell(m)} | {1e3 * rms.mean():.1f} | "
                         f"{1e3 * rms.max():.1f} ({worst}) | {m['base_forward']:.3f} | "
                         f"{m['base_left']:.3f} | {_cell(m['saturated'], 100.0, '{:.1f}')} | "
                         f"{_recovery(m, plan)} |")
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
    lines += _period_study(runs, LABELS, links)
    missing = []
    for v, suffix in WALK_GROUPS:
        rows = runs.walk(v, suffix)
        if not _carpets(rows):
            missing.append(f"{LABELS[v]}{' at 1 ms' if suffix == '-1ms' else ''}")
            continue
        period = runs.m(f"{v}-{rows[0]['scenario']}{suffix}")["period"]
        lines += [f"Walk quality, {LABELS[v]}, period {1e3 * period:g} ms, carpet seeds "
                  f"{_seeds(rows)} (measured up to the fall):", "", *quality_table(rows), ""]
    if missing:
        lines += ["Walk quality over carpet seeds 0-4 of " + "; ".join(missing)
                  + ": not in these results; " + FULL.format(what="them"), ""]
    return lines + per_joint


def _speed_section(rows, links):
    from smclab.experiments.nao_speeds import study_speed_rows
    from smclab.planning.nao.speed import CROUCH, FORWARD_REACH, MIN_PERIOD, SPEED_PLANS

    side = SPEED_PLANS["side_10"]
    speeds = study_speed_rows(rows)
    title = "### Walking speed (pd)"
    if not speeds:
        return [title, "", "Not in these results: " + FULL.format(what="the speed plans")]
    falls = [r for r in speeds if r["fell"]]
    met = [r for r in speeds if all(meets_targets(r).values())]
    lines = [
        f"{title}", "",
        "Speed plans (`planning/nao/speed.py`): the step grows at the default 0.5 s period up "
        f"to the leg's reach ({FORWARD_REACH} m; {CROUCH[1]} m crouched at a {CROUCH[0]} m "
        "hip height, the 0.20 and 0.25 m/s plans), then the period shortens down to "
        f"{MIN_PERIOD} s; sideways, {side.sideways * 2 * MIN_PERIOD:.2f} m side steps at "
        f"{MIN_PERIOD} s with {100 * side.double_support:.0f} % double support. Speeds over "
        "the stepping time (first lift-off to last touchdown): planned from the feet (the "
        "first and last steps move their midpoint half a step, so below the commanded), "
        "achieved from the "
        "torso's travel. Targets as in the walk-quality "
        "table.", "", *speed_table(speeds), "",
        f"{len(speeds) - len(falls)} of {len(speeds)} speed runs walk without falling; "
        f"{len(met)} meet every target."]
    if (links.root / "nao" / "speeds.png").exists():
        lines += ["", "![achieved vs commanded speed, ZMP RMS per plan](nao/speeds.png)"]
    return lines


def render_nao(rows, links):
    """The NAO section from the NAO study's rows (``links``: files beside the report)."""
    runs = _Rows(rows)
    if runs.m("pd-straight") is None:
        return ("## nao: NAO V5 walking (seed 001)\n\nThe stock-PD `straight` run has no "
                "measures: nothing to report.")
    from smclab.experiments.nao_push import push_section

    push = push_section(links)  # the push-recovery study's lines, when it has been run
    lines = [*_pd_section(runs, links), "", *_pd_walk_quality(runs), "",
             *_speed_section(rows, links), "", *push, *([""] if push else []),
             *_tde_section(runs, links)]
    return "\n".join(lines).rstrip()
