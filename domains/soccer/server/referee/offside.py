"""Offside (``OffsideRef``): candidates at every kick, the call when a candidate plays the ball."""

from __future__ import annotations

import numpy as np

from domains.soccer.server.field import PlayMode
from domains.soccer.server.referee import placement
from domains.soccer.server.referee.base import CLEAR_PLAYER_TIME, STOPPAGE_WAIT, SubReferee
from domains.soccer.server.referee.modes import NEUTRAL, PENALTY_MODES, PM
from domains.soccer.server.state import BALL, LEFT, N_PLAYERS, RIGHT, SIDES, side_of

_NO_OFFSIDE_RESTARTS = frozenset({
    PM.goal_kick_l, PM.goal_kick_r, PM.kick_in_l, PM.kick_in_r, PM.corner_kick_l, PM.corner_kick_r,
})


def offside_line(state, kicker_side: int) -> float:
    """The offside line for ``kicker_side``'s attack: the second-last opponent or the ball.

    As the server computes it, the two deepest opponents start at x = 0, so the
    line is never behind the half-way line; the ball wins when it is further forward.
    """
    opp = state.enabled & (SIDES == -kicker_side)
    depth = np.sort(np.concatenate([state.pos[:N_PLAYERS, 0][opp] * kicker_side, [0.0, 0.0]]))
    second = depth[-2]
    ball = state.pos[BALL][0] * kicker_side
    return float(max(second, ball) * kicker_side)


class OffsideRef(SubReferee):
    """Offside as ``OffsideRef`` does it (``use_offside``).

    At each kick, tackle or touch by side S the teammates beyond the offside
    line (other than the kicker) become candidates, remembered at (line, their
    y).  Not at goal kicks, kick-ins and corners.  A candidate who then plays
    the ball (or misses a kick within ``offside_active_area_size``) is called
    offside: ``offside_S``, a free kick for the other side after 30 cycles.
    Two kicks in the same cycle cancel the marks.
    """

    def __init__(self, ref) -> None:
        super().__init__(ref)
        self.last_kick_time = -1
        self.last_kick_stoppage = -1
        self.last_kick_accel_r = 0.0
        self.last_kicker_side = NEUTRAL
        #: player index -> offside position (line x, player's y)
        self.candidates: dict[int, np.ndarray] = {}
        self.offside_pos = np.zeros(2)
        self.after_offside_time = 0

    def kick_taken(self, i: int, accel_r: float) -> None:
        self._set_offside_mark(i, accel_r)

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None:
        self._set_offside_mark(i, accel_r)

    def ball_touched(self, i: int) -> None:
        self._set_offside_mark(i, 0.0)

    def failed_kick(self, i: int) -> None:
        self._check_intentional_action(i)

    def failed_tackle(self, i: int, foul: bool) -> None:
        self._check_intentional_action(i)

    def _check_intentional_action(self, i: int) -> None:
        if not self.params.use_offside:
            return
        pos = self.candidates.get(i)
        if pos is None:
            return
        d = self.state.pos[i] - self.state.pos[BALL]
        if d[0] * d[0] + d[1] * d[1] < self.params.offside_active_area_size ** 2:
            self.offside_pos = pos
            self._call_offside()

    def analyse(self) -> None:
        p, s, ref = self.params, self.state, self.ref
        if not p.use_offside:
            return
        pm = s.play_mode
        if pm in PENALTY_MODES:
            return
        if pm in (PM.before_kick_off, PM.kick_off_l, PM.kick_off_r):
            if p.forbid_kick_off_offside:
                ref.place_players_in_their_field()
            return
        if pm in (PM.offside_l, PM.offside_r):
            offender = LEFT if pm == PM.offside_l else RIGHT
            self.after_offside_time += 1
            if self.after_offside_time > STOPPAGE_WAIT - CLEAR_PLAYER_TIME:
                ref.clear_players_from_ball(offender)
            placement.check_players_after_offside(s, offender, self.offside_pos,
                                                  p.offside_kick_margin)
            if self.after_offside_time > STOPPAGE_WAIT:
                ref.change_mode(PM.free_kick_r if offender == LEFT else PM.free_kick_l)
            return
        if pm != PM.play_on:
            self.candidates.clear()

    def play_mode_change(self, pm: PlayMode) -> None:
        if pm != PM.play_on:
            self.candidates.clear()

    def _set_offside_mark(self, i: int, accel_r: float) -> None:
        s = self.state
        if not self.params.use_offside:
            return
        if self.last_kick_time == s.time and self.last_kick_stoppage == s.stoppage:
            # two plays of the ball in one cycle: nobody is marked
            self.last_kicker_side = NEUTRAL
            self.candidates.clear()
            return
        if self.last_kick_time != s.time:
            self.last_kick_accel_r = 0.0
        self.last_kick_time = s.time
        self.last_kick_stoppage = s.stoppage
        if self.last_kick_accel_r < accel_r:
            self.last_kicker_side = side_of(i)
            self.last_kick_accel_r = accel_r
        if i in self.candidates:
            self.offside_pos = self.candidates[i]
            self._call_offside()
            return
        self.candidates.clear()
        if s.play_mode in _NO_OFFSIDE_RESTARTS:
            return
        side = side_of(i)
        line = offside_line(s, side)
        beyond = s.enabled & (SIDES == side) & (s.pos[:N_PLAYERS, 0] * side > line * side)
        beyond[i] = False
        for j in np.flatnonzero(beyond):
            self.candidates[int(j)] = np.array([line, s.pos[j, 1]])

    def _call_offside(self) -> None:
        s, ref = self.state, self.ref
        if s.play_mode in PENALTY_MODES or self.last_kicker_side == NEUTRAL:
            return
        spot = placement.offside_ball_spot(self.offside_pos, self.params.ckick_margin)
        if self.last_kicker_side == LEFT:
            ref.place_ball(spot, RIGHT, PM.offside_l)
        else:
            ref.place_ball(spot, LEFT, PM.offside_r)
        ref.clear_ball_catcher()
        self.candidates.clear()
        placement.place_players_in_field(s)
        self.after_offside_time = 0
