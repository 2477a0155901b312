"""The report's diagram pictures: Drake's Graphviz export of the loop that runs, drawn by dot."""

import shutil

import pytest

from smclab.diagrams import build_closed_loop, make_scenario
from smclab.experiments import pictures

needs_dot = pytest.mark.skipif(shutil.which("dot") is None, reason="graphviz is not installed")


@needs_dot
def test_the_picture_is_the_built_diagram(tmp_path):
    loop = build_closed_loop(make_scenario("arm", "twisting", duration=1.0))
    path = pictures.diagram_svg(loop.diagram, tmp_path / "arm.svg")
    svg = path.read_text()
    assert svg.lstrip().startswith("<?xml") and "<svg" in svg
    for name in ("plant", "scene_graph", "reference", "controller", "disturbance"):
        assert f"name={name}" in svg, name


def test_without_dot_the_section_says_so_and_links_nothing(tmp_path, monkeypatch):
    monkeypatch.setattr(pictures.shutil, "which", lambda name: None)
    section = pictures.diagrams_section(tmp_path)
    assert "not installed" in section and "](" not in section
    with pytest.raises(FileNotFoundError, match="graphviz"):
        pictures.render_svg(build_closed_loop(make_scenario("arm", "rise", duration=1.0)).diagram)
