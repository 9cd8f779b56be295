"""Dotted override paths: parsing, setting, and one-line errors naming the path."""

from __future__ import annotations

import pytest

from experiments.overrides import OverrideError, apply_overrides, parse_path, set_path

BASE = {
    "domain": "bench",
    "world": {"period": 10},
    "agents": [{"name": "echo", "type": "echo"}, {"name": "coach", "type": "echo",
                                                   "params": {"trust": 0.5}}],
}


def test_parse_path_splits_names_indices_and_selectors() -> None:
    assert parse_path("world.period") == ["world", "period"]
    assert parse_path("agents[0].think.ticks") == ["agents", 0, "think", "ticks"]
    assert parse_path("agents[coach].params.trust") == ["agents", ("name", "coach"), "params",
                                                        "trust"]
    assert parse_path("agents[-1].count") == ["agents", -1, "count"]


@pytest.mark.parametrize("bad", ["", "a..b", "a.", "[0].x", "a[0]b", "a b", "a[]", ".a"])
def test_malformed_paths_are_rejected(bad: str) -> None:
    with pytest.raises(OverrideError) as err:
        parse_path(bad)
    assert "\n" not in str(err.value)


def test_overrides_set_nested_values_without_touching_the_base() -> None:
    out = apply_overrides(BASE, {
        "world.period": 5,
        "agents[0].think.ticks": 3,          # think is absent: created
        "agents[coach].params.trust": 0.9,
        "end_time": 100,
    })
    assert out["world"] == {"period": 5}
    assert out["agents"][0]["think"] == {"ticks": 3}
    assert out["agents"][1]["params"] == {"trust": 0.9}
    assert out["end_time"] == 100
    assert BASE["world"] == {"period": 10}
    assert "think" not in BASE["agents"][0]
    assert BASE["agents"][1]["params"] == {"trust": 0.5}


def test_override_values_are_copied() -> None:
    value = {"x": [1, 2]}
    out = apply_overrides(BASE, {"world.table": value})
    value["x"].append(3)
    assert out["world"]["table"] == {"x": [1, 2]}


@pytest.mark.parametrize(("path", "needle"), [
    ("agents[5].count", "index 5 is out of range (the list has 2 entries)"),
    ("agents[nobody].count", "no entry named 'nobody' (entries: echo, coach)"),
    ("world.period.x", "world.period is not a table"),
    ("domain[0]", "domain is not a list"),
])
def test_paths_that_cannot_be_followed_name_the_path(path: str, needle: str) -> None:
    cfg = apply_overrides(BASE, {})
    with pytest.raises(OverrideError) as err:
        set_path(cfg, path, 1)
    assert str(err.value) == f"{path}: {needle}"
