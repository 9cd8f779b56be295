"""The simulation engine: the event loop and the agent cycle.

Order of work at one tick ``t`` (kind ranks, lowest first): actions take
effect (``act``), world events (``world``), sensations are created
(``sense``), think cycles end (``think_end``), sensations arrive
(``deliver``), timers fire (``timer``).  Before the first of them the world
is advanced to ``t``.

A think cycle that starts at ``t_k`` runs on its agent's host at once, but
its result -- actions, think ticks, wake-ups -- is *applied* at a
deterministic point: before any event at ``t_k + min_act_latency`` or later
(none of its actions can take effect sooner), or before the next event that
concerns the same agent, whichever comes first.  Serial and parallel hosts
apply results at the same points, so their traces are identical.  An agent
with sensations already waiting when a cycle starts needs the result by
``t_k + 1``, because its next cycle may start as soon as this one ends.
"""

from __future__ import annotations

import heapq
import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mpades.agent import AgentSetup, action_error
from mpades.agent_state import HOST_KINDS, PENDING_POLICIES, AgentEntry, AgentState, Periodic
from mpades.canonical import JSON_ATOMS, NotJSONError, Recorder, encode, to_json
from mpades.events import RANK_BITS, EventQueue, make_key
from mpades.hosts import HostOptions
from mpades.think import ReplayError
from mpades.tracebacks import short_traceback
from mpades.world import ActionError, AgentInfo, SimTime, WorldModel, validate_latencies

RANK_ACT, RANK_WORLD, RANK_SENSE, RANK_THINK_END, RANK_DELIVER, RANK_TIMER = range(6)
KIND_NAMES = ("act", "world", "sense", "think_end", "deliver", "timer")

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


