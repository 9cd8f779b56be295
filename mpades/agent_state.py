"""Agents as the engine holds them: the entry it is given and the state it keeps."""

from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mpades.agent import Agent, ThinkContext
from mpades.canonical import encode
from mpades.think import DeclaredClock, ThinkClock

PENDING_POLICIES = ("queue", "latest")


HOST_KINDS = ("inprocess", "subprocess", "ray")


@dataclass
class AgentEntry:
    """An agent as the engine receives it: the object, its think clock and policy.

    ``host`` says where it thinks.  For ``inprocess`` the engine calls
    ``agent`` directly; otherwise ``agent_class`` (``"module:Class"``, built
    with ``params`` where the agent runs) or ``command`` (any program that
    speaks the protocol) is started, alone or with the agents of the same
    ``group``.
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

    __slots__ = ("rts", "period", "cancelled")

    def __init__(self, rts: tuple[AgentState, ...], period: int) -> None:
        self.rts = rts
        self.period = period
        self.cancelled = False

    def cancel(self) -> None:
        """Stop this schedule; sensations already created still arrive."""
        self.cancelled = True


class AgentState:
    """The engine's state of one agent, including its one outstanding think cycle.

    Hosts read and fill the cycle fields (``c_*``) through
    :func:`mpades.hosts.store_result` and :func:`mpades.hosts.store_error`.

    An agent thinks one cycle at a time, so the cycle lives here (``c_*``)
    rather than in an object of its own; ``c_serial`` tells a stale entry of
    the outstanding queue from the current cycle.
    """

    __slots__ = (
        "name", "jname", "index", "agent", "ctx", "clock", "latest", "busy_until",
        "pending", "end_scheduled", "lost", "hist", "cpu_ns", "n_actions", "rejected",
        "dropped", "thinking", "c_serial", "c_start", "c_actions", "c_wakes", "c_total",
        "c_cpu", "c_error", "declared", "host", "host_kind", "group", "command", "agent_class",
        "role", "params", "c_ready", "c_traceback", "traceback", "first_reject", "returned",
    )

    def __init__(self, index: int, entry: AgentEntry, rng: np.random.Generator) -> None:
        self.name = entry.name
        self.jname = encode(entry.name)
        self.index = index
        self.agent = entry.agent
        self.clock = entry.clock
        self.declared = isinstance(entry.clock, DeclaredClock)
        self.host: Any = None  # set by the engine for agents not in this process
        self.host_kind = entry.host
        self.group = entry.group
        self.command = entry.command
        self.agent_class = entry.agent_class
        self.role = entry.role or entry.name
        self.params = dict(entry.params)
        self.c_ready = True
        self.ctx = ThinkContext(entry.name, rng, None)
        entry.clock.bind(self.ctx)
        self.latest = entry.pending == "latest"
        self.busy_until = -1
        self.pending: deque[tuple[Any, bool, int]] = deque()
        self.end_scheduled = False
        self.lost: str | None = None
        self.hist: Counter[int] = Counter()
        self.cpu_ns = 0
        self.n_actions = 0
        self.rejected = 0
        self.dropped = 0
        self.thinking = False  # a cycle has started and its result is not yet applied
        self.c_serial = 0
        self.c_start = 0
        self.c_actions: list[tuple[int, Any]] = []
        self.c_wakes: list[int] = []
        self.c_total = 0
        self.c_cpu = 0
        self.c_error: str | None = None
        self.c_traceback: str | None = None
        self.traceback: str | None = None  # of the crash that lost the agent
        self.first_reject: tuple[int, str] | None = None  # (time, reason)
        self.returned: str | None = None  # type of the first non-None value think returned


