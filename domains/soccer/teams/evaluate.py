"""Play a team against another over seeded games: goal differences with a 95 % CI.

::

    python -m domains.soccer.teams.evaluate base statues --games 20 [--first-seed 1]
        [--workers 2] [--set half_time=60 ...] [--json]

Each game is a full ``mpades soccer match`` (the server's defaults unless
``--set`` says otherwise; no logs written) with seeds ``first_seed ..``; the
report is every score and the mean goal difference (left minus right) with
its Student-t 95 % confidence interval.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from typing import Any


def play_game(left: str, right: str, seed: int, world: dict[str, Any]) -> dict[str, Any]:
    """One game; its score, cycles and wall time."""
    from domains.soccer.cli import match_config
    from mpades.config import parse_config
    from mpades.runner import run

    world = {k: v for k, v in world.items() if k != "log_dir"}
    summary = run(parse_config(match_config(left, right, seed=seed, world=world)))
    m = summary["metrics"]
    return {"seed": seed, "left": m["score_l"], "right": m["score_r"], "cycles": m["cycles"],
            "wall_s": round(summary["wall_s"], 2)}


def goal_difference_ci(diffs: list[float], confidence: float = 0.95) -> tuple[float, float, float]:
    """(mean, low, high): the mean of ``diffs`` and its Student-t confidence interval."""
    from scipy import stats

    n = len(diffs)
    mean = sum(diffs) / n
    if n < 2:
        return mean, math.nan, math.nan
    sd = math.sqrt(sum((d - mean) ** 2 for d in diffs) / (n - 1))
    if sd == 0.0:
        return mean, mean, mean
    half = stats.t.ppf(0.5 + confidence / 2, n - 1) * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def evaluate(left: str, right: str, games: int, first_seed: int = 1, workers: int = 1,
             world: dict[str, Any] | None = None) -> dict[str, Any]:
    """Play ``games`` seeded games; scores and the goal-difference summary."""
    seeds = list(range(first_seed, first_seed + games))
    world = dict(world or {})
    if workers > 1:
        with ProcessPoolExecutor(workers) as pool:
            results = list(pool.map(play_game, [left] * games, [right] * games, seeds,
                                    [world] * games))
    else:
        results = [play_game(left, right, s, world) for s in seeds]
    diffs = [r["left"] - r["right"] for r in results]
    mean, low, high = goal_difference_ci(diffs)
    return {"left": left, "right": right, "games": results, "goal_difference": {
        "mean": round(mean, 3), "ci95": [round(low, 3), round(high, 3)],
        "min": min(diffs), "max": max(diffs)},
        "wins": sum(d > 0 for d in diffs), "draws": sum(d == 0 for d in diffs),
        "losses": sum(d < 0 for d in diffs)}


def main(argv: list[str] | None = None) -> int:
    from domains.soccer.params import ParamError, parse_assignments

    p = argparse.ArgumentParser(prog="python -m domains.soccer.teams.evaluate",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("left")
    p.add_argument("right")
    p.add_argument("--games", type=int, default=20)
    p.add_argument("--first-seed", type=int, default=1)
    p.add_argument("--workers", type=int, default=1)
    p.add_argument("--set", action="append", default=[], metavar="K=V")
    p.add_argument("--json", action="store_true")
    args = p.parse_args(argv)
    if args.games < 1:
        p.error("--games must be at least 1")
    try:
        world = parse_assignments(args.set)
    except ParamError as exc:
        p.error(str(exc))
    out = evaluate(args.left, args.right, args.games, args.first_seed, args.workers, world)
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    for g in out["games"]:
        print(f"seed {g['seed']:3}: {args.left} {g['left']:2} - {g['right']:2} {args.right}"
              f"   ({g['cycles']} cycles, {g['wall_s']} s)")
    gd = out["goal_difference"]
    print(f"{args.left} vs {args.right}: {len(out['games'])} games, won {out['wins']}, drawn "
          f"{out['draws']}, lost {out['losses']}; mean goal difference {gd['mean']:+.2f}, "
          f"95% CI [{gd['ci95'][0]:+.2f}, {gd['ci95'][1]:+.2f}]")
    return 0


if __name__ == "__main__":
    sys.exit(main())
