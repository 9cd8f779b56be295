"""The S4 study file: its base is the episode config, and its quick variant runs end to end."""

from __future__ import annotations

from pathlib import Path

from coach.setplays.episode import TRUE_MODEL, episode_config
from domains.soccer.teams.opponents import STYLES
from experiments.plan import expand
from experiments.study import load_study
from tests.experiments.helpers import run_quick_study

ROOT = Path(__file__).resolve().parents[3]
STUDY = ROOT / "experiments" / "studies" / "set_plays.toml"


def test_study_base_is_the_episode_config_and_levels_are_the_four_opponents():
    study = load_study(STUDY)
    base = {"domain": study.domain, **study.base}
    expected = episode_config("short_pass", plays=3, spacing=60, plan="mastn", model="recognise")
    assert base == expected
    assert set(study.factors["opponent"]) == set(STYLES)
    plan = expand(study, quick=False, source=str(STUDY))
    for run in plan.runs[:len(study.factors["opponent"]) * len(study.factors["plan"])]:
        opponent = dict(p.split("=") for p in run.condition.split(","))["opponent"]
        agents = {a["name"]: a for a in run.config["agents"]}
        assert agents["coach"]["params"]["truth"] == TRUE_MODEL[opponent]
        for u in range(1, 7):
            style = {k: agents[f"r{u}"]["params"][k] for k in STYLES[opponent]}
            assert style == STYLES[opponent] and agents[f"r{u}"]["params"]["unum"] == u


def test_study_has_the_s4_claims_and_enough_seeds():
    study = load_study(STUDY)
    assert {"C1", "C1-recognised", "C2-long_ball", "C3", "C4"} <= {c.id for c in study.claims}
    assert len(study.seeds if isinstance(study.seeds, list) else range(study.seeds)) >= 30
    assert set(study.factors["plan"]) >= {"mastn_recognise", "mastn_default", "mastn_oracle",
                                          "fixed", "mastn_recognise_tight"}


def test_quick_variant_runs_and_reports(tmp_path):
    quick = run_quick_study(STUDY, tmp_path)
    report = quick.report
    assert report["runs"]["failed"] == 0 and report["runs"]["missing"] == 0
    verdicts = {c["id"]: c for c in report["claims"]}
    assert set(verdicts) == {c.id for c in load_study(STUDY).claims}
    # two seeds test nothing: the quick variant checks the machinery, C1 gets a statistic
    assert verdicts["C1"]["statistic"] == "welch_p" and verdicts["C1"]["value"] is not None


def test_the_recognising_coach_names_each_teams_model_in_an_episode():
    """The S4 coach recognises with S3's recogniser: against pressing's markers (a goalie and
    five defenders, the other players absent) and dribblers' fall-back it names the true model
    after the episode's free kicks, and plans the first with the prior's hold."""
    from mpades.config import parse_config
    from mpades.runner import run

    for opponent, seed in (("pressing", 100), ("dribblers", 100)):
        cfg = episode_config(opponent, plays=3, spacing=60, plan="mastn", model="recognise",
                             seed=seed)
        coach = run(parse_config(cfg), None)["agent_metrics"]["coach"]
        plays = coach["setplays"]
        assert plays[0]["model"] == "hold"
        assert coach["recognised"] == TRUE_MODEL[opponent], (opponent, plays)
        assert coach["recognised_true"] == 1
        assert sum("recognised_after" in p for p in plays) >= 2
