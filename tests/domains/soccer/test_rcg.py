"""The rcg v6 writer and reader, checked against the reference server's real show line."""

from __future__ import annotations

import gzip
import io
import math
from datetime import datetime

import numpy as np
import pytest

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol.init_msgs import player_type_msg
from domains.soccer.rcg import RcgError, RcgWriter, read_rcg, state_from_show, team_name_score
from domains.soccer.rcg_reader import parse_show
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import generate_types_from_seed
from domains.soccer.server.state import (
    GOALIE,
    STAND,
    VIEW_NARROW,
    VIEW_NORMAL,
    VIEW_WIDE,
    YELLOW_CARD,
    GameState,
)
from tests.domains.soccer.reference_messages import APPENDIX_A_SHOW, PLAYER_TYPES_SEED_42

SP = ServerParams()
PP = PlayerParams(random_seed=42)
TYPES = generate_types_from_seed(SP, PP, 42)
START = datetime(2024, 3, 25, 12, 30, 0)


def writer(stream=None, **kw) -> RcgWriter:
    return RcgWriter(stream if stream is not None else io.StringIO(), SP, PP, TYPES,
                     start_time=START, **kw)


def test_appendix_a_show_line_round_trip_is_byte_identical():
    show = parse_show(APPENDIX_A_SHOW)
    assert show.time == 30 and show.ball == (44.7247, 0.3719, 0.1133, -0.7255)
    goalie = show.players[0]
    assert (goalie.side, goalie.unum, goalie.type_id, goalie.state) == ("l", 1, 0, STAND | GOALIE)
    assert math.copysign(1.0, goalie.vx) == -1.0  # "-0" is kept
    assert goalie.focus == ("l", 11) and show.players[10].focus is None
    assert show.players[6].stamina == 7999.6 and show.players[6].capacity == 130550
    assert show.players[10].counts == (1, 19, 115, 0, 1, 136, 4, 3, 0, 0, 30, 0)
    assert writer().show_line(state_from_show(show)) == APPENDIX_A_SHOW + "\n"


def test_header_lines():
    out = io.StringIO()
    writer(out)
    lines = out.getvalue().split("\n")
    assert lines[0] == "ULG6"
    assert lines[1].startswith("(server_param (audio_cut_dist 50)(auto_mode 0)(back_dash_rate 0.7)")
    assert lines[1].count(")(") + 1 == 204 and "(random_seed -1)" in lines[1]
    assert lines[2].startswith("(player_param (allow_mult_default_type 0)") and "(random_seed 42)" in lines[2]
    assert lines[3:8] == PLAYER_TYPES_SEED_42
    assert lines[20].startswith("(player_type (id 17)") and lines[21] == ""


def _game_state() -> GameState:
    s = GameState(play_mode=PlayMode.before_kick_off, team_names=["HELIOS_base", "opp"])
    return s


