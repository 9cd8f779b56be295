"""Body skills: each turns an intention into this cycle's command under the server's model.

Every skill takes the :class:`~domains.soccer.player.world.WorldModel` and the
cycle's :class:`~domains.soccer.player.commands.Commands` and writes at most
one body command.  Skills that may have nothing to do return ``False`` then
(``go_to`` when already there), so a caller can fall back to something else.
Kicking skills live in :mod:`~domains.soccer.player.kicking`.
"""

from __future__ import annotations

import math

from domains.soccer.player.commands import Commands
from domains.soccer.player.field import HALF_LENGTH
from domains.soccer.player.geom import RAD, norm_deg
from domains.soccer.player.motion import dash_power_for, reach_cycles
from domains.soccer.player.world import WorldModel

#: how far ahead interception looks (cycles)
INTERCEPT_HORIZON = 40


def stamina_power(wm: WorldModel, power: float, reserve: float = 0.35) -> float:
    """``power`` cut so stamina stays above ``reserve`` of the maximum (where effort starts to
    decay); below it, only what recovery gives back each cycle."""
    me, rules = wm.me, wm.rules
    floor = reserve * rules.stamina_max
    if me.stamina - power >= floor:
        return power
    return max(min(power, me.stamina - floor), min(power, me.ptype.stamina_inc_max))


def turn_to(wm: WorldModel, cmds: Commands, angle: float) -> None:
    """Turn the body toward the global direction ``angle`` (as far as one turn goes)."""
    me = wm.me
    cmds.turn(norm_deg(angle - me.body) * (1.0 + me.ptype.inertia_moment * me.speed))


def turn_to_point(wm: WorldModel, cmds: Commands, x: float, y: float) -> None:
    """Turn the body toward the point (x, y)."""
    me = wm.me
    turn_to(wm, cmds, math.atan2(y - me.y, x - me.x) * RAD)


def go_to(wm: WorldModel, cmds: Commands, x: float, y: float, tolerance: float = 0.5,
          power: float = 100.0, save_stamina: bool = True) -> bool:
    """Turn toward (x, y) or dash to it, slowing to stop there; ``False`` if within
    ``tolerance`` already.  Small corrections near the target use a sideways dash."""
    me = wm.me
    # where inertia alone takes me next cycle
    nx, ny = me.x + me.vx, me.y + me.vy
    dx, dy = x - nx, y - ny
    d = math.hypot(dx, dy)
    if math.hypot(x - me.x, y - me.y) <= tolerance:
        return False
    rel = norm_deg(math.atan2(dy, dx) * RAD - me.body)
    allowed = max(12.0, math.degrees(math.atan2(tolerance, d)))
    if save_stamina:
        power = stamina_power(wm, power)
    pt = me.ptype
    if abs(rel) > allowed:
        if d < 2.0:
            # close by: dash sideways (v19 dashes in any direction) rather than turn twice
            rate = 1.0 - (1.0 - wm.rules.side_dash_rate) * min(abs(rel), 90.0) / 90.0
            if abs(rel) > 90.0:
                rate = wm.rules.back_dash_rate - (wm.rules.back_dash_rate - wm.rules.side_dash_rate) \
                    * (1.0 - (abs(rel) - 90.0) / 90.0)
            p = min(power, d / (pt.dash_power_rate * max(me.effort, 1e-3) * rate))
            cmds.dash(p, round(rel))
            return True
        turn_to(wm, cmds, rel + me.body)
        return True
    forward = me.vx * math.cos(me.body / RAD) + me.vy * math.sin(me.body / RAD)
    p = power if d > 3.0 else min(power, dash_power_for(d + forward, forward, pt, me.effort, wm.rules))
    if p <= 0.5:
        return False
    cmds.dash(p)
    return True


def intercept_point(wm: WorldModel, horizon: int = INTERCEPT_HORIZON
                    ) -> tuple[int, float, float]:
    """(cycles, x, y): the earliest point of the ball's predicted path this player reaches
    within its kickable area in time (the path's end if none)."""
    me = wm.me
    pt = me.ptype
    path = wm.ball_path(horizon)
    decay = pt.player_decay
    ka, vmax = pt.kickable_area, pt.real_speed_max
    ix, iy = me.x, me.y
    vx, vy = me.vx, me.vy
    for k in range(1, horizon + 1):
        # my inertia carries me a little further each cycle
        ix += vx
        iy += vy
        vx *= decay
        vy *= decay
        bx, by = path[k]
        if abs(bx) > HALF_LENGTH + 3 or abs(by) > 37.0:
            return k, bx, by  # it leaves the pitch: go where it crosses
        d = math.hypot(bx - ix, by - iy) - ka
        if d <= vmax * k and reach_cycles(pt, ix, iy, me.body, bx, by) <= k:
            return k, bx, by
    bx, by = path[-1]
    return horizon, bx, by


