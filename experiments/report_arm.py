"""The arm's section of the report: RISE beside the twisting control, and what explains the gap.

:func:`render_arm` renders the arm study's rows; its conclusions (:func:`twisting_verdict`)
are conditions on the measured numbers, so the sentences change when the numbers do.
"""

import numpy as np

__all__ = ["render_arm", "twisting_verdict"]


def _by_id(rows):
    return {row["id"]: row for row in rows}


def _fmt(values, spec=".3f"):
    return ", ".join(format(float(v), spec) for v in values)


def _percent_list(values):
    return _fmt(100 * np.asarray(values), ".0f")


def twisting_verdict(tw, gains):
    """The conclusions the twisting-vs-gravity paragraph draws, from its numbers.

    Returns a dict of booleans: ``joint1_needs_more`` (joint 1 needs more than ``c1 - c2``
    for most of the reference), ``joint1_behind`` (its RMS after 1 s is over 0.05 rad and ten
    times the other joints'), ``stays_behind`` (its mean error keeps one sign in every second),
    ``others_track`` (joints 2-3 under 0.01 rad RMS), ``condition_fails`` (joints whose
    required peak exceeds ``c1 - c2``), ``paper_condition`` (``c1 > c2 > 0``).
    """
    rms = np.asarray(tw["rms_after_1s"])
    means = np.asarray(tw["joint1_mean_per_second"])
    c1, c2 = np.asarray(gains["c1"]).ravel(), np.asarray(gains["c2"]).ravel()
    return {
        "joint1_needs_more": bool(tw["required_above_low"][0] > 0.5),
        "joint1_behind": bool(rms[0] > 0.05 and rms[0] > 10 * rms[1:].max()),
        "stays_behind": bool(means.size and (np.all(means > 0) or np.all(means < 0))),
        "others_track": bool(np.all(rms[1:] < 0.01)),
        "condition_fails": [j + 1 for j, peak in enumerate(tw["required_peak"])
                            if peak > tw["c1_minus_c2"]],
        "paper_condition": bool(np.all(c1 > c2) and np.all(c2 > 0)),
    }


def _twisting_paragraph(tw, gains):
    v = twisting_verdict(tw, gains)
    lines = [
        f"**Twisting vs gravity.** `c1 - c2 = {tw['c1_minus_c2']:.1f}` N m and "
        f"`c1 + c2 = {tw['c1_plus_c2']:.1f}` N m. Along the reference the gravity torques "
        f"peak at ({_fmt(tw['gravity_peak'], '.1f')}) N m on joints 1-3 and exceed `c1 - c2` "
        f"for ({_percent_list(tw['gravity_above_low'])}) % of the horizon; the whole torque "
        "that following the reference needs (inverse dynamics `M a_d + C v_d + G + tau_d`) "
        f"peaks at ({_fmt(tw['required_peak'], '.1f')}) N m and exceeds `c1 - c2` for "
        f"({_percent_list(tw['required_above_low'])}) %. The twisting control has only two "
        "magnitudes per joint: `c1 + c2` while `e` and `de/dt` have the same sign, `c1 - c2` "
        "while they differ. The error shrinks only in the second case, and there the joint "
        "gets `c1 - c2`: when it needs more than that, it decelerates relative to the "
        "reference, `de/dt` turns back, and the error cannot be worked off."]
    mean_error = (f"its mean error over each second of the run is "
                  f"({_fmt(tw['joint1_mean_per_second'], '+.3f')}) rad (RMS after 1 s "
                  f"{tw['rms_after_1s'][0]:.3f} rad)")
    if v["joint1_needs_more"] and v["joint1_behind"]:
        lines.append("Joint 1 needs more for most of the reference, so it falls behind while "
                     "the arm first sags from rest"
                     + (" and stays behind" if v["stays_behind"] else "")
                     + f": {mean_error}.")
    else:
        lines.append(f"Joint 1 does not fall behind in this run: {mean_error}.")
    never = [j + 2 for j, share in enumerate(tw["required_above_low"][1:]) if share == 0]
    others = (f"(RMS after 1 s {_fmt(tw['rms_after_1s'][1:], '.4f')} rad)")
    if v["others_track"]:
        lines.append("Joints 2 and 3 need more than `c1 - c2` over less of the reference"
                     + (f" (joint {', '.join(map(str, never))} never)" if never else "")
                     + f", work their errors off in between, and track {others}.")
    else:
        lines.append(f"Joints 2 and 3: {others}.")
    fails = v["condition_fails"]
    if fails:
        joints = ", ".join(map(str, fails))
        lines.append("The gains " + ("satisfy the paper's condition `c1 > c2 > 0` but "
                                     if v["paper_condition"] else "")
                     + "not the twisting algorithm's convergence condition (`c1 - c2` above "
                     f"the torque the reference needs) on joint{'s' if len(fails) > 1 else ''} "
                     f"{joints} of the paper's own Table 1 arm.")
    else:
        lines.append("`c1 - c2` is above the torque the reference needs on every joint: the "
                     "twisting algorithm's convergence condition holds.")
    return " ".join(lines), v


