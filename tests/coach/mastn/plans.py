"""Random multi-agent plans for the tests: chains of points handed between agents."""

from __future__ import annotations

import numpy as np

from coach.mastn import MASTN
from coach.stn import STN


def random_plan(rng: np.random.Generator, n: int, agents: int, *, slack: int = 8,
                min_slack: int = 0, extra: int = 2, p_observable: float = 0.7, plan_id: str = "p") -> MASTN:
    """An origin, then ``n`` points in a hidden schedule, owned at random by ``agents`` agents.

    Each point follows the one before by a window around its hidden gap
    (``min_slack..slack`` either side, never before it); ``extra`` constraints join random pairs, also
    around the hidden schedule, so the plan is consistent.  The origin belongs to
    the first agent and is known to all at the start.
    """
    times = np.concatenate([[0], np.cumsum(rng.integers(1, 8, size=n))])
    names = ["start"] + [f"e{k}" for k in range(1, n + 1)]
    stn = STN(names)
    for k in range(1, n + 1):
        gap = int(times[k] - times[k - 1])
        stn.add(k - 1, k, max(0, gap - int(rng.integers(min_slack, slack + 1))),
                gap + int(rng.integers(min_slack, slack + 1)))
    for _ in range(extra):
        i, j = sorted(int(v) for v in rng.choice(n + 1, size=2, replace=False))
        gap = int(times[j] - times[i])
        stn.add(i, j, gap - int(rng.integers(0, 2 * slack + 1)), gap + int(rng.integers(0, 2 * slack + 1)))
    names_of = [f"a{k}" for k in range(agents)]
    owners = [names_of[0]] + [names_of[int(rng.integers(agents))] for _ in range(n)]
    observable = [True] + [bool(rng.random() < p_observable) for _ in range(n)]
    return MASTN(stn, owners, observable, plan_id=plan_id, origin=0)


def pass_play() -> MASTN:
    """Three players: A kicks to B, B passes on to C, C shoots (cycles after the free kick)."""
    stn = STN(["start", "kickA", "recvB", "passB", "recvC", "shotC"], [
        (0, 1, 2, 10),   # A kicks 2..10 cycles after the free kick is awarded
        (1, 2, 5, 15),   # the ball reaches B 5..15 cycles later
        (2, 3, 1, 6),    # B passes on within 1..6 cycles
        (3, 4, 4, 12),   # the ball reaches C 4..12 cycles later
        (4, 5, 1, 5),    # C shoots 1..5 cycles after receiving
        (0, 5, 0, 45),   # all within 45 cycles
    ])
    return MASTN(stn, ["A", "A", "B", "B", "C", "C"], plan_id="k", origin=0)