def intercept(wm: WorldModel, cmds: Commands) -> bool:
    """Run to the earliest reachable point of the ball's path; turn to the ball when it
    comes to me by itself.  ``False`` if the ball is kickable already."""
    if wm.kickable():
        return False
    _, x, y = intercept_point(wm)
    me = wm.me
    if not go_to(wm, cmds, x, y, tolerance=0.3 * me.ptype.kickable_area, save_stamina=False):
        turn_to_point(wm, cmds, wm.ball.x, wm.ball.y)
    return True


def teammate_reach(wm: WorldModel, horizon: int = INTERCEPT_HORIZON) -> tuple[int, int | None]:
    """(cycles, unum) of the teammate (me included) first to the ball, by this player's
    beliefs: each teammate at its last seen position with its type, body unknown.
    Computed once per see (between sees nothing new is known)."""
    key = (wm.see_step, wm.ball.seen_at, horizon)
    cached = wm.cache.get("teammate_reach")
    if cached is not None and cached[0] == key:
        _, step, best, who = cached
        return max(0, best - (wm.step - step)), who
    best, who = _teammate_reach(wm, horizon)
    wm.cache["teammate_reach"] = (key, wm.step, best, who)
    return best, who


def _teammate_reach(wm: WorldModel, horizon: int) -> tuple[int, int | None]:
    b = wm.ball
    path = wm.ball_path(horizon)
    best, who = _first_reach(wm.me.ptype, wm.me.x, wm.me.y, wm.me.body, path), wm.unum
    speed = math.hypot(b.vx, b.vy)
    decay = wm.rules.ball_decay
    for t in wm.teammates(max_age=15):
        if t.unum == wm.unum:
            continue
        pt = wm.type_of_teammate(t.unum)
        # the ball rolls at most this far before `best`: a teammate further away cannot win
        rolled = speed * (1.0 - decay ** best) / (1.0 - decay)
        if math.hypot(t.x - b.x, t.y - b.y) - pt.kickable_area - rolled > pt.real_speed_max * best:
            continue
        k = _first_reach(pt, t.x, t.y, t.body, path, best)
        if k < best or (k == best and t.unum is not None and t.unum < wm.unum):
            best, who = k, t.unum
    return best, who


def opponent_reach(wm: WorldModel, horizon: int = INTERCEPT_HORIZON) -> int:
    """Cycles the quickest opponent needs to reach the ball's path (type 0 assumed)."""
    path = wm.ball_path(horizon)
    best = horizon + 1
    t0 = wm.types[0]
    for t in wm.opponents(max_age=15):
        best = min(best, _first_reach(t0, t.x, t.y, t.body, path, best))
    return best


#: interception looks at every cycle this far ahead, then bisects (a slowing ball is
#: reachable from some cycle on)
_SCAN_CYCLES = 8


def _first_reach(pt, px: float, py: float, body: float | None, path: list[tuple[float, float]],
                 stop: int | None = None) -> int:  # noqa: ANN001 - PlayerType
    """The first k at which a player of ``pt`` at (px, py) reaches ``path[k]`` (n + 1 if it
    does not within ``stop`` or the path)."""
    n = len(path) - 1 if stop is None else min(stop, len(path) - 1)
    ka = pt.kickable_area
    vmax = pt.real_speed_max
    hypot = math.hypot

    def reaches(k: int) -> bool:
        bx, by = path[k]
        d = hypot(bx - px, by - py) - ka
        return d <= 0.0 or (d <= vmax * k and reach_cycles(pt, px, py, body, bx, by) <= k)

    scan = min(n, _SCAN_CYCLES)
    for k in range(scan + 1):
        if reaches(k):
            return k
    if scan == n or not reaches(n):
        return n + 1
    lo, hi = scan, n  # not reached at lo, reached at hi
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if reaches(mid):
            hi = mid
        else:
            lo = mid
    return hi


def tackle_probability(wm: WorldModel) -> float:
    """The chance a tackle succeeds now (``Player::tackle``'s formula on the model)."""
    me, b, r = wm.me, wm.ball, wm.rules
    dx, dy = b.x - me.x, b.y - me.y
    t = -me.body / RAD
    fx = dx * math.cos(t) - dy * math.sin(t)
    fy = dx * math.sin(t) + dy * math.cos(t)
    reach = r.tackle_dist if fx > 0.0 else r.tackle_back_dist
    if reach <= 0.0:
        return 0.0
    fail = (abs(fx) / reach) ** r.tackle_exponent + (abs(fy) / r.tackle_width) ** r.tackle_exponent
    return max(0.0, 1.0 - fail)


