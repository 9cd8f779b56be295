"""``base``: a team that plays real soccer on the player library.

Each player is its own agent (:class:`BasePlayer`) that knows the game only
from its sensations through :class:`~domains.soccer.player.world.WorldModel`:

* **formation play**: off the ball each player goes to its home position for
  the ball's position (:mod:`~domains.soccer.player.formation`, a
  :class:`~domains.soccer.teams.base_style.BaseStyle` parameter), forwards
  staying onside, defenders moved by ``defensive_line``;
* **interception**: only the teammate first to the ball by this player's own
  model goes for it; up to ``pressing`` others close down an opponent on it;
  a tackle when it is likely to succeed;
* **on the ball** (:mod:`~domains.soccer.teams.base_decide`): shoot at the goal
  point the goalie covers least, pass to a free teammate (to the feet or
  ahead), dribble toward goal, hold under pressure, or clear;
* **goalie**: stands between ball and goal, intercepts shots, catches (not
  after a teammate's kick: no back pass), then kicks out;
* **set plays**: kick-off, kick-ins, corners, goal and free kicks: the nearest
  player takes them (the goalie its goal kicks and catches), the rest take
  their homes; at the opponents' set plays everyone keeps 9.15 m from the ball
  in the way ``set_play_defence`` says, and for ``set_play_follow`` cycles after
  their kick (none by default) all but the one first to the ball keep moving that
  way (hold: stand; chase: at the ball; fall_back: toward the own goal; mark: goal
  side of the nearest attacker).

Decisions are candidate :class:`~domains.soccer.teams.base_decide.Action`\\ s;
:meth:`BasePlayer.advise` may replace the chosen one (the hook a team
following CLang advice overrides), and :meth:`BasePlayer.ball_candidates` makes the
on-ball ones (the hook a team that decides otherwise overrides).
"""

from __future__ import annotations

import math
from typing import Any

from domains.soccer.player import kicking, skills
from domains.soccer.player.agent import PlayerAgent
from domains.soccer.player.commands import Commands
from domains.soccer.player.field import HALF_LENGTH, PENALTY_X, SET_PLAY_CLEARANCE
from domains.soccer.player.formation import formation as make_formation
from domains.soccer.player.geom import RAD
from domains.soccer.player.tactics import nearest_opponent, pass_options
from domains.soccer.player.world import WorldModel
from domains.soccer.teams.base_decide import (
    Action,
    choose,
    clear_candidate,
    off_ball_candidates,
    on_ball_candidates,
)
from domains.soccer.teams.base_style import BaseStyle

#: cycles a set-play taker waits at the ball before kicking (teammates settle)
SET_PLAY_WAIT = 6
#: cycles after its set-play kick in which the taker leaves the ball alone (free-kick fault)
NO_SECOND_TOUCH = 12
#: how near their own goal (m) players falling back at a set play stop
FALL_BACK_STOP = 16.5


