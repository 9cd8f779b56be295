"""Multi-Agent Simple Temporal Networks: an STN whose time points belong to agents.

Each point has an owner (the agent that executes it) and is *observable* or
not: an observable point (a kick, the ball arriving) is seen happening by every
teammate; another agent learns of an unobservable one only from a message.
An agent's *local view* is the part of the plan that concerns it: its own
points and every other point bounded relative to one of them, with the
tightest bounds between all of these (the minimal network restricted to
them, which is the minimal network of what the plan implies about them).
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from coach.stn import STN, minimal_network

NAME = re.compile(r"[A-Za-z0-9_]+")


class PlanError(ValueError):
    """A plan that cannot be executed: bad owners, names, or an inconsistent network."""


@dataclass(frozen=True)
class LocalView:
    """What one agent holds: the points that concern it and the bounds among them.

    ``points`` are global point indices (sorted); ``own[k]`` whether ``points[k]``
    is the agent's; ``distance`` the minimal network over ``points`` (local indices).
    """

    agent: str
    points: tuple[int, ...]
    own: tuple[bool, ...]
    distance: np.ndarray

    def local(self, point: int) -> int:
        """The local index of global point ``point`` (``ValueError`` if not in the view)."""
        return self.points.index(point)


class MASTN:
    """A plan: an STN, the agent owning each point, and which points teammates can observe.

    ``plan_id`` (one letter) tells this plan's messages from another's.  ``origin``,
    if given, is the point every agent knows to happen when the plan starts (the
    set play's start), which makes every window absolute.
    Raises :class:`PlanError` if the network is inconsistent or the owners or
    names are malformed (names: letters, digits, ``_``; they travel in messages).
    """

    def __init__(self, stn: STN, owners: Sequence[str], observable: Sequence[bool] | None = None,
                 plan_id: str = "p", origin: int | None = None):
        if len(owners) != stn.n:
            raise PlanError(f"{len(owners)} owners for {stn.n} points")
        for name in [*owners, *stn.points]:
            if not NAME.fullmatch(name):
                raise PlanError(f"name {name!r}: only letters, digits and _")
        if not re.fullmatch(r"[a-z]", plan_id):
            raise PlanError(f"plan id {plan_id!r}: one lower-case letter")
        self.stn = stn
        self.owners = list(owners)
        self.observable = [True] * stn.n if observable is None else [bool(o) for o in observable]
        if len(self.observable) != stn.n:
            raise PlanError(f"{len(self.observable)} observability flags for {stn.n} points")
        self.plan_id = plan_id
        if origin is not None and not 0 <= origin < stn.n:
            raise PlanError(f"origin {origin} is not a point")
        self.origin = origin
        if stn.conflict() is not None:
            raise PlanError(f"inconsistent plan: constraints {stn.conflict().constraints} "
                            "form a negative cycle")

    @property
    def n(self) -> int:
        return self.stn.n

    @property
    def agents(self) -> list[str]:
        """The owners, each once, in order of their first point."""
        return list(dict.fromkeys(self.owners))

    @cached_property
    def distance(self) -> np.ndarray:
        """The plan's minimal network."""
        return minimal_network(self.stn)

    def points_of(self, agent: str) -> list[int]:
        return [p for p, a in enumerate(self.owners) if a == agent]

    def local_view(self, agent: str) -> LocalView:
        """``agent``'s own points and every point with a finite bound to or from one of them."""
        own = np.array([a == agent for a in self.owners])
        if not own.any():
            raise PlanError(f"agent {agent!r} owns no point of the plan")
        d = self.distance
        related = own | np.isfinite(d[own]).any(axis=0) | np.isfinite(d[:, own]).any(axis=1)
        if self.origin is not None:
            related[self.origin] = True
        pts = np.flatnonzero(related)
        return LocalView(agent, tuple(int(p) for p in pts), tuple(bool(own[p]) for p in pts),
                         d[np.ix_(pts, pts)].copy())

    def deadlocks(self, latency: int) -> list[tuple[int, int]]:
        """Pairs of points of different agents that would each wait for news of the other.

        With news ``latency`` cycles old, an executor runs its point ``p`` only after a
        teammate's ``q`` is known when ``d[p, q] < latency``
        (:mod:`coach.mastn.execute`); if also ``d[q, p] < latency``, neither ever
        runs.  Such a plan cannot be executed with that latency: the planner must
        allow those pairs more slack (``d[p, q] + d[q, p] >= 2 * latency`` at least).
        """
        d = self.distance
        owners = np.array(self.owners)
        tight = (d < latency) & (d.T < latency) & (owners[:, None] != owners[None, :])
        rows, cols = np.nonzero(np.triu(tight, 1))
        return [(int(i), int(j)) for i, j in zip(rows, cols, strict=True)
                if self.origin not in (i, j)]

    def audience(self, point: int) -> list[str]:
        """The other agents whose local view holds ``point``: who must learn that it ran."""
        d = self.distance
        out = []
        for agent in self.agents:
            if agent == self.owners[point]:
                continue
            mine = self.points_of(agent)
            if np.isfinite(d[mine, point]).any() or np.isfinite(d[point, mine]).any():
                out.append(agent)
        return out
