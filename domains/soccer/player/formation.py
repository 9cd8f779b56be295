"""Formations: each player's home position as a function of the ball's position.

A :class:`Role` has a home at ball (0, 0) and an *attraction*: the home moves
``attract_x`` metres per metre the ball moves along x (``attract_y`` along y),
clamped to the role's x range -- the strategic positioning of UvA Trilearn.
A role may instead list *anchors* ``(ball_x, ball_y, x, y)``: the home is then
the inverse-distance-weighted mix of the anchors' positions (exact at an
anchor), for formations that do not move linearly.  :data:`FORMATIONS` has
4-4-2, 4-3-3, 3-5-2 and 5-3-2; :func:`formation` builds one by name or from a
mapping, so a team's formation is a parameter.

Positions are team coordinates (own goal at x = -52.5).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from domains.soccer.player.field import CENTER_CIRCLE_R, HALF_WIDTH


@dataclass(frozen=True)
class Role:
    """One player's place in a formation (see the module docstring)."""

    name: str
    home: tuple[float, float]
    attract: tuple[float, float] = (0.5, 0.3)
    x_range: tuple[float, float] = (-50.0, 50.0)
    anchors: tuple[tuple[float, float, float, float], ...] = ()

    @property
    def line(self) -> str:
        """"goalie", "defender", "midfielder" or "forward" (from the name's first letter)."""
        return {"G": "goalie", "D": "defender", "M": "midfielder", "F": "forward"}.get(
            self.name[:1].upper(), "midfielder")

    def position(self, ball_x: float, ball_y: float) -> tuple[float, float]:
        """The home position for the ball at (ball_x, ball_y)."""
        if self.anchors:
            sw = sx = sy = 0.0
            for ax, ay, x, y in self.anchors:
                d2 = (ax - ball_x) ** 2 + (ay - ball_y) ** 2
                if d2 < 1e-9:
                    return x, y
                w = 1.0 / d2
                sw += w
                sx += w * x
                sy += w * y
            x, y = sx / sw, sy / sw
        else:
            x = self.home[0] + self.attract[0] * ball_x
            y = self.home[1] + self.attract[1] * ball_y
        lo, hi = self.x_range
        x = lo if x < lo else hi if x > hi else x
        limit = HALF_WIDTH - 2.0
        y = -limit if y < -limit else limit if y > limit else y
        return x, y


@dataclass(frozen=True)
class Formation:
    """Eleven roles, for unums 1..11 (unum 1 the goalie)."""

    name: str
    roles: tuple[Role, ...] = field(default_factory=tuple)

    def role(self, unum: int) -> Role:
        """The role of player ``unum``."""
        return self.roles[unum - 1]

    def home(self, unum: int, ball_x: float, ball_y: float) -> tuple[float, float]:
        """Player ``unum``'s home position with the ball at (ball_x, ball_y)."""
        return self.roles[unum - 1].position(ball_x, ball_y)

    def kick_off(self, unum: int, ours: bool = True) -> tuple[float, float]:
        """Where ``unum`` stands for a kick-off: its home for the ball on the centre spot,
        in the own half and, but for the two nearest forwards when we kick off, outside
        the centre circle."""
        x, y = self.home(unum, 0.0, 0.0)
        x = min(x, -0.5)
        takers = sorted(range(1, 12), key=lambda u: math.hypot(*self.home(u, 0.0, 0.0)))[:1]
        if ours and unum in takers:
            return -0.3, 0.0
        d = math.hypot(x, y)
        if d < CENTER_CIRCLE_R + 0.5:
            if d < 1e-6:
                return -(CENTER_CIRCLE_R + 0.5), 0.0
            k = (CENTER_CIRCLE_R + 0.5) / d
            x, y = x * k, y * k
        return x, y


def _roles(rows: Sequence[tuple[str, float, float, float, float, float, float]]) -> tuple[Role, ...]:
    return tuple(Role(name, (x, y), (ax, ay), (lo, hi)) for name, x, y, ax, ay, lo, hi in rows)


_G = ("G", -49.0, 0.0, 0.1, 0.1, -51.0, -42.0)

