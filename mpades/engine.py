"""The simulation engine: the event loop and the agent cycle.

Order of work at one tick ``t`` (kind ranks, lowest first): results of think
cycles are applied (``apply``), actions take effect (``act``), world events
(``world``), sensations are created (``sense``), think cycles end
(``think_end``), sensations arrive (``deliver``), timers fire (``timer``).
Before the first of them except ``apply`` the world is advanced to ``t``.

A think cycle that starts at ``t_k`` runs on its agent's host at once, but
its result -- actions, think ticks, wake-ups -- is *applied* at a
deterministic point: before any event at ``t_k + min_act_latency`` or later
(none of its actions can take effect sooner), or before the next event that
concerns the same agent, whichever comes first.  Serial and parallel hosts
apply results at the same points, so their traces are identical.  An agent
with sensations already waiting when a cycle starts needs the result by
``t_k + 1``, because its next cycle may start as soon as this one ends.

Every stage works on a whole batch -- the events of one tick and kind -- so
the common case of many agents sensed at once costs one queue operation per
stage, not per agent; the per-agent work is only the calls to the world and
the agent and the few lines that record and schedule their results.  Arrivals
and actions travel as pairs of lists (agents, payloads), not a tuple per
event: with ten thousand agents, millions of short-lived tuples would keep
the garbage collector busy.
"""

from __future__ import annotations

import time
from bisect import insort
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpades.agent import AgentSetup, action_error
from mpades.agent_state import (
    HOST_KINDS,
    PENDING_POLICIES,
    AgentEntry,
    AgentState,
    CycleResult,
    Periodic,
)
from mpades.canonical import JSON_ATOMS, NotJSONError, Recorder, encode, to_json
from mpades.events import EventQueue
from mpades.hosts import Host, HostOptions, make_host
from mpades.think import ReplayError
from mpades.tracebacks import short_traceback
from mpades.world import ActionError, AgentInfo, SimTime, WorldModel, validate_latencies

__all__ = ["AgentEntry", "Engine", "LatencyError", "RunStats", "SchedulingError"]

RANK_APPLY, RANK_ACT, RANK_WORLD, RANK_SENSE, RANK_THINK_END, RANK_DELIVER, RANK_TIMER = range(7)
KIND_NAMES = ("apply", "act", "world", "sense", "think_end", "deliver", "timer")


class SchedulingError(RuntimeError):
    """A world asked for something the engine cannot schedule.

    ``kind`` says what: ``past`` (a time before the event being processed),
    ``unknown-agent``, ``bad-time`` (not an int tick) or ``bad-period``.
    """

    def __init__(self, message: str, kind: str) -> None:
        super().__init__(message)
        self.kind = kind


