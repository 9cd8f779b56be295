"""Abstract-MDP learning throughput: 10^6 observed transitions learned in under 10 seconds.

Run with ``make bench`` or
``pytest tests/benchmarks/test_amdp_bench.py --benchmark-only --benchmark-enable``.

The observations are random walks of many walkers through a generated
15 x 15 maze (made in a vectorised loop, outside the timing).  The timed part
is everything the coach does with them: sort them into sequences, map them to
abstract states, count the changes of abstract state, infer the MDP from the
region templates, solve it and phrase the advice (:func:`coach.maze.learn_maze`).
Reading the same states from a JSON Lines log is timed separately.

On demand only: on an idle machine 10^6 transitions take under a second, but
under the load of other jobs on this 2-core machine they took 9.7-12.4 s, and a
light form (10^5 transitions, budget 1 s) took 0.70-0.83 s, most of it the
fixed cost of inferring and solving the abstract MDP: too close to gate
``make test``.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from coach.amdp import count_transitions, infer_mdp
from coach.maze import RegionAbstraction, learn_maze, region_templates
from domains.maze.layout import MOVES, generate_layout
from domains.maze.obslog import ObservationLog, make_header, read_log, write_log
from domains.maze.regions import RegionGrid

TARGET_TRANSITIONS = 1_000_000
BUDGET_S = 10.0


def random_walks(walkers: int, steps: int, seed: int = 0) -> tuple[ObservationLog, object]:
    """``walkers`` random walks of ``steps`` steps each, as an observation log."""
    rng = np.random.default_rng(seed)
    layout = generate_layout(rng, 15, 15, loops=0.2, moving_walls=6)
    walls = np.stack([layout.walls(p) for p in range(layout.n_phases)])
    moves = np.array(list(MOVES.values()))
    x = np.full(walkers, 1)
    y = np.full(walkers, 1)
    xs, ys, ph = (np.empty((steps, walkers), dtype=np.int64) for _ in range(3))
    for t in range(steps):
        phase = (t // 25) % layout.n_phases
        xs[t], ys[t], ph[t] = x, y, phase
        d = moves[rng.integers(4, size=walkers)]
        nx, ny = x + d[:, 0], y + d[:, 1]
        ok = ~walls[phase, ny, nx]
        x, y = np.where(ok, nx, x), np.where(ok, ny, y)
    agent = np.tile(np.arange(walkers, dtype=np.int32), steps)
    step = np.repeat(np.arange(steps), walkers)
    header = make_header(layout.to_text(), {f"w{i}": "random" for i in range(walkers)})
    log = ObservationLog(header, [f"w{i}" for i in range(walkers)], agent,
                         np.zeros(agent.size, dtype=np.int64), step, xs.ravel(), ys.ravel(),
                         ph.ravel())
    return log, layout


@pytest.fixture(scope="module")
def walks():
    return random_walks(walkers=1000, steps=3500)


@pytest.mark.benchmark(group="amdp-learn")
def test_learning_a_million_transitions_takes_under_ten_seconds(benchmark, walks):
    log, layout = walks
    model = benchmark.pedantic(learn_maze, args=(log, layout), kwargs={"by_phase": True},
                               rounds=3, iterations=1)
    transitions = model.mdp.counts.total
    benchmark.extra_info.update(states=len(log), transitions=transitions,
                                abstract_states=model.mdp.n_states,
                                actions=model.mdp.n_actions,
                                transitions_per_s=round(transitions / benchmark.stats.stats.mean))
    print(benchmark.extra_info)
    assert transitions >= TARGET_TRANSITIONS
    assert benchmark.stats.stats.max < BUDGET_S


@pytest.mark.benchmark(group="amdp-learn")
def test_counting_and_inference_alone(benchmark, walks):
    log, layout = walks
    grid = RegionGrid(layout.width, layout.height, 7, 7, layout.goal)
    abstraction = RegionAbstraction(grid, layout.n_phases, by_phase=True)
    srt, seg = log.segments()
    states = abstraction.abstract_arrays(srt.x, srt.y, srt.phase)
    templates = region_templates(abstraction)

    def learn():
        counts = count_transitions(states, abstraction.n_states, segments=seg, times=srt.step)
        return infer_mdp(counts, templates)

    mdp = benchmark.pedantic(learn, rounds=3, iterations=1)
    assert mdp.counts.total >= TARGET_TRANSITIONS


@pytest.mark.benchmark(group="amdp-log")
def test_reading_the_observations_from_a_log_file(benchmark, walks, tmp_path):
    log, _ = walks
    small = log.first_states(500_000)
    path = tmp_path / "walks.jsonl"
    t0 = time.perf_counter()
    write_log(path, small)
    benchmark.extra_info["write_s"] = round(time.perf_counter() - t0, 2)
    back = benchmark.pedantic(read_log, args=(path,), rounds=1, iterations=1)
    benchmark.extra_info["states_per_s"] = round(len(back) / benchmark.stats.stats.mean)
    print(benchmark.extra_info)
    assert len(back) == len(small)
