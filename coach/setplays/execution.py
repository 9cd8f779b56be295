"""One player's part in a set-play plan, cycle by cycle, on its own world model.

:class:`PlanRun` wraps a :class:`coach.mastn.PlanExecutor` for the player's
agent name (``p<unum>``) and turns the plan into commands.  Each cycle
(:meth:`PlanRun.step`):

1. **it learns** what teammates did: the set-play kick (``kick1``) from the
   referee's ``play_on`` -- the kick is what ends the set play, so the mode
   change *is* seeing the ball kicked, one cycle late -- and every other point
   from its owner's notice, a player ``say`` (:func:`coach.mastn.execute.notice`,
   at most 10 characters); an abort from an abort message;
2. **it checks the windows** (:meth:`~coach.mastn.PlanExecutor.tick`); a plan
   that is off is said (abort message) and the player returns to its base
   behaviour at once;
3. **it acts** on its own points: a *kick* when the point is ready and the ball
   at its feet (the ball is held until the window opens; after a reception it
   may be the same cycle, a first-time pass or shot); a *go* ``go_margin``
   cycles before its window closes (or once it may, when the ball already
   comes near); a *receive* the cycle the ball is at its feet inside the
   window (the ball is held if it comes early); between points it runs to a
   spot beside its waypoint, off the pass's line, and goes for the ball once it
   is near and will not roll through its kickable area by itself.

Messages to say are queued: one ``say`` per cycle, each said ``repeat``
times, since a listener hears one teammate a cycle and two speakers in the
same cycle lose one message; the executors' ``latency`` must cover that.
Where a listener hears a teammate only every other cycle (``in_a_row``, from
the server's ``hear_*`` parameters) each message's repeats follow it at once.
After its own last point the player plays its base behaviour again but keeps
the executor running, so it still learns the rest (and reports it).
"""

from __future__ import annotations

import math
from typing import Any

from coach.mastn import ABORTED, DONE, RUNNING, PlanExecutor
from coach.setplays.plan import KICK1, SetPlayPlan
from coach.stn import DispatchError
from domains.soccer.player import kicking, skills
from domains.soccer.player.commands import Commands
from domains.soccer.player.geom import RAD
from domains.soccer.player.world import WorldModel

#: how near (m) the ball must be before a receiver at its waypoint goes for it
INTERCEPT_NEAR = 6.0
#: how far (m) beside the pass's line a receiver waits
SIDE_STEP = 0.7


def agent_name(unum: int) -> str:
    """A player's agent name in plans."""
    return f"p{unum}"


