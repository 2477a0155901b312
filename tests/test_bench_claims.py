"""The papers' claims as benchmark results: pairing, counts, intervals, parsing, rendering."""

import re
from importlib import resources

import pytest

from smclab.experiments.bench import Criterion, Ladder, available_ladders, load_ladder
from smclab.experiments.bench_claims import (
    Claim,
    claims_from_text,
    evaluate_claim,
    load_claims,
    measure_value,
)
from smclab.experiments.report_claims import absent_claims_markdown, claims_markdown


def _ladder():
    """Category ``a`` of 2 levels and ``b`` of 1; the criterion scores t >= 1 s."""
    return Ladder(robot="arm", criterion=Criterion("d", 1.0, 0.1), duration=2.0,
                  tuning_seeds=[0], heldout_seeds=list(range(1, 11)),
                  categories={"a": {"description": "", "axis": "size", "values": [0.0, 2.5],
                                    "levels": [{}, {}]},
                              "b": {"description": "", "axis": "", "values": [0.0],
                                    "levels": [{}]}})


def _row(law, category, level, seed, rms, kind="measured"):
    """A fabricated row of joint RMS ``[rms, rms]`` and chattering ``10 rms`` over t >= 1 s;
    the t >= 0 s window holds the opposite order, so a claim read on it comes out wrong."""
    windows = {"0": {"rms": [1.0 - rms] * 2, "chattering": 10.0 * (1.0 - rms)},
               "1": {"rms": [rms] * 2, "chattering": 10.0 * rms}}
    row = {"id": f"{law}-{category}-{level}", "seed": seed, "diverged": None, "failure": None,
           "measures": {"duration": 2.0, "windows": windows}}
    if kind == "diverged":
        row["diverged"] = {"message": "joint speed beyond the bound"}
    elif kind == "fell":
        row["measures"]["walk"] = {"fell": True}
    return row


def _rows():
    """a-0: x at 0.05 on seeds 1-7, 0.2 on 8-10, y at 0.1: holds on 7/10, mean x - y =
    (7 (-0.05) + 3 (0.1)) / 10 = -0.005. a-1: x diverges on seed 1 (does not hold), y on
    seed 2 (holds), x falls on seed 3 (does not hold), equal elsewhere (not strictly lower):
    1/10, 7 seeds both ran, mean 0. b-0: only x ran, so the claim has no pair there."""
    rows = []
    for seed in range(1, 11):
        rows += [_row("x", "a", 0, seed, 0.05 if seed <= 7 else 0.2), _row("y", "a", 0, seed, 0.1),
                 _row("x", "a", 1, seed, 0.1, {1: "diverged", 3: "fell"}.get(seed, "measured")),
                 _row("y", "a", 1, seed, 0.1, "diverged" if seed == 2 else "measured"),
                 _row("x", "b", 0, seed, 0.1)]
    return rows


def _claim(**changes):
    return Claim(**({"name": "c", "robot": "arm", "statement": "x tracks better than y",
                     "law": "x", "other": "y", "measure": "joint_rms"} | changes))


def test_a_claim_holds_on_the_hand_counted_seeds_with_an_interval_around_the_share():
    table = evaluate_claim(_claim(), _rows(), _ladder())
    assert list(table) == ["a"]  # b has rows of one law only
    first, second = table["a"]
    assert (first["k"], first["n"], first["share"]) == (7, 10, 0.7)
    assert first["interval"][0] <= 0.7 <= first["interval"][1] and first["interval"][0] < 0.7
    assert first["mean_difference"] == pytest.approx(-0.005, abs=1e-15)
    assert first["both_ran"] == 10
    assert (second["k"], second["n"], second["share"], second["both_ran"]) == (1, 10, 0.1, 7)
    assert (second["only_law_ran"], second["only_other_ran"], second["neither_ran"]) == (1, 2, 0)
    assert second["mean_difference"] == pytest.approx(0.0, abs=1e-15)
    assert second["value"] == 2.5 and second["interval"][0] <= 0.1 <= second["interval"][1]