class LatencyError(RuntimeError):
    """A world declared a latency below its own declared minimum."""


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
    it runs.  The engine also serves as the world's :class:`WorldContext`.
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
    ) -> None:
        validate_latencies(world)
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
        self._min_act_latency = world.min_act_latency
        self._sense_latency = world.sense_latency
        # Most worlds use one act latency; skip the per-action call for them.
        self._fixed_act_latency = (
            world.act_latency
            if type(world).action_latency is WorldModel.action_latency
            else None
        )
        # The handler of each event kind, by rank (apply batches are not events: see _process).
        self._handlers = (None, self._do_act, self._do_world, self._do_sense,
                          self._do_think_end, self._do_deliver, self._do_timer)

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
        for kind in ("subprocess", "ray"):
            remote = [st for st in self._states if st.host_kind == kind]
            if not remote:
                continue
            host = make_host(kind, self._host_options)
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
            self._apply(t, batch)
            return
        self._processing = (t, rank)
        if t != self.now:
            self.now = t
            self.world.advance(t)
        self._handlers[rank](t, batch)

    def _run(self) -> RunStats:
        if not self._set_up:
            self.setup()
        wall0 = time.perf_counter()  # the event loop only: host start-up is not the run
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

    def _do_act(self, t: int, batch: list[tuple[list[AgentState], list[Any]]]) -> None:
        realize = self.world.realize
        rec = self.recorder
        record = rec.buffer.append if rec is not None else None
        head = f'[{t},"act",'
        for agents, actions in batch:
            self.events += len(agents)
            if record is None:
                for st, action in zip(agents, actions, strict=True):
                    realize(st.name, action, t)
                continue
            for st, action in zip(agents, actions, strict=True):
                text = action if type(action) is int else encode(action)  # an int is its text
                record(f"{head}{st.trace_name},{text}]")
                realize(st.name, action, t)
        if rec is not None:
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
                    record(f"{head}{st.trace_name},{s if kind is int else encode(s)}]")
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

    def _do_deliver(self, t: int, batch: list[tuple[list[AgentState], list[Any]]]) -> None:
        sent = t - self._sense_latency
        for agents, sensations in batch:
            idle_from = 0  # the first of a run of idle agents, which start at once
            for i, st in enumerate(agents):
                if not st.thinking and t >= st.busy_until and not st.waiting and st.lost is None:
                    continue
                if idle_from < i:  # keep start order: start those before this one first
                    self._start(t, zip(agents[idle_from:i], sensations[idle_from:i], strict=True),
                                False, sent)
                self._arrive(st, t, sensations[i], False, sent)
                idle_from = i + 1
            if idle_from == 0:
                self._start(t, zip(agents, sensations, strict=True), False, sent)
            elif idle_from < len(agents):
                self._start(t, zip(agents[idle_from:], sensations[idle_from:], strict=True),
                            False, sent)

    def _do_timer(self, t: int, batch: list[AgentState]) -> None:
        for st in batch:
            self._arrive(st, t, None, True, t)

    def _arrive(self, st: AgentState, t: int, s: Any, woken: bool, sent: int) -> None:
        """A sensation (or a wake-up) for an agent that may be busy."""
        if st.lost is not None:
            return
        if st.thinking:  # its next event is here: the result is needed now
            self._apply(None, (st,))
            if st.lost is not None:
                return
        if t >= st.busy_until and not st.waiting:
            self._start(t, ((st, s),), woken, sent)
            return
        if st.keep_latest and not woken:
            self._drop_waiting_sensations(st, t)
        st.waiting.append((s, woken, sent))
        if not st.end_scheduled:
            st.end_scheduled = True
            self._queue.push(st.busy_until, RANK_THINK_END, st)

    def _drop_waiting_sensations(self, st: AgentState, t: int) -> None:
        """The ``latest`` policy: a new sensation replaces those still waiting."""
        waiting = st.waiting
        kept = [w for w in waiting if w[1]]  # wake-ups are never dropped
        for _, _, sent in (w for w in waiting if not w[1]):
            st.report.dropped += 1
            self.events += 1
            if self.recorder is not None:
                self.recorder.add(f'[{t},"drop",{st.trace_name},{sent}]')
        waiting.clear()
        waiting.extend(kept)

    def _do_think_end(self, t: int, batch: list[AgentState]) -> None:
        for st in batch:
            st.end_scheduled = False
            if st.lost is None and st.waiting:
                self._start_waiting(st, t)

    # ---- the agent cycle ----------------------------------------------------------

    def _start(self, t: int, arrivals: Iterable[tuple[AgentState, Any]], woken: bool,
               sent: int, deadline: int | None = None) -> None:
        """Start a think cycle at ``t`` for each free ``(agent, sensation)``, in order.

        The results are due at ``deadline``: by default ``t + min_act``, when
        the first of their actions can take effect.
        """
        if deadline is None:
            deadline = t + self._min_act_latency
        due = self._queue.batch(deadline, RANK_APPLY)
        for st, s in arrivals:
            due.append(st)
            st.thinking = True
            cycle = st.cycle
            cycle.start = t
            cycle.deadline = deadline
            if st.host is not None:  # think on the agent's host, concurrently; collect at apply
                cycle.serial += 1
                st.host.submit(st, t, s, woken, sent)
                continue
            # In-process: think now.  The context's action and wake-up lists are the
            # cycle's own, emptied when the previous cycle was applied.
            ctx = st.ctx
            ctx.now = t
            ctx.woken = woken
            ctx.spent = 0
            try:
                if st.declared:  # fixed + spent: no clock calls needed
                    returned = st.agent.think(ctx, s)
                    cycle.total = ctx.fixed + ctx.spent
                else:
                    clock = st.clock
                    clock.begin()
                    returned = st.agent.think(ctx, s)
                    cycle.total, cycle.cpu_ns = clock.end()
                if returned is not None and st.report.returned is None:
                    st.report.returned = type(returned).__name__  # a Gym habit: act via ctx
            except ReplayError:
                raise
            except Exception as exc:  # an agent's crash loses the agent, not the run
                cycle.error = f"crashed: {type(exc).__name__}: {exc}"
                cycle.traceback = short_traceback(exc)

    def _start_waiting(self, st: AgentState, t: int) -> None:
        """Start ``st``'s cycle on the first sensation (or wake-up) that waits; with more
        waiting, its result is due at ``t + 1``, as its next cycle may start then."""
        s, woken, sent = st.waiting.popleft()
        self._start(t, ((st, s),), woken, sent, t + 1 if st.waiting else None)

    def _apply(self, deadline: int | None, due: Iterable[AgentState]) -> None:
        """Apply the finished think cycles of ``due`` (agents, in start order).

        For each: collect it from its host, count it, record its ``think`` line,
        schedule its actions (each at its stamp plus its act latency) and
        wake-ups, and start the next cycle if sensations wait.  ``deadline`` is
        the apply batch's; ``None`` applies an agent's cycle early, at its next
        event, which leaves a stale entry in the batch at the cycle's deadline.
        """
        rec = self.recorder
        record = rec.buffer.append if rec is not None else None
        parse = self.world.parse_action
        fixed_latency = self._fixed_act_latency
        batch_at = self._queue.batch
        atoms = JSON_ATOMS
        act_time = -1  # of the act batch last scheduled into: its agents and actions
        act_agents: list[AgentState] = []
        act_actions: list[Any] = []
        think_time, think_head = -1, ""
        applied = 0
        try:
            for st in due:
                if st.stale_deadlines and self._is_stale(st, deadline):
                    continue
                cycle = st.cycle
                if not cycle.ready:
                    st.host.collect(st)
                st.thinking = False
                actions = cycle.actions
                # Actions are JSON data, as they are from every host (one test for one action).
                if actions and (type(actions[0][1]) not in atoms or len(actions) > 1):
                    self._make_plain(cycle)
                if cycle.error is not None:
                    st.report.traceback = cycle.traceback
                    self._lose(st, cycle.error)
                    continue
                applied += 1
                start = cycle.start
                total = cycle.total
                report = st.report
                ticks = report.ticks
                try:  # a plain dict: its += is a fast path, a Counter's is not
                    ticks[total] += 1
                except KeyError:
                    ticks[total] = 1
                if cycle.cpu_ns:
                    report.cpu_ns += cycle.cpu_ns
                if record is not None:
                    if start != think_time:  # cycles of one batch mostly share a start
                        think_time, think_head = start, f'[{start},"think",'
                    if len(actions) == 1 and not cycle.wakes:
                        # ",total,[offset],[]]" repeats cycle after cycle: format it once
                        offset = actions[0][0]
                        if total != cycle.tail_total or offset != cycle.tail_offset:
                            cycle.tail_total, cycle.tail_offset = total, offset
                            cycle.tail = f",{total},[{offset}],[]]"
                        record(f"{think_head}{st.trace_name}{cycle.tail}")
                    else:
                        record(self._think_line(st, cycle))
                if actions:
                    name = st.name
                    for offset, raw in actions:
                        try:
                            action = parse(name, raw)
                        except ActionError as exc:
                            self._reject(st, start + offset, exc)
                            continue
                        at = start + offset + (
                            fixed_latency if fixed_latency is not None
                            else self._action_latency(name, action))
                        if at != act_time:
                            act_time, act_agents, act_actions = at, [], []
                            batch_at(at, RANK_ACT).append((act_agents, act_actions))
                        act_agents.append(st)
                        act_actions.append(action)
                    report.actions += len(actions)
                    actions.clear()
                if cycle.wakes:
                    self._schedule_wakes(st, cycle)
                st.busy_until = start + total
                if deadline is None:
                    insort(st.stale_deadlines, cycle.deadline)
                if st.waiting:
                    self._after_busy_cycle(st)
        finally:
            self.events += applied
        if rec is not None:
            rec.maybe_flush()

    @staticmethod
    def _is_stale(st: AgentState, deadline: int | None) -> bool:
        """Whether this entry of ``st`` at ``deadline`` is that of a cycle applied early.

        An agent's entries come in deadline order and, at one deadline, in start
        order, so its earliest stale deadline belongs to the first entry seen there.
        """
        stale = st.stale_deadlines
        if deadline is not None and stale[0] == deadline:
            del stale[0]
            return True
        return False

    @staticmethod
    def _make_plain(cycle: CycleResult) -> None:
        """Convert a cycle's raw actions to JSON data, or fail the cycle if one is not."""
        if cycle.error is not None or all(type(raw) in JSON_ATOMS for _, raw in cycle.actions):
            return
        try:
            cycle.actions[:] = [(offset, raw if type(raw) in JSON_ATOMS else to_json(raw))
                                for offset, raw in cycle.actions]
        except NotJSONError:
            cycle.error = action_error([raw for _, raw in cycle.actions])

    @staticmethod
    def _think_line(st: AgentState, cycle: CycleResult) -> str:
        """The canonical ``think`` line of a cycle: start, agent, ticks, offsets, wake-ups."""
        offsets = ",".join([str(a[0]) for a in cycle.actions])
        wakes = ",".join([str(w) for w in cycle.wakes])
        return f'[{cycle.start},"think",{st.trace_name},{cycle.total},[{offsets}],[{wakes}]]'

    def _reject(self, st: AgentState, t: int, exc: ActionError) -> None:
        """``parse_action`` refused an action stamped ``t``: count and record it."""
        report = st.report
        report.rejected += 1
        if report.first_reject is None:
            report.first_reject = (t, str(exc))
        self.events += 1
        if self.recorder is not None:
            self.recorder.add(f'[{t},"reject",{st.trace_name},{encode(str(exc))}]')

    def _action_latency(self, name: str, action: Any) -> int:
        """The world's latency for this action, checked against its declared minimum."""
        latency = self.world.action_latency(name, action)
        if latency < self._min_act_latency:
            raise LatencyError(
                f"world {type(self.world).__name__}: action latency {latency} for agent "
                f"{name!r} is below its declared min_act_latency {self._min_act_latency}"
            )
        return latency

    def _schedule_wakes(self, st: AgentState, cycle: CycleResult) -> None:
        """Timers for a cycle's wake-up requests, none before ``start + min_act``."""
        earliest = cycle.start + self._min_act_latency
        for w in cycle.wakes:
            self._queue.push(max(w, earliest), RANK_TIMER, st)
        cycle.wakes.clear()

    def _after_busy_cycle(self, st: AgentState) -> None:
        """Sensations wait for ``st``: start the next cycle now if this one is over,
        else when it ends."""
        if st.busy_until <= self.now:
            self._start_waiting(st, self.now)
        elif not st.end_scheduled:
            st.end_scheduled = True
            self._queue.push(st.busy_until, RANK_THINK_END, st)

    def _lose(self, st: AgentState, reason: str) -> None:
        if st.lost is not None:
            return
        st.lost = reason
        st.waiting.clear()
        self.lost[st.name] = reason
        self.events += 1
        if self.recorder is not None:
            self.recorder.add(f'[{self.now},"lost",{st.trace_name},{encode(reason)}]')
        self.world.agent_lost(st.name, reason)

    # ---- results ------------------------------------------------------------------

    def agent_metrics(self) -> dict[str, dict[str, Any]]:
        """What each agent reported with ``ctx.metric`` (the last value per name), in
        agent order; the same on every host."""
        return {st.name: dict(st.ctx.metrics) for st in self._states}

    def think_stats(self) -> dict[str, dict[str, Any]]:
        """Per-agent think-time statistics (ticks and seconds), in agent order."""
        tick = self.world.tick_seconds
        return {st.name: st.report.summary(tick, st.clock.mode, st.lost) for st in self._states}
