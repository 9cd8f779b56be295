"""Kernel throughput against SimPy on the same workload, measured side by side.

Run with ``make bench`` (or ``pytest tests/benchmarks --benchmark-only --benchmark-enable``).
The workload is that of ``mpades bench kernel``: N agents each sensed every 10
ticks (first at 10), sense latency 1, declared think time 2, one action per
cycle with act latency 1, the world counting realized actions, to tick T.

On demand only: the ratio targets (2.5x and 1.5x SimPy) have margins of 6 and
10 % on an idle machine, and on this 2-core machine under the load of other
jobs a light form (N=100, T=10,000, best of 7 interleaved rounds) measured
2.19-3.80x and 1.60-1.94x in six tries, and shorter runs (T=2,000, best of
25) 2.95-5.19x: too noisy to gate ``make test``.
"""

from __future__ import annotations

import math
import time

import pytest
import simpy

from mpades.bench import bench_kernel


def simpy_kernel(agents: int, ticks: int) -> dict:
    """The same workload, idiomatic SimPy: one process per agent."""
    env = simpy.Environment()
    realized = [0]

    def count(_event):
        realized[0] += 1

    def agent(env):
        yield env.timeout(10)
        while True:
            sensation = env.now                      # the world senses at t
            yield env.timeout(1)                     # sense latency
            yield env.timeout(2)                     # declared think time
            env.timeout(1, sensation).callbacks.append(count)  # act latency
            yield env.timeout(7)                     # next sensation 10 ticks after the last

    for _ in range(agents):
        env.process(agent(env))
    t0 = time.perf_counter()
    env.run(until=ticks + 1)
    wall = time.perf_counter() - t0
    return {"cycles": realized[0], "wall_s": wall, "cycles_per_s": realized[0] / wall}


N, T = 100, 100_000


def test_simpy_and_mpades_count_the_same_cycles():
    assert simpy_kernel(10, 2000)["cycles"] == bench_kernel(10, 2000)["cycles"] == 10 * 199


CYCLES = N * (T // 10 - 1)  # sensed at 10, 20, ..., T-10; the one at T acts after T


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_simpy(benchmark):
    result = benchmark.pedantic(simpy_kernel, args=(N, T), rounds=3, iterations=1)
    assert result["cycles"] == CYCLES


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_mpades_no_digest(benchmark):
    result = benchmark.pedantic(bench_kernel, args=(N, T), kwargs={"digest": False}, rounds=3,
                                iterations=1)
    assert result["cycles"] == CYCLES


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_mpades_digest(benchmark):
    result = benchmark.pedantic(bench_kernel, args=(N, T), kwargs={"digest": True}, rounds=3,
                                iterations=1)
    assert result["cycles"] == CYCLES


def _best(fn, rounds=3):
    return max(fn()["cycles_per_s"] for _ in range(rounds))


@pytest.mark.benchmark(group="kernel-ratio")
def test_ratio_to_simpy_side_by_side(benchmark):
    """Targets at N=100, T=100000: >= 2.5x SimPy without digest, >= 1.5x with."""
    def measure():
        simpy_cps = _best(lambda: simpy_kernel(N, T))
        plain = _best(lambda: bench_kernel(N, T, digest=False))
        digest = _best(lambda: bench_kernel(N, T, digest=True))
        return simpy_cps, plain, digest

    simpy_cps, plain, digest = benchmark.pedantic(measure, rounds=1, iterations=1)
    benchmark.extra_info.update(simpy_cycles_per_s=round(simpy_cps),
                                mpades_cycles_per_s=round(plain),
                                mpades_digest_cycles_per_s=round(digest),
                                ratio_no_digest=round(plain / simpy_cps, 2),
                                ratio_digest=round(digest / simpy_cps, 2))
    print(benchmark.extra_info)
    assert plain / simpy_cps >= 2.5
    assert digest / simpy_cps >= 1.5


@pytest.mark.benchmark(group="kernel-scaling")
def test_cost_per_cycle_grows_at_most_logarithmically(benchmark):
    def measure():
        small = _best(lambda: bench_kernel(100, 20_000, digest=False))
        large = _best(lambda: bench_kernel(1000, 2_000, digest=False))
        return small, large

    small, large = benchmark.pedantic(measure, rounds=1, iterations=1)
    growth = small / large  # cost per cycle at N=1000 relative to N=100
    benchmark.extra_info.update(cps_100=round(small), cps_1000=round(large),
                                cost_growth=round(growth, 3))
    print(benchmark.extra_info)
    assert growth <= math.log(1000) / math.log(100)
