"""The referee's share of a cycle: ``Referee.analyse`` in open play and while a set play waits.

Run with ``make bench`` or
``pytest tests/benchmarks/test_referee_bench.py --benchmark-only --benchmark-enable``.

The soccer budget for physics and referee together is 150 us per cycle; the
referee alone should stay far below it.  Open play: 6000 cycles with the ball
wandering inside the pitch (no restarts).  Set play: a free kick waiting with
the defenders kept 9.15 m away, 99 cycles (the drop ball comes at 100).
"""

from __future__ import annotations

import time

import numpy as np

from domains.soccer.server.state import BALL
from tests.domains.soccer.server.referee_support import PM, Game

BUDGET_US = 50.0  # CPU time per cycle (the machine is shared: wall time is noisy)


def _open_play(cycles: int) -> float:
    """CPU seconds for ``cycles`` analyses in open play."""
    g = Game(half_time=cycles)  # no half time inside the run
    g.play_on()
    s = g.state
    t = np.arange(cycles)
    path = np.stack([40.0 * np.sin(t / 60.0), 25.0 * np.sin(t / 37.0)], axis=1)
    start = time.process_time()
    for k in range(cycles):
        s.pos[BALL] = path[k]
        s.time += 1
        g.ref.analyse()
    used = time.process_time() - start
    assert s.play_mode == PM.play_on
    return used


def _waiting_free_kick() -> tuple[tuple[Game], dict]:
    g = Game()
    g.put_ball(10.0, 0.0)
    g.ref.change_mode(PM.free_kick_l)
    return (g,), {}


def _set_play(g: Game, cycles: int = 99) -> float:
    """CPU seconds for ``cycles`` analyses while a free kick waits (the drop ball comes at 100)."""
    start = time.process_time()
    for _ in range(cycles):
        g.state.time += 1
        g.ref.analyse()
    used = time.process_time() - start
    assert g.state.play_mode == PM.free_kick_l
    return used


def test_analyse_open_play(benchmark):
    cycles = 6000
    used = benchmark.pedantic(_open_play, args=(cycles,), rounds=3, iterations=1)
    us = used / cycles * 1e6
    benchmark.extra_info["cpu_us_per_cycle"] = round(us, 2)
    assert us < BUDGET_US


def test_analyse_set_play(benchmark):
    used = benchmark.pedantic(_set_play, setup=_waiting_free_kick, rounds=20)
    us = used / 99 * 1e6
    benchmark.extra_info["cpu_us_per_cycle"] = round(us, 2)
    assert us < BUDGET_US
