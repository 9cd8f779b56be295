"""Minimal networks of STNs at 50, 200 and 1000 points: Johnson (scipy) and Floyd--Warshall (numpy).

Run with ``make bench`` or
``pytest tests/benchmarks/test_stn_bench.py --benchmark-only --benchmark-enable``.

The networks are consistent random STNs with four constraints per point (bounds
around a hidden schedule; some rigid, some one-sided), the shape of a plan.  The
timed call is :func:`coach.stn.minimal_network`, what a user of the package calls.
networkx's Johnson (pure Python Dijkstra, and it builds every path) is timed at 50
and 200 points for reference.  The last test times the two default candidates
side by side at 50 and 1000 points and checks ``auto`` (the default) picks the
faster one at each.
"""

from __future__ import annotations

import time

import networkx as nx
import numpy as np
import pytest

from coach.stn import minimal_network
from coach.stn.apsp import choose_method
from tests.coach.stn.networks import random_stn

SIZES = (50, 200, 1000)
ROUNDS = {50: 50, 200: 20, 1000: 3}


def network(n: int):
    return random_stn(np.random.default_rng(n), n, 4 * n, consistent=True)


@pytest.mark.parametrize("n", SIZES)
@pytest.mark.parametrize("method", ["johnson", "floyd-warshall"])
def test_minimal_network(benchmark, n, method):
    stn = network(n)
    benchmark.group = f"stn minimal network, {n} points"
    d = benchmark.pedantic(minimal_network, args=(stn,), kwargs={"method": method},
                           rounds=ROUNDS[n], iterations=1, warmup_rounds=1)
    other = "floyd-warshall" if method == "johnson" else "johnson"
    np.testing.assert_allclose(d, minimal_network(stn, method=other), atol=1e-9)


@pytest.mark.parametrize("n", SIZES[:2])
def test_networkx_johnson_for_reference(benchmark, n):
    stn = network(n)
    w = stn.weights()
    graph = nx.DiGraph()
    graph.add_nodes_from(range(n))
    for i, j in zip(*np.nonzero(np.isfinite(w) & ~np.eye(n, dtype=bool)), strict=True):
        graph.add_edge(int(i), int(j), weight=float(w[i, j]))
    benchmark.group = f"stn minimal network, {n} points"
    paths = benchmark.pedantic(nx.johnson, args=(graph,), kwargs={"weight": "weight"},
                               rounds=max(3, ROUNDS[n] // 5), iterations=1)
    d = minimal_network(stn)
    s, t = 0, n - 1
    if t in paths[s]:
        route = paths[s][t]
        assert sum(w[a, b] for a, b in zip(route, route[1:], strict=False)) == pytest.approx(d[s, t])


def best_of(stn, method: str, k: int) -> float:
    times = []
    for _ in range(k):
        t0 = time.perf_counter()
        minimal_network(stn, method=method)
        times.append(time.perf_counter() - t0)
    return min(times)


def test_auto_picks_the_faster_side_by_side(benchmark):
    """At 50 points Floyd--Warshall is faster, at 1000 Johnson: ``auto`` takes each."""
    benchmark.group = "stn auto"
    small, large = network(50), network(1000)
    benchmark.pedantic(minimal_network, args=(small,), rounds=20, iterations=1)
    fw50, j50 = best_of(small, "floyd-warshall", 50), best_of(small, "johnson", 50)
    fw1000, j1000 = best_of(large, "floyd-warshall", 3), best_of(large, "johnson", 3)
    print(f"\n50 points: floyd-warshall {fw50 * 1e3:.2f} ms, johnson {j50 * 1e3:.2f} ms; "
          f"1000 points: floyd-warshall {fw1000 * 1e3:.0f} ms, johnson {j1000 * 1e3:.0f} ms")
    assert choose_method(50) == "floyd-warshall" and fw50 < j50
    assert choose_method(1000) == "johnson" and 2 * j1000 < fw1000
