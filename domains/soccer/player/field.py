"""The pitch as a player knows it: landmark and line positions, goal, areas.

What every player may know without seeing: the positions of the 55 flags and
goals and of the four lines, in the server's coordinates (metres, origin at
the centre spot, x toward the right-hand goal, y downward).  The world model
works in **team coordinates**: the own goal at ``x = -52.5``, attacking toward
``+x`` whichever side the team plays on, so a right-side team's flags are the
server's negated (:func:`landmarks_for`).  Angles are degrees, as in the
protocol.
"""

from __future__ import annotations

HALF_LENGTH = 52.5
HALF_WIDTH = 34.0
GOAL_HALF_WIDTH = 7.01
PENALTY_X = HALF_LENGTH - 16.5
PENALTY_HALF_WIDTH = 20.16
GOAL_AREA_X = HALF_LENGTH - 5.5
GOAL_AREA_HALF_WIDTH = 9.16
CENTER_CIRCLE_R = 9.15
#: the distance the opponents keep at a set play, plus a little for noise
SET_PLAY_CLEARANCE = 9.15


def _server_flags() -> dict[str, tuple[float, float]]:
    L, W, g = HALF_LENGTH, HALF_WIDTH, GOAL_HALF_WIDTH
    pa_x, pa_y = PENALTY_X, PENALTY_HALF_WIDTH
    out = {
        "f c": (0.0, 0.0), "f c t": (0.0, -W), "f c b": (0.0, W),
        "f r t": (L, -W), "f r b": (L, W), "f l t": (-L, -W), "f l b": (-L, W),
        "f g r b": (L, g), "g r": (L, 0.0), "f g r t": (L, -g),
        "f g l b": (-L, g), "g l": (-L, 0.0), "f g l t": (-L, -g),
        "f p r b": (pa_x, pa_y), "f p r c": (pa_x, 0.0), "f p r t": (pa_x, -pa_y),
        "f p l b": (-pa_x, pa_y), "f p l c": (-pa_x, 0.0), "f p l t": (-pa_x, -pa_y),
        "f t 0": (0.0, -W - 5.0), "f b 0": (0.0, W + 5.0),
        "f r 0": (L + 5.0, 0.0), "f l 0": (-L - 5.0, 0.0),
    }
    for d in (10, 20, 30, 40, 50):
        out[f"f t r {d}"] = (float(d), -W - 5.0)
        out[f"f t l {d}"] = (-float(d), -W - 5.0)
        out[f"f b r {d}"] = (float(d), W + 5.0)
        out[f"f b l {d}"] = (-float(d), W + 5.0)
    for d in (10, 20, 30):
        out[f"f r t {d}"] = (L + 5.0, -float(d))
        out[f"f r b {d}"] = (L + 5.0, float(d))
        out[f"f l t {d}"] = (-L - 5.0, -float(d))
        out[f"f l b {d}"] = (-L - 5.0, float(d))
    return out


#: flag and goal positions in the server's coordinates
SERVER_FLAGS: dict[str, tuple[float, float]] = _server_flags()

#: per line: (the server coordinate it fixes: "x" or "y", its value, the direction in degrees
#: from a point inside the pitch toward the line, perpendicular to it)
SERVER_LINES: dict[str, tuple[str, float, float]] = {
    "l l": ("x", -HALF_LENGTH, 180.0),
    "l r": ("x", HALF_LENGTH, 0.0),
    "l t": ("y", -HALF_WIDTH, -90.0),
    "l b": ("y", HALF_WIDTH, 90.0),
}


def landmarks_for(side: str) -> tuple[dict[str, tuple[float, float]], dict[str, tuple[str, float, float]]]:
    """Flag positions and lines in team coordinates for a team on ``side`` ("l" or "r")."""
    if side == "l":
        return dict(SERVER_FLAGS), dict(SERVER_LINES)
    flags = {name: (-x, -y) for name, (x, y) in SERVER_FLAGS.items()}
    lines = {name: (axis, -value, normal - 180.0 if normal > 0 else normal + 180.0)
             for name, (axis, value, normal) in SERVER_LINES.items()}
    return flags, lines


def in_pitch(x: float, y: float, margin: float = 0.0) -> bool:
    """Whether (x, y) lies inside the pitch shrunk by ``margin`` metres."""
    return abs(x) <= HALF_LENGTH - margin and abs(y) <= HALF_WIDTH - margin


def in_own_penalty_area(x: float, y: float, margin: float = 0.0) -> bool:
    """Whether team-coordinate (x, y) lies in the own penalty area (shrunk by ``margin``)."""
    return x <= -PENALTY_X - margin and abs(y) <= PENALTY_HALF_WIDTH - margin
