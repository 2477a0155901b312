"""A study's rows file, ``OUT/NAME/rows.json``: its layout, reading, writing, and the code key.

One row per run holds the run's id and seed, the requested scenario (``request``), what
:func:`~smclab.experiments.study_run.evaluate` returned, its folder, when it started and
finished, and ``code``, the :func:`code_version` that computed it. A row stands for a later
run of the same (id, seed, request) only under the same ``code``: a run whose result cannot
change is not run again, and one whose code changed is.
"""

import functools
import hashlib
import json
import os
from importlib import resources
from pathlib import Path

from smclab.diagrams.io import json_safe, write_text
from smclab.diagrams.versions import versions
from smclab.experiments.study_run import now

__all__ = ["CODE_PACKAGES", "LAYOUT", "append_row", "code_version", "journal_path",
           "previous_rows", "read_journal", "read_rows", "write_rows"]

#: The rows file's layout; :func:`read_rows` refuses any other.
LAYOUT = 1
#: The packages whose files :func:`code_version` hashes: every one a run's result depends on.
CODE_PACKAGES = ("smclab.models", "smclab.systems", "smclab.planning", "smclab.diagrams",
                 "smclab.analysis", "smclab.tuning", "smclab.experiments")
_CODE_SUFFIXES = (".py", ".yaml", ".urdf", ".sdf", ".xml", ".json", ".obj")


@functools.cache
def code_version():
    """A fingerprint of the code a run's result depends on: the SHA-256 (first 16 hex digits)
    of Drake's version and of every source and data file (``.py``, ``.yaml``, ``.urdf``, ...)
    of :data:`CODE_PACKAGES`, by path and content; the same files give the same text."""
    digest = hashlib.sha256(f"drake {versions()['drake_version']}\n".encode())
    for package in CODE_PACKAGES:
        root = Path(str(resources.files(package)))
        for path in sorted(p for p in root.rglob("*") if p.suffix in _CODE_SUFFIXES
                           and p.is_file() and "__pycache__" not in p.parts):
            digest.update(f"{package}/{path.relative_to(root).as_posix()}\n".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def read_rows(path):
    """The rows file at ``path`` (a rows.json or the study folder holding one).

    Raises
    ------
    ValueError
        One line: no such file, not JSON, or written by another layout.
    """
    path = Path(path)
    if path.is_dir():
        path = path / "rows.json"
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise ValueError(f"{path} does not exist") from None
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"{path} is not readable JSON: {error}") from None
    if not isinstance(data, dict) or data.get("layout") != LAYOUT:
        layout = data.get("layout") if isinstance(data, dict) else None
        raise ValueError(f"{path} was written by {'another' if layout else 'no'} rows layout "
                         f"({layout!r}, this smclab reads {LAYOUT}); run the study again")
    return data


def write_rows(path, study, quick, rows, complete, facts=None):
    """Write ``study``'s rows file at ``path`` atomically: its name, layout, title, when it
    was written, whether it is quick and complete, ``facts`` and ``rows``."""
    data = {"study": study.name, "layout": LAYOUT, "title": study.title, "written": now(),
            "quick": bool(quick), "complete": complete, **(facts or {}), "rows": rows}
    write_text(path, json.dumps(json_safe(data), indent=1, allow_nan=False) + "\n")


def journal_path(path):
    """The rows journal of the rows file ``path``: ``rows.jsonl`` beside ``rows.json``."""
    return Path(path).with_suffix(".jsonl")


def append_row(path, row):
    """Append ``row`` as one line of strict JSON to the journal of the rows file ``path``
    and ``fsync`` it: one write of one line, so a kill leaves the line whole or torn, never
    another row changed. A torn last line is ended first, so the new row stands on its own."""
    line = (json.dumps(json_safe(row), allow_nan=False) + "\n").encode()
    journal = journal_path(path)
    journal.parent.mkdir(parents=True, exist_ok=True)
    fd = os.open(journal, os.O_RDWR | os.O_APPEND | os.O_CREAT, 0o666)
    try:
        end = os.lseek(fd, 0, os.SEEK_END)
        if end and os.pread(fd, 1, end - 1) != b"\n":
            line = b"\n" + line
        os.write(fd, line)
        os.fsync(fd)
    finally:
        os.close(fd)


def read_journal(path):
    """The rows in the journal of the rows file ``path``, in the order appended (``[]`` when
    there is none); a line that is not a whole row (torn by a kill mid-write) is dropped."""
    try:
        text = journal_path(path).read_bytes().decode(errors="replace")
    except FileNotFoundError:
        return []
    rows = []
    for line in text.splitlines():
        try:
            row = json.loads(line)
        except json.JSONDecodeError:
            continue
        if isinstance(row, dict) and "id" in row and "seed" in row:
            rows.append(row)
    return rows


def previous_rows(paths):
    """``{(id, seed, request): row}`` of the rows files among ``paths`` that can be read and
    of their journals (a journal's row, the later, stands over the file's; ``None`` and
    missing paths are skipped)."""
    found = {}
    for path in paths:
        if path is None:
            continue
        rows = []
        if Path(path).exists():
            try:
                rows = read_rows(path)["rows"]
            except ValueError:
                pass
        for row in [*rows, *read_journal(path)]:
            found[(row["id"], row["seed"], row.get("request"))] = row
    return found