def make_host(kind: str, options: HostOptions) -> Any:
    """A host of the given kind (imported on demand: Ray is an optional extra)."""
    if kind == "subprocess":
        from mpades.hosts.subprocess_host import SubprocessHost

        return SubprocessHost(options)
    from mpades.hosts.ray_host import RayHost

    return RayHost(options)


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
        self._world_seed = children[0]
        self.rng = np.random.Generator(np.random.PCG64(children[0]))
        self._entries = list(agents)
        self._agent_seeds = children[1:]
        self._rts = [
            AgentState(i, e, np.random.Generator(np.random.PCG64(s)))
            for i, (e, s) in enumerate(zip(agents, children[1:], strict=True))
        ]
        self._by_name = {rt.name: rt for rt in self._rts}
        self.agents: tuple[AgentInfo, ...] = tuple(
            AgentInfo(e.name, e.role or e.name, dict(e.params)) for e in agents
        )
        self.now: SimTime = 0
        self._key = -1  # key of the batch being processed; nothing may be scheduled before it
        self._q = EventQueue()
        # Outstanding think cycles, grouped by the time their result is needed:
        # a heap of deadlines and, per deadline, (agent, cycle serial) in start order.
        self._deadlines: list[int] = []
        self._due: dict[int, list[tuple[AgentState, int]]] = {}
        self.events = 0
        self.lost: dict[str, str] = {}
        self._set_up = False
        self._finished = False
        self._host_options = host_options or HostOptions()
        self._hosts: list[Any] = []
        self._min_act = world.min_act_latency
        self._sense_lat = world.sense_latency
        # Most worlds use one act latency; skip the per-action call for them.
        self._fixed_act_lat = (
            world.act_latency
            if type(world).action_latency is WorldModel.action_latency
            else None
        )

    # ---- WorldContext -------------------------------------------------------------

    def is_lost(self, agent: str) -> bool:
        """Whether ``agent`` has been lost."""
        return self._rt(agent).lost is not None

    def _rt(self, name: str) -> AgentState:
        try:
            return self._by_name[name]
        except KeyError:
            raise SchedulingError(f"unknown agent {name!r}", "unknown-agent") from None

    def _check_time(self, t: int, rank: int, what: str) -> int:
        if not isinstance(t, (int, np.integer)) or isinstance(t, bool):
            raise SchedulingError(f"{what} time must be an int tick, got {t!r}", "bad-time")
        key = make_key(int(t), rank)
        if key < self._key:
            raise SchedulingError(
                f"{what} scheduled in the past: t={t} while processing "
                f"{KIND_NAMES[self._key & 7]} at t={self._key >> RANK_BITS}", "past"
            )
        return key

    def sense_at(self, t: SimTime, agents: Iterable[str]) -> None:
        """Create sensations for ``agents`` at time ``t``."""
        key = self._check_time(t, RANK_SENSE, "sensation")
        self._q.push(key, (tuple(self._rt(a) for a in agents), None))

    def sense_every(
        self, agents: Iterable[str], period: SimTime, first: SimTime | None = None
    ) -> Periodic:
        """Create sensations for ``agents`` every ``period`` ticks, from ``first``
        (default ``now + period``).  Returns a handle with ``cancel()``."""
        if not isinstance(period, int) or period < 1:
            raise SchedulingError(f"sense_every period must be an int >= 1, got {period!r}",
                                  "bad-period")
        start = self.now + period if first is None else first
        key = self._check_time(start, RANK_SENSE, "sensation")
        handle = Periodic(tuple(self._rt(a) for a in agents), period)
        self._q.push(key, (handle.rts, handle))
        return handle

    def schedule(self, t: SimTime, payload: Any) -> None:
        """Schedule a world event: ``world.on_event(payload, t)`` at ``t``."""
        key = self._check_time(t, RANK_WORLD, "world event")
        self._q.push(key, payload)

    # ---- running ------------------------------------------------------------------

    def setup(self) -> None:
        """Start remote hosts, set up agents (in config order), then the world."""
        tick = self.world.tick_seconds
        for kind in ("subprocess", "ray"):
            rts = [rt for rt in self._rts if rt.host_kind == kind]
            if not rts:
                continue
            host = make_host(kind, self._host_options)
            self._hosts.append(host)
            for rt in rts:
                rt.host = host
            host.start(rts, self.seed, tick)
        for rt, e, seed in zip(self._rts, self._entries, self._agent_seeds, strict=True):
            if rt.host is None:
                rt.agent.setup(AgentSetup(e.name, e.role or e.name, dict(e.params), rt.ctx.rng,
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

    def _run(self) -> RunStats:
        if not self._set_up:
            self.setup()
        wall0 = time.perf_counter()  # the event loop only: host start-up is not the run
        world = self.world
        q = self._q
        heap = q.heap
        open_ = q.open
        deadlines = self._deadlines
        handlers = (self._do_act, self._do_world, self._do_sense, self._do_think_end,
                    self._do_deliver, self._do_timer)
        end = self.end_time
        end_key = make_key(end + 1, 0)
        pop = heapq.heappop
        stopped_by = "world" if world.done() else "empty"
        while stopped_by == "empty":
            # Results are applied before any event at or after their deadline.
            if deadlines and deadlines[0] <= end and (
                not heap or make_key(deadlines[0], 0) <= heap[0][0]
            ):
                self._apply_due(pop(deadlines))
                continue
            if not heap:
                break
            key = heap[0][0]
            if key >= end_key:
                stopped_by = "end_time"
                break
            _, _, batch = pop(heap)
            del open_[key]
            self._key = key
            t = key >> RANK_BITS
            if t != self.now:
                self.now = t
                world.advance(t)
            handlers[key & 7](t, batch)
            if world.done():
                stopped_by = "world"
        digest = self.recorder.hexdigest() if self.recorder is not None else None
        return RunStats(self.events, self.now, time.perf_counter() - wall0, stopped_by, digest,
                        dict(self.lost))

    # ---- handlers -----------------------------------------------------------------

    def _do_act(self, t: int, batch: list[tuple[AgentState, Any]]) -> None:
        realize = self.world.realize
        rec = self.recorder
        self.events += len(batch)
        if rec is None:
            for rt, action in batch:
                realize(rt.name, action, t)
        else:
            buf = rec.buffer
            for rt, action in batch:
                buf.append(f'[{t},"act",{rt.jname},{encode(action)}]')
                realize(rt.name, action, t)
            rec.maybe_flush()

    def _do_world(self, t: int, batch: list[Any]) -> None:
        on_event = self.world.on_event
        rec = self.recorder
        for payload in batch:
            self.events += 1
            if rec is not None:
                rec.add(f'[{t},"world",null,{encode(payload)}]')
            on_event(payload, t)

    def _do_sense(self, t: int, batch: list[tuple[tuple[AgentState, ...], Periodic | None]]) -> None:
        sense = self.world.sense
        rec = self.recorder
        buf = rec.buffer if rec is not None else None
        arrive = make_key(t + self._sense_lat, RANK_DELIVER)
        out: list[Any] | None = None
        n = 0
        for rts, handle in batch:
            if handle is not None:
                if handle.cancelled:
                    continue
                self._q.push(make_key(t + handle.period, RANK_SENSE), (rts, handle))
            for rt in rts:
                if rt.lost is not None:
                    continue
                s = sense(rt.name, t)
                if s is None:
                    continue
                if type(s) not in JSON_ATOMS:  # every host gets the same plain data
                    s = self._plain(s, f"sense({rt.name!r}, {t})")
                n += 1
                if buf is not None:
                    buf.append(f'[{t},"sense",{rt.jname},{encode(s)}]')
                if out is None:
                    out = self._q.batch(arrive)
                out.append((rt, s, t))
        self.events += n
        if rec is not None:
            rec.maybe_flush()

    def _plain(self, value: Any, call: str) -> Any:
        """``value`` as JSON data (:func:`~mpades.canonical.to_json`), or a one-line
        :class:`NotJSONError` naming the world and the call."""
        try:
            return to_json(value)
        except NotJSONError:
            return to_json(value, f"world {type(self.world).__name__}: {call}")

    def _do_deliver(self, t: int, batch: list[tuple[AgentState, Any, int]]) -> None:
        start = self._start
        for rt, s, sent in batch:
            # The common case inline: an idle agent with nothing waiting.
            if not rt.thinking and t >= rt.busy_until and not rt.pending and rt.lost is None:
                start(rt, t, s, False, sent)
            else:
                self._arrive(rt, t, s, False, sent)

    def _do_timer(self, t: int, batch: list[AgentState]) -> None:
        for rt in batch:
            self._arrive(rt, t, None, True, t)

    def _arrive(self, rt: AgentState, t: int, s: Any, woken: bool, sent: int) -> None:
        if rt.lost is not None:
            return
        if rt.thinking:
            self._apply(rt)
            if rt.lost is not None:
                return
        if t >= rt.busy_until and not rt.pending:
            self._start(rt, t, s, woken, sent)
            return
        if rt.latest and not woken:
            pend = rt.pending
            for item in [p for p in pend if not p[1]]:
                pend.remove(item)
                rt.dropped += 1
                self.events += 1
                if self.recorder is not None:
                    self.recorder.add(f'[{t},"drop",{rt.jname},{item[2]}]')
        rt.pending.append((s, woken, sent))
        if not rt.end_scheduled:
            rt.end_scheduled = True
            self._q.push(make_key(rt.busy_until, RANK_THINK_END), rt)

    def _do_think_end(self, t: int, batch: list[AgentState]) -> None:
        for rt in batch:
            rt.end_scheduled = False
            if rt.lost is None and rt.pending:
                s, woken, sent = rt.pending.popleft()
                self._start(rt, t, s, woken, sent)

    def _start(self, rt: AgentState, t: int, s: Any, woken: bool, sent: int) -> None:
        deadline = t + 1 if rt.pending else t + self._min_act
        rt.thinking = True
        serial = rt.c_serial = rt.c_serial + 1
        rt.c_start = t
        due = self._due.get(deadline)
        if due is None:
            due = self._due[deadline] = []
            heapq.heappush(self._deadlines, deadline)
        due.append((rt, serial))
        if rt.host is not None:  # think on the agent's host, concurrently; collect at apply
            rt.host.submit(rt, t, s, woken, sent)
            return
        # In-process think, inlined: this is the hot path of cheap agents.
        ctx = rt.ctx
        ctx.now = t
        ctx.woken = woken
        ctx.actions = rt.c_actions = []
        ctx.wakes = rt.c_wakes = []
        ctx.spent = 0
        clock = rt.clock
        try:
            if rt.declared:  # fixed + spent: no clock calls needed
                ret = rt.agent.think(ctx, s)
                rt.c_total = ctx.fixed + ctx.spent
                rt.c_cpu = 0
            else:
                clock.begin()
                ret = rt.agent.think(ctx, s)
                rt.c_total, rt.c_cpu = clock.end()
            rt.c_error = None
            if ret is not None and rt.returned is None:  # a Gym habit: actions go via ctx.act
                rt.returned = type(ret).__name__
        except ReplayError:
            raise
        except Exception as exc:  # an agent's crash loses the agent, not the run
            rt.c_error = f"crashed: {type(exc).__name__}: {exc}"
            rt.c_traceback = short_traceback(exc)

    def _apply_due(self, deadline: int) -> None:
        apply = self._apply
        for rt, serial in self._due.pop(deadline):
            if rt.thinking and rt.c_serial == serial:
                apply(rt)
        if self.recorder is not None:
            self.recorder.maybe_flush()

    def _apply(self, rt: AgentState) -> None:
        """Apply ``rt``'s finished think cycle: schedule its actions and wake-ups."""
        if not rt.c_ready:
            rt.host.collect(rt)
        rt.thinking = False
        rec = self.recorder
        if rt.c_error is None:
            for _, raw in rt.c_actions:  # actions are JSON data, as from every host
                if type(raw) not in JSON_ATOMS:
                    try:
                        rt.c_actions = [(off, to_json(a)) for off, a in rt.c_actions]
                    except NotJSONError:
                        rt.c_error = action_error([a for _, a in rt.c_actions])
                    break
        if rt.c_error is not None:
            rt.traceback = rt.c_traceback
            self._lose(rt, rt.c_error)
            return
        self.events += 1
        start = rt.c_start
        total = rt.c_total
        hist = rt.hist
        hist[total] = hist.get(total, 0) + 1
        rt.cpu_ns += rt.c_cpu
        acts = rt.c_actions
        wakes = rt.c_wakes
        if rec is not None:
            if len(acts) == 1 and not wakes:
                line = f'[{start},"think",{rt.jname},{total},[{acts[0][0]}],[]]'
            else:
                offs = ",".join([str(a[0]) for a in acts])
                wk = ",".join([str(w) for w in wakes])
                line = f'[{start},"think",{rt.jname},{total},[{offs}],[{wk}]]'
            rec.buffer.append(line)
        if acts:
            name = rt.name
            world = self.world
            parse = world.parse_action
            fixed = self._fixed_act_lat
            push = self._q.push
            for off, raw in acts:
                try:
                    action = parse(name, raw)
                except ActionError as exc:
                    rt.rejected += 1
                    if rt.first_reject is None:
                        rt.first_reject = (start + off, str(exc))
                    self.events += 1
                    if rec is not None:
                        rec.add(f'[{start + off},"reject",{rt.jname},{encode(str(exc))}]')
                    continue
                if fixed is None:
                    lat = world.action_latency(name, action)
                    if lat < self._min_act:
                        raise LatencyError(
                            f"world {type(world).__name__}: action latency {lat} for agent "
                            f"{name!r} is below its declared min_act_latency {self._min_act}"
                        )
                else:
                    lat = fixed
                push(((start + off + lat) << RANK_BITS) | RANK_ACT, (rt, action))
            rt.n_actions += len(acts)
        if wakes:
            earliest = start + self._min_act
            for w in wakes:
                self._q.push(make_key(max(w, earliest), RANK_TIMER), rt)
        rt.busy_until = start + total
        if rt.pending:
            if rt.busy_until <= self.now:
                s, woken, sent = rt.pending.popleft()
                self._start(rt, self.now, s, woken, sent)
            elif not rt.end_scheduled:
                rt.end_scheduled = True
                self._q.push(make_key(rt.busy_until, RANK_THINK_END), rt)

    def _lose(self, rt: AgentState, reason: str) -> None:
        if rt.lost is not None:
            return
        rt.lost = reason
        rt.pending.clear()
        self.lost[rt.name] = reason
        self.events += 1
        if self.recorder is not None:
            self.recorder.add(f'[{self.now},"lost",{rt.jname},{encode(reason)}]')
        self.world.agent_lost(rt.name, reason)

    # ---- results ------------------------------------------------------------------

    def agent_metrics(self) -> dict[str, dict[str, Any]]:
        """What each agent reported with ``ctx.metric`` (the last value per name), in
        agent order; the same on every host."""
        return {rt.name: dict(rt.ctx.metrics) for rt in self._rts}

    def think_stats(self) -> dict[str, dict[str, Any]]:
        """Per-agent think-time statistics (ticks and seconds), in agent order."""
        from mpades.profile import stats_from_histogram

        tick = self.world.tick_seconds
        out: dict[str, dict[str, Any]] = {}
        for rt in self._rts:
            st = stats_from_histogram(rt.hist, tick)
            st.update(
                mode=rt.clock.mode,
                actions=rt.n_actions,
                rejected=rt.rejected,
                dropped=rt.dropped,
                cpu_s=rt.cpu_ns / 1e9,
                lost=rt.lost,
                first_reject=(None if rt.first_reject is None else
                              {"t": rt.first_reject[0], "reason": rt.first_reject[1]}),
                think_returned=rt.returned,
                traceback=rt.traceback,
            )
            out[rt.name] = st
        return out
