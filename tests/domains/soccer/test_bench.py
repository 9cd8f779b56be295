"""``mpades bench soccer``: the CPU time of a game split into server, players' think, rest."""

from __future__ import annotations

import pytest

from domains.soccer.bench import bench_soccer


def test_short_base_game_splits_cpu_into_server_players_and_rest():
    result = bench_soccer(half_time=2, protocol=None, left="base", right="base", digest=False)
    split = result["split_s"]
    assert result["cycles"] == 40
    assert split["server"] > 0 and split["players_think"] > 0 and split["rest"] >= 0
    # the parts add up to the process's CPU time over the game (each rounded to 1 ms)
    assert sum(split.values()) == pytest.approx(result["cpu_s"], abs=0.003)
    assert set(result["us_per_cycle"]) >= {"physics", "referee", "vision", "messages", "logs",
                                           "players_think", "kernel_and_agents"}
