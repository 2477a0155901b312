"""Studies as files: a YAML list of scenarios, run into one rows file, resumed, refused when
malformed."""

import json

import pytest

from smclab.diagrams.robots import robot_names
from smclab.experiments import run_queue as queue_module
from smclab.experiments import study as study_module
from smclab.experiments import study_job as job_module
from smclab.experiments.study import LAYOUT, load_study, read_rows, run_study, study_from_text
from smclab.systems.controllers.registry import laws as registered_laws

TINY = """
name: tiny
measures: arm
quick_duration: 0.05
runs:
  - id: rise
    scenario: {robot: arm, law: rise, duration: 0.2}
    files: true
  - id: twisting
    scenario: {robot: arm, law: twisting, duration: 0.2}
    seeds: [1, 2]
  - id: long
    scenario: {robot: arm, law: pd, duration: 0.2}
    quick: false
"""


def test_a_study_file_expands_seeds_and_quick_mode_shortens():
    study = study_from_text(TINY)
    assert [(r.id, r.seed) for r in study.runs] == [("rise", None), ("twisting", 1),
                                                   ("twisting", 2), ("long", None)]
    assert study.runs[1].scenario.seed == 1 and study.runs[1].folder == "twisting/seed-1"
    quick = study.selected(True)
    assert [r.id for r in quick] == ["rise", "twisting", "twisting"]
    assert all(r.scenario.duration == 0.05 for r in quick)
    assert [r.scenario.duration for r in study.selected(False)] == [0.2] * 4


@pytest.mark.parametrize("text, culprit", [
    ("name: x\nmeasures: arm\nruns: []\nrunz: 1", "unknown study key 'runz' (did you mean "
                                                  "'runs'?)"),
    ("name: x\nmeasures: nope\nruns: []", "unknown measures 'nope'"),
    ("name: x\nmeasures: arm\nruns:\n  - {id: a, scenario: {robot: arm, lw: pd}}",
     "study.runs[0].scenario"),
    ("name: x\nmeasures: arm\nruns:\n  - {id: a}\n  - {id: a}", "id must be unique"),
    ("name: x\nmeasures: arm\nruns:\n  - {id: a, file: true}", "did you mean 'files'"),
    ("name: x\nruns: []", "has no 'measures'"),
    ("name: x\nmeasures: arm", "has neither 'runs' nor 'grid'"),
    ("name: x\nmeasures: arm\ngrid: {robots: 3}", "study.grid.robots must be 'registered'"),
    ("name: x\nmeasures: arm\ngrid: {robot: [arm]}", "did you mean 'robots'"),
    ("name: x\nmeasures: arm\ngrid: {robots: [arm], laws: [pdd]}",
     "study.grid.laws: unknown law 'pdd'"),
])
def test_a_malformed_study_is_refused_in_one_line(text, culprit):
    with pytest.raises(ValueError, match=None) as error:
        study_from_text(text)
    assert culprit in str(error.value) and "\n" not in str(error.value)


def test_a_grid_is_every_pair_of_its_robots_and_laws():
    study = study_from_text("name: x\nmeasures: matrix\ngrid: {robots: [arm, ur5e], "
                            "laws: [pd, rise]}\nruns:\n  - {id: extra, scenario: {robot: exo}}")
    assert [r.id for r in study.runs] == ["arm-pd", "arm-rise", "ur5e-pd", "ur5e-rise", "extra"]
    assert [(r.scenario.robot, r.scenario.law) for r in study.runs[:4]] == [
        ("arm", "pd"), ("arm", "rise"), ("ur5e", "pd"), ("ur5e", "rise")]
    every = load_study("matrix")  # the grid, the NAO's TDE at the paper's gains, twisting kicked
    assert {r.id for r in every.runs} == {f"{robot}-{law}" for robot in robot_names()
                                          for law in registered_laws()} | {
                                              "nao-tde_paper", "nao-twisting-kicks"}


def test_the_shipped_studies_read():
    for name in study_module.available_studies():
        study = load_study(name)
        assert study.name == name and study.runs


