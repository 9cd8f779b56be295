"""The referee driven by the real physics: its hooks, its step parts, noise off.

The step is ``Stadium::step`` as spec §3 orders it (the world's job; done
here by hand): legs, command flags, motion (or turning before kick-off),
the clock, ``analyse``, stamina, state flags.
"""

from __future__ import annotations

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import apply_type, default_type
from domains.soccer.server.physics import Physics
from domains.soccer.server.referee import Referee
from domains.soccer.server.state import BALL, GOALIE, STAND, GameState
from tests.domains.soccer.server.referee_support import clock_step, lp, rp, spread_positions

PM = PlayMode


class World:
    def __init__(self) -> None:
        self.params = ServerParams(player_rand=0.0, ball_rand=0.0, kick_rand=0.0)
        s = GameState()
        s.team_names = ["LEFT", "RIGHT"]
        s.enabled[:] = True
        s.flags[:] = STAND
        for g in (lp(1), rp(1)):
            s.goalie[g] = True
            s.flags[g] |= GOALIE
        for i in range(22):
            apply_type(s, i, default_type(self.params))
        s.pos[:22] = spread_positions()
        self.state = s
        rng = np.random.default_rng(1)
        self.physics = Physics(self.params, s, rng)
        self.ref = Referee(self.params, s, rng, recover=self.physics.recover_all,
                           collisions=self.physics.collisions)
        self.physics.hooks = self.ref

    def step(self, n: int = 1) -> None:
        ph = self.physics
        for _ in range(n):
            ph.apply_legs()
            ph.reset_command_flags()
            clock_step(self.state, self.ref.analyse, ph.inc_movable_objects,
                       ph.turn_movable_objects)
            ph.update_stamina()
            ph.reset_state_flags()

    def run_until_mode_changes(self, limit: int = 200) -> PlayMode:
        pm = self.state.play_mode
        for _ in range(limit):
            self.step()
            if self.state.play_mode != pm:
                return self.state.play_mode
        raise AssertionError(f"still {pm.name} after {limit} cycles")


def test_kick_off_play_on_goal_and_the_kick_off_after_it():
    w = World()
    s = w.state
    w.step()
    assert w.ref.kick_off() and s.play_mode == PM.kick_off_l
    s.pos[lp(10)] = (-0.5, 0.0)
    w.step()
    assert w.physics.kick(lp(10), 30.0, 0.0)
    assert s.play_mode == PM.play_on
    # a shot from 12 m out: the ball runs along y = 0 into the right goal
    w.step()
    s.pos[BALL] = (40.5, 0.0)
    s.vel[BALL] = 0.0
    s.pos[lp(9)] = (40.0, 0.0)
    w.step()
    assert w.physics.kick(lp(9), 100.0, 0.0)
    s.referee_said.clear()
    assert w.run_until_mode_changes() == PM.goal_l
    assert s.score.tolist() == [1, 0] and s.referee_said == ["goal_l_1"]
    assert w.run_until_mode_changes() == PM.kick_off_r
    assert s.pos[BALL].tolist() == [0.0, 0.0]
    assert (s.pos[:11, 0] <= 0.0).all()


def test_back_pass_caught_through_the_physics_catch():
    w = World()
    s = w.state
    w.ref.change_mode(PM.play_on)
    s.pos[lp(1)] = (-50.0, 0.0)   # facing the field (body 0)
    s.pos[lp(4)] = (-44.0, 0.0)
    s.body_committed[lp(4)] = s.body[lp(4)] = np.pi
    s.pos[BALL] = (-44.6, 0.0)
    w.step()
    assert w.physics.kick(lp(4), 20.0, 0.0)   # a soft pass back to the goalie
    for _ in range(40):
        w.step()
        if np.hypot(*(s.pos[BALL] - s.pos[lp(1)])) < 1.0:  # inside the 1.2 m catchable area
            break
    s.referee_said.clear()
    assert w.physics.catch(lp(1), 0.0)
    assert s.play_mode == PM.back_pass_l
    assert s.referee_said == ["goalie_catch_ball_l", "back_pass_l"]
    assert s.ball_catcher == -1
    assert w.run_until_mode_changes() == PM.indirect_free_kick_r


def test_legal_catch_holds_the_ball_and_the_goalie_kicks_it_out():
    w = World()
    s = w.state
    w.ref.change_mode(PM.play_on)
    s.pos[lp(1)] = (-50.0, 0.0)
    s.pos[rp(9)] = (-44.0, 0.0)
    s.body_committed[rp(9)] = s.body[rp(9)] = np.pi
    s.pos[BALL] = (-44.6, 0.0)
    w.step()
    assert w.physics.kick(rp(9), 20.0, 0.0)   # a weak shot
    for _ in range(40):
        w.step()
        if np.hypot(*(s.pos[BALL] - s.pos[lp(1)])) < 1.0:  # inside the 1.2 m catchable area
            break
    assert w.physics.catch(lp(1), 0.0)
    assert s.play_mode == PM.free_kick_l and s.ball_catcher == lp(1)
    w.step(3)
    held = s.pos[BALL] - s.pos[lp(1)]
    assert abs(np.hypot(*held) - (0.3 + 0.085)) < 1e-9   # held in front of him
    assert w.physics.kick(lp(1), 100.0, 0.0)
    assert s.play_mode == PM.play_on and s.ball_catcher == -1
