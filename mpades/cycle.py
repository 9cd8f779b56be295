"""The agent cycle: think cycles started on arrivals and wake-ups, their results applied.

:class:`AgentCycles` is the part of the :class:`~mpades.engine.Engine` that
works on agents; the engine hands it the batches of the event kinds that
concern them (``deliver``, ``timer``, ``think_end``, ``apply``).

A think cycle that starts at ``t_k`` runs on its agent's host at once, but
its result -- actions, think ticks, wake-ups -- is *applied* at a
deterministic point: before any event at ``t_k + min_act_latency`` or later
(none of its actions can take effect sooner), or before the next event that
concerns the same agent, whichever comes first.  Serial and parallel hosts
apply results at the same points, so their traces are identical.  An agent
with sensations already waiting when a cycle starts needs the result by
``t_k + 1``, because its next cycle may start as soon as this one ends.

A cycle allocates nothing the garbage collector tracks: each agent's
:class:`~mpades.agent_state.CycleResult` is reused, its actions and their
offsets are two lists, and an ``act`` batch is a flat list
``[agent, action, agent, action, ...]``.  With ten thousand agents a tuple
per action would keep the collector busy, and a cycle would cost more with
more agents.
"""

from __future__ import annotations

from bisect import insort
from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from mpades.agent import action_error
from mpades.agent_state import LOST, THINKING, AgentState, CycleResult
from mpades.canonical import JSON_ATOMS, NotJSONError, encode, to_json
from mpades.events import RANK_ACT, RANK_APPLY, RANK_THINK_END, RANK_TIMER, EventQueue
from mpades.think import ReplayError
from mpades.tracebacks import short_traceback
from mpades.world import ActionError, WorldModel

if TYPE_CHECKING:
    from mpades.engine import Engine


class LatencyError(RuntimeError):
    """A world declared a latency below its own declared minimum."""


