"""The interface every rule referee implements; the hooks do nothing unless a rule overrides them."""

from __future__ import annotations

from typing import TYPE_CHECKING

from domains.soccer.server.field import PlayMode

if TYPE_CHECKING:
    from domains.soccer.server.referee.core import Referee

#: a foul, fault or offside stops play this many cycles before the free kick ...
STOPPAGE_WAIT = 30
#: ... and the offending side is kept away from the ball in its last cycles
CLEAR_PLAYER_TIME = 5


class SubReferee:
    """One rule referee: hooks do nothing unless a rule overrides them."""

    def __init__(self, ref: Referee) -> None:
        self.ref = ref
        self.state = ref.state
        self.params = ref.params

    def analyse(self) -> None: ...

    def play_mode_change(self, pm: PlayMode) -> None: ...

    def ball_touched(self, i: int) -> None: ...

    def kick_taken(self, i: int, accel_r: float) -> None: ...

    def failed_kick(self, i: int) -> None: ...

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None: ...

    def failed_tackle(self, i: int, foul: bool) -> None: ...

    def ball_caught(self, i: int) -> None: ...

    def ball_punched(self, i: int) -> None: ...

    def wait_then_restart(self, waited: int, offender: int, restart: PlayMode) -> None:
        """A stoppage's cycle ``waited`` (1, 2, ...): keep ``offender`` away late, then restart."""
        if waited > STOPPAGE_WAIT - CLEAR_PLAYER_TIME:
            self.ref.clear_players_from_ball(offender)
        if waited > STOPPAGE_WAIT:
            self.ref.change_mode(restart)