def test_cycles_modes_teams_unconnected_and_the_end(tmp_path):
    w = RcgWriter(tmp_path, SP, PP, TYPES, start_time=START)
    assert w.path == tmp_path / "incomplete.rcg"
    s = _game_state()
    s.enabled[0] = True
    s.flags[0] = STAND | GOALIE
    s.pos[0] = (-50.0, 0.0)
    assert not w.write_cycle(s)  # before_kick_off writes nothing
    s.play_mode, s.time = PlayMode.kick_off_l, 0
    assert w.write_cycle(s)
    s.play_mode, s.time = PlayMode.play_on, 1
    s.arm_timer[0], s.arm_target[0] = 3, (10.123456, -3.0)  # pointed 3 cycles ago
    s.attention[0] = 12
    w.write_cycle(s)
    s.time = 2
    s.score[0] = 1
    w.write_cycle(s)
    s.play_mode, s.time = PlayMode.time_over, 6000
    w.write_cycle(s)
    assert not w.write_cycle(s)  # one final cycle only
    w.write_msg(6000, "two\nlines", board=2)
    final = w.close(s)
    assert final == tmp_path / "20240325123000-HELIOS_base_1-vs-opp_0.rcg"
    assert not (tmp_path / "incomplete.rcg").exists()
    lines = final.read_text().split("\n")[21:]
    assert lines[0] == "(playmode 0 kick_off_l)"
    assert lines[1] == "(team 0 HELIOS_base opp 0 0)"
    assert lines[2].startswith("(show 0 ((b) 0 0 0 0) ((l 1) 0 0x9 -50 0 0 0 0 0 (v h 120) (fp 0 0) "
                               "(s 8000 1 1 130600) (c 0 0 0 0 0 0 0 0 0 0 0 0)) ((l 2) 0 0 -6 -37 0 0 0 0 (v h 90)")
    assert lines[2].endswith("((r 11) 0 0 33 -37 0 0 0 0 (v h 90) (fp 0 0) (s 8000 1 1 130600) "
                             "(c 0 0 0 0 0 0 0 0 0 0 0 0)))")
    assert lines[3] == "(playmode 1 play_on)"
    assert lines[4].startswith("(show 1 ((b) 0 0 0 0) ((l 1) 0 0x9 -50 0 0 0 0 0 10.1235 -3 (v h 120) "
                               "(fp 0 0) (s 8000 1 1 130600) (f r 2) (c ")
    assert lines[5] == "(team 2 HELIOS_base opp 1 0)" and lines[6].startswith("(show 2 ")
    assert lines[7] == "(playmode 6000 time_over)" and lines[8].startswith("(show 6000 ")
    assert lines[9] == '(msg 6000 2 "two lines")'
    assert lines[10] == '(msg 6000 1 "(result 202403251230 HELIOS_base_1-vs-opp_0)")'
    assert lines[11] == "(team 6000 HELIOS_base opp 1 0)" and lines[12] == ""
    # and the reader gives it all back
    log = read_rcg(final)
    assert log.version == 6 and len(log.player_types) == 18
    assert player_type_msg(log.player_types[3]) == player_type_msg(TYPES[3])  # 6 digits kept
    assert log.server_params["half_time"] == 300 and log.server_params["back_passes"] is True
    assert log.server_params["game_log_dir"] == "./" and log.player_params["random_seed"] == 42
    assert [sh.time for sh in log.shows] == [0, 1, 2, 6000]
    assert [sh.play_mode for sh in log.shows] == ["kick_off_l", "play_on", "play_on", "time_over"]
    assert log.shows[2].team.score_l == 1 and log.play_modes[0] == (0, "kick_off_l")
    p = log.shows[1].players[0]
    assert p.point == (10.1235, -3.0) and p.focus == ("r", 2) and p.state == 0x9
    assert log.shows[0].players[1].x == -6 and log.shows[0].players[12].x == 6
    assert log.messages[-1] == (6000, 1, "(result 202403251230 HELIOS_base_1-vs-opp_0)")
    arrays = log.arrays()
    assert arrays["pos"].shape == (4, 22, 2) and arrays["time"].tolist() == [0, 1, 2, 6000]
    assert arrays["pos"][0, 0].tolist() == [-50.0, 0.0] and arrays["state"][0, 0] == 0x9
    assert arrays["pos"][0, 11].tolist() == [3.0, -37.0] and arrays["play_mode"][1] == "play_on"


def test_fixed_name_is_kept_and_gz_compression(tmp_path):
    w = RcgWriter(tmp_path, SP, PP, TYPES, fixed=True, start_time=START)
    s = _game_state()
    s.play_mode = PlayMode.play_on
    w.write_cycle(s)
    assert w.close(s) == tmp_path / "rcssserver.rcg"
    sp = SP.changed(game_log_compression=6, game_log_dated=False)
    w = RcgWriter(tmp_path / "gz", sp, PP, TYPES, start_time=START)
    w.write_cycle(s)
    path = w.close(s)
    assert path.name == "HELIOS_base_0-vs-opp_0.rcg.gz"
    assert gzip.decompress(path.read_bytes()).startswith(b"ULG6\n(server_param ")
    assert len(read_rcg(path).shows) == 1


def test_names_for_missing_teams_coaches_and_penalties():
    assert team_name_score(("A", ""), (2, 0)) == "A_2-vs-null"
    assert team_name_score(("A", "B"), (1, 1), ("coachA", "")) == "A_coachA_1-vs-B_1"
    assert team_name_score(("A", "B"), (1, 1), penalties=(4, 1, 3, 2)) == "A_1_4w-vs-B_1_3"
    assert team_name_score(("A", "B"), (2, 1), penalties=(4, 1, 3, 2)) == "A_2-vs-B_1"


