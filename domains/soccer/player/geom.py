"""Small 2-D helpers on plain floats (degrees, as the protocol uses).

Points and vectors are ``(x, y)`` tuples: cheaper than objects when 22
players think every cycle.
"""

from __future__ import annotations

import math

DEG = math.pi / 180.0
RAD = 180.0 / math.pi


def norm_deg(a: float) -> float:
    """``a`` wrapped into (-180, 180]."""
    a = math.fmod(a, 360.0)
    if a > 180.0:
        a -= 360.0
    elif a <= -180.0:
        a += 360.0
    return a


def polar(r: float, deg: float) -> tuple[float, float]:
    """The vector of length ``r`` in direction ``deg``."""
    t = deg * DEG
    return r * math.cos(t), r * math.sin(t)


def heading(dx: float, dy: float) -> float:
    """Direction of the vector (dx, dy) in degrees (0 for the null vector)."""
    return math.atan2(dy, dx) * RAD if dx or dy else 0.0


def dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    """Distance between points ``a`` and ``b``."""
    return math.hypot(a[0] - b[0], a[1] - b[1])


def angle_to(frm: tuple[float, float], to: tuple[float, float]) -> float:
    """Direction from ``frm`` to ``to`` in degrees."""
    return heading(to[0] - frm[0], to[1] - frm[1])


def segment_distance(p: tuple[float, float], a: tuple[float, float], b: tuple[float, float]
                     ) -> tuple[float, float]:
    """(distance from ``p`` to segment ``ab``, the fraction along ``ab`` of the closest point)."""
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    n2 = dx * dx + dy * dy
    if n2 == 0.0:
        return math.hypot(p[0] - ax, p[1] - ay), 0.0
    t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / n2
    t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
    return math.hypot(p[0] - ax - t * dx, p[1] - ay - t * dy), t
