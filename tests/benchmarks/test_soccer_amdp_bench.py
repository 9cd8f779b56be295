"""The soccer AMDP learned from 100 full-game logs in under 30 seconds.

Run with ``make bench`` or
``pytest tests/benchmarks/test_soccer_amdp_bench.py --benchmark-only --benchmark-enable``.

The logs: 100 full-length games (6000 play_on cycles each, plus the stopped
clock after goals and kick-offs) written by the domain's own
:class:`~domains.soccer.rcg.RcgWriter` from a cheap seeded random play
(:func:`tests.coach.amdp.soccer_logs.random_full_game`).  They are synthesised
rather than played because a real full game costs 20 s on a quiet machine and
far more on this shared one -- 100 of them would be most of an hour -- while
what the benchmark times, reading show lines and learning from them, costs the
same for any show lines of the same length.  They are generated once (about a
second of CPU each) and cached in ``$MPADES_BENCH_CACHE`` (default: the system temp
folder) under ``mpades-soccer-amdp-v1/``, 1.7 GB; delete the folder to
regenerate.

The timed part is everything ``mpades soccer advise`` does: read every log with
:func:`~domains.soccer.rcg_reader.read_rcg_tracks`, abstract and count each
game, infer and solve the MDP, value the advice, and write and check its
CLang messages.  The budget is asserted on the process's CPU time, because
the wall time on this 2-core machine depends on what seven other sessions run
at the moment; both are reported.  Measured: 17.1 s of CPU, 67 s wall at a load
average of 17 (601,951 show lines, 24,638 changes of abstract state).
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import pytest

from coach.amdp.soccer import learn_from_logs
from coach.amdp.soccer_clang import advice_messages, check_messages
from tests.coach.amdp.soccer_logs import random_full_game

GAMES = 100
BUDGET_S = 30.0
CACHE = Path(os.environ.get("MPADES_BENCH_CACHE", tempfile.gettempdir())) / "mpades-soccer-amdp-v1"


@pytest.fixture(scope="module")
def full_games() -> list[Path]:
    paths = []
    for seed in range(GAMES):
        path = CACHE / f"random{seed:03d}.rcg"
        if not path.exists():
            random_full_game(CACHE, seed)
        paths.append(path)
    return paths


def advise(paths: list[Path]) -> tuple[object, list[str]]:
    model = learn_from_logs(paths, team="ours")
    messages = advice_messages(model)
    check_messages(messages)
    return model, messages


@pytest.mark.benchmark(group="soccer-amdp")
def test_learning_from_100_full_games_takes_under_30_seconds(benchmark, full_games):
    cpu0 = time.process_time()
    model, messages = benchmark.pedantic(advise, args=(full_games,), rounds=1, iterations=1)
    cpu = time.process_time() - cpu0
    shows = int(model.mdp.counts.occupancy.sum())
    benchmark.extra_info.update(games=model.games, cpu_s=round(cpu, 2),
                                wall_s=round(benchmark.stats.stats.max, 2),
                                abstract_observations=shows,
                                transitions=model.mdp.counts.total, messages=len(messages),
                                megabytes=round(sum(p.stat().st_size for p in full_games) / 1e6))
    print(benchmark.extra_info)
    assert model.games == GAMES and shows >= GAMES * 6000
    assert messages
    assert cpu < BUDGET_S
