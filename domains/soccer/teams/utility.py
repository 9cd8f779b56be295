"""``utility``: an advice-following team whose players choose by expected utility.

The base team (and ``advised``, which is base plus CLang) scores each on-ball option with
hand-set rules -- a bonus per metre forward, per cycle of lane margin, per metre of free
space.  A :class:`UtilityPlayer` decides differently: every option is an uncertain move of
the ball, valued as

    U(option) = p * V(where the ball ends) + (1 - p) * L(where it is lost)

with ``p`` the chance the option succeeds (a logistic of its lane margin, in cycles, from
:func:`~domains.soccer.player.tactics.lane_margin`), ``V`` the value of having the ball at
a point (the chance to score from there: a logistic of the distance to the opponent goal,
:func:`ball_value`) and ``L`` the cost of losing it there (the danger to the own goal, a
logistic of the distance to it, :func:`loss_cost`).  A shot is worth ``p_shot`` (a
logistic of the shot's margin, falling with distance).  Its options are its own too: passes
of 3-40 m to teammates' feet and ahead of them, dribbles in eight directions, shots at the
widest point of the goal mouth, hold, a clearance.

It interprets CLang with exactly the advised team's machinery (it *is* an
:class:`~domains.soccer.teams.advised.AdvisedPlayer`: the same rule base, the same
:class:`~domains.soccer.teams.advised_orders.Orders` taking ``do``/``dont`` directives over
its candidates, picking among matching candidates by their score, here the utility).  Off
the ball it plays as the base team does.
"""

from __future__ import annotations

import math
from typing import Any

from domains.soccer.player.field import HALF_LENGTH, HALF_WIDTH
from domains.soccer.player.tactics import best_shot, lane_margin, nearest_opponent, pass_options
from domains.soccer.player.world import WorldModel
from domains.soccer.teams import advised
from domains.soccer.teams.base_decide import Action, clear_candidate

#: pass lengths a utility player considers (m)
PASS_RANGE = (3.0, 40.0)
#: dribble step (m) and directions (degrees off the line to goal)
DRIBBLE_STEP = 5.0
DRIBBLE_ANGLES = (0.0, -25.0, 25.0, -50.0, 50.0, -90.0, 90.0, 180.0)


def _logistic(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-max(-50.0, min(50.0, z))))


def ball_value(x: float, y: float) -> float:
    """The value of having the ball at (x, y): near 1 in front of the opponent goal, near 0
    far from it."""
    return _logistic((22.0 - math.hypot(HALF_LENGTH - x, y)) / 8.0)


def loss_cost(x: float, y: float) -> float:
    """What losing the ball at (x, y) costs (negative): most in front of the own goal."""
    return -0.6 * _logistic((25.0 - math.hypot(HALF_LENGTH + x, y)) / 8.0)


def success(margin: float, scale: float = 1.5) -> float:
    """The chance a kick whose lane margin is ``margin`` cycles gets through."""
    return _logistic(margin / scale)


def utility(p: float, x: float, y: float, lost_at: tuple[float, float]) -> float:
    """Expected utility of moving the ball to (x, y) with chance ``p``."""
    return p * ball_value(x, y) + (1.0 - p) * loss_cost(*lost_at)


def utility_candidates(wm: WorldModel) -> list[Action]:
    """The on-ball options of a utility player, each scored with its expected utility."""
    b = wm.ball
    here = (b.x, b.y)
    out: list[Action] = []
    shot = best_shot(wm)
    if shot is not None:
        d = math.hypot(HALF_LENGTH - b.x, b.y)
        p = success(shot.margin, 1.0) * _logistic((20.0 - d) / 5.0)
        out.append(Action("shoot", shot.x, shot.y, speed=3.0,
                          score=p + (1.0 - p) * loss_cost(HALF_LENGTH, 0.0)))
    for opt in pass_options(wm, *PASS_RANGE):
        out.append(Action("pass", opt.x, opt.y, opt.receiver.unum, opt.speed,
                          utility(success(opt.margin), opt.x, opt.y, (opt.x, opt.y))))
    to_goal = math.atan2(-b.y, HALF_LENGTH - b.x)
    for off in DRIBBLE_ANGLES:
        a = to_goal + math.radians(off)
        tx, ty = b.x + DRIBBLE_STEP * math.cos(a), b.y + DRIBBLE_STEP * math.sin(a)
        if abs(tx) > HALF_LENGTH - 1.0 or abs(ty) > HALF_WIDTH - 1.0:
            continue
        p = success(lane_margin(wm, b.x, b.y, tx, ty, 0.9), 1.0)
        out.append(Action("dribble", tx, ty, speed=0.9, score=utility(p, tx, ty, here)))
    opp_d, _ = nearest_opponent(wm, b.x, b.y)
    p_keep = _logistic((opp_d - 2.0) / 0.7)
    out.append(Action("hold", b.x, b.y, score=0.95 * utility(p_keep, b.x, b.y, here)))
    clear = clear_candidate(wm)
    # a clearance is rarely kept: the ball mostly goes to whoever reaches it first
    clear.score = utility(0.35 * success(lane_margin(wm, b.x, b.y, clear.x, clear.y, 3.0)),
                          clear.x, clear.y, (clear.x, clear.y))
    out.append(clear)
    return out


class UtilityPlayer(advised.AdvisedPlayer):
    """An advised player that chooses its on-ball action by expected utility."""

    def ball_candidates(self, wm: WorldModel) -> list[Action]:
        return utility_candidates(wm)


def team(side: str, name: str, protocol: str = "data", host: str | None = None,
         **style: Any) -> list[dict[str, Any]]:
    """Eleven utility players for ``side`` named ``name`` (options as for ``base``)."""
    entries = advised.team(side, name, protocol=protocol, host=host, **style)
    for e in entries:
        e["type"] = "domains.soccer.teams.utility:UtilityPlayer"
    return entries
