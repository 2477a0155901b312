"""benchmarks/_callgrind.py: a callgrind profile's self costs by object, inclusive costs and
call counts by function, on a hand-written profile in callgrind's compressed format."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from _callgrind import read_profile  # noqa: E402

# main (a.so, self 100) calls leaf 3 times (inclusive 600); leaf (a.so, self 500 + 10 on a
# relative position) calls itself once (inclusive 40, inside leaf's own 600) and helper
# (b.so, self 90) twice (inclusive 90).
PROFILE = """\
version: 1
creator: callgrind-3.19.0
positions: line
events: Ir
summary: 700

ob=(1) /lib/a.so
fl=(1) a.c
fn=(1) main
10 100
cfn=(2) leaf(int)
calls=3 20
11 600

fn=(2)
20 500
+1 10
cfn=(2)
calls=1 20
22 40
cob=(2) /lib/b.so
cfi=(2) b.c
cfn=(3) helper
calls=2 5
23 90

ob=(2)
fl=(2)
fn=(3)
5 90
totals: 700
"""


def test_profile_costs_and_calls(tmp_path):
    path = tmp_path / "cg.1.1"
    path.write_text(PROFILE)
    profile = read_profile(path)
    assert profile.total == 700
    assert profile.self_by_object == {"/lib/a.so": 610, "/lib/b.so": 90}
    assert sum(profile.self_by_object.values()) == profile.total
    assert profile.inclusive(("leaf(",)) == 600  # the recursive call is inside it
    assert profile.call_count(("leaf(",)) == 3
    assert (profile.inclusive(("helper",)), profile.call_count(("helper",))) == (90, 2)
    assert profile.inclusive(("leaf(", "helper")) == 600  # helper is called from the group
    assert profile.inclusive(("main",)) == 0 and profile.call_count(("none",)) == 0
    assert profile.edge_cost(("leaf(",), ("helper",)) == 90
    assert profile.edge_cost(("main",), ("leaf(", "helper")) == 600
    assert profile.edge_cost(("leaf(",), ("leaf(",)) == 0  # a group's own calls are inside it
