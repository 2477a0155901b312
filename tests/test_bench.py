"""The robustness benchmark: ladder files, scoring on fabricated rows, a tiny real bench."""

import json

import pytest

from smclab.experiments.bench import (
    Criterion,
    Ladder,
    available_ladders,
    bench_study,
    ladder_from_text,
    ladder_text,
    load_ladder,
    score,
)
from smclab.experiments.cli import main
from smclab.systems.controllers.registry import laws

CATEGORIES = {"arm": {"model_error", "noise", "quantisation", "torque_noise", "torque_step",
                      "delay", "friction", "pushes"},
              "exo": {"model_error", "noise", "quantisation", "delay", "ground", "friction",
                      "pushes"}}
CATEGORIES["ur5e"], CATEGORIES["nao"] = CATEGORIES["arm"], CATEGORIES["exo"]


@pytest.mark.parametrize("robot", ["arm", "ur5e", "exo", "nao"])
def test_shipped_ladders_read(robot):
    assert robot in available_ladders()
    ladder = load_ladder(robot)
    assert ladder.robot == robot
    assert len(ladder.tuning_seeds) + len(ladder.heldout_seeds) >= 10
    assert not set(ladder.tuning_seeds) & set(ladder.heldout_seeds)
    assert set(ladder.categories) == CATEGORIES[robot]
    for category in ladder.categories.values():
        assert len(category["levels"]) >= 5
        assert category["levels"][0] == {} and category["values"][0] == 0.0
        assert category["values"] == sorted(category["values"])
    walker = robot in ("exo", "nao")
    assert ladder.criterion.no_fall == walker and bool(ladder.criterion.targets) == walker
    chosen = ladder.laws or list(laws())[-2:]  # two keep the test short
    study = bench_study(ladder, laws=chosen)
    levels = sum(len(c["levels"]) for c in ladder.categories.values())
    assert len(study.runs) == len(chosen) * levels * len(ladder.heldout_seeds)
    assert study.name == f"bench-{robot}"
    run = study.runs[-1]
    assert run.id == f"{chosen[-1]}-pushes-{len(ladder.categories['pushes']['levels']) - 1}"
    assert run.scenario.pushes.impulse == ladder.categories["pushes"]["values"][-1]
    assert run.seed == ladder.heldout_seeds[-1]
    small = bench_study(ladder, laws=["pd"], categories=["delay"], seeds=2, levels=2)
    assert [(r.id, r.seed) for r in small.runs] == [
        (f"pd-delay-{i}", s) for i in (0, 1) for s in ladder.heldout_seeds[:2]]
    assert small.runs[0].scenario.duration == ladder.duration
    # Level 0 is one scenario in every category, so the study simulates it once per seed.
    first = {str(r.scenario) for r in study.runs if r.id.endswith("-0")}
    assert len(first) == len(chosen) * len(ladder.heldout_seeds)


GOOD = """
robot: arm
criterion: {description: "d", settling_time: 0.2, rms_threshold: 2.0}
duration: 0.5
tuning_seeds: [1]
heldout_seeds: [11, 12]
categories:
  torque_noise:
    values: [0, 1]
    levels: [{}, {actuators: [!TorqueNoise {std: 1.0}]}]
"""


@pytest.mark.parametrize("change, culprit", [
    (("duration: 0.5", "duraton: 0.5"), "did you mean 'duration'"),
    (("std: 1.0", "sdt: 1.0"), "levels[1]"),
    (("!TorqueNoise", "!TorqueNois"), "unknown type"),
    (("tuning_seeds: [1]", "tuning_seeds: [11]"), "both tuning and held-out"),
    (("settling_time: 0.2", "settling_time: 0.5"), "settling_time"),
    (("values: [0, 1]", "values: [0]"), "values must be a list of 2"),
    (("heldout_seeds: [11, 12]", "heldout_seeds: []"), "heldout_seeds"),
    (("torque_noise:", "Torque-Noise:"), "category's name"),
    (("robot: arm", "robot: arm\npass_share: 1.5"), "pass_share"),
])
def test_bad_ladders_are_refused_in_one_line(change, culprit):
    good = ladder_from_text(GOOD)
    assert good.categories["torque_noise"]["values"] == [0.0, 1.0]
    assert len(bench_study(good).runs) == len(laws()) * 2 * 2  # every law by default
    with pytest.raises(ValueError) as error:
        ladder_from_text(GOOD.replace(*change), where="bad.yaml")
    message = str(error.value)
    assert "\n" not in message and culprit in message and "bad.yaml" in message


