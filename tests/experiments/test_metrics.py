"""Metrics of a run: lookup of nested keys, scalars, and series reductions."""

from __future__ import annotations

import pytest

from experiments.metrics import MISSING, MetricError, lookup, missing_sources, reduce_metric
from experiments.study import MetricSpec

RUN = {"realized": 12, "steps": [10, 8, 6, 4], "score": {"left": 3}, "flag": True,
       "empty": [], "bad": [1, None]}


def _reduce(name: str, **spec: object) -> float:
    return reduce_metric(RUN, name, MetricSpec(**spec))


def test_lookup_follows_dots_through_nested_tables() -> None:
    assert lookup(RUN, "score.left") == 3
    assert lookup(RUN, "score.right") is MISSING
    assert lookup(RUN, "realized.x") is MISSING
    assert missing_sources(RUN, ["realized", "score.left", "nope"]) == ["nope"]


@pytest.mark.parametrize(("spec", "expected"), [
    ({"source": "realized"}, 12.0),
    ({"source": "score.left"}, 3.0),
    ({"source": "steps", "reduce": "mean"}, 7.0),
    ({"source": "steps", "reduce": "last"}, 4.0),
    ({"source": "steps", "reduce": "last", "n": 2}, 5.0),
    ({"source": "steps", "reduce": "first", "n": 3}, 8.0),
    ({"source": "steps", "reduce": "sum"}, 28.0),
    ({"source": "steps", "reduce": "min"}, 4.0),
    ({"source": "steps", "reduce": "max"}, 10.0),
    # trapezoids of width 1 under 10, 8, 6, 4: (10+8)/2 + (8+6)/2 + (6+4)/2
    ({"source": "steps", "reduce": "auc"}, 21.0),
    ({"source": "steps", "reduce": "last", "n": 99}, 7.0),
])
def test_reductions(spec: dict, expected: float) -> None:
    assert _reduce("m", **spec) == pytest.approx(expected)


def test_a_metric_reads_its_own_name_by_default() -> None:
    assert _reduce("realized") == 12.0


@pytest.mark.parametrize(("name", "spec", "needle"), [
    ("nope", {}, "metric 'nope' is not in the run's metrics"),
    ("steps", {}, "is a series of 4 values; give steps a reduce of mean"),
    ("realized", {"reduce": "mean"}, "metric 'realized' is not a series (got int)"),
    ("flag", {}, "metric 'flag' = True is not a finite number"),
    ("empty", {"reduce": "mean"}, "metric 'empty' is an empty series"),
    ("bad", {"reduce": "mean"}, "series value None is not a finite number"),
])
def test_shape_errors_name_the_metric(name: str, spec: dict, needle: str) -> None:
    with pytest.raises(MetricError) as err:
        _reduce(name, **spec)
    assert needle in str(err.value)
