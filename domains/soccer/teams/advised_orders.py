"""How an advised player turns the directives that apply to it into its decisions.

:class:`Orders` holds one cycle's directives (``do`` and ``dont``, each action
with the variable bindings that made it apply) and changes the base team's
decisions at three points:

* :meth:`Orders.place` -- where the player stands off the ball (its home, in
  play and at set plays): ``home R`` takes the point of R nearest to the
  formation's home, ``oline R`` puts a defender's line at R's x (never ahead
  of the ball), ``pos R`` the point of R nearest to the home; ``dont home``,
  ``dont oline``, ``dont pos`` move it to the nearest point out of R;
* :meth:`Orders.off_ball` -- what to do without the ball: ``intercept`` goes
  for the ball even when a teammate is nearer (``dont``: leaves it to the
  others), ``tackle {S}`` closes down an opponent of S on the ball and
  tackles at a lower success chance than the base team accepts (``dont``: no
  tackle on them), ``mark {S}`` stands goal-side of the nearest opponent of S,
  ``markl {S}`` / ``markl R`` on the passing line from the ball to it (or to
  R), and under ``pos R`` a player goes for the ball only where it can play
  it inside R;
* :meth:`Orders.on_ball` -- what to do with it: ``pass {S}``/``pass R``,
  ``dribble R``, ``clear R``, ``shoot``, ``hold``, ``bto R {pdcs}``,
  ``bto {S}``.  ``dont`` removes the base team's candidates that match; ``do``
  picks the best-scored candidate that matches any of them, or when none does
  makes one (a pass to the teammate or the spot, a dribble into R, a clearance
  into R, a shot), and keeps the base choice only when nothing can be made.

``htype N`` cannot be followed by a player -- only the coach changes player
types -- and is counted as not followed.  Directives about the opponents
(``do opp``) are not orders to this team and never reach here.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from domains.soccer.clang import ast
from domains.soccer.clang.eval import Bindings, ClangEvalError, Definitions, region_contains, unums
from domains.soccer.clang.state import Position
from domains.soccer.player import skills
from domains.soccer.player.field import HALF_LENGTH
from domains.soccer.player.motion import first_speed
from domains.soccer.player.tactics import best_shot, pass_options
from domains.soccer.player.world import WorldModel
from domains.soccer.teams.advised_regions import nearest_inside, nearest_outside, on_pitch
from domains.soccer.teams.advised_state import ModelState
from domains.soccer.teams.base_decide import Action, choose

if TYPE_CHECKING:
    from domains.soccer.teams.advised import AdviceLog

BALL_ACTIONS = (ast.ActPass, ast.ActDribble, ast.ActClear, ast.ActShoot, ast.ActHold, ast.ActBallTo)
#: the kinds a set-play taker may choose (a touch that is not a kick would be its only one)
SET_PLAY_KINDS = ("pass", "clear", "shoot")
#: ``bto`` move letters and the candidate kinds they allow
MOVES = {"p": "pass", "d": "dribble", "c": "clear", "s": "shoot"}
#: a tackle ordered by ``(tackle {S})`` is tried from this success chance (the base team: 0.75)
ORDERED_TACKLE = 0.5
#: a dribble made for ``(dribble R)`` goes this far per decision (m)
DRIBBLE_STEP = 6.0
#: how far inside a region's edge a player told to go there aims (m)
DEPTH = 2.0
_OWN_GOAL = (-HALF_LENGTH, 0.0)


@dataclass(frozen=True, slots=True)
class Order:
    """One directive action that applies now: ``do`` (``positive``) or ``dont``."""

    positive: bool
    action: ast.Action
    bindings: Bindings


def _toward(a: Position, b: Position, dist: float) -> Position:
    """The point ``dist`` from ``a`` toward ``b`` (``a`` if they coincide)."""
    d = math.hypot(b[0] - a[0], b[1] - a[1])
    if d < 1e-9:
        return a
    return a[0] + (b[0] - a[0]) * dist / d, a[1] + (b[1] - a[1]) * dist / d


class Orders:
    """The directives that apply to one player this cycle (module docstring)."""

    def __init__(self, orders: list[Order], state: ModelState | None, definitions: Definitions,
                 log: AdviceLog | None) -> None:
        self.orders = orders
        self.state = state
        self.definitions = definitions
        self.log = log

    @classmethod
    def none(cls) -> Orders:
        """No directives: every decision stays the base team's."""
        return cls([], None, Definitions(), None)

    def __bool__(self) -> bool:
        return bool(self.orders)

    def of(self, *kinds: type) -> list[Order]:
        """The orders whose action is one of ``kinds``, in rule order."""
        return [o for o in self.orders if isinstance(o.action, kinds)]

    # ---- regions, safely: a region naming a player the model does not know contains nothing ----

    def contains(self, region: ast.Region, p: Position, b: Bindings) -> bool:
        try:
            return region_contains(region, p, self.state, b, self.definitions)  # type: ignore[arg-type]
        except ClangEvalError as exc:
            self._problem(str(exc))
            return False

    def inside(self, region: ast.Region, p: Position, b: Bindings) -> Position | None:
        try:
            q = nearest_inside(region, p, self.state, b, self.definitions)  # type: ignore[arg-type]
        except ClangEvalError as exc:
            self._problem(str(exc))
            return None
        return None if q is None else on_pitch(q)

    def well_inside(self, region: ast.Region, p: Position, b: Bindings) -> Position | None:
        """The point of ``region`` nearest to ``p``, taken :data:`DEPTH` metres further in
        when ``p`` is outside (where that is still inside): a player aiming at the edge
        would stand on either side of it."""
        q = self.inside(region, p, b)
        if q is None or math.dist(p, q) < 1e-6:
            return q
        deeper = on_pitch(_toward(q, (2.0 * q[0] - p[0], 2.0 * q[1] - p[1]), DEPTH))
        return deeper if self.contains(region, deeper, b) else q

    def outside(self, region: ast.Region, p: Position, b: Bindings) -> Position:
        try:
            return nearest_outside(region, p, self.state, b, self.definitions)  # type: ignore[arg-type]
        except ClangEvalError as exc:
            self._problem(str(exc))
            return p

    def _problem(self, text: str) -> None:
        if self.log is not None and self.state is not None:
            self.log.problem(self.state.time, text)

    # ---- where to stand ------------------------------------------------------------------------

    def place(self, wm: WorldModel, home: Position, defender: bool) -> Position:
        """The home position under ``home``, ``oline`` (defenders) and ``pos`` orders."""
        p = home
        p = self._region_order(ast.ActHome, p)
        if defender:
            for o in self.of(ast.ActOffsideLine):
                if o.positive:
                    q = self.inside(o.action.region, p, o.bindings)
                    if q is not None:
                        # hold the line at R's x, but never stand ahead of the ball
                        p = (min(q[0], wm.ball.x), p[1])
                        break
            for o in self.of(ast.ActOffsideLine):
                if not o.positive:
                    p = self.outside(o.action.region, p, o.bindings)
        p = self._region_order(ast.ActPos, p)
        return on_pitch(p)

    def _region_order(self, kind: type, p: Position) -> Position:
        """``p`` moved into the region of the first ``do`` order of ``kind``, then out of the
        region of every ``dont`` one."""
        orders = self.of(kind)
        for o in orders:
            if o.positive:
                q = self.well_inside(o.action.region, p, o.bindings)
                if q is not None:
                    p = q
                    break
        for o in orders:
            if not o.positive:
                p = self.outside(o.action.region, p, o.bindings)
        return p

    # ---- off the ball ------------------------------------------------------------------------------

    def off_ball(self, wm: WorldModel, candidates: list[Action], chosen: Action,
                 home: Position) -> Action:
        """The off-ball action under ``intercept``, ``tackle``, ``mark``, ``markl`` and ``pos``."""
        a = chosen
        b = wm.ball
        home_action = next((c for c in candidates if c.kind == "home"), Action("home", *home))
        for o in self.of(ast.ActIntercept):
            if not o.positive and a.kind in ("intercept", "press"):
                a = home_action
            elif o.positive and a.kind not in ("intercept", "tackle") and wm.ball_age() <= 20:
                _, x, y = skills.intercept_point(wm)
                a = Action("intercept", x, y, score=5.0)
        owner = self.state.ball_owner if self.state is not None else None
        for o in self.of(ast.ActTackle):
            theirs = owner is not None and owner[0] == "opp" and owner[1] in unums(
                o.action.players, o.bindings)
            if o.positive and theirs:
                if skills.tackle_probability(wm) > ORDERED_TACKLE:
                    a = Action("tackle", HALF_LENGTH, 0.0, score=6.0)
                elif a.kind == "home":
                    a = Action("press", b.x, b.y, score=2.0)
            elif not o.positive and a.kind == "tackle" and (theirs or owner is None):
                a = Action("press", b.x, b.y, score=2.0)
        if a.kind in ("home", "press"):
            spot = self._mark_spot(wm, home)
            if spot is not None:
                a = Action("mark", spot[0], spot[1], unum=spot[2])
        return self._within_pos(wm, a, home_action)

    def _within_pos(self, wm: WorldModel, a: Action, home_action: Action) -> Action:
        """Under ``pos R`` go for the ball only where it is played inside R, mark from inside R;
        under ``dont pos R`` mark from outside it."""
        for o in self.of(ast.ActPos):
            region = o.action.region
            if o.positive:
                if a.kind in ("intercept", "press", "tackle"):
                    at = (wm.ball.x, wm.ball.y) if a.kind == "tackle" else (a.x, a.y)
                    if not self.contains(region, at, o.bindings):
                        a = home_action
                elif a.kind == "mark":
                    q = self.well_inside(region, (a.x, a.y), o.bindings)
                    if q is not None:
                        a = Action("mark", q[0], q[1], unum=a.unum)
                break
        for o in self.of(ast.ActPos):
            if not o.positive and a.kind == "mark":
                q = self.outside(o.action.region, (a.x, a.y), o.bindings)
                a = Action("mark", q[0], q[1], unum=a.unum)
        return a

    def _mark_spot(self, wm: WorldModel, home: Position) -> tuple[float, float, int | None] | None:
        """Where the first ``mark``/``markl`` order that can be followed puts the player."""
        assert self.state is not None
        ball = (wm.ball.x, wm.ball.y)
        opponents = self.state.players("opp")
        for o in self.of(ast.ActMark, ast.ActMarkLine):
            if not o.positive:
                continue  # the base team never marks in open play: nothing to undo
            target = o.action.players if isinstance(o.action, ast.ActMark) else o.action.target
            if isinstance(target, ast.UnumSet):
                wanted = unums(target, o.bindings)
                known = [(u, p) for u, p in opponents.items() if u in wanted]
                if not known:
                    continue
                unum, opp = min(known, key=lambda k: math.hypot(k[1][0] - home[0], k[1][1] - home[1]))
                if isinstance(o.action, ast.ActMark):
                    spot = _toward(opp, _OWN_GOAL, 1.5)  # goal-side of the opponent
                else:
                    spot = _toward(opp, ball, min(4.0, 0.5 * math.dist(opp, ball)))
                return spot[0], spot[1], unum
            q = self.inside(target, ball, o.bindings)  # markl R: the line from the ball into R
            if q is not None:
                spot = _toward(q, ball, min(4.0, 0.5 * math.dist(q, ball)))
                return spot[0], spot[1], None
        return None

    # ---- on the ball -----------------------------------------------------------------------------

    def on_ball(self, wm: WorldModel, candidates: list[Action], chosen: Action) -> Action:
        """The action with the ball under the ball directives (module docstring)."""
        orders = self.of(*BALL_ACTIONS)
        if not orders:
            return chosen
        donts = [o for o in orders if not o.positive]
        dos = [o for o in orders if o.positive]
        allowed = [a for a in candidates if not any(self.matches(a, o) for o in donts)]
        if dos:
            matching = [a for a in allowed if any(self.matches(a, o) for o in dos)]
            if not matching:
                made = [m for o in dos for m in self.make(wm, o)]
                matching = [m for m in made if not any(self.matches(m, o) for o in donts)]
                if not wm.mode.play_on:
                    matching = [m for m in matching if m.kind in SET_PLAY_KINDS]
            if matching:
                return choose(matching)
        if not allowed or any(a is chosen for a in allowed):
            return chosen
        return choose(allowed)

    def matches(self, a: Action, o: Order) -> bool:
        """Whether candidate ``a`` is what ball order ``o`` speaks of."""
        act, b = o.action, o.bindings
        at = (a.x, a.y)
        if isinstance(act, ast.ActPass):
            return a.kind == "pass" and self._to(act.target, a, b)
        if isinstance(act, ast.ActBallTo):
            if isinstance(act.target, ast.UnumSet):
                return a.kind == "pass" and self._to(act.target, a, b)
            allowed = {MOVES[m] for m in act.moves or ()}
            return a.kind in allowed and self.contains(act.target, at, b)
        if isinstance(act, ast.ActDribble):
            return a.kind == "dribble" and self.contains(act.region, at, b)
        if isinstance(act, ast.ActClear):
            return a.kind == "clear" and self.contains(act.region, at, b)
        if isinstance(act, ast.ActShoot):
            return a.kind == "shoot"
        return isinstance(act, ast.ActHold) and a.kind == "hold"

    def _to(self, target: ast.Region | ast.UnumSet, a: Action, b: Bindings) -> bool:
        if isinstance(target, ast.UnumSet):
            return a.unum is not None and a.unum in unums(target, b)
        return self.contains(target, (a.x, a.y), b)

    def make(self, wm: WorldModel, o: Order) -> list[Action]:
        """Candidates for ball order ``o`` when the base team offered none that match."""
        act, b = o.action, o.bindings
        ball = (wm.ball.x, wm.ball.y)
        if isinstance(act, ast.ActShoot):
            shot = best_shot(wm)
            return [] if shot is None else [Action("shoot", shot.x, shot.y, speed=3.0,
                                                   score=shot.margin)]
        if isinstance(act, ast.ActHold):
            return [Action("hold", *ball)]
        if isinstance(act, ast.ActPass):
            return self._passes(wm, act.target, b)
        if isinstance(act, ast.ActDribble):
            return self._dribble(wm, act.region, b)
        if isinstance(act, ast.ActClear):
            return self._clear(wm, act.region, b)
        if isinstance(act, ast.ActBallTo):
            if isinstance(act.target, ast.UnumSet):
                return self._passes(wm, act.target, b)
            made: list[Action] = []
            for m in sorted(act.moves or ()):
                if m == "p":
                    made += self._passes(wm, act.target, b)
                elif m == "d":
                    made += self._dribble(wm, act.target, b)
                elif m == "c":
                    made += self._clear(wm, act.target, b)
                elif m == "s":
                    made += self.make(wm, Order(True, ast.ActShoot(), b))
            return made
        return []

    def _passes(self, wm: WorldModel, target: ast.Region | ast.UnumSet, b: Bindings) -> list[Action]:
        """Passes to the teammates of a set (or into a region), whatever their lane margin;
        if the model has no pass there, a kick to the teammate's or the region's spot."""
        ball = (wm.ball.x, wm.ball.y)
        if isinstance(target, ast.UnumSet):
            wanted = unums(target, b)
            options = [p for p in pass_options(wm, 1.0, 50.0) if p.receiver.unum in wanted]
        else:
            options = [p for p in pass_options(wm, 1.0, 50.0) if self.contains(target, (p.x, p.y), b)]
        made = [Action("pass", p.x, p.y, p.receiver.unum, p.speed, score=p.margin) for p in options]
        if made:
            return made
        if isinstance(target, ast.UnumSet):
            assert self.state is not None
            for u, p in self.state.players("our").items():
                if u in wanted and u != wm.unum:
                    d = math.dist(p, ball)
                    made.append(Action("pass", p[0], p[1], u, first_speed(d, 1.0, wm.rules),
                                       score=-d))
            return made
        q = self.inside(target, ball, b)
        if q is None or math.dist(q, ball) < 1.0:
            return []
        return [Action("pass", q[0], q[1], None, first_speed(math.dist(q, ball), 0.8, wm.rules))]

    def _dribble(self, wm: WorldModel, region: ast.Region, b: Bindings) -> list[Action]:
        """A dribble step into ``region``, toward the opponent goal within it."""
        ball = (wm.ball.x, wm.ball.y)
        q = self.inside(region, (ball[0] + DRIBBLE_STEP, ball[1]), b)
        if q is None or math.dist(q, ball) < 1.0:
            return []
        tx, ty = _toward(ball, q, min(DRIBBLE_STEP, math.dist(q, ball)))
        return [Action("dribble", tx, ty, speed=0.9)]

    def _clear(self, wm: WorldModel, region: ast.Region, b: Bindings) -> list[Action]:
        """A full-speed kick to the point of ``region`` nearest to the ball."""
        ball = (wm.ball.x, wm.ball.y)
        q = self.inside(region, ball, b)
        if q is None or math.dist(q, ball) < 1.0:
            return []
        return [Action("clear", q[0], q[1], speed=3.0)]
