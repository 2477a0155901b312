"""The NAO paper's comparison (seed 001, section 5): TDE sliding mode against the stock PD servo.

Per scenario (``straight``, ``right``, ``kicks``) and carpet seed, the stock servo (``pd``:
``q_cmd = q_d``) and the TDE law through the torque-to-position transformer, in the variants
of :data:`VARIANTS` (keyed by stable ids; :data:`LABELS` are what the report prints): the
paper's gains (``Abar = 0.001``), the model-derived ``Abar`` (``abar_model = 0.5``, see
:class:`~smclab.systems.controllers.tde_sliding_mode.TdeSmcGains`) with eq. 7's pairing, the
same with the alternative pairing ``(v(t) - v(t - delta)) / delta``, that pairing with
``abar_model = 1``, and :data:`STIFF`, not the paper's: its ``beta`` makes the law the PD of
the stock servo's stiffness it telescopes into and its ``K2`` meets eq. 12 at the tail of the
stock walk's torque steps (rules, not a search: :func:`variant_gains`), at 2 ms.

Measured: per-joint RMS tracking error after the first second (up to the fall, if any),
falls, distance walked, torque saturation and the recovery time after each kick; what eq. 12
and the servo's pull over a hold ask of the law (:mod:`smclab.experiments.nao_tde_limits`); a
period study (``straight`` and ``kicks`` at 1 ms as well as 10 ms); and the walk-quality table
(:mod:`smclab.experiments.nao_walk`) of the TDE variants of :data:`WALK_VARIANTS` over carpet
seeds 0-4. Figures like the paper's figs. 4-15: tracking and tracking error of five joints,
the variants side by side. The report gives the numbers.

Usage::

    python -m smclab.experiments.nao_tde [--out DIR] [--quick] [--seed N]
"""

import argparse
from pathlib import Path

import numpy as np

from smclab.analysis.metrics import compute_metrics
from smclab.analysis.plots import save_figure, side_by_side
from smclab.diagrams import build_closed_loop, get_robot, make_scenario, run
from smclab.diagrams.robots.nao import KICK
from smclab.experiments import nao_tde_limits as tde_limits
from smclab.experiments.nao_tde_limits import TRANSIENT, abar_ratios, why_lines
from smclab.experiments.nao_walk import SEEDS, quality_rows, quality_table
from smclab.systems.controllers import TdeSmcGains

__all__ = ["FIGURE_JOINTS", "LABELS", "STIFF", "VARIANTS", "VARIANT_PERIODS", "WALK_VARIANTS",
           "compare", "comparison_section", "kick_recovery", "variant_gains"]

#: Variant id -> (law, gains overrides): what is compared. The ids are stable keys (rows,
#: ``given`` runs); :data:`LABELS` holds what the report prints.
VARIANTS = {
    "pd": ("pd", None),
    "tde_paper": ("tde", {}),
    "tde_model": ("tde", {"abar_model": 0.5}),
    "tde_model_alt": ("tde", {"abar_model": 0.5, "current_acceleration": 1.0}),
    # The largest model Abar the alternative pairing's estimate loop bears (r < 2 on the
    # lightest joints).
    "tde_model_c1_alt": ("tde", {"abar_model": 1.0, "current_acceleration": 1.0}),
    # Not the paper's: the c=1 alternative-pairing variant with, per joint, the sliding slope
    # at which the law telescopes into a PD of the stock servo's stiffness
    # (:func:`~smclab.experiments.nao_tde_limits.servo_matched_beta`) and the reaching gain
    # that meets eq. 12 at the 95th percentile of the stock walk's torque change per tick
    # (``eq12_k2``), both re-derived for its period :data:`STIFF_PERIOD`.
    "tde_stiff": ("tde", {"abar_model": 1.0, "current_acceleration": 1.0}),
}
#: Variant id -> its label in the report.
LABELS = {
    "pd": "PD (stock servo)",
    "tde_paper": "TDE, paper Abar",
    "tde_model": "TDE, model Abar",
    "tde_model_alt": "TDE, model Abar, v(t)-v(t-d)",
    "tde_model_c1_alt": "TDE, model Abar c=1, v(t)-v(t-d)",
    "tde_stiff": "TDE, servo-stiffness beta, eq. 12 K2, c=1, v(t)-v(t-d) (not the paper's)",
}
#: The id of the non-paper stiff variant.
STIFF = "tde_stiff"
#: The controller period of :data:`STIFF` (s).
STIFF_PERIOD = 0.002
#: Variant id -> controller period (s), where a variant does not run at the NAO's 10 ms.
VARIANT_PERIODS = {STIFF: STIFF_PERIOD}
#: The TDE variants of the walk-quality table, over carpet seeds 0-4: (id, period (s)).
WALK_VARIANTS = (("tde_model", None), ("tde_model_c1_alt", 0.001), (STIFF, STIFF_PERIOD))
#: The joints of the NAO paper's figs. 4-15.
FIGURE_JOINTS = ("LHipPitch", "LKneePitch", "RKneePitch", "RAnklePitch", "RHipRoll")


