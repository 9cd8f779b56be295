"""Offside: candidates, the line, the call, the free kick after 30 cycles, kick-off offside."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.server.referee.offside import offside_line
from domains.soccer.server.state import BALL
from tests.domains.soccer.server.referee_support import PM, Game, lp, rp


def attack_setup(**params) -> Game:
    """Right defends with its goalie at x=50 and one defender at x=30; the rest at x=10."""
    g = Game(**params)
    s = g.state
    for k in range(1, 12):
        s.pos[rp(k)] = (10.0, -25.0 + 5.0 * k)
    s.pos[rp(1)] = (50.0, 0.0)
    s.pos[rp(2)] = (30.0, 5.0)
    s.pos[lp(9)] = (35.0, 10.0)    # beyond the second-last defender
    s.pos[lp(10)] = (25.0, -5.0)   # onside
    s.pos[lp(6)] = (5.0, 0.0)      # the passer
    g.play_on()
    return g


def test_kick_marks_teammates_beyond_the_second_last_defender():
    g = attack_setup()
    g.kick(lp(6), (2.0, 0.5))
    cands = g.ref.offside_ref.candidates
    assert set(cands) == {lp(9)}
    assert cands[lp(9)].tolist() == [30.0, 10.0]   # (line, his y)


def test_candidate_playing_the_ball_is_offside_then_free_kick_after_30_cycles():
    g = attack_setup()
    s = g.state
    g.kick(lp(6), (2.0, 0.5))
    g.step()
    s.pos[BALL] = s.pos[lp(9)] + (0.3, 0.0)
    g.said()
    g.ref.ball_touched(lp(9))        # the ball reaches him: a collision counts
    assert s.play_mode == PM.offside_l and g.said() == ["offside_l"]
    assert s.pos[BALL].tolist() == [30.0, 10.0] and s.vel[BALL].tolist() == [0.0, 0.0]
    assert g.ref.kick_off_side == -1
    s.pos[lp(10)] = (27.0, 8.0)      # an offending-side player near the spot
    t = s.time
    g.step()
    # pushed back behind the line by offside_kick_margin 9.15
    assert s.pos[lp(9)].tolist() == pytest.approx([30.0 - 9.15, 10.0])
    g.step(24)
    assert s.pos[lp(10)].tolist() == [27.0, 8.0]     # not yet cleared
    g.step()                                        # 26th cycle: the last five clear 9.15 m
    assert np.hypot(*(s.pos[lp(10)] - s.pos[BALL])) == pytest.approx(9.15 + 0.3 + 1e-5)
    g.step(4)
    assert s.play_mode == PM.offside_l and s.time == t and s.stoppage == 30
    g.said()
    g.step()
    assert s.play_mode == PM.free_kick_r and g.said() == ["free_kick_r"]
    assert s.time == t + 1


def test_kick_by_the_candidate_himself_is_offside():
    g = attack_setup()
    g.kick(lp(6), (2.0, 0.5))
    g.step()
    g.kick(lp(9), (1.0, 0.0))
    assert g.state.play_mode == PM.offside_l


def test_onside_player_receiving_is_not_offside():
    g = attack_setup()
    g.kick(lp(6), (2.0, 0.5))
    g.step()
    g.kick(lp(10), (1.0, 0.0))
    assert g.state.play_mode == PM.play_on
    # his kick sets new marks from the new situation: lp(9) is still beyond the line
    assert set(g.ref.offside_ref.candidates) == {lp(9)}


def test_ball_ahead_of_the_defenders_is_the_line():
    g = attack_setup()
    s = g.state
    s.pos[lp(6)] = (39.5, 0.0)
    s.pos[lp(9)] = (42.0, 10.0)
    s.pos[lp(10)] = (35.0, 5.0)   # beyond the defender at 30, but behind the ball
    g.kick(lp(6), (1.0, 0.0))     # ball at x = 40
    assert offside_line(s, 1) == 40.0
    assert set(g.ref.offside_ref.candidates) == {lp(9)}
    assert g.ref.offside_ref.candidates[lp(9)].tolist() == [40.0, 10.0]


def test_line_is_never_behind_the_half_way_line():
    g = Game()
    s = g.state
    for k in range(1, 12):
        s.pos[rp(k)] = (-10.0, -25.0 + 5.0 * k)   # the whole right team in the left half
    s.pos[lp(9)] = (3.0, 0.0)
    s.pos[lp(6)] = (-20.0, 0.0)
    g.play_on()
    g.kick(lp(6), (1.0, 0.0))
    assert offside_line(s, 1) == 0.0
    assert g.ref.offside_ref.candidates[lp(9)].tolist() == [0.0, 0.0]


@pytest.mark.parametrize("mode", [PM.goal_kick_l, PM.kick_in_l, PM.corner_kick_l])
def test_no_offside_from_goal_kicks_kick_ins_and_corners(mode):
    g = attack_setup()
    g.ref.change_mode(mode)
    g.kick(lp(6), (2.0, 0.5))
    assert g.ref.offside_ref.candidates == {}
    g.step()
    g.kick(lp(9), (1.0, 0.0))
    assert g.state.play_mode != PM.offside_l


def test_free_kick_marks_offside_candidates():
    g = attack_setup()
    g.ref.change_mode(PM.free_kick_l)
    g.kick(lp(6), (2.0, 0.5))
    assert g.state.play_mode == PM.play_on
    assert set(g.ref.offside_ref.candidates) == {lp(9)}


def test_two_kicks_in_one_cycle_cancel_the_marks():
    g = attack_setup()
    g.kick(lp(6), (2.0, 0.5))
    g.ref.kick_taken(rp(5), 1.0)  # an opponent plays it in the same cycle
    assert g.ref.offside_ref.candidates == {}
    g.step()
    g.kick(lp(9), (1.0, 0.0))
    assert g.state.play_mode == PM.play_on


def test_failed_kick_near_the_ball_by_a_candidate_is_offside():
    g = attack_setup()
    g.kick(lp(6), (2.0, 0.5))
    g.step()
    g.state.pos[BALL] = g.state.pos[lp(9)] + (3.0, 0.0)
    g.ref.failed_kick(lp(9))       # 3 m away: outside offside_active_area_size 2.5
    assert g.state.play_mode == PM.play_on
    g.state.pos[BALL] = g.state.pos[lp(9)] + (2.0, 0.0)
    g.ref.failed_kick(lp(9))
    assert g.state.play_mode == PM.offside_l


def test_offside_off_by_parameter():
    g = attack_setup(use_offside=False)
    g.kick(lp(6), (2.0, 0.5))
    g.step()
    g.kick(lp(9), (1.0, 0.0))
    assert g.state.play_mode == PM.play_on


def test_right_offside_in_the_goal_area_restarts_at_the_goal_area_corner():
    g = Game()
    s = g.state
    for k in range(1, 12):
        s.pos[lp(k)] = (-10.0, -25.0 + 5.0 * k)
    s.pos[lp(1)] = (-50.0, 0.0)
    s.pos[lp(2)] = (-49.0, -5.0)
    s.pos[rp(9)] = (-51.0, 3.0)
    s.pos[rp(6)] = (-30.0, 0.0)
    g.play_on()
    g.kick(rp(6), (-2.0, 0.0))
    assert g.ref.offside_ref.candidates[rp(9)].tolist() == [-49.0, 3.0]
    g.step()
    g.kick(rp(9), (1.0, 0.0))
    assert s.play_mode == PM.offside_r
    assert s.pos[BALL].tolist() == [-47.0, 9.16]
    g.step(31)
    assert s.play_mode == PM.free_kick_l


def test_kick_off_offside_players_behind_the_half_way_line_and_out_of_the_circle():
    g = Game()
    s = g.state
    g.ref.kick_off()
    s.pos[lp(9)] = (5.0, 3.0)     # kicking side in the wrong half
    s.pos[lp(10)] = (-2.0, 0.0)   # kicking side may stand in the circle
    s.pos[rp(9)] = (3.0, 4.0)     # defending side inside the circle
    g.step()
    assert s.pos[lp(9)].tolist() == [-0.3, 3.0]
    assert s.pos[lp(10)].tolist() == [-2.0, 0.0]
    assert s.pos[rp(9)].tolist() == pytest.approx([0.6 * 9.45, 0.8 * 9.45], abs=1e-4)


def test_before_kick_off_players_in_the_wrong_half_go_to_a_random_own_half_spot():
    spots = []
    for _ in range(2):
        g = Game(seed=11)
        s = g.state
        s.pos[lp(9)] = (10.0, 3.0)
        g.step()
        assert -52.5 <= s.pos[lp(9), 0] <= 0.0 and -34.0 <= s.pos[lp(9), 1] <= 34.0
        spots.append(s.pos[lp(9)].tolist())
    assert spots[0] == spots[1]   # seeded
    g = Game(seed=12)
    g.state.pos[lp(9)] = (10.0, 3.0)
    g.step()
    assert g.state.pos[lp(9)].tolist() != spots[0]
