"""The advised team in real games (two 300-cycle halves, seed 1, against chasers), its
online coach a :class:`~domains.soccer.teams.coaches.ScriptCoach`; positions and passes
are read from the games' ``.rcg`` logs.

* with its rules defined but off, it plays the very game base plays: every show line equal;
* a ``pos`` rule puts the players in the region; turned off, they leave it and no decision
  is changed by advice after the ``off`` was heard;
* a ``pass`` rule makes them pass to the teammate it names; deleted, it changes nothing more.

Few passes are played in a 600-cycle game against the crowding chasers (16 by base here),
so the pass shares are over the cycles before the delete.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np
import pytest

from domains.soccer.cli import match_config
from domains.soccer.rcg_reader import read_rcg
from domains.soccer.server.state import KICK
from mpades.config import parse_config
from mpades.runner import run

SHORT = {"half_time": 30, "extra_half_time": 0}  # two 300-cycle halves
REGION = ((-40.0, -30.0), (-20.0, -10.0))
DEFINE_POS = ("(define (definerule there direc ((true) (do our {0} "
              "(pos (rec (pt -40 -30) (pt -20 -10)))))))")
DEFINE_PASS = "(define (definerule to9 direc ((true) (do our {0} (pass {9})))))"


def _game(tmp: Path, left: str, script: list[tuple[int, str]]) -> tuple[dict, dict]:
    config = match_config(left, "chasers", seed=1, world={**SHORT, "log_dir": str(tmp)})
    config["agents"].append({"name": "l-coach", "type": "domains.soccer.teams.coaches:ScriptCoach",
                             "role": "coach", "params": {"team": left, "script": script}})
    summary = run(parse_config(config))
    (rcg,) = tmp.glob("*.rcg")
    return summary, read_rcg(rcg).arrays()


@pytest.fixture(scope="module")
def games(tmp_path_factory) -> dict[str, tuple[dict, dict]]:
    scripts = {
        "base": ("base", [(0, DEFINE_POS)]),
        "quiet": ("advised", [(0, DEFINE_POS)]),
        "pos": ("advised", [(0, DEFINE_POS), (0, "(rule (on there))"), (300, "(rule (off there))")]),
        "pass": ("advised", [(0, DEFINE_PASS), (0, "(rule (on to9))"), (500, "(delete to9)")]),
    }
    return {k: _game(tmp_path_factory.mktemp(k), team, script) for k, (team, script) in scripts.items()}


def _in_region(log: dict, t0: int, t1: int) -> float:
    """Share of (field player, play_on cycle) pairs in [t0, t1) with the left player in REGION."""
    sel = (log["time"] >= t0) & (log["time"] < t1) & (log["play_mode"] == "play_on")
    p = log["pos"][sel][:, 1:11]
    (x0, y0), (x1, y1) = REGION
    return float(((p[..., 0] >= x0) & (p[..., 0] <= x1) & (p[..., 1] >= y0) & (p[..., 1] <= y1)).mean())


def _mean_position(log: dict, t0: int, t1: int) -> np.ndarray:
    sel = (log["time"] >= t0) & (log["time"] < t1) & (log["play_mode"] == "play_on")
    return log["pos"][sel][:, 1:11].reshape(-1, 2).mean(axis=0)


def _receivers(log: dict, t0: int = 0, t1: int = 10**9) -> Counter[int]:
    """Left players who got a completed pass: a kick followed by a teammate's next kick."""
    out: Counter[int] = Counter()
    last = None
    for k, t in enumerate(log["time"].tolist()):
        for j in np.flatnonzero(log["state"][k] & KICK).tolist():
            if last is not None and last != j and last < 11 and j < 11 and t0 <= t < t1:
                out[j + 1] += 1
            last = j
    return out


def _advice(summary: dict) -> dict[str, dict]:
    return {f"l{u}": summary["agent_metrics"][f"l{u}"]["advice"] for u in range(1, 12)}


def test_rules_defined_but_off_leave_the_base_game_unchanged(games):
    base, quiet = games["base"][1], games["quiet"][1]
    assert len(base["time"]) == len(quiet["time"]) > 600
    for key in ("ball", "pos", "vel", "body", "stamina", "state"):
        assert np.array_equal(base[key], quiet[key]), key
    assert games["base"][0]["metrics"]["score_l"] == games["quiet"][0]["metrics"]["score_l"]
    assert all(a["heard"] == [[0, "define"]] and a["changed"] == 0
               for a in _advice(games["quiet"][0]).values())


def test_a_pos_rule_moves_the_players_into_its_region(games):
    base, pos = games["base"][1], games["pos"][1]
    assert _in_region(pos, 50, 300) > 0.75
    assert _in_region(base, 50, 300) < 0.25
    x, y = _mean_position(pos, 50, 300)
    assert -40 < x < -20 and -30 < y < -10
    bx, by = _mean_position(base, 50, 300)
    assert math_dist((x, y), (-30, -20)) < 0.5 * math_dist((bx, by), (-30, -20))


def test_turning_the_rule_off_restores_base_behaviour(games):
    summary, pos = games["pos"]
    advice = _advice(summary)
    off_heard = [a["heard"][-1] for a in advice.values()]
    assert all(h[1] == "rule" for h in off_heard)
    off_at = max(h[0] for h in off_heard)
    # advice changed many decisions while on, none after the off was heard
    assert sum(a["changed"] for a in advice.values()) > 200
    assert all(a["last_changed"] <= off_at for a in advice.values())
    assert _in_region(pos, off_at + 50, 600) < 0.25


def test_a_pass_rule_changes_whom_they_pass_to(games):
    before = _receivers(games["base"][1], 0, 500)
    advised = _receivers(games["pass"][1], 0, 500)
    assert sum(before.values()) >= 10 and sum(advised.values()) >= 10
    assert before[9] / sum(before.values()) < 0.1
    assert advised[9] / sum(advised.values()) > 0.2
    summary = games["pass"][0]
    advice = _advice(summary)
    assert sum(a["chosen"].get("pass", 0) for a in advice.values()) >= 5
    deleted_at = max(a["heard"][-1][0] for a in advice.values())
    assert all(a["heard"][-1][1] == "delete" for a in advice.values())
    assert all(a["last_changed"] <= deleted_at for a in advice.values())


def math_dist(a: tuple[float, float], b: tuple[float, float]) -> float:
    return float(np.hypot(a[0] - b[0], a[1] - b[1]))