def test_unknown_robot_law_category_and_seeds_are_refused(tmp_path, capsys):
    (tmp_path / "tiny.yaml").write_text(GOOD)
    tiny = str(tmp_path / "tiny.yaml")
    for argv, culprit in ((["bench", "nosuch"], "no benchmark ladder"),
                          (["bench", tiny, "--laws", "pd,nosuch"], "unknown law 'nosuch'"),
                          (["bench", tiny, "--laws", "pd,"], "--laws expects"),
                          (["bench", tiny, "--categories", "delay"], "unknown category"),
                          (["bench", tiny, "--seeds", "3"], "--seeds must be in 1..2"),
                          (["bench", tiny, "--seeds", "0"], "--seeds must be >= 1"),
                          (["bench", tiny, "--workers", "2", "--dask", "local"], "not allowed")):
        assert main([*argv, "--out", str(tmp_path / "out")]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and culprit in err, (argv, err)
    assert not (tmp_path / "out" / "bench-arm" / "rows.json").exists()


def _ladder(pass_share=0.9):
    """Category ``a`` of 3 levels and ``b`` of 2; success: RMS <= 0.1 over t >= 1 s."""
    return Ladder(robot="arm", criterion=Criterion("d", 1.0, 0.1), duration=2.0,
                  tuning_seeds=[0], heldout_seeds=list(range(1, 11)), pass_share=pass_share,
                  categories={"a": {"description": "", "axis": "", "values": [0, 1, 2],
                                    "levels": [{}, {}, {}]},
                              "b": {"description": "", "axis": "", "values": [0, 1],
                                    "levels": [{}, {}]}})


def _row(law, category, level, seed, ok, kind="measured"):
    """A fabricated row: RMS 0.05 (a success) or 0.5 over t >= 1 s; the RMS over t >= 0 s
    is always a failure, so a row scored on the wrong window fails."""
    windows = {"0": {"rms": [1.0], "chattering": 1.0}, "0.5": {"rms": [1.0], "chattering": 1.0},
               "1": {"rms": [0.05 if ok else 0.5], "chattering": 2.0},
               "1.5": {"rms": [0.05 if ok else 0.5], "chattering": 3.0}}
    row = {"id": f"{law}-{category}-{level}", "seed": seed, "diverged": None, "failure": None,
           "measures": {"duration": 2.0, "windows": windows}}
    if kind == "diverged":
        row["diverged"] = {"message": "joint speed beyond the bound"}
    elif kind == "failure":
        row |= {"measures": None, "failure": "cannot build"}
    return row


def _fabricated():
    """Law ``x``: a: level 0 10/10, level 1 9/10 (seed 10 diverges), level 2 8/10 (seed 9
    fails, seed 10 cannot be built); b: level 0 10/10, level 1 0/10 -> a 2/3, b 1/2, overall
    7/12. Law ``y-z`` (a law name with a dash): every seed succeeds everywhere but its
    level b-1 rows are missing (failures) -> a 1, b 1/2."""
    rows = []
    for seed in range(1, 11):
        rows += [_row("x", "a", 0, seed, True),
                 _row("x", "a", 1, seed, seed != 10, "diverged" if seed == 10 else "measured"),
                 _row("x", "a", 2, seed, seed < 9, "failure" if seed == 10 else "measured"),
                 _row("x", "b", 0, seed, True), _row("x", "b", 1, seed, False),
                 _row("y-z", "a", 0, seed, True), _row("y-z", "a", 1, seed, True),
                 _row("y-z", "a", 2, seed, True), _row("y-z", "b", 0, seed, True)]
    rows.append(_row("y-z", "b", 1, 1, True))  # the level exists through one seed's row
    return rows


def test_scores_of_fabricated_rows_match_hand_computation():
    scores = score(_fabricated(), _ladder())
    x = scores["x"]
    assert x["categories"]["a"]["success"] == pytest.approx([1.0, 0.9, 0.8])
    assert x["categories"]["a"]["passed"] == [True, True, False]
    assert x["categories"]["a"]["score"] == pytest.approx(2 / 3)
    assert x["categories"]["b"]["score"] == pytest.approx(1 / 2)
    assert x["overall"]["score"] == pytest.approx(7 / 12)
    # b's levels are all-or-nothing on every seed, so their interval collapses. On a, a
    # resample drawing seed 10 twice or more (probability 1 - 0.9^10 - 0.9^9 = 0.26) fails
    # levels 1 and 2 (1/3); one drawing seeds 9 and 10 at most once in all (0.8^10 + 2 0.8^9
    # = 0.38) passes every level (1): both beyond 2.5 %, so the interval is [1/3, 1].
    assert x["categories"]["b"]["interval"] == pytest.approx([0.5, 0.5])
    assert x["categories"]["a"]["interval"] == pytest.approx([1 / 3, 1.0])
    assert x["overall"]["interval"] == pytest.approx([5 / 12, 9 / 12])
    y = scores["y-z"]
    assert y["categories"]["a"]["score"] == 1.0
    assert y["categories"]["a"]["interval"] == [1.0, 1.0]
    assert y["categories"]["b"]["success"] == pytest.approx([1.0, 0.1])
    assert y["overall"]["score"] == pytest.approx(0.75)
    # Pure and seeded: the same rows give the same intervals.
    assert score(_fabricated(), _ladder()) == scores
    # A lower bar passes a's level 2 (8/10) as well.
    assert score(_fabricated(), _ladder(pass_share=0.8))["x"]["categories"]["a"]["score"] == 1.0


def test_a_quick_run_is_scored_on_its_second_half():
    row = _row("x", "a", 0, 1, True)
    row["measures"]["duration"] = 1.0  # the window is t >= 0.5 s, where the RMS is 1.0
    assert score([row], _ladder())["x"]["categories"]["a"]["success"] == [0.0]


def test_tiny_bench_writes_rows_and_bench_md_and_resumes(tmp_path, capsys):
    ladder = tmp_path / "tiny.yaml"
    ladder.write_text(GOOD.replace("categories:", """categories:
  noise:
    values: [0, 0.01]
    levels: [{}, {sensors: [{position_std: 0.01, velocity_std: 0.1}]}]"""))
    out = tmp_path / "out"
    argv = ["bench", str(ladder), "--laws", "pd,smc", "--out", str(out)]
    assert main(argv) == 0
    printed = capsys.readouterr().out
    assert "(16/16)" in printed
    folder = out / "bench-arm"
    data = json.loads((folder / "rows.json").read_text())
    assert data["complete"] and len(data["rows"]) == 16
    assert {r["id"] for r in data["rows"]} == {f"{law}-{c}-{i}" for law in ("pd", "smc")
                                               for c in ("noise", "torque_noise") for i in (0, 1)}
    assert all(r["measures"]["windows"]["0"]["rms"] for r in data["rows"])
    text = (folder / "bench.md").read_text()
    assert "| pd |" in text and "| smc |" in text and "![success against level](success.png)" \
        in text
    assert all((folder / name).exists()
               for name in ("leaderboard.png", "success.png", "chattering.png"))
    assert "(leaderboard.png)" in text
    assert (folder / "ladder.yaml").read_text() == ladder_text(str(ladder))[0]
    # Again: every row is there, nothing runs, the rows are the same.
    assert main(argv) == 0
    assert "/16)" not in capsys.readouterr().out
    assert json.loads((folder / "rows.json").read_text())["rows"] == data["rows"]
    # smclab report renders the bench-* section with links into the study's folder.
    assert main(["report", str(out)]) == 0
    report = (out / "report.md").read_text()
    assert "Robustness benchmark: arm" in report and "(bench-arm/success.png)" in report
    assert "(bench-arm/leaderboard.png)" in report


def test_the_model_error_ladder_changes_the_plant_for_a_model_free_law():
    from smclab.diagrams import build_closed_loop, simulate

    study = bench_study(load_ladder("arm"), laws=["rise"], categories=["model_error"], seeds=1)
    none, worst = study.runs[0], study.runs[-1]
    controls = [simulate(build_closed_loop(run.scenario.replace(duration=0.2)),
                         progress=False).control for run in (none, worst)]
    assert worst.scenario.plant_mass_error == 1.0 and worst.scenario.model_mass_error == 0.0
    assert abs(controls[0] - controls[1]).max() > 1.0  # N m: RISE meets the heavier arm


@pytest.mark.parametrize("robot", ["arm", "ur5e"])
def test_a_quick_bench_still_scores_the_torque_step(robot):
    ladder = load_ladder(robot)
    quick = bench_study(ladder, laws=["pd"], categories=["torque_step"], seeds=1).selected(True)
    horizon = quick[-1].scenario.duration
    settling = min(ladder.criterion.settling_time, horizon / 2)
    step = quick[-1].scenario.actuators[0].times[0]
    assert horizon == ladder.quick_duration and settling < step < horizon


WALKER = Criterion("no fall, ZMP inside", 1.0, None, no_fall=True,
                   targets={"zmp_inside_share": [0.95, "min"], "torso_roll_max": [0.05, "max"]})


@pytest.mark.parametrize("walk, ok", [
    ({"fell": False, "zmp_inside_share": 0.97, "torso_roll_max": 0.01}, True),
    ({"fell": True, "zmp_inside_share": 0.97, "torso_roll_max": 0.01}, False),
    ({"fell": False, "zmp_inside_share": 0.94, "torso_roll_max": 0.01}, False),
    ({"fell": False, "zmp_inside_share": 0.97, "torso_roll_max": 0.06}, False),
    ({"fell": False, "zmp_inside_share": None, "torso_roll_max": 0.01}, False),
    ({"fell": False, "torso_roll_max": 0.01}, False),
    ({"zmp_inside_share": 0.97, "torso_roll_max": 0.01}, False),  # no fall test recorded
])
def test_a_walker_row_succeeds_without_a_fall_and_within_its_targets(walk, ok):
    from smclab.experiments.bench import row_success

    row = _row("x", "a", 0, 1, False)  # its RMS fails, but a walker's criterion has none
    row["measures"]["walk"] = walk
    assert row_success(row, WALKER) is ok
    assert row_success(row | {"diverged": {"message": "x"}}, WALKER) is False


@pytest.mark.parametrize("change, culprit", [
    ("targets: {zmp_insde_share: [0.9, min]}", "did you mean 'zmp_inside_share'"),
    ("targets: {zmp_inside_share: [0.9, least]}", "zmp_inside_share must be"),
    ("no_fall: 1", "no_fall"),
    ("targets: {}", "tests nothing"),
])
def test_bad_walker_criteria_are_refused(change, culprit):
    text = GOOD.replace('rms_threshold: 2.0}', 'rms_threshold: null, ' + change + '}')
    with pytest.raises(ValueError, match=culprit):
        ladder_from_text(text)


def test_a_walker_bench_row_measures_the_fall_and_the_zmp():
    from smclab.diagrams.scenario_files import dump_scenario
    from smclab.experiments.study import evaluate

    ladder = load_ladder("exo")
    run = bench_study(ladder, laws=["pd"], categories=["pushes"], seeds=1).runs[-1]
    out = evaluate(dump_scenario(run.scenario.replace(duration=2.0)), "bench", None)
    walk = out["measures"]["walk"]
    assert walk["fell"] is False and walk["fall_time"] is None
    assert walk["zmp_inside_share"] == pytest.approx(1.0 - walk["zmp_outside_share"])
    assert 0.0 <= walk["zmp_inside_share"] <= 1.0


def test_a_ladder_run_on_some_levels_is_scored_on_those():
    rows = [_row("x", "a", level, seed, level == 0 or seed < 10)
            for level in (0, 2) for seed in range(1, 11)]
    entry = score(rows, _ladder())["x"]["categories"]["a"]
    assert entry["levels"] == [0, 2] and entry["success"] == pytest.approx([1.0, 0.9])
    assert entry["passed"] == [True, True] and entry["score"] == 1.0  # level 1 was not run


def test_the_arm_quick_ladder_is_six_laws_on_every_category_at_two_levels():
    from smclab.experiments.bench import quick_bench

    ladder = load_ladder("arm")
    runs = quick_bench(ladder).selected(True)
    assert {r.id.rsplit("-", 1)[1] for r in runs} == {"0", "3"}
    assert {r.seed for r in runs} == set(ladder.heldout_seeds[:2])
    assert {r.id.split("-")[0] for r in runs} == {"pd", "smc", "astsmc", "tde", "rise", "twisting"}
    assert all(r.scenario.duration == ladder.quick_duration for r in runs)
    # Level 0 is shared: 1 + 8 categories' level 3 per law and seed are simulated.
    assert len({str(r.scenario) for r in runs}) == 6 * (1 + 8) * 2
    assert quick_bench(load_ladder("exo")) is None


@pytest.mark.parametrize("quick, culprit", [
    ("{levls: [0]}", "did you mean 'levels'"),
    ("{laws: [nope]}", "unknown law 'nope'"),
    ("{categories: [nope]}", "unknown category 'nope'"),
    ("{seeds: 5}", "--seeds must be in 1..2"),
])
def test_bad_quick_ladders_are_refused(quick, culprit):
    with pytest.raises(ValueError, match=culprit):
        ladder_from_text(GOOD + f"quick: {quick}\n")


def test_a_bench_scores_the_same_on_two_workers_and_a_dask_local_cluster(tmp_path):
    from smclab.experiments.study import read_rows

    ladder = tmp_path / "tiny.yaml"
    ladder.write_text(GOOD)
    scores, measures = {}, {}
    for name, extra in {"workers": ["--workers", "2"], "dask": ["--dask", "local"]}.items():
        out = tmp_path / name
        assert main(["bench", str(ladder), "--laws", "smc", "--out", str(out), "--quiet"]
                    + extra) == 0
        rows = read_rows(out / "bench-arm" / "rows.json")["rows"]
        scores[name] = score(rows, ladder_from_text(ladder.read_text()))
        measures[name] = sorted((r["id"], r["seed"], json.dumps(r["measures"])) for r in rows)
    assert measures["workers"] == measures["dask"]
    assert scores["workers"] == scores["dask"]


def test_reproduce_runs_the_quick_ladders_and_renders_them(tmp_path, monkeypatch):
    import smclab.experiments.bench as bench_module
    import smclab.experiments.pictures as pictures
    import smclab.experiments.study as study_module
    from smclab.experiments.reproduce import reproduce

    ladder = tmp_path / "tiny.yaml"
    ladder.write_text(GOOD + "quick: {laws: [pd], levels: [1], seeds: 1}\n")
    monkeypatch.setattr(study_module, "available_studies", lambda: [])
    monkeypatch.setattr(pictures, "draw_diagrams", lambda out: None)
    monkeypatch.setattr(bench_module, "available_ladders", lambda: [str(ladder)])
    path = reproduce(tmp_path / "out", quick=True, workers=1, quiet=True)
    rows = study_module.read_rows(tmp_path / "out" / "bench-arm" / "rows.json")["rows"]
    assert [(r["id"], r["seed"]) for r in rows] == [("pd-torque_noise-1", 11)]
    report = path.read_text()
    assert "## Robustness benchmark: arm" in report
    assert "(bench-arm/leaderboard.png)" in report
