"""The report renders from rows alone, and its conclusions follow the numbers: fabricated rows
change the sentences."""

import copy
import json

import pytest

from smclab.experiments.cli import main
from smclab.experiments.report import Links, render, render_arm, render_matrix
from smclab.experiments.study import LAYOUT

GAINS = {"rise": {"ks": 25.32, "beta1": 16.7, "alpha1": 4.0, "alpha2": 29.3},
         "twisting": {"c1": 32.0, "c2": 18.2}}


def _measures(law, chattering, rms):
    return {"law": law, "gains": GAINS[law], "horizon": 3.0, "period": 0.001,
            "plant_time_step": 0.001, "mrse": {"0": 0.15, "1": 0.028},
            "rms_after_1s": rms, "chattering": chattering}


def arm_rows(*, twisting_rms=(0.597, 8.9e-4, 1.3e-3), chattering=(900.0, 123000.0),
             required_peak=(40.1, 18.4, 4.2), required_above=(0.83, 0.29, 0.0)):
    """Rows shaped like the arm study's, with the numbers that its conclusions read."""
    rise = _measures("rise", chattering[0], [0.03, 0.016, 0.005])
    rise["stability"] = {"period": 0.001, "m11": 4.22, "m_max": 5.25, "alone": 7.63,
                         "coupled": 5.84, "routh_alone": 7.93, "routh_coupled": 6.05,
                         "radius": 0.99937}
    twisting = _measures("twisting", chattering[1], list(twisting_rms))
    twisting["twisting"] = {
        "c1_minus_c2": 13.8, "c1_plus_c2": 50.2, "gravity_peak": [38.8, 19.0, 4.4],
        "gravity_above_low": [1.0, 0.31, 0.0], "required_peak": list(required_peak),
        "required_above_low": list(required_above), "rms_after_1s": list(twisting_rms),
        "joint1_mean_per_second": [0.5, 0.56, 0.63] if twisting_rms[0] > 0.05
        else [0.001, -0.001, 0.0005]}
    return [{"id": law, "seed": None, "request": "", "scenario": "", "measures": m,
             "folder": f"arm/{law}", "diverged": None, "failure": None, "wall_s": 1.0}
            for law, m in (("rise", rise), ("twisting", twisting))]


def test_the_twisting_paragraph_says_joint1_falls_behind_only_when_it_does(tmp_path):
    links = Links(tmp_path)
    behind = render_arm(arm_rows(), links)
    assert "Joint 1 needs more for most of the reference, so it falls behind" in behind
    assert "cannot hold joint 1 against gravity" in behind
    tracks = render_arm(arm_rows(twisting_rms=(1e-3, 8.9e-4, 1.3e-3)), links)
    assert "falls behind" not in tracks and "cannot hold joint 1" not in tracks
    assert "Joint 1 does not fall behind in this run" in tracks


def test_the_convergence_condition_sentence_is_computed(tmp_path):
    fails = render_arm(arm_rows(), Links(tmp_path))
    assert "convergence condition (`c1 - c2` above the torque the reference needs) on " \
           "joints 1, 2" in fails
    holds = render_arm(arm_rows(required_peak=(12.0, 10.0, 4.2), required_above=(0.0,) * 3),
                       Links(tmp_path))
    assert "convergence condition holds" in holds and "needs) on" not in holds


@pytest.mark.parametrize("chattering, ratio, sentence", [
    ((900.0, 123000.0), "**137x**", "twisting's control varies more"),
    ((1000.0, 1000.0), "**1x**", "the two controls vary alike"),
    ((10000.0, 1000.0), "**0x**", "RISE's control varies more than twisting's"),
])
def test_the_chattering_sentence_follows_the_ratio(tmp_path, chattering, ratio, sentence):
    text = render_arm(arm_rows(chattering=chattering), Links(tmp_path))
    assert f"twisting / RISE: {ratio}: {sentence}" in text


def test_the_matrix_renders_falls_failures_and_divergences(tmp_path):
    good = {"duration": 2.0, "rms": 0.0123, "chattering": 500.0, "fell": True,
            "fall_time": 1.42, "distance": 0.116}
    rows = [{"id": "nao-smc", "measures": good, "diverged": None, "failure": None},
            {"id": "arm-tde", "measures": None, "diverged": None, "failure": "needs a model",
             "request": "duration: 2.0\n"},
            {"id": "exo-rise", "measures": dict(good, fell=False), "failure": None,
             "diverged": {"message": "joint speed beyond bound\nmore"}}]
    text = render_matrix(rows, Links(tmp_path))
    assert "| nao | smc | 2 | 0.0123 | 500 | yes, at 1.42 s | 0.116 |" in text
    assert "| arm | tde | 2 | failed: needs a model |" in text
    assert "| exo | rise | 2 | failed: joint speed beyond bound |" in text


