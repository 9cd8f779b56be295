"""The S3 study file: its opponents are the shipped teams, and its quick variant runs end to end."""

from __future__ import annotations

from pathlib import Path

from domains.soccer.teams.opponents import STYLES
from experiments.plan import expand
from experiments.recognition import games_curve
from experiments.study import load_study

from .helpers import run_quick_study

ROOT = Path(__file__).resolve().parents[2]
STUDY = ROOT / "experiments" / "studies" / "opponent_models.toml"
#: each team's set_play_defence and the movement model its code follows (README, S3)
TRUTH = {"hold": "hold", "chase": "chase_ball", "fall_back": "fall_back", "mark": "mark_nearest"}


def test_each_opponent_level_is_the_shipped_team_with_its_true_model():
    study = load_study(STUDY)
    assert set(study.factors["opponent"]) == set(STYLES)
    for team, level in study.factors["opponent"].items():
        params = {"team": team, "protocol": "data", **STYLES[team]}
        assert level["agents[opp1].params"] == params and level["agents[opp].params"] == params
        assert level["agents[r-coach].params.truth"] == TRUTH[STYLES[team]["set_play_defence"]]
    plan = expand(study, source=str(STUDY))
    run = plan.runs[0].config
    goalie, players = run["agents"][0], run["agents"][1]
    assert goalie["role"] == "goalie" and players["count"] == 10  # unum 1 is the goalie


def test_study_has_the_s3_claims_and_enough_seeds():
    study = load_study(STUDY)
    assert {c.id for c in study.claims} == {"C1", "C1-one", "C1-five"}
    assert all(c.test == "binomial" and c.for_each == ["opponent"] for c in study.claims)
    assert study.seeds >= 30


def test_quick_variant_runs_and_reports(tmp_path):
    quick = run_quick_study(STUDY, tmp_path)
    report, db, out = quick.report, quick.db, quick.out
    assert report["runs"]["failed"] == 0 and report["runs"]["missing"] == 0
    verdicts = {c["id"]: c for c in report["claims"]}
    assert set(verdicts) == {"C1", "C1-one", "C1-five"}
    assert all(c["statistic"] == "binomial_p" for c in verdicts.values())
    one = {case["a"]: case["mean_a"] for case in verdicts["C1-one"]["cases"]}
    assert one["opponent=long_ball"] == 1.0, one  # chasing the ball shows at once
    assert (out / "figure_s3_games.png").exists()
    curve = games_curve(db)  # the same runs as a learning curve with Wilson intervals
    assert curve.seeds == 2 and curve.max_plays == 5 and len(curve.models) == 4
    assert curve.accuracy("long_ball (chase_ball)")[1] == one["opponent=long_ball"]
    assert curve.accuracy("short_pass (hold)")[0] == 1.0  # before any set play: the prior's hold
