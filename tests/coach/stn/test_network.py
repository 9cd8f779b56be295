"""STN consistency: a negative cycle exactly when linear programming finds no solution."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coach.stn import STN, STNError

from .networks import lp_feasible, random_stn


def assert_is_negative_cycle(stn: STN, conflict) -> None:
    """The conflict's edges are the network's own, form a closed walk, and sum below zero."""
    edges = conflict.edges
    assert edges
    for a, b in zip(edges, edges[1:] + edges[:1], strict=True):
        assert a.dst == b.src
    for e in edges:
        c = stn.constraints[e.constraint]
        if e.bound == "upper":
            assert (e.src, e.dst, e.weight) == (c.i, c.j, c.hi)
        else:
            assert (e.src, e.dst, e.weight) == (c.j, c.i, -c.lo)
    assert conflict.weight < 0
    # dropping the cycle's constraints must not be needed to see it: the cycle alone is infeasible
    alone = STN(stn.points, [stn.constraints[k] for k in conflict.constraints])
    assert not lp_feasible(alone)


@pytest.mark.parametrize("seed", range(6))
def test_consistent_exactly_when_linprog_finds_a_solution(seed):
    rng = np.random.default_rng(seed)
    verdicts = {True: 0, False: 0}
    for _ in range(60):
        n = int(rng.integers(2, 9))
        stn = random_stn(rng, n, int(rng.integers(1, 3 * n)))
        conflict = stn.conflict()
        feasible = lp_feasible(stn)
        assert (conflict is None) == feasible
        if conflict is not None:
            assert_is_negative_cycle(stn, conflict)
        verdicts[feasible] += 1
    assert min(verdicts.values()) >= 10  # both outcomes exercised


def test_networks_built_around_a_schedule_are_consistent():
    rng = np.random.default_rng(7)
    for _ in range(50):
        n = int(rng.integers(2, 30))
        assert random_stn(rng, n, 3 * n, consistent=True).is_consistent()


def test_larger_inconsistent_networks_give_a_genuine_cycle():
    rng = np.random.default_rng(11)
    found = 0
    for _ in range(20):
        stn = random_stn(rng, 60, 150)
        conflict = stn.conflict()
        assert (conflict is None) == lp_feasible(stn)
        if conflict is not None:
            found += 1
            assert_is_negative_cycle(stn, conflict)
    assert found >= 10


def test_a_long_cycle_is_reported_whole():
    # X0 -> X1 -> ... -> X9 each at least 1 later, but X9 at most 5 after X0
    stn = STN(10, [(k, k + 1, 1, math.inf) for k in range(9)] + [(0, 9, -math.inf, 5)])
    conflict = stn.conflict()
    assert sorted(conflict.constraints) == list(range(10))
    assert conflict.weight == -4


def test_a_point_cannot_precede_itself():
    stn = STN(["a"], [(0, 0, 1, 2)])
    conflict = stn.conflict()
    assert conflict.constraints == [0] and conflict.weight == -1


def test_empty_and_unconstrained_networks_are_consistent():
    assert STN(0).is_consistent()
    assert STN(3, [(0, 1, -math.inf, math.inf)]).is_consistent()


@pytest.mark.parametrize("args, message", [
    ((0, 3, 0, 1), "j=3 out of range"),
    ((-1, 1, 0, 1), "i=-1 out of range"),
    ((0, 1, 5, 2), "lo 5 > hi 2"),
    ((0, 1, math.nan, 2), "NaN"),
    ((0, 1, math.inf, math.inf), "lo cannot be +inf"),
])
def test_malformed_constraints_are_refused(args, message):
    stn = STN(3)
    with pytest.raises(STNError, match=message.replace("+", r"\+")):
        stn.add(*args)
    assert stn.constraints == []
