"""The NAO's speed plans in the report (rows, table, figure) and one walk at 0.15 m/s."""

import numpy as np
import pytest

from smclab.experiments.nao_speeds import speed_figure, study_speed_rows
from smclab.experiments.report_nao import speed_table

QUALITY = {"fell": False, "fall_time": None, "zmp_rms": 0.0185, "cop_inside_share": 0.969,
           "stance_tilt_p95": 0.017, "torso_roll_max": 0.018, "torso_pitch_max": 0.025,
           "heading_drift_per_metre": 0.002, "clearance_min": 0.0166,
           "torque_rms_ratio": 0.88, "torque_rms_joint": "LHipPitch", "saturated_share": 0.09}


def _row(run_id, seed, forward, right, **quality):
    return {"id": run_id, "seed": seed, "measures": {
        "distance_forward": forward, "distance_right": right, "quality": dict(QUALITY, **quality)}}


def test_study_rows_give_speeds_over_the_stepping_time():
    rows = [_row("pd-forward_10", None, 0.5, 0.0), _row("pd-forward_10-carpets", 2, 0.6, 0.0),
            _row("pd-side_10", None, 0.0, 0.6, fell=True, fall_time=5.0),
            _row("pd-straight", None, 0.8, 0.0), None]
    speeds = study_speed_rows(rows)
    assert [(r["scenario"], r["seed"]) for r in speeds] == [
        ("forward_10", 0), ("forward_10", 2), ("side_10", 0)]
    # forward_10: 12 steps of 0.05 m at 0.5 s; stepping 12 * 0.5 - 0.14 = 5.86 s; the feet
    # travel 11 * 0.05 m. side_10: 24 steps at 0.25 s, 10 % double support: 5.975 s; 12 side
    # steps of 0.05 m.
    np.testing.assert_allclose([r["achieved_speed"] for r in speeds],
                               [0.5 / 5.86, 0.6 / 5.86, 0.6 / 5.975])
    np.testing.assert_allclose([r["planned_speed"] for r in speeds],
                               [0.55 / 5.86, 0.55 / 5.86, 0.6 / 5.975])
    assert [r["commanded_speed"] for r in speeds] == [0.10, 0.10, 0.10]
    lines = speed_table(speeds)
    assert lines[2].startswith(
        "| forward_10 | 0 | no | 0.100 | 0.094 | 0.085 | m/s | 18.5 | 96.9 |")
    assert lines[2].endswith("| 8 of 8 | 0.88 (LHipPitch) | 9.0 |")  # seven targets, no fall
    assert lines[4].startswith("| side_10 | 0 | at 5.00 s |") and "| 7 of 8 |" in lines[4]


def test_speed_figure_draws_from_rows_and_nothing_without(tmp_path):
    speeds = study_speed_rows([_row("pd-forward_15", None, 0.8, 0.0),
                               _row("pd-forward_25", None, 0.9, 0.0, fell=True, zmp_rms=0.14)])
    path = speed_figure(speeds, tmp_path / "speeds.png")
    assert path.stat().st_size > 10_000
    assert speed_figure([], tmp_path / "none.png") is None and not (tmp_path / "none.png").exists()


def test_forward_15_walks_at_its_planned_speed():
    from smclab.diagrams import run
    from smclab.experiments.nao_walk import speed_rows

    result = run("nao", "pd", scenario="forward_15", seed=0, duration=8.0, progress=False)
    row = speed_rows("pd", [0], ["forward_15"], results={("forward_15", 0): result})[0]
    assert not row["fell"]
    assert row["planned_speed"] == pytest.approx(0.825 / 5.86)  # 11 steps of 0.075 m
    assert row["achieved_speed"] == pytest.approx(row["planned_speed"], rel=0.05)
    assert row["zmp_rms"] < 0.03 and row["cop_inside_share"] > 0.9
    assert max(row["torso_roll_max"], row["torso_pitch_max"]) < np.radians(3.0)


def test_the_report_section_reads_the_speed_rows(tmp_path):
    from smclab.experiments.report import Links
    from smclab.experiments.report_nao import _speed_section

    links = Links(tmp_path)
    assert "Not in these results" in _speed_section([_row("pd-straight", None, 0.8, 0.0)],
                                                   links)[2]
    rows = [_row("pd-forward_10", None, 0.5, 0.0),
            _row("pd-forward_25", None, 0.1, 0.0, fell=True, fall_time=3.0)]
    (tmp_path / "nao").mkdir()
    speed_figure(study_speed_rows(rows), tmp_path / "nao" / "speeds.png")
    text = "\n".join(_speed_section(rows, links))
    assert "1 of 2 speed runs walk without falling; 1 meet every target." in text
    assert "![achieved vs commanded speed, ZMP RMS per plan](nao/speeds.png)" in text


def test_the_speed_table_cli_refuses_a_plan_that_is_not_a_speed_plan(capsys):
    from smclab.experiments.nao_walk import WALKS, main

    assert WALKS == ("straight", "right", "kicks")
    with pytest.raises(SystemExit) as exit_:
        main(["--speeds", "--scenarios", "straight", "--seeds", "0"])
    assert exit_.value.code == 2
    assert "'straight' is not a speed plan" in capsys.readouterr().err
