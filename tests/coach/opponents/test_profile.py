"""The four opponent teams differ where they are built to differ, as the coach reads it from
their game logs (``coach.opponents.profile``).

One seeded 500-cycle game of each against ``base``, with the trainer script of
``--free-kicks 60`` (a free kick for ``base`` every 60 steps, in midfield and in the
defenders' third in turn), so each team defends several set plays (in open play ``base``
earns about one set play in a 1000-cycle game).  The README's table is the 10-game
measurement.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from coach.opponents.profile import free_kick_script, main, play_and_log, profile_paths
from domains.soccer.teams.opponents import STYLES

TEAMS = ("short_pass", "long_ball", "dribblers", "pressing")


@pytest.fixture(scope="module")
def profiles(tmp_path_factory) -> dict[str, dict]:
    root = tmp_path_factory.mktemp("profiles")
    script = root / "free_kicks.jsonl"
    script.write_text(free_kick_script(60, 1000))
    world = {"half_time": 25, "extra_half_time": 0, "script": str(script)}
    return {t: profile_paths([play_and_log(t, "base", 1, world, str(root / t))], "l")
            for t in TEAMS}


def test_each_team_plays_its_formation(profiles):
    for team, p in profiles.items():
        assert p["shape"] == STYLES[team]["formation"], (team, p["shape_rms"])


def test_the_pressing_line_is_high_and_the_deep_lines_deep(profiles):
    line = {t: p["line_height"] for t, p in profiles.items()}
    assert line["pressing"] > line["long_ball"] + 3.0 > line["short_pass"] + 3.0, line
    assert line["pressing"] > line["dribblers"] + 10.0, line


def test_set_play_movement_follows_each_teams_defence(profiles):
    goal = {t: p["set_play_goal"] for t, p in profiles.items()}
    ball = {t: p["set_play_ball"] for t, p in profiles.items()}
    assert all(p["set_plays"] >= 3 for p in profiles.values()), profiles
    # fall_back runs toward its goal, chase at the ball, hold stands
    assert goal["dribblers"] > max(goal[t] for t in TEAMS if t != "dribblers") + 1.0, goal
    assert ball["long_ball"] > max(ball[t] for t in TEAMS if t != "long_ball") + 1.0, ball
    assert abs(goal["short_pass"]) < 1.0 and abs(ball["short_pass"]) < 1.5, (goal, ball)
    # and the coach's naive-Bayes recognition (study S3) names those models
    assert profiles["dribblers"]["recognised"] == "fall_back"
    assert profiles["long_ball"]["recognised"] == "chase_ball"
    assert profiles["short_pass"]["recognised"] == "hold"
    assert profiles["pressing"]["recognised"] == "mark_nearest"


def test_free_kick_script_stops_the_ball_at_the_spots_for_the_taker():
    lines = [json.loads(line) for line in free_kick_script(100, 400, taker="l").splitlines()]
    assert [x["cycle"] for x in lines] == [150, 250, 350]
    # the spots are in the defenders' own frame: mirrored when the right side defends
    assert lines[0]["trainer"] == ["(move (ball) 30 12 0 0 0)", "(change_mode free_kick_l)"]
    with pytest.raises(ValueError, match="at least 1"):
        free_kick_script(0, 400)


def test_profile_of_logs_that_are_not_there_is_a_one_line_error(tmp_path: Path, capsys):
    with pytest.raises(SystemExit):
        main(["--logs", str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "no game directories with an .rcg log" in err and str(tmp_path) in err


@pytest.fixture(scope="module")
def open_play(tmp_path_factory) -> dict[str, dict]:
    root = tmp_path_factory.mktemp("open_play")
    world = {"half_time": 30, "extra_half_time": 0}
    return {t: profile_paths([play_and_log(t, "base", 2, world, str(root / t))], "l")
            for t in ("short_pass", "long_ball")}


def test_long_balls_are_longer_than_short_passes(open_play):
    short, long = open_play["short_pass"], open_play["long_ball"]
    assert short["passes"] >= 8 and long["passes"] >= 8, (short["passes"], long["passes"])
    assert long["pass_length"] > short["pass_length"] + 3.0, (long["pass_length"],
                                                              short["pass_length"])
