"""Test configuration: lets test modules share helpers (``from test_models_arm3 import ...``),
and handles the programs some tests need besides Python.

A test that needs a program on the ``PATH`` (Graphviz's ``dot``, Chromium) is marked
``@pytest.mark.needs_tool("dot", why="...")`` (any of several names will do), or asks the
``tool`` fixture for it where only part of the test needs it. Without the program the test is
skipped and says why; with ``SMCLAB_REQUIRE_TOOLS=1`` (set by ``.ci/run``, which installs them)
it fails instead, so CI never skips silently.

A process a test starts must be gone when the session ends: after each test file the live
children of this process that it left are noted with its name, and the session fails, naming the
file, when one of them is still alive at the end (after a grace period for one shutting down).
The check fails at the session's end, not after each test, because some children go on their own
shortly after their test (a figure process joined when its drawer is dropped, a Dask worker
closing). Multiprocessing's resource tracker is exempt: the standard library starts it with
the first spawned process (a worker pool's, a Dask nanny's) and keeps it for the interpreter's
lifetime; it exits when this process does.
"""

import multiprocessing.resource_tracker
import os
import shutil
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

REQUIRE_TOOLS = "SMCLAB_REQUIRE_TOOLS"
#: Seconds a child a test left may take to go after the session's last test.
CHILD_GRACE = 5.0
#: ``{pid: (test file, command line)}`` of the live children a test file left behind.
_LEFT = {}
#: The test file running, and the live children before its first test.
_FILE = {}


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


def _live_children():
    """``{pid: command line}`` of this process's live children (not zombies), less
    multiprocessing's resource tracker."""
    tracker = getattr(multiprocessing.resource_tracker._resource_tracker, "_pid", None)
    me, found = os.getpid(), {}
    for name in os.listdir("/proc"):
        if not name.isdigit():
            continue
        try:
            with open(f"/proc/{name}/stat", "rb") as stat:
                fields = stat.read().rsplit(b")", 1)[1].split()
            if int(fields[1]) != me or fields[0] == b"Z" or int(name) == tracker:
                continue
            with open(f"/proc/{name}/cmdline", "rb") as cmdline:
                command = cmdline.read().replace(b"\0", b" ").strip()
        except (OSError, ValueError, IndexError):
            continue  # gone while being read
        found[int(name)] = command.decode(errors="replace")[:160]
    return found


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_protocol(item, nextitem):
    # Once per test file (a scan of /proc costs milliseconds): the children alive after its
    # last test that were not before its first.
    linux, file = sys.platform.startswith("linux"), _file(item)
    if linux and file != _FILE.get("file"):
        _FILE.update(file=file, before=set(_live_children()))
    yield
    if linux and (nextitem is None or _file(nextitem) != file):
        for pid, command in _live_children().items():
            if pid not in _FILE["before"] and pid not in _LEFT:
                _LEFT[pid] = (file, command)


def _file(item):
    return item.nodeid.split("::")[0]


def pytest_sessionfinish(session, exitstatus):
    deadline = time.monotonic() + CHILD_GRACE
    while _LEFT:
        alive = _live_children()
        for pid in [pid for pid in _LEFT if pid not in alive]:
            del _LEFT[pid]
        if not _LEFT or time.monotonic() > deadline:
            break
        time.sleep(0.05)
    if _LEFT and session.exitstatus == pytest.ExitCode.OK:
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_terminal_summary(terminalreporter):
    for pid, (test, command) in sorted(_LEFT.items()):
        terminalreporter.write_line(f"process {pid} ({command}) started by a test of {test} is "
                                    "still alive at the session's end", red=True)
