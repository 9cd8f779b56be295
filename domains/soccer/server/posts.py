"""Goal posts: how a moving object is pushed out of a post and bounces off it.

A scalar port of the goal-post part of ``MPObject::_inc()`` (object.cpp:476)
with its helpers ``nearestPost`` and ``intersect``: an object overlapping
the post nearest to it is pushed out to the post's surface and its velocity
reflected; then its straight path to ``pos + vel`` is cut at each post it
would cross and the rest of the path mirrored about the line to the post's
centre (an elastic bounce).  Posts are circles of radius
``goal_post_radius + size`` around the server's post centres.

:class:`~domains.soccer.server.physics.Physics` calls :func:`post_move` only
for the few objects a vectorised distance test says can reach a post this
cycle; everything else moves by ``pos + vel`` in bulk.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from domains.soccer.server.field import EPS, PITCH_HALF_LENGTH

Vec = tuple[float, float]


def nearest_post(x: float, y: float, goal_width: float, post_radius: float) -> Vec:
    """Centre of the post in the quadrant of ``(x, y)`` (``nearestPost``: y > 0 and x > 0 strictly)."""
    px = PITCH_HALF_LENGTH - post_radius
    py = goal_width * 0.5 + post_radius
    return (px if x > 0 else -px, py if y > 0 else -py)


def _between(px: float, py: float, b: Vec, e: Vec) -> bool:
    """``PVector::between``: p lies in the box spanned by b and e (inclusive)."""
    if b[0] > e[0]:
        b, e = e, b
    if b[0] <= px <= e[0]:
        return b[1] <= py <= e[1] if b[1] < e[1] else b[1] >= py >= e[1]
    return False


def intersect(begin: Vec, end: Vec, center: Vec, radius: float) -> Vec | None:
    """First point where the segment begin->end enters the circle, or None (object.cpp ``intersect``)."""
    if begin == end:
        return None
    if math.hypot(begin[0] - end[0], begin[1] - end[1]) < (
        math.hypot(begin[0] - center[0], begin[1] - center[1]) - radius
    ):
        return None  # the object does not get within the circle's range
    bx, by = begin[0] - center[0], begin[1] - center[1]
    ex, ey = end[0] - center[0], end[1] - center[1]
    dx, dy = ex - bx, ey - by
    dr2 = dx * dx + dy * dy
    d = bx * ey - ex * by
    disc = radius * radius * dr2 - d * d
    if disc <= 0.0:
        return None  # misses or touches tangentially
    disc = math.sqrt(disc)
    x1, x2 = (d * dy + dx * disc) / dr2, (d * dy - dx * disc) / dr2
    y1, y2 = (-d * dx + abs(dy) * disc) / dr2, (-d * dx - abs(dy) * disc) / dr2
    first, second = ((x2, y1), (x1, y2)) if dy < 0 else ((x1, y1), (x2, y2))
    b, e = (bx, by), (ex, ey)
    in1, in2 = _between(*first, b, e), _between(*second, b, e)
    if not in1 and not in2:
        return None
    if not in1:
        inter, second = second, first
    elif not in2:
        inter = first
    elif math.hypot(bx - first[0], by - first[1]) < math.hypot(bx - second[0], by - second[1]):
        inter = first
    else:
        inter, second = second, first
    if inter == b and not _between(*second, b, e):
        return None  # tangent and moving away: a fake collision
    return (inter[0] + center[0], inter[1] + center[1])


def _reflect(vx: float, vy: float, angle: float) -> Vec:
    """Mirror (vx, vy) about the line perpendicular to ``angle``: rotate(-a), negate x, rotate(a)."""
    c, s = math.cos(angle), math.sin(angle)
    rx, ry = vx * c + vy * s, -vx * s + vy * c
    rx = -rx
    return (rx * c - ry * s, rx * s + ry * c)


def post_move(
    pos: Vec,
    vel: Vec,
    size: float,
    goal_width: float,
    post_radius: float,
    uniform: Callable[[float, float], float],
) -> tuple[Vec, Vec, bool]:
    """Where an object at ``pos`` moving by ``vel`` ends up with the goal posts in the way.

    Returns ``(new_pos, vel, collided)``: ``new_pos`` is the position after
    this cycle's move (before decay), ``vel`` the velocity after bounces
    (decay still to be applied by the caller), ``collided`` whether a post
    was touched (the player's ``POST_COLLIDE``).  ``uniform(a, b)`` draws the
    random push-out angle used only when the object sits exactly on a post
    centre.
    """
    (x, y), (vx, vy) = pos, vel
    radius = post_radius + size
    collided = False
    cx, cy = nearest_post(x, y, goal_width, post_radius)
    while math.hypot(x - cx, y - cy) < radius:
        # overlapping the post (moved there or pushed): move out to its surface
        ddx, ddy = x - cx, y - cy
        if ddx == 0.0 and ddy == 0.0:
            a = uniform(-math.pi, math.pi)
            ddx, ddy = radius * math.cos(a), radius * math.sin(a)
        else:
            k = radius / max(math.hypot(ddx, ddy), EPS)
            ddx, ddy = ddx * k, ddy * k
        x, y = cx + ddx, cy + ddy
        while math.hypot(x - cx, y - cy) < radius:
            k = 1.01
            ddx, ddy = ddx * k, ddy * k
            x, y = cx + ddx, cy + ddy
        if vx != 0.0 or vy != 0.0:
            vx, vy = _reflect(vx, vy, math.atan2(cy - y, cx - x))
        cx, cy = nearest_post(x, y, goal_width, post_radius)
        collided = True

    nx, ny = x + vx, y + vy
    post = (cx, cy)
    second_post = nearest_post(nx, ny, goal_width, post_radius)
    while (x, y) != (nx, ny):
        hit_second = False
        inter = intersect((x, y), (nx, ny), post, radius)
        if inter is None and post != second_post:
            inter = intersect((x, y), (nx, ny), second_post, radius)
            hit_second = inter is not None
        if inter is None:
            break
        x, y = inter
        remx, remy = nx - x, ny - y
        centre = second_post if hit_second else post
        to_centre = math.atan2(centre[1] - y, centre[0] - x)
        # step EPS off the post so intersect() does not find this point again; the server
        # adds 180.0 to an angle in radians here, and so do we (an EPS step either way)
        x += EPS * math.cos(to_centre + 180.0)
        y += EPS * math.sin(to_centre + 180.0)
        remx, remy = _reflect(remx, remy, to_centre)
        nx, ny = x + remx, y + remy
        post = nearest_post(x, y, goal_width, post_radius)
        second_post = nearest_post(nx, ny, goal_width, post_radius)
        speed = math.hypot(vx, vy)
        heading = math.atan2(remy, remx)
        vx, vy = speed * math.cos(heading), speed * math.sin(heading)
        collided = True
    return (nx, ny), (vx, vy), collided
