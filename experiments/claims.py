"""Testing a study's claims against the recorded runs.

A claim compares two conditions on one metric in a direction.  Its ``test``:

* ``welch`` -- a one-sided Welch's t-test of the oriented difference of
  means (statistic ``welch_p``, which must be below ``alpha``);
* ``paired_t`` / ``wilcoxon`` -- for conditions that share seeds: the paired
  t-test or the Wilcoxon signed-rank test of the per-seed differences
  (statistics ``paired_t_p`` / ``wilcoxon_p``, below ``alpha``);
* ``binomial`` -- for a metric that is 0 or 1 per run: a one-sided exact
  binomial test that condition ``a``'s success rate is above the rate ``b``
  (below, for ``"less"``; statistic ``binomial_p``, below ``alpha``);
* ``bootstrap`` -- a bootstrap confidence interval of the oriented difference
  (statistic ``bootstrap_ci_low``, which must exceed ``margin``).  With ``c``
  and ``d`` the claim is a *difference of differences*,
  ``(a - b) - (c - d) > margin`` ("the gain from b to a exceeds the gain
  from d to c": diminishing returns, say), bootstrapped over seeds when the
  four conditions share them.

A claim with ``for_each`` is tested in every level combination of those
factors; its reported value is the least favourable case's.  Every claim
gets one of three verdicts: ``reproduced``, ``not reproduced`` (a case with
enough data fails), or ``inconclusive`` (no case fails, but some case has
too little data -- ``inconclusive: no data`` when none of its runs are
recorded -- or is not in the plan).
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

from experiments.plan import Plan, condition_name
from experiments.stats import (
    binomial_greater,
    bootstrap_did,
    bootstrap_difference,
    paired_greater,
    welch_greater,
)
from experiments.study import ClaimSpec, parse_selector

STATISTIC = {"welch": "welch_p", "paired_t": "paired_t_p", "wilcoxon": "wilcoxon_p",
             "bootstrap": "bootstrap_ci_low", "binomial": "binomial_p"}
REPRODUCED, NOT_REPRODUCED, INCONCLUSIVE = "reproduced", "not reproduced", "inconclusive"

#: ``values[metric][condition]``: one ``(seed, value)`` per finished run, in seed order.
Values = dict[str, dict[str, list[tuple[int, float]]]]


@dataclass
class CaseResult:
    """One comparison of a claim: condition ``a`` against ``b`` (and ``c`` against ``d``)."""

    a: str
    b: str
    n_a: int
    n_b: int
    mean_a: float
    mean_b: float
    value: float
    reproduced: bool
    note: str = ""
    detail: dict[str, float] = field(default_factory=dict)
    enough_data: bool = True
    c: str | None = None
    d: str | None = None


@dataclass
class ClaimResult:
    """A claim's verdict, with the statistic, its value and the threshold."""

    spec: ClaimSpec
    verdict: str
    statistic: str
    value: float | None
    threshold: float
    cases: list[CaseResult]
    note: str = ""

    @property
    def reproduced(self) -> bool:
        """Whether the verdict is ``reproduced``."""
        return self.verdict == REPRODUCED

    @property
    def label(self) -> str:
        """The verdict as the report prints it (``inconclusive: no data`` and the like)."""
        if self.verdict == INCONCLUSIVE and self.note.startswith("no data"):
            return "inconclusive: no data"
        return self.verdict

    def to_json(self) -> dict[str, Any]:
        """The verdict as JSON data (``value`` is null when it could not be computed)."""
        s = self.spec
        return {
            "id": s.id, "text": s.text, "verdict": self.verdict, "label": self.label,
            "reproduced": self.reproduced,
            "statistic": self.statistic, "value": self.value, "threshold": self.threshold,
            "metric": s.metric, "test": s.test, "direction": s.direction, "margin": s.margin,
            "note": self.note,
            "cases": [{
                "a": c.a, "b": c.b, **({"c": c.c, "d": c.d} if c.c is not None else {}),
                "n_a": c.n_a, "n_b": c.n_b, "mean_a": _num(c.mean_a),
                "mean_b": _num(c.mean_b), "value": _num(c.value), "reproduced": c.reproduced,
                "note": c.note, **{k: _num(v) for k, v in c.detail.items()},
            } for c in self.cases],
        }


