"""The NAO section of ``report.md``, rendered from the NAO study's rows alone.

The study is ``experiments/studies/nao.yaml``; each row's measures come from
:func:`smclab.experiments.nao.study_measures`. :func:`render_nao` writes, in the order of
:func:`sections`, the stock-PD walk, its walk quality with the figures
(:mod:`~smclab.experiments.report_nao_quality`), standing still
(:mod:`~smclab.experiments.report_nao_standing`), the speed plans' table
(:mod:`~smclab.experiments.report_nao_speed`) and the TDE sections
(:mod:`~smclab.experiments.report_nao_tde`); every table and sentence reads the rows it shows.
"""

from smclab.experiments.report_nao_quality import COLUMNS, pd_walk_quality, quality_table
from smclab.experiments.report_nao_rows import FULL, PLANS, NaoRows, duration, fell, rms
from smclab.experiments.report_nao_speed import SPEED_COLUMNS, speed_section, speed_table
from smclab.experiments.report_nao_standing import standing_section
from smclab.experiments.report_nao_tde import WALK_GROUPS, limits_verdict, tde_section

__all__ = ["COLUMNS", "FULL", "SPEED_COLUMNS", "WALK_GROUPS", "limits_verdict", "quality_table",
           "render_nao", "sections", "speed_table"]

#: The speed subsection under the name `tests/test_nao_speeds.py` imports.
_speed_section = speed_section


def _pd_section(runs, links):
    straight = runs.m("pd-straight")
    model = straight["model"]
    servo, kick, carpet = model["servo"], model["kick"], straight["carpet"]
    table, figures = [], []
    for plan in PLANS:
        m = runs.m(f"pd-{plan}")
        if m is None:
            continue
        values, worst = rms(m)
        impulse = "-" if m["kick_impulse"] is None else f"{m['kick_impulse']:.3f}"
        table.append(f"| {plan} | {m['distance_forward']:.3f} | {m['distance_right']:.3f} | "
                     f"{m['steps']} / {m['planned_steps']} | {fell(m, 'yes, at')} | "
                     f"{1e3 * values.mean():.1f} | {1e3 * values.max():.1f} ({worst}) | "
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
        f"{duration(runs.get('pd-straight')):g} s.",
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


def sections(rows, links):
    """The NAO section's parts in order, each a list of Markdown lines: the PD walk, its walk
    quality, standing still, the walking speed, the push-recovery curve (empty until
    :mod:`~smclab.experiments.nao_push` has run), the TDE comparison."""
    from smclab.experiments.nao_push import push_section

    runs = NaoRows(rows)
    return [_pd_section(runs, links), pd_walk_quality(runs, links),
            standing_section(runs, links), speed_section(rows, links), push_section(links),
            tde_section(runs, links)]


def render_nao(rows, links):
    """The NAO section from the NAO study's rows (``links``: files beside the report)."""
    if NaoRows(rows).m("pd-straight") is None:
        return ("## nao: NAO V5 walking (seed 001)\n\nThe stock-PD `straight` run has no "
                "measures: nothing to report.")
    lines = []
    for part in sections(rows, links):
        if part:
            lines += [*part, ""]
    return "\n".join(lines).rstrip()
