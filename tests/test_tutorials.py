"""Every tutorial notebook runs top to bottom (in quick mode: ``SMCLAB_QUICK=1``, short
horizons), and is stored without outputs."""

import re
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

TUTORIALS = Path(__file__).resolve().parents[1] / "tutorials"
NOTEBOOKS = sorted(TUTORIALS.glob("*.ipynb"))


def test_the_tutorials_are_there():
    names = {path.stem for path in NOTEBOOKS}
    assert {"01_arm_rise_vs_twisting", "02_exo_super_twisting", "03_nao_tde_sliding_mode",
            "04_your_own_law"} <= names
    assert (TUTORIALS / "README.md").is_file()


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_is_stored_without_outputs(path):
    notebook = nbformat.read(path, as_version=4)
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, path.name


@pytest.mark.needs_tool("dot", why="the notebooks draw their diagrams with Graphviz")
@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_notebook_runs_top_to_bottom(path, monkeypatch):
    monkeypatch.setenv("SMCLAB_QUICK", "1")  # the kernel inherits it
    notebook = nbformat.read(path, as_version=4)
    NotebookClient(notebook, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(TUTORIALS)}}).execute()
    errors = [o for c in notebook.cells if c.cell_type == "code" for o in c.outputs
              if o.output_type == "error"]
    assert errors == []
    if path.stem == "04_your_own_law":  # the extending notebook's law ran on every robot
        text = "".join(o.get("text", "") for c in notebook.cells if c.cell_type == "code"
                       for o in c.outputs)
        for robot in ("arm", "exo", "nao"):
            assert re.search(rf"^{robot}: .* backend \w+, mean joint RMS \d", text, re.M), robot
