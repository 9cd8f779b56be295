"""Distributed execution of a MASTN: one executor per agent, over its local view.

Each agent runs a :class:`PlanExecutor`.  Every cycle the agent tells it what
it learned -- a teammate's point seen happening (:meth:`~PlanExecutor.observe`)
or a message heard (:meth:`~PlanExecutor.receive`) -- then calls
:meth:`~PlanExecutor.tick`, asks which of its own points it may execute now
(:meth:`~PlanExecutor.ready`) and reports those it did
(:meth:`~PlanExecutor.execute`), sending the messages that returns.  Nothing
here knows the world: observation and messages are the whole interface.

The executor dispatches its local view (a minimal network, so dispatchable)
with one rule more, for news that arrives up to ``latency`` cycles late: an
own point ``p`` waits for a teammate's point ``q`` not only when ``q`` must come
first (``d[p, q] < 0``) but whenever ``d[p, q] < latency`` -- when ``q`` may not
trail ``p`` by as much as news takes to travel, ``p`` runs only once ``q`` is
known, so ``p``'s window already holds ``q``'s time.  Then for any two points of
different agents, ``p`` before ``q``: either ``p``'s owner knew of ``q`` (same
time, and ``p``'s window held the bound) or ``d[p, q] >= latency``, and ``q``'s
owner either knew of ``p`` when it ran ``q`` (its window held both bounds) or
ran it less than ``latency`` after ``p``, inside ``d[p, q]``; ``q`` cannot come
too early after ``p`` unseen, because ``d[q, p] < 0 < latency`` made ``q`` wait.
So an execution in which news arrives within ``latency`` never violates a
constraint.

Two points of different agents that would each wait for the other
(:meth:`~coach.mastn.plan.MASTN.deadlocks`) abort the plan at the first tick.
Otherwise, what execution can do is get stuck: an own point whose window closes, a
teammate's point not heard of within ``latency`` of its window's end, or a
report outside the window it was due in aborts the plan; the agent says so
(one message) and every executor that hears it stops.  Nothing is executed
after an abort is known.

The plan's ``origin`` (if it has one) happens at ``start`` for everyone: every
window is then absolute.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from coach.mastn.plan import MASTN
from coach.stn import Dispatcher, DispatchError

RUNNING, DONE, ABORTED = "running", "done", "aborted"


@dataclass(frozen=True)
class Abort:
    """Why a plan stopped: ``point`` (global index) missed its window, seen by ``agent``
    (``""``: this agent heard it from a teammate)."""

    point: int
    agent: str
    reason: str


def notice(plan: MASTN, point: int, offset: int) -> str:
    """The message saying ``point`` ran ``offset`` cycles after the plan's start: ``pxK.T``."""
    return f"{plan.plan_id}x{point}.{offset}"


def abort_message(plan: MASTN, point: int) -> str:
    """The message calling the plan off because ``point`` missed its window: ``paK``."""
    return f"{plan.plan_id}a{point}"


MESSAGE = re.compile(r"([a-z])(?:x(\d+)\.(-?\d+)|a(\d+))")


