"""MASTN plans: owners, local views, who must hear of each point."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coach.mastn import MASTN, PlanError
from coach.stn import STN, minimal_network

from .plans import pass_play


def test_local_view_is_the_minimal_network_restricted_to_what_concerns_the_agent():
    # a0 and a1 share a constraint; a2's points are unrelated to theirs
    stn = STN(["x", "y", "z", "u", "v"], [(0, 1, 1, 3), (1, 2, 2, 4), (3, 4, 0, 5)])
    plan = MASTN(stn, ["a0", "a0", "a1", "a2", "a2"])
    view = plan.local_view("a1")
    assert view.points == (0, 1, 2) and view.own == (False, False, True)
    np.testing.assert_array_equal(view.distance, minimal_network(stn)[np.ix_([0, 1, 2], [0, 1, 2])])
    assert view.distance[0, 2] == 7  # implied through y: the view holds it directly
    assert plan.local_view("a2").points == (3, 4)
    assert plan.audience(1) == ["a1"] and plan.audience(3) == []


def test_the_origin_is_in_every_view():
    stn = STN(["start", "x", "y"], [(1, 2, 1, 2)])
    plan = MASTN(stn, ["c", "a", "b"], origin=0)
    assert plan.local_view("a").points == (0, 1, 2)


def test_pass_play_views():
    plan = pass_play()
    assert plan.agents == ["A", "B", "C"]
    assert all(plan.local_view(a).points == tuple(range(6)) for a in plan.agents)


@pytest.mark.parametrize("kwargs, message", [
    ({"owners": ["a"]}, "1 owners for 2 points"),
    ({"owners": ["a", "b c"]}, "only letters, digits and _"),
    ({"owners": ["a", "b"], "plan_id": "pp"}, "one lower-case letter"),
    ({"owners": ["a", "b"], "origin": 5}, "origin 5 is not a point"),
    ({"owners": ["a", "b"], "observable": [True]}, "1 observability flags"),
])
def test_malformed_plans(kwargs, message):
    with pytest.raises(PlanError, match=message):
        MASTN(STN(["x", "y"], [(0, 1, 0, 1)]), **kwargs)


def test_an_inconsistent_plan_is_refused_with_its_cycle():
    stn = STN(["x", "y"], [(0, 1, 2, 3), (1, 0, 0, math.inf)])
    with pytest.raises(PlanError, match=r"constraints \[1, 0\] form a negative cycle"):
        MASTN(stn, ["a", "b"])


def test_an_agent_without_points_has_no_view():
    with pytest.raises(PlanError, match="owns no point"):
        pass_play().local_view("D")
