"""The worked example of docs/soccer-players.md is a team that plays."""

from __future__ import annotations

import sys
from pathlib import Path

from domains.soccer.cli import match_config
from mpades.config import parse_config
from mpades.runner import run

DOC = Path(__file__).resolve().parents[4] / "docs" / "soccer-players.md"


def test_the_tutorial_team_plays_and_scores(tmp_path, monkeypatch):
    code = DOC.read_text().split("## A team in forty lines")[1].split("```python")[1].split("```")[0]
    assert len(code.strip().splitlines()) <= 45
    pkg = tmp_path / "my_teams"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "tutorial.py").write_text(code)
    monkeypatch.syspath_prepend(str(tmp_path))
    try:
        config = match_config("my_teams.tutorial:team", "statues", seed=1,
                              world={"half_time": 30, "extra_half_time": 0})
        m = run(parse_config(config))["metrics"]
    finally:
        for name in [n for n in sys.modules if n.startswith("my_teams")]:
            del sys.modules[name]
    assert m["score_l"] >= 1 and m["score_r"] == 0
