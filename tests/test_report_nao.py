"""The NAO section renders from the NAO study's rows alone: fabricated rows change its
sentences and counts."""

import copy
import json

import numpy as np
import pytest

from smclab.experiments.report import Links, render
from smclab.experiments.report_nao import limits_verdict, render_nao
from smclab.experiments.study import LAYOUT, load_study

NAMES = ("LHipYawPitch", "LHipRoll", "LHipPitch", "LKneePitch", "LAnklePitch", "LAnkleRoll",
         "RHipRoll", "RHipPitch", "RKneePitch", "RAnklePitch", "RAnkleRoll")
PLANS = ("straight", "right", "kicks")


def _model(inertia=0.05):
    return {
        "servo": {"kp": 300.0, "kp_ankle_pitch": 100.0, "kd": 1.5,
                  "kp_joints": [300.0] * 4 + [100.0] + [300.0] * 4 + [100.0, 300.0]},
        "balance": {"k_ankle": 1.0, "d_ankle": 0.05, "d_com": 0.05, "k_foot": 0.5,
                    "k_level": 1.0},
        "kick": {"times": [4.0, 10.0], "ball_mass": 0.45, "speed": 1.5, "restitution": 0.5,
                 "duration": 0.01},
        "robot_period": 0.01, "effort_limits": [3.02] * 11, "inertia": [inertia] * 11,
        "inertia_1ms": [inertia] * 11, "paper_tde": {"abar": 0.001, "k2": 3.0, "beta": 7.0},
        "body_stiffness": 11.4,
        "plan": {"com_deviation": 6.2e-4, "zmp_margin_min": 0.0419, "reference_offset": 0.0},
    }


def _measures(law, plan, *, period=0.01, fell=False, zmp_rms=0.021, rms=0.0156, inertia=0.05):
    quality = {"fell": fell, "fall_time": 2.1 if fell else None, "zmp_rms": zmp_rms,
               "cop_inside_share": 0.936, "stance_tilt_p95": 0.025, "torso_roll_max": 0.01,
               "torso_pitch_max": 0.02, "heading_drift_per_metre": 0.008,
               "clearance_min": 0.017, "scuff_share": 0.036, "steps": 4,
               "zmp_rms_single": 0.0177, "zmp_rms_double": 0.0279, "torque_rms_ratio": 0.69,
               "torque_rms_joint": "LHipRoll", "saturated_share": 0.055}
    out = {"law": law, "plan": plan, "seed": 0, "period": period,
           "gains": {"abar_model": 0.5} if law == "tde" else {}, "horizon": 3.0,
           "joint_names": list(NAMES), "fell": fell, "fall_time": 2.1 if fell else None,
           "rms": {n: rms * (1 + 0.1 * i) for i, n in enumerate(NAMES)},
           "distance_forward": 0.132, "distance_right": -0.017, "steps": 4, "planned_steps": 24,
           "coupler_max_error": 8.7e-8, "kick_impulse": 1.013 if plan == "kicks" else None,
           "base_forward": 0.132, "base_left": 0.017, "saturated": 0.006,
           "kick_recovery": [None, None], "torque_steps_median": [0.05] * 11,
           "torque_steps_p95": [0.31] * 11, "speed_p95": [1.0] * 11,
           "carpet": {"max_height": 0.003, "tile": 0.06, "seed": 0}, "quality": quality}
    if law == "pd":
        out["model"] = _model(inertia)
    return out


def _row(run_id, measures, seed=None):
    return {"id": run_id, "seed": seed, "request": "", "scenario": "robot: nao\nduration: 3.0\n",
            "measures": measures, "folder": None, "diverged": None, "failure": None,
            "wall_s": 1.0}


def nao_rows(*, falls=(), zmp_rms=0.021, inertia=0.05, period_study=False):
    """Rows shaped like the quick NAO study's; ``falls``: the PD plans that fall."""
    rows = []
    for plan in PLANS:
        rows.append(_row(f"pd-{plan}", _measures("pd", plan, fell=plan in falls,
                                                  zmp_rms=zmp_rms, inertia=inertia)))
        rows.append(_row(f"tde_paper-{plan}", _measures("tde", plan, fell=True, rms=0.28)))
        rows.append(_row(f"tde_model-{plan}", _measures("tde", plan, rms=0.15)))
        rows.append(_row(f"tde_stiff-{plan}", _measures("tde", plan, period=0.002, rms=0.05)))
        rows.append(_row(f"tde_model_c1_alt-{plan}-1ms",
                         _measures("tde", plan, period=0.001, rms=0.04)))
        if period_study:
            rows.append(_row(f"pd-{plan}-1ms", _measures("pd", plan, period=0.001)))
    return rows


