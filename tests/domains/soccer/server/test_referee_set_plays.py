"""Free kicks, free-kick faults, set plays not taken, the 9.15 m rule, goal kicks, ball stuck."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.params import ServerParams
from domains.soccer.server.field import EPS
from domains.soccer.server.referee.placement import clear_distance
from domains.soccer.server.state import BALL, FREE_KICK_FAULT
from tests.domains.soccer.server.referee_support import PM, Game, lp, rp


def free_kick(mode=PM.free_kick_l, ball=(10.0, 0.0), **params) -> Game:
    g = Game(**params)
    g.put_ball(*ball)
    g.state.pos[lp(6)] = np.array(ball) - (0.5, 0.0)
    g.ref.change_mode(mode)
    g.said()
    return g


def test_free_kick_taken_is_play_on():
    g = free_kick()
    g.kick(lp(6), (1.0, 0.0), at_player=False)
    assert g.state.play_mode == PM.play_on and g.said() == ["play_on"]


def test_taker_playing_the_ball_again_after_dashing_is_a_free_kick_fault():
    g = free_kick()
    s = g.state
    g.kick(lp(6), (0.5, 0.0), at_player=False)
    g.step()
    g.dash(lp(6))
    g.said()
    g.kick(lp(6), (0.5, 0.0))
    assert s.play_mode == PM.free_kick_fault_l and g.said() == ["free_kick_fault_l"]
    assert s.flags[lp(6)] & FREE_KICK_FAULT
    assert g.ref.kick_off_side == -1
    g.step(30)
    assert s.play_mode == PM.free_kick_fault_l
    # the offending side was cleared from the ball in the last five cycles
    d = np.hypot(*(s.pos[lp(6)] - s.pos[BALL]))
    assert d == pytest.approx(9.15 + 0.3 + 1e-5)
    g.step()
    assert s.play_mode == PM.free_kick_r and g.said()[-1] == "free_kick_r"


def test_taker_touching_again_without_dashing_is_a_compound_kick():
    g = free_kick()
    g.kick(lp(6), (0.5, 0.0), at_player=False)
    g.step()
    g.kick(lp(6), (0.5, 0.0))
    g.ref.ball_touched(lp(6))
    assert g.state.play_mode == PM.play_on


def test_taker_may_play_again_once_someone_else_touched():
    g = free_kick()
    g.kick(lp(6), (0.5, 0.0), at_player=False)
    g.step()
    g.ref.ball_touched(lp(7))
    g.dash(lp(6))
    g.kick(lp(6), (0.5, 0.0))
    assert g.state.play_mode == PM.play_on


def test_taker_bumping_into_the_ball_after_a_dash_is_a_fault():
    g = free_kick()
    g.kick(lp(6), (0.5, 0.0), at_player=False)
    g.step()
    g.dash(lp(6))
    g.ref.ball_touched(lp(6))
    assert g.state.play_mode == PM.free_kick_fault_l


def test_free_kick_faults_off():
    g = free_kick(free_kick_faults=False)
    g.kick(lp(6), (0.5, 0.0), at_player=False)
    g.step()
    g.dash(lp(6))
    g.kick(lp(6), (0.5, 0.0))
    assert g.state.play_mode == PM.play_on


@pytest.mark.parametrize("mode", [PM.free_kick_l, PM.kick_in_r, PM.corner_kick_l,
                                  PM.indirect_free_kick_r, PM.kick_off_l])
def test_set_play_not_taken_in_drop_ball_time_is_a_drop_ball(mode):
    g = free_kick(mode=mode, ball=(20.0, -10.0))
    s = g.state
    g.step(99)
    assert s.play_mode == mode
    g.step()
    assert s.play_mode == PM.play_on and g.said() == ["drop_ball", "play_on"]
    assert s.pos[BALL].tolist() == [20.0, -10.0]


def test_drop_ball_in_a_penalty_area_moves_it_out():
    g = free_kick(mode=PM.free_kick_r, ball=(45.0, 3.0))
    g.step(100)
    assert g.state.play_mode == PM.play_on
    assert g.state.pos[BALL].tolist() == [36.0 - EPS, 20.16 + EPS]


def test_ball_moving_in_a_set_play_is_play_on():
    g = free_kick()
    g.state.vel[BALL] = (0.1, 0.0)   # e.g. a player ran into it
    g.step()
    assert g.state.play_mode == PM.play_on and g.said() == ["play_on"]


def test_defenders_kept_9_15_m_from_a_free_kick():
    g = Game()
    s = g.state
    g.put_ball(10.0, 0.0)
    s.pos[rp(4)] = (12.0, 0.0)
    s.vel[rp(4)] = (0.5, 0.5)
    s.pos[lp(4)] = (8.0, 0.0)
    g.ref.change_mode(PM.free_kick_l)
    assert s.pos[rp(4)].tolist() == pytest.approx([10.0 + 9.15 + 0.3 + 1e-5, 0.0])
    assert s.vel[rp(4)].tolist() == [0.0, 0.0]   # placed: at rest
    assert s.pos[lp(4)].tolist() == [8.0, 0.0]   # the kicking side may stay
    s.pos[rp(5)] = (10.0, 5.0)                    # walking in later: pushed every cycle
    g.step()
    assert s.pos[rp(5)].tolist() == pytest.approx([10.0, 9.45 + 1e-5])


def test_indirect_free_kick_defender_on_the_goal_line_stays_others_onto_it():
    g = Game()
    s = g.state
    g.put_ball(50.0, 0.0)
    s.pos[rp(2)] = (52.5, 1.0)   # on the goal line
    s.pos[rp(3)] = (51.0, 2.0)   # pushed out along (1, 2): beyond the line -> onto it
    g.ref.change_mode(PM.indirect_free_kick_l)
    assert s.pos[rp(2)].tolist() == [52.5, 1.0]
    # tangent (new.y - 0) / (new.x - 50) = 2, x = 52.5 -> y = 5.0
    assert s.pos[rp(3)].tolist() == pytest.approx([52.5, 5.0])


def test_clear_distance_variants():
    b = np.array([-45.0, 0.0])      # in the left penalty area
    out = np.array([0.0, 0.0])
    assert clear_distance(PM.free_kick_l, b, 0.085) == 9.15
    assert clear_distance(PM.back_pass_l, out, 0.085) == 5.5
    assert clear_distance(PM.foul_charge_l, b, 0.085) == 5.5
    assert clear_distance(PM.foul_charge_l, out, 0.085) == 9.15
    assert clear_distance(PM.foul_charge_r, b, 0.085) == 9.15


def test_corner_kick_clearing_stays_inside_the_field_margin():
    g = Game()
    s = g.state
    g.put_ball(51.5, 33.0)
    s.pos[rp(4)] = (50.0, 31.0)
    g.ref.change_mode(PM.corner_kick_l)
    assert np.hypot(*(s.pos[rp(4)] - s.pos[BALL])) >= 9.45
    assert abs(s.pos[rp(4), 0]) <= 57.5 and abs(s.pos[rp(4), 1]) <= 39.0


def test_goal_kick_opponents_out_of_the_penalty_area():
    g = Game()
    s = g.state
    s.pos[rp(9)] = (-51.0, -12.0)
    s.pos[rp(10)] = (-40.0, 19.0)
    g.ref.award_goal_kick(1, np.array([-53.0, 5.0]))
    assert s.play_mode == PM.goal_kick_l and s.pos[BALL].tolist() == [-47.0, 9.16]
    g.step()
    # nearest edge of the area grown by his size: the goal line side, moved to the front
    assert s.pos[rp(9)].tolist() == pytest.approx([-35.7, -12.0])
    assert s.pos[rp(10)].tolist() == pytest.approx([-40.0, 20.46])


def test_goal_kick_touched_by_an_opponent_is_retaken():
    g = Game()
    g.ref.award_goal_kick(1, np.array([-53.0, -5.0]))
    g.said()
    g.state.pos[BALL] = (-45.0, -3.0)
    g.ref.ball_touched(rp(9))
    assert g.state.play_mode == PM.goal_kick_l and g.said() == ["goal_kick_l"]
    assert g.state.pos[BALL].tolist() == [-47.0, -9.16]


def test_goal_kick_not_taken_is_a_drop_ball_outside_the_area():
    g = Game()
    g.ref.award_goal_kick(-1, np.array([53.0, 5.0]))
    g.step(99)
    assert g.state.play_mode == PM.goal_kick_r
    g.step()
    assert g.state.play_mode == PM.play_on
    assert g.state.pos[BALL].tolist() == [36.0 - EPS, 20.16 + EPS]


def test_ball_stuck_for_drop_ball_time_is_a_drop_ball():
    g = Game()
    g.play_on()
    g.put_ball(5.0, 5.0)
    g.step()                             # the referee sees it at (5, 5)
    g.state.vel[BALL] = (0.02, 0.0)      # creeping: 2 m in 100 cycles, inside ball_stuck_area 3
    g.step(99)
    assert g.state.play_mode == PM.play_on and g.said() == []
    g.step()
    assert g.said() == ["drop_ball", "play_on"]
    assert g.state.vel[BALL].tolist() == [0.0, 0.0]


def test_moving_ball_is_not_stuck():
    g = Game()
    g.play_on()
    g.put_ball(-30.0, 5.0, 0.5, 0.0)
    g.step(150)
    assert g.said() == []


def test_params_defaults_used_here():
    p = ServerParams()
    assert (p.drop_ball_time, p.ball_stuck_area, p.offside_kick_margin) == (100, 3.0, 9.15)


def test_trainer_drop_ball_keeps_the_spot_clears_everyone_and_plays_on():
    g = Game()
    s = g.state
    s.pos[lp(2)] = (44.0, 3.0)
    s.pos[rp(2)] = (46.0, 3.0)
    g.ref.drop_ball(np.array([45.0, 3.0]))
    assert g.said() == ["drop_ball", "play_on"] and s.play_mode == PM.play_on
    assert s.pos[BALL].tolist() == [45.0, 3.0]   # Stadium::dropBall: not moved out of the area
    for i in (lp(2), rp(2)):
        assert np.hypot(*(s.pos[i] - s.pos[BALL])) == pytest.approx(9.45 + 1e-5)


def test_monitor_foul_call_gives_a_free_kick_at_the_spot_on_the_pitch():
    g = Game()
    g.play_on()
    g.ref.call_foul(-1, np.array([10.0, 40.0]))   # a foul by left: right's free kick
    assert g.said() == ["foul_l", "free_kick_r"]
    assert g.state.play_mode == PM.free_kick_r
    assert g.state.pos[BALL].tolist() == [10.0, 34.0]


def test_proper_goal_kicks_retake_when_the_ball_stops_in_the_area_then_free_kick():
    # max_goal_kicks counts the goal kicks awarded in a row: the award and one retake here
    g = Game(proper_goal_kicks=True, max_goal_kicks=2)
    s = g.state
    g.ref.award_goal_kick(1, np.array([-53.0, 5.0]))
    for attempt in range(2):
        s.pos[lp(1)] = (-47.5, 9.16)
        g.kick(lp(1), (0.0, 0.0), at_player=False)   # kicked, but it stays in the area
        g.said()
        g.step()
        if attempt == 0:
            assert s.play_mode == PM.goal_kick_l and g.said() == ["goal_kick_l"]
    # then the opponents get a free kick, outside the area
    assert s.play_mode == PM.free_kick_r and g.said() == ["free_kick_r"]
    assert s.pos[BALL].tolist() == [-36.0 + EPS, 20.16 + EPS]
