"""``smclab reproduce --quick``: the studies run, then the report renders from their rows."""

import json
import os
import re

from smclab.experiments.cli import main
from smclab.experiments.setups import available_setups
from smclab.experiments.study import available_studies, code_version, read_rows


def test_quick_reproduce_writes_one_report_with_every_setup(tmp_path, tool):
    dot = tool("dot", why="the report's diagrams need Graphviz", optional=True)
    assert main(["reproduce", "--quick", "--out", str(tmp_path), "--quiet"]) == 0
    report = (tmp_path / "report.md").read_text()
    papers = ("arm", "exo", "nao")  # a study each; every robot is a row of the matrix
    for name in papers:
        assert re.search(rf"^## {name}:", report, re.M), f"no section for {name}"
    for name in available_setups():
        assert re.search(rf"^\| {name} \| pd \| ", report, re.M), f"no matrix row for {name}"
    # The arm section puts the paper's MRSE beside ours.
    assert "0.001139" in report and "0.001629" in report
    # Each study left its rows, each row its resolved scenario.
    for name in available_studies():
        data = read_rows(tmp_path / name)
        assert data["quick"] and data["complete"] and data["rows"]
        assert all("robot: " in row["scenario"] for row in data["rows"])
    # Each setup's diagram is drawn (Graphviz) and every section's wall time is reported.
    index = json.loads((tmp_path / "diagrams" / "diagrams.json").read_text())
    for name in available_setups():
        if index["dot"]:
            assert re.search(rf"\(diagrams/{name}-\w+\.svg\)", report), f"no diagram of {name}"
    for name in (*papers, "matrix"):
        assert re.search(rf"^\| {name} \| \d+\.\d \| \d+\.\d \| \d\d:\d\d:\d\d \|", report,
                         re.M), f"no time for {name}"
    whole = json.loads((tmp_path / "reproduce.json").read_text())
    workers = min(2, os.cpu_count() or 1)  # smclab reproduce's default
    assert whole["tier"] == "quick" and whole["workers"] == workers
    assert whole["started"] < whole["finished"] and whole["cpu_s"] > 0 and whole["wall_s"] > 0
    assert (f"The whole `smclab reproduce` (quick tier, {workers} workers), started "
            f"{whole['started']}") in report
    # Each row records the code that computed it, so a re-run of this code does not redo it.
    assert {row["code"] for name in available_studies()
            for row in read_rows(tmp_path / name)["rows"]} == {code_version()}
    if dot is None:
        assert "Graphviz's `dot` is not installed here, so no diagram was drawn." in report
        assert not re.search(r"\(diagrams/", report)
    else:
        assert "<svg" in (tmp_path / "diagrams" / "nao-rise.svg").read_text()
    # Every figure the report links to exists.
    for link in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report):
        assert (tmp_path / link).is_file(), f"missing figure {link}"
    assert not list(tmp_path.rglob(".*.tmp*")) and not list(tmp_path.rglob(".*.png"))
    # The report renders again from the files alone, to the same text.
    before = report
    assert main(["report", str(tmp_path)]) == 0
    assert (tmp_path / "report.md").read_text() == before


def test_a_quick_reproduce_into_a_default_ones_folder_is_refused_in_one_line(tmp_path, capsys):
    record = tmp_path / "reproduce.json"
    record.write_text(json.dumps({"tier": "default"}))
    before = sorted(p.name for p in tmp_path.iterdir())
    assert main(["reproduce", "--quick", "--out", str(tmp_path), "--quiet"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "default reproduce" in err and "--out" in err
    # Nothing ran and nothing was written.
    assert sorted(p.name for p in tmp_path.iterdir()) == before
    assert json.loads(record.read_text()) == {"tier": "default"}
