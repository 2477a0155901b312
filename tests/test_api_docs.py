"""House rules checked over the whole package: documented public API, no bare imports."""

import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest

PACKAGES = ("smclab.systems", "smclab.planning", "smclab.tuning", "smclab.diagrams",
            "smclab.diagrams.robots", "smclab.models", "smclab.analysis", "smclab.experiments")
FOLDERS = ("systems", "diagrams", "planning", "tuning", "models", "analysis", "experiments")
ROOT = Path(__file__).resolve().parents[1]


def all_modules():
    names = []
    for package_name in PACKAGES:
        package = importlib.import_module(package_name)
        names.append(package_name)
        for info in pkgutil.walk_packages(package.__path__, prefix=f"{package_name}."):
            names.append(info.name)
    return list(dict.fromkeys(names))  # a sub-package listed on its own comes once


@pytest.mark.parametrize("module_name", all_modules())
def test_public_api_is_documented(module_name):
    module = importlib.import_module(module_name)
    assert inspect.getdoc(module), f"{module_name} has no module docstring"
    for name in getattr(module, "__all__", ()):
        obj = getattr(module, name)
        if inspect.isclass(obj) or inspect.isfunction(obj):
            assert inspect.getdoc(obj), f"{module_name}.{name} has no docstring"


def test_nothing_imports_a_bare_top_level_folder():
    bare = re.compile(rf"^\s*(from|import)\s+({'|'.join(FOLDERS)})\b", re.M)
    offenders = [str(path.relative_to(ROOT)) for folder in FOLDERS + ("tests", "benchmarks")
                 for path in (ROOT / folder).rglob("*.py") if bare.search(path.read_text())]
    assert not offenders, f"bare imports (use smclab.<package>): {offenders}"
