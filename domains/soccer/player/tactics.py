"""Judging kicks before making them: is a pass lane or a shot free of opponents?

:func:`lane_margin` is the test both use: for each opponent the model knows,
the cycles it needs to reach the ball's path at its nearest point minus the
cycles the ball needs to get there; the smallest over the opponents is the
lane's margin (positive: the ball gets there first).  :func:`best_shot` tries
points across the goal mouth, :func:`pass_options` teammates' feet and the
space ahead of them; both return candidates with their margins so a decision
layer can weigh them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from domains.soccer.player.field import GOAL_HALF_WIDTH, HALF_LENGTH, HALF_WIDTH
from domains.soccer.player.motion import first_speed, reach_cycles, travel_cycles
from domains.soccer.player.world import Track, WorldModel


def lane_margin(wm: WorldModel, sx: float, sy: float, tx: float, ty: float, speed: float,
                goalie_reach: float = 1.3, max_age: int = 15) -> float:
    """Smallest (opponent cycles - ball cycles) over the opponents for a ball kicked from
    (sx, sy) toward (tx, ty) at ``speed``; large when nobody is near the lane."""
    length = math.hypot(tx - sx, ty - sy)
    if length < 1e-6:
        return 99.0
    ux, uy = (tx - sx) / length, (ty - sy) / length
    decay = wm.rules.ball_decay
    t0 = wm.types[0]
    worst = 99.0
    step = wm.step
    for o in wm.opponents(max_age):
        rx, ry = o.x - sx, o.y - sy
        s = rx * ux + ry * uy
        if s < 0.0:
            s = 0.0
        elif s > length:
            s = length
        h = abs(rx * uy - ry * ux) if 0.0 < s < length else math.hypot(rx - s * ux, ry - s * uy)
        if h > 25.0:
            continue
        px, py = sx + s * ux, sy + s * uy
        reach = goalie_reach if o.goalie else t0.kickable_area
        opp = reach_cycles(t0, o.x, o.y, None, px, py, reach) - 0.5 * (step - o.seen_at)
        ball = travel_cycles(speed, s, decay)
        if ball == math.inf:
            ball = 60.0
        m = opp - ball
        if m < worst:
            worst = m
    return worst


@dataclass
class Shot:
    """A shot at (x, y) on the goal line with its lane margin."""

    x: float
    y: float
    speed: float
    margin: float


def best_shot(wm: WorldModel, speed: float = 3.0, points: int = 7) -> Shot | None:
    """The goal-mouth point with the widest margin, shot from the ball at ``speed``."""
    b = wm.ball
    best = None
    edge = GOAL_HALF_WIDTH - 0.8
    for k in range(points):
        y = -edge + 2.0 * edge * k / (points - 1)
        m = lane_margin(wm, b.x, b.y, HALF_LENGTH + 0.5, y, speed)
        if best is None or m > best.margin:
            best = Shot(HALF_LENGTH + 0.5, y, speed, m)
    return best


@dataclass
class PassOption:
    """A pass to ``receiver`` at (x, y): the kick speed, the ball's cycles to get there and
    the lane margin."""

    receiver: Track
    x: float
    y: float
    speed: float
    cycles: float
    margin: float


def pass_options(wm: WorldModel, min_length: float = 4.0, max_length: float = 35.0,
                 lead: float = 4.0, max_age: int = 10) -> list[PassOption]:
    """Passes to the teammates seen within ``max_age`` steps: to their feet and ``lead``
    metres ahead of them (toward the opponent goal), with margins."""
    b = wm.ball
    out = []
    decay = wm.rules.ball_decay
    for t in wm.teammates(max_age):
        if t.unum == wm.unum:
            continue
        pt = wm.type_of_teammate(t.unum)
        for dx in (0.0, lead):
            x, y = t.x + dx, t.y
            if abs(x) > HALF_LENGTH - 2.0 or abs(y) > HALF_WIDTH - 2.0:
                continue
            d = math.hypot(x - b.x, y - b.y)
            if not min_length <= d <= max_length:
                continue
            speed = first_speed(d, 1.2 if d > 20.0 else 0.8, wm.rules)
            cycles = travel_cycles(speed, d, decay)
            if dx and reach_cycles(pt, t.x, t.y, None, x, y) > cycles + 1.0:
                continue
            m = lane_margin(wm, b.x, b.y, x, y, speed)
            out.append(PassOption(t, x, y, speed, cycles, m))
    return out


def nearest_opponent(wm: WorldModel, x: float, y: float, max_age: int = 15
                     ) -> tuple[float, Track | None]:
    """(distance, track) of the opponent nearest to (x, y) (inf, None if none known)."""
    best, who = math.inf, None
    for o in wm.opponents(max_age):
        d = math.hypot(o.x - x, o.y - y)
        if d < best:
            best, who = d, o
    return best, who