def variant_gains(label, period=None):
    """``(law, gains overrides)`` of variant ``label`` at the controller ``period`` (s; default
    the variant's own, :data:`VARIANT_PERIODS`, else 10 ms): :data:`STIFF`'s ``beta`` is
    derived for the period."""
    law, gains = VARIANTS[label]
    if label == STIFF:
        period = period or VARIANT_PERIODS[label]
        abar = gains["abar_model"] * abar_ratios(period)[0]
        gains = dict(gains, beta=tde_limits.servo_matched_beta(period, gains["abar_model"]),
                     k2=tde_limits.eq12_k2(period, abar))
    return law, gains


def kick_recovery(result, kick_times=KICK["times"], before=1.0, hold=0.5):
    """Seconds after each kick until the joint error settles back, per kick.

    ``r(t) = ||q(t) - q_d(t)||`` over the joints; the band is the largest ``r`` over the
    ``before`` seconds preceding the kick. The recovery time is 0 if ``r`` stays inside the
    band for the second after the kick; otherwise the first instant after ``r``'s peak (in
    that second) from which ``r`` stays inside the band for ``hold`` seconds. ``None`` where
    the run ended (or fell) first.
    """
    t = result.time
    r = np.linalg.norm(result.error, axis=1)
    out = []
    for kick in kick_times:
        ahead, response = (t >= kick - before) & (t < kick), (t >= kick) & (t <= kick + 1.0)
        if not ahead.any() or t[-1] < kick + 1.0:
            out.append(None)
            continue
        band = float(r[ahead].max())
        if np.all(r[response] <= band):
            out.append(0.0)
            continue
        peak = np.flatnonzero(response)[np.argmax(r[response])]
        settle = None
        for k in range(peak, t.size):
            if t[k] + hold > t[-1]:
                break
            if np.all(r[(t >= t[k]) & (t <= t[k] + hold)] <= band):
                settle = float(t[k] - kick)
                break
        out.append(settle)
    return out


def compare(scenarios=None, duration=None, seed=0, progress=False, variants=None, given=None):
    """``{scenario: {id: RunResult}}`` for the ``variants`` (ids of :data:`VARIANTS`,
    default all); ``given`` (``{scenario: {id: RunResult}}``) holds runs already made."""
    nao = get_robot("nao")
    scenarios = nao.scenarios if scenarios is None else scenarios
    variants = list(VARIANTS) if variants is None else list(variants)
    given = given or {}
    out = {}
    for s in scenarios:
        out[s] = {}
        for label in variants:
            law, gains = variant_gains(label)
            out[s][label] = given.get(s, {}).get(label) or run(
                "nao", law, gains, scenario=s, duration=duration, seed=seed, progress=progress,
                period=VARIANT_PERIODS.get(label))
    return out


def _limits():
    loop = build_closed_loop(make_scenario("nao", "pd", duration=1.0))
    return get_robot("nao").effort_limits(loop.plant)


