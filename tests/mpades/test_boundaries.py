"""Data crossing a boundary is JSON data, identically on every host; mistakes are loud."""

from __future__ import annotations

import json

import pytest

from mpades.canonical import NotJSONError, to_json
from mpades.config import parse_config
from mpades.runner import run

WORLD = "tests.mpades.surprise_world:SurpriseWorld"
AGENTS = "tests.mpades.surprise_world"


def config(data="plain", agent="Mover", host="inprocess", count=2, **world):
    return parse_config({
        "domain": WORLD, "end_time": 100, "seed": 3, "world": {"data": data, **world},
        "agents": [{"name": "m", "type": f"{AGENTS}:{agent}", "count": count, "host": host}],
    })


def test_numpy_scalars_and_arrays_convert_exactly():
    import numpy as np

    data = {"a": np.arange(3), "b": (np.int64(2), np.float32(0.1)), "c": np.bool_(True),
            "d": np.array([[1.5, 2.0]])}
    assert to_json(data) == {"a": [0, 1, 2], "b": [2, float(np.float32(0.1))], "c": True,
                             "d": [[1.5, 2.0]]}
    out = to_json(data)
    assert type(out["a"][0]) is int and type(out["c"]) is bool and type(out["b"][1]) is float


@pytest.mark.parametrize("value, needle", [
    ({"x": [1, {2}]}, "set at ['x'][1] is not JSON data"),
    ({1: "a"}, "dict key 1 (int) is not JSON data"),
    ({"o": object()}, "object at ['o'] is not JSON data"),
])
def test_what_is_not_json_is_refused_naming_where_and_type(value, needle):
    with pytest.raises(NotJSONError, match="^sense\\('a', 3\\): ") as err:
        to_json(value, "sense('a', 3)")
    assert needle in str(err.value) and "\n" not in str(err.value)


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_numpy_sensations_reach_every_host_as_the_same_lists(host):
    plain = run(config("plain"))
    numpy = run(config("numpy", host=host))
    assert numpy["lost"] == {}  # Mover asserts it sees a list, on every host
    assert numpy["digest"] == plain["digest"]
    assert numpy["think"]["m-0"]["actions"] == plain["think"]["m-0"]["actions"] > 0


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_set_sensation_is_refused_with_the_same_line_on_every_host(host):
    with pytest.raises(NotJSONError) as err:
        run(config("set", host=host))
    assert str(err.value).startswith(
        "world SurpriseWorld: sense('m-0', 0): set at ['seen'] is not JSON data")


def test_numpy_metrics_are_numbers_in_summary_json(tmp_path):
    summary = run(config("numpy"), tmp_path)
    written = json.loads((tmp_path / "summary.json").read_text())
    assert written["metrics"] == summary["metrics"]
    assert written["metrics"]["moves"] == summary["think"]["m-0"]["actions"] * 2
    assert isinstance(written["metrics"]["mean"], float)
    assert isinstance(written["metrics"]["per_agent"], list)


def test_metrics_that_are_not_json_fail_the_run_in_one_line_keeping_the_summary(tmp_path):
    with pytest.raises(NotJSONError):
        run(config("set-metrics"), tmp_path)
    written = json.loads((tmp_path / "summary.json").read_text())
    assert written["status"] == "error" and written["events"] > 0
    assert written["error"].startswith(
        "NotJSONError: world SurpriseWorld: metrics(): set at ['agents'] is not JSON data")


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_numpy_actions_are_converted_like_sensations(host):
    summary = run(config(agent="NumpyMover", host=host))
    assert summary["lost"] == {} and summary["think"]["m-0"]["rejected"] == 0


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_an_action_that_is_not_json_loses_the_agent_with_the_same_line(host):
    summary = run(config(agent="SetMover", host=host, count=1))
    assert summary["lost"] == {"m": "bad action: ctx.act(): set is not JSON data (JSON data is "
                                     "dict (str keys), list, str, int, float, bool or None; "
                                     "numpy scalars and arrays are converted)"}
