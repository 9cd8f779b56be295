"""The clock, the stuck ball, goals and the ball leaving the pitch (TimeRef, BallStuckRef, TouchRef)."""

from __future__ import annotations

import numpy as np

from domains.soccer.server.field import PITCH_HALF_LENGTH, PITCH_HALF_WIDTH, PlayMode
from domains.soccer.server.referee import placement
from domains.soccer.server.referee.base import SubReferee
from domains.soccer.server.referee.modes import (
    DEAD_MODES,
    GOAL_MODES,
    INDIRECT_FREE_KICKS,
    PENALTY_MODES,
    PM,
    side_str,
)
from domains.soccer.server.state import BALL, LEFT, RIGHT, side_of

AFTER_GOAL_WAIT = 50


class TimeRef(SubReferee):
    """Half time, the end of normal time, extra time and time over (``TimeRef::analyse``).

    Penalty shoot-outs are not built: when extra time ends level and
    ``penalty_shoot_outs`` is on, the game ends ``time_up`` as if it were off.
    """

    def __init__(self, ref) -> None:
        super().__init__(ref)
        #: halves finished so far (the server's static ``s_half_time_count``)
        self.half_time_count = 0

    def analyse(self) -> None:
        s, p, ref = self.state, self.params, self.ref
        if s.play_mode in DEAD_MODES:
            return
        half = ref.half_time
        if half <= 0:
            return
        normal = half * p.nr_normal_halfs
        maximum = normal + ref.extra_half_time * p.nr_extra_halfs
        level = s.score[0] == s.score[1]
        if s.time >= maximum:
            self._time_up()
        elif s.time >= normal:
            extra_count = self.half_time_count + 1 - p.nr_normal_halfs
            if not (ref.team_enabled(LEFT) and ref.team_enabled(RIGHT)):
                ref.say("time_up_without_a_team")
                ref.change_mode(PM.time_over)
            elif p.golden_goal and not level:
                self._time_up()
            elif s.time >= normal + ref.extra_half_time * extra_count:
                if extra_count == 0 and not level:
                    self._time_up()
                else:
                    self.half_time_count += 1
                    ref.say("time_extended")
                    self._next_half()
        elif s.time >= half * (self.half_time_count + 1):
            self.half_time_count += 1
            ref.say("half_time")
            self._next_half()

    def _time_up(self) -> None:
        self.ref.say("time_up")
        self.ref.change_mode(PM.time_over)

    def _next_half(self) -> None:
        side = LEFT if self.half_time_count % 2 == 0 else RIGHT
        self.ref.call_half_time(side, self.half_time_count)
        self.ref.place_players_in_their_field()


class BallStuckRef(SubReferee):
    """Drop ball when the ball stays within ``ball_stuck_area`` for ``drop_ball_time`` cycles."""

    def __init__(self, ref) -> None:
        super().__init__(ref)
        self.last_ball_pos = np.zeros(2)
        self.counter = 0

    def analyse(self) -> None:
        p, s = self.params, self.state
        if p.ball_stuck_area <= 0.0 or p.drop_ball_time <= 0:
            return
        ball = s.pos[BALL]
        if s.play_mode != PM.play_on:
            self.last_ball_pos = ball.copy()
            self.counter = 0
            return
        d = ball - self.last_ball_pos
        if d[0] * d[0] + d[1] * d[1] <= p.ball_stuck_area ** 2:
            self.counter += 1
            if self.counter >= p.drop_ball_time:
                self.last_ball_pos = ball.copy()
                self.counter = 0
                self.ref.award_drop_ball(ball.copy())
        else:
            self.last_ball_pos = ball.copy()
            self.counter = 0


