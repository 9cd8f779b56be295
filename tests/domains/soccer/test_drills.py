"""The trainer's attacking drill on the real soccer world, and a second advice-following team
(utility) taking CLang through the advised team's interpretation."""

from __future__ import annotations

from typing import Any

import pytest

from domains.soccer.drills import AttackDrillParams
from domains.soccer.teams.opponents import StyledParams
from domains.soccer.teams.utility import ball_value, loss_cost, success
from mpades.config import parse_config
from mpades.runner import run

ADVISED = "domains.soccer.teams.advised:AdvisedPlayer"
UTILITY = "domains.soccer.teams.utility:UtilityPlayer"
BASE = "domains.soccer.teams.base:BasePlayer"


def drill_config(attackers: str, episodes: int, coach: dict[str, Any] | None = None,
                 seed: int = 3) -> dict[str, Any]:
    data = {"team": "attack", "protocol": "data"}
    agents = [
        {"name": "l", "type": "domains.soccer.teams.statues:Statue", "count": 7, "role": "player",
         "params": data},
        {"name": "la", "type": attackers, "count": 4, "role": "player", "params": data},
        {"name": "r1", "type": BASE, "role": "goalie", "params": {**data, "team": "defence"}},
        {"name": "r", "type": BASE, "count": 2, "role": "player",
         "params": {**data, "team": "defence"}},
        {"name": "trainer", "type": "domains.soccer.drills:AttackDrill", "role": "trainer",
         "params": {"episodes": episodes, "max_cycles": 60, "warmup": 10,
                    "defenders": [1, 2, 3], "defence_spots": [[50, 0], [38, -7], [38, 7]]}},
    ]
    if coach is not None:
        agents.append(coach)
    return {"domain": "soccer", "end_time": 200_000, "seed": seed,
            "world": {"coach": True, "half_time": 3000}, "agents": agents}


def test_drill_runs_its_episodes_scores_them_and_ends_the_game() -> None:
    summary = run(parse_config(drill_config(ADVISED, 3), "drill"))
    trainer = summary["agent_metrics"]["trainer"]
    assert len(trainer["episode_goal"]) == 3 == sum(trainer["outcomes"].values())
    assert set(trainer["episode_goal"]) <= {0, 1}
    assert trainer["scoring_rate"] == sum(trainer["episode_goal"]) / 3
    assert trainer["outcomes"]["goal"] == sum(trainer["episode_goal"])
    assert all(0 < n <= 61 for n in trainer["episode_cycles"])
    m = summary["metrics"]
    # the trainer ends the game after the last episode; its goals are the left team's
    assert m["play_mode"] == "time_over" and m["steps"] < 10 + 3 * 62 + 20
    assert m["score_l"] == trainer["outcomes"]["goal"] and m["score_r"] == 0


def test_the_utility_team_follows_clang_through_the_advised_interpretation() -> None:
    script = [[0, '(define (definer "Mid" (rec (pt -20 -34) (pt 30 34))))'],
              [0, '(define (definerule wide direc ((and (bowner our {0}) (bpos "Mid")) '
                  '(do our {0} (dribble "Wing")))))'],
              [0, '(define (definer "Wing" (rec (pt -20 25) (pt 30 34))))'],
              [0, "(rule (on wide))"]]
    coach = {"name": "coach", "type": "domains.soccer.teams.coaches:ScriptCoach", "role": "coach",
             "params": {"team": "attack", "script": script}}
    summary = run(parse_config(drill_config(UTILITY, 2, coach), "drill"))
    advice = [m["advice"] for name, m in summary["agent_metrics"].items()
              if name.startswith("la") and "advice" in m]
    assert advice and all(a["heard"] and not a["problems"] for a in advice)
    assert sum(a["followed"].get("dribble", 0) for a in advice) > 0
    assert sum(a["chosen"].get("dribble", 0) for a in advice) > 0  # it changed decisions


def test_an_opponent_is_named_by_its_style_in_a_run_config() -> None:
    p = StyledParams(style="long_ball", team="x")
    assert (p.formation, p.pass_max, p.set_play_defence) == ("3-5-2", 45.0, "chase")
    assert StyledParams(style="long_ball", pass_max=30.0).pass_max == 30.0  # given values win
    with pytest.raises(ValueError, match="style"):
        StyledParams(style="catenaccio")


def test_utility_values_and_bad_drill_params() -> None:
    assert ball_value(45.0, 0.0) > 0.7 > 0.1 > ball_value(-30.0, 0.0)
    assert loss_cost(-45.0, 0.0) < loss_cost(0.0, 0.0) < 0.0 and loss_cost(45.0, 0.0) > -0.01
    assert success(3.0) > 0.85 and success(-3.0) < 0.15
    with pytest.raises(ValueError, match="5 attackers but 4 attack_spots"):
        AttackDrillParams(attackers=[7, 8, 9, 10, 11])
