"""Simple Temporal Networks: time points, interval constraints and their distance graph.

An STN (Dechter, Meiri and Pearl 1991) has time points ``X0 .. Xn-1`` and
constraints ``lo <= Xj - Xi <= hi``, where ``lo`` may be ``-inf`` and ``hi``
``+inf``.  Its *distance graph* has an edge ``i -> j`` of weight ``hi`` (``Xj - Xi <= hi``)
and an edge ``j -> i`` of weight ``-lo`` (``Xi - Xj <= -lo``) for each constraint.
The network is consistent exactly when that graph has no negative cycle, and the
shortest-path distance ``d(i, j)`` is then the tightest upper bound on ``Xj - Xi``
(:mod:`coach.stn.apsp`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

INF = math.inf


class STNError(ValueError):
    """A constraint or point that cannot be part of a network (bad index, ``lo > hi``, NaN)."""


@dataclass(frozen=True)
class Constraint:
    """``lo <= X[j] - X[i] <= hi``; ``lo`` may be ``-inf`` and ``hi`` ``+inf``."""

    i: int
    j: int
    lo: float
    hi: float


@dataclass(frozen=True)
class Edge:
    """An edge of the distance graph: ``X[dst] - X[src] <= weight``.

    ``constraint`` is the index of the constraint it comes from and ``bound``
    which of its bounds: ``"upper"`` (``hi``, ``i -> j``) or ``"lower"`` (``-lo``, ``j -> i``).
    """

    src: int
    dst: int
    weight: float
    constraint: int
    bound: str


@dataclass(frozen=True)
class Conflict:
    """A negative cycle of the distance graph: the constraints that cannot hold together.

    ``edges`` go round the cycle in order (each ``dst`` is the next ``src``);
    ``weight`` is their sum, below zero.
    """

    edges: tuple[Edge, ...]

    @property
    def weight(self) -> float:
        return float(sum(e.weight for e in self.edges))

    @property
    def constraints(self) -> list[int]:
        """The indices of the constraints on the cycle, in cycle order, each once."""
        return list(dict.fromkeys(e.constraint for e in self.edges))


class STN:
    """A Simple Temporal Network: named time points and interval constraints.

    ``points`` are the names (their positions are the indices constraints use).
    Several constraints on one pair are allowed: they intersect.
    """

    def __init__(self, points: Sequence[str] | int, constraints: Iterable[Constraint | Sequence] = ()):
        if isinstance(points, int):
            points = [f"X{k}" for k in range(points)]
        self.points: list[str] = list(points)
        self.constraints: list[Constraint] = []
        for c in constraints:
            if isinstance(c, Constraint):
                self.add(c.i, c.j, c.lo, c.hi)
            else:
                self.add(*c)

    @property
    def n(self) -> int:
        return len(self.points)

    def add(self, i: int, j: int, lo: float = -INF, hi: float = INF) -> int:
        """Add ``lo <= X[j] - X[i] <= hi`` and return its index; :class:`STNError` if it is malformed."""
        for name, k in (("i", i), ("j", j)):
            if not 0 <= k < self.n:
                raise STNError(f"point index {name}={k} out of range 0..{self.n - 1}")
        lo, hi = float(lo), float(hi)
        if math.isnan(lo) or math.isnan(hi):
            raise STNError("a bound is NaN")
        if lo == INF or hi == -INF:
            raise STNError(f"lo={lo} and hi={hi}: lo cannot be +inf nor hi -inf")
        if lo > hi:
            raise STNError(f"lo {lo:g} > hi {hi:g}")
        self.constraints.append(Constraint(int(i), int(j), lo, hi))
        return len(self.constraints) - 1

    def edges(self) -> list[Edge]:
        """The distance graph's edges (finite bounds only), two per constraint at most."""
        out = []
        for k, c in enumerate(self.constraints):
            if c.hi < INF:
                out.append(Edge(c.i, c.j, c.hi, k, "upper"))
            if c.lo > -INF:
                out.append(Edge(c.j, c.i, -c.lo, k, "lower"))
        return out

    def weights(self) -> np.ndarray:
        """The distance graph as an ``n x n`` matrix: the tightest direct bound, ``inf`` if none, 0 on the diagonal."""
        w = np.full((self.n, self.n), INF)
        np.fill_diagonal(w, 0.0)
        if self.constraints:
            i, j, lo, hi = (np.array(col) for col in zip(*((c.i, c.j, c.lo, c.hi)
                                                           for c in self.constraints), strict=True))
            np.minimum.at(w, (i, j), hi)
            np.minimum.at(w, (j, i), -lo)
        return w

    def conflict(self) -> Conflict | None:
        """A negative cycle if the network is inconsistent, ``None`` if it is consistent.

        Bellman-Ford from a virtual source joined to every point by a zero edge,
        each round relaxing all edges at once (numpy).  Consistent networks settle
        within ``n + 1`` rounds.  After that the predecessor graph is searched for a
        cycle every round: any cycle in it is negative (every predecessor edge
        satisfies ``d[v] >= d[p] + w`` and the edge into the most recently updated
        point on the cycle holds strictly), and one must appear because distances on
        a negative cycle fall without bound while a predecessor tree bounds them below.
        """
        edges = self.edges()
        n = self.n
        if not edges:
            return None
        src = np.array([e.src for e in edges])
        dst = np.array([e.dst for e in edges])
        w = np.array([e.weight for e in edges])
        dist = np.zeros(n)
        pred = np.full(n, -1)  # the edge index that last lowered each point
        rounds = 0
        while True:
            rounds += 1
            cand = dist[src] + w
            better = cand < dist[dst]
            if not better.any():
                return None
            idx = np.flatnonzero(better)
            # one winning edge per point: the smallest candidate (then the lowest edge index)
            order = idx[np.lexsort((idx, cand[idx], dst[idx]))]
            targets, first = np.unique(dst[order], return_index=True)
            win = order[first]
            dist[targets] = cand[win]
            pred[targets] = win
            if rounds > n:
                cycle = _predecessor_cycle(pred, src)
                if cycle is not None:
                    return Conflict(tuple(edges[k] for k in cycle))
            if rounds > 100 * (n + 1):  # cannot happen (see above); never loop forever
                raise RuntimeError("Bellman-Ford did not find the negative cycle it detected")

    def is_consistent(self) -> bool:
        return self.conflict() is None


def _predecessor_cycle(pred: np.ndarray, src: np.ndarray) -> list[int] | None:
    """The edges of a cycle in the predecessor graph (in cycle order), or ``None``."""
    n = pred.size
    state = np.zeros(n, dtype=np.int8)  # 0 unseen, 1 on the current walk, 2 done
    for start in range(n):
        walk = []
        v = start
        while v >= 0 and state[v] == 0:
            state[v] = 1
            walk.append(v)
            v = int(src[pred[v]]) if pred[v] >= 0 else -1
        if v >= 0 and state[v] == 1:  # closed a cycle at v
            at = walk.index(v)
            cyc = walk[at:]  # each point's predecessor is the next one in the list
            return [int(pred[u]) for u in reversed(cyc)]
        for u in walk:
            state[u] = 2
    return None
