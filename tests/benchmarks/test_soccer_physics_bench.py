"""Soccer physics speed: one simulation step for 22 players and the ball, noise on.

Run with ``.venv/bin/python -m pytest tests/benchmarks/test_soccer_physics_bench.py
--benchmark-only --benchmark-enable``.  The budget for physics and referee together is
150 us a cycle (a 6000-cycle game in well under a second of physics).

``test_physics_step`` times the step parts in ``Stadium::step`` order (apply the dash legs,
reset command flags, move all objects with noise, goal posts and collisions, stamina, reset
state bits); ``test_physics_cycle_with_commands`` adds one body command per player as a
game of chasers gives them (dash, turn or kick).
"""

from __future__ import annotations

import time

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import default_type
from domains.soccer.server.physics import Physics
from domains.soccer.server.state import BALL, GameState

CYCLES = 100
BUDGET_US = 150.0


def _numpy_op_us() -> float:
    """The cost of one small numpy operation (23 floats times 2) now, to judge a loaded machine."""
    a = np.ones(23)
    t0 = time.perf_counter()
    for _ in range(20000):
        a * 2.0
    return (time.perf_counter() - t0) / 20000 * 1e6


def _game() -> tuple[Physics, GameState]:
    params = ServerParams()
    s = GameState()
    s.ptype[:] = default_type(params).type_row()
    s.enabled[:] = True
    rng = np.random.default_rng(1)
    s.pos[:22] = rng.uniform((-50, -30), (50, 30), (22, 2))
    s.pos[BALL] = (0.0, 0.0)
    s.play_mode = PlayMode.play_on
    return Physics(params, s, np.random.default_rng(2)), s


def _step(ph: Physics) -> None:
    ph.apply_legs()
    ph.reset_command_flags()
    ph.inc_movable_objects()
    ph.update_stamina()
    ph.reset_state_flags()


def _commands(ph: Physics, s: GameState) -> None:
    """Chasers: kick toward the right goal when the ball is kickable, else turn or dash at it."""
    rel = s.pos[BALL] - s.pos[:22]
    dist = np.hypot(rel[:, 0], rel[:, 1]).tolist()
    ang = np.degrees(np.arctan2(rel[:, 1], rel[:, 0]) - s.body_committed)
    ang = ((ang + 180.0) % 360.0 - 180.0).tolist()
    for i in range(22):
        if dist[i] < 1.0:
            s.command_done[i] = True
            ph.kick(i, 100.0, -ang[i])
        elif abs(ang[i]) > 20.0:
            s.command_done[i] = True
            ph.turn(i, ang[i])
        else:
            ph.dash(i, 100.0)


def test_physics_step(benchmark):
    ph, s = _game()
    for i in range(22):
        ph.dash(i, 100.0, 0.0)
    rate, unit = ph._leg_rate.copy(), ph._leg_unit.copy()

    def run() -> None:
        for _ in range(CYCLES):
            # the legs as 22 (dash 100) commands leave them (the commands are timed below)
            s.leg_dash[:] = s.leg_set[:] = True
            s.leg_power[:] = 100.0
            ph._leg_rate[:], ph._leg_unit[:] = rate, unit
            _step(ph)

    benchmark.pedantic(run, rounds=10, iterations=1, warmup_rounds=1)
    us = benchmark.stats.stats.median / CYCLES * 1e6
    benchmark.extra_info["us_per_step"] = round(us, 1)
    benchmark.extra_info["budget_us"] = BUDGET_US
    op = _numpy_op_us()
    benchmark.extra_info["numpy_op_us"] = round(op, 2)
    benchmark.extra_info["step_in_numpy_ops"] = round(us / op)
    assert s.counts[:, 1].sum() > 0  # the players did dash


def test_physics_cycle_with_commands(benchmark):
    ph, s = _game()

    def run() -> None:
        for _ in range(CYCLES):
            _commands(ph, s)
            _step(ph)

    benchmark.pedantic(run, rounds=10, iterations=1, warmup_rounds=1)
    us = benchmark.stats.stats.median / CYCLES * 1e6
    benchmark.extra_info["us_per_cycle"] = round(us, 1)
    op = _numpy_op_us()
    benchmark.extra_info["numpy_op_us"] = round(op, 2)
    benchmark.extra_info["cycle_in_numpy_ops"] = round(us / op)
    assert s.counts[:, 0].sum() + s.counts[:, 1].sum() + s.counts[:, 2].sum() > 0