def test_rows_hold_the_resolved_scenario_and_resume_skips_done_runs(tmp_path, monkeypatch):
    study = study_from_text(TINY)
    path = run_study(study, tmp_path, quick=True)
    data = read_rows(path)
    assert data["study"] == "tiny" and data["layout"] == LAYOUT and data["quick"]
    assert data["complete"] and [(r["id"], r["seed"]) for r in data["rows"]] == [
        ("rise", None), ("twisting", 1), ("twisting", 2)]
    rise = data["rows"][0]
    assert "law: rise" in rise["scenario"] and "period: 0.001" in rise["scenario"]
    assert rise["folder"] == "tiny/rise" and (tmp_path / "tiny/rise/run.npz").is_file()
    assert (tmp_path / "tiny/rise/tracking.png").is_file()
    assert data["rows"][1]["folder"] is None and rise["measures"]["law"] == "rise"
    assert "seed: 2" in data["rows"][2]["scenario"]
    # Resumed: nothing is run again; a changed scenario is.
    calls = []
    real = study_module.evaluate
    monkeypatch.setattr(queue_module, "evaluate",
                        lambda text, *a: calls.append(text) or real(text, *a))
    run_study(study, tmp_path, quick=True)
    assert calls == []
    changed = study_from_text(TINY.replace("rise, duration: 0.2}", "rise, duration: 0.2, "
                                           "gains: {ks: [20.0]}}"))
    run_study(changed, tmp_path, quick=True)
    assert len(calls) == 1 and "ks" in calls[0]
    assert read_rows(path)["rows"][0]["measures"]["gains"]["ks"] == 20.0


def test_a_partial_rows_file_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    study = study_from_text(TINY)
    checkpoint = tmp_path / "checkpoint.json"
    real = study_module.evaluate
    calls = []

    def dies_on_the_second(text, *args):
        calls.append(text)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return real(text, *args)

    monkeypatch.setattr(queue_module, "evaluate", dies_on_the_second)
    with pytest.raises(KeyboardInterrupt):
        run_study(study, tmp_path / "out", quick=True, checkpoint=checkpoint)
    partial = read_rows(checkpoint)
    assert not partial["complete"] and len(partial["rows"]) == 1
    (tmp_path / "out/tiny/rows.json").unlink()  # only the checkpoint is left
    calls.clear()
    monkeypatch.setattr(queue_module, "evaluate", lambda text, *a: calls.append(text)
                        or real(text, *a))
    data = read_rows(run_study(study, tmp_path / "out", quick=True, checkpoint=checkpoint))
    assert len(calls) == 2 and data["complete"] and len(data["rows"]) == 3


def test_a_study_runs_in_worker_processes(tmp_path):
    study = study_from_text(TINY)
    study.runs = study.runs[1:3]
    data = read_rows(run_study(study, tmp_path, quick=True, workers=2))
    assert sorted(r["seed"] for r in data["rows"]) == [1, 2]
    inline = read_rows(run_study(study, tmp_path / "inline", quick=True))
    assert ({r["seed"]: r["measures"] for r in data["rows"]}
            == {r["seed"]: r["measures"] for r in inline["rows"]})


def test_a_scenario_that_cannot_be_built_is_a_failure_row(tmp_path):
    study = study_from_text("name: bad\nmeasures: arm\nruns:\n  - id: a\n    scenario: "
                            "{robot: arm, law: pd, gains: {nope: [1.0]}, duration: 0.05}")
    row = read_rows(run_study(study, tmp_path))["rows"][0]
    assert row["measures"] is None and "nope" in row["failure"] and row["folder"] is None


@pytest.mark.parametrize("content", ['{"study": "x", "rows": []}',
                                     '{"study": "x", "layout": 0, "rows": []}', "[1"])
def test_rows_of_another_layout_are_refused(tmp_path, content):
    (tmp_path / "rows.json").write_text(content)
    with pytest.raises(ValueError) as error:
        read_rows(tmp_path)
    assert "\n" not in str(error.value)
    json.dumps(str(error.value))