def _num(x: float) -> float | None:
    return x if math.isfinite(x) else None


def _seed_of(claim_id: str) -> int:
    """A bootstrap seed fixed by the claim's id: the same data always give the same CI."""
    return int.from_bytes(hashlib.sha256(claim_id.encode()).digest()[:8], "little")


def claim_cases(plan: Plan, spec: ClaimSpec) -> list[tuple[str, ...]]:
    """The condition names a claim compares -- ``(a, b)``, or ``(a, b, c, d)`` for a
    difference of differences -- one tuple per ``for_each`` cell in the plan."""
    factors = plan.study.factors
    sides = [s for s in ("a", "b", "c", "d") if getattr(spec, s) is not None
             and not (s == "b" and spec.test == "binomial")]
    sels = [parse_selector(getattr(spec, s), factors, f"claims.{spec.id}.{s}") for s in sides]
    present = {c.name for c in plan.conditions}
    axes = [[(f, lv) for lv in factors[f]] for f in spec.for_each]
    cases = []
    for combo in itertools.product(*axes):
        extra = dict(combo)
        names = tuple(condition_name({f: {**sel, **extra}[f] for f in factors}) for sel in sels)
        if all(n in present for n in names):
            cases.append(names)
    return cases


def _mean(xs: list[float]) -> float:
    return sum(xs) / len(xs) if xs else math.nan


def _paired(*samples: list[tuple[int, float]]) -> list[list[float]] | None:
    """The values of the seeds every sample has, aligned; None unless all share >= 2."""
    common = set.intersection(*({s for s, _ in xs} for xs in samples))
    if len(common) < 2:
        return None
    return [[v for s, v in xs if s in common] for xs in samples]


def _binomial_case(spec: ClaimSpec, a: str, data: list[tuple[int, float]]) -> CaseResult:
    """Condition ``a``'s success rate (values 0 or 1) against the rate ``spec.b``."""
    rate = float(spec.b)  # type: ignore[arg-type]  # a number, as the spec checked
    xs = [v for _, v in data]
    base = {"a": a, "b": f"rate {rate:g}", "n_a": len(xs), "n_b": 0, "mean_a": _mean(xs),
            "mean_b": rate}
    if len(xs) < 2:
        note = "no data: none of its runs are recorded" if not xs else \
            "needs at least 2 finished runs"
        return CaseResult(**base, value=math.nan, reproduced=False, note=note, enough_data=False)
    if any(v not in (0.0, 1.0) for v in xs):
        return CaseResult(**base, value=math.nan, reproduced=False, enough_data=False,
                          note=f"{spec.metric}: the binomial test needs values 0 or 1")
    p = binomial_greater(int(sum(xs)), len(xs), rate, spec.direction == "greater")
    ok = p < spec.threshold
    note = "" if ok else f"p = {p:.3g} is not below alpha = {spec.threshold:g}"
    return CaseResult(**base, value=p, reproduced=ok, note=note,
                      detail={"successes": float(sum(xs))})


