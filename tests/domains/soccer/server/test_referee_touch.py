"""Goals, the kick-off after a goal, kick-ins, corner kicks, goal kicks, drop ball when nobody touched."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.server.referee.placement import cross_goal_line
from domains.soccer.server.state import BALL
from tests.domains.soccer.server.referee_support import PM, Game, lp, rp


def shoot(g: Game, kicker: int, start, vel) -> None:
    """``kicker`` plays the ball at ``start`` with velocity ``vel``; then steps until it is out.

    One step with the ball at rest first, so the referee has seen it at ``start``.
    """
    g.put_ball(*start)
    g.step()
    g.kick(kicker, vel, at_player=False)
    g.said()
    for _ in range(100):
        g.step()
        if g.state.play_mode != PM.play_on:
            return
    raise AssertionError("the ball never left play")


def test_goal_for_left_then_right_kicks_off_after_50_cycles():
    g = Game()
    g.play_on()
    shoot(g, lp(9), (50.0, 1.0), (1.0, 0.0))
    s = g.state
    assert s.play_mode == PM.goal_l
    assert g.said() == ["goal_l_1"]   # goal modes are announced as the goal, not by name
    assert s.score.tolist() == [1, 0]
    assert s.vel[BALL].tolist() == [0.0, 0.0] and s.pos[BALL][0] > 52.5
    assert g.ref.kick_off_side == -1
    s.pos[lp(9)] = (20.0, 0.0)   # the scorer still in the opponents' half
    s.pos[rp(9)] = (2.0, 2.0)    # the kicking-off side may stay in the circle
    t = s.time
    g.step(50)
    assert s.play_mode == PM.goal_l and s.time == t and s.stoppage == 50
    g.step()
    assert s.play_mode == PM.kick_off_r and g.said() == ["kick_off_r"]
    assert s.time == t + 1 and s.stoppage == 0
    assert s.pos[BALL].tolist() == [0.0, 0.0]
    assert s.pos[lp(9), 0] <= 0.0
    assert s.pos[rp(9)].tolist() == [2.0, 2.0]


def test_goal_for_right_in_the_left_goal_second_goal_counts_up():
    g = Game()
    g.play_on()
    g.state.score[:] = (0, 1)
    shoot(g, rp(9), (-50.0, -3.0), (-1.0, -0.5))
    assert g.state.play_mode == PM.goal_r
    assert g.said() == ["goal_r_2"]
    assert g.state.score.tolist() == [0, 2]
    g.step(51)
    assert g.state.play_mode == PM.kick_off_l


def test_segment_crossing_decides_not_the_final_position():
    # ends between the posts (|y| 6.9 < 7.07) but crossed the line outside the post: no goal
    g = Game()
    g.play_on()
    shoot(g, lp(9), (52.0, 7.9), (1.0, -1.0))  # y at the line: 7.9 - 0.585 = 7.315
    assert g.state.play_mode == PM.goal_kick_r
    assert g.state.score.tolist() == [0, 0]
    # the same end position reached through the mouth is a goal
    g = Game()
    g.play_on()
    shoot(g, lp(9), (52.0, 7.2), (1.0, -0.3))  # y at the line: 7.2 - 0.3 * 0.585 = 7.02
    assert g.state.play_mode == PM.goal_l


@pytest.mark.parametrize("prev,cur,side,expected", [
    ((52.0, 0.0), (53.0, 0.0), -1, True),       # right goal (attacked by left)
    ((52.0, 0.0), (53.0, 0.0), 1, False),       # wrong end
    # y at x = 52.585 is 7.0 + 0.2 * 0.585 = 7.117 > 7.01 + 0.06: past the post
    ((52.0, 7.0), (53.0, 7.2), -1, False),
    ((52.0, 7.0), (53.0, 6.9), -1, True),       # 7.0 - 0.1 * 0.585 = 6.94: in
    ((52.6, 0.0), (53.0, 0.0), -1, False),      # already over the line before
    ((52.0, 0.0), (52.5, 0.0), -1, False),      # not over the line yet
    ((53.0, 0.0), (53.0, 1.0), -1, False),      # no movement in x
    ((-52.0, 7.05), (-53.0, 7.05), 1, True),    # left goal, inside the post's edge 7.07
    ((-52.0, 7.1), (-53.0, 7.1), 1, False),     # just outside it
])
def test_cross_goal_line(prev, cur, side, expected):
    assert cross_goal_line(side, np.array(prev), np.array(cur), 0.085, 14.02) is expected


def test_no_goal_straight_from_an_indirect_free_kick():
    g = Game()
    g.state.pos[lp(9)] = (49.0, 0.0)
    g.put_ball(49.5, 0.0)
    g.ref.change_mode(PM.indirect_free_kick_l)
    shoot(g, lp(9), (49.5, 0.0), (1.0, 0.0))
    assert g.state.play_mode == PM.goal_kick_r
    assert g.state.score.tolist() == [0, 0]


def test_goal_after_an_indirect_free_kick_touched_by_another_player():
    g = Game()
    g.ref.change_mode(PM.indirect_free_kick_l)
    g.put_ball(40.0, 0.0)
    g.kick(lp(8), (1.0, 0.0), at_player=False)
    g.step()
    g.kick(lp(9), (2.0, 0.0), at_player=False)  # a second player: the goal counts
    g.said()
    for _ in range(20):
        g.step()
    assert g.state.play_mode == PM.goal_l


def test_kick_in_for_the_other_side_at_the_truncated_spot():
    g = Game()
    g.play_on()
    shoot(g, lp(7), (10.0, 33.5), (0.0, 1.0))
    s = g.state
    assert s.play_mode == PM.kick_in_r and g.said() == ["kick_in_r"]
    assert s.pos[BALL].tolist() == [10.0, 34.0]
    assert g.ref.kick_off_side == -1


def test_kick_in_for_left_when_right_touched_last():
    g = Game()
    g.play_on()
    g.put_ball(-5.0, -33.5, 0.0, -1.0)
    g.ref.ball_touched(rp(4))  # a collision is a touch too
    g.step()
    assert g.state.play_mode == PM.kick_in_l
    assert g.state.pos[BALL].tolist() == [-5.0, -34.0]


def test_ball_out_that_nobody_touched_is_a_drop_ball():
    g = Game()
    g.ref.change_mode(PM.drop_ball)   # a restart forgets the last toucher
    g.ref.change_mode(PM.play_on)
    g.put_ball(0.0, 33.0, 0.0, 2.0)
    g.said()
    g.step()
    assert g.said() == ["drop_ball", "play_on"]
    assert g.state.play_mode == PM.play_on
    assert g.state.pos[BALL].tolist() == [0.0, 34.0]


@pytest.mark.parametrize("y,corner_y", [(10.0, 33.0), (-10.0, -33.0)])
def test_corner_kick_when_defender_touched_last(y, corner_y):
    g = Game()
    g.play_on()
    shoot(g, rp(3), (51.0, y), (2.0, 0.0))
    assert g.state.play_mode == PM.corner_kick_l
    assert g.state.pos[BALL].tolist() == [51.5, corner_y]
    g = Game()
    g.play_on()
    shoot(g, lp(3), (-51.0, y), (-2.0, 0.0))
    assert g.state.play_mode == PM.corner_kick_r
    assert g.state.pos[BALL].tolist() == [-51.5, corner_y]


@pytest.mark.parametrize("y,gk_y", [(15.0, 9.16), (-15.0, -9.16)])
def test_goal_kick_when_attacker_touched_last(y, gk_y):
    g = Game()
    g.play_on()
    shoot(g, lp(9), (51.0, y), (2.0, 0.0))
    assert g.state.play_mode == PM.goal_kick_r and g.said() == ["goal_kick_r"]
    assert g.state.pos[BALL].tolist() == [47.0, gk_y]
    g = Game()
    g.play_on()
    shoot(g, rp(9), (-51.0, y), (-2.0, 0.0))
    assert g.state.play_mode == PM.goal_kick_l
    assert g.state.pos[BALL].tolist() == [-47.0, gk_y]


def test_stronger_kick_in_the_same_cycle_is_the_last_touch():
    g = Game()
    g.play_on()
    g.put_ball(51.0, 15.0)
    g.ref.kick_taken(rp(3), 0.5)
    g.ref.kick_taken(lp(9), 1.5)   # same cycle, harder: left touched last -> goal kick
    g.state.vel[BALL] = (2.0, 0.0)
    g.step()
    assert g.state.play_mode == PM.goal_kick_r


def test_goal_kick_taken_out_of_the_area_becomes_play_on():
    g = Game()
    g.play_on()
    shoot(g, lp(9), (51.0, 15.0), (2.0, 0.0))
    g.said()
    s = g.state
    s.pos[rp(1)] = (47.5, 9.16)
    g.kick(rp(1), (-2.0, 0.0), at_player=False)
    assert s.play_mode == PM.goal_kick_r  # still in the penalty area
    g.step(5)
    assert s.play_mode == PM.goal_kick_r
    g.step(2)  # ball x: 47 - 14 = 33 < 36 - 0.085
    assert s.play_mode == PM.play_on and g.said() == ["play_on"]


def test_referee_off_trainer_mode_changes_nothing_but_change_mode_works():
    g = Game(enabled=False)
    g.play_on()
    g.put_ball(52.0, 0.0)
    g.kick(lp(9), (1.0, 0.0), at_player=False)
    g.step(3)
    assert g.state.play_mode == PM.play_on and g.state.score.tolist() == [0, 0]
    g.ref.change_mode(PM.free_kick_r)
    assert g.state.play_mode == PM.free_kick_r and g.said() == ["free_kick_r"]
    g.kick(rp(5), (1.0, 0.0))
    assert g.state.play_mode == PM.free_kick_r


def test_golden_goal_in_extra_time_ends_the_game_at_the_goal():
    g = Game(golden_goal=True)
    g.ref.time_ref.half_time_count = 2
    g.state.time = 6100
    g.play_on()
    shoot(g, rp(9), (-50.0, 0.0), (-1.0, 0.0))
    assert g.state.play_mode == PM.time_over
    assert g.said() == ["goal_r_1", "time_over"]


def test_goalie_carrying_the_held_ball_into_his_own_goal_concedes_it():
    # TouchRef (before CatchRef) counts a held ball crossing the line into the holder's goal
    g = Game()
    s = g.state
    g.play_on()
    s.pos[lp(1)] = (-51.5, 0.0)
    g.put_ball(-51.1, 0.0)
    g.step()
    g.kick(rp(9), (-0.1, 0.0), at_player=False)
    g.catch(lp(1))
    assert s.play_mode == PM.free_kick_l and s.ball_catcher == lp(1)
    s.body_committed[lp(1)] = np.pi
    s.pos[lp(1)] = (-52.6, 0.0)   # the held ball is now at x = -52.985, inside the goal
    g.said()
    g.step()
    assert s.play_mode == PM.goal_r and g.said() == ["goal_r_1"]
