"""Difference-of-differences claims: "the gain from b to a exceeds the gain from d to c"."""

from __future__ import annotations

import numpy as np
import pytest

from experiments.claims import evaluate_claim
from experiments.stats import bootstrap_did
from experiments.study import StudyError

from .helpers import study_plan

STUDY = """
name = "did"
domain = "bench"
seeds = 4
[base]
end_time = 10
[factors.bandwidth.b1]
[factors.bandwidth.b2]
[factors.bandwidth.b3]
[metrics.steps]
"""

CLAIM = {"id": "C3", "metric": "steps", "test": "bootstrap", "resamples": 2000,
         "a": "bandwidth=b1", "b": "bandwidth=b2", "c": "bandwidth=b2", "d": "bandwidth=b3"}


def _evaluate(means: tuple[float, float, float], n: int = 20, sd: float = 1.0,
              seed: int = 1, **fields: object):
    rng = np.random.default_rng(seed)
    per_seed = rng.normal(0, 5, n)  # shared by the conditions of one seed
    values = {f"bandwidth=b{i + 1}": [(s, float(per_seed[s] + m + rng.normal(0, sd)))
                                      for s in range(n)] for i, m in enumerate(means)}
    plan = study_plan(STUDY, claims=[{**CLAIM, **fields}])
    return evaluate_claim(plan, plan.study.claims[0], {"steps": values})


def test_diminishing_returns_are_reproduced_and_constant_returns_are_not() -> None:
    # steps fall 100 -> 60 -> 50: the first gain (40) exceeds the second (10)
    res = _evaluate((100.0, 60.0, 50.0))
    assert res.verdict == "reproduced" and res.statistic == "bootstrap_ci_low"
    assert 20 < res.value < 30  # the CI's low end below the true 30
    assert _evaluate((100.0, 60.0, 20.0)).verdict == "not reproduced"  # 40 then 40


def test_direction_less_reads_b_minus_a_minus_d_minus_c() -> None:
    assert _evaluate((50.0, 90.0, 100.0), direction="less").verdict == "reproduced"
    assert _evaluate((100.0, 60.0, 50.0), direction="less").verdict == "not reproduced"


def test_paired_bootstrap_removes_the_seed_effect() -> None:
    rng = np.random.default_rng(3)
    shared = rng.normal(0, 5, 20)
    samples = [shared + m + rng.normal(0, 0.5, 20) for m in (100, 60, 55, 50)]
    paired = bootstrap_did(samples, 0.95, 2000, 7, paired=True)
    independent = bootstrap_did(samples, 0.95, 2000, 7, paired=False)
    assert paired[0] < 35 < paired[1] and independent[0] < 35 < independent[1]
    assert paired[1] - paired[0] < (independent[1] - independent[0]) / 3


def test_a_did_claim_without_data_is_inconclusive() -> None:
    plan = study_plan(STUDY, claims=[CLAIM])
    res = evaluate_claim(plan, plan.study.claims[0], {})
    assert res.label == "inconclusive: no data"


@pytest.mark.parametrize(("fields", "needle"), [
    ({"d": None}, "needs both 'c' and 'd'"),
    ({"test": "welch", "resamples": 9999}, 'is tested with test = "bootstrap"'),
    ({"c": "bandwidth=b9"}, "(C3).c: factor 'bandwidth' has no level 'b9'"),
])
def test_bad_did_claims_are_named(fields: dict, needle: str) -> None:
    claim = {k: v for k, v in {**CLAIM, **fields}.items() if v is not None}
    with pytest.raises(StudyError, match=None) as err:
        study_plan(STUDY, claims=[claim])
    assert needle in str(err.value)
