"""Checkpoint files of a search: its whole state after an iteration, written atomically.

A checkpoint is JSON: the search's identity (optimizer, settings, bounds, seed and the caller's
``problem`` description), the iteration reached, the bookkeeping (history, evaluations, failures)
and the optimiser's arrays and random-generator state. Floats are written with ``repr`` and read
back bit for bit, so a search resumed from it continues exactly as if never interrupted. The file
is replaced atomically (temporary file, ``fsync``, rename): a search killed at any moment leaves
either the previous checkpoint or the new one, never half of one.
"""

import json
import os
from pathlib import Path

from smclab.analysis.io import atomic_path

__all__ = ["CHECKPOINT_FORMAT", "load_checkpoint", "save_checkpoint"]

CHECKPOINT_FORMAT = "smclab-tuning-checkpoint/1"


def save_checkpoint(path, identity, state):
    """Atomically write ``{"format", "identity", "state"}`` to ``path``."""
    text = json.dumps({"format": CHECKPOINT_FORMAT, "identity": identity, "state": state})
    with atomic_path(path, suffix=".tmp") as tmp:
        with open(tmp, "w") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())


def load_checkpoint(path, identity):
    """The saved state in ``path``, or ``None`` when the file does not exist.

    Raises
    ------
    ValueError
        If the file is not a checkpoint, or was written by a different search (another optimiser,
        setting, bound, seed or problem) than ``identity`` describes.
    """
    path = Path(path)
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise ValueError(f"checkpoint {path} is not readable JSON: {error}") from None
    if not isinstance(data, dict) or data.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path} is not a smclab tuning checkpoint")
    # Compare through JSON so tuples and lists, ints and floats, compare as they were saved.
    expected = json.loads(json.dumps(identity))
    if data.get("identity") != expected:
        saved = data.get("identity") or {}
        differing = sorted(k for k in set(saved) | set(expected) if saved.get(k) != expected.get(k))
        raise ValueError(f"checkpoint {path} belongs to a different search (differs in: "
                         f"{', '.join(differing)}); remove it or pass another --checkpoint")
    return data["state"]
