"""The NAO section renders from the NAO study's rows alone: fabricated rows change its
sentences and counts."""

import copy
import json

import numpy as np
import pytest

from smclab.diagrams import get_robot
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
    out["standing"] = _standing(plan, fell)
    return out


def _window(t0, t1, cop=0.001, rate=0.005, alternating=0.0):
    return {"t0": t0, "t1": t1, "cop_std": [cop, cop], "rate_rms": rate,
            "alternating_share": alternating,
            "meets": cop <= 3e-3 and rate <= 0.02 and alternating <= 0.05}


def _standing(plan, fell=False):
    if plan == "stand":
        return {"stand": _window(0.2, 4.0, cop=2e-5, rate=2e-4)}
    return {"start": _window(0.2, 1.0)} if fell else {"start": _window(0.2, 1.0),
                                                      "end": _window(13.36, 14.0)}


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
    # 81, the 6 speed plans on carpet seeds 0-4, 9 standing, 6 standing starts
    assert len(study.runs) == 126
    # The default tier: the paper's comparison, the stock PD, TDE at the paper's gains and at
    # the model-derived Abar on every plan at carpet seed 0, the PD's two stands and its
    # standing start (both legs' variants, logged every 10 ms and every 1 ms).
    default = study.selected(False, False)
    assert {r.id for r in default} == {f"{v}-{p}" for v in ("pd", "tde_paper", "tde_model")
                                       for p in ("straight", "right", "kicks")} | {
        "pd-stand", "pd-stand-whole_gyro", "pd-start", "pd-start-1ms", "pd-start-keep",
        "pd-start-keep-1ms", "pd-start-still", "pd-start-still-1ms"}
    assert len(default) == 17 and all(r.seed is None for r in default)
    standing = [r for r in study.runs if "stand" in r.id or r.id.startswith("smc_implicit")]
    assert [r.id for r in standing] == [
        "pd-stand", "pd-stand-whole_gyro", *(f"{v}-stand" for v in (
            "tde_paper", "tde_model", "tde_model_alt", "tde_model_c1_alt", "tde_stiff")),
        "smc_implicit-stand", "smc_implicit-straight"]
    assert all(r.scenario.duration == 4.0 for r in standing[:-1])
    whole = standing[1].scenario.options.balance
    assert whole.d_ankle == 2 * get_robot("nao").options.balance.d_ankle
    runs = {r.id: r for r in study.runs}
    assert runs["tde_stiff-stand"].scenario.gains == runs["tde_stiff-straight"].scenario.gains
    assert all(r.scenario.gains_preset == "paper" for r in standing if r.scenario.law == "tde")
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


def _standing_rows(**windows):
    """:func:`nao_rows` with the PD's and the implicit SMC's stands, the whole-gyro stand,
    and the implicit SMC's walk; ``windows``: ``{run id: standing measures}`` overrides."""
    rows = nao_rows()
    rows += [_row("pd-stand", _measures("pd", "stand")),
             _row("pd-stand-whole_gyro", dict(_measures("pd", "stand"), standing={
                 "stand": _window(0.2, 4.0, cop=0.046, rate=0.42, alternating=1.0)})),
             _row("smc_implicit-stand", _measures("smc_implicit", "stand")),
             _row("smc_implicit-straight", _measures("smc_implicit", "straight"))]
    for r in rows:
        if r["id"] in windows:
            r["measures"] = dict(r["measures"], standing=windows[r["id"]])
    return rows


def test_the_standing_table_counts_the_windows_of_the_laws_that_walk(tmp_path):
    text = render_nao(_standing_rows(), Links(tmp_path)).split("### Walking speed")[0]
    # PD: stand + 3 walks x 2 windows; TDE model Abar: 3 x 2; stiff: 3 x 2; implicit SMC: 1 + 2
    # (the 1 ms variant has no 10 ms walk, the paper-Abar one falls).
    assert "### Standing still" in text
    assert "22 of 22 windows meet every target." in text
    assert "| PD (stock servo) | stand | stand | 0.20-4.00 | 0.02 | 0.02 | 0.0002 | 0.0 | yes |" \
        in text
    assert "| implicit SMC | straight | end (after landing) | 13.36-14.00 |" in text
    assert "Not standing-measured, a walk falls: TDE, paper Abar (straight at 2.10 s" in text
    assert ("torso rate RMS 0.420 rad/s" in text and "the shared engine meets every target "
            "there and the other does not" in text)
    bad = _window(0.2, 1.0, cop=0.004, rate=0.03)
    text = render_nao(_standing_rows(**{"pd-right": {"start": bad}}), Links(tmp_path))
    assert ("20 of 21 windows meet every target; missed: PD (stock servo) right start "
            "(CoP std x, CoP std y, torso rate).") in text
    none = [dict(r, measures={k: v for k, v in r["measures"].items() if k != "standing"})
            for r in nao_rows()]
    assert "No run of these results has its stillness measured" in render_nao(
        none, Links(tmp_path))