class BasePlayer(PlayerAgent):
    """One player of the base team (see the module docstring)."""

    Params = BaseStyle

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        self.style = BaseStyle(**params)
        self.formation = make_formation(self.style.formation)
        self.placed_mode = -1
        self.keep_off_until = -1
        self.ready_at = -1
        self.last_action: Action | None = None
        self.in_their_set_play = False
        self.follow_until = -1

    # ---- the hook for advice ----------------------------------------------------------------------

    def advise(self, wm: WorldModel, candidates: list[Action], chosen: Action) -> Action:
        """The action to execute given the scored ``candidates`` and the ``chosen`` best;
        the base team keeps its choice.  A rule layer overrides this."""
        return chosen

    def ball_candidates(self, wm: WorldModel) -> list[Action]:
        """The scored options of the player with the ball (the base team's rules); a team
        with another decision structure overrides this."""
        return on_ball_candidates(wm, self.style)

    # ---- each cycle ------------------------------------------------------------------------------------

    def play(self, wm: WorldModel, cmds: Commands) -> None:
        mode = wm.mode
        if mode.kind == "time_over":
            return
        if mode.before_kick_off:
            self._kick_off_place(wm, cmds)
        elif mode.their_set_play:
            self.in_their_set_play = True
            self._defend_set_play(wm, cmds)
        elif mode.our_set_play and not mode.stopped:
            self._take_set_play(wm, cmds)
        elif mode.stopped:
            self._go(wm, cmds, self._home(wm))
        elif wm.ball_age() > 6 and wm.ball.lost:
            self._search(wm, cmds)
        elif wm.goalie:
            self._goalie(wm, cmds)
        else:
            if self.in_their_set_play and mode.play_on:
                self.follow_until = wm.step + self.style.set_play_follow
            self._play_on(wm, cmds)
        if not mode.their_set_play:
            self.in_their_set_play = False
        skills.view_for_ball(wm, cmds)
        skills.face_ball_or_scan(wm, cmds)

    # ---- positions --------------------------------------------------------------------------------------

    def _home(self, wm: WorldModel) -> tuple[float, float]:
        b = wm.ball
        bx, by = (b.x, b.y) if wm.ball.seen_at >= 0 else (0.0, 0.0)
        x, y = self.formation.home(wm.unum, bx, by)
        role = self.formation.role(wm.unum)
        if role.line == "defender":
            # a deep line stops at the role's deepest x: never behind the own goal line
            x = max(x + self.style.defensive_line, min(x, role.x_range[0]))
        elif role.line == "forward" or role.line == "midfielder":
            x = min(x, self._offside_line(wm) - self.style.offside_margin)
        return x, y

    def _offside_line(self, wm: WorldModel) -> float:
        """max(ball x, the second-last opponent's x), as far as the model knows."""
        xs = sorted((o.x for o in wm.opponents(30)), reverse=True)
        second = xs[1] if len(xs) > 1 else 0.0
        return max(wm.ball.x, second, 0.0)

    def _go(self, wm: WorldModel, cmds: Commands, target: tuple[float, float], power: float = 100.0
            ) -> None:
        me = wm.me
        d = math.hypot(target[0] - me.x, target[1] - me.y)
        # walk when nearly there or when the ball is far: stamina for later
        if d < 5.0 and wm.ball_age() < 10 and math.hypot(wm.ball.x - me.x, wm.ball.y - me.y) > 30.0:
            power = min(power, 60.0)
        if not skills.go_to(wm, cmds, target[0], target[1], tolerance=1.0, power=power):
            if wm.ball.seen_at >= 0:
                me_to_ball = math.atan2(wm.ball.y - me.y, wm.ball.x - me.x) * RAD
                if abs(((me_to_ball - me.body) + 180.0) % 360.0 - 180.0) > 20.0:
                    skills.turn_to(wm, cmds, me_to_ball)

    def _search(self, wm: WorldModel, cmds: Commands) -> None:
        cmds.turn(60.0)

    # ---- kick-off and their set plays ---------------------------------------------------------------------

    def _kick_off_place(self, wm: WorldModel, cmds: Commands) -> None:
        ours = (wm.mode.kind == "goal" and not wm.mode.ours) or (
            wm.mode.kind == "before_kick_off" and self._we_kick_off(wm))
        x, y = self.formation.kick_off(wm.unum, ours)
        me = wm.me
        if math.hypot(me.x - x, me.y - y) > 0.7:
            cmds.move(x, y)
        elif wm.ball.seen_at >= 0:
            skills.turn_to_point(wm, cmds, 0.0, 0.0)

    def _we_kick_off(self, wm: WorldModel) -> bool:
        # left kicks off the first half (time 0), right the second
        first_half = wm.time < wm.rules.half_time * 1000 // wm.rules.simulator_step
        return (wm.side == "l") == first_half

    def _defend_set_play(self, wm: WorldModel, cmds: Commands) -> None:
        b = wm.ball
        if wm.goalie:
            target = skills.goalie_spot(wm)
        else:
            target = self._set_play_spot(wm)
        # keep out of the 9.15 m circle around the ball
        dx, dy = target[0] - b.x, target[1] - b.y
        d = math.hypot(dx, dy)
        r = SET_PLAY_CLEARANCE + 1.0
        if d < r and not wm.goalie:
            if d < 1e-6:
                dx, dy, d = -1.0, 0.0, 1.0
            target = (b.x + dx * r / d, b.y + dy * r / d)
        self._go(wm, cmds, target)

    def _set_play_spot(self, wm: WorldModel) -> tuple[float, float]:
        b = wm.ball
        home = self._home(wm)
        how = self.style.set_play_defence
        if how == "fall_back":
            return max(home[0] - 8.0, -HALF_LENGTH + 2.0), home[1]
        if how == "chase":
            # the nearest two stand on the ball's way to our goal
            if _rank_near(wm, b.x, b.y) < 2:
                gx, gy = -HALF_LENGTH, 0.0
                d = math.hypot(gx - b.x, gy - b.y) or 1.0
                k = (SET_PLAY_CLEARANCE + 1.0) / d
                return b.x + (gx - b.x) * k, b.y + (gy - b.y) * k
            return home
        if how == "mark":
            role = self.formation.role(wm.unum).line
            if role in ("defender", "midfielder"):
                target = _mark_target(wm, home)
                if target is not None:
                    return target
        return home

    def _follow_set_play(self, wm: WorldModel, cmds: Commands) -> None:
        """Just after their set-play kick: the movement ``set_play_defence`` names, as the
        set-play models of the coach (study S3) describe it."""
        how, me, b = self.style.set_play_defence, wm.me, wm.ball
        target: tuple[float, float] | None = None
        if how == "chase":
            target = (b.x, b.y)
        elif how == "fall_back":
            gx, d = -HALF_LENGTH, math.hypot(-HALF_LENGTH - me.x, me.y)
            if d > FALL_BACK_STOP:
                target = (gx + (me.x - gx) * FALL_BACK_STOP / d, me.y * FALL_BACK_STOP / d)
        elif how == "mark":
            target = _mark_target(wm, (me.x, me.y), within=30.0)
        if target is None:  # hold, or nothing to do: stand, facing the ball
            if wm.ball.seen_at >= 0:
                skills.turn_to_point(wm, cmds, b.x, b.y)
            return
        self._go(wm, cmds, target)

    # ---- our set plays ------------------------------------------------------------------------------------

    def _taker(self, wm: WorldModel) -> bool:
        """Whether I take this set play: the goalie its goal kicks and free kicks in the own
        penalty area; else the teammate nearest to the ball (by my model), lower unum first."""
        b = wm.ball
        kind = wm.mode.kind
        in_box = b.x < -PENALTY_X and abs(b.y) < 20.16
        if kind == "goal_kick" or (kind == "free_kick" and in_box):
            return wm.goalie
        if wm.goalie:
            return False
        return _rank_near(wm, b.x, b.y, exclude_goalie=True) == 0

    def _take_set_play(self, wm: WorldModel, cmds: Commands) -> None:
        if not self._taker(wm):
            self._go(wm, cmds, self._home(wm))
            return
        b, me = wm.ball, wm.me
        if not wm.kickable():
            if wm.ball_age() > 3:
                skills.turn_to_point(wm, cmds, b.x, b.y)
                return
            skills.go_to(wm, cmds, b.x, b.y, tolerance=0.5 * me.ptype.kickable_area, save_stamina=False)
            self.ready_at = -1
            return
        if self.ready_at < 0:
            self.ready_at = wm.step
        waited = wm.step - max(self.ready_at, wm.mode.since)
        if waited < SET_PLAY_WAIT and wm.step - wm.mode.since < 60:
            skills.turn_to_point(wm, cmds, HALF_LENGTH, 0.0)
            return
        # the best pass forward with a clear lane, else the clearance (scored below every pass)
        candidates = [Action("pass", p.x, p.y, p.receiver.unum, p.speed, p.x + 2.0 * min(p.margin, 4.0))
                      for p in pass_options(wm, 5.0, 40.0) if p.margin > 0.5]
        clear = clear_candidate(wm)
        if candidates:
            clear.score = -math.inf
        candidates.append(clear)
        a = self.advise(wm, candidates, choose(candidates))
        if a.kind in ("pass", "clear", "shoot"):
            kicking.kick_at(wm, cmds, math.atan2(a.y - b.y, a.x - b.x) * RAD, a.speed)
        else:
            self.execute(wm, cmds, a)
        if cmds.kind == "kick":
            self.keep_off_until = wm.step + NO_SECOND_TOUCH
            self.ready_at = -1

    # ---- play on ------------------------------------------------------------------------------------------

    def _play_on(self, wm: WorldModel, cmds: Commands) -> None:
        if wm.step < self.follow_until and not wm.kickable() and \
                skills.teammate_reach(wm)[1] != wm.unum:
            self._follow_set_play(wm, cmds)
            return
        if wm.kickable() and wm.step >= self.keep_off_until:
            candidates = self.ball_candidates(wm)
        else:
            candidates = off_ball_candidates(wm, self.style, self._home(wm))
            if wm.step < self.keep_off_until:
                candidates = [a for a in candidates if a.kind not in ("intercept", "press", "tackle")]
        chosen = self.advise(wm, candidates, choose(candidates))
        self.last_action = chosen
        self.execute(wm, cmds, chosen)

    def execute(self, wm: WorldModel, cmds: Commands, a: Action) -> None:
        """Turn the chosen action into this cycle's command."""
        b = wm.ball
        kind = a.kind
        if kind in ("shoot", "pass", "clear"):
            if kicking.kick_at(wm, cmds, math.atan2(a.y - b.y, a.x - b.x) * RAD, a.speed) < 0:
                skills.intercept(wm, cmds)
        elif kind == "dribble":
            if not kicking.dribble(wm, cmds, math.atan2(a.y - b.y, a.x - b.x) * RAD, a.speed):
                skills.intercept(wm, cmds)
        elif kind == "hold":
            _, opp = nearest_opponent(wm, b.x, b.y)
            kicking.hold(wm, cmds, opp.pos if opp is not None else None)
        elif kind == "tackle":
            skills.tackle(wm, cmds, (a.x, a.y))
        elif kind in ("intercept", "press"):
            skills.intercept(wm, cmds)
        elif kind == "catch":
            skills.catch(wm, cmds)
        else:  # home, mark
            self._go(wm, cmds, (a.x, a.y))

    # ---- the goalie --------------------------------------------------------------------------------------

    def _goalie(self, wm: WorldModel, cmds: Commands) -> None:
        b = wm.ball
        if skills.can_catch(wm) and wm.last_kicker_ours is not True:
            self.execute(wm, cmds, Action("catch", b.x, b.y, score=10.0))
            return
        if wm.kickable():
            candidates = [a for a in self.ball_candidates(wm) if a.kind in ("pass", "clear")]
            self.execute(wm, cmds, self.advise(wm, candidates, choose(candidates)))
            return
        cycles, x, y = skills.intercept_point(wm)
        _, fastest = skills.teammate_reach(wm)
        danger = x < -PENALTY_X + 1.0 and abs(y) < 19.0
        if danger and (fastest == wm.unum or cycles < 4):
            skills.intercept(wm, cmds)
            return
        gx, gy = skills.goalie_spot(wm)
        if not skills.go_to(wm, cmds, gx, gy, tolerance=0.6):
            skills.turn_to_point(wm, cmds, b.x, b.y)


