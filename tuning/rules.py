"""Search-space rules of a robot's ``robot.yaml`` beyond its box: sums of gains held under a
limit, joint by joint.

``tuning.sum_limits`` maps a law to ``{"A+B": [limit per joint]}`` (one value: every joint):
the gains ``A`` and ``B`` of a candidate, joint by joint, sum to at most the limit. Twisting's
peak command is ``c1 + c2`` (both signs agree), so its rule is the joints' effort limits; a box
on ``c1`` and ``c2`` separately cannot say it. A candidate over a rule's limit at a joint is
projected onto it: the rule's gains at that joint are scaled by ``limit / sum``, keeping their
ratio, which is the command the servo can give (a refusal would fail every neighbour above
twisting's defaults, which lie at the limits).
"""

import numpy as np

__all__ = ["parse_sum", "project_sum_limits", "sum_limits"]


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


def project_sum_limits(rules, gains):
    """``gains`` with every rule of ``rules`` (:func:`sum_limits`) kept: at each joint whose
    sum exceeds its limit, the rule's gains there scaled by ``limit / sum`` (a scalar gain
    becomes per joint where it is scaled); ``gains`` itself where none does.
    """
    for names, limits in rules:
        values = [np.asarray(getattr(gains, n), dtype=float) for n in names]
        total, limits = np.broadcast_arrays(np.atleast_1d(sum(values)), limits)
        over = total > limits
        if not np.any(over):
            continue
        scale = np.where(over, limits / np.where(over, total, 1.0), 1.0)
        gains = gains.replace(**{n: (np.broadcast_to(v, scale.shape) * scale).tolist()
                                 for n, v in zip(names, values)})
    return gains
