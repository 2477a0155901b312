"""Checkpoint files of a search: its whole state after an iteration, written atomically.

A checkpoint is JSON: the search's identity (optimizer, settings, bounds, seed and the caller's
``problem`` description), the iteration reached, the bookkeeping (history, evaluations, failures)
and the optimiser's arrays and random-generator state. Floats are written with ``repr`` and read
back bit for bit, so a search resumed from it continues exactly as if never interrupted. The file
is replaced atomically (temporary file, ``fsync``, rename): a search killed at any moment leaves
either the previous checkpoint or the new one, never half of one.
"""

import contextlib
import json
import numbers
import os
import secrets
from pathlib import Path

import numpy as np

__all__ = ["CHECKPOINT_FORMAT", "check_state", "load_checkpoint", "save_checkpoint"]

CHECKPOINT_FORMAT = "smclab-tuning-checkpoint/1"


def save_checkpoint(path, identity, state):
    """Atomically write ``{"format", "identity", "state"}`` to ``path``."""
    text = json.dumps({"format": CHECKPOINT_FORMAT, "identity": identity, "state": state})
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # The engines import nothing of smclab's upper layers, so this is their own atomic write: a
    # fresh temporary file beside ``path`` (mode 0666 less the umask, as any file the user
    # writes), fsync'ed, then renamed onto it.
    tmp = path.with_name(f".{path.name}.{os.getpid()}-{secrets.token_hex(4)}.tmp")
    fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
    try:
        with os.fdopen(fd, "w") as handle:
            handle.write(text)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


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
                         f"{', '.join(differing)}){_start_note(saved, expected)}; remove it or "
                         "pass another --checkpoint")
    return data["state"]


def _start_note(saved, expected):
    """Why two identities differ, when it is only the starting point: the strategies add
    ``start`` to their settings only when given one, so a search started at random has none."""
    def without_start(identity):
        parameters = identity.get("parameters")
        if not isinstance(parameters, dict):
            return identity
        return {**identity, "parameters": {k: v for k, v in parameters.items() if k != "start"}}

    if without_start(saved) != without_start(expected):
        return ""
    had = isinstance(saved.get("parameters"), dict) and "start" in saved["parameters"]
    if not had:
        return (": it was written by a search started at random (before starting points, "
                "or with --no-start-at-defaults); pass --no-start-at-defaults to resume it")
    return ": it was written by a search started at another point (--start-at-defaults)"


_KEYS = ("iteration", "history", "evaluations", "failed", "failure_kinds", "rng", "strategy")


def _count(value):
    return isinstance(value, numbers.Integral) and not isinstance(value, bool) and value >= 0


def _problem(state, strategy):
    """What is wrong with a checkpoint's ``state`` for ``strategy``, or ``None``."""
    if not isinstance(state, dict):
        return f"the state is a {type(state).__name__}, not an object"
    missing = [k for k in _KEYS if k not in state]
    if missing:
        return f"missing {', '.join(missing)}"
    iteration = state["iteration"]
    if not _count(iteration) or not 1 <= iteration <= strategy.iterations:
        return f"iteration {iteration!r} is not an integer in [1, {strategy.iterations}]"
    history = state["history"]
    if (not isinstance(history, list) or len(history) != iteration
            or not all(isinstance(h, (int, float)) and not isinstance(h, bool)
                       for h in history)):
        return f"history is not a list of {iteration} numbers"
    evaluations = sum(strategy.batch_size(i) for i in range(iteration))
    if state["evaluations"] != evaluations or not _count(state["evaluations"]):
        return f"evaluations {state['evaluations']!r} is not the {evaluations} of {iteration} " \
               "iterations"
    kinds = state["failure_kinds"]
    if (not _count(state["failed"]) or state["failed"] > evaluations
            or not isinstance(kinds, dict) or not all(map(_count, kinds.values()))):
        return "failed or failure_kinds are not counts"
    try:
        np.random.PCG64().state = state["rng"]
    except (TypeError, ValueError, KeyError, OverflowError):
        return "rng is not a PCG64 generator state"
    arrays, shapes = state["strategy"], strategy.state_shapes()
    if not isinstance(arrays, dict) or set(arrays) != set(shapes):
        return f"strategy does not hold exactly {', '.join(shapes)}"
    for name, shape in shapes.items():
        try:
            array = np.array(arrays[name], dtype=float)
        except (TypeError, ValueError):
            return f"strategy.{name} is not an array of numbers"
        if array.shape != shape or np.any(np.isnan(array)):
            return f"strategy.{name} has shape {array.shape}, not {shape}, or holds NaN"
    return None


def check_state(path, state, strategy):
    """Refuse a checkpoint whose identity matched but whose ``state`` is malformed.

    Checks every key :func:`~smclab.tuning.search.run_search` reads, their types, the counts
    against the strategy's batch sizes, the generator state, and the shape of each of the
    strategy's arrays (``strategy.state_shapes()``). The file is only read, never changed.

    Raises
    ------
    ValueError
        Naming ``path`` and the first thing wrong.
    """
    problem = _problem(state, strategy)
    if problem is not None:
        raise ValueError(f"checkpoint {path} matches this search but its state is malformed "
                         f"({problem}); it was left as it is: remove it or pass another "
                         "--checkpoint")
    return state
