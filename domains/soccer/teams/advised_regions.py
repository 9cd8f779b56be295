"""Where to go for a CLang region: the nearest point inside it, or outside it.

A directive names a region (``(pos (rec ...))``, ``(dribble "Wing")``); a
player needs a point.  :func:`nearest_inside` is the point of the region
nearest to where the player would otherwise go (exact for points,
rectangles, triangles, quadrangles and unions; for an arc the radius and the
angle are clamped into range, which is the nearest point for the usual arcs);
:func:`nearest_outside` the nearest point out of it (a search on rings
around the point, since a player told ``(dont pos R)`` only needs a nearby
spot that is not in R).  Membership is :func:`domains.soccer.clang.eval.region_contains`
itself, so a player and a coach agree on what is inside.
"""

from __future__ import annotations

import math

from domains.soccer.clang import ast
from domains.soccer.clang.eval import (
    Bindings,
    CycleGuard,
    Definitions,
    evaluate_point,
    region_contains,
)
from domains.soccer.clang.state import GameState, Position
from domains.soccer.player.field import HALF_LENGTH, HALF_WIDTH

#: rings searched by :func:`nearest_outside` (metres) and directions per ring
_RINGS = (0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.5, 8.0, 10.0, 13.0, 16.0, 20.0, 25.0, 32.0, 40.0, 50.0)
_DIRECTIONS = 24


def on_pitch(p: Position) -> Position:
    """``p`` clamped into the pitch (a player can stand on the lines)."""
    return (max(-HALF_LENGTH, min(HALF_LENGTH, p[0])), max(-HALF_WIDTH, min(HALF_WIDTH, p[1])))


def _nearest_on_segment(p: Position, a: Position, b: Position) -> Position:
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    return a[0] + t * dx, a[1] + t * dy


def _dist(a: Position, b: Position) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])


def nearest_inside(region: ast.Region, p: Position, state: GameState, bindings: Bindings,
                   definitions: Definitions, _guard: CycleGuard | None = None) -> Position | None:
    """The point of ``region`` nearest to ``p`` (``p`` itself when inside), or None when the
    region is empty or cannot be placed now (a player in it is not on the field)."""
    if isinstance(region, ast.RegNull):
        return None
    if isinstance(region, ast.RegNamed):
        guard = _guard or CycleGuard()
        with guard.following("region", region.name):
            return nearest_inside(definitions.region(region.name), p, state, bindings, definitions,
                                  guard)
    if isinstance(region, ast.RegUnion):
        best: Position | None = None
        for r in region.regions:
            q = nearest_inside(r, p, state, bindings, definitions, _guard)
            if q is not None and (best is None or _dist(q, p) < _dist(best, p)):
                best = q
        return best
    if isinstance(region, ast.RegRec):
        a, b = (evaluate_point(c, state, bindings) for c in region.points)
        if a is None or b is None:
            return None
        return (min(max(p[0], min(a[0], b[0])), max(a[0], b[0])),
                min(max(p[1], min(a[1], b[1])), max(a[1], b[1])))
    if isinstance(region, ast.RegTri | ast.RegQuad):
        corners = [evaluate_point(c, state, bindings) for c in region.points]
        if any(c is None for c in corners):
            return None
        if region_contains(region, p, state, bindings, definitions):
            return p
        n = len(corners)
        edges = [_nearest_on_segment(p, corners[i], corners[(i + 1) % n])  # type: ignore[arg-type]
                 for i in range(n)]
        return min(edges, key=lambda q: _dist(q, p))
    if isinstance(region, ast.RegArc):
        return _nearest_on_arc(region, p, state, bindings)
    return evaluate_point(region, state, bindings)  # a point


def _nearest_on_arc(region: ast.RegArc, p: Position, state: GameState, bindings: Bindings
                    ) -> Position | None:
    c = evaluate_point(region.center, state, bindings)
    if c is None:
        return None
    low, high = sorted((float(region.r_small), float(region.r_large)))
    dx, dy = p[0] - c[0], p[1] - c[1]
    r = math.hypot(dx, dy)
    angle = math.degrees(math.atan2(dy, dx)) if r > 0 else float(region.start)
    span = float(region.span)
    if abs(span) < 360.0:
        start, end = (region.start, region.start + span) if span >= 0 else (region.start + span,
                                                                              region.start)
        offset = (angle - start) % 360.0
        if offset > end - start:  # outside the span: the nearer end
            angle = start if 360.0 - offset < offset - (end - start) else end
    r = min(max(r, low), high)
    t = math.radians(angle)
    return c[0] + r * math.cos(t), c[1] + r * math.sin(t)


def nearest_outside(region: ast.Region, p: Position, state: GameState, bindings: Bindings,
                    definitions: Definitions) -> Position:
    """``p`` if it is not in ``region``, else the first point on the pitch, on rings of
    growing radius around ``p``, that is not (``p`` itself if none is found)."""
    if not region_contains(region, p, state, bindings, definitions):
        return p
    for r in _RINGS:
        for k in range(_DIRECTIONS):
            t = 2.0 * math.pi * k / _DIRECTIONS
            q = (p[0] + r * math.cos(t), p[1] + r * math.sin(t))
            if abs(q[0]) <= HALF_LENGTH and abs(q[1]) <= HALF_WIDTH and not region_contains(
                    region, q, state, bindings, definitions):
                return q
    return p
