"""Kicks under the server's kick model: at a velocity, to a point, in several steps.

A kick of power ``P`` in direction ``D`` (relative to the body) adds
``P * rate`` to the ball's velocity toward ``body + D``, where
``rate = kick_power_rate * (1 - 0.25 |ball dir| / 180 - 0.25 dist / kickable_margin)``
(``dist`` the gap between ball and body), capped at ``ball_accel_max`` and the
ball's speed at ``ball_speed_max``.  So a ball beside or far from the body,
or already rolling the wrong way, cannot be sent fast in one kick.
:func:`kick_at` then plans two kicks: the first puts the ball where the
second can reach the wanted velocity; when even that fails, it stops the ball
close to the body first (three or more kicks).
"""

from __future__ import annotations

import math

from domains.soccer.player.commands import Commands
from domains.soccer.player.geom import DEG, RAD, norm_deg
from domains.soccer.player.motion import first_speed
from domains.soccer.player.world import WorldModel

#: angles (relative to the body) at which a two-step kick may park the ball
_PARK_ANGLES = tuple(range(-150, 180, 30))


def _rate(wm: WorldModel, rx: float, ry: float) -> float:
    """Kick rate with the ball at (rx, ry) relative to me (global axes)."""
    me = wm.me
    rel = norm_deg(math.atan2(ry, rx) * RAD - me.body)
    return max(0.0, me.ptype.kick_rate(math.hypot(rx, ry), rel, wm.rules))


def max_kick_speed(wm: WorldModel, angle: float) -> float:
    """The fastest one kick can send the ball now in the global direction ``angle``."""
    me, b, r = wm.me, wm.ball, wm.rules
    a = min(r.max_power * _rate(wm, b.x - me.x, b.y - me.y), r.ball_accel_max)
    ux, uy = math.cos(angle * DEG), math.sin(angle * DEG)
    along = b.vx * ux + b.vy * uy
    disc = along * along - (b.vx * b.vx + b.vy * b.vy) + a * a
    if disc < 0.0:
        return 0.0
    return min(along + math.sqrt(disc), r.ball_speed_max)


def kick_velocity(wm: WorldModel, cmds: Commands, vx: float, vy: float) -> bool:
    """One kick that gives the ball velocity (vx, vy), if the kick model allows; else
    ``False`` and nothing is sent."""
    me, b, r = wm.me, wm.ball, wm.rules
    nx, ny = vx - b.vx, vy - b.vy
    need = math.hypot(nx, ny)
    rate = _rate(wm, b.x - me.x, b.y - me.y)
    if rate <= 0.0 or need > min(r.max_power * rate, r.ball_accel_max) + 1e-6:
        return False
    power = need / rate
    if power < 0.5:
        return False
    cmds.kick(power, round(norm_deg(math.atan2(ny, nx) * RAD - me.body), 1))
    return True


def _hits_me(wm: WorldModel, vx: float, vy: float) -> bool:
    """Whether a ball kicked to (vx, vy) would end the next step inside my body."""
    me, b = wm.me, wm.ball
    gap = me.ptype.player_size + wm.rules.ball_size + 0.1
    return math.hypot(b.x + vx - me.x - me.vx, b.y + vy - me.y - me.vy) < gap


def stop_ball(wm: WorldModel, cmds: Commands) -> bool:
    """Kick the ball to rest (as far as one kick goes)."""
    b = wm.ball
    if kick_velocity(wm, cmds, 0.0, 0.0):
        return True
    s = math.hypot(b.vx, b.vy)
    if s < 1e-6:
        return False
    me = wm.me
    rel = norm_deg(math.atan2(-b.vy, -b.vx) * RAD - me.body)
    cmds.kick(100.0, round(rel, 1))
    return True


