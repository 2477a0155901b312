"""The layers of DESIGN.md: each package imports only itself and the packages below it.

Every ``.py`` file of each package is parsed with :mod:`ast` (nothing is imported), so an
import inside a function, a relative import, and an ``importlib.import_module("smclab....")``
or a lazy ``"smclab.x.y:Class"`` string all count.
"""

import ast
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

_BELOW_ANALYSIS = {"models", "systems", "planning", "diagrams"}
#: Package (or one file, by its path from the repository root) -> the smclab packages it may
#: import besides itself. A file listed here overrides its package's row.
ALLOWED = {
    "models": set(),
    "systems": {"models"},
    "planning": {"models", "systems"},
    "diagrams": {"models", "systems", "planning"},
    "analysis": _BELOW_ANALYSIS,
    # The engines (PSO, Harmony Search, search loop, checkpoints, executors) know nothing of
    # Drake nor of the rest of smclab.
    "tuning": set(),
    # The picklable costs of runs sit above the diagrams and the analysis.
    "tuning/costs.py": _BELOW_ANALYSIS | {"analysis"},
    "tuning/tracking_cost.py": _BELOW_ANALYSIS | {"analysis"},
    "tuning/exo_cost.py": _BELOW_ANALYSIS | {"analysis"},
    "experiments": _BELOW_ANALYSIS | {"analysis", "tuning"},
}


_NAME = re.compile(r"smclab(\.[A-Za-z_]\w*)+(:\w+)?")
_PACKAGES = {"models", "systems", "planning", "diagrams", "analysis", "tuning", "experiments"}


def packages():
    """``{top-level package: folder}``: each folder of the repository root that is a package
    (``pyproject.toml`` maps ``systems`` to ``smclab.systems``, and so on)."""
    return {init.parent.name: init.parent for init in sorted(ROOT.glob("*/__init__.py"))}


def module_name(path, package, folder):
    """``smclab.<package>.<sub>...`` of the file ``path`` in ``folder``."""
    parts = list(path.relative_to(folder).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(["smclab", package, *parts])


def smclab_imports(path, module):
    """``(line, imported module)`` for every smclab import in the file ``path`` (module
    ``module``): ``import``, ``from ... import`` (relative ones resolved), at any depth."""
    tree = ast.parse(path.read_text(), filename=str(path))
    is_package = path.name == "__init__.py"
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = module.split(".")
                base = base[:len(base) - node.level + is_package]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module
            if target == "smclab":  # from smclab import diagrams
                found += [(node.lineno, f"smclab.{alias.name}") for alias in node.names]
            else:
                found.append((node.lineno, target))
        elif isinstance(node, ast.Constant) and isinstance(node.value, str) \
                and _NAME.fullmatch(node.value) \
                and node.value.split(".")[1].split(":")[0] in _PACKAGES:
            # importlib's argument or a lazy "module:Class"; an entry-point group such as
            # "smclab.robots" names no package and is not an import.
            found.append((node.lineno, node.value.split(":")[0]))
    return [(line, name) for line, name in found
            if name == "smclab" or name.startswith("smclab.")]


def test_the_table_covers_every_package():
    assert set(packages()) == {key for key in ALLOWED if "/" not in key} == _PACKAGES


def test_the_parser_sees_every_kind_of_import(tmp_path):
    folder = tmp_path / "diagrams"
    (folder / "robots").mkdir(parents=True)
    path = folder / "robots" / "x.py"
    path.write_text("import smclab.models.plants\n"
                    "from smclab import analysis\n"
                    "from ..collect import collect\n"
                    "from ... import tuning\n"
                    "def f():\n"
                    "    from smclab.experiments.cli import main\n"
                    "ROBOT = 'smclab.experiments.setups:SETUP'\n"
                    "GROUP = 'smclab.robots'\n")
    found = {name for _, name in
             smclab_imports(path, module_name(path, "diagrams", folder))}
    assert found == {"smclab.models.plants", "smclab.analysis", "smclab.diagrams.collect",
                     "smclab.tuning", "smclab.experiments.cli", "smclab.experiments.setups"}


@pytest.mark.parametrize("package", sorted(packages()))
def test_imports_only_go_down(package):
    folder = packages()[package]
    offences = []
    for path in sorted(folder.rglob("*.py")):
        relative = path.relative_to(ROOT).as_posix()
        allowed = ALLOWED.get(relative, ALLOWED[package]) | {package}
        for line, name in smclab_imports(path, module_name(path, package, folder)):
            parts = name.split(".")
            if len(parts) < 2 or parts[1] not in allowed:
                offences.append(f"{relative}:{line} imports {name} (allowed: "
                                f"{', '.join(sorted(allowed))})")
    assert not offences, "imports going up the layers:\n" + "\n".join(offences)
