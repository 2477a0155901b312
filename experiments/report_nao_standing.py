"""The NAO standing still in the report: the stillness windows of every law that walks.

:func:`standing_section` tabulates
:func:`~smclab.analysis.standing.standing_measures` (each row's ``standing``) of the ``stand``
runs (``VARIANT-stand``) and of the walks' start and end double support (``VARIANT-PLAN``)
against :data:`~smclab.analysis.standing.STILLNESS_TARGETS`, for the laws of :data:`LAWS`
whose walks do not fall, names the cause of the earlier limit cycle as the walking engine
states it, and compares the engine with the stance legs sharing the gyro terms against each
leg taking them whole (``pd-stand`` and :data:`WHOLE_GYRO`; figure:
:func:`smclab.experiments.nao_stand.stand_figure`).
"""

from smclab.analysis.standing import STILLNESS_TARGETS
from smclab.experiments.report_nao_rows import PLANS, cell, fell

__all__ = ["LAWS", "WHOLE_GYRO", "standing_section"]

#: The ``stand`` run of the stock PD with each stance leg taking the whole gyro terms.
WHOLE_GYRO = "pd-stand-whole_gyro"
#: The standing-start runs: ``WalkParameters.keep_leg_length`` -> (the 10 ms log's run id,
#: the 1 ms log's).
START_RUNS = {False: ("pd-start", "pd-start-1ms"), True: ("pd-start-keep", "pd-start-keep-1ms")}
#: The still start's runs (``still_start``): the 10 ms log's run id, the 1 ms log's.
STILL_RUNS = ("pd-start-still", "pd-start-still-1ms")
#: Window name -> what the table calls it.
WINDOWS = {"stand": "stand", "start": "start (weight shift)", "end": "end (after landing)"}


def _laws():
    from smclab.experiments.nao_tde import LABELS

    return {**LABELS, "smc_implicit": "implicit SMC"}


#: Variant id -> label: the laws whose stillness the section measures, in its order.
LAWS = _laws()


def _walks(runs, variant):
    """``(walk runs found, the falls among them)`` of ``variant`` at carpet seed 0."""
    found = {p: runs.m(f"{variant}-{p}") for p in PLANS if runs.m(f"{variant}-{p}")}
    return found, {p: m for p, m in found.items() if m["fell"]}


def _failures(w):
    t = STILLNESS_TARGETS
    out = [f"CoP std {'xy'[k]}" for k in range(2) if not w["cop_std"][k] <= t["cop_std"]]
    if not w["rate_rms"] <= t["rate_rms"]:
        out.append("torso rate")
    if not w["alternating_share"] <= t["alternating_share"]:
        out.append("alternating torque")
    return out


def _cause(runs):
    shared, whole = runs.m("pd-stand"), runs.m(WHOLE_GYRO)
    lines = [
        "Cause of the limit cycle at the cycle's Nyquist frequency (`planning/nao/balance.py`, "
        "`BalanceGains`): with both feet down the stance legs act on the body in parallel, so "
        "each leg taking the whole gyro term doubles the gyro loop's gain against single "
        "support's, and that loop, read once per 10 ms cycle and acted on a cycle later, is "
        "unstable above a gain bound the walk's single-support `d_ankle` sits close to; the "
        "engine shares the rate terms between the stance legs (`r_i = s_i / max(1, s_left + "
        "s_right)`)."]
    if shared and whole and "stand" in shared.get("standing", {}) \
            and "stand" in whole.get("standing", {}):
        a, b = whole["standing"]["stand"], shared["standing"]["stand"]
        verdict = ("the shared engine meets every target there and the other does not"
                   if b["meets"] and not a["meets"] else
                   "both meet every target" if a["meets"] and b["meets"] else
                   "the shared engine misses " + ", ".join(_failures(b)))
        lines += ["", f"On the stand (PD, {a['t0']:g}-{a['t1']:g} s), each leg taking the whole "
                  f"gyro term: torso rate RMS {a['rate_rms']:.3f} rad/s, CoP deviation std "
                  f"{1e3 * a['cop_std'][0]:.1f} mm (x), {1e3 * a['cop_std'][1]:.1f} mm (y), "
                  f"alternating torques in {100 * a['alternating_share']:.0f} % of cycles; "
                  f"shared: {b['rate_rms']:.4f} rad/s, {1e3 * b['cop_std'][0]:.2f} mm, "
                  f"{1e3 * b['cop_std'][1]:.2f} mm, {100 * b['alternating_share']:.0f} %: "
                  f"{verdict}."]
    return lines