FORMATIONS: dict[str, Formation] = {
    "4-4-2": Formation("4-4-2", _roles([
        _G,
        ("DL", -36.0, -20.0, 0.5, 0.25, -45.0, 10.0), ("DCL", -38.0, -7.0, 0.5, 0.2, -46.0, 5.0),
        ("DCR", -38.0, 7.0, 0.5, 0.2, -46.0, 5.0), ("DR", -36.0, 20.0, 0.5, 0.25, -45.0, 10.0),
        ("ML", -15.0, -22.0, 0.6, 0.3, -38.0, 35.0), ("MCL", -17.0, -7.0, 0.6, 0.3, -38.0, 30.0),
        ("MCR", -17.0, 7.0, 0.6, 0.3, -38.0, 30.0), ("MR", -15.0, 22.0, 0.6, 0.3, -38.0, 35.0),
        ("FL", -3.0, -8.0, 0.6, 0.35, -20.0, 45.0), ("FR", -3.0, 8.0, 0.6, 0.35, -20.0, 45.0),
    ])),
    "4-3-3": Formation("4-3-3", _roles([
        _G,
        ("DL", -36.0, -20.0, 0.5, 0.25, -45.0, 10.0), ("DCL", -38.0, -7.0, 0.5, 0.2, -46.0, 5.0),
        ("DCR", -38.0, 7.0, 0.5, 0.2, -46.0, 5.0), ("DR", -36.0, 20.0, 0.5, 0.25, -45.0, 10.0),
        ("ML", -18.0, -14.0, 0.6, 0.3, -38.0, 30.0), ("MC", -20.0, 0.0, 0.6, 0.3, -38.0, 25.0),
        ("MR", -18.0, 14.0, 0.6, 0.3, -38.0, 30.0),
        ("FL", -4.0, -20.0, 0.6, 0.35, -20.0, 45.0), ("FC", -2.0, 0.0, 0.6, 0.3, -20.0, 45.0),
        ("FR", -4.0, 20.0, 0.6, 0.35, -20.0, 45.0),
    ])),
    "3-5-2": Formation("3-5-2", _roles([
        _G,
        ("DL", -36.0, -14.0, 0.5, 0.25, -45.0, 10.0), ("DC", -38.0, 0.0, 0.5, 0.2, -46.0, 5.0),
        ("DR", -36.0, 14.0, 0.5, 0.25, -45.0, 10.0),
        ("ML", -16.0, -25.0, 0.6, 0.3, -38.0, 35.0), ("MCL", -20.0, -10.0, 0.6, 0.3, -38.0, 28.0),
        ("MC", -14.0, 0.0, 0.6, 0.3, -35.0, 30.0), ("MCR", -20.0, 10.0, 0.6, 0.3, -38.0, 28.0),
        ("MR", -16.0, 25.0, 0.6, 0.3, -38.0, 35.0),
        ("FL", -3.0, -8.0, 0.6, 0.35, -20.0, 45.0), ("FR", -3.0, 8.0, 0.6, 0.35, -20.0, 45.0),
    ])),
    "5-3-2": Formation("5-3-2", _roles([
        _G,
        ("DL", -34.0, -24.0, 0.5, 0.25, -45.0, 10.0), ("DCL", -38.0, -10.0, 0.45, 0.2, -46.0, 0.0),
        ("DC", -40.0, 0.0, 0.45, 0.2, -47.0, 0.0), ("DCR", -38.0, 10.0, 0.45, 0.2, -46.0, 0.0),
        ("DR", -34.0, 24.0, 0.5, 0.25, -45.0, 10.0),
        ("ML", -20.0, -14.0, 0.6, 0.3, -38.0, 28.0), ("MC", -22.0, 0.0, 0.6, 0.3, -38.0, 25.0),
        ("MR", -20.0, 14.0, 0.6, 0.3, -38.0, 28.0),
        ("FL", -4.0, -8.0, 0.6, 0.35, -20.0, 45.0), ("FR", -4.0, 8.0, 0.6, 0.35, -20.0, 45.0),
    ])),
}


def formation(spec: str | Mapping[str, Any] | Formation) -> Formation:
    """A formation by name (``"4-4-2"``, ...) or from a mapping
    ``{"name": ..., "roles": [{"name": "G", "home": [x, y], "attract": [ax, ay],
    "x_range": [lo, hi], "anchors": [[bx, by, x, y], ...]}, ... 11 ...]}``."""
    if isinstance(spec, Formation):
        return spec
    if isinstance(spec, str):
        if spec not in FORMATIONS:
            raise ValueError(f"unknown formation {spec!r} (formations: {', '.join(FORMATIONS)}, "
                             "or a mapping with 11 roles)")
        return FORMATIONS[spec]
    roles = spec.get("roles", [])
    if len(roles) != 11:
        raise ValueError(f"formation {spec.get('name', '?')!r}: needs 11 roles, got {len(roles)}")
    out = []
    for k, r in enumerate(roles):
        try:
            out.append(Role(str(r["name"]), tuple(r["home"]), tuple(r.get("attract", (0.5, 0.3))),
                            tuple(r.get("x_range", (-50.0, 50.0))),
                            tuple(tuple(a) for a in r.get("anchors", ()))))
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"formation {spec.get('name', '?')!r}: role {k + 1}: {exc}") from None
    return Formation(str(spec.get("name", "custom")), tuple(out))
