"""The S1 study file: its base is the example run, and its quick variant runs end to end."""

from __future__ import annotations

import tomllib
from pathlib import Path

from experiments.study import load_study
from tests.experiments.helpers import run_quick_study

ROOT = Path(__file__).resolve().parents[3]
STUDY = ROOT / "experiments" / "studies" / "limitations.toml"


def test_study_base_is_the_example_config():
    example = tomllib.loads((ROOT / "examples" / "predator_prey.toml").read_text())
    study = tomllib.loads(STUDY.read_text())
    assert {"domain": study["domain"], **study["base"]} == example


def test_study_has_the_s1_claims_and_enough_seeds():
    study = load_study(STUDY)
    assert {c.id for c in study.claims} >= {"C1", "C2", "C3a", "C3b", "C3c", "C4a", "C4b", "C5"}
    assert len(study.seeds if isinstance(study.seeds, list) else range(study.seeds)) >= 30
    assert set(study.factors["coach"]) == {"none", "naive", "adaptive"}


def test_quick_variant_runs_and_reports(tmp_path):
    quick = run_quick_study(STUDY, tmp_path)
    report, out = quick.report, quick.out
    assert report["runs"]["failed"] == 0 and report["runs"]["missing"] == 0
    verdicts = {c["id"]: c for c in report["claims"]}
    assert set(verdicts) == {c.id for c in load_study(STUDY).claims}
    # What 3 seeds show reliably: the quick variant run on seed triples 0-2, 3-5, ..., 27-29
    # reproduced C3c in all ten; C1, C1-naive, C2 and C4a in nine, each with p < 0.02 in all
    # ten; C5 in 8, C3b in 7, C3a in 5, C4b in 4 -- those four are left to the full study.
    assert verdicts["C3c"]["reproduced"]
    for claim in ("C1", "C1-naive", "C2", "C4a", "C3c"):
        assert verdicts[claim]["statistic"] == "welch_p" and verdicts[claim]["value"] < 0.05, claim
    assert (out / "figure_s1_c1_c2_actions.png").exists()