def _saturated(result, limits):
    """Share of (sample, joint) pairs with ``|u| >= 0.99 limit``, after the first second and
    up to the end (or the fall)."""
    late = result.time > TRANSIENT
    return float(np.mean(np.abs(result.control[late]) >= 0.99 * limits))


def _rms(result):
    return compute_metrics(result, min(TRANSIENT, float(result.time[-1]) / 2))["rms"]


def _fmt_time(value):
    return "-" if value is None else f"{value:.2f}"


def comparison_section(out_dir, *, quick=False, seed=0, progress=False, link=None, given=None):
    """Run :func:`compare`, write the figures into ``out_dir`` and return the Markdown.

    ``link`` is the figures' folder as the Markdown file sees it (default ``out_dir``'s
    name); ``given`` passes runs already made to :func:`compare`. ``quick``: 3 s horizons
    and no pairing variant.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    link = out_dir.name if link is None else link
    duration = 3.0 if quick else None
    labels = list(VARIANTS)[:3] if quick else list(VARIANTS)
    results = compare(duration=duration, seed=seed, progress=progress, variants=labels,
                      given=given)
    inertia, ratio = abar_ratios()
    limits = _limits()
    lines = [
        "## nao: TDE sliding mode against the stock PD servo (seed 001, second half)",
        "",
        f"Carpet seed {seed}, horizon {duration or get_robot('nao').default_duration:g} s, "
        f"controller period 10 ms ({LABELS[STIFF]}: {1e3 * STIFF_PERIOD:g} ms), logged at 10 "
        "ms, the "
        "walking engine at its 10 ms cycle (CoM and foot terms extrapolated between its "
        "instants, torso-attitude terms at every tick of the law). "
        f"RMS after {TRANSIENT:g} s (up to the fall). The TDE law "
        "sees joint inertias A_i (apparent, loaded by the servo over one hold) of "
        f"{inertia.min():.3f} to {inertia.max():.3f} kg m^2, so the paper's Abar = "
        f"{TdeSmcGains().abar:g} corrects {100 * ratio.min():.1f} to {100 * ratio.max():.1f} "
        "% of the estimate's acceleration error per tick; model Abar = "
        f"{VARIANTS['tde_model'][1]['abar_model']:g} A_i corrects "
        f"{100 * VARIANTS['tde_model'][1]['abar_model']:g} % where A_i is smallest, "
        "less in stance.",
        "",
        *why_lines(next(iter(results.values()))["pd"], limits, inertia,
                   abar_ratios(STUDY_PERIOD)[0],
                   (VARIANTS["tde_model"][1]["abar_model"],
                    VARIANTS["tde_model_c1_alt"][1]["abar_model"]),
                   STUDY_PERIOD),
        "",
        "| scenario | variant | fell | mean RMS (mrad) | worst RMS (mrad) | forward (m) | "
        "left (m) | saturated (%) | kick recovery (s) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    per_joint = []
    for scenario, runs in results.items():
        rms = {label: _rms(r) for label, r in runs.items()}
        for label, result in runs.items():
            values = np.array(list(rms[label].values()))
            worst = max(rms[label], key=rms[label].get)
            fell = f"at {result.fall_time:.2f} s" if result.fell else "no"
            base = result.base_position
            recovery = (", ".join(_fmt_time(x) for x in kick_recovery(result))
                        if scenario == "kicks" else "-")
            lines.append(f"| {scenario} | {LABELS[label]} | {fell} | "
                         f"{1e3 * values.mean():.1f} | "
                         f"{1e3 * values.max():.1f} ({worst}) | "
                         f"{base[-1, 0] - base[0, 0]:.3f} | {base[-1, 1] - base[0, 1]:.3f} | "
                         f"{100 * _saturated(result, limits):.1f} | {recovery} |")
        per_joint += [f"**{scenario}**, RMS per joint (mrad):", "",
                      "| joint | " + " | ".join(LABELS[k] for k in labels) + " |",
                      "|---|" + "---|" * len(labels)]
        for joint in next(iter(runs.values())).joint_names:
            per_joint.append(f"| {joint} | " + " | ".join(
                f"{1e3 * rms[label][joint]:.1f}" for label in labels) + " |")
        per_joint.append("")
        for kind in ("tracking", "error"):
            path = out_dir / f"{scenario}_{kind}.png"
            save_figure(side_by_side({LABELS[k]: r for k, r in runs.items()}, FIGURE_JOINTS, kind,
                                     f"nao/{scenario}: joint {kind}"), path)
            per_joint.append(f"![{scenario} {kind}]({link}/{path.name})")
        per_joint.append("")
    lines += ["", "Kick recovery: seconds after each kick until the joint-error norm stays "
              "for 0.5 s inside its largest value of the second before the kick; - where the "
              "run ended or fell first.", ""]
    if not quick:
        lines += [*_period_study(results, seed, progress, out_dir, link), ""]
    lines += [*_walk_quality((0,) if quick else SEEDS, duration, progress), ""]
    return "\n".join(lines + per_joint)


def _walk_quality(seeds, duration, progress):
    """The walk-quality table (:mod:`smclab.experiments.nao_walk`) of each of
    :data:`WALK_VARIANTS`, beside the stock PD's in the NAO section above."""
    lines = []
    for label, period in WALK_VARIANTS:
        law, gains = variant_gains(label, period)
        rows = quality_rows(law, seeds, duration=duration, progress=progress, gains=gains,
                            period=period)
        lines += [f"Walk quality, {LABELS[label]}, period {1e3 * (period or 0.01):g} ms, "
                  f"carpet seeds {', '.join(map(str, seeds))} (measured up to the fall):", "",
                  *quality_table(rows), ""]
    return lines


