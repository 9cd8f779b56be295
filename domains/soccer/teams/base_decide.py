"""The base team's decisions: candidate actions, scored, then chosen.

:func:`on_ball_candidates` lists what the player with the ball could do
(shoot, pass to each free teammate, dribble in a few directions, hold, clear),
:func:`off_ball_candidates` what a player without it could do (intercept,
press, tackle, mark, go home).  Each :class:`Action` carries a score; a
player takes the best one unless its *advice* hook overrides the choice
(:meth:`~domains.soccer.teams.base.BasePlayer.advise`): that is where a team
following CLang rules plugs in, seeing the same candidates with the same
targets.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from domains.soccer.player import skills
from domains.soccer.player.field import HALF_LENGTH, HALF_WIDTH
from domains.soccer.player.geom import RAD
from domains.soccer.player.tactics import best_shot, lane_margin, nearest_opponent, pass_options
from domains.soccer.player.world import WorldModel
from domains.soccer.teams.base_style import BaseStyle

#: the kinds an Action may have
KINDS = ("shoot", "pass", "dribble", "hold", "clear", "intercept", "press", "tackle", "mark",
         "home", "catch")


@dataclass
class Action:
    """A candidate: ``kind`` (one of :data:`KINDS`), a target point, a receiver or marked
    player's unum, the kick speed, and the score it was given."""

    kind: str
    x: float = 0.0
    y: float = 0.0
    unum: int | None = None
    speed: float = 0.0
    score: float = 0.0


_DRIBBLE_ANGLES = (0.0, -30.0, 30.0, -60.0, 60.0)


def on_ball_candidates(wm: WorldModel, style: BaseStyle) -> list[Action]:
    """What the player with the ball may do, scored (higher is better)."""
    b = wm.ball
    out: list[Action] = []
    goal_d = math.hypot(HALF_LENGTH - b.x, b.y)
    opp_d, _ = nearest_opponent(wm, b.x, b.y)
    if goal_d < style.shoot_range:
        shot = best_shot(wm)
        if shot is not None:
            # near the goal even a narrow chance is worth it
            score = 10.0 + 2.0 * min(shot.margin, 3.0) - 0.15 * goal_d
            if shot.margin > -1.0 or goal_d < 12.0:
                out.append(Action("shoot", shot.x, shot.y, speed=3.0, score=score))
    for p in pass_options(wm, style.pass_min, style.pass_max):
        if p.margin < 0.5:
            continue
        length = math.hypot(p.x - b.x, p.y - b.y)
        free, _ = nearest_opponent(wm, p.x, p.y)
        score = (0.12 * (p.x - b.x) + 0.6 * min(p.margin, 4.0) + 0.15 * min(free, 10.0)
                 - 0.04 * abs(length - style.pass_preferred) + (1.5 if p.x > 30.0 else 0.0))
        out.append(Action("pass", p.x, p.y, p.receiver.unum, p.speed, score))
    to_goal = math.atan2(-b.y, HALF_LENGTH - b.x) * RAD
    for off in _DRIBBLE_ANGLES:
        a = to_goal + off
        tx, ty = b.x + 6.0 * math.cos(a / RAD), b.y + 6.0 * math.sin(a / RAD)
        if abs(tx) > HALF_LENGTH - 1.0 or abs(ty) > HALF_WIDTH - 1.0:
            continue
        m = lane_margin(wm, b.x, b.y, tx, ty, 0.9)
        if m < 0.0:
            continue
        score = 0.12 * 6.0 * math.cos(a / RAD) + 0.5 * min(m, 4.0) + 1.0 + style.dribble_bias \
            - 0.02 * abs(off)
        out.append(Action("dribble", tx, ty, speed=0.9, score=score))
    if opp_d < 4.0:
        out.append(Action("hold", b.x, b.y, score=-0.5))
    out.append(clear_candidate(wm))
    return out


def clear_candidate(wm: WorldModel) -> Action:
    """The clearance: a long kick up the pitch where the lane is widest."""
    b = wm.ball
    best = None
    for ty in (-25.0, -12.0, 0.0, 12.0, 25.0):
        tx = min(HALF_LENGTH - 5.0, b.x + 35.0)
        m = lane_margin(wm, b.x, b.y, tx, ty, 3.0)
        if best is None or m > best[0]:
            best = (m, tx, ty)
    assert best is not None
    danger = 2.0 if b.x < -30.0 else 0.0
    return Action("clear", best[1], best[2], speed=3.0, score=-1.0 + danger + 0.3 * min(best[0], 3.0))


def off_ball_candidates(wm: WorldModel, style: BaseStyle, home: tuple[float, float]) -> list[Action]:
    """What a player without the ball may do, scored."""
    out: list[Action] = [Action("home", home[0], home[1], score=0.0)]
    if wm.ball_age() > 20:
        return out
    _, fastest = skills.teammate_reach(wm)
    if fastest == wm.unum:
        _, x, y = skills.intercept_point(wm)
        out.append(Action("intercept", x, y, score=5.0))
        return out
    b = wm.ball
    opp_d, opp = nearest_opponent(wm, b.x, b.y)
    if opp is not None and opp_d < 1.5:
        if skills.tackle_probability(wm) > 0.75:
            out.append(Action("tackle", HALF_LENGTH, 0.0, score=6.0))
        rank = _closeness_rank(wm)
        if rank <= style.pressing:
            out.append(Action("press", b.x, b.y, score=2.0))
    return out


def _closeness_rank(wm: WorldModel) -> int:
    """How many teammates (by the model) are nearer the ball than me."""
    b, me = wm.ball, wm.me
    d = math.hypot(b.x - me.x, b.y - me.y)
    return sum(1 for t in wm.teammates(10) if math.hypot(b.x - t.x, b.y - t.y) < d)


def choose(actions: list[Action]) -> Action:
    """The best-scored action (the first among equals)."""
    best = actions[0]
    for a in actions[1:]:
        if a.score > best.score:
            best = a
    return best