def _write(folder, name, rows, layout=LAYOUT):
    (folder / name).mkdir(parents=True, exist_ok=True)
    data = {"study": name, "layout": layout, "quick": True, "complete": True, "rows": rows}
    if layout is None:
        del data["layout"]
    (folder / name / "rows.json").write_text(json.dumps(data))


def test_smclab_report_renders_the_rows_without_simulating(tmp_path, monkeypatch):
    import importlib

    def no_simulation(*args, **kwargs):
        raise AssertionError("the report simulated")

    monkeypatch.setattr(importlib.import_module("smclab.diagrams.simulate"), "advance",
                        no_simulation)
    _write(tmp_path, "arm", arm_rows())
    assert main(["report", str(tmp_path)]) == 0
    report = (tmp_path / "report.md").read_text()
    assert "## arm: RISE vs twisting" in report and "(quick mode" in report
    assert "| arm | 2.0 |" in report and "No tuning results found" in report
    # The numbers change, the report does.
    rows = copy.deepcopy(arm_rows(twisting_rms=(1e-3, 8.9e-4, 1.3e-3)))
    _write(tmp_path, "arm", rows)
    assert render(tmp_path) != report and "does not fall behind" in render(tmp_path)


@pytest.mark.parametrize("layout", [None, 0, 2])
def test_smclab_report_refuses_rows_of_another_layout_in_one_line(tmp_path, capsys, layout):
    _write(tmp_path, "arm", arm_rows(), layout=layout)
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "layout" in err and "Traceback" not in err
    assert not (tmp_path / "report.md").exists()


def test_smclab_report_on_a_folder_without_rows_exits_2(tmp_path, capsys):
    assert main(["report", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no study results" in err


def test_the_timing_table_says_each_sections_tier_workers_and_full_runs(tmp_path):
    (tmp_path / "exo").mkdir()
    rows = [{"id": "pd-d0", "seed": None, "request": "robot: exo\n", "scenario": "",
             "measures": None, "folder": None, "diverged": None, "failure": "x",
             "wall_s": 2.5, "cpu_s": 2.0, "started": "2026-01-02T03:04:00+00:00",
             "finished": "2026-01-02T03:04:05+00:00"},
            {"id": "pd-d10", "seed": None, "request": "robot: exo\n", "scenario": "",
             "measures": None, "folder": None, "diverged": None, "failure": "x",
             "wall_s": 4.0, "cpu_s": 3.5, "started": "2026-01-02T03:04:03+00:00",
             "finished": "2026-01-02T03:04:09+00:00"}]
    data = {"study": "exo", "layout": LAYOUT, "quick": False, "complete": True,
            "written": "2026-01-02T03:04:10+00:00", "tier": "default", "workers": 2,
            "rows": rows}
    (tmp_path / "exo" / "rows.json").write_text(json.dumps(data))
    report = render(tmp_path)
    # Summed wall and CPU time, the first start, the last end and the 9 s between them.
    assert ("| exo | 6.5 | 5.5 | 03:04:00 | 03:04:09 | 9 | 2 | default | 2 | "
            "2026-01-02T03:04:10+00:00 |") in report
    assert "exo not run (8 runs)." in report and "The whole `smclab reproduce`" not in report
    rows.append(dict(rows[0], id="flat-pd-d10"))
    (tmp_path / "exo" / "rows.json").write_text(json.dumps(data))
    assert ("exo 1 of 8 runs, the last finished 2026-01-02T03:04:05+00:00."
            in render(tmp_path))
    # A rows file without CPU times shows none; reproduce.json gives the whole run's times.
    for row in rows:
        del row["cpu_s"]
    (tmp_path / "exo" / "rows.json").write_text(json.dumps(data))
    (tmp_path / "reproduce.json").write_text(json.dumps({
        "tier": "default", "workers": 2, "started": "2026-01-02T03:03:58+00:00",
        "finished": "2026-01-02T03:04:10+00:00", "wall_s": 12.0, "cpu_s": 20.5}))
    report = render(tmp_path)
    assert "| exo | 9.0 | - | 03:04:00 |" in report
    assert ("The whole `smclab reproduce` (default tier, 2 workers), started "
            "2026-01-02T03:03:58+00:00: 12.0 s wall up to this report, 20.5 s CPU") in report
