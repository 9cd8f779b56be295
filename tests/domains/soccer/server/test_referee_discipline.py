"""Back pass, catch fault, legal catch, carrying the ball out, tackle fouls, yellow and red cards."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.soccer.server.field import EPS
from domains.soccer.server.state import (
    BACK_PASS,
    BALL,
    DISCARD,
    FOUL_CHARGED,
    RED_CARD,
    TYPE_FIELDS,
    YELLOW_CARD,
)
from tests.domains.soccer.server.referee_support import PM, Game, lp, rp

DETECT = TYPE_FIELDS.index("foul_detect_probability")


def catch_setup() -> Game:
    g = Game()
    g.state.pos[lp(1)] = (-48.0, 0.0)
    g.state.pos[lp(4)] = (-40.0, 0.0)
    g.play_on()
    return g


def catch(g: Game, goalie: int, ball=(-47.6, 0.0)) -> None:
    g.put_ball(*ball)
    g.said()
    g.catch(goalie)


def test_catch_after_a_teammates_pass_is_a_back_pass_then_indirect_free_kick():
    g = catch_setup()
    s = g.state
    g.kick(lp(4), (-1.0, 0.0))
    g.step()
    catch(g, lp(1))
    assert s.play_mode == PM.back_pass_l
    assert g.said() == ["goalie_catch_ball_l", "back_pass_l"]
    assert s.flags[lp(4)] & BACK_PASS
    assert s.ball_catcher == -1
    assert s.pos[BALL].tolist() == [-47.0 + EPS, 0.0]   # out of the goal area
    assert g.ref.kick_off_side == -1
    g.step(25)
    assert np.hypot(*(s.pos[lp(1)] - s.pos[BALL])) < 5.5   # not cleared yet
    g.step()
    # the last five cycles keep the offending side 5.5 m (+ size) away in a back pass; pushed
    # behind his goal line (x = -52.8) he is put back onto it, as indirect modes do
    assert s.pos[lp(1)].tolist() == pytest.approx([-52.5, 0.0])
    g.step(4)
    assert s.play_mode == PM.back_pass_l
    g.step()
    assert s.play_mode == PM.indirect_free_kick_r and g.said()[-1] == "indirect_free_kick_r"


def test_kick_and_catch_in_the_same_cycle_is_no_back_pass():
    g = catch_setup()
    g.kick(lp(4), (-1.0, 0.0))
    catch(g, lp(1))
    assert g.state.play_mode == PM.free_kick_l


def test_goalie_dribbling_after_an_opponents_touch_may_catch():
    g = catch_setup()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    g.kick(lp(1), (0.3, 0.0))   # his own kick, after the opponent's
    g.step()
    catch(g, lp(1))
    assert g.state.play_mode == PM.free_kick_l


def test_opponent_touch_after_the_pass_allows_the_catch():
    g = catch_setup()
    g.kick(lp(4), (-1.0, 0.0))
    g.step()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    catch(g, lp(1))
    assert g.state.play_mode == PM.free_kick_l


def test_back_passes_off_by_parameter():
    g = Game(back_passes=False)
    g.state.pos[lp(1)] = (-48.0, 0.0)
    g.play_on()
    g.kick(lp(4), (-1.0, 0.0))
    g.step()
    catch(g, lp(1))
    assert g.state.play_mode == PM.free_kick_l


def test_failed_catch_after_a_back_pass_is_a_back_pass_too():
    g = catch_setup()
    g.kick(lp(4), (-1.0, 0.0))
    g.step()
    g.put_ball(-47.6, 0.0)
    g.punch(lp(1))
    assert g.state.play_mode == PM.back_pass_l


def test_legal_catch_gives_a_free_kick_with_the_ball_held():
    g = catch_setup()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    catch(g, lp(1))
    s = g.state
    assert s.play_mode == PM.free_kick_l
    assert g.said() == ["goalie_catch_ball_l", "free_kick_l"]
    assert s.ball_catcher == lp(1)
    assert s.pos[BALL].tolist() == [-47.6, 0.0]
    g.kick(lp(1), (2.0, 0.0))   # the goalie kicks it out: play on, nobody holds the ball
    assert s.play_mode == PM.play_on and s.ball_catcher == -1


def test_catch_outside_the_penalty_area_is_a_catch_fault_then_free_kick():
    g = Game()
    s = g.state
    s.pos[lp(1)] = (-30.0, 0.0)
    g.play_on()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    catch(g, lp(1), ball=(-29.6, 0.0))
    assert s.play_mode == PM.catch_fault_l
    assert g.said() == ["goalie_catch_ball_l", "catch_fault_l"]
    assert s.ball_catcher == -1 and s.pos[BALL].tolist() == [-29.6, 0.0]
    g.step(30)
    assert s.play_mode == PM.catch_fault_l
    g.step()
    assert s.play_mode == PM.free_kick_r


def test_catch_with_the_ball_partly_in_the_area_is_legal():
    # penalty area edge x = -36; ball centre 0.08 beyond it is still partly inside
    g = Game()
    g.state.pos[lp(1)] = (-36.5, 0.0)
    g.play_on()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    catch(g, lp(1), ball=(-35.92, 0.0))
    assert g.state.play_mode == PM.free_kick_l


def test_goalie_carrying_the_held_ball_out_of_his_area_is_a_catch_fault():
    g = catch_setup()
    g.kick(rp(9), (-1.0, 0.0))
    g.step()
    catch(g, lp(1))
    s = g.state
    s.pos[lp(1)] = (-35.0, 0.0)  # he moved; the held ball follows in front of him
    g.step()
    assert s.play_mode == PM.catch_fault_l
    assert s.ball_catcher == -1
    # moved out of his penalty area for the free kick
    assert s.pos[BALL].tolist() == [-34.615, 0.0]


# --- fouls ------------------------------------------------------------------------------------


def foul_setup(detect=1.0, **params) -> Game:
    """Right 5 tackles at (0, 0) toward the ball at (1, 0); left 7 between them, running with it."""
    g = Game(**params)
    s = g.state
    s.ptype[:, DETECT] = detect
    s.pos[rp(5)] = (0.0, 0.0)
    s.pos[lp(7)] = (0.5, 0.1)
    s.body_committed[lp(7)] = 0.2
    g.dash(lp(7))
    g.put_ball(1.0, 0.0)
    g.play_on()
    g.said()
    return g


def test_intentional_foul_on_a_dashing_player_in_front_is_a_yellow_card():
    g = foul_setup()
    s = g.state
    g.ref.tackle_taken(rp(5), True)
    assert s.play_mode == PM.foul_charge_r
    assert g.said() == ["foul_charge_r", "yellow_card_r_5"]
    assert s.yellow[rp(5)] == 1 and s.flags[rp(5)] & YELLOW_CARD
    assert s.enabled[rp(5)]
    assert s.foul_cycles[lp(7)] == 5 and s.flags[lp(7)] & FOUL_CHARGED   # the victim is frozen
    assert s.pos[BALL].tolist() == [0.0, 0.0]    # at the tackler
    assert g.ref.foul_counts[rp(5)] == 1
    g.step(30)
    assert s.play_mode == PM.foul_charge_r
    g.step()
    assert s.play_mode == PM.free_kick_l


def test_second_yellow_card_is_red_and_the_player_is_sent_off():
    g = foul_setup()
    s = g.state
    s.yellow[rp(5)] = 1
    s.flags[rp(5)] |= YELLOW_CARD
    g.ref.tackle_taken(rp(5), True)
    assert g.said() == ["foul_charge_r", "yellow_card_r_5", "red_card_r_5"]
    assert s.red[rp(5)] and not s.enabled[rp(5)]
    assert s.flags[rp(5)] & RED_CARD and s.flags[rp(5)] & DISCARD
    assert not s.flags[rp(5)] & YELLOW_CARD
    assert s.pos[rp(5)].tolist() == [15.0, -37.0]   # -(unum * 3 * side), beside the top line


def test_red_card_probability_one_gives_a_straight_red():
    g = foul_setup(red_card_probability=1.0)
    g.ref.tackle_taken(rp(5), True)
    assert g.said() == ["foul_charge_r", "red_card_r_5"]
    assert not g.state.enabled[rp(5)] and g.state.yellow[rp(5)] == 0


def test_unintentional_tackle_through_the_player_is_a_foul_without_card():
    g = foul_setup()
    g.ref.tackle_taken(rp(5), False)
    assert g.said() == ["foul_charge_r"]
    assert g.state.yellow[rp(5)] == 0
    assert g.state.foul_cycles[lp(7)] == 0   # only intentional fouls freeze the victim


def test_undetected_intentional_foul_freezes_the_victim_but_play_goes_on():
    g = foul_setup(detect=0.0)
    g.ref.tackle_taken(rp(5), True)
    assert g.state.play_mode == PM.play_on and g.said() == []
    assert g.state.flags[lp(7)] & FOUL_CHARGED


def test_intentional_foul_on_a_player_who_did_not_dash_is_a_foul_without_card():
    g = foul_setup()
    g.state.dash_cycles[lp(7)] = -1
    g.ref.tackle_taken(rp(5), True)
    assert g.said() == ["foul_charge_r"]


@pytest.mark.parametrize("victim,body", [
    ((-0.3, 0.0), 0.0),          # behind the tackler
    ((0.5, 0.7), 0.0),           # off to the side: 0.7 > 0.3 + 0.3
    ((0.5, 0.1), math.pi),       # facing the tackler
])
def test_unintentional_tackle_without_contact_is_no_foul(victim, body):
    g = foul_setup()
    g.state.pos[lp(7)] = victim
    g.state.body_committed[lp(7)] = body
    g.ref.tackle_taken(rp(5), False)
    assert g.state.play_mode == PM.play_on and g.said() == []


def test_detection_follows_the_probability_with_a_seeded_rng():
    fouls = 0
    for seed in range(400):
        g = foul_setup(detect=0.5, seed=seed)
        g.ref.tackle_taken(rp(5), False)
        fouls += g.state.play_mode == PM.foul_charge_r
    # binomial(400, 0.5): sd 10; 4.5 sd either side
    assert 155 <= fouls <= 245


def test_foul_in_the_fouling_sides_penalty_area_gives_an_indirect_free_kick():
    g = Game()
    s = g.state
    s.ptype[:, DETECT] = 1.0
    s.pos[lp(3)] = (-45.0, 0.0)
    s.pos[rp(9)] = (-45.5, 0.1)
    s.body_committed[rp(9)] = math.pi
    g.dash(rp(9))
    g.put_ball(-46.0, 0.0)
    g.play_on()
    g.said()
    g.ref.tackle_taken(lp(3), False)
    assert s.play_mode == PM.foul_charge_l and g.said() == ["foul_charge_l"]
    assert s.pos[BALL].tolist() == [-45.0, 0.0]
    g.step(26)
    # a foul in a penalty area clears the offending side only 5.5 m
    assert np.hypot(*(s.pos[lp(3)] - s.pos[BALL])) == pytest.approx(5.5 + 0.3 + 1e-5)
    g.step(5)
    assert s.play_mode == PM.indirect_free_kick_r


def test_foul_restart_is_moved_out_of_the_goal_area_and_the_opponents_penalty_area():
    g = Game()
    s = g.state
    s.ptype[:, DETECT] = 1.0
    s.pos[lp(9)] = (50.0, 3.0)     # left fouls inside the right goal area
    s.pos[rp(2)] = (50.5, 3.1)
    g.dash(rp(2))
    g.put_ball(51.0, 3.0)
    g.play_on()
    g.ref.tackle_taken(lp(9), False)
    assert s.play_mode == PM.foul_charge_l
    # out of the goal area first (x = 47 - EPS), then out of the right penalty area
    assert s.pos[BALL].tolist() == [36.0 - EPS, 20.16 + EPS]
