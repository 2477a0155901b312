"""``smclab report RESULTS_DIR``: ``report.md`` rendered from the studies' rows, no simulation.

Each study (:mod:`smclab.experiments.study`) leaves ``RESULTS_DIR/NAME/rows.json``; each
section's renderer is a function ``(rows, links) -> markdown`` of those rows alone. A sentence
that states a conclusion is a condition evaluated on the rows: it says what the numbers say,
and changes when they do (``tests/test_report*.py`` feed fabricated rows). The tuned gains
tables read the ``smclab tune`` results beside the report, the diagrams section the pictures
:func:`smclab.experiments.pictures.draw_diagrams` left in ``diagrams/``.
"""

import dataclasses
import json
from pathlib import Path

from smclab.diagrams.io import write_text
from smclab.diagrams.versions import versions
from smclab.experiments.implicit import render_implicit
from smclab.experiments.report_arm import render_arm, twisting_verdict
from smclab.experiments.report_bench import render_bench
from smclab.experiments.report_exo import render_exo
from smclab.experiments.report_matrix import render_matrix
from smclab.experiments.report_nao import render_nao
from smclab.experiments.report_timing import timing_table
from smclab.experiments.study import read_rows

__all__ = ["ORDER", "SECTIONS", "Links", "render", "render_arm", "render_matrix",
           "twisting_verdict", "write_report"]

#: The report's sections in order, by study name.
ORDER = ("arm", "exo", "nao", "matrix")


@dataclasses.dataclass
class Links:
    """What a renderer may look at besides its rows: files beside the report (``root``)."""

    root: Path
    quick: bool = False

    def file(self, row, name):
        """The report's link to file ``name`` of ``row``'s run folder."""
        return f"{row['folder']}/{name}"

    def glob(self, pattern):
        """Files beside the report matching ``pattern``, sorted."""
        return sorted(self.root.glob(pattern))


#: The timing table under the name the reproduce tests use.
_timing_table = timing_table


#: Study name -> its section's renderer.
#: A key with ``*`` matches study names as a glob (``bench-*``: every robot's benchmark).
SECTIONS = {"arm": render_arm, "exo": render_exo, "matrix": render_matrix, "nao": render_nao,
            "bench-*": render_bench, "implicit": render_implicit}


def _section(name):
    """The renderer of study ``name``: its own :data:`SECTIONS` entry, else the first glob
    key matching it, else ``None``."""
    from fnmatch import fnmatchcase

    if name in SECTIONS:
        return SECTIONS[name]
    return next((f for key, f in SECTIONS.items() if "*" in key and fnmatchcase(name, key)),
                None)


def _diagrams(root):
    index = root / "diagrams" / "diagrams.json"
    if not index.exists():
        return None
    from smclab.experiments.pictures import diagrams_markdown

    return diagrams_markdown(json.loads(index.read_text()))


def render(results_dir):
    """``report.md``'s text from the rows files in ``results_dir``.

    Raises
    ------
    ValueError
        One line: the folder holds no rows file, or one written by another layout.
    """
    root = Path(results_dir)
    files = sorted(root.glob("*/rows.json"))
    if not files:
        raise ValueError(f"{root} holds no study results (NAME/rows.json); run "
                         f"`smclab reproduce --out {root}` first")
    studies = {path.parent.name: read_rows(path) for path in files}
    quick = any(data["quick"] for data in studies.values())
    links = Links(root, quick)
    names = [*(n for n in ORDER if n in studies), *(n for n in studies if n not in ORDER)]
    texts, timings = [], []
    for name, renderer in ((n, _section(n)) for n in names):
        if renderer is None:
            continue
        data = studies[name]
        texts.append(renderer(data["rows"], links))
        timings.append((name, data))
    diagrams = _diagrams(root)
    if diagrams:
        texts.append(diagrams)
    whole = root / "reproduce.json"
    table = timing_table(timings, json.loads(whole.read_text()) if whole.exists() else None)
    v = versions()
    header = (f"# smclab reproduction report\n\nsmclab {v['smclab_version']}, drake "
              f"{v['drake_version']}{' (quick mode: short horizons)' if quick else ''}.\n"
              "Figures are relative to this file.\n")
    return header + "\n" + "\n\n".join([*texts, table]) + "\n"



def write_report(results_dir):
    """Render and write ``results_dir/report.md`` atomically; return its path."""
    path = Path(results_dir) / "report.md"
    write_text(path, render(results_dir))
    return path
