"""Kick-off, half time, time over and extra time."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.server.state import BALL
from tests.domains.soccer.server.referee_support import PM, Game, lp, rp


def test_first_kick_off_recovers_players_assigns_types_and_announces():
    g = Game()
    g.put_ball(10.0, 5.0, 1.0, 0.0)
    assert g.ref.kick_off()
    s = g.state
    assert s.play_mode == PM.kick_off_l
    assert g.said() == ["kick_off_l"]
    assert s.pos[BALL].tolist() == [0.0, 0.0] and s.vel[BALL].tolist() == [0.0, 0.0]
    assert sorted(g.recovered) == list(range(22))
    assert g.first_kick_offs == 1


def test_kick_off_only_at_the_start_of_a_half():
    g = Game()
    g.state.time = 1234
    assert not g.ref.kick_off()
    assert g.state.play_mode == PM.before_kick_off and g.said() == []


def test_kick_taken_in_kick_off_starts_play_on():
    g = Game()
    g.ref.kick_off()
    g.said()
    g.kick(lp(10), (1.0, 0.0), at_player=False)
    assert g.state.play_mode == PM.play_on
    assert g.said() == ["play_on"]


def test_half_time_at_3000_then_right_kicks_off_second_half_with_recovery():
    g = Game(seed=3)
    g.ref.kick_off()
    g.play_on()
    g.state.time = 2999
    g.put_ball(20.0, 3.0)
    s = g.state
    s.pos[lp(9)] = (25.0, 10.0)   # left player in the right half
    s.pos[rp(9)] = (-2.0, 1.0)    # right player in the left half
    g.said()
    g.step()
    assert s.time == 3000
    assert s.play_mode == PM.before_kick_off
    assert g.said() == ["half_time", "before_kick_off"]
    assert s.pos[BALL].tolist() == [0.0, 0.0]
    assert g.half_times == 1   # the world turns the wind round here
    # back into their own halves at random spots; the side not kicking off (left) out of the circle
    assert -52.5 <= s.pos[lp(9), 0] <= 0.0 and abs(s.pos[lp(9), 1]) <= 34.0
    assert np.hypot(*s.pos[lp(9)]) >= 9.15 + 0.3 - 1e-9
    assert 0.0 <= s.pos[rp(9), 0] <= 52.5
    g.recovered.clear()
    g.step(5)  # before_kick_off: the clock stands
    assert s.time == 3000 and s.stoppage == 5
    assert g.ref.kick_off()
    assert s.play_mode == PM.kick_off_r and g.said() == ["kick_off_r"]
    assert sorted(g.recovered) == list(range(22))
    assert g.first_kick_offs == 1  # types are assigned once


def test_time_over_at_6000_when_the_scores_differ():
    g = Game()
    g.play_on()
    g.ref.time_ref.half_time_count = 1
    g.state.time = 5999
    g.state.score[:] = (2, 1)
    g.said()
    g.step()
    assert g.state.play_mode == PM.time_over
    assert g.said() == ["time_up", "time_over"]
    t = g.state.time
    g.step(3)
    assert g.state.time == t  # the clock stops


def test_extra_time_when_tied_then_time_up_after_two_extra_halves():
    g = Game()
    s = g.state
    s.capacity[:] = 100.0
    g.play_on()
    g.ref.time_ref.half_time_count = 1
    s.time = 5999
    s.score[:] = (1, 1)
    g.said()
    g.step()
    assert s.play_mode == PM.before_kick_off and s.time == 6000
    assert g.said() == ["time_extended", "before_kick_off"]
    assert (s.capacity == g.params.stamina_capacity).all()  # capacity only, at extra time
    g.recovered.clear()
    assert g.ref.kick_off() and s.play_mode == PM.kick_off_l
    assert g.recovered == []  # no stamina recovery in extra time
    g.play_on()
    s.time = 6999
    g.said()
    g.step()
    assert s.play_mode == PM.before_kick_off and s.time == 7000
    assert g.said() == ["time_extended", "before_kick_off"]
    assert g.ref.kick_off() and s.play_mode == PM.kick_off_r
    g.play_on()
    s.time = 7999
    g.said()
    g.step()
    # penalty shoot-outs are not built: a draw after extra time ends the game
    assert s.play_mode == PM.time_over and g.said() == ["time_up", "time_over"]


def test_extra_time_decided_at_its_half_time_is_not_cut_short():
    # a goal in extra time does not end the game before the extra halves are played
    g = Game()
    g.play_on()
    g.ref.time_ref.half_time_count = 2
    g.state.time = 6500
    g.state.score[:] = (2, 1)
    g.step()
    assert g.state.play_mode == PM.play_on


def test_golden_goal_ends_extra_time_at_once():
    g = Game(golden_goal=True)
    g.play_on()
    g.ref.time_ref.half_time_count = 2
    g.state.time = 6500
    g.state.score[:] = (2, 1)
    g.said()
    g.step()
    assert g.state.play_mode == PM.time_over and g.said() == ["time_up", "time_over"]


def test_time_up_without_a_team():
    g = Game()
    g.state.team_names = ["LEFT", None]
    g.play_on()
    g.ref.time_ref.half_time_count = 1
    g.state.time = 5999
    g.said()
    g.step()
    assert g.state.play_mode == PM.time_over
    assert g.said() == ["time_up_without_a_team", "time_over"]


# seconds * 1000 / 100 ms + 0.5, truncated toward zero as the server's static_cast<int>
@pytest.mark.parametrize("half_time,expected", [(300, 3000), (10, 100), (-1, -9)])
def test_half_time_in_cycles(half_time, expected):
    assert Game(half_time=half_time).ref.half_time == expected


def test_negative_half_time_never_ends_the_game():
    g = Game(half_time=-1)
    g.play_on()
    g.state.time = 100000
    g.step()
    assert g.state.play_mode == PM.play_on


def test_short_halves_play_through_two_halves():
    g = Game(half_time=2)  # 20 cycles a half
    g.ref.kick_off()
    g.play_on()
    g.step(20)
    assert g.state.time == 20 and g.state.play_mode == PM.before_kick_off
    assert g.ref.kick_off() and g.state.play_mode == PM.kick_off_r
    g.play_on()
    g.state.score[:] = (0, 1)
    g.step(20)
    assert g.state.play_mode == PM.time_over and g.state.time == 40


def test_kick_off_side_can_be_forced():
    g = Game()
    assert g.ref.kick_off(-1)
    assert g.state.play_mode == PM.kick_off_r and g.ref.kick_off_side == -1
    assert g.first_kick_offs == 1   # types are assigned at the kick-off at time 0
