"""A full game of base vs base (22 players, the left coach, rcg on): the issue's target is
<= 60 s on this machine.  Run with ``make bench``; the split into the server's parts, the
players' think and the rest is printed by
``mpades bench soccer --left base --right base --coach sayer``."""

from domains.soccer.bench import bench_soccer

TARGET_S = 60.0


def test_full_game_base_vs_base_within_target(benchmark):
    result = benchmark.pedantic(bench_soccer, kwargs={"half_time": 300, "protocol": None,
                                                      "left": "base", "right": "base",
                                                      "coach": "sayer"}, rounds=1, iterations=1)
    benchmark.extra_info.update(result)
    assert result["cycles"] >= 6000
    assert "players_think" in result["us_per_cycle"]
    split = result["split_s"]  # the CPU time split into the server, the players' think, the rest
    assert split["server"] > 0 and split["players_think"] > 0
    assert result["wall_s"] <= TARGET_S, result
