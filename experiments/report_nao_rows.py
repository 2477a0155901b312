"""The NAO study's rows as the report's NAO sections read them, and their shared cells.

:class:`NaoRows` indexes the rows with measures by ``(id, seed)``; a run id is
``VARIANT-PLAN[-PERIOD][-carpets]`` (``VARIANT`` one of
:data:`~smclab.experiments.nao_tde.VARIANTS`). The helpers format one cell, a median, a fall,
a kick's recovery, as every NAO table prints them.
"""

import numpy as np

__all__ = ["FULL", "PLANS", "NaoRows", "carpets", "cell", "duration", "fell", "median",
           "recovery", "rms", "seeds"]

PLANS = ("straight", "right", "kicks")
#: What a section without the full tier's rows says in their place.
FULL = "run `smclab reproduce --full` for {what} (the full tier)."


def cell(value, scale, fmt):
    """``value * scale`` formatted by ``fmt``; ``-`` for a missing or non-finite value."""
    if value is None or not np.isfinite(value):
        return "-"
    return fmt.format(value * scale)


def median(rows, key):
    """Median of ``key`` over the ``rows`` (dicts) where it is finite; NaN where none is."""
    values = [r[key] for r in rows if r.get(key) is not None and np.isfinite(r[key])]
    return float(np.median(values)) if values else float("nan")


class NaoRows:
    """The rows with measures, by ``(id, seed)`` (seed 0 where the row's is ``None``)."""

    def __init__(self, rows):
        self.rows = {(r["id"], r["seed"] or 0): r for r in rows
                     if r is not None and r.get("measures") is not None}

    def get(self, run_id, seed=0):
        """The row of ``run_id`` at ``seed``, or ``None``."""
        return self.rows.get((run_id, seed))

    def m(self, run_id, seed=0):
        """The measures of ``run_id`` at ``seed``, or ``None``."""
        row = self.get(run_id, seed)
        return None if row is None else row["measures"]

    def walk(self, variant, suffix=""):
        """Walk-quality rows of ``variant``'s runs ``VARIANT-PLAN{suffix}`` (carpets too)."""
        out = []
        for plan in PLANS:
            ids = (f"{variant}-{plan}{suffix}", f"{variant}-{plan}{suffix}-carpets")
            for seed, row in sorted((key[1], row) for key, row in self.rows.items()
                                    if key[0] in ids):
                out.append(dict(row["measures"]["quality"], scenario=plan, seed=seed))
        return out


def duration(row):
    """The horizon (s) ``row``'s scenario asks for (0 where it names none)."""
    from pydrake.common.yaml import yaml_load_data

    return float(yaml_load_data(row["scenario"]).get("duration") or 0.0)


def rms(m):
    """``(RMS per joint array, the worst joint's name)`` of measures ``m``."""
    values = np.array(list(m["rms"].values()), dtype=float)
    return values, max(m["rms"], key=m["rms"].get)


def fell(m, yes="at"):
    """``"{yes} T s"`` where measures ``m`` fell, else ``"no"``."""
    return f"{yes} {m['fall_time']:.2f} s" if m["fell"] else "no"


def recovery(m, plan):
    """The kicks' recovery times of measures ``m`` (``-`` off the ``kicks`` plan)."""
    if plan != "kicks":
        return "-"
    return ", ".join("-" if x is None else f"{x:.2f}" for x in m["kick_recovery"])


def seeds(rows):
    """The carpet seeds of walk-quality ``rows``, sorted, as text."""
    return ", ".join(map(str, sorted({r["seed"] for r in rows})))


def carpets(rows):
    """Whether walk-quality ``rows`` hold carpet seeds beside seed 0."""
    return any(r["seed"] for r in rows)
