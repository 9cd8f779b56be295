"""The simulation engine: the event loop, the world's context and the world's events.

Order of work at one tick ``t`` (kind ranks, lowest first, see
:mod:`mpades.events`): results of think cycles are applied (``apply``),
actions take effect (``act``), world events (``world``), sensations are
created (``sense``), think cycles end (``think_end``), sensations arrive
(``deliver``), timers fire (``timer``).  Before the first of them except
``apply`` the world is advanced to ``t``.  The kinds that concern agents --
starting think cycles and applying their results -- are handled by
:class:`~mpades.cycle.AgentCycles`.

Every stage works on a whole batch -- the events of one tick and kind -- so
the common case of many agents sensed at once costs one queue operation per
stage, not per agent; the per-agent work is only the calls to the world and
the agent and the few lines that record and schedule their results.  Arrivals
travel as pairs of lists (agents, sensations), actions as one flat list
(agent, action, agent, action, ...), not a tuple per event: with ten
thousand agents, millions of short-lived tuples would keep the garbage
collector busy.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpades.agent import AgentSetup
from mpades.agent_state import HOST_KINDS, PENDING_POLICIES, AgentEntry, AgentState, Periodic
from mpades.canonical import JSON_ATOMS, NotJSONError, Recorder, encode, to_json
from mpades.cycle import AgentCycles, LatencyError
from mpades.events import (
    KIND_NAMES,
    RANK_APPLY,
    RANK_DELIVER,
    RANK_SENSE,
    RANK_WORLD,
    EventQueue,
)
from mpades.hosts import Host, HostOptions, make_host
from mpades.world import AgentInfo, SimTime, WorldModel, validate_latencies

__all__ = ["AgentEntry", "Engine", "LatencyError", "RunStats", "SchedulingError"]



class SchedulingError(RuntimeError):
    """A world asked for something the engine cannot schedule.

    ``kind`` says what: ``past`` (a time before the event being processed),
    ``unknown-agent``, ``bad-time`` (not an int tick) or ``bad-period``.
    """

    def __init__(self, message: str, kind: str) -> None:
        super().__init__(message)
        self.kind = kind


@dataclass
class RunStats:
    """What the engine reports after :meth:`Engine.run`."""

    events: int
    sim_time: SimTime
    wall_s: float
    stopped_by: str
    digest: str | None
    lost: dict[str, str]


class Engine:
    """Runs one simulation: a world, its agents and one root seed.

    ``recorder`` (optional) receives every canonical event line; without it
    the run keeps no record of its events and memory stays flat however long
    it runs.  ``realtime`` (optional, a factor > 0) paces the run: simulated
    time never runs ahead of the wall clock times that factor (1.0: one
    simulated second per wall second); ``None`` or 0 runs as fast as it can.
    Pacing changes no event: the digest is the same.  ``hosts`` gives hosts
    the kernel cannot start itself, by kind: ``{"external": host}`` for agents
    with ``host = "external"`` (a program embedding a run, such as a network
    server, reaches them its own way).  The engine also serves as the world's
    :class:`WorldContext`.
    """

    def __init__(
        self,
        world: WorldModel,
        agents: Sequence[AgentEntry],
        *,
        end_time: SimTime,
        seed: int = 0,
        recorder: Recorder | None = None,
        host_options: HostOptions | None = None,
        realtime: float | None = None,
        hosts: Mapping[str, Host] | None = None,
    ) -> None:
        validate_latencies(world)
        if realtime is not None and not (0 <= realtime < float("inf")):
            raise ValueError(f"realtime must be a finite factor >= 0, got {realtime!r}")
        given = dict(hosts or {})
        names = [a.name for a in agents]
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"duplicate agent names: {', '.join(dupes)}")
        for a in agents:
            if a.pending not in PENDING_POLICIES:
                raise ValueError(f"agent {a.name!r}: pending must be one of {PENDING_POLICIES}")
            if a.host not in HOST_KINDS:
                raise ValueError(f"agent {a.name!r}: host must be one of {HOST_KINDS}")
            if a.host == "inprocess" and a.agent is None:
                raise ValueError(f"agent {a.name!r}: an in-process agent needs an agent object")
            if a.host == "external" and "external" not in given:
                raise ValueError(f"agent {a.name!r}: host 'external' needs a host given by the "
                                 "program running the engine (Engine(hosts={'external': ...}))")
            if a.host != "inprocess" and not (a.agent_class or a.command):
                raise ValueError(f"agent {a.name!r}: a {a.host} agent needs agent_class or command")
        self.world = world
        self.end_time = int(end_time)
        self.seed = int(seed)
        self.recorder = recorder
        root = np.random.SeedSequence(self.seed)
        children = root.spawn(1 + len(agents))
        self.rng = np.random.Generator(np.random.PCG64(children[0]))
        self._agent_seeds = children[1:]
        self._states = [
            AgentState(i, e, np.random.Generator(np.random.PCG64(s)))
            for i, (e, s) in enumerate(zip(agents, children[1:], strict=True))
        ]
        self._by_name = {st.name: st for st in self._states}
        self.agents: tuple[AgentInfo, ...] = tuple(
            AgentInfo(e.name, e.role or e.name, dict(e.params)) for e in agents
        )
        self.now: SimTime = 0
        # (time, rank) of the batch being processed: nothing may be scheduled before it
        self._processing = (-1, 0)
        self._queue = EventQueue()
        self.events = 0
        self.lost: dict[str, str] = {}
        self._set_up = False
        self._finished = False
        self._host_options = host_options or HostOptions()
        self._hosts: list[Host] = []
        self._given_hosts = given
        self._sense_latency = world.sense_latency
        # Real-time pacing: wall seconds per tick from the event loop's start (None: unpaced).
        self._wall_per_tick = world.tick_seconds / realtime if realtime else None
        self._wall_start = 0.0
        self._cycles = cycles = AgentCycles(self, self._queue)
        # The handler of each event kind, by rank (apply batches are not events: see _process).
        self._handlers = (None, self._do_act, self._do_world, self._do_sense,
                          cycles.think_end, cycles.deliver, cycles.wake)

    # ---- WorldContext -------------------------------------------------------------

    def is_lost(self, agent: str) -> bool:
        """Whether ``agent`` has been lost."""
        return self._state(agent).lost is not None

    def _state(self, name: str) -> AgentState:
        try:
            return self._by_name[name]
        except KeyError:
            raise SchedulingError(f"unknown agent {name!r}", "unknown-agent") from None

    def _check_time(self, t: int, rank: int, what: str) -> int:
        if not isinstance(t, (int, np.integer)) or isinstance(t, bool):
            raise SchedulingError(f"{what} time must be an int tick, got {t!r}", "bad-time")
        t = int(t)
        if (t, rank) < self._processing:
            now, now_rank = self._processing
            raise SchedulingError(
                f"{what} scheduled in the past: t={t} while processing "
                f"{KIND_NAMES[now_rank]} at t={now}", "past"
            )
        return t

    def sense_at(self, t: SimTime, agents: Iterable[str]) -> None:
        """Create sensations for ``agents`` at time ``t``."""
        t = self._check_time(t, RANK_SENSE, "sensation")
        self._queue.push(t, RANK_SENSE, (tuple(self._state(a) for a in agents), None))

    def sense_every(
        self, agents: Iterable[str], period: SimTime, first: SimTime | None = None
    ) -> Periodic:
        """Create sensations for ``agents`` every ``period`` ticks, from ``first``
        (default ``now + period``).  Returns a handle with ``cancel()``."""
        if not isinstance(period, int) or period < 1:
            raise SchedulingError(f"sense_every period must be an int >= 1, got {period!r}",
                                  "bad-period")
        start = self._check_time(self.now + period if first is None else first, RANK_SENSE,
                                 "sensation")
        handle = Periodic(tuple(self._state(a) for a in agents), period)
        self._queue.push(start, RANK_SENSE, (handle.agents, handle))
        return handle

    def schedule(self, t: SimTime, payload: Any) -> None:
        """Schedule a world event: ``world.on_event(payload, t)`` at ``t``."""
        t = self._check_time(t, RANK_WORLD, "world event")
        self._queue.push(t, RANK_WORLD, payload)

    # ---- running ------------------------------------------------------------------

    def setup(self) -> None:
        """Start remote hosts, set up agents (in config order), then the world."""
        tick = self.world.tick_seconds
        for kind in ("subprocess", "ray", "external"):
            remote = [st for st in self._states if st.host_kind == kind]
            if not remote:
                continue
            host = self._given_hosts.get(kind) or make_host(kind, self._host_options)
            self._hosts.append(host)
            for st in remote:
                st.host = host
            host.start(remote, self.seed, tick)
        for st, seed in zip(self._states, self._agent_seeds, strict=True):
            if st.host is None:
                st.agent.setup(AgentSetup(st.name, st.role, dict(st.params), st.ctx.rng,
                                          tick, seed))
        self.world.setup(self)
        self._set_up = True

    def close(self) -> None:
        """Stop every agent process or actor the run started, then let the world
        finish (idempotent)."""
        hosts, self._hosts = self._hosts, []
        try:
            for host in hosts:
                host.close()
        finally:
            if self._set_up and not self._finished:
                self._finished = True
                self.world.finish()

    def __enter__(self) -> Engine:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def run(self) -> RunStats:
        """Run to ``end_time``, until the world is done, or until nothing is left.

        A run happens once: whatever way it ends, agent processes are stopped
        and the world's ``finish`` is called (see :meth:`close`).
        """
        try:
            return self._run()
        finally:
            self.close()

    def peek(self) -> tuple[SimTime, str] | None:
        """Time and kind of the next batch of events, or ``None`` if none is left."""
        nxt = self._queue.peek()
        return None if nxt is None else (nxt[0], KIND_NAMES[nxt[1]])

    def step(self) -> None:
        """Process the next batch of events -- every event of one time and kind --
        as :meth:`run` does, ignoring ``end_time`` (for debugging and tests).

        Raises :class:`IndexError` if no event is left.
        """
        if not self._set_up:
            self.setup()
        self._process(*self._queue.pop())

    def _process(self, t: int, rank: int, batch: list[Any]) -> None:
        if rank == RANK_APPLY:  # applying results neither moves time nor is an event
            self._cycles.apply(t, batch)
            return
        self._processing = (t, rank)
        if t != self.now:  # once per tick, not per batch
            if self._wall_per_tick is not None:
                self._wait_for_wall_clock(t)
            self.now = t
            self.world.advance(t)
        self._handlers[rank](t, batch)

    def _wait_for_wall_clock(self, t: int) -> None:
        """Real-time pacing: sleep until the wall clock reaches tick ``t`` (the run's
        start plus ``t`` ticks over the factor).  A run that falls behind is not
        made to catch up by skipping: it runs unpaced until it is on time again."""
        delay = self._wall_start + t * self._wall_per_tick - time.perf_counter()
        if delay > 0:
            time.sleep(delay)

    def _run(self) -> RunStats:
        if not self._set_up:
            self.setup()
        wall0 = time.perf_counter()  # the event loop only: host start-up is not the run
        self._wall_start = wall0
        world = self.world
        queue = self._queue
        peek, pop, process = queue.peek, queue.pop, self._process
        end = self.end_time
        stopped_by = "world" if world.done() else "empty"
        while stopped_by == "empty":
            nxt = peek()
            if nxt is None:
                break
            if nxt[0] > end:
                # Results due after the end are never applied: they are not work left.
                if any(rank != RANK_APPLY for _, rank in queue.scheduled()):
                    stopped_by = "end_time"
                break
            t, rank, batch = pop()
            process(t, rank, batch)
            if rank != RANK_APPLY and world.done():
                stopped_by = "world"
        digest = self.recorder.hexdigest() if self.recorder is not None else None
        return RunStats(self.events, self.now, time.perf_counter() - wall0, stopped_by, digest,
                        dict(self.lost))

    # ---- handlers, one per event kind: each takes a whole batch -------------------

    def _do_act(self, t: int, batch: list[Any]) -> None:
        """Actions take effect; ``batch`` is flat: agent, action, agent, action, ..."""
        realize = self.world.realize
        rec = self.recorder
        self.events += len(batch) >> 1
        pairs = iter(batch)
        if rec is None:
            for st, action in zip(pairs, pairs, strict=True):
                realize(st.name, action, t)
            return
        record = rec.buffer.append
        head = f'[{t},"act",'
        for st, action in zip(pairs, pairs, strict=True):  # an int is its own canonical text
            record(f"{head}{st.trace_name},{action if type(action) is int else encode(action)}]\n")
            realize(st.name, action, t)
        rec.maybe_flush()

    def _do_world(self, t: int, batch: list[Any]) -> None:
        on_event = self.world.on_event
        rec = self.recorder
        for payload in batch:
            self.events += 1
            if rec is not None:
                rec.add(f'[{t},"world",null,{encode(payload)}]')
            on_event(payload, t)

    def _do_sense(self, t: int, batch: list[tuple[tuple[AgentState, ...], Periodic | None]]
                  ) -> None:
        sense = self.world.sense
        rec = self.recorder
        record = rec.buffer.append if rec is not None else None
        head = f'[{t},"sense",'
        sensed: list[AgentState] = []
        sensations: list[Any] = []
        add_agent, add_sensation = sensed.append, sensations.append
        for agents, handle in batch:
            if handle is not None:
                if handle.cancelled:
                    continue
                self._queue.push(t + handle.period, RANK_SENSE, (agents, handle))
            for st in agents:
                if st.lost is not None:
                    continue
                s = sense(st.name, t)
                if s is None:
                    continue
                kind = type(s)
                if kind is not int and kind not in JSON_ATOMS:  # every host gets plain data
                    s = self._plain(s, f"sense({st.name!r}, {t})")
                if record is not None:  # an int is its own canonical text
                    record(f"{head}{st.trace_name},{s if kind is int else encode(s)}]\n")
                add_agent(st)
                add_sensation(s)
        if sensed:
            self.events += len(sensed)
            self._queue.push(t + self._sense_latency, RANK_DELIVER, (sensed, sensations))
            if rec is not None:
                rec.maybe_flush()

    def _plain(self, value: Any, call: str) -> Any:
        """``value`` as JSON data (:func:`~mpades.canonical.to_json`), or a one-line
        :class:`NotJSONError` naming the world and the call."""
        try:
            return to_json(value)
        except NotJSONError:
            return to_json(value, f"world {type(self.world).__name__}: {call}")

    # ---- results ------------------------------------------------------------------

    def agent_metrics(self) -> dict[str, dict[str, Any]]:
        """What each agent reported with ``ctx.metric`` (the last value per name), in
        agent order; the same on every host."""
        return {st.name: dict(st.ctx.metrics) for st in self._states}

    def think_stats(self) -> dict[str, dict[str, Any]]:
        """Per-agent think-time statistics (ticks and seconds), in agent order."""
        tick = self.world.tick_seconds
        return {st.name: st.report.summary(tick, st.clock.mode, st.lost) for st in self._states}
