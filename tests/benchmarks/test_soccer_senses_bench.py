"""Soccer senses per cycle: vision for 22 players, sense_body, hearing, and their text.

Run with ``make bench`` or
``pytest tests/benchmarks/test_soccer_senses_bench.py --benchmark-only --benchmark-enable``.

Budget (issue 10): vision for all 22 players at most 600 µs per cycle as structured data;
text only when a client asks for it.  The players stand spread over both halves, each team
in its own, facing random directions and moving; every player has the default normal view,
so about half of them are due a see each cycle (synch see: every 2 cycles).  The budget is
checked on the fastest round, the least disturbed by other load on a busy machine.
"""

from __future__ import annotations

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.protocol.render import render
from domains.soccer.server.audio import Audio
from domains.soccer.server.body import sense_bodies
from domains.soccer.server.state import N_PLAYERS, GameState
from domains.soccer.server.vision import Vision

VISION_BUDGET_S = 600e-6
PARAMS = ServerParams()


def game_state(seed: int = 1) -> GameState:
    rng = np.random.default_rng(seed)
    s = GameState()
    s.team_names = ["HELIOS_L", "HELIOS_R"]
    s.enabled[:] = True
    s.goalie[0] = s.goalie[11] = True
    s.pos[:11] = np.c_[rng.uniform(-50, 5, 11), rng.uniform(-30, 30, 11)]
    s.pos[11:22] = np.c_[rng.uniform(-5, 50, 11), rng.uniform(-30, 30, 11)]
    s.pos[22] = (3.0, -2.0)
    s.vel[:] = rng.normal(0, 0.3, (23, 2))
    s.body_committed[:] = rng.uniform(-np.pi, np.pi, 22)
    s.neck_committed[:] = rng.uniform(-np.pi / 2, np.pi / 2, 22)
    return s


def test_vision_all_22_in_one_batch(benchmark):
    """The worst cycle: every player due (e.g. all in narrow view)."""
    s = game_state()
    vision = Vision(PARAMS, s, np.random.default_rng(0))
    viewers = list(range(N_PLAYERS))
    sees = benchmark(vision.observe, viewers)
    benchmark.extra_info["objects"] = sum(len(x["objects"]) for x in sees)
    assert len(sees) == N_PLAYERS


def test_vision_per_cycle_with_the_synch_schedule(benchmark):
    """A normal cycle: see_all advances the schedule; normal view makes half of them due."""
    s = game_state()
    vision = Vision(PARAMS, s, np.random.default_rng(0))
    vision.see_all()  # stagger the counters: half due on odd, half on even cycles
    vision.send_count[::2] = 0

    def cycle():
        s.time += 1
        return vision.see_all()

    benchmark(cycle)
    assert benchmark.stats.stats.min <= VISION_BUDGET_S


def test_sense_body_for_22(benchmark):
    s = game_state()
    out = benchmark(sense_bodies, PARAMS, s, list(range(N_PLAYERS)))
    assert len(out) == N_PLAYERS


def test_hearing_22_says_per_cycle(benchmark):
    s = game_state()
    audio = Audio(PARAMS, s, np.random.default_rng(0))

    def cycle():
        for i in range(N_PLAYERS):
            audio.say(i, "abcdefghij")
        audio.update_capacity()
        return [audio.deliver(i) for i in range(N_PLAYERS)]

    heard = benchmark(cycle)
    assert sum(len(h) for h in heard) > N_PLAYERS


def test_render_all_22_sees_and_sense_bodies(benchmark):
    s = game_state()
    sees = Vision(PARAMS, s, np.random.default_rng(0)).observe(list(range(N_PLAYERS)))
    bodies = sense_bodies(PARAMS, s, list(range(N_PLAYERS)))
    texts = benchmark(lambda: [render(x) for x in sees + bodies])
    assert len(texts) == 2 * N_PLAYERS
