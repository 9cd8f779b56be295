"""The text log (.rcl) in the server's line format."""

from __future__ import annotations

import io
from datetime import datetime

from domains.soccer.params import ServerParams
from domains.soccer.rcl import RclWriter
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import GameState

START = datetime(2024, 3, 25, 12, 30, 0)


def test_line_formats():
    out = io.StringIO()
    log = RclWriter(out, ServerParams(), start_time=START)
    s = GameState(team_names=["HELIOS_L", "HELIOS_R"])
    log.player(s, "HELIOS_L", 11, "(init HELIOS_L (version 19))")
    log.referee(s, "kick_off_l")
    s.time, s.stoppage, s.play_mode = 33, 2, PlayMode.goal_l
    log.player(s, "HELIOS_L", 3, "(dash 100)")
    log.online_coach(s, "HELIOS_L", '(say (freeform "hi"))')
    log.trainer(s, "(move (ball) 0 0)")
    assert log.close(s) is None
    assert out.getvalue().split("\n") == [
        "0,0\tRecv HELIOS_L_11: (init HELIOS_L (version 19))",
        "0,0\t(referee kick_off_l)",
        "33,2\tRecv HELIOS_L_3: (dash 100)",
        '33,2\tRecv HELIOS_L_Coach: (say (freeform "hi"))',
        "33,2\tRecv Coach: (move (ball) 0 0)",
        "",
    ]


def test_renamed_like_the_game_log_or_fixed(tmp_path):
    s = GameState(team_names=["A", None])
    s.score[0] = 3
    log = RclWriter(tmp_path, ServerParams(), start_time=START)
    assert log.path == tmp_path / "incomplete.rcl"
    log.referee(s, "play_on")
    path = log.close(s)
    assert path == tmp_path / "20240325123000-A_3-vs-null.rcl"
    assert path.read_text() == "0,0\t(referee play_on)\n"
    fixed = RclWriter(tmp_path, ServerParams(text_log_fixed=True), start_time=START)
    assert fixed.close(s) == tmp_path / "rcssserver.rcl"
