"""``smclab reproduce --quick``: the main job end to end, every setup's section in one report."""

import re

from smclab.experiments.cli import main
from smclab.experiments.setups import available_setups


def test_quick_reproduce_writes_one_report_with_every_setup(tmp_path, tool):
    dot = tool("dot", why="the report's diagrams need Graphviz", optional=True)
    assert main(["reproduce", "--quick", "--out", str(tmp_path), "--quiet"]) == 0
    report = (tmp_path / "report.md").read_text()
    for name in available_setups():
        assert re.search(rf"^## {name}:", report, re.M), f"no section for {name}"
    # The arm section puts the paper's MRSE beside ours.
    assert "0.001139" in report and "0.001629" in report
    # Every section's wall time is reported.
    for name in available_setups():
        assert re.search(rf"^\| {name} \| \d+\.\d \|$", report, re.M), f"no time for {name}"
    # Each setup's diagram is drawn by Graphviz; without it the section says so.
    if dot is None:
        assert "Graphviz's `dot` is not installed here, so no diagram was drawn." in report
        assert not re.search(r"\(diagrams/", report)
    else:
        for name in available_setups():
            assert re.search(rf"\(diagrams/{name}-\w+\.svg\)", report), f"no diagram of {name}"
        assert "<svg" in (tmp_path / "diagrams" / "nao-rise.svg").read_text()
    # Every figure the report links to exists.
    for link in re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report):
        assert (tmp_path / link).is_file(), f"missing figure {link}"
    assert not list(tmp_path.rglob(".*.tmp*")) and not list(tmp_path.rglob(".*.png"))