def test_no_team_line_while_there_are_no_teams():
    out = io.StringIO()
    w = writer(out)
    s = GameState(play_mode=PlayMode.play_on)
    w.write_cycle(s)
    s.team_names[0] = "A"
    s.time = 1
    w.write_cycle(s)
    records = [line.split(" ")[0] for line in out.getvalue().split("\n")[21:] if line]
    assert records == ["(playmode", "(show", "(team", "(show"]
    assert "(team 1 A null 0 0)" in out.getvalue()


def test_team_line_with_penalties_and_states_in_hex():
    out = io.StringIO()
    w = writer(out)
    s = _game_state()
    s.play_mode = PlayMode.penalty_ready_l
    s.penalties[:] = (2, 1, 1, 1)
    s.enabled[3] = True
    s.flags[3] = STAND | YELLOW_CARD
    s.flags[4] = YELLOW_CARD  # a disabled player keeps his card bits
    w.write_cycle(s)
    text = out.getvalue()
    assert "(team 0 HELIOS_base opp 0 0 2 1 1 1)" in text
    assert "((l 4) 0 0x40001 " in text and "((l 5) 0 0x40000 -15 -37 " in text


def test_visible_angles_synch_and_not():
    s = _game_state()
    s.play_mode = PlayMode.play_on
    s.enabled[:] = True
    s.view_width[:3] = (VIEW_NARROW, VIEW_NORMAL, VIEW_WIDE)
    s.view_quality[2] = 0
    line = writer().show_line(s)
    assert "((l 1) 0 0 0 0 0 0 0 0 (v h 60)" in line and "(v h 120)" in line and "(v l 180)" in line
    synch = np.ones(22, dtype=bool)
    synch[:2] = False
    line = writer(synch=synch).show_line(s)
    assert "((l 1) 0 0 0 0 0 0 0 0 (v h 45)" in line and "((l 2) 0 0 0 0 0 0 0 0 (v h 90)" in line


def _log_with(tmp_path, body: str):
    path = tmp_path / "x.rcg"
    head = "ULG6\n(server_param (a 1))\n(player_param (b 2))\n"
    path.write_text(head + body)
    return path


@pytest.mark.parametrize(
    ("body", "line", "what"),
    [
        ("(show 1 ((b) 0 0 0 0))\n", 4, "player 1 of 22"),
        (APPENDIX_A_SHOW[:-40] + "\n", 4, "player 22 of 22"),
        (APPENDIX_A_SHOW + " extra\n", 4, "does not end"),
        ("(playmode 3 play_offf)\n", 4, "unknown play mode"),
        ("(team 1 A B 0)\n", 4, "5 or 9 fields"),
        ('(msg 1 1 "unterminated)\n', 4, "malformed msg"),
        ("(playmode 1 play_on)\n(bogus 1)\n", 5, "unknown record"),
    ],
)
def test_corrupt_input_is_one_line_naming_the_line(tmp_path, body, line, what):
    with pytest.raises(RcgError) as err:
        read_rcg(_log_with(tmp_path, body))
    msg = str(err.value)
    assert f"x.rcg:{line}:" in msg and what in msg and "\n" not in msg


def test_other_formats_are_refused_clearly(tmp_path):
    for raw, what in [(b"[{\"version\":\"19.0.0\"}", "JSON"), (b"ULG\x03....", "binary"),
                      (b"hello", "not a game log")]:
        path = tmp_path / "y.rcg"
        path.write_bytes(raw)
        with pytest.raises(RcgError, match=what):
            read_rcg(path)
    with pytest.raises(RcgError, match="cannot read"):
        read_rcg(tmp_path / "missing.rcg")


def test_reader_accepts_older_show_forms():
    # v4: no (fp), no capacity, 11 counts; librcsc writes "(f" without the space
    old = APPENDIX_A_SHOW.replace(" (fp 0 0)", "").replace(" 130600)", ")").replace(
        " 30 0))", " 30))").replace(" (f l 11)", "(f l 11)")
    show = parse_show(old)
    assert show.players[1].capacity is None and len(show.players[1].counts) == 11
    assert show.players[1].focus == ("l", 11)


def test_team_graphic_message():
    out = io.StringIO()
    w = writer(out)
    w.write_team_graphic(0, "l", 3, 1, ["8  8 2 1", "a c #ffffff", "b\tc #000000"] + ["abababab"] * 8)
    last = out.getvalue().split("\n")[-2]
    assert last == ('(msg 0 1 "(team_graphic_l (3 1 "8 8 2 1" "a c #ffffff" "b c #000000" '
                    + " ".join(['"abababab"'] * 8) + ')")')  # sic: the server closes one paren
