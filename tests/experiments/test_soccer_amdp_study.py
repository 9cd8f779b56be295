"""The soccer S2 studies' quick variants end to end (plan, run, report), as CI runs them:
the sub-task with both advice-following teams, and full (short) games with the amdp coach
learning from a corpus it plays and caches itself."""

from __future__ import annotations

import json
import os
from pathlib import Path

from .helpers import run_quick_study


def test_soccer_amdp_quick_runs_both_teams_with_and_without_advice(tmp_path: Path) -> None:
    env = {**os.environ, "MPADES_CACHE": str(tmp_path / "cache")}
    result = run_quick_study("soccer_amdp", tmp_path, env).report
    assert result["runs"] == {"planned": 4, "done": 4, "failed": 0, "missing": 0}
    assert {c["id"] for c in result["claims"]} == {"C1", "C2a", "C2b", "C2c", "C3"}
    table = json.loads((tmp_path / "soccer_amdp" / "report.json").read_text())["metrics"]
    for cond, row in table["scoring"].items():
        assert row["n"] == 1 and 0.0 <= row["mean"] <= 1.0, cond
    # no advice: the coach says nothing; g1 learned from one cached learning game
    assert table["rules"]["team=advised,advice=none"]["mean"] == 0
    games = list((tmp_path / "cache" / "soccer_corpus").glob("*/game_0000.rcg"))
    assert len(games) == 1 and games[0].stat().st_size > 10_000


def test_soccer_amdp_games_quick_plays_coached_and_uncoached_games(tmp_path: Path) -> None:
    env = {**os.environ, "MPADES_CACHE": str(tmp_path / "cache")}
    result = run_quick_study("soccer_amdp_games", tmp_path, env).report
    assert result["runs"] == {"planned": 2, "done": 2, "failed": 0, "missing": 0}
    claims = {c["id"]: c for c in result["claims"]}
    assert claims["G1"]["verdict"] == "inconclusive"  # one seed: too little data, not a failure
    assert {"G2", "G3", "G4"} <= set(claims)
    table = json.loads((tmp_path / "soccer_amdp_games" / "report.json").read_text())["metrics"]
    assert set(table["goal_diff"]) == {"opponent=short_pass,coach=none",
                                       "opponent=short_pass,coach=amdp"}
