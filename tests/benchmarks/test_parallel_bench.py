"""Conservative parallel dispatch: a CPU-heavy population across agent processes.

Targets on this 2-core machine: speedup >= 1.7x with equal digests; host
round trip under 100 microseconds for small messages.

On demand only: a speedup needs a second idle core, which a loaded machine
does not have (the speedup then falls to about 1.0x), so no light form can
hold the target in ``make test``.
"""

from __future__ import annotations

import pytest

from mpades.bench import bench_parallel


@pytest.mark.benchmark(group="parallel")
def test_parallel_speedup_and_roundtrip(benchmark):
    result = benchmark.pedantic(bench_parallel, kwargs={"agents": 8, "think_ms": 20.0,
                                                        "workers": 2, "periods": 25},
                                rounds=1, iterations=1)
    benchmark.extra_info.update(result)
    print(result)
    assert result["digests_equal"]
    assert result["speedup"] >= 1.7
    assert result["roundtrip_us"] < 100
