"""The exo section renders from the exo study's rows, and its conclusions follow the numbers:
fabricated rows flip who has the lower RMS error and who falls."""

import json

import pytest

from smclab.experiments.exo import comparison_rows
from smclab.experiments.report import Links, render
from smclab.experiments.report_exo import comparison_verdict, render_exo
from smclab.experiments.study import LAYOUT

GAIT = {"step_length": 0.3, "step_period": 0.9, "double_support": 0.25, "hip_start": -0.05,
        "hip_end": 0.12, "clearance": 0.06, "steps": 2}


def _request(level, tuned=False):
    gains = "gains:\n  lam: [20.0]\n" if tuned else "gains: {}\n"
    return f"robot: exo\n{gains}disturbance: !Percent\n  percent: {float(level)}\n"


def _row(row_id, law, level, *, rms=0.02, fell=False, fall_time=None, tuned=False,
         diverged=None, folder=None):
    measures = {
        "law": law, "plan": None, "gait": GAIT, "torso": {}, "period": 0.001,
        "plant_time_step": 0.001, "model_mass_error": 0.2, "duration": 2.0,
        "walk": {"distance": 0.745, "steps": 2, "zmp_cop_gap_mean": 1.97e-4,
                 "zmp_cop_gap_p95": 5.3e-4, "flat_samples": 3184, "mrse": 0.0352,
                 "chattering": 2034.0},
        "rms": rms, "rms_joints": {}, "chattering": 117576.0, "zmp_margin_min": -6e-4,
        "peak_torque": 153.0, "eq6": 0.0406, "fell": fell, "fall_time": fall_time,
        "walked": fall_time or 2.0}
    return {"id": row_id, "seed": None, "request": _request(level, tuned), "scenario": "",
            "measures": measures, "diverged": diverged, "failure": None, "folder": folder,
            "wall_s": 1.0}


def exo_rows(*, smc=(0.0245, 0.0309), astsmc=(0.0170, 0.0258), astsmc_falls_at=None,
             smc_falls_at=None):
    """Rows shaped like the quick exo study's: PD at 0 %, SMC and ASTSMC at 0 and 30 % on
    both gaits (the Huang ones tuned)."""
    rows = [_row("pd-d0", "pd", 0, folder="exo/pd-d0")]
    for gait in ("flat", "huang"):
        for law, values, falls in (("smc", smc, smc_falls_at), ("astsmc", astsmc,
                                                                 astsmc_falls_at)):
            for level, rms in zip((0, 30), values):
                fell = falls is not None and level == 30
                rows.append(_row(f"{gait}-{law}-d{level}", law, level, rms=rms, fell=fell,
                                 fall_time=falls if fell else None, tuned=gait == "huang"))
    return rows


def test_the_tables_print_the_rows_numbers(tmp_path):
    text = render_exo(exo_rows(), Links(tmp_path))
    assert "## exo: the 7-link exoskeleton walker, nominal model + PD (seed 000)" in text
    assert "step length 0.3 m, step period 0.9 s (DS 0.25 s)" in text and "2 steps" in text
    assert "| 0 % | 2 | 0.745 | 2 | no | 0.197 | 0.530 | 3184 | 0.0352 | 2034 |" in text
    assert "| astsmc | 30 % | 0.0258 | 117576 | -0.6 | 153 | 0.0406 | no |" in text
    assert "| smc (tuned) | 30 % | 0.0309 |" in text and "| smc | 30 % | 0.0309 |" in text
    assert "flat-footed gait, 2 s walks, controller model 20 % heavier" in text
    assert "Huang gait (heel strike, toe-off), 2 s walks" in text
    assert "DESIGN section" not in text and "No tuning results found" not in text
    # No cross-run figure beside the report, no link to one; the PD run's own are in its row.
    assert "![Fig." not in text and "![zmp](exo/pd-d0/zmp.png)" in text


@pytest.mark.parametrize("smc, astsmc, lowest", [
    ((0.0245, 0.0309), (0.0170, 0.0258), "astsmc"),
    ((0.0150, 0.0200), (0.0170, 0.0258), "smc"),
])
def test_the_lower_rms_sentence_follows_the_numbers(tmp_path, smc, astsmc, lowest):
    text = render_exo(exo_rows(smc=smc, astsmc=astsmc), Links(tmp_path))
    other = "smc" if lowest == "astsmc" else "astsmc"
    assert f"at 30 % {lowest} has the lowest RMS error" in text
    assert f"at 30 % {other} has the lowest" not in text and "No run fell." in text


def test_a_fall_is_said_and_leaves_the_walker_that_did_not_fall(tmp_path):
    text = render_exo(exo_rows(astsmc_falls_at=6.1), Links(tmp_path))
    assert "| astsmc | 30 % | 0.0258 | 117576 | -0.6 | 153 | 0.0406 | at 6.10 s |" in text
    assert "at 30 % only smc walks the horizon (RMS 0.0309 rad); astsmc fell at 6.10 s" in text
    assert "No run fell." not in text
    both = render_exo(exo_rows(astsmc_falls_at=6.1, smc_falls_at=4.0), Links(tmp_path))
    assert "at 30 % every law fell" in both


def test_a_diverged_run_counts_as_a_fall_at_its_divergence(tmp_path):
    rows = exo_rows()
    rows[4]["diverged"] = {"time": 1.25, "joints": [], "reason": "speed", "message": "x"}
    flat = comparison_rows(rows, "flat")
    assert flat[3]["fell"] and flat[3]["fall_time"] == 1.25 and flat[3]["diverged"]
    assert comparison_verdict(flat)[30.0]["fell"] == [("astsmc", 1.25)]
    assert "at 1.25 s (diverged)" in render_exo(rows, Links(tmp_path))


def test_figures_are_linked_when_they_are_beside_the_report(tmp_path):
    for name in ("exo/controls_d30.png", "exo/zmp_d30.png", "exo/rms.png",
                 "exo/pd-d0/zmp.png"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_bytes(b"")
    text = render_exo(exo_rows(), Links(tmp_path))
    assert ("![Fig. 2 control signals](exo/controls_d30.png) ![Fig. 3 ZMP](exo/zmp_d30.png) "
            "![Fig. 4 RMS](exo/rms.png)") in text
    assert "![zmp](exo/pd-d0/zmp.png)" in text


def test_smclab_report_renders_the_exo_rows(tmp_path):
    (tmp_path / "exo").mkdir()
    data = {"study": "exo", "layout": LAYOUT, "quick": True, "complete": True,
            "rows": exo_rows()}
    (tmp_path / "exo" / "rows.json").write_text(json.dumps(data))
    report = render(tmp_path)
    assert "## exo: the 7-link exoskeleton walker" in report and "| exo | 9.0 |" in report


def test_pd_under_the_heavier_model_is_left_to_the_full_tier(tmp_path):
    note = "PD under the heavier model is not in these results: run `smclab reproduce --full`"
    text = render_exo(exo_rows(), Links(tmp_path))
    assert text.count(note) == 2
    full = exo_rows() + [_row(f"{gait}-pd-d0", "pd", 0, rms=0.05) for gait in ("flat", "huang")]
    text = render_exo(full, Links(tmp_path))
    assert note not in text and "| pd |" in text
