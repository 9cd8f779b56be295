"""Soccer protocol throughput: rcg show lines written and read, player commands parsed.

Run with ``.venv/bin/python -m pytest tests/benchmarks/test_soccer_protocol_bench.py
--benchmark-only --benchmark-enable``.  A game writes 6000 show lines and parses
about 150,000 commands inside a 10 s budget for everything, so the targets are
at most 150 us per show line written and at least 100,000 commands per second
(numbers all different, so no cached result helps).  Rounds are timed in process
CPU time (other sessions' load on the 2 shared cores does not count) and the
figures taken from the fastest round.
"""

from __future__ import annotations

import io
import random
import time

import pytest

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol import commands
from domains.soccer.rcg import RcgWriter, state_from_show
from domains.soccer.rcg_reader import parse_show
from domains.soccer.server.hetero import generate_types_from_seed
from tests.domains.soccer.reference_messages import APPENDIX_A_SHOW

SHOW_BUDGET_US = 150.0
COMMANDS_PER_S = 100_000

pytestmark = pytest.mark.benchmark(timer=time.process_time)


def _writer() -> RcgWriter:
    sp, pp = ServerParams(), PlayerParams()
    return RcgWriter(io.StringIO(), sp, pp, generate_types_from_seed(sp, pp, 1))


def test_show_line_written(benchmark):
    state = state_from_show(parse_show(APPENDIX_A_SHOW))
    writer = _writer()

    def hundred_lines():
        for _ in range(100):
            writer.show_line(state)

    benchmark(hundred_lines)
    us = benchmark.stats.stats.min / 100 * 1e6
    benchmark.extra_info["us_per_show_line"] = round(us, 1)
    assert us <= SHOW_BUDGET_US


def test_show_line_read(benchmark):
    benchmark(lambda: [parse_show(APPENDIX_A_SHOW) for _ in range(100)])
    benchmark.extra_info["us_per_show_line"] = round(benchmark.stats.stats.min / 100 * 1e6, 1)


def _messages(n: int) -> list[str]:
    rng = random.Random(5)
    out = []
    for i in range(n):
        kind = i % 4
        if kind == 0:
            out.append(f"(dash {rng.uniform(-100, 100):.4f} {rng.uniform(-180, 180):.3f})")
        elif kind == 1:
            out.append(f"(turn {rng.uniform(-180, 180):.5f})")
        elif kind == 2:
            out.append(f"(kick {rng.uniform(0, 100):.4f} {rng.uniform(-180, 180):.3f})")
        else:
            out.append(f"(turn_neck {rng.uniform(-90, 90):.4f})(change_view normal)")
    return out


def test_player_commands_parsed(benchmark):
    messages = _messages(20_000)

    def parse_all():
        commands._CACHE.clear()
        for text in messages:
            commands.parse_player(text)

    benchmark(parse_all)
    rate = len(messages) / benchmark.stats.stats.min
    benchmark.extra_info["commands_per_second"] = round(rate)
    assert rate >= COMMANDS_PER_S
