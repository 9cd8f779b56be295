"""Minimal networks: both algorithms agree with each other, with LP and with the published example."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coach.stn import STN, Inconsistent, floyd_warshall, johnson, minimal_network

from .networks import lp_feasible, lp_max_difference, random_stn


def bellman_ford_rows(stn: STN) -> np.ndarray:
    """Brute force: one plain Bellman-Ford per source over the constraint list."""
    edges = [(e.src, e.dst, e.weight) for e in stn.edges()]
    out = np.full((stn.n, stn.n), math.inf)
    for s in range(stn.n):
        d = out[s]
        d[s] = 0.0
        for _ in range(stn.n):
            for u, v, w in edges:
                if d[u] + w < d[v]:
                    d[v] = d[u] + w
    return out


def test_dechter_meiri_pearl_john_and_fred():
    """Dechter, Meiri and Pearl (1991): John by car, Fred in the carpool.

    X0 is 7:00; John leaves home (X1) between 7:10 and 7:20 and drives 30-40
    minutes to work (X2); Fred leaves (X3) and rides 40-50 minutes in the carpool
    to work (X4), arriving between 8:00 and 8:10; John arrives 10-20 minutes after
    Fred left.  The paper's minimal network (its distance matrix d):
    John leaves 7:10-7:20, arrives 7:40-7:50; Fred leaves 7:20-7:30.
    """
    stn = STN(["X0", "X1", "X2", "X3", "X4"],
              [(0, 1, 10, 20), (1, 2, 30, 40), (3, 2, 10, 20), (3, 4, 40, 50), (0, 4, 60, 70)])
    published = np.array([[0, 20, 50, 30, 70],
                          [-10, 0, 40, 20, 60],
                          [-40, -30, 0, -10, 30],
                          [-20, -10, 20, 0, 50],
                          [-60, -50, -20, -40, 0]], dtype=float)
    for method in ("johnson", "floyd-warshall"):
        np.testing.assert_array_equal(minimal_network(stn, method=method), published)


@pytest.mark.parametrize("seed", range(4))
def test_minimal_network_is_each_differences_lp_maximum(seed):
    rng = np.random.default_rng(100 + seed)
    checked = 0
    while checked < 8:
        n = int(rng.integers(2, 7))
        stn = random_stn(rng, n, int(rng.integers(1, 2 * n + 1)), consistent=True)
        d = minimal_network(stn)
        for i in range(n):
            for j in range(n):
                best = lp_max_difference(stn, i, j)
                if math.isinf(best):
                    assert d[i, j] == math.inf
                else:
                    assert d[i, j] == pytest.approx(best, abs=1e-7)
        checked += 1


@pytest.mark.parametrize("seed", range(4))
def test_both_algorithms_equal_bellman_ford_per_source(seed):
    rng = np.random.default_rng(200 + seed)
    for _ in range(15):
        n = int(rng.integers(2, 25))
        stn = random_stn(rng, n, 3 * n, consistent=True, p_open=0.3)
        brute = bellman_ford_rows(stn)
        np.testing.assert_array_equal(minimal_network(stn, "johnson"), brute)
        np.testing.assert_array_equal(minimal_network(stn, "floyd-warshall"), brute)


def test_float_bounds_agree_within_rounding():
    rng = np.random.default_rng(5)
    for _ in range(10):
        n = 40
        t = rng.uniform(0, 10, n)
        stn = STN(n)
        for _ in range(4 * n):
            i, j = rng.integers(n, size=2)
            gap = t[j] - t[i]
            stn.add(i, j, gap - rng.uniform(0, 1), gap + rng.uniform(0, 1))
        a, b = minimal_network(stn, "johnson"), minimal_network(stn, "floyd-warshall")
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9)
        # the hidden schedule satisfies every implied bound
        assert np.all(t[None, :] - t[:, None] <= a + 1e-9)


@pytest.mark.parametrize("method", ["johnson", "floyd-warshall"])
def test_inconsistent_networks_raise_with_the_cycle(method):
    rng = np.random.default_rng(9)
    raised = 0
    for _ in range(40):
        stn = random_stn(rng, 8, 16)
        if lp_feasible(stn):
            minimal_network(stn, method)
            continue
        with pytest.raises(Inconsistent) as info:
            minimal_network(stn, method)
        assert info.value.conflict.weight < 0
        raised += 1
    assert raised >= 5


def test_raw_algorithms_report_negative_cycles_their_own_way():
    w = np.array([[0, 1], [-2, 0]], dtype=float)
    assert floyd_warshall(w)[0, 0] < 0
    from scipy.sparse.csgraph import NegativeCycleError
    with pytest.raises(NegativeCycleError):
        johnson(w)


def test_unknown_method():
    with pytest.raises(ValueError, match="unknown method"):
        minimal_network(STN(2), method="dijkstra")


@pytest.mark.parametrize("seed", range(3))
def test_tighten_equals_recomputing_and_detects_contradictions(seed):
    from coach.stn import tighten

    rng = np.random.default_rng(700 + seed)
    refused = 0
    for _ in range(10):
        n = int(rng.integers(2, 15))
        stn = random_stn(rng, n, n, consistent=True)
        d = minimal_network(stn)
        for _ in range(3 * n):
            i, j = (int(v) for v in rng.integers(n, size=2))
            mid = float(rng.integers(-40, 41))
            lo, hi = mid - float(rng.integers(0, 6)), mid + float(rng.integers(0, 6))
            new = tighten(d, i, j, lo, hi)
            trial = STN(stn.points, [*stn.constraints, (i, j, lo, hi)])
            if new is None:
                assert trial.conflict() is not None
                refused += 1
                continue
            stn = trial
            np.testing.assert_array_equal(new, minimal_network(stn))
            d = new
    assert refused >= 5