def test_the_direction_and_the_measure_are_the_claims():
    higher = evaluate_claim(_claim(better="higher", measure="chattering"), _rows(), _ladder())
    first = higher["a"][0]
    assert (first["k"], first["n"]) == (3, 10)  # x's chattering is higher on seeds 8-10
    assert first["mean_difference"] == pytest.approx(-0.05, abs=1e-14)  # 10 x the RMS's
    assert evaluate_claim(_claim(categories=("b",)), _rows(), _ladder()) == {}


def test_a_measure_is_read_over_the_criterions_window():
    row = _row("x", "a", 0, 1, 0.3)
    row["measures"]["windows"]["1"]["rms"] = [0.3, 0.4]
    assert measure_value(row, "joint_rms", 1.0) == pytest.approx(0.125 ** 0.5, abs=1e-15)
    assert measure_value(row, "joint_rms", 0.0) == pytest.approx(0.7, abs=1e-15)
    assert measure_value(row, "chattering_power_share", 1.0) is None


def test_the_table_shows_k_of_n_share_and_interval():
    text = claims_markdown(_rows(), _ladder(), [_claim(), _claim(robot="exo")])
    assert "| a | 0 (size) | 7/10 | 0.70 |" in text and "| -0.005 | 10 / 0 / 0 / 0 |" in text
    assert "| a | 2.5 (size) | 1/10 | 0.10 |" in text and "| 0 | 7 / 1 / 2 / 0 |" in text
    assert text.count("**Claim:") == 1  # the exo's claim is not the arm's
    assert "holds on every seed in 0, on a majority of the seeds in 1 and on none in 0" in text
    assert "on 8 of 20 paired runs" in text
    assert "Not run here: b (`smclab bench arm --laws x,y --categories b --out RESULTS`)" in text
    empty = claims_markdown(_rows()[:0], _ladder(), [_claim()])
    assert "`smclab bench arm --laws x,y --out RESULTS` runs them" in empty


GOOD = """claims:
  - {name: c, robot: arm, statement: s, law: rise, other: twisting, measure: chattering}
"""


@pytest.mark.parametrize("change, culprit", [
    (("chattering}", "chatering}"), "unknown measure 'chatering' (did you mean 'chattering'?)"),
    (("law: rise", "law: nope"), "claims[0].law: unknown law 'nope'"),
    (("robot: arm", "robot: nope"), "no benchmark ladder for 'nope'"),
    (("measure:", "categories: [nope], measure:"), "unknown category 'nope'"),
    (("measure:", "better: less, measure:"), "better must be lower or higher"),
    (("other: twisting", "other: rise"), "law and other are both 'rise'"),
    (("name: c,", "nme: c,"), "did you mean 'name'"),
])
def test_bad_claims_are_refused_naming_the_culprit(change, culprit):
    ladders = {"arm": load_ladder("arm")}
    claims_from_text(GOOD, ladders=ladders)
    with pytest.raises(ValueError, match=re.escape(culprit)):
        claims_from_text(GOOD.replace(*change), ladders=ladders)


def test_the_shipped_claims_and_the_commands_of_absent_rows(tmp_path):
    text = (resources.files("smclab.experiments") / "bench_claims.yaml").read_text()
    claims_from_text(text, ladders={r: load_ladder(r) for r in available_ladders()})
    claims = {c.robot: c for c in load_claims()}
    assert (claims["exo"].law, claims["exo"].other) == ("astsmc", "smc")
    assert (claims["nao"].law, claims["nao"].other) == ("tde", "pd")
    assert (claims["arm"].law, claims["arm"].measure) == ("rise", "chattering")
    (tmp_path / "bench-arm").mkdir()
    (tmp_path / "bench-arm" / "rows.json").write_text("{}")
    text = absent_claims_markdown(tmp_path, load_claims())
    assert "`smclab bench exo --laws astsmc,smc --out RESULTS`" in text
    assert "`smclab bench nao --laws tde,pd --out RESULTS`" in text and "bench arm" not in text
