"""Play modes as a player reads them from the referee: whose set play, what kind.

The referee says the server's mode names (``kick_in_l``, ``goal_r_2``,
``half_time``); :func:`read_referee` turns a message into the mode the game
is in.  :class:`Mode` answers the questions a team asks every cycle: is the
ball in play, is it our set play or theirs, must we keep 9.15 m away.
"""

from __future__ import annotations

#: set plays: the side at the end takes the kick
SET_PLAYS = ("kick_off", "kick_in", "free_kick", "corner_kick", "goal_kick",
             "indirect_free_kick", "penalty_kick")
#: stoppages after an offence by the side at the end; the other side gets a free kick
OFFENCES = ("offside", "foul_charge", "foul_push", "back_pass", "free_kick_fault",
            "catch_fault", "illegal_defense", "foul_multiple_attack", "foul_ballout")

_KINDS: dict[str, tuple[str, str]] = {}
for _k in SET_PLAYS + OFFENCES + ("goal",):
    for _s in ("l", "r"):
        _KINDS[f"{_k}_{_s}"] = (_k, _s)
_PLAIN = {"before_kick_off", "play_on", "time_over", "drop_ball", "first_half_over", "pause"}


def read_referee(message: str) -> tuple[str, int | None] | None:
    """The play mode a referee ``message`` starts and, for goals, the scorer's new score.

    ``None`` for messages that do not change the mode (``foul_l``, cards, ...).
    """
    if message.startswith("goal_") and message.count("_") == 2:
        mode, _, n = message.rpartition("_")
        return mode, int(n) if n.isdigit() else None
    if message in ("half_time", "time_extended"):
        return "before_kick_off", None
    if message in ("time_up", "time_up_without_a_team"):
        return "time_over", None
    if message == "drop_ball":
        return "play_on", None  # the ball is dropped and play goes on at once
    if message in _KINDS or message in _PLAIN:
        return message, None
    return None


class Mode:
    """The current play mode seen from one team (``side`` "l" or "r")."""

    __slots__ = ("name", "kind", "ours", "since")

    def __init__(self, name: str, side: str, since: int = 0) -> None:
        self.name = name
        self.since = since  #: the step (sensation count) the mode began
        kind_side = _KINDS.get(name)
        if kind_side is None:
            self.kind, self.ours = name, None
        else:
            kind, s = kind_side
            self.kind = kind
            # a set play belongs to its side; after an offence the other side kicks
            self.ours = (s == side) != (kind in OFFENCES)

    @property
    def play_on(self) -> bool:
        return self.kind == "play_on"

    @property
    def before_kick_off(self) -> bool:
        """Players may ``move``: before kick-off and after a goal."""
        return self.kind in ("before_kick_off", "goal")

    @property
    def our_set_play(self) -> bool:
        """We take the next kick (a set play of ours, or a stoppage after their offence)."""
        return self.kind in SET_PLAYS + OFFENCES and bool(self.ours)

    @property
    def their_set_play(self) -> bool:
        """They take the next kick: keep 9.15 m from the ball."""
        return self.kind in SET_PLAYS + OFFENCES and self.ours is False

    @property
    def stopped(self) -> bool:
        """The ball is dead for now (an offence is being punished, a goal, time over)."""
        return self.kind in OFFENCES or self.kind in ("goal", "time_over", "first_half_over")

    def __repr__(self) -> str:
        return f"Mode({self.name!r}, ours={self.ours})"
