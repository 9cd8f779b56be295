"""The logs on a state driven by the real physics: commands parsed, steps taken, rcg read back."""

from __future__ import annotations

import io
import math

import numpy as np

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.commands import Dash, Kick, Turn, parse_player
from domains.soccer.rcg import RcgWriter, read_rcg
from domains.soccer.rcl import RclWriter
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import first_kick_off_assignment, generate_types_from_seed
from domains.soccer.server.physics import Physics
from domains.soccer.server.state import BALL, GOALIE, STAND, GameState, unum_of


def test_a_short_game_of_chasers_is_logged_and_read_back(tmp_path):
    sp, pp = ServerParams(), PlayerParams(random_seed=3)
    types = generate_types_from_seed(sp, pp, 3)
    state = GameState(team_names=["left", "right"])
    state.enabled[:] = True
    state.goalie[[0, 11]] = True
    state.flags[:] = STAND
    state.flags[[0, 11]] |= GOALIE
    for i in range(22):
        side = 1 if i < 11 else -1
        state.pos[i] = (-side * (5 + 3 * unum_of(i)), (unum_of(i) - 6) * 4.0)
    first_kick_off_assignment(state, types, pp, sp)
    physics = Physics(sp, state, np.random.default_rng(1))
    rcg = RcgWriter(tmp_path, sp, pp, types, fixed=True)
    rcl = RclWriter(io.StringIO(), sp)
    state.play_mode = PlayMode.play_on
    for _cycle in range(200):
        for i in range(22):
            to_ball = state.pos[BALL] - state.pos[i]
            rel = math.degrees(math.atan2(to_ball[1], to_ball[0]) - state.body[i])
            rel = (rel + 180) % 360 - 180
            if np.hypot(*to_ball) < 1.0:
                text = f"(kick 50 {rel:.2f})"
            elif abs(rel) > 20:
                text = f"(turn {rel:.3f})"
            else:
                text = f"(dash {80 + i:.1f})"
            rcl.player(state, "left" if i < 11 else "right", unum_of(i), text)
            for cmd in parse_player(text):
                if isinstance(cmd, Dash):
                    physics.dash(i, cmd.power, cmd.dir)
                elif isinstance(cmd, Turn):
                    physics.turn(i, cmd.moment)
                elif isinstance(cmd, Kick):
                    physics.kick(i, cmd.power, cmd.dir)
        physics.apply_legs()
        physics.reset_command_flags()
        physics.inc_movable_objects()
        state.time += 1
        physics.update_stamina()
        rcg.write_cycle(state)
        physics.reset_state_flags()
    path = rcg.close(state)
    log = read_rcg(path)
    assert len(log.shows) == 200 and log.shows[-1].time == 200
    arrays = log.arrays()
    # the log holds the state to its quantisation, cycle after cycle
    assert np.allclose(arrays["pos"][-1], state.pos[:22], atol=5e-5)
    assert arrays["type_id"][-1].tolist() == state.type_id.tolist()
    assert arrays["type_id"][-1, :11].tolist() == [0, *range(1, 11)]
    assert (np.diff(arrays["stamina"], axis=0) != 0).any()  # dashing costs stamina
    assert log.shows[-1].players[5].counts[1] == state.counts[5, 1] > 0
