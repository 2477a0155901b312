"""``smclab tune --start FILE``: a search's starting point read from an earlier search's output.

``FILE`` is a ``result.json`` of ``smclab tune`` or a tuned-set file (``exo_tuned_*.json``,
``{"laws": {law: record}}``); the point is the law's searched vector ``x``, by name, so a
search can go on from where an earlier one (its budget, its seeds) stopped.
"""

from pathlib import Path

from smclab.experiments.exo_tuned import read_json_object

__all__ = ["read_start"]


def read_start(path, controller, names):
    """The starting vector of law ``controller`` in ``path``: its record's ``x`` at ``names``
    (in that order).

    Raises
    ------
    ValueError
        For an unreadable file, a file without the law, or a record whose ``x`` lacks one of
        ``names`` or is not a number there (each naming the file and the culprit).
    """
    path = Path(path)
    data = read_json_object(path, "--start", "a tuning result")
    if isinstance(data.get("laws"), dict):
        if controller not in data["laws"]:
            raise ValueError(f"--start {path} holds no {controller} (it holds "
                             f"{', '.join(data['laws']) or 'none'})")
        data = data["laws"][controller]
    elif data.get("controller") != controller:
        raise ValueError(f"--start {path} is a {data.get('controller')!r} result, not "
                         f"{controller!r}")
    x = data.get("x") if isinstance(data, dict) else None
    if not isinstance(x, dict):
        raise ValueError(f"--start {path}: the {controller} record has no x")
    missing = [n for n in names if n not in x]
    if missing:
        raise ValueError(f"--start {path}: the {controller} record's x has no "
                         f"{', '.join(missing)} (searched: {', '.join(names)})")
    try:
        return [float(x[n]) for n in names]
    except (TypeError, ValueError):
        raise ValueError(f"--start {path}: the {controller} record's x is not numbers: "
                         f"{x!r}") from None