class PlanRun:
    """Player ``unum``'s execution of ``plan``, started at step ``start`` (module docstring).

    ``hold_back``: cycles this player waits, past the moment it would start, before
    each of its runs -- a receiver held back, to see a plan missed (0: none);
    ``in_a_row``: say each message's repeats right after it (listeners that hear a
    teammate only every other cycle; see :meth:`_say`).
    """

    def __init__(self, plan: SetPlayPlan, unum: int, start: int, latency: int = 3,
                 go_margin: int = 8, repeat: int = 2, hold_back: int = 0,
                 in_a_row: bool = False) -> None:
        self.plan = plan
        self.me = agent_name(unum)
        m = plan.mastn
        self.executor = PlanExecutor(m, self.me, start, latency)
        self.own = sorted(m.points_of(self.me))
        self.start = start
        self.go_margin, self.repeat, self.hold_back = go_margin, repeat, hold_back
        self.in_a_row = in_a_row
        self.outbox: list[str] = []  #: messages not yet said
        self._again: list[str] = []  #: messages said, to be said again
        self.executed: dict[str, int] = {}  #: own point name -> step it ran
        self.learned: dict[str, tuple[int, int]] = {}  #: point name -> (its time, step learned)
        self.aborted_at: int | None = None
        self._due_go: dict[int, int] = {}
        self._spots: dict[tuple[float, float], tuple[float, float]] = {}

    @property
    def status(self) -> str:
        return self.executor.status

    @property
    def acting(self) -> bool:
        """Whether the plan still decides this player's commands."""
        ex = self.executor
        return ex.status == RUNNING and any(not self._ran(p) for p in self.own)

    def _ran(self, p: int) -> bool:
        return not math.isnan(self.executor.time_of(p))

    # ---- learning --------------------------------------------------------------------------

    def learn(self, wm: WorldModel) -> None:
        """Take this cycle's news: the referee's play_on, teammates' notices and aborts."""
        ex = self.executor
        for m in wm.heard:
            if m.get("sender") == "our" and m.get("message"):
                before = ex.status
                ex.receive(str(m["message"]))
                self._note_learned(wm)
                if before == RUNNING and ex.status == ABORTED and self.aborted_at is None:
                    self.aborted_at = wm.step
        if (KICK1 not in self.own and not self._ran(KICK1) and wm.mode.play_on
                and wm.mode.since > self.start):
            ex.observe(KICK1, wm.mode.since)  # the kick that ended the set play
            self._note_learned(wm)

    def _note_learned(self, wm: WorldModel) -> None:
        names = self.plan.mastn.stn.points
        for p in self.executor.view.points:
            t = self.executor.time_of(p)
            if not math.isnan(t) and p not in self.own and names[p] not in self.learned:
                self.learned[names[p]] = (int(t), wm.step)

    # ---- acting ----------------------------------------------------------------------------

    def step(self, wm: WorldModel, cmds: Commands) -> bool:
        """One cycle: learn, check the windows, act.  ``True`` if the plan chose the body
        command; ``False`` if the player should play its base behaviour."""
        now = wm.step
        self.learn(wm)
        ex = self.executor
        status = ex.tick(now)
        self._flush(ex)
        if status != RUNNING:
            if status == ABORTED and self.aborted_at is None:
                self.aborted_at = now
            self._say(cmds)
            return False
        acted = False
        for p in self.own:
            if self._ran(p):
                continue
            acted = self._act(wm, cmds, p, now)
            break  # own points run in order: the first not run decides
        self._flush(ex)
        self._say(cmds)
        return acted  # the plan chose this cycle's body command (perhaps its last point)

    def _act(self, wm: WorldModel, cmds: Commands, p: int, now: int) -> bool:
        action = self.plan.action(p)
        ex = self.executor
        ready = p in ex.ready(now)
        if action.kind == "start":
            return False
        if action.kind == "go":
            k = ex.view.local(p)
            lo, hi = ex.dispatcher.lo[k], ex.dispatcher.hi[k]
            due = self._due_go.setdefault(p, 0)
            coming = self._fed(p) and self._ball_near(wm)
            if ready and (now >= max(lo, hi - self.go_margin) or coming):
                if due == 0:
                    self._due_go[p] = due = now + self.hold_back
                if now >= due:
                    self._execute(p, now)
                    return self._run_to(wm, cmds, self._spot(wm, p), catch=False)
            return self._wait(wm, cmds)
        if action.kind == "receive":
            if wm.kickable():
                if ready:
                    self._execute(p, now)
                    nxt = self._next(p)
                    if nxt is not None and self.plan.action(nxt).kind == "kick":
                        return self._act(wm, cmds, nxt, now)  # first time, if it may
                    return True
                return kicking.hold(wm, cmds) or True
            return self._run_to(wm, cmds, self._spot(wm, p), catch=self._fed(p))
        # a kick: at the ball and inside the window
        if not wm.kickable():
            if p == KICK1:  # the taker goes to the ball and waits there
                b = wm.ball
                if not skills.go_to(wm, cmds, b.x, b.y, tolerance=0.5 * wm.me.ptype.kickable_area,
                                    save_stamina=False):
                    skills.turn_to_point(wm, cmds, action.x, action.y)
                return True
            return skills.intercept(wm, cmds)
        if not ready:
            if p == KICK1:
                skills.turn_to_point(wm, cmds, action.x, action.y)
                return True
            return kicking.hold(wm, cmds) or True
        b = wm.ball
        left = kicking.kick_at(wm, cmds, math.atan2(action.y - b.y, action.x - b.x) * RAD,
                               action.speed)
        if left == 0:
            self._execute(p, now)
        return True

    def _wait(self, wm: WorldModel, cmds: Commands) -> bool:
        """Stand, facing the ball."""
        if wm.ball.seen_at >= 0:
            skills.turn_to_point(wm, cmds, wm.ball.x, wm.ball.y)
        return True

    @staticmethod
    def _ball_near(wm: WorldModel) -> bool:
        b, me = wm.ball, wm.me
        return math.hypot(b.x - me.x, b.y - me.y) < INTERCEPT_NEAR and wm.ball_age() < 3

    def _run_to(self, wm: WorldModel, cmds: Commands, target: tuple[float, float],
                catch: bool) -> bool:
        """Run to ``target`` and face the ball there; with ``catch`` (the ball is on its way
        to me), go for the ball once it comes near."""
        if catch and self._ball_near(wm):
            if self._coming_to_me(wm):
                return self._wait(wm, cmds)  # running into it would knock it away
            return skills.intercept(wm, cmds) or True
        if not skills.go_to(wm, cmds, target[0], target[1], tolerance=0.7, save_stamina=False):
            return self._wait(wm, cmds)
        return True

    @staticmethod
    def _coming_to_me(wm: WorldModel) -> bool:
        """Whether the ball, rolling on, passes through my kickable area where I stand."""
        me = wm.me
        reach = 0.8 * me.ptype.kickable_area
        return any(math.hypot(x - me.x, y - me.y) < reach for x, y in wm.ball_path(12)[1:])

    def _spot(self, wm: WorldModel, p: int) -> tuple[float, float]:
        """Where to wait for the ball for point ``p``: beside the waypoint, off the pass's line
        (SIDE_STEP metres), so the ball rolls through the kickable area, not into the body."""
        key = self._target_of(p)
        if key not in self._spots:
            b = wm.ball
            dx, dy = key[0] - b.x, key[1] - b.y
            d = math.hypot(dx, dy)
            if d < 1.0:
                self._spots[key] = key
            else:
                side = 1.0  # to the left of the ball's way
                self._spots[key] = (key[0] - side * SIDE_STEP * dy / d,
                                    key[1] + side * SIDE_STEP * dx / d)
        return self._spots[key]

    def _target_of(self, p: int) -> tuple[float, float]:
        """Where the player should be for point ``p``: its latest go point's waypoint."""
        go = [q for q in self.own if q <= p and self.plan.action(q).kind == "go"]
        a = self.plan.action(go[-1]) if go else self.plan.action(p)
        return a.x, a.y

    def _fed(self, p: int) -> bool:
        """Whether the teammate's kick that feeds my point ``p`` is known to have run."""
        m = self.plan.mastn
        later = [q for q in self.own if q >= p and self.plan.action(q).kind == "receive"]
        if not later:
            return False
        kicks = [q for q in range(later[0]) if m.owners[q] != self.me
                 and self.plan.action(q).kind == "kick"]
        return bool(kicks) and self._ran(kicks[-1])

    def _next(self, p: int) -> int | None:
        later = [q for q in self.own if q > p]
        return later[0] if later else None

    def _execute(self, p: int, now: int) -> None:
        try:
            self.outbox += self.executor.execute(p, now)
        except DispatchError:
            return  # not ready after all: the windows say what happens next
        self.executed[self.plan.mastn.stn.points[p]] = now

    def _flush(self, ex: PlanExecutor) -> None:
        if ex.outbox:
            self.outbox += ex.outbox
            ex.outbox.clear()

    @property
    def has_news(self) -> bool:
        """Whether something is still to be said."""
        return bool(self.outbox or self._again)

    def _say(self, cmds: Commands) -> None:
        """Say the next message: with ``in_a_row``, each ``repeat`` cycles in a row, the
        oldest first; else the oldest new one, or a repeat when there is no news.

        In a row when listeners hear a teammate only every other cycle (``hear_decay``
        2): they then hear one of the two, where with A, B, A', B' they could hear A and
        A' and never B.  Where they hear every cycle, new news goes first: it is heard
        a cycle sooner, and the executors' windows are planned with a news latency."""
        if self.in_a_row and self._again:
            text = self._again.pop(0)
        elif self.outbox:
            text = self.outbox.pop(0)
            self._again += [text] * (self.repeat - 1)  # in a row: _again was empty
        elif self._again:
            text = self._again.pop(0)
        else:
            return
        cmds.say_text(text)

    # ---- reporting -------------------------------------------------------------------------

    def violations(self) -> int:
        """How many of the plan's constraints the times this player knows break."""
        ex = self.executor
        out = 0
        for c in self.plan.mastn.stn.constraints:
            ti, tj = ex.time_of(c.i), ex.time_of(c.j)
            if not (math.isnan(ti) or math.isnan(tj)) and not c.lo - 1e-9 <= tj - ti <= c.hi + 1e-9:
                out += 1
        return out

    def summary(self) -> dict[str, Any]:
        """What happened, for the player's metrics."""
        ex = self.executor
        out: dict[str, Any] = {"plan": self.plan.mastn.plan_id, "start": self.start,
                               "status": ex.status, "executed": dict(self.executed),
                               "learned": {k: list(v) for k, v in self.learned.items()},
                               "violations": self.violations()}
        if ex.abort is not None:
            out["abort"] = {"point": self.plan.mastn.stn.points[ex.abort.point],
                            "by": ex.abort.agent or "heard", "reason": ex.abort.reason,
                            "at": self.aborted_at}
        return out


__all__ = ["ABORTED", "DONE", "RUNNING", "PlanRun", "agent_name"]
