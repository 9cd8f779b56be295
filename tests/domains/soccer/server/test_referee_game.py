"""Whole short games of chasers with physics and noise: the referee runs them start to end, seeded.

Halves of 20 s (200 cycles) and extra halves of 10 s keep a game under a
second or two.  Kick-offs are started as auto mode does once a half is over.
"""

from __future__ import annotations

import math

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.field import PLAYMODE_BY_NAME, PlayMode
from domains.soccer.server.hetero import apply_type, default_type
from domains.soccer.server.physics import Physics
from domains.soccer.server.referee import Referee
from domains.soccer.server.state import BALL, GOALIE, SIDES, STAND, GameState
from tests.domains.soccer.server.referee_support import clock_step, lp, rp, spread_positions

PM = PlayMode
KICKABLE = 0.3 + 0.085 + 0.7


def play(seed: int) -> tuple[GameState, Referee, list[str]]:
    params = ServerParams(half_time=20, extra_half_time=10)
    s = GameState()
    s.team_names = ["LEFT", "RIGHT"]
    s.enabled[:] = True
    s.flags[:] = STAND
    for g in (lp(1), rp(1)):
        s.goalie[g] = True
        s.flags[g] |= GOALIE
    for i in range(22):
        apply_type(s, i, default_type(params))
    s.pos[:22] = spread_positions()
    rng = np.random.default_rng(seed)
    ph = Physics(params, s, rng)
    ref = Referee(params, s, rng, recover=ph.recover_all, collisions=ph.collisions)
    ph.hooks = ref
    said: list[str] = []
    for _ in range(2000):
        if s.play_mode == PM.time_over:
            break
        if s.play_mode == PM.before_kick_off and s.stoppage >= 3:
            ref.kick_off()
        if s.play_mode not in (PM.before_kick_off,) and s.ball_catcher < 0:
            chase(ph, s)
        ph.apply_legs()
        ph.reset_command_flags()
        clock_step(s, ref.analyse, ph.inc_movable_objects, ph.turn_movable_objects)
        ph.update_stamina()
        ph.reset_state_flags()
        said += s.referee_said
        s.referee_said.clear()
    return s, ref, said


def chase(ph: Physics, s: GameState) -> None:
    """Everyone runs at the ball and kicks it toward the opponents' goal."""
    for i in np.flatnonzero(s.enabled):
        if s.command_done[i]:
            continue
        rel = s.pos[BALL] - s.pos[i]
        goal_x = 52.5 * SIDES[i]
        if math.hypot(*rel) <= KICKABLE:
            to_goal = math.atan2(-s.pos[BALL, 1], goal_x - s.pos[BALL, 0])
            ph.kick(i, 100.0, math.degrees(to_goal - s.body_committed[i]))
            s.command_done[i] = True
            continue
        turn = math.degrees(math.atan2(rel[1], rel[0]) - s.body_committed[i])
        turn = (turn + 180.0) % 360.0 - 180.0
        if abs(turn) > 15.0:
            ph.turn(i, turn)
            s.command_done[i] = True
        else:
            ph.dash(i, 100.0)


def test_a_short_game_runs_to_time_over_through_both_halves():
    s, ref, said = play(seed=5)
    assert s.play_mode == PM.time_over
    assert said[0] == "kick_off_l" and said[-1] == "time_over"
    assert "half_time" in said and "kick_off_r" in said
    assert said.count("play_on") >= 2
    # every message is a play mode's name or one of the other referee messages
    others = ("goal_", "half_time", "time_up", "time_extended", "yellow_card_", "red_card_",
              "foul_", "goalie_catch_ball_")
    assert all(m in PLAYMODE_BY_NAME or m.startswith(others) for m in said)
    goals = [m for m in said if m.startswith("goal_") and m[5] in "lr" and m[6] == "_"]
    assert len(goals) == s.score.sum()
    # the game ends at normal time (scores differ) or after extra time
    assert s.time in (400, 600)
    assert ("time_extended" in said) == (s.time == 600)


def test_same_seed_same_game_other_seed_other_game():
    a = play(seed=7)
    b = play(seed=7)
    c = play(seed=8)
    assert a[2] == b[2]
    assert np.array_equal(a[0].pos, b[0].pos)
    assert a[2] != c[2] or not np.array_equal(a[0].pos, c[0].pos)