def test_a_run_sets_its_own_quick_duration_and_a_bad_one_is_refused():
    text = TINY.replace("    files: true\n", "    files: true\n    quick_duration: 0.1\n", 1)
    quick = study_from_text(text).selected(True)
    assert [r.scenario.duration for r in quick] == [0.1, 0.05, 0.05]
    with pytest.raises(ValueError) as error:
        study_from_text(TINY.replace("quick_duration: 0.05", "quick_duration: -1"))
    assert "study.quick_duration" in str(error.value) and "\n" not in str(error.value)
    with pytest.raises(ValueError) as error:
        study_from_text(text.replace("quick_duration: 0.1", "quick_duration: soon"))
    assert "study.runs[0].quick_duration" in str(error.value)


def test_the_exo_study_walks_what_the_exo_comparison_walks():
    """Each run is the scenario ``exo_compare.compare`` builds (same gains, torso, gait, seed,
    model error; the Huang gait's SMC and ASTSMC with the shipped tuned set), the PD walks
    those of ``run("exo", "pd", ...)``; quick: PD 4 s at 0 %, SMC and ASTSMC 2 s at 30 %;
    default: no PD under the heavier model; full: every run."""
    from smclab.diagrams import dump_scenario, make_scenario
    from smclab.diagrams.robots.exo import ExoOptions
    from smclab.experiments.exo_tuned import HUANG_TUNED, load_tuned
    from smclab.tuning.costs import default_torso

    study, tuned = load_study("exo"), load_tuned(HUANG_TUNED)
    every = (0, 10, 20, 30)
    for quick, full, pd_levels, levels, laws in (
            (True, False, (0,), (30,), ("smc", "astsmc")),
            (False, False, every, every, ("smc", "astsmc")),
            (False, True, every, every, ("smc", "astsmc", "pd"))):
        duration = 2.0 if quick else 10.0
        want = {f"pd-d{level}": make_scenario("exo", "pd", duration=4.0 if quick else 10.0,
                                              disturbance=float(level), seed=0)
                for level in pd_levels}
        for gait, plan, laws_tuned in (("flat", None, {}), ("huang", "huang", tuned)):
            for law in laws:
                entry = laws_tuned.get(law)
                torso, gains = (entry.torso, entry.gains) if entry else (default_torso(), None)
                for level in levels:
                    want[f"{gait}-{law}-d{level}"] = make_scenario(
                        "exo", law, gains, options=ExoOptions(torso=torso), duration=duration,
                        disturbance=float(level), seed=0, scenario=plan, model_mass_error=0.2)
        got = {r.id: dump_scenario(r.scenario) for r in study.selected(quick, full)}
        assert got == {k: dump_scenario(v) for k, v in want.items()}


def test_an_exo_study_measures_its_runs_and_draws_the_figures(tmp_path):
    from smclab.experiments.report import Links
    from smclab.experiments.report_exo import render_exo

    flat = ("{robot: exo, law: LAW, disturbance: !Percent {percent: 30}, duration: 0.3, "
            "model_mass_error: 0.2}")
    text = ("name: exo\nmeasures: exo\nruns:\n"
            "  - {id: pd-d0, scenario: {robot: exo, law: pd, duration: 0.3}}\n"
            + "".join(f"  - {{id: flat-{law}-d30, files: true, scenario: "
                      f"{flat.replace('LAW', law)}}}\n" for law in ("smc", "astsmc")))
    data = read_rows(run_study(study_from_text(text), tmp_path))
    smc = data["rows"][1]["measures"]
    assert smc["law"] == "smc" and smc["duration"] == 0.3 and smc["model_mass_error"] == 0.2
    assert smc["rms"] > 0 and smc["eq6"] > 0 and not smc["fell"] and smc["walk"]["steps"] == 0
    for name in ("controls_d30.png", "zmp_d30.png", "rms.png"):
        assert (tmp_path / "exo" / name).is_file()
    section = render_exo(data["rows"], Links(tmp_path))
    assert f"| smc | 30 % | {smc['rms']:.4f} |" in section and "![Fig. 4 RMS](exo/rms.png)" \
        in section


