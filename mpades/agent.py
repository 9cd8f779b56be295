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
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from mpades.canonical import NotJSONError, to_json
from mpades.world import SimTime

if TYPE_CHECKING:
    from pydantic import BaseModel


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

    __slots__ = ("agent", "now", "woken", "rng", "actions", "offsets", "wakes", "spent", "fixed",
                 "_used", "metrics")

    def __init__(
        self, agent: str, rng: np.random.Generator, used: Callable[[], int] | None, fixed: int = 0
    ) -> None:
        self.agent = agent
        self.now: SimTime = 0
        self.woken = False
        self.rng = rng
        # This cycle's actions (raw, in order) and each one's think ticks used when
        # sent: two lists, not a tuple per action, so a cycle allocates nothing the
        # garbage collector tracks (with 10,000 agents it would run all the time).
        self.actions: list[Any] = []
        self.offsets: list[int] = []
        self.wakes: list[SimTime] = []
        self.spent = 0
        # A declared clock is just ``fixed + spent``: computed inline, it keeps
        # the hottest call of a cheap agent free of a second method call.
        self.fixed = fixed
        self._used = used
        self.metrics: dict[str, Any] = {}

    def act(self, raw: Any) -> None:
        """Send an action, stamped at ``now + used()``."""
        used = self._used
        self.offsets.append(self.fixed + self.spent if used is None else used())
        self.actions.append(raw)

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

    def metric(self, name: str, value: Any) -> None:
        """Report the agent's metric ``name`` (JSON data; numpy is converted).

        The last value reported under each name is the agent's result: it lands
        in ``summary.json`` under ``agent_metrics.<agent>.<name>`` on every host,
        and a study reads it as ``agents.<agent>.<name>``.
        """
        if not isinstance(name, str) or not name:
            raise TypeError(f"ctx.metric() needs a non-empty str name, got {name!r}")
        self.metrics[name] = to_json(value, f"ctx.metric({name!r})")


class Agent:
    """Base class of agents.  Override :meth:`think`; :meth:`setup` is optional.

    An agent is built as ``Agent(**params)`` from its config entry's
    ``params``, which it also finds in ``setup(ctx).params``.  It may declare
    ``Params``, a pydantic model of them: configs are then validated against
    it before anything runs (every error named, as for worlds), and the
    agent gets the validated values (defaults filled in, as JSON data) on
    every host.  A ``Path``-typed field given a relative path is resolved
    relative to the config file.

    ``think`` sends actions with ``ctx.act`` and returns ``None`` (a returned
    value is ignored, with a warning); ``ctx.metric(name, value)`` reports a
    result of the agent.
    """

    Params: ClassVar[type[BaseModel] | None] = None

    def setup(self, ctx: AgentSetup) -> None:
        """Called once before the first think cycle."""
        self.name = ctx.name
        self.rng = ctx.rng

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        """One think cycle: read ``sensation``, call ``ctx.act`` for each action."""
        raise NotImplementedError  # abstract
