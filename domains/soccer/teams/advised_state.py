"""The game as one player believes it, in the form CLang conditions are evaluated on.

:class:`ModelState` implements :class:`domains.soccer.clang.state.GameState`
from a player's :class:`~domains.soccer.player.world.WorldModel` -- never
from the server's state -- so ``(bpos R)``, ``(ppos our {2 3} 1 2 R)``,
``(bowner opp {0})``, ``(playm fk_our)``, ``(time > 3000)`` or
``(goal_diff < 0)`` are true when *this player* thinks so:

* ``time`` is the server's game time as ``sense_body`` reports it;
* the play mode is the last the referee announced, in CLang's names;
* the ball is where the model has it (seen or predicted; the centre spot
  before it was ever seen);
* players are the model's tracks whose uniform number the server has shown
  (within about 20-40 m) and that were seen within :data:`PLAYER_MAX_AGE`
  steps, plus the player itself; players seen without a number are not in
  any set, so a ``ppos`` count can be low far from the player;
* the ball owner is the player (this one included) nearest to the ball
  within :data:`OWNER_DISTANCE` metres, if its number is known; nobody when
  the ball has not been seen for :data:`BALL_MAX_AGE` steps.

Team coordinates are CLang's: metres from the centre, ``+x`` toward the
opponent goal.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from domains.soccer.clang.ast import Team
from domains.soccer.clang.state import Position, clang_play_mode
from domains.soccer.player.world import WorldModel

#: players seen within this many steps are on the field for conditions
PLAYER_MAX_AGE = 30
#: a player this near the ball (metres, by the model) owns it
OWNER_DISTANCE = 1.5
#: a ball not seen for this many steps has no owner
BALL_MAX_AGE = 5


class ModelState:
    """A :class:`~domains.soccer.clang.state.GameState` read off one player's world model
    (see the module docstring); built once per cycle."""

    def __init__(self, wm: WorldModel) -> None:
        self.time = wm.time
        self.play_mode = clang_play_mode(wm.mode.name, wm.side)  # type: ignore[arg-type]
        self.our_goals, self.opp_goals = wm.score
        self.ball: Position = (wm.ball.x, wm.ball.y)
        me = wm.me
        ours: dict[int, Position] = {wm.unum: (me.x, me.y)}
        opps: dict[int, Position] = {}
        for t in wm.players:
            if t.unum is None or t.seen_at < wm.step - PLAYER_MAX_AGE:
                continue
            if t.ours:
                ours.setdefault(t.unum, (t.x, t.y))
            elif t.ours is False:
                opps[t.unum] = (t.x, t.y)
        self._players: dict[str, dict[int, Position]] = {"our": ours, "opp": opps}
        self.ball_owner = self._owner(wm)

    def _owner(self, wm: WorldModel) -> tuple[Team, int] | None:
        if wm.ball_age() > BALL_MAX_AGE:
            return None
        if wm.kickable():
            return "our", wm.unum
        bx, by = self.ball
        best, owner = OWNER_DISTANCE, None
        for team in ("our", "opp"):
            for unum, (x, y) in self._players[team].items():
                d = math.hypot(x - bx, y - by)
                if d < best:
                    best, owner = d, (team, unum)
        return owner  # type: ignore[return-value]

    def players(self, team: Team) -> Mapping[int, Position]:
        """Positions by uniform number of ``team``'s players the model knows."""
        return self._players[team]
