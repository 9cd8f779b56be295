"""Self-localisation from one ``see``: face direction from a line, position from flags.

The server shows a flag at ``Quantize(exp(Quantize(log d, 0.01)), 0.1)`` metres
and at the direction rounded to a whole degree; a line's direction also to a
whole degree.  So a flag at distance ``d`` puts the viewer within about
``d * 0.005 + 0.05`` m radially and ``d * sin(0.5°)`` sideways, and the face
direction read from a line is right within half a degree.  :func:`localize`

1. takes the face direction from the first line seen (two candidates when the
   viewer may be outside the pitch, where the line's normal flips; the one
   whose flags agree better wins),
2. averages the positions the flags give, each weighted by the inverse of the
   variance its quantisation implies (near flags count most),
3. refines the face from the flags' directions seen from that position
   (far flags count most) and averages the positions again.

Without a line (rare: it needs a view into a corner beyond the pitch) the
face comes from the prior and only the position is estimated.
"""

from __future__ import annotations

import math
from typing import Any

from domains.soccer.player.geom import DEG, RAD, norm_deg

# variances of one flag's position estimate: radial (log-quantised distance and the 0.1 m
# print) and sideways (direction rounded to a degree), as uniform errors
_REL_VAR = (0.01 / math.sqrt(12.0)) ** 2
_ABS_VAR = (0.1 / math.sqrt(12.0)) ** 2
_DIR_VAR = (1.0 * DEG / math.sqrt(12.0)) ** 2


class Fix:
    """A localisation result: position, face direction (degrees), flags used, and the
    expected position error (metres, one standard deviation) the quantisation implies."""

    __slots__ = ("x", "y", "face", "flags", "sigma")

    def __init__(self, x: float, y: float, face: float, flags: int, sigma: float) -> None:
        self.x, self.y, self.face, self.flags, self.sigma = x, y, face, flags, sigma


def _face_from_line(line: dict[str, Any], normal: float) -> float:
    ldir = line["dir"]
    sight = ldir + 90.0 if ldir < 0 else ldir - 90.0
    return norm_deg(normal - sight)


def _position(seen: list[tuple[float, float, float, float]], face: float, spread: bool = False
              ) -> tuple[float, float, float, float]:
    """Weighted mean position from (fx, fy, dist, dir), the weighted residual spread (when
    asked, else 0) and the position's standard deviation."""
    sw = sx = sy = 0.0
    pts = []
    for fx, fy, d, rel in seen:
        t = (face + rel) * DEG
        px, py = fx - d * math.cos(t), fy - d * math.sin(t)
        w = 1.0 / (d * d * (_REL_VAR + _DIR_VAR) + _ABS_VAR)
        sw += w
        sx += w * px
        sy += w * py
        if spread:
            pts.append((px, py, w))
    x, y = sx / sw, sy / sw
    if not spread:
        return x, y, 0.0, 1.0 / math.sqrt(sw)
    s = sum(w * ((px - x) ** 2 + (py - y) ** 2) for px, py, w in pts) / sw
    return x, y, s, 1.0 / math.sqrt(sw)


def _refine_face(seen: list[tuple[float, float, float, float]], face: float, x: float, y: float,
                 sigma: float) -> float:
    """The face direction that the flags' directions imply from (x, y)."""
    sw = s = 0.0
    for fx, fy, d, rel in seen:
        if d < 1.0:
            continue
        est = math.atan2(fy - y, fx - x) * RAD - rel
        w = 1.0 / (_DIR_VAR + (sigma / d) ** 2) if d > 0 else 0.0
        s += w * norm_deg(est - face)
        sw += w
    return norm_deg(face + s / sw) if sw > 0.0 else face


def localize(objects: list[dict[str, Any]], flags: dict[str, tuple[float, float]],
             lines: dict[str, tuple[str, float, float]],
             prior: tuple[float, float, float] | None = None) -> Fix | None:
    """The viewer's position and face from a see's ``objects`` (team coordinates).

    ``flags``/``lines`` are :func:`~domains.soccer.player.field.landmarks_for` the side;
    ``prior`` is the predicted ``(x, y, face)`` if any.  ``None`` when no flag is seen.
    """
    seen: list[tuple[float, float, float, float]] = []
    line = None
    lines_seen = 0
    for o in objects:
        name = o["name"]
        c = name[0]
        if c == "f" or c == "g":
            d = o["dist"]
            if d is not None:
                fx, fy = flags[name]
                seen.append((fx, fy, d, o["dir"]))
        elif c == "l":
            lines_seen += 1
            if line is None:
                line = o
    if not seen:
        return None
    if line is not None:
        axis, value, normal = lines[line["name"]]
        face = _face_from_line(line, normal)
        x, y, _, sigma = _position(seen, face)
        # Beyond the line its normal points the other way: try the flipped face when the
        # viewer may be outside (two lines seen, near the line, or outside by either guess).
        coord = x if axis == "x" else y
        maybe_out = (lines_seen > 1 or abs(coord - value) < 3.0 or abs(x) > 52.0 or abs(y) > 33.5
                     or (prior is not None and (abs(prior[0]) > 50.0 or abs(prior[1]) > 31.0)))
        if maybe_out:
            _, _, spread, _ = _position(seen, face, True)
            face2 = norm_deg(face + 180.0)
            x2, y2, spread2, sigma2 = _position(seen, face2, True)
            if spread2 < spread:
                face, x, y, sigma = face2, x2, y2, sigma2
    elif prior is not None:
        face = prior[2]
        x, y, _, sigma = _position(seen, face)
    else:
        return None
    if len(seen) >= 2:
        face = _refine_face(seen, face, x, y, sigma)
        x, y, _, sigma = _position(seen, face)
    return Fix(x, y, face, len(seen), sigma)
