"""All-pairs shortest paths of an STN's distance graph: its minimal network.

Two algorithms, same result:

* :func:`floyd_warshall` -- numpy, one vectorised ``n x n`` update per intermediate
  point: ``O(n^3)`` arithmetic in ``n`` numpy calls, independent of the number of
  constraints.
* :func:`johnson` -- ``scipy.sparse.csgraph.johnson``: Bellman-Ford reweighting, then
  Dijkstra from every point, compiled: ``O(n m + n^2 log n)`` for ``m`` edges.

:func:`minimal_network` picks by size (``method="auto"``, the default): Floyd--Warshall
below :data:`JOHNSON_FROM` points, Johnson from there on.  Measured side by side
(``tests/benchmarks/test_stn_bench.py``; README, "Simple Temporal Networks") on
random networks with four constraints per point, the shape of a plan:
Floyd--Warshall is about 2.4x faster at 50 points (0.27 ms against 0.63 ms: the
``n`` numpy calls cost less than building a sparse graph and running ``n``
Dijkstras), the two are level at 200-300 points, and Johnson is 2-3x faster at
400-500 and 3-5x at 1000 (0.28-0.57 s against 1.5-1.6 s on a shared machine),
where the ``n^3`` term and a matrix that no longer fits in cache dominate.  Set
plays have tens of points, so they get Floyd--Warshall; networkx's Johnson (pure
Python Dijkstra, and it builds every path) was 15-50x slower than either at 50 and
200 points, so it is not offered.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import NegativeCycleError
from scipy.sparse.csgraph import johnson as _scipy_johnson

from coach.stn.network import STN, Conflict

METHODS = ("auto", "johnson", "floyd-warshall")
DEFAULT_METHOD = "auto"
#: From this many points on, ``auto`` uses Johnson (the measured crossover).
JOHNSON_FROM = 300


def choose_method(n: int) -> str:
    """The faster algorithm for ``n`` points, as measured: ``floyd-warshall`` or ``johnson``."""
    return "johnson" if n >= JOHNSON_FROM else "floyd-warshall"


class Inconsistent(Exception):
    """The network has a negative cycle; ``conflict`` names the constraints on it."""

    def __init__(self, conflict: Conflict):
        super().__init__(f"inconsistent: negative cycle of weight {conflict.weight:g} "
                         f"through constraints {conflict.constraints}")
        self.conflict = conflict


def floyd_warshall(weights: np.ndarray) -> np.ndarray:
    """Shortest distances of the dense weight matrix ``weights`` (``inf``: no edge).

    Returns a new matrix; a negative diagonal entry means a negative cycle.
    """
    d = np.array(weights, dtype=float, copy=True)
    for k in range(d.shape[0]):
        # d[k, :] and d[:, k] do not change in round k unless d[k, k] < 0 (a negative cycle)
        np.minimum(d, d[:, k, None] + d[None, k, :], out=d)
    return d


def johnson(weights: np.ndarray) -> np.ndarray:
    """Shortest distances of ``weights`` by Johnson's algorithm (scipy, compiled).

    Raises :class:`scipy.sparse.csgraph.NegativeCycleError` on a negative cycle.
    """
    w = np.asarray(weights, dtype=float)
    rows, cols = np.nonzero(np.isfinite(w) & ~np.eye(w.shape[0], dtype=bool))
    # explicit zeros in a CSR matrix are edges for csgraph: zero-weight constraints stay
    graph = csr_matrix((w[rows, cols], (rows, cols)), shape=w.shape)
    return _scipy_johnson(graph, directed=True)


def minimal_network(stn: STN, method: str = DEFAULT_METHOD) -> np.ndarray:
    """The minimal network of ``stn`` as its distance matrix.

    ``d[i, j]`` is the tightest upper bound on ``X[j] - X[i]`` implied by the
    constraints (``inf``: unbounded), so ``-d[j, i] <= X[j] - X[i] <= d[i, j]`` and
    every value in that interval occurs in some solution.  ``method`` is ``auto``
    (by size, see the module docstring), ``johnson`` or ``floyd-warshall``.  Raises
    :class:`Inconsistent` (with the negative cycle) if the network has no solution.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; one of {', '.join(METHODS)}")
    if method == "auto":
        method = choose_method(stn.n)
    w = stn.weights()
    if np.any(np.diag(w) < 0):
        raise Inconsistent(stn.conflict())
    if method == "johnson":
        try:
            return johnson(w)
        except NegativeCycleError:
            raise Inconsistent(stn.conflict()) from None
    d = floyd_warshall(w)
    if np.any(np.diag(d) < 0):
        raise Inconsistent(stn.conflict())
    return d


def tighten(distance: np.ndarray, i: int, j: int, lo: float, hi: float) -> np.ndarray | None:
    """The minimal network after adding ``lo <= X[j] - X[i] <= hi``, in ``O(n^2)``.

    ``distance`` is a minimal network (left unchanged).  Returns ``None`` if the
    new constraint contradicts it: ``[lo, hi]`` misses ``[-d[j, i], d[i, j]]``.
    For a planner that adds constraints one at a time, this replaces a full
    all-pairs computation per step.
    """
    if lo > hi:
        raise ValueError(f"lo {lo:g} > hi {hi:g}")
    d = np.array(distance, dtype=float, copy=True)
    if hi < -d[j, i] or lo > d[i, j]:
        return None
    for u, v, w in ((i, j, hi), (j, i, -lo)):
        if w < d[u, v]:  # a shorter u -> v: every a -> u -> v -> b may now be shorter
            np.minimum(d, d[:, u, None] + w + d[None, v, :], out=d)
    return d
