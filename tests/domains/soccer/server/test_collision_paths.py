"""A crowd's collision round is resolved vectorised; the result is bit for bit the pair loop's."""

from __future__ import annotations

import numpy as np
import pytest

from .physics_setup import make


@pytest.mark.parametrize("mode", ["play_on", "free_kick_l"])
def test_vectorised_and_looped_rounds_agree_bit_for_bit(mode: str) -> None:
    crowds = 0
    for trial in range(60):
        rng = np.random.default_rng(trial)
        n = int(rng.integers(4, 23))
        players = tuple(sorted(rng.choice(22, n, replace=False).tolist()))
        start = rng.uniform(-0.8, 0.8, (23, 2))
        start[players[-1]] = start[players[0]]  # one coincident pair: a random separation angle
        results = []
        for batch_pairs in (0, 10**9):  # always vectorised, never
            ph, s, hooks = make(players=players, mode=mode, seed=trial)
            ph.batch_pairs = batch_pairs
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
    assert crowds >= 50  # the trials really collide
