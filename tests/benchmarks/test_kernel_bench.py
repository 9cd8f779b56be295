"""Kernel throughput against SimPy on the same workload, measured side by side.

Run with ``make bench`` (or ``pytest tests/benchmarks --benchmark-only --benchmark-enable``).
The workload is that of ``mpades bench kernel``: N agents each sensed every 10
ticks (first at 10), sense latency 1, declared think time 2, one action per
cycle with act latency 1, the world counting realized actions, to tick T.

Ratios are taken from runs interleaved in one process (SimPy, mpades without
the digest, mpades with it, and again), best of each, so a machine busy with
other work slows all three alike.
"""

from __future__ import annotations

import os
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
ROUNDS = 3


def test_simpy_and_mpades_count_the_same_cycles():
    assert simpy_kernel(10, 2000)["cycles"] == bench_kernel(10, 2000)["cycles"] == 10 * 199


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_simpy(benchmark):
    benchmark.pedantic(simpy_kernel, args=(N, T), rounds=ROUNDS, iterations=1)


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_mpades_no_digest(benchmark):
    benchmark.pedantic(bench_kernel, args=(N, T), kwargs={"digest": False}, rounds=ROUNDS,
                       iterations=1)


@pytest.mark.benchmark(group="kernel-100x100k")
def test_bench_mpades_digest(benchmark):
    benchmark.pedantic(bench_kernel, args=(N, T), kwargs={"digest": True}, rounds=ROUNDS,
                       iterations=1)


def best_interleaved(runs: dict, rounds: int = ROUNDS) -> dict[str, float]:
    """Best cycles per second of each run, the runs taken in turn ``rounds`` times."""
    best = dict.fromkeys(runs, 0.0)
    for _ in range(rounds):
        for name, fn in runs.items():
            best[name] = max(best[name], fn()["cycles_per_s"])
    return best


@pytest.mark.benchmark(group="kernel-ratio")
def test_ratio_to_simpy_side_by_side(benchmark):
    """At N=100, T=100000: >= 4x SimPy without the digest, >= 2.5x with it."""
    best = benchmark.pedantic(best_interleaved, args=({
        "simpy": lambda: simpy_kernel(N, T),
        "plain": lambda: bench_kernel(N, T, digest=False),
        "digest": lambda: bench_kernel(N, T, digest=True),
    },), rounds=1, iterations=1)
    ratio_plain = best["plain"] / best["simpy"]
    ratio_digest = best["digest"] / best["simpy"]
    benchmark.extra_info.update(load_average=os.getloadavg()[0],
                                simpy_cycles_per_s=round(best["simpy"]),
                                mpades_cycles_per_s=round(best["plain"]),
                                mpades_digest_cycles_per_s=round(best["digest"]),
                                ratio_no_digest=round(ratio_plain, 2),
                                ratio_digest=round(ratio_digest, 2))
    print(benchmark.extra_info)
    assert ratio_plain >= 4.0
    assert ratio_digest >= 2.5


@pytest.mark.benchmark(group="kernel-scaling")
def test_cost_per_cycle_at_10000_agents(benchmark):
    """About a million cycles each: N=100 to T=100000, N=10000 to T=1000; the cost per
    cycle at N=10000 is within 1.3x of that at N=100.

    A cycle allocates nothing the garbage collector tracks (see
    :mod:`mpades.cycle`), so ten thousand agents do not keep it busy; what
    remains of the growth is ten thousand agents' state spread over memory.
    """
    best = benchmark.pedantic(best_interleaved, args=({
        "n100": lambda: bench_kernel(100, 100_000, digest=False),
        "n10000": lambda: bench_kernel(10_000, 1_000, digest=False),
    }, 5), rounds=1, iterations=1)
    growth = best["n100"] / best["n10000"]  # cost per cycle at N=10000 relative to N=100
    benchmark.extra_info.update(load_average=os.getloadavg()[0], cps_100=round(best["n100"]),
                                cps_10000=round(best["n10000"]), cost_growth=round(growth, 3))
    print(benchmark.extra_info)
    assert growth <= 1.3