TIERED = """
name: tiered
measures: arm
quick_duration: 0.05
runs:
  - id: smoke
    scenario: {robot: arm, law: rise, duration: 0.1}
  - id: main
    scenario: {robot: arm, law: twisting, duration: 0.1}
    quick: false
  - id: heavy
    scenario: {robot: arm, law: pd, duration: 0.1}
    full: true
"""


def test_the_three_tiers_select_quick_default_and_every_run():
    study = study_from_text(TIERED)
    assert [r.id for r in study.selected(True)] == ["smoke"]
    assert [r.id for r in study.selected(False, False)] == ["smoke", "main"]
    assert [r.id for r in study.selected(False, True)] == ["smoke", "main", "heavy"]
    assert study_module.TIERS == ("quick", "default", "full")


@pytest.mark.parametrize("flags, culprit", [
    ("full: 1", "study.runs[0].full must be true or false, got 1"),
    ("quick: yes please", "study.runs[0].quick must be true or false"),
    ("full: true, quick: true", "study.runs[0]: a run cannot be both quick and full"),
])
def test_bad_tier_flags_are_refused_in_one_line(flags, culprit):
    text = f"name: x\nmeasures: arm\nruns:\n  - {{id: a, scenario: {{robot: arm}}, {flags}}}"
    with pytest.raises(ValueError) as error:
        study_from_text(text)
    assert culprit in str(error.value) and "\n" not in str(error.value)


def test_a_default_run_keeps_the_full_tiers_rows_and_records_its_tier(tmp_path, monkeypatch):
    study = study_from_text(TIERED)
    fresh = read_rows(run_study(study, tmp_path / "default", full=False))
    assert [r["id"] for r in fresh["rows"]] == ["smoke", "main"]
    assert fresh["tier"] == "default" and fresh["complete"] and fresh["written"]
    assert fresh["workers"] == 1
    assert all(r["started"] <= r["finished"] and r["copied_from"] is None for r in fresh["rows"])
    assert all(r["wall_s"] > 0 and r["cpu_s"] > 0 for r in fresh["rows"])
    full = read_rows(run_study(study, tmp_path / "full"))
    assert [r["id"] for r in full["rows"]] == ["smoke", "main", "heavy"]
    assert full["tier"] == "full"
    calls = []
    monkeypatch.setattr(queue_module, "evaluate", lambda *a: calls.append(a))
    again = read_rows(run_study(study, tmp_path / "full", full=False))
    assert calls == [] and again["tier"] == "full"
    assert [r["id"] for r in again["rows"]] == ["smoke", "main", "heavy"]


SAME = """
name: NAME
measures: arm
runs:
  - id: first
    scenario: {robot: arm, law: rise, duration: 0.1}
  - id: again
    scenario: {robot: arm, law: rise, duration: 0.1}
    files: FILES
"""


def test_identical_requests_are_simulated_once_per_reproduce(tmp_path, monkeypatch):
    calls = []
    real = study_module.evaluate
    monkeypatch.setattr(queue_module, "evaluate",
                        lambda text, *a: calls.append(text) or real(text, *a))
    memo = {}
    one = study_from_text(SAME.replace("NAME", "one").replace("FILES", "false"))
    rows = read_rows(study_module.run_study_on(None, one, tmp_path, memo=memo))["rows"]
    assert len(calls) == 1 and rows[1]["copied_from"] == "one/first"
    assert rows[0]["measures"] == rows[1]["measures"] and rows[1]["wall_s"] == 0.0
    # Another study, the same request and measures: copied, its files too.
    two = study_from_text(SAME.replace("NAME", "two").replace("FILES", "true"))
    two.runs = two.runs[1:]
    assert study_module.run_study_on(None, two, tmp_path, memo=memo) and len(calls) == 2
    copied = study_from_text(SAME.replace("NAME", "three").replace("FILES", "true"))
    rows = read_rows(study_module.run_study_on(None, copied, tmp_path, memo=memo))["rows"]
    assert len(calls) == 2 and {r["copied_from"] for r in rows} == {"two/again"}
    assert (tmp_path / "three/again/run.npz").is_file()
    # Another measure function is another simulation.
    other = study_from_text(SAME.replace("NAME", "four").replace("FILES", "false")
                            .replace("measures: arm", "measures: matrix"))
    study_module.run_study_on(None, other, tmp_path, memo=memo)
    assert len(calls) == 3


