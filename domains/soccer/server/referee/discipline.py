"""The goalie's hands and fouls: back pass, catch fault, legal catch, tackle fouls and cards.

``CatchRef`` and ``FoulRef`` with ``Referee::checkFoul`` (``src/referee.cpp``).
"""

from __future__ import annotations

import math

import numpy as np

from domains.soccer.server.field import PlayMode
from domains.soccer.server.referee import placement
from domains.soccer.server.referee.base import CLEAR_PLAYER_TIME, STOPPAGE_WAIT, SubReferee
from domains.soccer.server.referee.modes import GOAL_MODES, PENALTY_MODES, PM
from domains.soccer.server.state import (
    BACK_PASS,
    BALL,
    FOUL_CHARGED,
    LEFT,
    RIGHT,
    SIDES,
    TYPE_FIELDS,
    side_of,
)

_FOUL_DETECT = TYPE_FIELDS.index("foul_detect_probability")


def _normalize(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


class CatchRef(SubReferee):
    """Catches: outside the own penalty area a catch fault, after a teammate's kick a back pass.

    A legal catch gives the goalie's side a free kick with the ball held; if
    the goalie carries the held ball out of his penalty area it is a catch
    fault.  Faults stop play 30 cycles, then a free kick (catch fault) or an
    indirect free kick (back pass) for the opponents.
    """

    def __init__(self, ref) -> None:
        super().__init__(ref)
        self.last_back_passer: int | None = None
        self.before_last_back_passer: int | None = None
        self.last_back_passer_time = 0
        self.team_touched = {LEFT: False, RIGHT: False}
        self.after_back_pass_time = 0
        self.after_catch_fault_time = 0

    def _mark_touch(self, i: int) -> bool:
        self.team_touched[side_of(i)] = True
        if self.team_touched[LEFT] and self.team_touched[RIGHT]:
            self.last_back_passer = None
            self.before_last_back_passer = None
            return True
        return False

    def kick_taken(self, i: int, accel_r: float) -> None:
        if self._mark_touch(i):
            return
        if self.last_back_passer != i:
            self.before_last_back_passer = self.last_back_passer
            self.last_back_passer = i
        self.last_back_passer_time = self.state.time

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None:
        self.kick_taken(i, accel_r)

    def ball_touched(self, i: int) -> None:
        self._mark_touch(i)

    def _handling_fault(self, i: int) -> bool:
        s = self.state
        if (s.play_mode not in GOAL_MODES and s.play_mode != PM.time_over
                and not placement.in_penalty_area(side_of(i), s.pos[BALL], self.ref.ball_size)):
            self._call_catch_fault(side_of(i), s.pos[BALL].copy())
            return True
        return False

    def _back_pass_checked(self, i: int) -> bool:
        """Whether the last kick was a teammate's (back-pass rules apply to this catch)."""
        s = self.state
        return (self.params.back_passes and s.play_mode not in GOAL_MODES
                and s.play_mode != PM.time_over and self.last_back_passer is not None
                and side_of(self.last_back_passer) == side_of(i))

    def _own_dribble(self, i: int) -> bool:
        # the goalie kicked it last himself, after an opponent had played it
        b = self.before_last_back_passer
        return self.last_back_passer == i and b is not None and side_of(b) != side_of(i)

    def ball_caught(self, i: int) -> None:
        s = self.state
        if s.play_mode in PENALTY_MODES or self._handling_fault(i):
            return
        if self._back_pass_checked(i):
            b = self.before_last_back_passer
            same_cycle = (s.time == self.last_back_passer_time
                          and (b is None or side_of(b) != side_of(i)))
            if not self._own_dribble(i) and not same_cycle:
                self.ref.set_player_state(self.last_back_passer, BACK_PASS)
                self._call_back_pass(side_of(i))
                return
        self.last_back_passer = None
        self.before_last_back_passer = None
        self.ref.award_free_kick(side_of(i), s.pos[BALL].copy())

    def ball_punched(self, i: int) -> None:
        s = self.state
        if s.play_mode in PENALTY_MODES or self._handling_fault(i):
            return
        if s.time != self.last_back_passer_time and self._back_pass_checked(i):
            if not self._own_dribble(i):
                self.ref.set_player_state(self.last_back_passer, BACK_PASS)
                self._call_back_pass(side_of(i))
            return
        self.last_back_passer = None
        self.before_last_back_passer = None

    def analyse(self) -> None:
        s, ref = self.state, self.ref
        pm = s.play_mode
        self.team_touched[LEFT] = self.team_touched[RIGHT] = False
        if pm in PENALTY_MODES:
            return
        if pm in (PM.back_pass_l, PM.back_pass_r):
            offender = LEFT if pm == PM.back_pass_l else RIGHT
            self.after_back_pass_time += 1
            self.wait_then_restart(self.after_back_pass_time, offender,
                                   PM.indirect_free_kick_r if offender == LEFT
                                   else PM.indirect_free_kick_l)
            return
        if pm in (PM.catch_fault_l, PM.catch_fault_r):
            offender = LEFT if pm == PM.catch_fault_l else RIGHT
            self.after_catch_fault_time += 1
            self.wait_then_restart(self.after_catch_fault_time, offender,
                                   PM.free_kick_r if offender == LEFT else PM.free_kick_l)
            return
        c = s.ball_catcher
        if (c >= 0 and pm not in GOAL_MODES and pm != PM.time_over
                and not placement.in_penalty_area(side_of(c), s.pos[BALL], ref.ball_size)):
            # the goalie carried the held ball out of his area
            self._call_catch_fault(side_of(c), s.pos[BALL].copy())

    def play_mode_change(self, pm: PlayMode) -> None:
        if pm != PM.play_on:
            self.last_back_passer = None
            self.before_last_back_passer = None
        # (the server resets these timers only for the left modes, a typo; the calls below
        # reset them for both sides anyway)
        if pm in (PM.back_pass_l, PM.back_pass_r):
            self.ref.clear_ball_catcher()
            self.after_back_pass_time = 0
        elif pm in (PM.catch_fault_l, PM.catch_fault_r):
            self.ref.clear_ball_catcher()
            self.after_catch_fault_time = 0

    def _call_back_pass(self, side: int) -> None:
        s = self.state
        pos = placement.move_out_of_goal_area(side, placement.truncate_to_pitch(s.pos[BALL]))
        self.ref.clear_ball_catcher()
        if side == LEFT:
            self.ref.place_ball(pos, RIGHT, PM.back_pass_l)
        else:
            self.ref.place_ball(pos, LEFT, PM.back_pass_r)
        self.last_back_passer = None
        self.after_back_pass_time = 0

    def _call_catch_fault(self, side: int, pos: np.ndarray) -> None:
        pos = placement.move_out_of_penalty(side, placement.truncate_to_pitch(pos))
        self.ref.clear_ball_catcher()
        if side == LEFT:
            self.ref.place_ball(pos, RIGHT, PM.catch_fault_l)
        else:
            self.ref.place_ball(pos, LEFT, PM.catch_fault_r)
        self.after_catch_fault_time = 0


class FoulRef(SubReferee):
    """Tackle fouls (``FoulRef`` with ``Referee::checkFoul``).

    For each opponent of the tackler who can kick the ball: an intentional
    tackle (``foul``) freezes him (``FOUL_CHARGED``, ``foul_cycles``) and is
    detected with the tackler's ``foul_detect_probability``; a detected
    intentional foul on a player who dashed, stands between tackler and ball
    (in front, within the sum of sizes sideways) and faces within 90 degrees of
    the tackle's direction is a yellow card (red with ``red_card_probability``).
    An unintentional tackle is a foul only in that geometric case, detected
    with the same probability.  A foul stops play 30 cycles (``foul_charge_S``),
    then a free kick for the other side, indirect in the fouling side's
    penalty area.  A second yellow card is a red card; a red card sends the
    player off (disabled, beside the pitch).
    """

    def __init__(self, ref) -> None:
        super().__init__(ref)
        self.after_foul_time = 0

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None:
        if self.state.play_mode in PENALTY_MODES or self.params.keepaway:
            return
        charge, yellow, red = self._check_foul(i, foul)
        if red:
            self._call_foul(i)
            self.ref.red_card(i)
        elif yellow:
            self._call_foul(i)
            self.ref.yellow_card(i)
        elif charge:
            self._call_foul(i)

    def _check_foul(self, tackler: int, foul: bool) -> tuple[bool, bool, bool]:
        s, rng = self.state, self.ref.rng
        detect_p = float(s.ptype[tackler, _FOUL_DETECT])
        red_p = self.params.red_card_probability
        ball = s.pos[BALL]
        rel_ball = ball - s.pos[tackler]
        ball_dist2 = float(rel_ball @ rel_ball)
        ball_angle = math.atan2(rel_ball[1], rel_ball[0])
        sizes = placement.player_sizes(s)
        charge = yellow = red = False
        victims = (s.enabled & (SIDES != side_of(tackler))
                   & placement.kickable(s, self.ref.ball_size))
        for j in np.flatnonzero(victims):
            pre_check = False
            if foul:
                s.foul_cycles[j] = self.params.foul_cycles
                s.command_done[j] = True
                s.flags[j] |= FOUL_CHARGED
                if rng.random() < detect_p:
                    pre_check = charge = True
            if s.dash_cycles[j] < 0:
                continue  # he did not dash: no contact
            rel = s.pos[j] - s.pos[tackler]
            if float(rel @ rel) > ball_dist2:
                continue  # further away than the ball
            c, sn = math.cos(-ball_angle), math.sin(-ball_angle)
            along, across = rel[0] * c - rel[1] * sn, rel[0] * sn + rel[1] * c
            if along < 0.0 or abs(across) > sizes[j] + sizes[tackler]:
                continue  # behind the tackler, or off to the side
            if abs(_normalize(s.body_committed[j] - ball_angle)) > math.pi / 2:
                continue  # not facing the ball's direction
            if foul:
                if pre_check:
                    yellow = True
                    if rng.random() < red_p:
                        yellow, red = False, True
            elif rng.random() < detect_p:
                charge = True
                if rng.random() < red_p:
                    yellow = True
        return charge, yellow, red

    def _call_foul(self, tackler: int) -> None:
        s, ref = self.state, self.ref
        pos = placement.move_out_of_goal_area(0, placement.truncate_to_pitch(s.pos[tackler]))
        ref.clear_ball_catcher()
        if side_of(tackler) == LEFT:
            pos = placement.move_out_of_penalty(RIGHT, pos)
            ref.place_ball(pos, RIGHT, PM.foul_charge_l)
        else:
            pos = placement.move_out_of_penalty(LEFT, pos)
            ref.place_ball(pos, LEFT, PM.foul_charge_r)
        ref.punish_foul(tackler)
        self.after_foul_time = 0

    def analyse(self) -> None:
        s, ref = self.state, self.ref
        pm = s.play_mode
        if pm in PENALTY_MODES:
            return
        if pm in (PM.foul_charge_l, PM.foul_push_l):
            offender = LEFT
        elif pm in (PM.foul_charge_r, PM.foul_push_r):
            offender = RIGHT
        else:
            return
        self.after_foul_time += 1
        if self.after_foul_time > STOPPAGE_WAIT - CLEAR_PLAYER_TIME:
            ref.clear_players_from_ball(offender)
        if self.after_foul_time > STOPPAGE_WAIT:
            # indirect if the ball (at the foul) is in the fouling side's penalty area
            indirect = placement.in_penalty_area(offender, s.pos[BALL], ref.ball_size)
            if offender == LEFT:
                ref.change_mode(PM.indirect_free_kick_r if indirect else PM.free_kick_r)
            else:
                ref.change_mode(PM.indirect_free_kick_l if indirect else PM.free_kick_l)

    def play_mode_change(self, pm: PlayMode) -> None:
        if pm in (PM.foul_charge_l, PM.foul_charge_r, PM.foul_push_l, PM.foul_push_r):
            self.after_foul_time = 0
