"""Atomic, strict-JSON result files."""

import json
import math

import pytest

from smclab.diagrams.io import json_safe, write_json


def _strict(text):
    def refuse(name):
        raise ValueError(f"non-JSON constant {name}")
    return json.loads(text, parse_constant=refuse)


def test_undefined_values_are_written_as_null(tmp_path):
    data = {"gap": float("nan"), "rms": {"j1": math.inf, "j2": 0.5}, "times": [1.0, -math.inf],
            "fell": False, "n": 3}
    write_json(tmp_path / "m.json", data)
    loaded = _strict((tmp_path / "m.json").read_text())
    assert loaded == {"gap": None, "rms": {"j1": None, "j2": 0.5}, "times": [1.0, None],
                      "fell": False, "n": 3}
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]  # no temporaries left
    assert json_safe((1, float("nan"))) == [1, None]


def test_a_value_json_cannot_hold_fails_before_the_file_is_touched(tmp_path):
    target = tmp_path / "m.json"
    target.write_text("old\n")
    with pytest.raises(TypeError):
        write_json(target, {"bad": object()})
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]