def kick_at(wm: WorldModel, cmds: Commands, angle: float, speed: float) -> int:
    """Send the ball in global direction ``angle`` at ``speed`` (capped at the ball's top
    speed).  Returns how many kicks are still planned after this one (0: the ball is on its
    way), or -1 if the ball is not kickable."""
    if not wm.kickable():
        return -1
    r = wm.rules
    speed = min(speed, r.ball_speed_max)
    tx, ty = speed * math.cos(angle * DEG), speed * math.sin(angle * DEG)
    if not _hits_me(wm, tx, ty) and kick_velocity(wm, cmds, tx, ty):
        return 0
    # two steps: park the ball where the second kick can do it
    me, b = wm.me, wm.ball
    pt = me.ptype
    nx, ny = me.x + me.vx, me.y + me.vy  # where I will be (no dash this cycle)
    rate_now = _rate(wm, b.x - me.x, b.y - me.y)
    a_now = min(r.max_power * rate_now, r.ball_accel_max)
    best = None
    inner = pt.player_size + r.ball_size + 0.15
    for radius in (inner + 0.1, 0.5 * (inner + pt.kickable_area)):
        for rel in _PARK_ANGLES:
            t = (me.body + rel) * DEG
            qx, qy = radius * math.cos(t), radius * math.sin(t)
            v1x, v1y = nx + qx - b.x, ny + qy - b.y
            if math.hypot(v1x - b.vx, v1y - b.vy) > a_now or math.hypot(v1x, v1y) > r.ball_speed_max:
                continue
            rate2 = max(0.0, pt.kick_rate(radius, rel, r))
            a2 = min(r.max_power * rate2, r.ball_accel_max)
            d = r.ball_decay
            slack = a2 - math.hypot(tx - v1x * d, ty - v1y * d)
            if slack >= 0.0 and (best is None or slack > best[0]):
                best = (slack, v1x, v1y)
    if best is not None and kick_velocity(wm, cmds, best[1], best[2]):
        return 1
    if max_kick_speed(wm, angle) >= 0.8 * speed:
        s = max_kick_speed(wm, angle)
        if kick_velocity(wm, cmds, s * math.cos(angle * DEG) * 0.999, s * math.sin(angle * DEG) * 0.999):
            return 0
    stop_ball(wm, cmds)
    return 2


def kick_to(wm: WorldModel, cmds: Commands, x: float, y: float, end_speed: float = 0.5,
            max_speed: float | None = None) -> int:
    """Kick the ball to (x, y) so that it arrives at ``end_speed`` (see :func:`kick_at`)."""
    b = wm.ball
    d = math.hypot(x - b.x, y - b.y)
    speed = first_speed(d, end_speed, wm.rules)
    if max_speed is not None:
        speed = min(speed, max_speed)
    return kick_at(wm, cmds, math.atan2(y - b.y, x - b.x) * RAD, speed)


def hold(wm: WorldModel, cmds: Commands, away_from: tuple[float, float] | None = None) -> bool:
    """Keep the ball in the kickable area, on the side away from ``away_from`` (a threat)."""
    if not wm.kickable():
        return False
    me, b, r = wm.me, wm.ball, wm.rules
    pt = me.ptype
    if away_from is None:
        angle = me.body
    else:
        angle = math.atan2(me.y - away_from[1], me.x - away_from[0]) * RAD
    radius = 0.5 * (pt.player_size + r.ball_size + pt.kickable_area)
    qx, qy = me.x + me.vx + radius * math.cos(angle * DEG), me.y + me.vy + radius * math.sin(angle * DEG)
    if kick_velocity(wm, cmds, qx - b.x, qy - b.y):
        return True
    return stop_ball(wm, cmds)


def dribble(wm: WorldModel, cmds: Commands, angle: float, speed: float = 0.9,
            turn_limit: float = 30.0) -> bool:
    """Move the ball on toward the global direction ``angle``: turn with the ball at rest
    when the body points elsewhere, else tap it ahead at ``speed`` to run after it."""
    if not wm.kickable():
        return False
    me, b = wm.me, wm.ball
    off = norm_deg(angle - me.body)
    if abs(off) > turn_limit:
        if math.hypot(b.vx - me.vx, b.vy - me.vy) > 0.15 and stop_ball(wm, cmds):
            return True
        cmds.turn(off * (1.0 + me.ptype.inertia_moment * me.speed))
        return True
    return kick_at(wm, cmds, angle, speed) >= 0
