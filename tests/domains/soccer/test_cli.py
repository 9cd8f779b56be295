"""``mpades soccer match`` and ``mpades soccer script``: output, logs and one-line errors."""

from __future__ import annotations

import json

import pytest

from domains.soccer.rcg_reader import read_rcg
from mpades.cli import main

SHORT = ["--set", "half_time=3", "--set", "extra_half_time=0", "--set", "kick_off_wait=2"]


def test_match_prints_score_and_statistics_and_writes_the_logs(tmp_path, capsys):
    out = tmp_path / "game"
    assert main(["soccer", "match", "--left", "chasers", "--right", "statues", "--seed", "2",
                 "--out", str(out), *SHORT]) == 0
    text = capsys.readouterr().out
    head = text.splitlines()[0]
    assert head.startswith("chasers ") and " statues " in head and "60 cycles" in head
    for label in ("possession", "shots", "passes", "set plays", "fouls", "yellow / red"):
        assert label in text
    rcg = sorted(out.glob("*.rcg"))
    assert len(rcg) == 1 and len(sorted(out.glob("*.rcl"))) == 1
    summary = json.loads((out / "summary.json").read_text())
    log = read_rcg(rcg[0])
    assert log.version == 6
    final = log.teams[-1]
    assert (final.score_l, final.score_r) == (summary["metrics"]["score_l"],
                                              summary["metrics"]["score_r"])


def test_match_json_and_coach(tmp_path, capsys):
    assert main(["soccer", "match", "--left", "chasers", "--right", "chasers", "--coach", "sayer",
                 "--out", str(tmp_path), "--json", *SHORT]) == 0
    metrics = json.loads(capsys.readouterr().out)
    assert metrics["team_l"] == "chasers_l" and metrics["cycles"] == 60
    # the sayer's three CLang messages were accepted by the left channel; the right has no coach
    assert (metrics["coach_messages_l"], metrics["coach_messages_r"]) == (3, 0)


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["--left", "chasers", "--right", "strikers"], "unknown team 'strikers' (teams: advised, base, chasers, dribblers, long_ball, pressing, short_pass, statues, utility"),
        (["--left", "chasers", "--right", "chasers", "--set", "bal_decay=1"],
         "unknown parameter 'bal_decay' (did you mean 'ball_decay'?)"),
        (["--left", "chasers", "--right", "chasers", "--set", "half_time=x"],
         "half_time=x: expected an integer"),
        (["--left", "chasers", "--right", "chasers", "--coach", "r=nobody"], "unknown coach 'nobody'"),
        (["--left", "chasers", "--right", "chasers", "--cpu-scale", "5"],
         "--cpu-scale needs --think measured"),
        (["--left", "chasers", "--right", "chasers", "--think", "replay"],
         "--think replay and --replay RUN go together"),
        (["--left", "chasers", "--right", "chasers", "--think", "measured", "--cpu-scale", "-1"],
         "think.cpu_scale"),
    ],
)
def test_match_errors_are_one_line_with_exit_2(tmp_path, capsys, args, needle):
    assert main(["soccer", "match", *args, "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()


def test_script_moves_ball_and_players_and_writes_the_rcg(tmp_path, capsys):
    script = tmp_path / "drill.jsonl"
    script.write_text(
        '{"cycle": 0, "trainer": ["(change_mode play_on)", "(move (ball) 0 0 0 0.5 0)",'
        ' "(move (player l 1) 0.3 0.5 0 0 0)"]}\n'
        '{"cycle": 2, "commands": [["l", 1, "(kick 50 0)"]]}\n'
    )
    out = tmp_path / "run"
    assert main(["soccer", "script", str(script), "--out", str(out), "--cycles", "10",
                 "--set", "coach=true", "--set", "ball_rand=0", "--set", "player_rand=0"]) == 0
    assert "10 steps" in capsys.readouterr().out
    log = read_rcg(next(out.glob("*.rcg")))
    xs = [show.ball[0] for show in log.shows]
    assert xs[:2] == [0.5, 0.97]  # rolling with ball_decay 0.94
    assert xs[-1] > xs[2] + 3  # then kicked forward
    players = {(p.side, p.unum) for p in log.shows[-1].players if p.state != 0}
    assert players == {("l", 1)}


def test_malformed_script_line_is_one_line_error(tmp_path, capsys):
    script = tmp_path / "bad.jsonl"
    script.write_text('{"cycle": 0}\n{"cycle": 1, "commands": [["l", 0, "(dash 1)"]]}\n')
    assert main(["soccer", "script", str(script), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "bad.jsonl:2: commands[0]" in err and err.count("\n") == 1


def test_coach_params_ride_on_the_coach_option():
    from domains.soccer.cli import _coaches, match_config

    coaches = _coaches(["l=amdp:logs=runs/*.rcg:gamma=0.9", "r=sayer"])
    cfg = match_config("statues", "statues", coaches=coaches)
    entries = {a["name"]: a for a in cfg["agents"] if a["role"] == "coach"}
    assert entries["l-coach"]["type"] == "coach.soccer_amdp:AmdpCoach"
    assert entries["l-coach"]["params"] == {"team": "statues_l", "logs": "runs/*.rcg",
                                            "gamma": 0.9}
    assert entries["r-coach"]["params"] == {"team": "statues_r"}


def test_measured_match_is_profiled_per_player_and_replays_exactly(tmp_path, capsys):
    """``--think measured``: each player's think cycles cost their CPU time (x cpu_scale) in
    simulated time; ``mpades profile`` shows every player (one plot panel each), and
    ``--think replay`` of the traced run plays the same game bit for bit."""
    from matplotlib.image import imread

    out, again = tmp_path / "measured", tmp_path / "replayed"
    scale = 20.0  # a player's cycle (about 0.1 ms of CPU) costs a tick or two
    assert main(["soccer", "match", "--left", "base", "--right", "base", "--coach", "sayer",
                 "--out", str(out), "--think", "measured", "--cpu-scale", str(scale), "--trace",
                 *SHORT]) == 0
    capsys.readouterr()
    png = tmp_path / "think.png"
    assert main(["profile", str(out), "--json", "--plot", str(png)]) == 0
    rows = {r["agent"]: r for r in json.loads(capsys.readouterr().out)}
    players = [f"{side}{unum}" for side in "lr" for unum in range(1, 12)]
    assert sorted(rows) == sorted([*players, "l-coach"])
    tick = 0.01
    for name in players:
        r = rows[name]
        # (a collector's pause of a few ms, charged to the player it falls in, costs cycles)
        assert r["mode"] == "measured" and r["cycles"] >= 30 and r["cpu_s"] > 0, r
        # each cycle costs ceil(cpu x scale / tick) ticks: the total is the scaled CPU time,
        # rounded up by less than a tick a cycle
        scaled = r["cpu_s"] * scale
        assert scaled <= r["total_s"] + 1e-9 <= scaled + r["cycles"] * tick + 1e-9, r
        assert r["cpu_mean_s"] == pytest.approx(r["cpu_s"] / r["cycles"])
    assert imread(png).shape[:2] == (1680, 1400)  # 23 panels: 2 columns of 12 rows, 100 dpi
    measured = json.loads((out / "summary.json").read_text())
    assert main(["soccer", "match", "--left", "base", "--right", "base", "--coach", "sayer",
                 "--out", str(again), "--think", "replay", "--replay", str(out), *SHORT]) == 0
    replayed = json.loads((again / "summary.json").read_text())
    assert replayed["digest"] == measured["digest"]
    assert replayed["think"]["l7"]["total_ticks"] == measured["think"]["l7"]["total_ticks"]
