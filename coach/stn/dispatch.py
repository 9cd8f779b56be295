"""Executing an STN: the dispatchable form and a dispatcher.

A network is *dispatchable* when executing its points greedily -- each at any
time inside its current window, once the points it must follow have run --
and propagating each execution only to the executed point's neighbours never
violates a constraint (Muscettola, Morris and Tsamardinos 1998).  The minimal
network is dispatchable; :func:`dispatchable_form` removes its dominated edges,
which keeps it dispatchable with far fewer edges, so each execution touches few
neighbours.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

INF = math.inf


def _close(a: np.ndarray, b: np.ndarray | float, tol: float) -> np.ndarray:
    return np.abs(a - b) <= tol * np.maximum(1.0, np.abs(a))


def rigid_components(distance: np.ndarray, tol: float = 1e-9) -> list[list[int]]:
    """Groups of points at fixed distances from each other (``d[i, j] = -d[j, i]``).

    Each group is sorted by time (its first point, the *leader*, comes earliest).
    """
    n = distance.shape[0]
    fin = np.isfinite(distance) & np.isfinite(distance.T)
    rigid = fin & _close(np.where(fin, distance + distance.T, 1.0), 0.0, tol)
    seen = np.zeros(n, dtype=bool)
    groups = []
    for i in range(n):
        if seen[i]:
            continue
        members = np.flatnonzero(rigid[i])
        seen[members] = True
        # offset from i: d[i, m]; the earliest member has the smallest offset
        groups.append([int(m) for m in members[np.lexsort((members, distance[i, members]))]])
    return groups


def dispatchable_form(distance: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """The minimum dispatchable network of a minimal network, as a weight matrix.

    ``distance`` is a minimal network (:func:`coach.stn.apsp.minimal_network`).
    Following Muscettola, Morris and Tsamardinos (1998): rigid components are
    collapsed (each member joined to the next, in time order, by its fixed
    distance both ways; only the leader keeps the component's other edges), then
    among the leaders every dominated edge is removed -- by the triangle rule, a
    non-negative edge ``A -> C`` is upper-dominated by a non-negative ``B -> C``,
    and a negative ``A -> C`` is lower-dominated by a negative ``A -> B``, when
    ``d[A, B] + d[B, C] = d[A, C]``.  Without rigid components no two edges
    dominate each other, so all dominated edges can go at once.

    Returns ``w`` with ``w[i, j]`` the edge ``X[j] - X[i] <= w[i, j]`` or ``inf``
    (no edge), 0 on the diagonal.  Its shortest paths are ``distance`` again.
    """
    d = np.asarray(distance, dtype=float)
    n = d.shape[0]
    w = np.full((n, n), INF)
    np.fill_diagonal(w, 0.0)
    groups = rigid_components(d, tol)
    for g in groups:
        for a, b in zip(g, g[1:], strict=False):
            w[a, b], w[b, a] = d[a, b], d[b, a]
    leaders = np.array([g[0] for g in groups])
    sub = d[np.ix_(leaders, leaders)]
    m = leaders.size
    keep = np.isfinite(sub) & ~np.eye(m, dtype=bool)
    for b in range(m):
        via = sub[:, b, None] + sub[None, b, :]  # d[A, B] + d[B, C] for every (A, C)
        tight = keep & _close(np.where(np.isfinite(via), via, np.nan), sub, tol)
        tight[b, :] = False
        tight[:, b] = False
        upper = (sub >= 0) & (sub[None, b, :] >= 0)  # A -> C and B -> C non-negative
        lower = (sub < 0) & (sub[:, b, None] < 0)  # A -> C and A -> B negative
        keep &= ~(tight & (upper | lower))
    rows, cols = np.nonzero(keep)
    w[leaders[rows], leaders[cols]] = sub[rows, cols]
    return w


class DispatchError(Exception):
    """An execution the dispatcher refuses; ``kind`` says why.

    ``"not-enabled"`` (a point it must follow has not run), ``"too-early"`` (before
    its window opens), ``"missed"`` (after its window closed), ``"executed"``
    (already run), ``"time"`` (earlier than an execution already made); callers
    such as :class:`coach.mastn.PlanExecutor` add their own (``"aborted"``, ``"not-own"``).
    """

    def __init__(self, kind: str, message: str):
        super().__init__(message)
        self.kind = kind


@dataclass(frozen=True)
class Window:
    """The times at which a point may still run: ``lo <= t <= hi``."""

    lo: float
    hi: float


class Dispatcher:
    """Runs the points of a dispatchable network one by one, keeping every window current.

    ``graph`` is a weight matrix (``graph[i, j]``: ``X[j] - X[i] <= graph[i, j]``,
    ``inf`` for none), usually :func:`dispatchable_form` or a minimal network.
    A point is *enabled* once every point it must follow has run: ``q`` with
    ``graph[p, q] < 0`` (``X[q]`` comes before ``X[p]``), and ``q < p`` with
    ``graph[p, q] = graph[q, p] = 0`` (simultaneous points run in index order), and
    ``q`` with ``waits[p, q]`` if given (a caller's extra precedences, such as a
    distributed executor's).  :meth:`execute` records a point's time and
    propagates it to the point's neighbours only -- ``O(n)`` per execution; on a
    dispatchable graph that is all it takes to keep every later window exact.  Time never goes back: executions are in non-decreasing time,
    none before ``start``.  Windows are checked with slack ``tol`` (absolute), so
    float rounding in the propagated bounds never closes a window.
    """

    def __init__(self, graph: np.ndarray, names: Sequence[str] | None = None, start: float = -INF,
                 tol: float = 1e-9, waits: np.ndarray | None = None):
        self.tol = tol
        self.graph = np.asarray(graph, dtype=float)
        self.n = self.graph.shape[0]
        self.names = list(names) if names is not None else [f"X{k}" for k in range(self.n)]
        self.lo = np.full(self.n, -INF)
        self.hi = np.full(self.n, INF)
        self.times = np.full(self.n, np.nan)
        self.now = start
        off = ~np.eye(self.n, dtype=bool)
        # points that must be simultaneous run in index order: in the dispatchable form
        # only a rigid component's leader (its lowest index at offset 0) keeps the
        # component's other edges, so the rest must not run before it
        together = (self.graph == 0) & (self.graph.T == 0) & np.tri(self.n, k=-1, dtype=bool)
        waits = ((self.graph < 0) | together | (False if waits is None else waits)) & off
        self._waits_for = [np.flatnonzero(waits[p]) for p in range(self.n)]
        self._out = [np.flatnonzero(np.isfinite(self.graph[p]) & off[p]) for p in range(self.n)]
        self._in = [np.flatnonzero(np.isfinite(self.graph[:, p]) & off[p]) for p in range(self.n)]

    @property
    def executed(self) -> np.ndarray:
        """Whether each point has run."""
        return ~np.isnan(self.times)

    @property
    def done(self) -> bool:
        return bool(self.executed.all())

    def window(self, p: int) -> Window:
        """``p``'s current window (absolute times), never earlier than ``now``."""
        return Window(max(self.lo[p], self.now), self.hi[p])

    def is_enabled(self, p: int) -> bool:
        return not self.executed[p] and bool(self.executed[self._waits_for[p]].all())

    def enabled(self) -> list[int]:
        """The points that may run now or later without waiting for another point."""
        return [p for p in range(self.n) if self.is_enabled(p)]

    def ready(self, now: float) -> list[int]:
        """The enabled points whose window contains ``now``: those that may run at ``now``."""
        return [p for p in self.enabled()
                if self.lo[p] - self.tol <= now <= self.hi[p] + self.tol and now >= self.now]

    def deadline(self) -> float:
        """The earliest closing window of a point not yet run: time must not pass it."""
        left = ~self.executed
        return float(self.hi[left].min()) if left.any() else INF

    def missed(self, now: float | None = None) -> list[int]:
        """Points not run whose window closed before ``now`` (default: :attr:`now`) or is empty."""
        now = self.now if now is None else now
        left = ~self.executed
        bad = left & ((self.hi < now - self.tol) | (self.lo > self.hi + self.tol))
        return [int(p) for p in np.flatnonzero(bad)]

    def execute(self, p: int, t: float) -> list[int]:
        """Run ``p`` at time ``t`` and propagate; returns the points whose windows this closes.

        Raises :class:`DispatchError` (and changes nothing) if ``p`` may not run at
        ``t``.  A point returned has missed its window: ``t`` is past its deadline,
        or ``p``'s time leaves it no time at all -- the plan cannot be completed.
        """
        name = self.names[p]
        if self.executed[p]:
            raise DispatchError("executed", f"{name} already ran at {self.times[p]:g}")
        if t < self.now:
            raise DispatchError("time", f"{name} at {t:g}: time already reached {self.now:g}")
        if not self.is_enabled(p):
            first = [self.names[q] for q in self._waits_for[p] if not self.executed[q]]
            raise DispatchError("not-enabled", f"{name} must follow {', '.join(first)}")
        if t > self.hi[p] + self.tol:
            raise DispatchError("missed", f"{name} at {t:g}: its window closed at {self.hi[p]:g}")
        if t < self.lo[p] - self.tol:
            raise DispatchError("too-early", f"{name} at {t:g}: its window opens at {self.lo[p]:g}")
        return self.record(p, t)

    def record(self, p: int, t: float) -> list[int]:
        """Record that ``p`` ran at ``t`` (learned, perhaps late) and propagate, without checks.

        For points executed elsewhere: ``t`` may lie before :attr:`now`.  Returns the
        points whose windows are now closed, as :meth:`execute` does.
        """
        self.times[p] = t
        self.now = max(self.now, t)
        out, inn = self._out[p], self._in[p]
        np.minimum.at(self.hi, out, t + self.graph[p, out])  # X[q] <= t + w(p, q)
        np.maximum.at(self.lo, inn, t - self.graph[inn, p])  # X[q] >= t - w(q, p)
        return self.missed(self.now)