#: The controller period of the period study (s), beside the NAO's 10 ms.
STUDY_PERIOD = 0.001


def _period_study(results, seed, progress, out_dir, link, scenarios=("straight", "kicks")):
    """The walk at the NAO's 10 ms (``results``) and at :data:`STUDY_PERIOD`: how much of
    TDE's deficit is the hold. Writes the error figures of the fast runs."""
    lines = [f"Period study: the law, its hold and the log at 10 ms (above) and at "
             f"{1e3 * STUDY_PERIOD:g} ms (the model Abar re-derived for the period):", "",
             "| scenario | period (ms) | variant | fell | mean RMS (mrad) | "
             "kick recovery (s) |", "|---|---|---|---|---|---|"]
    figures = []
    for scenario in scenarios:
        for period in (None, STUDY_PERIOD):
            fast = {}
            for label in VARIANTS:
                law, gains = variant_gains(label, period or 0.01)
                # The 10 ms row reuses the comparison's run where it was made at 10 ms.
                result = (results[scenario][label] if period is None
                          and label not in VARIANT_PERIODS else run(
                              "nao", law, gains, scenario=scenario, seed=seed, period=period,
                              progress=progress))
                fast[label] = result
                fell = f"at {result.fall_time:.2f} s" if result.fell else "no"
                rms = np.array(list(_rms(result).values()))
                recovery = (", ".join(_fmt_time(x) for x in kick_recovery(result))
                            if scenario == "kicks" else "-")
                lines.append(f"| {scenario} | {1e3 * (period or 0.01):g} | {LABELS[label]} | "
                             f"{fell} | "
                             f"{1e3 * rms.mean():.1f} | {recovery} |")
            if period is not None:
                name = f"{scenario}_{1e3 * period:g}ms_error.png"
                shown = {LABELS[k]: r for k, r in fast.items()}
                save_figure(side_by_side(shown, FIGURE_JOINTS, "error", f"nao/{scenario}: "
                                         f"joint error, {1e3 * period:g} ms period"),
                            out_dir / name)
                figures.append(f"![{scenario} error, {1e3 * period:g} ms]({link}/{name})")
    return lines + [""] + figures


def main(argv=None):
    """Run the comparison and write ``DIR/nao_tde.md`` and its figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("results") / "nao_tde")
    parser.add_argument("--quick", action="store_true", help="3 s horizons")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    text = comparison_section(args.out / "figures", quick=args.quick, seed=args.seed)
    (args.out / "nao_tde.md").write_text(text + "\n")
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