def standing_section(runs, links):
    """The "standing still" subsection from the NAO study's rows (``runs``: ``NaoRows``)."""
    t = STILLNESS_TARGETS
    lines = ["### Standing still", "",
             f"Targets in each window: the CoP's deviation from the planned ZMP with a std of "
             f"at most {1e3 * t['cop_std']:g} mm per axis, the torso's angular-rate RMS at most "
             f"{t['rate_rms']:g} rad/s, and no joint torque rising and falling by more than "
             f"0.1 N m from one cycle to the next in more than {100 * t['alternating_share']:g} "
             "% of cycles (`smclab.analysis.standing`). Windows: the `stand` plan from 0.2 s; "
             "each walk's start from 0.2 s to its first lift-off (the planned weight shift "
             "onto the first stance foot included) and its end from 0.5 s after its last "
             "touchdown (the runs at carpet seed 0).", "",
             "| law | run | window | t (s) | CoP std x (mm) | CoP std y (mm) | torso rate RMS "
             "(rad/s) | alternating torque (% of cycles) | meets |",
             "|---|---|---|---|---|---|---|---|---|"]
    windows, falling = [], []
    for v, label in LAWS.items():
        found, falls = _walks(runs, v)
        if falls:
            falling.append(f"{label} ({', '.join(f'{p} {fell(m)}' for p, m in falls.items())})")
            continue
        for plan in ("stand", *found):
            m = runs.m(f"{v}-{plan}")
            for name, w in (m or {}).get("standing", {}).items():
                windows.append((label, plan, name, w))
                lines.append(
                    f"| {label} | {plan} | {WINDOWS[name]} | {w['t0']:.2f}-{w['t1']:.2f} | "
                    f"{cell(w['cop_std'][0], 1e3, '{:.2f}')} | "
                    f"{cell(w['cop_std'][1], 1e3, '{:.2f}')} | "
                    f"{cell(w['rate_rms'], 1.0, '{:.4f}')} | "
                    f"{cell(w['alternating_share'], 100.0, '{:.1f}')} | "
                    f"{'yes' if w['meets'] else 'no'} |")
    if not windows:
        return ["### Standing still", "", "No run of these results has its stillness "
                "measured: rerun the NAO study (`smclab reproduce`)."]
    missed = [(label, plan, name, _failures(w)) for label, plan, name, w in windows
              if not w["meets"]]
    lines += ["", f"{len(windows) - len(missed)} of {len(windows)} windows meet every target"
              + ("." if not missed else "; missed: " + "; ".join(
                  f"{label} {plan} {name} ({', '.join(f)})" for label, plan, name, f in missed)
                 + ".")]
    if falling:
        lines += ["", "Not standing-measured, a walk falls: " + "; ".join(falling) + "."]
    lines += ["", *_cause(runs)]
    if (links.root / "nao" / "stand_stillness.png").exists():
        lines += ["", "![the stand's CoP and torso roll rate, the gyro terms shared and taken "
                  "whole](nao/stand_stillness.png)"]
    return lines + _start_cause(runs, links)


def _start_cause(runs, links):
    """What keeps the walk's start over the rate target, with ``start_stillness.png``."""
    lengthen, keep = (runs.m(START_RUNS[k][0]) for k in (False, True))
    if not (lengthen and keep and (links.root / "nao" / "start_stillness.png").exists()):
        return []
    a, b = lengthen["standing"]["start"], keep["standing"]["start"]
    return ["", "Why the walk's start misses the rate target: the servo holds each position "
            "command over the 10 ms cycle, so a joint moving at speed v meets a torque sawtooth "
            "of Kp v h at 100 Hz, which rocks the torso, and the cycle's samples catch that "
            "ripple at one phase, so it reads as a steady rate (the 1 ms log below). The "
            "joints move because the tilting legs lengthen as the CoM shifts at the walk's "
            f"torso height: rate RMS {a['rate_rms']:.4f} rad/s over {a['t0']:.2f}-"
            f"{a['t1']:.2f} s. With `WalkParameters.keep_leg_length` the torso lowers instead "
            f"(off by default): {b['rate_rms']:.4f} rad/s, CoP deviation std "
            f"{1e3 * b['cop_std'][0]:.2f} / {1e3 * b['cop_std'][1]:.2f} mm against "
            f"{1e3 * a['cop_std'][0]:.2f} / {1e3 * a['cop_std'][1]:.2f} mm.", "",
            *_still_start(runs),
            "![the standing start's torso rate on the cycle and every 1 ms, and the joint "
            "speeds behind it](nao/start_stillness.png)"]


def _still_start(runs):
    """The still start's start window against the targets, where its run is in ``runs``."""
    m = runs.m(STILL_RUNS[0])
    if not m:
        return []
    w = m["standing"]["start"]
    verdict = ("meets every target" if w["meets"]
               else "misses " + ", ".join(_failures(w)))
    return ["The still start (`planning.nao.standing_start.still_start`, off by default) "
            "also slows the first weight shift (1.7 s after 0.3 s at rest), so the joints move "
            f"more slowly: rate RMS {w['rate_rms']:.4f} rad/s over {w['t0']:.2f}-"
            f"{w['t1']:.2f} s, CoP deviation std {1e3 * w['cop_std'][0]:.2f} / "
            f"{1e3 * w['cop_std'][1]:.2f} mm, alternating torques in "
            f"{100 * w['alternating_share']:.1f} % of cycles: it {verdict}. It is not the "
            "default because it starts every walk a second later and moves the posture at "
            "which TDE's and the implicit laws' joint inertias are taken.", ""]
