"""Atomic file writes: a temporary file in the same folder, then ``os.replace``.

An interrupted run therefore never leaves a half-written result behind.
"""

import contextlib
import json
import math
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "json_safe", "prepare_folder", "write_json", "write_text"]


@contextlib.contextmanager
def atomic_path(path, suffix=None):
    """Yield a temporary path beside ``path``; rename it onto ``path`` if the block succeeds.

    ``suffix`` (default: ``path``'s own) keeps libraries that pick a format from the file name
    (``np.savez``, ``savefig``) happy.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or path.suffix,
                               dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def prepare_folder(folder, label):
    """Create ``folder`` and check that a file can be written in it, before any work.

    Raises
    ------
    ValueError
        Naming ``label`` (the user's option, e.g. ``--out``) and ``folder`` when it cannot be
        created or written.
    """
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".smclab-write-check.", dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as error:
        raise ValueError(f"{label} {folder} cannot be written: "
                         f"{error.strerror or error}") from None
    return folder


def write_text(path, text):
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def json_safe(data):
    """``data`` with every non-finite float (NaN, inf) replaced by ``None``: strict JSON, where
    an undefined value is ``null`` (Python's ``json`` would write a bare ``NaN``)."""
    if isinstance(data, dict):
        return {k: json_safe(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [json_safe(v) for v in data]
    if isinstance(data, float) and not math.isfinite(data):
        return None
    return data


def write_json(path, data):
    """Write ``data`` as indented, strict JSON (undefined values as ``null``) atomically."""
    write_text(path, json.dumps(json_safe(data), indent=2, sort_keys=False,
                                allow_nan=False) + "\n")
