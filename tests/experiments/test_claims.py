"""Claim verdicts from per-condition values: tests, directions, for_each, missing data."""

from __future__ import annotations

import numpy as np
import pytest

from experiments.claims import claim_cases, evaluate_claim
from experiments.stats import welch_greater

from .helpers import study_plan

STUDY = """
name = "claims"
domain = "bench"
seeds = 4
[base]
end_time = 10
[factors.coach.none]
[factors.coach.smart]
[factors.limit.l1]
[factors.limit.l2]
[metrics.score]
[quick]
levels = { limit = ["l1"] }
"""

A1, B1 = "coach=smart,limit=l1", "coach=none,limit=l1"
A2, B2 = "coach=smart,limit=l2", "coach=none,limit=l2"


def _claim(**fields: object) -> dict:
    return {"id": "C", "metric": "score", "a": "coach=smart", "b": "coach=none",
            "for_each": ["limit"], **fields}


def _evaluate(values: dict[str, list[float]], quick: bool = False, **fields: object):
    """Evaluate a claim; the i-th value of every condition is seed i's."""
    plan = study_plan(STUDY, use_quick=quick, claims=[_claim(**fields)])
    seeded = {c: list(enumerate(v)) for c, v in values.items()}
    return evaluate_claim(plan, plan.study.claims[0], {"score": seeded})


def _values(shift2: float = 2.0, seed: int = 5) -> dict[str, list[float]]:
    rng = np.random.default_rng(seed)
    return {B1: list(rng.normal(0, 1, 12)), A1: list(rng.normal(2, 1, 12)),
            B2: list(rng.normal(0, 1, 12)), A2: list(rng.normal(shift2, 1, 12))}


def test_for_each_expands_to_one_case_per_level() -> None:
    plan = study_plan(STUDY, claims=[_claim()])
    assert claim_cases(plan, plan.study.claims[0]) == [(A1, B1), (A2, B2)]


def test_welch_claim_reproduced_in_every_case_reports_the_worst_p() -> None:
    values = _values()
    res = _evaluate(values)
    ps = [welch_greater(values[a], values[b])[1] for a, b in ((A1, B1), (A2, B2))]
    assert res.reproduced and res.statistic == "welch_p" and res.threshold == 0.05
    assert res.value == pytest.approx(max(ps))
    out = res.to_json()
    assert set(out) >= {"id", "reproduced", "statistic", "value", "threshold"}
    assert [c["a"] for c in out["cases"]] == [A1, A2]


def test_a_claim_failing_in_one_case_is_not_reproduced_and_says_where() -> None:
    res = _evaluate(_values(shift2=0.0))
    assert not res.reproduced
    assert [c.reproduced for c in res.cases] == [True, False]
    assert res.note.startswith(f"{A2} vs {B2}: p = ") and "is not below alpha = 0.05" in res.note


def test_direction_less_flips_the_comparison() -> None:
    values = _values()
    assert not _evaluate(values, direction="less").reproduced
    swapped = {A1: values[B1], B1: values[A1], A2: values[B2], B2: values[A2]}
    assert _evaluate(swapped, direction="less").reproduced


def test_margin_and_alpha_are_respected() -> None:
    values = _values()
    assert _evaluate(values, margin=1.0).reproduced
    assert not _evaluate(values, margin=3.0).reproduced
    assert not _evaluate(values, alpha=1e-30).reproduced


def test_bootstrap_claim_compares_the_ci_low_end_with_the_margin() -> None:
    values = _values()
    res = _evaluate(values, test="bootstrap", resamples=2000)
    assert res.reproduced and res.statistic == "bootstrap_ci_low" and res.threshold == 0.0
    lows = [c.detail["ci_low"] for c in res.cases]
    assert res.value == min(lows) and 0.5 < res.value < 2.0
    assert all(c.detail["ci_low"] < c.mean_a - c.mean_b < c.detail["ci_high"] for c in res.cases)
    strict = _evaluate(values, test="bootstrap", resamples=2000, margin=res.value + 0.01)
    assert not strict.reproduced and strict.threshold == pytest.approx(res.value + 0.01)
    assert _evaluate(values, test="bootstrap", resamples=2000).value == res.value


def test_too_few_runs_is_inconclusive_with_a_reason() -> None:
    values = _values()
    values[A1] = values[A1][:1]
    res = _evaluate(values)
    assert res.verdict == "inconclusive" and res.value is None and not res.reproduced
    assert "needs at least 2 finished runs per condition" in res.note


def test_too_few_runs_in_one_case_and_a_failure_in_another_is_not_reproduced() -> None:
    values = _values(shift2=0.0)
    values[A1] = values[A1][:1]
    assert _evaluate(values).verdict == "not reproduced"


