"""A full soccer game (chasers vs chasers, noise and logs on): the issue's target is <= 10 s.

Run with ``make bench``.  The per-part split is printed by ``mpades bench soccer``.
"""

from domains.soccer.bench import bench_soccer

TARGET_S = 10.0


def test_full_game_of_chasers_within_target(benchmark):
    result = benchmark.pedantic(bench_soccer, kwargs={"half_time": 300}, rounds=1, iterations=1)
    benchmark.extra_info.update(result)
    assert result["cycles"] == 6000
    assert result["wall_s"] <= TARGET_S, result