def test_the_best_tde_variant_falls_least_then_has_the_smallest_zmp_error(tmp_path):
    from smclab.experiments.report_nao_quality import best_tde
    from smclab.experiments.report_nao_rows import NaoRows

    rows = nao_rows()
    variants = ("tde_paper", "tde_model", "tde_stiff")
    assert best_tde(NaoRows(rows), variants) == "tde_model"  # tie on ZMP: the first
    for r in rows:
        if r["id"].startswith("tde_stiff"):
            r["measures"]["quality"] = dict(r["measures"]["quality"], zmp_rms=0.015)
    assert best_tde(NaoRows(rows), variants) == "tde_stiff"
    rows[-2]["measures"] = dict(rows[-2]["measures"], fell=True, fall_time=5.0)  # stiff-kicks
    assert best_tde(NaoRows(rows), variants) == "tde_model"
    text = render_nao(rows, Links(tmp_path))
    assert "Walk quality of the best TDE variant at carpet seed 0, TDE, model Abar" in text
    assert best_tde(NaoRows(rows), ("tde_model_alt",)) is None


SHORT_WALK = """
name: nao
measures: nao
runs:
  - id: pd-straight
    scenario: {robot: nao, law: pd, plan: straight, duration: 2.0}
    files: true
    figures: false
"""


def test_a_short_real_walk_renders_its_walk_quality_figures_and_tables(tmp_path):
    from smclab.analysis.nao_figures import cop_sole_figure
    from smclab.diagrams.result import RunResult
    from smclab.experiments.study import read_rows, run_study, study_from_text

    rows = read_rows(run_study(study_from_text(SHORT_WALK), tmp_path))["rows"]
    folder = tmp_path / "nao" / "quality"
    for kind in ("zmp_support", "cop_soles"):
        assert (folder / f"pd-straight_{kind}.png").stat().st_size > 10_000
    text = render_nao(rows, Links(tmp_path))
    assert ("pd-straight: ![pd-straight: ZMP per step in its support polygon]"
            "(nao/quality/pd-straight_zmp_support.png)") in text
    assert "### Walk quality (pd, carpet seed 0)" in text and "| straight | 0 | no |" in text
    assert "| PD (stock servo) | straight | start (weight shift) | 0.20-1.00 |" in text
    # The figure colours the CoP as the walk-quality measure counts it.
    result = RunResult.load(tmp_path / rows[0]["folder"] / "run.npz")
    _, drawn = cop_sole_figure(result, tmp_path / "cop.png")
    quality = rows[0]["measures"]["quality"]
    assert sum(len(p) for p in drawn.values()) > 20
    share = sum(np.count_nonzero(ok) for ok in _inside(result).values()) / sum(
        len(p) for p in drawn.values())
    assert share == pytest.approx(quality["cop_inside_share"], abs=1e-12)


def _inside(result, inside=0.01):
    """Per foot, whether each single-support CoP sample is ``inside`` within its sole."""
    from smclab.analysis.walk_quality import stance_cop

    cop = stance_cop(result)
    feet = np.array(cop["feet"])
    return {f: cop["margin"][feet == f] >= inside for f in result.feet}


def test_the_standing_start_runs_draw_the_start_figure_and_name_the_cause(tmp_path):
    from importlib import resources

    import yaml

    from smclab.experiments.report_nao_standing import START_RUNS, STILL_RUNS
    from smclab.experiments.study import read_rows, run_study, study_from_text

    study = yaml.safe_load(
        (resources.files("smclab.experiments") / "studies" / "nao.yaml").read_text())
    ids = {run_id for pair in (*START_RUNS.values(), STILL_RUNS) for run_id in pair}
    runs = [r for r in study["runs"] if r["id"] in ids]
    assert len(runs) == 6
    short_walk = yaml.safe_load(SHORT_WALK)["runs"]  # the report's NAO section needs a walk
    text = yaml.safe_dump({"name": "nao", "measures": "nao", "runs": short_walk + runs})
    rows = read_rows(run_study(study_from_text(text), tmp_path))["rows"]
    assert (tmp_path / "nao" / "start_stillness.png").stat().st_size > 10_000
    report = render_nao(rows, Links(tmp_path))
    assert "![the standing start's torso rate" in report
    by_id = {r["id"]: r["measures"]["standing"]["start"] for r in rows}
    lengthen, keep = by_id["pd-start"], by_id["pd-start-keep"]
    assert f"rate RMS {lengthen['rate_rms']:.4f} rad/s" in report
    # Keeping the legs' length cuts the start's rate (the 100 Hz ripple of faster joints).
    assert keep["rate_rms"] < 0.85 * lengthen["rate_rms"]
    # Slowing the shift as well brings the start within every stillness target.
    still = by_id["pd-start-still"]
    assert still["meets"] and still["rate_rms"] < 0.8 * keep["rate_rms"]
    assert f"rate RMS {still['rate_rms']:.4f} rad/s" in report and "it meets every target" in report
