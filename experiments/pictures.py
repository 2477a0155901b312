"""Each setup's closed loop as a picture: Drake's Graphviz export, drawn by ``dot``.

``GetGraphvizString`` writes the built ``Diagram`` (its subsystems and every connection) in
Graphviz's language; Debian's ``graphviz`` package draws it. The report shows one SVG per
setup and law drawn, so the picture is always the diagram that ran, not a drawing of it.
"""

import shutil
import subprocess

from smclab.diagrams import build_closed_loop, get_robot, make_scenario
from smclab.diagrams.io import write_json, write_text
from smclab.experiments.setups import available_setups

__all__ = ["diagram_svg", "diagrams_markdown", "diagrams_section", "draw_diagrams",
           "render_svg"]


def render_svg(diagram, *, max_depth=1):
    """``diagram`` drawn by ``dot`` as SVG text (in a notebook: ``IPython.display.SVG``).

    Raises
    ------
    FileNotFoundError
        If Graphviz's ``dot`` is not on the ``PATH``.
    """
    dot = shutil.which("dot")
    if dot is None:
        raise FileNotFoundError("Graphviz's dot is not installed (Debian: apt-get install "
                                "graphviz)")
    return subprocess.run([dot, "-Tsvg"], input=diagram.GetGraphvizString(max_depth=max_depth),
                          capture_output=True, text=True, check=True).stdout


def diagram_svg(diagram, path, *, max_depth=1):
    """Draw ``diagram`` to ``path`` (SVG, written atomically); returns ``path``."""
    write_text(path, render_svg(diagram, max_depth=max_depth))
    return path


def draw_diagrams(out_dir):
    """Draw one SVG per setup and paper law, and RISE on each (on the NAO: behind the
    torque-to-position transformer), into ``out_dir/diagrams``, with ``diagrams.json``
    listing them; returns that list (empty, and no file, without Graphviz)."""
    folder = out_dir / "diagrams"
    folder.mkdir(parents=True, exist_ok=True)
    entries = []
    if shutil.which("dot") is not None:
        for name in available_setups():
            for law in dict.fromkeys((*get_robot(name).paper_laws, "rise")):
                loop = build_closed_loop(make_scenario(name, law, duration=1.0))
                file = diagram_svg(loop.diagram, folder / f"{name}-{law}.svg")
                entries.append({"robot": name, "law": law, "file": f"diagrams/{file.name}",
                                "transmission": loop.metadata["transmission"]})
    write_json(folder / "diagrams.json", {"dot": shutil.which("dot") is not None,
                                          "diagrams": entries})
    return entries


def diagrams_markdown(index):
    """The report's section of diagram pictures from ``diagrams.json``'s content."""
    lines = ["## The diagrams", "",
             "Each setup's closed loop as Drake built it (`Diagram.GetGraphvizString(max_depth=1)`"
             " drawn by Graphviz's `dot`): the reference, the law, the transmission, the plant "
             "and scene graph, the ZMP and CoP systems of the walkers and the one logger.", ""]
    if not index["dot"]:
        lines.append("Graphviz's `dot` is not installed here, so no diagram was drawn.")
        return "\n".join(lines)
    for entry in index["diagrams"]:
        lines += [f"### {entry['robot']}, {entry['law']} ({entry['transmission']})", "",
                  f"![{entry['robot']} {entry['law']} diagram]({entry['file']})", ""]
    return "\n".join(lines).rstrip()


def diagrams_section(out_dir):
    """Draw the diagrams (:func:`draw_diagrams`) and return their section's Markdown."""
    entries = draw_diagrams(out_dir)
    return diagrams_markdown({"dot": shutil.which("dot") is not None, "diagrams": entries})
