"""The agent contract and the context an agent thinks in.

An agent is an object with ``setup(ctx)`` and ``think(ctx, sensation)``.  A
think cycle starts when a sensation arrives while the agent is idle, or when
a timer it asked for fires (then ``sensation`` is ``None`` and
``ctx.woken`` is true).  During ``think`` the agent emits actions with
``ctx.act(raw)``; each is stamped ``ctx.now + ctx.used()``, the think ticks
used so far, and takes effect ``act_latency`` ticks after its stamp.  The
cycle ends at ``ctx.now + total think ticks``; sensations arriving before
then wait (see ``pending`` in the run config).

How think ticks are counted is chosen per agent (:mod:`mpades.think`):
measured CPU time, a declared cost, or a replay of an earlier run.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpades.canonical import NotJSONError, to_json
from mpades.world import SimTime


def action_error(actions: list[Any]) -> str:
    """Why an agent whose cycle emitted ``actions`` (raw, in order) is lost, if one of
    them is not JSON data: the same one line on every host.  ``""`` if all are."""
    for raw in actions:
        try:
            to_json(raw, "ctx.act()")
        except NotJSONError as exc:
            return f"bad action: {exc}"
    return ""


@dataclass
class AgentSetup:
    """What an agent is given once, before its first cycle."""

    name: str
    role: str
    params: dict[str, Any]
    rng: np.random.Generator
    tick_seconds: float
    seed: np.random.SeedSequence = field(repr=False, default_factory=np.random.SeedSequence)


class ThinkContext:
    """The agent's view of one think cycle.  One object is reused for every cycle."""

    __slots__ = ("agent", "now", "woken", "rng", "actions", "wakes", "spent", "fixed", "_used")

    def __init__(
        self, agent: str, rng: np.random.Generator, used: Callable[[], int] | None, fixed: int = 0
    ) -> None:
        self.agent = agent
        self.now: SimTime = 0
        self.woken = False
        self.rng = rng
        self.actions: list[tuple[int, Any]] = []
        self.wakes: list[SimTime] = []
        self.spent = 0
        # A declared clock is just ``fixed + spent``: computed inline, it keeps
        # the hottest call of a cheap agent free of a second method call.
        self.fixed = fixed
        self._used = used

    def act(self, raw: Any) -> None:
        """Send an action, stamped at ``now + used()``."""
        used = self._used
        self.actions.append((self.fixed + self.spent if used is None else used(), raw))

    def wake_at(self, t: SimTime) -> None:
        """Ask for a think cycle at time ``t`` (absolute ticks), sensation ``None``.

        A wake-up is never earlier than ``min_act_latency`` after this cycle's
        start: before then nothing this cycle does can have changed the world.
        """
        self.wakes.append(int(t))

    def spend(self, ticks: int) -> None:
        """Declare ``ticks`` of think time (the agent-declared cost)."""
        if ticks < 0:
            raise ValueError(f"spend() needs ticks >= 0, got {ticks}")
        self.spent += int(ticks)

    def used(self) -> int:
        """Think ticks used so far in this cycle."""
        return self.fixed + self.spent if self._used is None else self._used()


class Agent:
    """Base class of agents.  Override :meth:`think`; :meth:`setup` is optional."""

    def setup(self, ctx: AgentSetup) -> None:
        """Called once before the first think cycle."""
        self.name = ctx.name
        self.rng = ctx.rng

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        """One think cycle: read ``sensation``, call ``ctx.act`` for each action."""
        raise NotImplementedError  # abstract