def _with_carpets(rows):
    """``rows`` and a carpet-seed 1 run of each PD walk (its seed-0 measures)."""
    return rows + [_row(f"{r['id']}-carpets", r["measures"], 1) for r in rows
                   if r["id"] in {f"pd-{plan}" for plan in PLANS}]


def test_the_falls_and_the_targets_are_counted_from_the_rows(tmp_path):
    text = render_nao(_with_carpets(nao_rows()), Links(tmp_path))
    assert "No run fell in the 6 runs." in text
    assert "Runs meeting each target (of 6): no_fall 6, zmp_rms 0," in text
    falls = render_nao(_with_carpets(nao_rows(falls=("right",), zmp_rms=0.015)),
                       Links(tmp_path))
    falls = falls.split("## nao: TDE")[0]
    assert "2 of the 6 runs fell." in falls and "No run fell in the 6 runs." not in falls
    assert "Runs meeting each target (of 6): no_fall 4, zmp_rms 6," in falls
    assert "| right | 0 | at 2.10 s | 15.0 |" in falls
    assert "| right | 0.132 | -0.017 | 4 / 24 | yes, at 2.10 s |" in falls


def test_the_stiffness_sentence_follows_the_inertias(tmp_path):
    light = render_nao(nao_rows(inertia=0.005), Links(tmp_path))
    assert "softer than the stock servo on every joint" in light
    heavy = render_nao(nao_rows(inertia=5.0), Links(tmp_path))
    assert "softer" not in heavy and "as stiff as" in heavy
    pd = nao_rows(inertia=5.0)[0]["measures"]
    verdict = limits_verdict(pd)
    assert not verdict["softer"]
    np.testing.assert_allclose(verdict["pull"], verdict["kp"] * 1.0 * 0.01 / 2)


def test_the_comparison_shows_the_variants_with_rows(tmp_path):
    rows = nao_rows()
    text = render_nao(rows, Links(tmp_path))
    assert "| straight | TDE, paper Abar | at 2.10 s | 420.0 |" in text
    assert "| straight | TDE, model Abar | no | 225.0 |" in text
    assert "TDE, model Abar c=1, v(t)-v(t-d) |" not in text
    assert ("Walk quality over carpet seeds 0-4 of TDE, model Abar, period" not in text
            and "TDE, model Abar c=1, v(t)-v(t-d) at 1 ms" in text
            and "run `smclab reproduce --full` for them (the full tier)." in text)
    carpets = rows + [_row("tde_model_c1_alt-straight-1ms-carpets",
                           _measures("tde", "straight", period=0.001), seed)
                      for seed in (1, 2)]
    text = render_nao(carpets, Links(tmp_path))
    assert "Walk quality, TDE, model Abar c=1, v(t)-v(t-d), period 1 ms, carpet seeds " \
           "0, 1, 2" in text
    fewer = render_nao([r for r in rows if not r["id"].startswith("tde_paper")],
                       Links(tmp_path))
    assert "TDE, paper Abar" not in fewer


def test_the_period_study_appears_only_with_its_runs(tmp_path):
    without = render_nao(nao_rows(), Links(tmp_path))
    assert "Period study (every variant at 1 ms against 10 ms): not in these results; run " \
           "`smclab reproduce --full` for it" in without
    assert "| straight | 1 |" not in without and "the period study below" not in without
    with_study = render_nao(nao_rows(period_study=True), Links(tmp_path))
    assert "Period study" in with_study and "(the period study below has both)" in with_study
    assert "| straight | 1 | PD (stock servo) | no | 23.4 | - |" in with_study


