"""Search-space rules of a robot's ``robot.yaml`` beyond its box: sums of gains held under a
limit, joint by joint.

``tuning.sum_limits`` maps a law to ``{"A+B": [limit per joint]}`` (one value: every joint):
the gains ``A`` and ``B`` of a candidate, joint by joint, sum to at most the limit. Twisting's
peak command is ``c1 + c2`` (both signs agree), so its rule is the joints' effort limits; a box
on ``c1`` and ``c2`` separately cannot say it. A candidate that breaks a rule is refused with a
``ValueError`` naming the rule, the joint and the sum (a search counts it as a failed
candidate, at no walk's cost).
"""

import numpy as np

__all__ = ["check_sum_limits", "parse_sum", "sum_limits"]


def parse_sum(key):
    """The gain names of a rule's key ``"A+B"`` (spaces allowed), or ``ValueError``."""
    names = tuple(n.strip() for n in str(key).split("+"))
    if len(names) < 2 or not all(names) or len(set(names)) != len(names):
        raise ValueError(f"tuning.sum_limits key {key!r} must be two or more distinct gain "
                         "names joined by '+', e.g. 'c1+c2'")
    return names


def sum_limits(robot, law):
    """``[(names, limits)]``: the validated rules of ``law`` in ``robot``'s ``robot.yaml``
    (``limits`` a float array, one per joint or one for all).

    Raises
    ------
    ValueError
        For a key that is not ``A+B``, a gain the law's gains class does not have, or a limit
        that is not positive and finite (each naming the robot, law and rule).
    """
    rules = []
    fields = robot.gains_class(law).__dataclass_fields__
    for key, limit in robot.data.tuning.sum_limits.get(law, {}).items():
        where = f"{robot.name} robot.yaml: tuning.sum_limits.{law}.{key}"
        names = parse_sum(key)
        unknown = [n for n in names if n not in fields]
        if unknown:
            raise ValueError(f"{where} names unknown gain(s) {', '.join(unknown)}")
        limits = np.asarray(limit, dtype=float).ravel()
        if limits.size == 0 or not np.all(np.isfinite(limits) & (limits > 0)):
            raise ValueError(f"{where} must be positive finite limits, got {limit!r}")
        rules.append((names, limits))
    return rules


def check_sum_limits(rules, gains):
    """``gains`` when it keeps every rule of ``rules`` (:func:`sum_limits`), else
    ``ValueError`` naming the rule, the first joint over it and the sum.

    The sum is the gains' per-joint vectors added (a scalar gain counts at every joint), with
    a relative tolerance of ``1e-12`` so a candidate exactly at the limit passes.
    """
    for names, limits in rules:
        total = sum(np.asarray(getattr(gains, n), dtype=float) for n in names)
        total, limits = np.broadcast_arrays(np.atleast_1d(total), limits)
        over = np.flatnonzero(total > limits * (1.0 + 1e-12))
        if over.size:
            j = int(over[0])
            raise ValueError(f"{' + '.join(names)} = {total[j]:.6g} at joint {j} exceeds its "
                             f"limit {limits[j]:g} (tuning.sum_limits)")
    return gains