def test_a_claim_with_no_data_is_inconclusive_no_data() -> None:
    res = _evaluate({})
    assert (res.verdict, res.label) == ("inconclusive", "inconclusive: no data")
    assert res.to_json()["verdict"] == "inconclusive" and res.to_json()["reproduced"] is False


def test_a_partially_planned_claim_is_inconclusive() -> None:
    res = _evaluate(_values(), quick=True)
    assert res.verdict == "inconclusive"
    assert res.note == "tested in 1 of 2 cases (the rest are not in this plan)"
    assert res.cases[0].reproduced


def _paired_values(noise: float = 3.0, gain: float = 0.5, seed: int = 2) -> dict:
    """Seeds that differ a lot between each other, a small gain within each seed."""
    rng = np.random.default_rng(seed)
    base1, base2 = rng.normal(0, noise, 10), rng.normal(0, noise, 10)
    return {B1: list(base1), A1: list(base1 + gain + rng.normal(0, 0.1, 10)),
            B2: list(base2), A2: list(base2 + gain + rng.normal(0, 0.1, 10))}


@pytest.mark.parametrize("test", ["paired_t", "wilcoxon"])
def test_paired_tests_see_a_gain_that_seed_variance_hides_from_welch(test: str) -> None:
    values = _paired_values()
    assert _evaluate(values).verdict == "not reproduced"  # Welch: lost in the noise
    res = _evaluate(values, test=test)
    assert res.verdict == "reproduced" and res.statistic == f"{test}_p"
    assert res.cases[0].detail["pairs"] == 10
    assert _evaluate(_paired_values(gain=-0.5), test=test).verdict == "not reproduced"


def test_paired_t_agrees_with_scipy() -> None:
    from scipy import stats

    values = _paired_values(gain=0.05)
    res = _evaluate(values, test="paired_t")
    expected = stats.ttest_rel(values[A1], values[B1], alternative="greater").pvalue
    assert res.cases[0].value == pytest.approx(expected)


def test_paired_tests_need_shared_seeds() -> None:
    plan = study_plan(STUDY, claims=[_claim(test="paired_t")])
    values = {c: [(s, float(s)) for s in range(3)] for c in (B1, B2)}
    values.update({c: [(s, float(s)) for s in range(10, 13)] for c in (A1, A2)})
    res = evaluate_claim(plan, plan.study.claims[0], {"score": values})
    assert res.verdict == "inconclusive"
    assert "needs at least 2 seeds finished in both conditions" in res.note


# ---- the binomial test: a condition's success rate against a fixed rate ----------------------

def _rate_claim(**fields: object) -> dict:
    return _claim(**{"a": "coach=smart", "b": 0.5, "test": "binomial", **fields})


def test_binomial_claim_tests_each_cases_success_rate_against_the_rate() -> None:
    from scipy.stats import binomtest

    plan = study_plan(STUDY, claims=[_rate_claim()])
    assert claim_cases(plan, plan.study.claims[0]) == [(A1,), (A2,)]
    hits = {A1: [1.0] * 11 + [0.0], A2: [1.0] * 9 + [0.0] * 3}
    res = evaluate_claim(plan, plan.study.claims[0],
                         {"score": {c: list(enumerate(v)) for c, v in hits.items()}})
    ps = [binomtest(11, 12, 0.5, alternative="greater").pvalue,
          binomtest(9, 12, 0.5, alternative="greater").pvalue]
    assert res.statistic == "binomial_p" and res.value == pytest.approx(max(ps))
    assert [c.value for c in res.cases] == pytest.approx(ps)
    assert res.verdict == "not reproduced" and "coach=smart,limit=l2 vs rate 0.5" in res.note
    assert res.cases[0].reproduced and res.cases[0].detail["successes"] == 11


def test_binomial_claim_needs_values_zero_or_one_and_data() -> None:
    plan = study_plan(STUDY, claims=[_rate_claim(for_each=[], a="coach=smart,limit=l1")])
    spec = plan.study.claims[0]
    res = evaluate_claim(plan, spec, {"score": {A1: [(0, 1.0), (1, 0.5)]}})
    assert res.verdict == "inconclusive" and "values 0 or 1" in res.note
    assert evaluate_claim(plan, spec, {"score": {}}).label == "inconclusive: no data"


@pytest.mark.parametrize(("fields", "message"), [
    ({"b": 1.5}, "a rate in (0, 1)"),
    ({"b": "coach=none"}, "a rate in (0, 1)"),
    ({"test": "welch"}, "only test = \"binomial\" compares with a rate"),
    ({"margin": 0.1}, "neither c, d nor a margin"),
])
def test_a_bad_binomial_claim_is_a_one_line_error(fields: dict, message: str) -> None:
    from experiments.study import StudyError

    with pytest.raises(StudyError) as exc:
        study_plan(STUDY, claims=[_rate_claim(**fields)])
    assert message in str(exc.value) and "\n" not in str(exc.value)
