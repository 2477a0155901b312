"""``smclab reproduce`` and the robustness benchmark: the quick ladders join the run queue,
and a robot's ``smclab bench`` rows in the results folder are kept and reported."""

import json

from smclab.experiments.bench import available_ladders, quick_bench_studies
from smclab.experiments.report import _timing_table
from smclab.experiments.rows import LAYOUT


def _bench_rows(folder, quick):
    folder.mkdir(parents=True)
    rows = [{"id": "pd-torque_step-0", "seed": 100 + k, "request": "robot: arm\n",
             "finished": f"2026-01-02T03:0{k}:00+00:00"} for k in range(3)]
    data = {"study": folder.name, "layout": LAYOUT, "quick": quick, "complete": True,
            "written": "2026-01-02T03:04:00+00:00", "tier": "default", "rows": rows}
    (folder / "rows.json").write_text(json.dumps(data))
    (folder / "ladder.yaml").write_text("the ladder smclab bench scored on\n")
    return data


def test_a_robots_bench_rows_are_kept_and_its_quick_ladder_is_not_run(tmp_path):
    fresh = [s.name for s in quick_bench_studies(tmp_path)]
    assert fresh and set(fresh) <= {f"bench-{name}" for name in available_ladders()}
    assert all((tmp_path / name / "ladder.yaml").is_file() for name in fresh)
    robot = fresh[0]
    out = tmp_path / "out"
    data = _bench_rows(out / robot, quick=False)
    lines = []
    assert robot not in [s.name for s in quick_bench_studies(out, progress=lines.append)]
    assert lines == [f"{robot}: 3 rows of `smclab bench` (written 2026-01-02T03:04:00+00:00) "
                     "are there; its quick ladder is not run"]
    assert (out / robot / "ladder.yaml").read_text() == "the ladder smclab bench scored on\n"
    assert (f"{robot}: 3 runs of `smclab bench`, the last finished 2026-01-02T03:02:00+00:00"
            in _timing_table([(robot, data)]))
    # A quick ladder's own rows are run again (resumed), not kept as the benchmark's.
    quick = tmp_path / "quick"
    _bench_rows(quick / robot, quick=True)
    assert robot in [s.name for s in quick_bench_studies(quick)]