def _stability_paragraph(s, alpha1):
    return (
        "**RISE stability (`smclab.analysis.stability`).** The one-period closed-loop map "
        f"(the {s['period'] * 1e3:g} ms SAP plant step on the held control, then the law), "
        "linearised by finite differences at rest with the arm stretched out and the "
        "reference held there (`beta1 sgn(e2)` left out, not differentiable at `e2 = 0`), "
        f"turns unstable, by bisection on its spectral radius, at `alpha1 = {s['alone']:.2f}` "
        f"with joints 2-3 locked (joint 1 alone, `M11 = {s['m11']:.2f}` kg m^2; Routh's "
        f"continuous bound `k (alpha1 + alpha2) > m alpha1 alpha2`: {s['routh_alone']:.2f}) "
        f"and at `alpha1 = {s['coupled']:.2f}` with all three joints free (the mode of `M`'s "
        f"largest eigenvalue, {s['m_max']:.2f} kg m^2; Routh at that inertia: "
        f"{s['routh_coupled']:.2f}). At `alpha1 = {alpha1:g}` the spectral radius is "
        f"{s['radius']:.5f}: the loop is "
        + ("stable." if s["radius"] < 1 else "unstable."))


def render_arm(rows, links):
    """The arm section from the arm study's rows."""
    from smclab.experiments.arm import PAPER_MRSE
    from smclab.experiments.tuned_tables import tuned_table_markdown

    runs = _by_id(rows)
    rise, tw = runs["rise"]["measures"], runs["twisting"]["measures"]
    windows = list(rise["mrse"])
    gains = rise["gains"]
    stability = rise.get("stability")
    table = []
    for law, m in (("rise", rise), ("twisting", tw)):
        table.append(f"| {law} | " + " | ".join(f"{m['mrse'][w]:.6f}" for w in windows)
                     + f" | {PAPER_MRSE[law]:.6f} | "
                     + " | ".join(f"{v:.2e}" for v in m["rms_after_1s"])
                     + f" | {m['chattering']:.1f} |")
    ratio = tw["chattering"] / rise["chattering"]
    if ratio > 2:
        chatter = ("twisting's control varies more: it switches between `+-(c1 + c2)` and "
                   "`+-(c1 - c2)` at the sampling rate, RISE's is continuous.")
    elif ratio < 0.5:
        chatter = "RISE's control varies more than twisting's."
    else:
        chatter = "the two controls vary alike."
    share = (f"; about {rise['gains']['alpha1'] / stability['coupled']:.0%} of the stability "
             "bound of the whole arm, below" if stability else "")
    tw_text, verdict = _twisting_paragraph(tw["twisting"], tw["gains"])
    lines = [
        "## arm: RISE vs twisting on the 3-DOF manipulator (seed 002)",
        "",
        f"Paper gains (Tables 3-4): twisting `c1 = {tw['gains']['c1']:g}, c2 = "
        f"{tw['gains']['c2']:g}`; RISE `ks = {gains['ks']}, beta1 = {gains['beta1']}, "
        f"alpha2 = {gains['alpha2']}` and our `alpha1 = {gains['alpha1']}` (the paper gives "
        f"none{share}). Horizon {rise['horizon']:g} s from `q(0) = v(0) = 0`, the paper's "
        f"`tau_d`; controller and sampling period {rise['period'] * 1e3:g} ms, the MRSE "
        "(eq. 12) is the mean over every sample in the window; discrete plant step "
        f"{rise['plant_time_step'] * 1e3:g} ms.",
        "",
        "| controller | " + " | ".join(f"MRSE t >= {w} s" for w in windows)
        + " | paper MRSE | RMS j1 (t >= 1 s) | RMS j2 | RMS j3 | chattering (N m/s) |",
        "|---|" + "---|" * (len(windows) + 5),
        *table,
        "",
        "Chattering index (total variation of the control per second), twisting / RISE: "
        f"**{ratio:.0f}x**: {chatter}",
        "",
    ]
    if stability:
        lines += [_stability_paragraph(stability, gains["alpha1"]), ""]
    lines.append(tw_text)
    continuous = [(law, runs.get(f"{law}_continuous")) for law in ("rise", "twisting")]
    if all(row for _, row in continuous):
        lines += ["", "**Plant step.** The same runs on a continuous plant (error-controlled "
                  "integration instead of the discrete step), MRSE over the whole horizon:"]
        for law, row in continuous:
            lines.append(f"{law} {row['measures']['mrse']['0']:.6f} (discrete: "
                         f"{runs[law]['measures']['mrse']['0']:.6f}).")
    tuned = links.glob("tune-arm-*/result.json")
    lines += ["", "**Tuned gains (Tables 3-4).** From every `smclab tune arm ... --out "
              "tune-arm-NAME` result beside this report (e.g. `--controller twisting|rise "
              "--optimizer pso`, Table 2 settings):", "", tuned_table_markdown(tuned)]
    figures = [f"![convergence {p.parent.name}]({p.parent.name}/convergence.png)"
               for p in tuned if (p.parent / "convergence.png").exists()]
    if figures:
        lines += ["", " ".join(figures)]
    lines += ["", *_why_mrse(rise, tw, verdict), ""]
    if (links.root / "arm" / "error_norm.png").exists():
        lines += ["![error norm](arm/error_norm.png)", ""]
    for law, title in (("rise", "RISE"), ("twisting", "Twisting")):
        row = runs[law]
        if row["folder"]:
            lines.append(f"{title}: " + " ".join(
                f"![{kind}]({links.file(row, kind + '.png')})"
                for kind in ("tracking", "control", "error")))
            lines.append("")
    return "\n".join(lines).rstrip()