def _test_case(spec: ClaimSpec, names: tuple[str, ...],
               data: list[list[tuple[int, float]]]) -> CaseResult:
    if spec.test == "binomial":
        return _binomial_case(spec, names[0], data[0])
    values = [[v for _, v in xs] for xs in data]
    xa, xb = values[0], values[1]
    a, b = names[0], names[1]
    c, d = (names[2], names[3]) if len(names) == 4 else (None, None)
    base = {"a": a, "b": b, "n_a": len(xa), "n_b": len(xb), "mean_a": _mean(xa),
            "mean_b": _mean(xb), "c": c, "d": d}
    sign = 1.0 if spec.direction == "greater" else -1.0
    if min(len(x) for x in values) < 2:
        n = sum(len(x) for x in values)
        note = ("no data: none of its runs are recorded" if n == 0
                else "needs at least 2 finished runs per condition")
        return CaseResult(**base, value=math.nan, reproduced=False, note=note,
                          enough_data=False)
    if spec.test in ("paired_t", "wilcoxon"):
        pairs = _paired(data[0], data[1])
        if pairs is None:
            return CaseResult(**base, value=math.nan, reproduced=False, enough_data=False,
                              note="needs at least 2 seeds finished in both conditions")
        first, second = pairs if sign > 0 else pairs[::-1]
        stat, p = paired_greater(first, second, spec.margin, spec.test)
        ok = p < spec.threshold
        note = "" if ok else f"p = {p:.3g} is not below alpha = {spec.threshold:g}"
        return CaseResult(**base, value=p, reproduced=ok, note=note,
                          detail={"statistic": stat, "pairs": float(len(pairs[0]))})
    if spec.test == "welch":
        first, second = (xa, xb) if sign > 0 else (xb, xa)
        t, p = welch_greater(first, second, spec.margin)
        ok = p < spec.threshold
        note = "" if ok else f"p = {p:.3g} is not below alpha = {spec.threshold:g}"
        return CaseResult(**base, value=p, reproduced=ok, note=note, detail={"t": t})
    if c is None:
        first, second = (xa, xb) if sign > 0 else (xb, xa)
        low, high = bootstrap_difference(first, second, spec.level, spec.resamples,
                                         _seed_of(spec.id))
    else:
        paired = _paired(*data)
        same_seeds = paired is not None and all(
            len(x) == len(v) for x, v in zip(paired, values, strict=True))
        samples = paired if same_seeds and paired is not None else values
        if sign < 0:  # "less": (b - a) - (d - c) > margin
            samples = [samples[1], samples[0], samples[3], samples[2]]
        low, high = bootstrap_did(samples, spec.level, spec.resamples, _seed_of(spec.id),
                                  paired=same_seeds)
    ok = math.isfinite(low) and low > spec.margin
    note = "" if ok else f"CI low end {low:.4g} is not above margin {spec.margin:g}"
    return CaseResult(**base, value=low, reproduced=ok, note=note,
                      detail={"ci_low": low, "ci_high": high})


def evaluate_claim(plan: Plan, spec: ClaimSpec, values: Values) -> ClaimResult:
    """Test one claim; ``values[metric][condition]`` holds ``(seed, value)`` per finished run."""
    statistic = STATISTIC[spec.test]
    cases_names = claim_cases(plan, spec)
    if not cases_names:
        return ClaimResult(spec, INCONCLUSIVE, statistic, None, spec.threshold, [],
                           "not tested: its conditions are not in this plan")
    per_condition = values.get(spec.metric, {})
    cases = [_test_case(spec, names, [per_condition.get(n, []) for n in names])
             for names in cases_names]
    expected = math.prod(len(plan.study.factors[f]) for f in spec.for_each)
    finite = [c.value for c in cases if math.isfinite(c.value)]
    if len(finite) < len(cases):
        value = None
    elif spec.test == "bootstrap":
        value = min(finite)  # the smallest lower bound
    else:
        value = max(finite)  # the least significant case
    failing = [c for c in cases if c.enough_data and not c.reproduced]
    def where(c: CaseResult) -> str:
        return f"{c.a} vs {c.b}" if c.c is None else f"({c.a} - {c.b}) - ({c.c} - {c.d})"

    short = [c for c in cases if not c.enough_data]
    if failing:
        verdict = NOT_REPRODUCED
        note = "; ".join(f"{where(c)}: {c.note}" for c in failing)
    elif short:
        verdict = INCONCLUSIVE
        if all(c.note.startswith("no data") for c in short) and len(short) == len(cases):
            note = "no data: none of its runs are recorded"
        else:
            note = "; ".join(f"{where(c)}: {c.note}" for c in short)
    elif len(cases) < expected:
        verdict = INCONCLUSIVE
        note = f"tested in {len(cases)} of {expected} cases (the rest are not in this plan)"
    else:
        verdict, note = REPRODUCED, ""
    return ClaimResult(spec, verdict, statistic, value, spec.threshold, cases, note)


def evaluate_claims(plan: Plan, values: Values) -> list[ClaimResult]:
    """Test every claim of the plan's study, in file order."""
    return [evaluate_claim(plan, spec, values) for spec in plan.study.claims]
