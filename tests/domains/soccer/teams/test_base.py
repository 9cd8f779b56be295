"""The base team in real games: it beats statues and chasers (short halves here; the
20-game measurement is ``python -m domains.soccer.teams.evaluate``), runs in agent
processes with the same result, and its style parameters are checked up front."""

from __future__ import annotations

import pytest

from domains.soccer.cli import match_config
from domains.soccer.teams import team_agents
from mpades.config import ConfigError, parse_config
from mpades.runner import build, run

SHORT = {"half_time": 30, "extra_half_time": 0}  # two 300-cycle halves


def _score(left: str, right: str, seed: int, world: dict | None = None) -> tuple[int, int]:
    m = run(parse_config(match_config(left, right, seed=seed, world=world or SHORT)))["metrics"]
    return m["score_l"], m["score_r"]


@pytest.mark.parametrize(("left", "right"), [("base", "statues"), ("chasers", "base")])
def test_base_beats_the_baselines_in_short_games(left: str, right: str):
    diffs = []
    for seed in (1, 2):
        score_l, score_r = _score(left, right, seed)
        diffs.append(score_l - score_r if left == "base" else score_r - score_l)
    assert all(d >= 1 for d in diffs), diffs


def test_base_players_in_agent_processes_play_the_in_process_game():
    world = {"half_time": 4, "extra_half_time": 0}
    config = match_config("base", "chasers", seed=3, world=world)
    serial = run(parse_config(config))
    for agent in config["agents"][:11]:
        agent["host"] = "subprocess"
    config["hosts"] = {"workers": 2}
    parallel = run(parse_config(config))
    assert parallel["digest"] == serial["digest"]
    assert parallel["metrics"] == serial["metrics"]
    assert serial["metrics"]["commands"] > 500


def test_the_team_factory_takes_style_and_host():
    agents = team_agents("base", "r", "blue", formation="4-3-3", pressing=2, host="subprocess")
    assert len(agents) == 11 and agents[0]["role"] == "goalie"
    assert all(a["host"] == "subprocess" and a["params"]["formation"] == "4-3-3" for a in agents)
    with pytest.raises(ValueError, match="formation"):
        team_agents("base", "l", "x", formation="9-9")


def test_a_bad_style_value_is_a_config_error_naming_it():
    config = match_config("base", "statues", world=SHORT)
    config["agents"][3]["params"]["pressing"] = -1
    with pytest.raises(ConfigError, match="pressing"):
        build(parse_config(config))


def test_a_marker_marks_opponents_not_players_of_unknown_team():
    """A player seen too near to show his team (a teammate beside the marker, often) is no
    one to mark: the marker goes goal-side of the nearest player seen as an opponent."""
    from domains.soccer.player.playmode import Mode
    from domains.soccer.player.world import Track, WorldModel
    from domains.soccer.teams.base import _mark_target

    wm = WorldModel("pressing")
    wm.unum, wm.side, wm.step = 4, "l", 100
    wm.mode = Mode("free_kick_r", "l", 90)
    wm.me.x, wm.me.y = -30.0, 0.0
    wm.players = [Track(None, None, -30.5, 0.5, 100), Track(False, 9, -20.0, 0.0, 100)]
    x, y = _mark_target(wm, (-30.0, 0.0))
    assert (round(x, 2), round(y, 2)) == (-21.5, 0.0)  # 1.5 m goal-side of opponent 9
    wm.players = wm.players[:1]
    assert _mark_target(wm, (-30.0, 0.0)) is None
