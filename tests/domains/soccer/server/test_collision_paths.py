"""Collision rounds run compiled; the result is bit for bit the Python rounds'."""

from __future__ import annotations

import numpy as np
import pytest

from .physics_setup import RecordingHooks, make


class PositionHooks(RecordingHooks):
    """Records the positions the referee would see at each ball touch."""

    def __init__(self, pos: np.ndarray) -> None:
        super().__init__()
        self.pos = pos

    def ball_touched(self, i: int) -> None:
        self.calls.append(("ball_touched", i, self.pos.tobytes()))


@pytest.mark.parametrize("mode", ["play_on", "free_kick_l"])
def test_compiled_and_python_rounds_agree_bit_for_bit(mode: str) -> None:
    crowds = touches = 0
    for trial in range(80):
        rng = np.random.default_rng(trial)
        n = int(rng.integers(4, 23))
        players = tuple(sorted(rng.choice(22, n, replace=False).tolist()))
        start = rng.uniform(-0.8, 0.8, (23, 2))
        if trial % 2:  # one coincident pair: a random separation angle, the rest in Python
            start[players[-1]] = start[players[0]]
        results = []
        for compiled in (True, False):
            ph, s, _ = make(players=players, mode=mode, seed=trial)
            hooks = ph.hooks = PositionHooks(s.pos)
            ph.compiled = compiled
            s.pos[list(players)] = start[list(players)]
            s.pos[22] = start[22]
            s.vel[:] = 0.5
            ph.collisions()
            results.append((s.pos.copy(), s.vel.copy(), s.flags.copy(), hooks.calls,
                            ph.rng.random()))
        (pos_a, vel_a, flags_a, calls_a, draw_a), (pos_b, vel_b, flags_b, calls_b, draw_b) = results
        assert np.array_equal(pos_a, pos_b) and np.array_equal(vel_a, vel_b)
        assert np.array_equal(flags_a, flags_b) and calls_a == calls_b and draw_a == draw_b
        crowds += bool(flags_a.any())
        touches += len({c[2] for c in calls_a}) > 1  # touches heard in several rounds
    assert crowds >= 70 and touches >= 10  # the trials really collide
