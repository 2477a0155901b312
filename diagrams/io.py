"""Atomic writes: one file (a temporary file in the same folder, then ``os.replace``) or a
whole set of files (a staging folder beside the target, swapped in whole).

An interrupted run therefore never leaves a half-written result, nor a mix of two runs' files.
Files and folders get the modes the user's umask gives (``mkstemp`` alone would give 0600).
Setting ``SMCLAB_SLOW_WRITE`` to a number of seconds pauses before each rename: only tests use
it, to kill a writer at a chosen instant.
"""

import contextlib
import ctypes
import json
import math
import os
import shutil
import tempfile
import threading
import time
from pathlib import Path

__all__ = ["atomic_folder", "atomic_path", "json_safe", "prepare_folder", "prepare_set",
           "sweep_stale", "write_json", "write_text"]

_UMASK_LOCK = threading.Lock()
_STAGE, _OLD = "smclab-stage", "smclab-old"


def _umask():
    """The process's umask (read by setting and restoring it)."""
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def _pause():
    """The test hook: sleep ``SMCLAB_SLOW_WRITE`` seconds, if set."""
    delay = os.environ.get("SMCLAB_SLOW_WRITE")
    if delay:
        time.sleep(float(delay))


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
        with contextlib.suppress(FileNotFoundError):  # a writer may have replaced the file
            os.chmod(tmp, 0o666 & ~_umask())
        _pause()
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


def prepare_set(folder, label):
    """Check, before any work, that :func:`atomic_folder` can later replace ``folder``.

    Its parent is created and checked writable; ``folder`` itself must be a folder if it exists.

    Raises
    ------
    ValueError
        Naming ``label`` and ``folder``.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"{label} {folder} is not a folder")
    try:
        prepare_folder(folder.parent, label)
    except ValueError as error:
        raise ValueError(f"{label} {folder} cannot be written: "
                         f"{str(error).rsplit(': ', 1)[-1]}") from None
    return folder


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def sweep_stale(folder):
    """Remove what killed writers left beside ``folder``: their staging folders, and (after a
    kill between the two renames of the portable swap) put a set moved aside back in place."""
    folder = Path(folder)
    if not folder.parent.is_dir():
        return
    for entry in folder.parent.glob(f".{folder.name}.smclab-*"):
        parts = entry.name[len(folder.name) + 2:].split("-", 3)  # smclab, kind, pid, random
        try:
            kind, pid = f"smclab-{parts[1]}", int(parts[2])
        except (IndexError, ValueError):
            continue
        if kind not in (_STAGE, _OLD) or _alive(pid):
            continue
        if kind == _OLD and not folder.exists() and (entry / "set").is_dir():
            os.rename(entry / "set", folder)
        shutil.rmtree(entry, ignore_errors=True)


def _exchange(a, b):
    """Swap the paths ``a`` and ``b`` atomically (Linux ``renameat2(RENAME_EXCHANGE)``);
    ``False`` where the system cannot."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    return False


@contextlib.contextmanager
def atomic_folder(folder):
    """Yield a fresh, empty staging folder beside ``folder``; swap it in whole on success.

    Write a run's whole set of files into the yielded folder. When the block ends without an
    exception the staging folder takes ``folder``'s place in one atomic step (an exchange of
    the two paths on Linux, then the old set is removed), so a reader, or a kill at any
    instant, sees either the complete old set or the complete new one, and files of an earlier
    run never stay mixed in. On an exception the staging folder is removed and ``folder`` is
    left as it was. Stale staging folders of killed writers are removed first.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"{folder} is not a folder")
    folder.parent.mkdir(parents=True, exist_ok=True)
    sweep_stale(folder)
    stage = Path(tempfile.mkdtemp(prefix=f".{folder.name}.{_STAGE}-{os.getpid()}-",
                                  dir=folder.parent))
    try:
        os.chmod(stage, 0o777 & ~_umask())
        yield stage
        _pause()
        if not folder.exists():
            os.rename(stage, folder)
        elif _exchange(stage, folder):
            _pause()
            shutil.rmtree(stage)  # now the old set
        else:  # portable: two renames; sweep_stale undoes a kill between them
            old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.{_OLD}-{os.getpid()}-",
                                        dir=folder.parent))
            os.rename(folder, old / "set")
            os.rename(stage, folder)
            shutil.rmtree(old)
    except BaseException:
        shutil.rmtree(stage, ignore_errors=True)
        raise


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