class AgentCycles:
    """Starts the think cycles of a run's agents and applies their results.

    It shares the engine's event queue (``queue``), world, recorder, event
    count and record of lost agents.
    """

    def __init__(self, engine: Engine, queue: EventQueue) -> None:
        world = engine.world
        self._engine = engine
        self._world = world
        self._queue = queue
        self._recorder = engine.recorder
        self._min_act_latency = world.min_act_latency
        self._sense_latency = world.sense_latency
        # Most worlds use one act latency; skip the per-action call for them.
        self._fixed_act_latency = (
            world.act_latency
            if type(world).action_latency is WorldModel.action_latency
            else None
        )

    # ---- event handlers: each takes a whole batch ---------------------------------

    def deliver(self, t: int, batch: list[tuple[list[AgentState], list[Any]]]) -> None:
        """Sensations arrive: idle agents start thinking, busy ones keep them waiting."""
        sent = t - self._sense_latency
        for agents, sensations in batch:
            self.start(t, zip(agents, sensations, strict=True), False, sent, if_idle=True)

    def wake(self, t: int, batch: list[AgentState]) -> None:
        """Timers fire: a cycle without a sensation, or a wake-up that waits."""
        for st in batch:
            self._arrive(st, t, None, True, t)

    def think_end(self, t: int, batch: list[AgentState]) -> None:
        """Busy agents' cycles end: each starts on the first of what waits for it."""
        for st in batch:
            st.end_scheduled = False
            if st.lost is None and st.waiting:
                self._start_waiting(st, t)

    def _arrive(self, st: AgentState, t: int, s: Any, woken: bool, sent: int) -> None:
        """A sensation (or a wake-up) for an agent that may be busy."""
        if st.lost is not None:
            return
        if st.busy_until == THINKING:  # its next event is here: the result is needed now
            self.apply(None, (st,))
            if st.lost is not None:
                return
        if t >= st.busy_until and not st.waiting:
            self.start(t, ((st, s),), woken, sent)
            return
        if st.keep_latest and not woken:
            self._drop_waiting_sensations(st, t)
        st.waiting.append((s, woken, sent))
        self._end_at_busy_until(st)

    def _drop_waiting_sensations(self, st: AgentState, t: int) -> None:
        """The ``latest`` policy: a new sensation replaces those still waiting."""
        waiting = st.waiting
        kept = [w for w in waiting if w[1]]  # wake-ups are never dropped
        for _, _, sent in (w for w in waiting if not w[1]):
            st.report.dropped += 1
            self._engine.events += 1
            if self._recorder is not None:
                self._recorder.add(f'[{t},"drop",{st.trace_name},{sent}]')
        waiting.clear()
        waiting.extend(kept)

    def _end_at_busy_until(self, st: AgentState) -> None:
        """Queue a ``think_end`` for ``st`` at the end of its cycle, once."""
        if not st.end_scheduled:
            st.end_scheduled = True
            self._queue.push(st.busy_until, RANK_THINK_END, st)

    # ---- starting cycles ----------------------------------------------------------

    def start(self, t: int, arrivals: Iterable[tuple[AgentState, Any]], woken: bool,
              sent: int, deadline: int | None = None, if_idle: bool = False) -> None:
        """Start a think cycle at ``t`` for each ``(agent, sensation)``, in order.

        The results are due at ``deadline``: by default ``t + min_act``, when
        the first of their actions can take effect.  With ``if_idle``, an agent
        that is not idle gets the sensation as an arrival instead (it waits, or
        the agent's pending result is applied first).
        """
        if deadline is None:
            deadline = t + self._min_act_latency
        add_due = self._queue.batch(deadline, RANK_APPLY).append
        for st, s in arrivals:
            # busy_until is later than t while it thinks and once it is lost, too
            if if_idle and (t < st.busy_until or st.waiting):
                self._arrive(st, t, s, woken, sent)
                continue
            add_due(st)
            st.busy_until = THINKING
            cycle = st.cycle  # the agent's context too
            cycle.now = t
            cycle.deadline = deadline
            if st.host is not None:  # think on the agent's host, concurrently; collect at apply
                cycle.serial += 1
                st.host.submit(st, t, s, woken, sent)
                continue
            # In-process: think now.  The context's action and wake-up lists were
            # emptied when the previous cycle was applied.
            cycle.woken = woken
            cycle.spent = 0
            try:
                if st.declared:  # fixed + spent: no clock calls needed
                    returned = st.agent.think(cycle, s)
                    cycle.total = cycle.fixed + cycle.spent
                else:
                    clock = st.clock
                    clock.begin()
                    returned = st.agent.think(cycle, s)
                    cycle.total, cycle.cpu_ns = clock.end()
                if returned is not None and st.report.returned is None:
                    st.report.returned = type(returned).__name__  # a Gym habit: act via ctx
            except ReplayError as exc:
                # Raised if the cycle is applied: one that never is (it starts within
                # min_act of the end) has no think record, and needs none.
                cycle.error = str(exc)
                cycle.replay_error = exc
            except Exception as exc:  # an agent's crash loses the agent, not the run
                cycle.error = f"crashed: {type(exc).__name__}: {exc}"
                cycle.traceback = short_traceback(exc)

    def _start_waiting(self, st: AgentState, t: int) -> None:
        """Start ``st``'s cycle on the first sensation (or wake-up) that waits; with more
        waiting, its result is due at ``t + 1``, as its next cycle may start then."""
        s, woken, sent = st.waiting.popleft()
        self.start(t, ((st, s),), woken, sent, t + 1 if st.waiting else None)

    # ---- applying results ---------------------------------------------------------

    def apply(self, deadline: int | None, due: Iterable[AgentState]) -> None:
        """Apply the finished think cycles of ``due`` (agents, in start order).

        For each: collect it from its host, count it, record its ``think`` line,
        schedule its actions and wake-ups, and start the next cycle if
        sensations wait.  ``deadline`` is the apply batch's; ``None`` applies an
        agent's cycle early, at its next event, which leaves a stale entry in
        the batch at the cycle's deadline.
        """
        rec = self._recorder
        record = rec.buffer.append if rec is not None else None
        parse = self._world.parse_action
        latency = self._fixed_act_latency
        open_batch = self._queue.batch
        # The cycles of one batch mostly share a start, and act at one time: the think
        # line's head and the act batch are kept from one cycle to the next.
        think_start, think_head = -1, ""
        act_time, act_items = -1, []
        applied = 0
        try:
            for st in due:
                if st.stale_deadlines and self._is_stale(st, deadline):
                    continue
                cycle = st.cycle
                if not cycle.ready:
                    st.host.collect(st)
                actions = cycle.actions
                # Actions are JSON data, as they are from every host (one test for one action).
                if actions and (type(actions[0]) not in JSON_ATOMS or len(actions) > 1):
                    self._make_plain(cycle)
                if cycle.error is not None:
                    if cycle.replay_error is not None:  # a replayed run that differs fails
                        raise cycle.replay_error
                    st.report.traceback = cycle.traceback
                    self._lose(st, cycle.error)
                    continue
                applied += 1
                report = st.report  # counts: think ticks (a histogram), CPU time
                ticks = report.ticks
                try:  # a plain dict: its += is a fast path, a Counter's is not
                    ticks[cycle.total] += 1
                except KeyError:
                    ticks[cycle.total] = 1
                if cycle.cpu_ns:
                    report.cpu_ns += cycle.cpu_ns
                if record is not None:
                    if cycle.now != think_start:
                        think_start = cycle.now
                        think_head = f'[{think_start},"think",'
                    if (cycle.total != cycle.tail_total or cycle.offsets != cycle.tail_offsets
                            or cycle.wakes):  # else the last cycle's tail holds
                        self._format_think_tail(st, cycle)
                    record(think_head + cycle.tail)
                # Each action at its stamp plus its act latency (refused: rejected), into
                # the open act batch; most cycles have one, at the world's one latency.
                if len(actions) == 1 and latency is not None:
                    try:
                        action = parse(st.name, actions[0])
                    except ActionError as exc:
                        self._reject(st, cycle.now + cycle.offsets[0], exc)
                    else:
                        at = cycle.now + cycle.offsets[0] + latency
                        if at != act_time:
                            act_time, act_items = at, open_batch(at, RANK_ACT)
                        act_items.append(st)
                        act_items.append(action)
                    report.actions += 1
                    actions.clear()
                    cycle.offsets.clear()
                elif actions:
                    act_time, act_items = self._schedule_actions(st, cycle, act_time, act_items)
                if cycle.wakes:
                    self._schedule_wakes(st, cycle)
                st.busy_until = cycle.now + cycle.total
                if deadline is None:
                    insort(st.stale_deadlines, cycle.deadline)
                if st.waiting:
                    self._after_busy_cycle(st)
        finally:
            self._engine.events += applied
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
        actions = cycle.actions
        if cycle.error is not None or all(type(raw) in JSON_ATOMS for raw in actions):
            return
        try:
            actions[:] = [raw if type(raw) in JSON_ATOMS else to_json(raw) for raw in actions]
        except NotJSONError:
            cycle.error = action_error(actions)

    @staticmethod
    def _format_think_tail(st: AgentState, cycle: CycleResult) -> None:
        """Set ``cycle.tail``, the canonical ``think`` line of the cycle after its
        ``[start,"think",``: agent, think ticks, action offsets, wake-ups.

        Most agents' tails repeat cycle after cycle; one without wake-ups is kept
        with its think ticks and offsets (``tail_total``, ``tail_offsets``) until
        they change.
        """
        offsets, wakes = cycle.offsets, cycle.wakes
        cycle.tail = (f'{st.trace_name},{cycle.total},[{",".join(map(str, offsets))}],'
                      f'[{",".join(map(str, wakes))}]]\n')
        if wakes:
            cycle.tail_total = -1
        else:
            cycle.tail_total = cycle.total
            cycle.tail_offsets[:] = offsets

    def _schedule_actions(self, st: AgentState, cycle: CycleResult, act_time: int,
                          act_items: list[Any]) -> tuple[int, list[Any]]:
        """What :meth:`apply` does for one action, for each of a cycle's actions (with the
        world's latency for each): ``act_time`` and ``act_items`` are the open act batch
        and its time, returned as they are after the last action."""
        parse = self._world.parse_action
        latency = self._fixed_act_latency
        start, actions, offsets = cycle.now, cycle.actions, cycle.offsets
        for raw, offset in zip(actions, offsets, strict=True):
            try:
                action = parse(st.name, raw)
            except ActionError as exc:
                self._reject(st, start + offset, exc)
                continue
            at = start + offset + (latency if latency is not None
                                   else self._action_latency(st, action))
            if at != act_time:
                act_time, act_items = at, self._queue.batch(at, RANK_ACT)
            act_items.append(st)
            act_items.append(action)
        st.report.actions += len(actions)
        actions.clear()
        offsets.clear()
        return act_time, act_items

    def _reject(self, st: AgentState, t: int, exc: ActionError) -> None:
        """``parse_action`` refused an action stamped ``t``: count and record it."""
        report = st.report
        report.rejected += 1
        if report.first_reject is None:
            report.first_reject = (t, str(exc))
        self._engine.events += 1
        if self._recorder is not None:
            self._recorder.add(f'[{t},"reject",{st.trace_name},{encode(str(exc))}]')

    def _action_latency(self, st: AgentState, action: Any) -> int:
        """The world's latency for this action, checked against its declared minimum."""
        name = st.name
        latency = self._world.action_latency(name, action)
        if latency < self._min_act_latency:
            raise LatencyError(
                f"world {type(self._world).__name__}: action latency {latency} for agent "
                f"{name!r} is below its declared min_act_latency {self._min_act_latency}"
            )
        return latency

    def _schedule_wakes(self, st: AgentState, cycle: CycleResult) -> None:
        """Timers for a cycle's wake-up requests, none before ``start + min_act``."""
        earliest = cycle.now + self._min_act_latency
        for w in cycle.wakes:
            self._queue.push(max(w, earliest), RANK_TIMER, st)
        cycle.wakes.clear()

    def _after_busy_cycle(self, st: AgentState) -> None:
        """Sensations wait for ``st``: start the next cycle now if this one is over,
        else when it ends."""
        now = self._engine.now
        if st.busy_until <= now:
            self._start_waiting(st, now)
        else:
            self._end_at_busy_until(st)

    def _lose(self, st: AgentState, reason: str) -> None:
        """Lose ``st`` for ``reason``: record it and tell the world (once)."""
        if st.lost is not None:
            return
        engine = self._engine
        st.lost = reason
        st.busy_until = LOST
        st.waiting.clear()
        engine.lost[st.name] = reason
        engine.events += 1
        if self._recorder is not None:
            self._recorder.add(f'[{engine.now},"lost",{st.trace_name},{encode(reason)}]')
        self._world.agent_lost(st.name, reason)