class _RecordingExecutor:
    """Runs each submission at once and records its scenario's duration, in order."""

    def __init__(self):
        self.durations = []

    def submit(self, fn, item):
        import concurrent.futures

        from smclab.diagrams.scenario_files import scenario_from_text

        if item[0] == "run":  # ("run", k, (request text, measures, folder, figures))
            self.durations.append(scenario_from_text(item[2][0]).duration)
        future = concurrent.futures.Future()
        future.set_result(fn(item))
        return future


TWO = """
name: NAME
measures: arm
runs:
  - id: short
    scenario: {robot: arm, law: rise, duration: SHORT}
  - id: long
    scenario: {robot: arm, law: twisting, duration: 0.3}
"""


def test_the_studies_of_a_reproduce_share_one_queue_longest_first(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setattr(queue_module, "evaluate", lambda text, *a: calls.append(text) or {
        "scenario": text, "measures": {"n": len(calls)}, "diverged": None, "failure": None,
        "wall_s": 0.5})
    one = study_from_text(TWO.replace("NAME", "one").replace("SHORT", "0.1"))
    two = study_from_text(TWO.replace("NAME", "two").replace("SHORT", "0.2"))
    executor = _RecordingExecutor()
    paths = study_module.run_studies_on(executor, [one, two], tmp_path)
    # Both studies' runs in one queue, longest first; the long run both studies request
    # is simulated once and copied into the second study.
    assert executor.durations == [0.3, 0.2, 0.1] and len(calls) == 3
    first, second = (read_rows(p) for p in paths)
    assert first["complete"] and second["complete"]
    assert [r["id"] for r in second["rows"]] == ["short", "long"]
    assert second["rows"][1]["copied_from"] == "one/long"
    assert second["rows"][1]["measures"] == first["rows"][1]["measures"]
    assert [r["wall_s"] for r in second["rows"]] == [0.5, 0.0]  # a copy costs nothing
    assert study_module.horizon(one.runs[0].scenario) == 0.1
    # No duration: the robot's own (models/arm/robot.yaml: 10 s).
    assert study_module.horizon(one.runs[0].scenario.replace(duration=None)) == 10.0


FIGURES_OFF = """
name: NAME
measures: arm
runs:
  - id: data
    scenario: {robot: arm, law: rise, duration: 0.1}
    files: true
    figures: FIGURES
"""


def test_figures_false_saves_the_run_without_its_figures(tmp_path, monkeypatch):
    memo = {}
    bare = study_from_text(FIGURES_OFF.replace("NAME", "bare").replace("FIGURES", "false"))
    assert not bare.runs[0].figures and bare.runs[0].files
    row = read_rows(study_module.run_study_on(None, bare, tmp_path, memo=memo))["rows"][0]
    assert row["folder"] == "bare/data" and (tmp_path / "bare/data/run.npz").is_file()
    assert not list((tmp_path / "bare/data").glob("*.png"))
    # The same request wanting its figures cannot copy a run without them: it is simulated.
    calls = []
    real = study_module.evaluate
    monkeypatch.setattr(queue_module, "evaluate",
                        lambda text, *a: calls.append(a) or real(text, *a))
    drawn = study_from_text(FIGURES_OFF.replace("NAME", "drawn").replace("FIGURES", "true"))
    row = read_rows(study_module.run_study_on(None, drawn, tmp_path, memo=memo))["rows"][0]
    assert len(calls) == 1 and row["copied_from"] is None
    assert (tmp_path / "drawn/data/tracking.png").is_file()
    # ... and one without figures copies the one with them.
    again = study_from_text(FIGURES_OFF.replace("NAME", "again").replace("FIGURES", "false"))
    row = read_rows(study_module.run_study_on(None, again, tmp_path, memo=memo))["rows"][0]
    assert len(calls) == 1 and row["copied_from"] in {"bare/data", "drawn/data"}
    with pytest.raises(ValueError, match="figures must be true or false"):
        study_from_text(FIGURES_OFF.replace("NAME", "bad").replace("FIGURES", "0"))


def test_a_row_of_other_code_is_run_again_and_one_of_this_code_is_not(tmp_path, monkeypatch):
    from smclab.experiments.rows import code_version

    study = study_from_text(TIERED)
    first = read_rows(run_study(study, tmp_path, full=False))
    assert {r["code"] for r in first["rows"]} == {code_version()}
    assert len(code_version()) == 16 and code_version() == code_version()
    calls = []
    real = study_module.evaluate
    monkeypatch.setattr(queue_module, "evaluate",
                        lambda text, *a: calls.append(text) or real(text, *a))
    run_study(study, tmp_path, full=False)
    assert calls == []  # the same scenario, seed and code: nothing runs
    monkeypatch.setattr(job_module, "code_version", lambda: "another-code")
    again = read_rows(run_study(study, tmp_path, full=False))
    assert len(calls) == 2 and {r["code"] for r in again["rows"]} == {"another-code"}


def test_a_queue_runs_each_study_at_its_own_tier_and_its_side_jobs(tmp_path):
    from smclab.experiments.run_queue import RunQueue

    queue = RunQueue(None, tmp_path, workers=1)
    quick = queue.add(study_from_text(TIERED), quick=True)
    other = study_from_text(TIERED.replace("name: tiered", "name: other"))
    default = queue.add(other, full=False)
    marks = []
    queue.side(marks.append, "drawn")
    assert queue.run() == [quick, default] and marks == ["drawn"]
    assert read_rows(quick)["tier"] == "quick"
    assert [r["id"] for r in read_rows(quick)["rows"]] == ["smoke"]
    assert read_rows(default)["tier"] == "default"
    assert [r["id"] for r in read_rows(default)["rows"]] == ["smoke", "main"]
    # The quick smoke run (0.05 s) is not the default one (0.1 s): both were simulated.
    assert read_rows(default)["rows"][0]["copied_from"] is None


def test_one_simulation_serves_every_measure_of_its_resolved_scenario(tmp_path, monkeypatch):
    calls = []
    real = study_module.evaluate
    monkeypatch.setattr(queue_module, "evaluate",
                        lambda text, measures, *a: calls.append(measures)
                        or real(text, measures, *a))
    # The same run, once requested with the arm's default period spelled out and saving its
    # files, once bare and measured by the matrix's measure function.
    arm = study_from_text(SAME.replace("NAME", "arm").replace("FILES", "true")
                          .replace("duration: 0.1}\n    files", "duration: 0.1, period: 0.001}"
                                   "\n    files"))
    matrix = study_from_text(SAME.replace("NAME", "matrix").replace("FILES", "false")
                             .replace("measures: arm", "measures: matrix"))
    paths = study_module.run_studies_on(None, [arm, matrix], tmp_path)
    assert calls == [("arm", "matrix")]
    rows = {(p.parent.name, r["id"]): r for p in paths for r in read_rows(p)["rows"]}
    assert rows[("arm", "again")]["copied_from"] is None
    assert rows[("arm", "again")]["folder"] == "arm/again"
    assert rows[("arm", "first")]["copied_from"] == "arm/again"
    assert {r["copied_from"] for k, r in rows.items() if k[0] == "matrix"} == {"arm/again"}
    # Each row holds its own measure function's measures, as a separate evaluation gives.
    alone = real(rows[("matrix", "first")]["request"], "matrix")
    assert rows[("matrix", "first")]["measures"] == alone["measures"]
    assert rows[("arm", "first")]["measures"]["law"] == "rise"
    assert "rms" in rows[("matrix", "again")]["measures"]
