"""Kick-off positions of a plain 4-4-2, in the server's own-side coordinates.

Own-side coordinates are what ``(move X Y)`` takes: x negative in one's own
half whichever side the team plays on (the server mirrors right players).
"""

from __future__ import annotations

#: (x, y) for unums 1..11: goalie, four defenders, four midfielders, two forwards.
KICK_OFF_442: tuple[tuple[float, float], ...] = (
    (-50.0, 0.0),
    (-36.0, -20.0), (-38.0, -7.0), (-38.0, 7.0), (-36.0, 20.0),
    (-20.0, -22.0), (-22.0, -7.0), (-22.0, 7.0), (-20.0, 22.0),
    (-5.0, -8.0), (-5.0, 8.0),
)


def kick_off_position(unum: int) -> tuple[float, float]:
    """Where player ``unum`` (1..11) stands at kick-off."""
    return KICK_OFF_442[unum - 1]
