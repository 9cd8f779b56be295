"""Agents as the engine holds them: the entry it is given and the state it keeps."""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from mpades.agent import Agent, ThinkContext
from mpades.canonical import encode
from mpades.think import DeclaredClock, ReplayError, ThinkClock

if TYPE_CHECKING:
    from mpades.hosts import Host

PENDING_POLICIES = ("queue", "latest")


#: ``external``: agents reached by a host the program running the engine provides
#: (``Engine(hosts={"external": host})``), e.g. a network server's remote clients
HOST_KINDS = ("inprocess", "subprocess", "ray", "external")

#: ``AgentState.busy_until`` while a cycle's result is outstanding, and once the agent
#: is lost: later than any tick, so "is it free at t" is one comparison.
THINKING = 1 << 62
LOST = THINKING + 1


@dataclass
class AgentEntry:
    """An agent as the engine receives it: the object, its think clock and policy.

    ``pending`` is the policy for sensations that arrive while the agent
    thinks: ``queue`` keeps them all, ``latest`` only the newest.  ``host``
    says where it thinks.  For ``inprocess`` the engine calls ``agent``
    directly; otherwise ``agent_class`` (``"module:Class"``, built with
    ``params`` where the agent runs) or ``command`` (any program that speaks
    the protocol) is started, alone or with the agents of the same ``group``.
    """

    name: str
    agent: Agent | None
    clock: ThinkClock
    role: str = ""
    params: dict[str, Any] = field(default_factory=dict)
    pending: str = "queue"
    host: str = "inprocess"
    group: str | None = None
    agent_class: str | None = None
    command: list[str] | None = None


class Periodic:
    """A ``sense_every`` schedule."""

    __slots__ = ("agents", "period", "cancelled")

    def __init__(self, agents: tuple[AgentState, ...], period: int) -> None:
        self.agents = agents
        self.period = period
        self.cancelled = False

    def cancel(self) -> None:
        """Stop this schedule; sensations already created still arrive."""
        self.cancelled = True


class CycleResult(ThinkContext):
    """An agent's outstanding think cycle: the context it thinks in, and what it produced.

    An agent thinks one cycle at a time, so one object serves all its cycles,
    and it is the agent's :class:`ThinkContext` too: the cycle started at
    ``now``, and the agent's ``ctx.act`` and ``ctx.wake_at`` append to
    ``actions``, ``offsets`` and ``wakes`` (one hot object per agent, not
    two).  ``deadline`` is when the engine applies the result at the latest;
    ``serial`` counts the cycles sent to a host.  Hosts fill it through
    :func:`mpades.hosts.store_result` and :func:`mpades.hosts.store_error`,
    and set ``ready`` when they have.
    """

    __slots__ = ("serial", "deadline", "total", "cpu_ns", "error", "traceback", "replay_error",
                 "ready", "tail_total", "tail_offsets", "tail")

    def __init__(self, agent: str, rng: np.random.Generator) -> None:
        super().__init__(agent, rng, None)
        self.serial = 0
        self.deadline = 0
        self.total = 0
        self.cpu_ns = 0
        self.error: str | None = None  # set when the cycle failed: the agent is lost
        self.traceback: str | None = None  # the agent's, when it crashed
        # a replayed cycle that differs from its record: the run fails if it is applied
        self.replay_error: ReplayError | None = None
        self.ready = True  # False while a host still owes the result
        # the think line's tail of the last cycle without wake-ups: its total and offsets
        self.tail_total = -1
        self.tail_offsets: list[int] = []
        self.tail = ""


class AgentReport:
    """What the engine counts and keeps of one agent, for :meth:`Engine.think_stats`."""

    __slots__ = ("ticks", "cpu_ns", "actions", "rejected", "dropped", "first_reject",
                 "returned", "traceback")

    def __init__(self) -> None:
        self.ticks: dict[int, int] = {}  # think ticks -> cycles that took that long
        self.cpu_ns = 0
        self.actions = 0
        self.rejected = 0
        self.dropped = 0
        self.first_reject: tuple[int, str] | None = None  # (time, reason)
        self.returned: str | None = None  # type of the first non-None value think returned
        self.traceback: str | None = None  # of the crash that lost the agent

    def summary(self, tick_seconds: float, mode: str, lost: str | None) -> dict[str, Any]:
        """Think-time statistics (ticks and seconds) and counts, as JSON data."""
        from mpades.profile import stats_from_histogram

        out = stats_from_histogram(self.ticks, tick_seconds)
        first = self.first_reject
        out.update(
            mode=mode,
            actions=self.actions,
            rejected=self.rejected,
            dropped=self.dropped,
            cpu_s=self.cpu_ns / 1e9,
            lost=lost,
            first_reject=None if first is None else {"t": first[0], "reason": first[1]},
            think_returned=self.returned,
            traceback=self.traceback,
        )
        return out


class AgentState:
    """The engine's state of one agent: how it thinks, whether it is busy, what waits.

    Hosts read the agent's configuration (``role``, ``params``,
    ``agent_class``, ``command``, ``group``) and fill its :class:`CycleResult`.
    """

    __slots__ = (
        "name", "trace_name", "index", "entry", "agent", "ctx", "clock", "declared", "host",
        "keep_latest", "busy_until", "waiting", "end_scheduled", "lost", "cycle",
        "stale_deadlines", "report",
    )

    def __init__(self, index: int, entry: AgentEntry, rng: np.random.Generator) -> None:
        self.name = entry.name
        self.trace_name = encode(entry.name)  # as trace lines spell it
        self.index = index
        self.entry = entry
        self.agent = entry.agent
        self.clock = entry.clock
        self.declared = isinstance(entry.clock, DeclaredClock)
        self.host: Host | None = None  # set by the engine for agents not in this process
        self.cycle = self.ctx = CycleResult(entry.name, rng)  # the context is the cycle's
        entry.clock.bind(self.ctx)
        self.report = AgentReport()
        self.keep_latest = entry.pending == "latest"
        # the end of the last applied cycle; THINKING from a cycle's start until its
        # result is applied, LOST once the agent is lost
        self.busy_until = -1
        # sensations (and wake-ups) that arrived while busy: (sensation, woken, sent)
        self.waiting: deque[tuple[Any, bool, int]] = deque()
        self.end_scheduled = False  # a think_end event is queued for busy_until
        self.lost: str | None = None
        # deadlines of cycles applied early, whose apply-queue entries are still queued
        self.stale_deadlines: list[int] = []

    @property
    def thinking(self) -> bool:
        """A cycle has started and its result is not yet applied."""
        return self.busy_until == THINKING

    @property
    def host_kind(self) -> str:
        return self.entry.host

    @property
    def role(self) -> str:
        return self.entry.role or self.entry.name

    @property
    def params(self) -> dict[str, Any]:
        return self.entry.params

    @property
    def agent_class(self) -> str | None:
        return self.entry.agent_class

    @property
    def command(self) -> list[str] | None:
        return self.entry.command

    @property
    def group(self) -> str | None:
        return self.entry.group