def tackle(wm: WorldModel, cmds: Commands, toward: tuple[float, float] = (HALF_LENGTH, 0.0)) -> None:
    """Tackle, pushing the ball toward the point ``toward`` (the opponent goal by default)."""
    me = wm.me
    cmds.tackle(round(norm_deg(math.atan2(toward[1] - me.y, toward[0] - me.x) * RAD - me.body)))


def can_catch(wm: WorldModel) -> bool:
    """Whether this goalie could catch the ball now: in reach, no more than 90 degrees off
    the body (the catch direction's limit), in play, in the own penalty area, ban over."""
    if not wm.goalie or not wm.mode.play_on or wm.ball.lost or wm.me.catch_ban > 0:
        return False
    me, b = wm.me, wm.ball
    d = math.hypot(b.x - me.x, b.y - me.y)
    if d > me.ptype.catch_reach(wm.rules) - 0.05:
        return False
    rel = norm_deg(math.atan2(b.y - me.y, b.x - me.x) * RAD - me.body)
    return abs(rel) < 88.0 and b.x < -HALF_LENGTH + 16.3 and abs(b.y) < 20.0


def catch(wm: WorldModel, cmds: Commands) -> None:
    """``(catch DIR)`` toward the ball."""
    me, b = wm.me, wm.ball
    rel = norm_deg(math.atan2(b.y - me.y, b.x - me.x) * RAD - me.body)
    cmds.catch(max(-90.0, min(90.0, rel)))


def goalie_spot(wm: WorldModel, depth: float = 1.5, max_out: float = 6.0) -> tuple[float, float]:
    """Where the goalie stands: on the line from the goal centre to the ball, further out
    the nearer the ball comes, never beyond ``max_out`` metres."""
    bx, by = wm.ball.x, wm.ball.y
    gx, gy = -HALF_LENGTH, 0.0
    d = math.hypot(bx - gx, by - gy)
    r = min(max_out, depth + 0.12 * max(0.0, 40.0 - d))
    if d < 1e-6:
        return gx + depth, 0.0
    x, y = gx + r * (bx - gx) / d, gy + r * (by - gy) / d
    return max(x, -HALF_LENGTH + 0.8), max(-6.5, min(6.5, y))


def look_at(wm: WorldModel, cmds: Commands, x: float, y: float) -> None:
    """Turn the neck so the face points at (x, y) after this cycle's body command."""
    me = wm.me
    body = me.body
    if cmds.kind == "turn":
        body = norm_deg(body + me.ptype.effective_turn(cmds._turn, me.speed))
    target = norm_deg(math.atan2(y - me.y, x - me.x) * RAD - body)
    r = wm.rules
    target = max(r.min_neck_angle, min(r.max_neck_angle, target))
    cmds.turn_neck(target - me.neck)


def view_for_ball(wm: WorldModel, cmds: Commands, near: float = 12.0) -> None:
    """Narrow view (a see every cycle, 60 degrees) with the ball near, normal (every other
    cycle, 120 degrees) otherwise; sent only when the width should change."""
    b = wm.ball
    close = wm.ball_age() < 6 and math.hypot(b.x - wm.me.x, b.y - wm.me.y) < near
    want = "narrow" if close else "normal"
    if want != wm.view_width:
        cmds.change_view(want)


def scan(wm: WorldModel, cmds: Commands) -> None:
    """Sweep the neck from side to side, a view width per see, to find the ball and players."""
    r = wm.rules
    phase = (wm.step // 2) % 4
    target = (-80.0, 0.0, 80.0, 0.0)[phase]
    cmds.turn_neck(max(r.min_neck_angle, min(r.max_neck_angle, target)) - wm.me.neck)


def face_ball_or_scan(wm: WorldModel, cmds: Commands, max_age: int = 3) -> None:
    """Look at the ball if it was seen recently, else scan."""
    if wm.ball_age() <= max_age or (not wm.ball.lost and wm.ball_age() < 10):
        look_at(wm, cmds, wm.ball.x, wm.ball.y)
    else:
        scan(wm, cmds)


__all__ = ["stamina_power", "turn_to", "turn_to_point", "go_to", "intercept_point", "intercept",
           "teammate_reach", "opponent_reach", "tackle_probability", "tackle", "can_catch", "catch",
           "goalie_spot", "look_at", "view_for_ball", "scan", "face_ball_or_scan"]