def test_carpet_seeds_join_the_walk_quality_table(tmp_path):
    rows = nao_rows()
    for seed in (1, 2):
        m = copy.deepcopy(rows[0]["measures"])
        m["quality"]["fell"], m["quality"]["fall_time"] = True, 2.5
        rows.append(_row("pd-straight-carpets", m, seed))
    without = render_nao(rows[:len(nao_rows())], Links(tmp_path))
    assert ("Not in these results: run `smclab reproduce --full` for the walk-quality table "
            "over carpet seeds 0-4" in without and "(pd, carpet seeds" not in without)
    text = render_nao(rows, Links(tmp_path))
    assert "### Walk quality (pd, carpet seeds 0, 1, 2)" in text
    assert "| **straight, median** | 3 seeds | 2 fell |" in text
    assert "2 of the 5 runs fell." in text


def test_the_report_renders_the_nao_section_from_its_rows_file(tmp_path):
    (tmp_path / "nao").mkdir()
    data = {"study": "nao", "layout": LAYOUT, "title": "", "written": "", "quick": True,
            "complete": True, "rows": nao_rows()}
    (tmp_path / "nao" / "rows.json").write_text(json.dumps(data))
    report = render(tmp_path)
    assert "## nao: NAO V5 walking with its stock PD servos" in report
    assert "| nao | 15.0 |" in report


def test_the_study_file_has_the_sections_runs():
    study = load_study("nao")
    quick = {(r.id, r.seed) for r in study.selected(True)}
    assert quick == {("pd-straight", None), ("tde_model-straight", None)}
    assert all(r.scenario.duration == 3.0 for r in study.selected(True))
    assert len(study.runs) == 106  # 81, and the 5 speed plans on carpet seeds 0-4
    # The default tier: the paper's comparison, the stock PD, TDE at the paper's gains and at
    # the model-derived Abar on every plan at carpet seed 0.
    default = study.selected(False, False)
    assert {r.id for r in default} == {f"{v}-{p}" for v in ("pd", "tde_paper", "tde_model")
                                       for p in ("straight", "right", "kicks")}
    assert len(default) == 9 and all(r.seed is None for r in default)
    stiff = next(r for r in study.runs if r.id == "tde_stiff-straight")
    assert stiff.scenario.period == 0.002 and len(stiff.scenario.gains["beta"]) == 11


@pytest.mark.parametrize("period", [0.002, 0.01, 0.001])
def test_the_stiff_gains_in_the_study_file_are_its_rules(period, monkeypatch):
    # The study file's beta is servo_matched_beta at the run's period (K2 needs the stock
    # walk, simulated: tests/test_nao_tde.py checks that rule).
    from smclab.experiments.nao_tde_limits import servo_matched_beta

    suffix = {0.002: "", 0.01: "-10ms", 0.001: "-1ms"}[period]
    runs = {r.id: r for r in load_study("nao").runs}
    gains = runs[f"tde_stiff-straight{suffix}"].scenario.gains
    np.testing.assert_allclose(gains["beta"], servo_matched_beta(period, 1.0), rtol=1e-12)


TINY_NAO = """
name: nao
measures: nao
runs:
  - id: pd-straight
    scenario: {robot: nao, law: pd, plan: straight, duration: 1.2}
    files: true
  - id: tde_model-straight
    scenario: {robot: nao, law: tde, plan: straight, duration: 1.2, gains: {abar_model: [0.5]}}
    files: true
  - id: pd-straight-1ms
    scenario: {robot: nao, law: pd, plan: straight, duration: 1.2, period: 0.001}
    files: true
"""


def test_a_short_nao_study_measures_draws_and_renders(tmp_path):
    from smclab.experiments.study import read_rows, run_study, study_from_text

    path = run_study(study_from_text(TINY_NAO), tmp_path)
    rows = read_rows(path)["rows"]
    assert [r["measures"]["period"] for r in rows] == [0.01, 0.01, 0.001]
    for name in ("straight_tracking.png", "straight_error.png", "straight_1ms_error.png"):
        assert (tmp_path / "nao" / "tde" / name).is_file()
    text = render_nao(rows, Links(tmp_path))
    assert "| straight | TDE, model Abar |" in text and "Period study" in text
    assert "![straight error, 1 ms](nao/tde/straight_1ms_error.png)" in text
    assert "![walk](nao/pd-straight/walk.png)" in text
