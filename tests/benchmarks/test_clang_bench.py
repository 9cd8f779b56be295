"""CLang throughput on a realistic mix: parsing, printing and the rule base.

The mix is one coach's game (:data:`domains.soccer.clang.samples.SESSION`: 30
messages, about a third definitions, a third rule switches, the rest deletes,
info/advice, meta and freeform).  Targets: at least 5,000 messages parsed per
second, the mix and its longest messages (define with definerule) alike;
50,000 printed per second; the advice for a whole team (11 players, every rule
on) 1,000 times per second, a thousandth of a 100 ms server cycle each.

Figures are taken from the fastest round, the least disturbed by other load.
They run with ``make bench`` only: a timed check in ``make test`` failed on a
loaded machine (speed is measured in benchmarks, not in unit tests).
"""

from __future__ import annotations

from collections.abc import Callable

import pytest

from domains.soccer.clang.parser import parse
from domains.soccer.clang.printer import to_clang
from domains.soccer.clang.rules import RuleBase
from domains.soccer.clang.samples import SESSION
from domains.soccer.clang.state import Snapshot

PARSE_TARGET = 5_000  # messages per second
PRINT_TARGET = 50_000  # messages per second
TEAM_TARGET = 1_000  # whole-team advice look-ups per second

DEFINES = tuple(m for m in SESSION if "definerule" in m)
TREES = [parse(text) for text in SESSION]  # also builds the parser outside any timing


def _parse_all(messages) -> None:
    for text in messages:
        parse(text)


def _print_all() -> None:
    for tree in TREES:
        to_clang(tree)


def _team_advice() -> Callable[[], object]:
    """directives_for every player of a team, with every rule of the mix on."""
    base = RuleBase()
    for text in SESSION[:-1]:  # all but the final (delete all)
        base.apply(parse(text))
    base.apply(parse("(rule (on all))"))
    state = Snapshot(
        time=3600, ball=(30.0, -3.0), ball_owner=("our", 9),
        our={u: (-45.0 + 8 * u, (-1) ** u * 3.0 * u) for u in range(1, 12)},
        opp={u: (45.0 - 8 * u, (-1) ** u * 2.5 * u) for u in range(1, 12)},
    )
    return lambda: [base.directives_for(state, u) for u in range(1, 12)]


CASES = {  # name: (make the timed function, items per call, target per second)
    "parse_mix": (lambda: lambda: _parse_all(SESSION), len(SESSION), PARSE_TARGET),
    "parse_definitions": (lambda: lambda: _parse_all(DEFINES), len(DEFINES), PARSE_TARGET),
    "print_mix": (lambda: _print_all, len(TREES), PRINT_TARGET),
    "team_advice": (_team_advice, 1, TEAM_TARGET),
}


@pytest.mark.parametrize("case", list(CASES))
def test_bench_rate(benchmark, case: str) -> None:
    make, items, target = CASES[case]
    benchmark(make())
    rate = items / benchmark.stats.stats.min
    benchmark.extra_info["per_second"] = round(rate)
    assert rate >= target, f"{case}: {rate:,.0f}/s, target {target:,}/s"
