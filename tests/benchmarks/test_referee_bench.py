"""The referee's share of a cycle: ``Referee.analyse`` in open play and while a set play waits.

Run with ``make bench`` or
``pytest tests/benchmarks/test_referee_bench.py --benchmark-only --benchmark-enable``.

The soccer budget for physics and referee together is 150 us per cycle; the
referee alone should stay far below it.  Open play: 6000 cycles with the ball
wandering inside the pitch (no restarts).  Set play: a free kick waiting with
the defenders kept 9.15 m away, 99 cycles (the drop ball comes at 100).
"""

from __future__ import annotations

import numpy as np

from domains.soccer.server.state import BALL
from tests.domains.soccer.server.referee_support import PM, Game

BUDGET_US = 50.0


def _open_play(cycles: int) -> Game:
    g = Game(half_time=cycles)  # no half time inside the run
    g.play_on()
    s = g.state
    t = np.arange(cycles)
    path = np.stack([40.0 * np.sin(t / 60.0), 25.0 * np.sin(t / 37.0)], axis=1)
    for k in range(cycles):
        s.pos[BALL] = path[k]
        s.time += 1
        g.ref.analyse()
    assert s.play_mode == PM.play_on
    return g


def _set_play(cycles: int) -> Game:
    g = Game()
    g.put_ball(10.0, 0.0)
    g.ref.change_mode(PM.free_kick_l)
    for _ in range(cycles):
        g.state.time += 1
        g.ref.analyse()
    assert g.state.play_mode == PM.free_kick_l
    return g


def test_analyse_open_play(benchmark):
    cycles = 6000
    benchmark.pedantic(_open_play, args=(cycles,), rounds=3, iterations=1)
    us = benchmark.stats.stats.mean / cycles * 1e6
    benchmark.extra_info["us_per_cycle"] = round(us, 2)
    assert us < BUDGET_US


def test_analyse_set_play(benchmark):
    cycles = 99
    benchmark.pedantic(_set_play, args=(cycles,), rounds=20, iterations=1)
    us = benchmark.stats.stats.mean / cycles * 1e6
    benchmark.extra_info["us_per_cycle"] = round(us, 2)
    assert us < BUDGET_US