def _rank_near(wm: WorldModel, x: float, y: float, exclude_goalie: bool = False) -> int:
    """How many teammates (by the model, seen recently) are nearer (x, y) than me."""
    me = wm.me
    d = math.hypot(x - me.x, y - me.y)
    n = 0
    for t in wm.teammates(15):
        if exclude_goalie and t.goalie:
            continue
        e = math.hypot(x - t.x, y - t.y)
        if e < d - 0.3 or (abs(e - d) <= 0.3 and t.unum is not None and t.unum < wm.unum):
            n += 1
    return n


def _mark_target(wm: WorldModel, home: tuple[float, float], within: float = 15.0
                 ) -> tuple[float, float] | None:
    """A spot goal-side of the opponent nearest to my home (within ``within`` m of it).

    Only players seen as opponents count: a player seen too near to show his team (a
    teammate beside me, often) is no one to mark."""
    best, who = within, None
    for o in wm.opponents(20):
        if o.ours is None:
            continue
        d = math.hypot(o.x - home[0], o.y - home[1])
        if d < best:
            best, who = d, o
    if who is None:
        return None
    gx, gy = -HALF_LENGTH, 0.0
    d = math.hypot(gx - who.x, gy - who.y) or 1.0
    return who.x + (gx - who.x) * 1.5 / d, who.y + (gy - who.y) * 1.5 / d


def team(side: str, name: str, protocol: str = "data", host: str | None = None,
         **style: Any) -> list[dict[str, Any]]:
    """Eleven base players (unum 1 the goalie) for ``side`` named ``name``; ``style`` are
    :class:`~domains.soccer.teams.base_style.BaseStyle` values, ``host`` e.g. "subprocess"."""
    BaseStyle(team=name, protocol=protocol, **style)  # fail early, in one line
    out = []
    for unum in range(1, 12):
        entry: dict[str, Any] = {
            "name": f"{side}{unum}", "type": "domains.soccer.teams.base:BasePlayer",
            "role": "goalie" if unum == 1 else "player",
            "params": {"team": name, "protocol": protocol, **style}}
        if host is not None:
            entry["host"] = host
        out.append(entry)
    return out
