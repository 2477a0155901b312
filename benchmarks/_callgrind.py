"""Shared by the benchmark scripts: one callgrind profile's costs, by object and by function.

Callgrind's output format (https://valgrind.org/docs/manual/cl-format.html) lists, per
function, its self cost lines and, after each ``calls=COUNT TARGET`` line, one line with the
inclusive cost of those calls. Names may be compressed (``(id) name`` defines, ``(id)``
refers); objects and functions are named by ``ob=``/``cob=`` and ``fn=``/``cfn=``. Only the
first event (``Ir`` by default) is read.
"""

import collections
import re

__all__ = ["Profile", "read_profile"]

_NAME = re.compile(r"\((\d+)\)(?: (.*))?$")


class Profile:
    """The costs of one callgrind dump.

    Attributes
    ----------
    total : int
        The dump's ``summary:`` (or ``totals:``) cost.
    self_by_object : dict
        Self cost per object file (``ob=``).
    calls : dict
        ``{(caller, callee): (count, inclusive cost)}`` over every call edge.
    """

    def __init__(self, total, self_by_object, calls):
        self.total = total
        self.self_by_object = self_by_object
        self.calls = calls

    def inclusive(self, prefixes):
        """Inclusive cost of the functions whose names start with one of ``prefixes``: the
        cost of every call into them from a function that is not one of them."""
        return sum(cost for (caller, callee), (_, cost) in self.calls.items()
                   if callee.startswith(prefixes) and not caller.startswith(prefixes))

    def edge_cost(self, callers, callees):
        """Inclusive cost of the calls from the functions whose names start with one of
        ``callers`` into those whose names start with one of ``callees`` (another function
        of ``callers`` excluded)."""
        return sum(cost for (caller, callee), (_, cost) in self.calls.items()
                   if caller.startswith(callers) and callee.startswith(callees)
                   and not callee.startswith(callers))

    def call_count(self, prefixes):
        """How many times the functions whose names start with one of ``prefixes`` were
        called from a function that is not one of them."""
        return sum(count for (caller, callee), (count, _) in self.calls.items()
                   if callee.startswith(prefixes) and not caller.startswith(prefixes))


def _name(table, value):
    """Resolve a possibly compressed name, recording a definition."""
    match = _NAME.match(value)
    if match is None:
        return value
    key, name = match.groups()
    if name is not None:
        table[key] = name
    return table[key]


def read_profile(path):
    """The :class:`Profile` of the callgrind output file ``path``."""
    objects, functions = {}, {}
    obj = function = callee = None
    pending = None  # the call count when the next cost line is a call's inclusive cost
    total = None
    by_object = collections.Counter()
    calls = collections.defaultdict(lambda: [0, 0])
    with open(path) as handle:
        for line in handle:
            line = line.rstrip("\n")
            if not line or line.startswith("#"):
                continue
            head = line[0]
            if head.isdigit() or head in "+-*":
                cost = int(line.split()[1]) if len(line.split()) > 1 else 0
                if pending is not None:
                    edge = calls[function, callee]
                    edge[0] += pending
                    edge[1] += cost
                    pending = None
                else:
                    by_object[obj] += cost
                continue
            key, _, value = line.partition("=")
            if key == "ob":
                obj = _name(objects, value)
            elif key == "cob":
                _name(objects, value)  # the callee's object: its definition is kept
            elif key == "fn":
                function = _name(functions, value)
            elif key == "cfn":
                callee = _name(functions, value)
            elif key == "calls":
                pending = int(value.split()[0])
            elif line.startswith(("summary:", "totals:")) and total is None:
                total = int(line.split()[1])
    return Profile(total, dict(by_object), {edge: tuple(v) for edge, v in calls.items()})