class PlanExecutor:
    """One agent's part in executing ``plan``, which starts at cycle ``start``.

    ``latency``: the most cycles between a teammate's point happening and this
    agent learning of it (by observation or message).  Times are integer cycles.
    """

    def __init__(self, plan: MASTN, agent: str, start: int, latency: int = 0):
        self.plan, self.agent, self.start, self.latency = plan, agent, int(start), int(latency)
        self.view = plan.local_view(agent)
        own = np.array(self.view.own)
        d = self.view.distance
        waits = (d < self.latency) & own[:, None] & ~own[None, :]  # own p waits for their q
        names = [plan.stn.points[p] for p in self.view.points]
        self.dispatcher = Dispatcher(d, names=names, start=start, waits=waits)
        self.status = RUNNING
        self.abort: Abort | None = None
        self.outbox: list[str] = []
        self._own = own
        self._needs_message = {p for p in self.view.points if plan.owners[p] == agent
                               and not plan.observable[p] and plan.audience(p)}
        if plan.origin is not None:
            self.dispatcher.record(self.view.local(plan.origin), self.start)
        self._deadlocks = [(p, q) for p, q in plan.deadlocks(self.latency)
                           if agent in (plan.owners[p], plan.owners[q])]

    # -- what the agent learns -------------------------------------------------------------

    def observe(self, point: int, time: int) -> None:
        """A teammate's ``point`` happened at ``time`` (seen, or told by a message)."""
        if self.status == ABORTED or point not in self.view.points:
            return
        k = self.view.local(point)
        if self._own[k] or self.dispatcher.executed[k]:
            return
        win_lo, win_hi = self.dispatcher.lo[k], self.dispatcher.hi[k]
        if not win_lo - 1e-9 <= time <= win_hi + 1e-9:
            self._abort(point, f"{self._name(point)} reported at {time}, outside its window "
                               f"[{win_lo:g}, {win_hi:g}]")
            return
        self.dispatcher.record(k, time)
        self._update_done()

    def receive(self, message: str) -> None:
        """A message heard: a teammate's notice or an abort (others' plans are ignored)."""
        m = MESSAGE.fullmatch(message.strip())
        if m is None or m.group(1) != self.plan.plan_id:
            return
        if m.group(4) is not None:
            point = int(m.group(4))
            if self.status != ABORTED and point < self.plan.n:  # a done agent learns it too
                self.status = ABORTED
                self.abort = Abort(point, "", f"{self._name(point)} missed its window (heard)")
            return
        point, offset = int(m.group(2)), int(m.group(3))
        if point < self.plan.n:
            self.observe(point, self.start + offset)

    # -- each cycle --------------------------------------------------------------------------

    def tick(self, now: int) -> str:
        """Check the windows at cycle ``now``; returns the status (``running``, ``done``, ``aborted``)."""
        if self.status != RUNNING:
            return self.status
        if self._deadlocks:  # both owners see it at once: neither waits for the other's word
            p, q = self._deadlocks[0]
            mine = p if self.plan.owners[p] == self.agent else q
            self._abort(mine, f"{self._name(p)} and {self._name(q)} would each wait for news "
                              f"of the other (latency {self.latency})")
            return self.status
        disp = self.dispatcher
        for k, p in enumerate(self.view.points):
            if disp.executed[k]:
                continue
            closed = disp.hi[k] + (0 if self._own[k] else self.latency)
            if now > closed + 1e-9 or disp.lo[k] > disp.hi[k] + 1e-9:
                who = "its window" if self._own[k] else "its window and no news of it"
                self._abort(p, f"{self._name(p)}: at {now}, {who} closed at {closed:g}")
                break
        return self.status

    def ready(self, now: int) -> list[int]:
        """The own points (global indices) this agent may execute at cycle ``now``."""
        if self.status != RUNNING:
            return []
        return [self.view.points[k] for k in self.dispatcher.ready(now)
                if self._own[k]]

    def execute(self, point: int, now: int) -> list[str]:
        """Report that this agent executed its ``point`` at ``now``; returns messages to send.

        Raises :class:`~coach.stn.DispatchError` if ``point`` was not ready.
        """
        if self.status != RUNNING:
            raise DispatchError("aborted", f"the plan is {self.status}")
        k = self.view.local(point)
        if not self._own[k]:
            raise DispatchError("not-own", f"{self._name(point)} is {self.plan.owners[point]}'s")
        self.dispatcher.execute(k, now)
        self._update_done()
        if point in self._needs_message:
            return [notice(self.plan, point, now - self.start)]
        return []

    def time_of(self, point: int) -> float:
        """When ``point`` ran, as far as this agent knows (``nan``: not yet)."""
        return float(self.dispatcher.times[self.view.local(point)])

    # -- inside ----------------------------------------------------------------------------

    def _update_done(self) -> None:
        if self.status == RUNNING and self.dispatcher.done:
            self.status = DONE

    def _abort(self, point: int, reason: str) -> None:
        self.status = ABORTED
        self.abort = Abort(point, self.agent, reason)
        self.outbox.append(abort_message(self.plan, point))

    def _name(self, point: int) -> str:
        return self.plan.stn.points[point]
