"""The stadium: connecting, substitutions, move rules, the clock in the step, the coach channel."""

from __future__ import annotations

import numpy as np
import pytest

from domains.soccer.params import ServerParams
from domains.soccer.server.field import PlayMode
from domains.soccer.server.stadium import ConnectError, Stadium
from domains.soccer.server.state import LEFT, RIGHT


def stadium(**params) -> Stadium:
    st = Stadium(ServerParams(**params), rng=np.random.default_rng(1))
    for _ in range(3):
        st.connect_player("A")
    st.connect_player("B")
    st.connect_coach("A", protocol="text")
    return st


def replies(st: Stadium, key=("coach", LEFT)) -> list[str]:
    return [m for m in st.sensations()[key] if m.startswith(("(ok", "(warning", "(error",
                                                             "(change_player_type"))]


def test_unums_follow_connection_order_and_teams_fill_up():
    st = stadium()
    assert sorted(st.players) == [0, 1, 2, 11]
    with pytest.raises(ConnectError, match="no_more_team"):
        st.connect_player("C")
    with pytest.raises(ConnectError, match="illegal_teamname"):
        st.connect_player("bad name")
    first = st.sensations()[("player", 1)]
    assert first[0] == "(init l 2 before_kick_off)"
    assert first[1].startswith("(server_param ") and first[2].startswith("(player_param ")
    assert first[3:21] == [m for m in first if m.startswith("(player_type ")]
    assert first[21] == "(ok synch_see)" and first[22].startswith("(sense_body 0 ")


def test_substitutions_follow_the_online_coach_rules():
    st = stadium()
    st.sensations()
    st.coach_command(LEFT, "(change_player_type 2 5)")
    st.coach_command(LEFT, "(change_player_type 3 5)")  # type 5 already on the field
    st.coach_command(LEFT, "(change_player_type 9 4)")  # not connected
    st.coach_command(LEFT, "(change_player_type 2 18)")
    sent = st.sensations()
    got = [m for m in sent[("coach", LEFT)] if m.startswith(("(ok", "(warning", "(error",
                                                            "(change_player_type"))]
    # the broadcast reaches the coach before the ok, as Stadium::substitute sends it first
    assert got == ["(change_player_type 2 5)", "(ok change_player_type 2 5)",
                   "(warning max_of_that_type_on_field)", "(warning no_such_player)",
                   "(error out_of_range_player_type)"]
    assert st.state.type_id[1] == 5
    # the opponents learn that a player changed, not to which type
    assert "(change_player_type 2)" in sent[("player", 11)]
    assert "(change_player_type 2 5)" in sent[("player", 0)]
    st.change_mode(PlayMode.play_on)
    st.coach_command(LEFT, "(change_player_type 3 6)")
    assert replies(st) == ["(warning cannot_sub_while_playon)"]


def test_substitutions_after_kick_off_count_against_subs_max():
    st = stadium()
    st.start()
    assert st.state.play_mode == PlayMode.kick_off_l
    st.step()
    st.sensations()
    st.change_mode(PlayMode.free_kick_l)
    for unum, t in ((1, 7), (2, 8), (3, 9), (1, 10)):
        st.coach_command(LEFT, f"(change_player_type {unum} {t})")
    got = [r for r in replies(st) if r.startswith(("(ok", "(warning"))]
    assert got == ["(ok change_player_type 1 7)", "(ok change_player_type 2 8)",
                   "(ok change_player_type 3 9)", "(warning no_subs_left)"]


def test_first_kick_off_assigns_types_goalie_first():
    st = Stadium(rng=np.random.default_rng(1))
    st.connect_player("A")
    st.connect_player("A", goalie=True)
    st.connect_player("A")
    st.sensations()
    st.start()
    assert st.state.type_id[:3].tolist() == [1, 0, 2]
    msgs = st.sensations()[("player", 0)]
    assert "(change_player_type 1 1)" in msgs and "(change_player_type 3 2)" in msgs


def test_move_only_before_kick_off_and_mirrored_for_the_right_side():
    st = stadium()
    st.player_command(11, "(move -10 5)")
    assert st.state.pos[11].tolist() == [10.0, -5.0]
    st.player_command(0, "(move 10 0)")
    assert "(warning moving_to_opponent_field)" in replies(st, ("player", 0))
    st.start()
    st.step()
    before = st.state.pos[1].copy()
    st.player_command(1, "(move -30 0)")
    assert st.state.pos[1].tolist() == before.tolist()


def test_clock_stands_in_stoppages_and_before_kick_off():
    st = stadium()
    for _ in range(3):
        st.step()
    assert (st.state.time, st.state.stoppage) == (0, 3)
    st.start()
    st.step()
    assert (st.state.time, st.state.stoppage) == (1, 0)
    st.change_mode(PlayMode.goal_l)
    st.step()
    st.step()
    assert (st.state.time, st.state.stoppage) == (1, 2)


def test_coach_say_goes_through_the_channel_with_the_servers_replies():
    st = stadium()
    st.sensations()
    st.coach_command(LEFT, '(say (freeform "hello"))')
    st.coach_command(LEFT, "(say (info (6000 (true) (do our {2} (pos (pt 0 0))))))")
    st.coach_command(LEFT, "(say (nonsense))")
    st.coach_command(LEFT, "(eye on)")
    assert replies(st) == ["(ok say)", "(ok say)", "(error could_not_parse_say)", "(ok eye on)"]
    st.change_mode(PlayMode.play_on)
    st.coach_command(LEFT, '(say (freeform "now"))')
    assert replies(st) == ["(error cannot_say_freeform_while_playon)"]
    # The right team has no coach; the left coach now gets see_global every cycle.
    st.step()
    assert any(m.startswith("(see_global ") for m in st.sensations()[("coach", LEFT)])
    assert RIGHT not in st.coaches


def test_sense_body_reports_the_steps_collisions():
    st = stadium(player_rand=0.0)
    st.start()
    st.state.pos[0] = (-10.0, 0.0)
    st.state.pos[1] = (-10.2, 0.0)  # overlapping: sizes 0.3 + 0.3
    st.step()
    body = [m for m in st.sensations()[("player", 0)] if m.startswith("(sense_body")][-1]
    assert "(collision (player))" in body
    st.step()
    body = [m for m in st.sensations()[("player", 0)] if m.startswith("(sense_body")][-1]
    assert "(collision none)" in body


def test_the_online_coach_hears_its_players():
    st = stadium()
    st.sensations()
    st.player_command(0, "(say hello)")
    st.step()
    heard = [m for m in st.sensations()[("coach", LEFT)] if m.startswith("(hear")]
    assert heard == ['(hear 0 (p "A" 1) "hello")']
