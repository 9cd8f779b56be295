"""The server's motion model, for predictions: ball paths, kick speeds, reach times.

A free ball moves ``pos += vel; vel *= ball_decay`` each cycle; a player
dashing at full power from standing covers :attr:`PlayerType.run_table`.
:func:`reach_cycles` is the estimate every interception decision uses: turn
first if the target is off the body direction, then run.
"""

from __future__ import annotations

import math

from domains.soccer.player.geom import RAD, norm_deg
from domains.soccer.player.params import PlayerType, Rules


def ball_path(x: float, y: float, vx: float, vy: float, decay: float, cycles: int
              ) -> list[tuple[float, float]]:
    """Ball positions after 0, 1, ..., ``cycles`` cycles rolling freely."""
    out = [(x, y)]
    for _ in range(cycles):
        x += vx
        y += vy
        vx *= decay
        vy *= decay
        out.append((x, y))
    return out


def travel_cycles(speed: float, distance: float, decay: float) -> float:
    """Cycles a ball starting at ``speed`` needs to roll ``distance`` (inf if it stops short)."""
    if distance <= 0.0:
        return 0.0
    left = 1.0 - distance * (1.0 - decay) / max(speed, 1e-9)
    if left <= 0.0:
        return math.inf
    return math.log(left) / math.log(decay)


def first_speed(distance: float, end_speed: float, rules: Rules) -> float:
    """The speed a ball needs to arrive ``distance`` away still moving at ``end_speed``
    (``distance = (v0 - v_end) / (1 - decay)``), capped at ``ball_speed_max``."""
    return min(end_speed + distance * (1.0 - rules.ball_decay), rules.ball_speed_max)


def reach_cycles(ptype: PlayerType, px: float, py: float, body: float | None, tx: float, ty: float,
                 margin: float | None = None) -> int:
    """Cycles for a player of ``ptype`` at (px, py) facing ``body`` (None: unknown) to come
    within ``margin`` (default its kickable area) of (tx, ty): a turn when the target is
    more than a few degrees off, then full-power dashes."""
    d = math.hypot(tx - px, ty - py) - (ptype.kickable_area if margin is None else margin)
    if d <= 0.0:
        return 0
    turn = 1
    if body is not None:
        off = abs(norm_deg(math.atan2(ty - py, tx - px) * RAD - body))
        turn = 0 if off < 12.0 or (d < 1.5 and off < 45.0) else 1 if off < 120.0 else 2
    return turn + ptype.dash_cycles(d)


def dash_power_for(distance: float, forward_speed: float, ptype: PlayerType, effort: float,
                   rules: Rules) -> float:
    """The dash power that brings the player ``distance`` further next cycle, given its
    speed along the body now (the server adds the dash's acceleration to the velocity)."""
    need = distance - forward_speed
    if need <= 0.0:
        return 0.0
    return min(rules.max_power, need / (ptype.dash_power_rate * max(effort, 1e-3)))