def _why_mrse(rise, tw, verdict):
    """Why our MRSE differs from the paper's: the conditions evaluated on the rows."""
    from smclab.experiments.arm import PAPER_MRSE

    text = ("**Why our MRSE differs from the paper's.** The paper does not state its horizon, "
            "sampling, solver or `alpha1`. Starting from `q(0) = 0`, joint 2 starts 1 rad and "
            "joint 3 0.87 rad off the reference.")
    windows = rise["mrse"]
    if len(windows) > 1 and windows["0"] > windows[list(windows)[1]]:
        text += (" Under RISE the first seconds dominate a mean over the whole horizon (MRSE "
                 f"{windows['0']:.6f} from 0 s, {windows[list(windows)[1]]:.6f} from "
                 f"{list(windows)[1]} s)")
        closest = min(windows, key=lambda w: abs(windows[w] - PAPER_MRSE["rise"]))
        text += f"; the window from {closest} s comes closest to the paper's value."
    if verdict["joint1_behind"] and verdict["condition_fails"]:
        text += (" For twisting, the paper's gains cannot hold joint 1 against gravity in a "
                 f"model of its own Table 1 (above), so its {PAPER_MRSE['twisting']:.6f} does "
                 "not reproduce with these gains.")
    return [text + " We report our numbers as measured and do not tune the metric."]
