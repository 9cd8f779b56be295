"""Executing a MASTN without a world: observation and messages simulated, seeded.

The reference harness for :class:`~coach.mastn.execute.PlanExecutor` and for
anyone wiring it to a domain: every cycle each agent hears what is due, checks
its windows, and executes those of its ready points its behaviour chooses
(offering again, in the same cycle, a point that an execution left no time
but now).  A
point executed is *seen* by each teammate whose view holds it after a random
delay of ``0..observe_latency`` cycles if it is observable; otherwise its
owner's notice travels on a :class:`Channel` with a fixed delay, a length limit
and a budget of messages per window (a message over budget waits in its
sender's queue).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from coach.mastn.execute import ABORTED, RUNNING, PlanExecutor
from coach.mastn.plan import MASTN

#: ``behaviour(agent, point, now, window_hi, rng) -> bool``: execute ``point`` now?
Behaviour = Callable[[str, int, int, float, np.random.Generator], bool]


class MessageTooLong(ValueError):
    """A message longer than the channel allows."""


@dataclass
class Channel:
    """A broadcast channel: heard ``delay`` cycles after it is sent, by every other agent.

    At most ``max_length`` characters a message and ``per_window`` messages (all
    senders together) in each block of ``window`` cycles (``None``: no budget).
    """

    delay: int = 1
    max_length: int = 10
    per_window: int | None = None
    window: int = 1
    _in_flight: list[tuple[int, str, str]] = field(default_factory=list)
    _used: dict[int, int] = field(default_factory=dict)
    sent: int = 0

    def send(self, sender: str, text: str, now: int) -> bool:
        """Send ``text`` at ``now``: ``False`` if the window's budget is spent."""
        if len(text) > self.max_length:
            raise MessageTooLong(f"{text!r}: {len(text)} characters; at most {self.max_length}")
        block = now // self.window
        if self.per_window is not None and self._used.get(block, 0) >= self.per_window:
            return False
        self._used[block] = self._used.get(block, 0) + 1
        self._in_flight.append((now + self.delay, sender, text))
        self.sent += 1
        return True

    def heard(self, now: int) -> list[tuple[str, str]]:
        """The ``(sender, text)`` messages heard at ``now``, in the order sent."""
        due = [(s, t) for when, s, t in self._in_flight if when <= now]
        self._in_flight = [m for m in self._in_flight if m[0] > now]
        return due

    @property
    def busy(self) -> bool:
        return bool(self._in_flight)


def random_behaviour(p_act: float = 0.3) -> Behaviour:
    """Execute a ready point with probability ``p_act`` each cycle, surely at its last cycle."""
    def behave(agent: str, point: int, now: int, hi: float, rng: np.random.Generator) -> bool:
        return now >= hi or rng.random() < p_act
    return behave


@dataclass
class Outcome:
    """What happened: each point's time (``nan``: never ran), each agent's final status."""

    times: np.ndarray
    status: dict[str, str]
    executors: dict[str, PlanExecutor]
    messages: int
    end: int
    #: per agent, the cycle it learned of the abort (or caused it), if it did
    aborted_at: dict[str, int]

    def violated(self, plan: MASTN, tol: float = 1e-9) -> list[int]:
        """The constraints broken among the points that ran."""
        out = []
        for k, c in enumerate(plan.stn.constraints):
            ti, tj = self.times[c.i], self.times[c.j]
            if not (math.isnan(ti) or math.isnan(tj)) and not c.lo - tol <= tj - ti <= c.hi + tol:
                out.append(k)
        return out


def simulate(plan: MASTN, start: int, rng: np.random.Generator, *, observe_latency: int = 1,
             channel: Channel | None = None, behaviour: Behaviour | None = None,
             behaviours: dict[str, Behaviour] | None = None, latency: int | None = None,
             horizon: int = 1000) -> Outcome:
    """Run ``plan`` from cycle ``start`` with one executor per agent until all stop.

    ``latency`` (the executors' bound on news) defaults to the largest of 1,
    ``observe_latency`` and the channel's delay: agents act one after another
    within a cycle and hear what is due at the start of the next, so news is
    never less than a cycle old -- as in any world where agents act together and
    see the result next cycle.  ``behaviours`` overrides
    ``behaviour`` (default :func:`random_behaviour`) for the agents it names.
    """
    channel = channel or Channel()
    latency = max(1, observe_latency, channel.delay) if latency is None else latency
    behaviour = behaviour or random_behaviour()
    behaviours = behaviours or {}
    agents = plan.agents
    ex = {a: PlanExecutor(plan, a, start, latency) for a in agents}
    seen: list[tuple[int, str, int, int]] = []  # (due, agent, point, time)
    queues: dict[str, list[str]] = {a: [] for a in agents}
    times = np.full(plan.n, np.nan)
    if plan.origin is not None:
        times[plan.origin] = start
    aborted_at: dict[str, int] = {}
    now = start
    for now in range(start, start + horizon + 1):
        for due, a, p, t in seen:
            if due <= now:
                ex[a].observe(p, t)
        seen = [s for s in seen if s[0] > now]
        for sender, text in channel.heard(now):
            for a in agents:
                if a != sender:
                    ex[a].receive(text)
        for a in agents:
            e = ex[a]
            e.tick(now)
            if e.status == ABORTED and a not in aborted_at:
                aborted_at[a] = now
            behave = behaviours.get(a, behaviour)
            offered: set[int] = set()
            acted = True
            while acted:  # an execution may leave another point no time but now: offer it again
                acted = False
                for p in e.ready(now):
                    hi = e.dispatcher.hi[e.view.local(p)]
                    if (p in offered and hi > now) or not behave(a, p, now, hi, rng):
                        offered.add(p)
                        continue
                    queues[a] += e.execute(p, now)
                    times[p] = now
                    acted = True
                    if plan.observable[p]:
                        for b in plan.audience(p):
                            seen.append((now + int(rng.integers(0, observe_latency + 1)), b, p, now))
            queues[a] += e.outbox
            e.outbox.clear()
            while queues[a] and channel.send(a, queues[a][0], now):
                queues[a].pop(0)
        if (all(e.status != RUNNING for e in ex.values()) and not seen and not channel.busy
                and not any(queues.values())):
            break
    return Outcome(times, {a: e.status for a, e in ex.items()}, ex, channel.sent, now,
                   aborted_at)
