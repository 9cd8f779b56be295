"""A referee on a constructed game state, stepped as the world's step does it (spec §3), no physics.

The ball moves by its velocity each step (no decay, no noise) so crossings are
exact; players move only where a test puts them.  Hooks are called as physics
would call them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.field import STOPPAGE_MODES, PlayMode
from domains.soccer.server.referee import Referee
from domains.soccer.server.state import BALL, C_DASH, TYPE_FIELDS, GameState, player_index

PM = PlayMode
L1 = player_index(1, 1)  # left goalie


def lp(unum: int) -> int:
    return player_index(1, unum)


def rp(unum: int) -> int:
    return player_index(-1, unum)


def spread_positions() -> np.ndarray:
    """Left players in their half, right players in theirs, all far from the centre and the ball."""
    pos = np.zeros((22, 2))
    for k in range(11):
        pos[k] = (-15.0 - 2.5 * k, -25.0 + 5.0 * k)
        pos[11 + k] = (15.0 + 2.5 * k, -25.0 + 5.0 * k)
    return pos


def clock_step(state: GameState, analyse: Callable[[], None], move: Callable[[], None],
               turn: Callable[[], None] | None = None) -> None:
    """The middle of ``Stadium::step`` (spec §3): motion, the clock and ``analyse`` by play mode."""
    pm = state.play_mode
    if pm == PM.before_kick_off:
        if turn is not None:
            turn()
        state.stoppage += 1
        analyse()
    elif pm in STOPPAGE_MODES:
        state.ball_catcher = -1
        move()
        state.stoppage += 1
        analyse()
        if state.play_mode != pm:
            state.time += 1
            state.stoppage = 0
    elif pm != PM.time_over:
        move()
        state.time += 1
        state.stoppage = 0
        analyse()
    else:
        state.stoppage += 1


class Game:
    """State + referee, with the recover / first-kick-off callbacks recorded."""

    def __init__(self, seed: int = 0, enabled: bool = True, **param_values) -> None:
        self.params = ServerParams(**param_values)
        s = GameState()
        s.enabled[:] = True
        s.goalie[[lp(1), rp(1)]] = True
        s.team_names = ["LEFT", "RIGHT"]
        for col, name in enumerate(TYPE_FIELDS):
            # type 0 (defaults); only size, kickable margin and foul detection matter here
            s.ptype[:, col] = getattr(self.params, name, 1.0)
        s.pos[:22] = spread_positions()
        self.state = s
        self.recovered: list[int] = []
        self.first_kick_offs = 0
        self.half_times = 0
        self.ref = Referee(self.params, s, np.random.default_rng(seed), enabled=enabled,
                           recover=self.recovered.append, on_first_kick_off=self._first,
                           on_half_time=self._half_time)

    def _half_time(self) -> None:
        self.half_times += 1

    def _first(self) -> None:
        self.first_kick_offs += 1

    # --- driving -------------------------------------------------------------------------------

    def step(self, n: int = 1) -> None:
        """n simulator steps: clock and stoppage as Stadium::step, ball by its velocity, analyse."""
        for _ in range(n):
            clock_step(self.state, self.ref.analyse, self._move)
            self.state.dash_cycles[self.state.dash_cycles >= 0] -= 1

    def _move(self) -> None:
        s = self.state
        s.pos[BALL] += s.vel[BALL]
        if s.ball_catcher >= 0:  # a held ball stays in front of the goalie
            c = s.ball_catcher
            s.pos[BALL] = s.pos[c] + (0.3 + 0.085) * np.array(
                [np.cos(s.body_committed[c]), np.sin(s.body_committed[c])])

    def kick(self, i: int, vel=(0.0, 0.0), at_player: bool = True) -> None:
        """Player i kicks: the ball (put at his feet unless at_player=False) gets ``vel``."""
        s = self.state
        if at_player:
            s.pos[BALL] = s.pos[i] + (0.5, 0.0)
        s.vel[BALL] = vel
        s.ball_catcher = -1   # physics lets go of a held ball
        self.ref.kick_taken(i, float(np.hypot(*vel)))

    def catch(self, i: int) -> None:
        """A successful catch as physics reports it (``Stadium::ballCaught``)."""
        s = self.state
        s.referee_said.append("goalie_catch_ball_" + ("l" if i < 11 else "r"))
        self.ref.ball_touched(i)
        self.ref.ball_caught(i)
        if s.play_mode in (PM.free_kick_l, PM.free_kick_r):
            s.ball_catcher = i

    def punch(self, i: int) -> None:
        """A failed catch that bounced the ball (``Stadium::ballPunched``)."""
        self.ref.ball_touched(i)
        self.ref.ball_punched(i)

    def dash(self, i: int) -> None:
        """What a dash leaves behind for the referee: the dash count and ``dashed()``."""
        self.state.counts[i, C_DASH] += 1
        self.state.dash_cycles[i] = 1

    def play_on(self) -> None:
        self.state.play_mode = PM.play_on

    def said(self) -> list[str]:
        out = list(self.state.referee_said)
        self.state.referee_said.clear()
        return out

    def put_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        self.state.pos[BALL] = (x, y)
        self.state.vel[BALL] = (vx, vy)
