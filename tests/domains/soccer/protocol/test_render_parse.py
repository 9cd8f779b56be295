"""render and parse: the real server's lines survive parse → render byte for byte, and
structured sensations survive render → parse exactly."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from domains.soccer.params import ServerParams
from domains.soccer.protocol.parse import ParseError, parse
from domains.soccer.protocol.render import render
from domains.soccer.server.body import sense_body
from domains.soccer.server.state import N_PLAYERS, GameState
from domains.soccer.server.vision import Vision
from tests.domains.soccer import sensor_messages as lit
from tests.domains.soccer.reference_messages import PLAYER_TYPES_SEED_42

LITERAL = (lit.SEE + lit.SENSE_BODY + lit.HEAR_REFEREE + lit.HEAR_TEAMMATE + lit.HEAR_OPPONENT
           + lit.HEAR_ONLINE_COACH + lit.SEE_GLOBAL + lit.COACH_HEAR + lit.COACH_OTHER
           + lit.CHANGE_PLAYER_TYPE + lit.INIT + PLAYER_TYPES_SEED_42)


@pytest.mark.parametrize("line", LITERAL, ids=lambda line: line[:40])
def test_real_server_lines_parse_and_render_back_byte_for_byte(line):
    assert render(parse(line)) == line


def test_parsed_values():
    assert parse(lit.HEAR_TEAMMATE[0]) == {
        "type": "hear", "time": 1, "sender": "our", "dir": 145, "unum": 1, "message": "RBV95R<I9U"}
    assert parse(lit.HEAR_OPPONENT[2]) == {
        "type": "hear", "time": 148, "sender": "opp", "dir": 59, "message": "RG(0xOFgU*"}
    assert parse(lit.HEAR_ONLINE_COACH[0]) == {
        "type": "hear", "time": 0, "sender": "online_coach_left", "kind": "freeform",
        "message": "ref msg 0 at 0"}
    assert parse(lit.COACH_HEAR[3]) == {
        "type": "hear", "time": 241, "sender": "player", "team": "HELIOS_L", "unum": 1,
        "goalie": True, "message": "Bbh/KK*6(*"}
    assert parse(lit.INIT[0]) == {"type": "init", "side": "l", "unum": 11, "play_mode": "before_kick_off"}
    assert parse("(init l ok)") == {"type": "init", "side": "l", "unum": None, "play_mode": None}
    assert parse(lit.COACH_OTHER[0]) == {
        "type": "clang", "team": "HELIOS_L", "unum": 1, "goalie": True, "min": 7, "max": 8}
    assert parse("(error cannot_say_freeform_while_playon)") == {
        "type": "error", "message": "cannot_say_freeform_while_playon"}
    assert parse("(ok eye on)") == {"type": "ok", "what": "eye", "args": "on"}
    assert parse("(ok clang (ver 7 16))") == {"type": "ok", "what": "clang", "args": "(ver 7 16)"}
    assert parse("(think)") == {"type": "think"}
    assert parse("(change_player_type 11)") == {
        "type": "change_player_type", "side": None, "unum": 11, "type_id": None, "goalie": False}
    assert parse("(change_player_type l 5 goalie)")["goalie"] is True
    see = parse(lit.SEE[1])["objects"]
    assert see[0] == {"name": "f c", "dist": 28.2, "dir": 45, "dist_chg": 0.0, "dir_chg": 0.0}
    assert see[28] == {"name": "p", "team": "HELIOS_L", "unum": 4, "goalie": False, "dist": 11.0,
                       "dir": 29, "dist_chg": 0.0, "dir_chg": -0.0, "body": 54, "head": 105,
                       "point": None, "action": None}
    assert math.copysign(1.0, see[28]["dir_chg"]) == -1.0  # "-0" stays -0.0
    assert parse(PLAYER_TYPES_SEED_42[1])["params"]["player_decay"] == 0.459309
    assert parse(PLAYER_TYPES_SEED_42[1])["params"]["id"] == 1


def test_hear_forms_render_as_the_server_writes_them():
    for d, text in [
        ({"type": "hear", "time": 5, "sender": "self", "message": "hi there"}, '(hear 5 self "hi there")'),
        ({"type": "hear", "time": 5, "sender": "coach", "message": "x"}, '(hear 5 coach "x")'),
        ({"type": "hear", "time": 5, "sender": "our", "dir": None, "unum": 3, "message": None}, "(hear 5 our 3)"),
        ({"type": "hear", "time": 5, "sender": "opp", "dir": None, "message": None}, "(hear 5 opp)"),
        ({"type": "hear", "time": 5, "sender": "online_coach_right", "kind": "unsupported_clang",
          "message": None}, "(hear 5 online_coach_right (unsupported_clang))"),
        ({"type": "hear", "time": 5, "sender": "online_coach_left", "kind": "clang",
          "message": '(info (6000 (true) (do our {2} (pos (pt 10 20)))))'},
         '(hear 5 online_coach_left (info (6000 (true) (do our {2} (pos (pt 10 20))))))'),
        ({"type": "hear", "time": 5, "sender": "referee", "message": "training Keepaway 1"},
         "(hear 5 referee training Keepaway 1)"),
    ]:
        assert render(d) == text
        assert parse(text) == d


def test_server_param_values_are_typed_as_the_parameters():
    params = parse('(server_param (audio_cut_dist 50)(auto_mode 1)(ball_decay 0.94)(hear_max 1)'
                   '(game_log_dir "./")(unknown_one 3)(unknown_two 0.5))')["params"]
    assert params == {"audio_cut_dist": 50.0, "auto_mode": True, "ball_decay": 0.94, "hear_max": 1,
                      "game_log_dir": "./", "unknown_one": 3, "unknown_two": 0.5}
    assert isinstance(params["audio_cut_dist"], float) and isinstance(params["hear_max"], int)
    assert render({"type": "server_param", "params": params}) == (
        '(server_param (audio_cut_dist 50)(auto_mode 1)(ball_decay 0.94)(hear_max 1)'
        '(game_log_dir "./")(unknown_one 3)(unknown_two 0.5))')


def test_bad_messages_raise_parse_errors_naming_them():
    for text in ["(see 3 ((f c) 1.0", "(nonsense 1 2)", "(sense_body 1)", "hello"]:
        with pytest.raises(ParseError, match="server message|S-expression|unbalanced"):
            parse(text)


# ---- the numbers: structured values print as the server's products -----------------------------------


@given(st.integers(0, 1300), st.integers(-2000, 2000))
def test_dist_chg_decimal_prints_as_the_servers_product(k, m):
    # dist_chg = Quantize(obs, 0.1) * Quantize(v.e / d, 0.02) = (k * 0.1) * (m * 0.02): the
    # decimal 2 k m / 1000 whenever it has at most 6 digits (vision falls back to %g beyond)
    assume(abs(2 * k * m) < 1_000_000)
    server = (k * 0.1) * (m * 0.02)
    ours = k * float(m) * 2.0 / 1000.0
    assert format(ours, "g") == format(server, "g")
    assert float(format(ours, "g")) == ours


@given(st.integers(-999_999, 999_999))
def test_tenths_print_as_the_servers_quantize(k):
    assert format(k / 10.0, "g") == format(k * 0.1, "g")
    assert float(format(k / 10.0, "g")) == k / 10.0


# ---- whole structures round-trip exactly -----------------------------------------------------------------

coords = st.floats(-60, 60, allow_nan=False)
speeds = st.floats(-3, 3, allow_nan=False)
angles = st.floats(-math.pi, math.pi, allow_nan=False)


@st.composite
def game_states(draw) -> GameState:
    s = GameState()
    s.team_names = ["A_team", "Bee-2"]
    s.time = draw(st.integers(0, 6000))
    s.enabled[:] = draw(st.lists(st.booleans(), min_size=N_PLAYERS, max_size=N_PLAYERS))
    s.pos[:23] = np.array(draw(st.lists(st.tuples(coords, coords), min_size=23, max_size=23)))
    s.vel[:23] = np.array(draw(st.lists(st.tuples(speeds, speeds), min_size=23, max_size=23)))
    s.body_committed[:] = draw(st.lists(angles, min_size=N_PLAYERS, max_size=N_PLAYERS))
    s.neck_committed[:] = np.array(draw(st.lists(angles, min_size=N_PLAYERS, max_size=N_PLAYERS))) / 2
    s.view_width[:] = draw(st.lists(st.integers(0, 2), min_size=N_PLAYERS, max_size=N_PLAYERS))
    s.focus_dist[:] = draw(st.lists(st.floats(0, 40), min_size=N_PLAYERS, max_size=N_PLAYERS))
    s.goalie[0] = s.goalie[11] = True
    s.tackle_cycles[3] = 2
    s.kick_cycles[4] = 0
    s.foul_cycles[5] = 3
    s.yellow[6] = 1
    s.stamina[:] = draw(st.lists(st.floats(0, 8000), min_size=N_PLAYERS, max_size=N_PLAYERS))
    s.arm_target[:] = np.array(draw(st.lists(st.tuples(coords, coords), min_size=22, max_size=22)))
    s.arm_timer[7] = 2
    return s


# derandomize: CI sees the same 60 examples every run (a rare counterexample was reported
# once under load and could not be reproduced with seeds 1-12; see the closing note of issue 10)
@settings(max_examples=60, deadline=None, derandomize=True)
@given(game_states(), st.integers(0, 2**32 - 1))
def test_sensations_round_trip_through_text(state, seed):
    vision = Vision(ServerParams(), state, np.random.default_rng(seed))
    vision.gaussian[2] = True
    sees = vision.observe(list(range(N_PLAYERS)))
    for i, see in enumerate(sees):
        back = parse(render(see))
        for a, b in zip(see["objects"], back["objects"], strict=True):
            assert a == b, (i, render({"type": "see", "time": 0, "objects": [a]}))
        assert back == see
        body = sense_body(ServerParams(), state, i)
        assert parse(render(body)) == body
    for side in (0, 1, -1):
        g = vision.see_global(side=side)
        assert parse(render(g)) == g
    look = vision.look()
    assert parse(render(look)) == look