class TouchRef(SubReferee):
    """Goals, corner kicks, goal kicks, kick-ins and the kick-off after a goal (``TouchRef``)."""

    def __init__(self, ref) -> None:
        super().__init__(ref)
        #: the player who touched the ball last (index), None after a restart
        self.last_touched: int | None = None
        self.last_touched_time = 0
        self.last_touched_accel_r = 0.0
        self.last_indirect_kicker: int | None = None
        #: an indirect free kick was awarded and nobody else has touched the ball since
        self.indirect_mode = False
        self.after_goal_time = 0
        self.prev_ball_pos = np.zeros(2)

    def analyse(self) -> None:
        self._analyse()
        self.prev_ball_pos = self.state.pos[BALL].copy()

    def _analyse(self) -> None:
        s, ref = self.state, self.ref
        pm = s.play_mode
        if pm in PENALTY_MODES:
            return
        if pm in GOAL_MODES:
            self.after_goal_time += 1
            if self.after_goal_time > AFTER_GOAL_WAIT:
                side = RIGHT if pm == PM.goal_l else LEFT
                ref.place_ball(np.zeros(2), side, PM.kick_off_r if side == RIGHT else PM.kick_off_l)
                ref.place_players_in_their_field()
            return
        if self._check_goal():
            return
        if pm == PM.time_over:
            return
        ball = s.pos[BALL]
        line = PITCH_HALF_LENGTH + self.ref.ball_size
        if abs(ball[0]) > line:
            side = side_of(self.last_touched) if self.last_touched is not None else 0
            if ball[0] > line:
                if side == RIGHT:
                    ref.award_corner_kick(LEFT, ball.copy())
                elif s.ball_catcher < 0:
                    ref.award_goal_kick(RIGHT, ball.copy())
                # else: a goalie carried the held ball over the line; CatchRef deals with it
            else:
                if side == LEFT:
                    ref.award_corner_kick(RIGHT, ball.copy())
                elif s.ball_catcher < 0:
                    ref.award_goal_kick(LEFT, ball.copy())
        elif abs(ball[1]) > PITCH_HALF_WIDTH + self.ref.ball_size:
            if self.last_touched is None:
                ref.award_drop_ball(ball.copy())  # nobody touched it: the server drops the ball
            else:
                ref.award_kick_in(-side_of(self.last_touched), ball.copy())

    def _check_goal(self) -> bool:
        s, ref, p = self.state, self.ref, self.params
        if s.play_mode in GOAL_MODES or s.play_mode == PM.time_over or self.indirect_mode:
            return False
        ball = s.pos[BALL]
        if abs(ball[0]) <= PITCH_HALF_LENGTH + ref.ball_size:
            return False
        catcher_side = side_of(s.ball_catcher) if s.ball_catcher >= 0 else None
        for goal_side in (LEFT, RIGHT):
            if catcher_side not in (None, goal_side):
                continue
            if not placement.cross_goal_line(goal_side, self.prev_ball_pos, ball, ref.ball_size,
                                             p.goal_width):
                continue
            scorer = -goal_side
            ref.score(scorer)
            ref.say(f"goal_{side_str(scorer)}_{s.score[0 if scorer == LEFT else 1]}")
            self.after_goal_time = 0
            ref.place_ball(ball.copy(), goal_side)
            if ref.half_time >= 0 and p.golden_goal and s.time >= ref.half_time * p.nr_normal_halfs:
                ref.change_mode(PM.time_over)
            else:
                ref.change_mode(PM.goal_l if scorer == LEFT else PM.goal_r)
            return True
        return False

    def _touch(self, i: int, accel_r: float) -> None:
        s = self.state
        if abs(s.pos[BALL][0]) > PITCH_HALF_LENGTH + self.ref.ball_size:
            return
        if (s.play_mode == PM.play_on and self.last_indirect_kicker is not None
                and self.last_indirect_kicker != i):
            self.last_indirect_kicker = None
            self.indirect_mode = False
        if self.indirect_mode:
            self.last_indirect_kicker = i
        if self.last_touched_time == s.time and self.last_touched_accel_r <= accel_r:
            self.last_touched = i
            self.last_touched_accel_r = accel_r
        elif self.last_touched_time < s.time:
            self.last_touched = i
            self.last_touched_time = s.time
            self.last_touched_accel_r = accel_r

    def kick_taken(self, i: int, accel_r: float) -> None:
        self._touch(i, accel_r)

    def tackle_taken(self, i: int, accel_r: float, foul: bool) -> None:
        self._touch(i, accel_r)

    def ball_touched(self, i: int) -> None:
        self._touch(i, 0.0)

    def play_mode_change(self, pm: PlayMode) -> None:
        if pm != PM.play_on:
            self.last_touched = None
        if pm in INDIRECT_FREE_KICKS:
            self.last_indirect_kicker = None
            self.indirect_mode = True
        elif pm not in (PM.play_on, PM.drop_ball):
            self.last_indirect_kicker = None
            self.indirect_mode = False
