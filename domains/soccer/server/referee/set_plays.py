"""Set plays (``FreeKickRef``): taking them, free-kick faults, the 9.15 m rule, goal kicks, drop balls."""

from __future__ import annotations

from domains.soccer.server.field import PlayMode
from domains.soccer.server.referee import placement
from domains.soccer.server.referee.base import SubReferee
from domains.soccer.server.referee.modes import (
    DEAD_MODES,
    GOAL_KICKS,
    NO_CLEARING_MODES,
    PENALTY_MODES,
    PM,
    SET_PLAYS,
)
from domains.soccer.server.state import BALL, C_DASH, FREE_KICK_FAULT, LEFT, RIGHT, side_of


class FreeKickRef(SubReferee):
    """Set plays: a kick starts play_on; the taker may not play the ball again after dashing.

    A set play not taken within ``drop_ball_time`` cycles ends in a drop ball.
    While it waits, the defending side is kept 9.15 m from the ball (5.5 m
    variants, see :func:`placement.clear_distance`).  In a goal kick the
    opponents stay out of the penalty area, the kick is in play once the ball
    leaves the area, and an opponent touching the ball inside has it retaken.
    """

    def __init__(self, ref) -> None:
        super().__init__(ref)
        #: cycles left before a drop ball (-1: no set play waiting)
        self.timer = -1
        self.kick_taken_flag = False
        self.kick_taker: int | None = None
        self.kick_taker_dashes = 0
        self.goal_kick_count = 0
        self.after_free_kick_fault_time = 0

    def _dashes(self, i: int) -> int:
        return int(self.state.counts[i, C_DASH])

    def _take(self, i: int) -> None:
        self.kick_taken_flag = True
        self.kick_taker = i
        self.kick_taker_dashes = self._dashes(i)

    def _fault(self, i: int) -> None:
        self.ref.set_player_state(i, FREE_KICK_FAULT)
        self._call_free_kick_fault(side_of(i), self.state.pos[BALL].copy())

    def kick_taken(self, i: int, accel_r: float) -> None:
        s, p, ref = self.state, self.params, self.ref
        pm = s.play_mode
        if pm in PENALTY_MODES:
            return
        if pm in GOAL_KICKS:
            kicker_side = LEFT if pm == PM.goal_kick_l else RIGHT
            if side_of(i) != kicker_side:
                # an opponent played the ball inside the penalty area: retake
                ref.award_goal_kick(-side_of(i), s.pos[BALL].copy())
                self.goal_kick_count = -1
                self.kick_taken_flag = False
                return
            if self.kick_taken_flag and self.kick_taker is not None:
                # the ball was played again before it left the penalty area
                if i != self.kick_taker:
                    if p.proper_goal_kicks:
                        ref.award_goal_kick(side_of(self.kick_taker), s.pos[BALL].copy())
                elif self.kick_taker_dashes != self._dashes(self.kick_taker):
                    if p.free_kick_faults:
                        self._fault(self.kick_taker)
                    elif p.proper_goal_kicks:
                        ref.award_goal_kick(side_of(self.kick_taker), s.pos[BALL].copy())
            self._take(i)
        elif pm in (PM.offside_l, PM.offside_r):
            pass
        elif pm != PM.play_on:
            self._take(i)
            ref.change_mode(PM.play_on)
        elif self.kick_taken_flag:
            if self.kick_taker == i and p.free_kick_faults:
                if self._dashes(i) > self.kick_taker_dashes:
                    self._fault(i)
            else:
                self.kick_taken_flag = False

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None:
        self.kick_taken(i, accel_r)

    def ball_touched(self, i: int) -> None:
        s, ref = self.state, self.ref
        pm = s.play_mode
        if (pm == PM.goal_kick_l and side_of(i) != LEFT) or (
                pm == PM.goal_kick_r and side_of(i) != RIGHT):
            ref.award_goal_kick(-side_of(i), s.pos[BALL].copy())
            self.goal_kick_count = -1
            self.kick_taken_flag = False
            return
        if self.kick_taken_flag:
            if self.kick_taker == i and self.params.free_kick_faults:
                if self._dashes(i) > self.kick_taker_dashes:
                    self._fault(i)
                # else: he only bumped into the ball, no dash into it
            else:
                self.kick_taken_flag = False

    def analyse(self) -> None:
        s, p, ref = self.state, self.params, self.ref
        pm = s.play_mode
        if pm in PENALTY_MODES:
            return
        if pm in (PM.free_kick_fault_l, PM.free_kick_fault_r):
            offender = LEFT if pm == PM.free_kick_fault_l else RIGHT
            self.after_free_kick_fault_time += 1
            self.wait_then_restart(self.after_free_kick_fault_time, offender,
                                   PM.free_kick_r if offender == LEFT else PM.free_kick_l)
            return
        if pm in (PM.back_pass_l, PM.back_pass_r, PM.catch_fault_l, PM.catch_fault_r):
            return  # CatchRef's
        if pm in GOAL_KICKS:
            placement.place_players_for_goal_kick(s, pm)
            placement.place_players_in_field(s)
            if not placement.in_penalty_area(0, s.pos[BALL], ref.ball_size):
                ref.change_mode(PM.play_on)
            elif self.kick_taken_flag and p.proper_goal_kicks:
                v = s.vel[BALL]
                if (v[0] * v[0] + v[1] * v[1]) ** 0.5 < p.stopped_ball_vel:
                    if self.goal_kick_count >= p.max_goal_kicks:
                        ref.award_free_kick(-side_of(self.kick_taker), s.pos[BALL].copy())
                    else:
                        ref.award_goal_kick(side_of(self.kick_taker), s.pos[BALL].copy())
            else:
                self._count_down()
            return
        if pm != PM.play_on and pm not in DEAD_MODES:
            v = s.vel[BALL]
            if v[0] != 0.0 or v[1] != 0.0:
                ref.change_mode(PM.play_on)
        placement.place_players_in_field(s)
        if pm not in NO_CLEARING_MODES:
            ref.clear_players_from_ball(-ref.kick_off_side)
        if pm in SET_PLAYS:
            self._count_down()

    def _count_down(self) -> None:
        if self.timer > -1:
            self.timer -= 1
        if self.timer == 0:
            self.ref.award_drop_ball(self.state.pos[BALL].copy())

    def play_mode_change(self, pm: PlayMode) -> None:
        ref = self.ref
        if pm != PM.play_on:
            self.kick_taken_flag = False
        if pm in (PM.kick_off_l, PM.kick_in_l, PM.free_kick_l, PM.indirect_free_kick_l,
                  PM.corner_kick_l, PM.goal_kick_l):
            ref.clear_players_from_ball(RIGHT)
        elif pm in (PM.kick_off_r, PM.kick_in_r, PM.free_kick_r, PM.indirect_free_kick_r,
                    PM.corner_kick_r, PM.goal_kick_r):
            ref.clear_players_from_ball(LEFT)
        elif pm == PM.drop_ball:
            ref.clear_players_from_ball(0)
        if pm in GOAL_KICKS:
            self.timer = self.params.drop_ball_time
            # the server compares with the mode already changed to pm: always a repeat
            self.goal_kick_count += 1
        else:
            self.goal_kick_count = 0
        if pm in SET_PLAYS:
            self.timer = self.params.drop_ball_time
        if pm not in SET_PLAYS and pm not in GOAL_KICKS:
            self.timer = -1
        if pm in (PM.free_kick_fault_l, PM.free_kick_fault_r):
            ref.clear_ball_catcher()
            self.after_free_kick_fault_time = 0

    def _call_free_kick_fault(self, side: int, pos) -> None:
        pos = placement.move_out_of_penalty(side, placement.truncate_to_pitch(pos))
        self.ref.clear_ball_catcher()
        if side == LEFT:
            self.ref.place_ball(pos, RIGHT, PM.free_kick_fault_l)
        else:
            self.ref.place_ball(pos, LEFT, PM.free_kick_fault_r)
        self.after_free_kick_fault_time = 0
