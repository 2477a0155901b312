"""Test configuration: lets test modules share helpers (``from test_models_arm3 import ...``),
and handles the programs some tests need besides Python.

A test that needs a program on the ``PATH`` (Graphviz's ``dot``, Chromium) is marked
``@pytest.mark.needs_tool("dot", why="...")`` (any of several names will do), or asks the
``tool`` fixture for it where only part of the test needs it. Without the program the test is
skipped and says why; with ``SMCLAB_REQUIRE_TOOLS=1`` (set by ``.ci/run``, which installs them)
it fails instead, so CI never skips silently.
"""

import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

REQUIRE_TOOLS = "SMCLAB_REQUIRE_TOOLS"


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "needs_tool(*names, why=''): the test needs one of the programs ``names`` on "
        f"the PATH; skipped without it, failed instead under {REQUIRE_TOOLS}=1")


def find_tool(*names):
    """The path of the first of ``names`` on the ``PATH``, or ``None``."""
    return next((path for path in map(shutil.which, names) if path), None)


def _required():
    return os.environ.get(REQUIRE_TOOLS) == "1"


def _missing(names, why):
    return f"{' or '.join(names)} is not installed" + (f": {why}" if why else "")


def _absent(names, why):
    """Skip the running test for want of ``names`` (fail it under ``SMCLAB_REQUIRE_TOOLS=1``)."""
    if _required():
        pytest.fail(f"{_missing(names, why)} ({REQUIRE_TOOLS}=1 requires it)", pytrace=False)
    pytest.skip(_missing(names, why))


def _needs(item):
    """``(names, why)`` of each ``needs_tool`` marker of ``item`` whose program is missing."""
    return [(marker.args, marker.kwargs.get("why", "")) for marker in
            item.iter_markers("needs_tool") if find_tool(*marker.args) is None]


def pytest_collection_modifyitems(config, items):
    if _required():
        return
    for item in items:  # skipped as by a skip marker: reported at the test's own line
        for names, why in _needs(item)[:1]:
            item.add_marker(pytest.mark.skip(reason=_missing(names, why)))


def pytest_runtest_setup(item):
    for names, why in _needs(item):
        _absent(names, why)


@pytest.fixture
def tool():
    """``tool(*names, why="", optional=False)``: the path of the first of ``names`` on the
    ``PATH``. Where none is: the test is skipped (failed under ``SMCLAB_REQUIRE_TOOLS=1``), or,
    with ``optional=True``, ``None`` is returned so the test checks what happens without it
    (still a failure under ``SMCLAB_REQUIRE_TOOLS=1``)."""

    def find(*names, why="", optional=False):
        path = find_tool(*names)
        if path is None and (not optional or os.environ.get(REQUIRE_TOOLS) == "1"):
            _absent(names, why)
        return path

    return find
