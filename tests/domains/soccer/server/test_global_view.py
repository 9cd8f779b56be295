"""The online coach's see_global: the real server's lines re-created from the state they show."""

from __future__ import annotations

import math

import pytest

from domains.soccer.params import ServerParams
from domains.soccer.protocol.render import render
from domains.soccer.server.global_view import global_view
from domains.soccer.server.state import LEFT, RIGHT, player_index
from tests.domains.soccer.sensor_messages import SEE_GLOBAL
from tests.domains.soccer.server.test_vision import make_state, state_from_see_global


@pytest.mark.parametrize("line", SEE_GLOBAL, ids=lambda line: line[:16])
def test_see_global_lines_are_the_servers(line):
    state = state_from_see_global(line)
    state.time = int(line.split()[1])
    assert render(global_view(ServerParams(), state, side=LEFT)) == line


def test_flags_cards_pointing_and_fixed_names():
    s = make_state(l2=(1.0, 2.0), l3=(3.0, 4.0), r4=(-5.0, 6.0), r5=(0.0, 0.0))
    l2, l3, r4, r5 = (player_index(LEFT, 2), player_index(LEFT, 3), player_index(RIGHT, 4),
                      player_index(RIGHT, 5))
    s.tackle_cycles[l2] = 5
    s.yellow[l2] = 1
    s.foul_cycles[l3] = 2
    s.red[r4] = True
    s.kick_cycles[r4] = 0
    s.arm_target[r5] = (0.0, -10.0)  # straight "up": -90 degrees absolute
    s.foul_cycles[r5] = 1  # the pointing form never shows f
    s.body_committed[r5] = math.radians(45.0)
    s.arm_timer[r5] = 0
    text = render(global_view(ServerParams(fixed_teamname_r="OPP"), s, side=LEFT))
    assert text == ('(see_global 0 ((g r) 52.5 0) ((g l) -52.5 0) ((b) 0 0 0 0)'
                    ' ((p "HELIOS_L" 2) 1 2 0 0 0 0 t y) ((p "HELIOS_L" 3) 3 4 0 0 0 0 f)'
                    ' ((p "OPP" 4) -5 6 0 0 0 0 k r) ((p "OPP" 5) 0 0 0 0 45 0 -90))')
    look = render(global_view(ServerParams(), s, "look", side=RIGHT))
    assert look.startswith('(ok look 0 ((g r) 52.5 0)')
    assert '((p "HELIOS_L" 2) 1 2 0 0 0 0 t)' in look and '((p "HELIOS_R" 4) -5 6 0 0 0 0)' in look
