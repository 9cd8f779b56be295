"""Study files: a pydantic-validated TOML description of an experiment.

A study names a domain and a base run config, a grid of conditions (factors,
each level a set of config overrides), the seeds, the metrics to collect from
each run, the claims to test and a ``quick`` variant for CI::

    name = "bench_example"
    domain = "bench"
    seeds = 20                        # seeds 0..19; or a list: [3, 7, 11]

    [base]                            # a run config (mpades.config schema),
    end_time = 3000                   # or: base = "run.toml" (relative to this file)

    [factors.thinking.fast]           # factor "thinking", level "fast":
    "agents[0].params.max_ticks" = 12 # dotted-path overrides of the base config

    [metrics.realized]                # a scalar the world reports
    [metrics.steps_auc]
    source = "steps"                  # a per-episode series the world reports
    reduce = "auc"                    # value | mean | last | first | auc | sum | min | max

    [[claims]]
    id = "C1"
    metric = "realized"
    a = "thinking=fast"               # or a table: { thinking = "fast" }
    b = "thinking=slow"
    direction = "greater"             # mean(a) > mean(b)
    test = "welch"                    # welch | paired_t | wilcoxon (alpha) | bootstrap
                                      # (confidence; with c, d: (a - b) - (c - d) > margin)
                                      # | binomial (alpha; b a rate: P(metric = 1) > b)

    [[figures]]                       # optional: a learning-curve figure of chosen
    id = "speed"                      # conditions, written as figure_speed.png
    title = "Fast against slow thinkers"
    metric = "steps"                  # a series in the runs' metrics
    conditions = [{ condition = "thinking=fast", label = "fast" },
                  { condition = "thinking=slow", label = "slow" }]
    smooth = 5                        # moving-mean window (default 1)
    logy = true                       # log y axis (default false)

    [quick]                           # the small version (--quick)
    seeds = 4
    set = { end_time = 1000 }
    levels = { thinking = ["fast", "slow"] }

Every error is one line naming the file and the field.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from pathlib import Path
from typing import Any, Literal, TypeVar

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from mpades.bundled import BundledFiles
from mpades.config import TomlError, format_validation_error, read_toml, resolve_file_params

NAME = r"^[A-Za-z0-9_.-]+$"
REDUCTIONS = ("value", "mean", "last", "first", "auc", "sum", "min", "max")
STUDIES = BundledFiles(Path(__file__).parent / "studies", ".toml")
BASE_CONDITION = "base"


class StudyError(ValueError):
    """A bad study; ``str()`` is a one-line message naming the file and field."""


Seeds = int | list[int]


def _check_seeds(value: Seeds) -> Seeds:
    if isinstance(value, bool):
        raise ValueError("seeds must be a count or a list of seeds")
    if isinstance(value, int):
        if value < 1:
            raise ValueError(f"a seed count must be >= 1, got {value}")
        return value
    if not value:
        raise ValueError("the seed list is empty")
    if any(s < 0 for s in value):
        raise ValueError(f"seeds must be >= 0, got {min(value)}")
    if len(set(value)) != len(value):
        raise ValueError("the seed list repeats a seed")
    return value


def seed_list(seeds: Seeds) -> list[int]:
    """The seeds a study's ``seeds`` field stands for: ``N`` means ``0 .. N-1``."""
    return list(range(seeds)) if isinstance(seeds, int) else list(seeds)


class MetricSpec(BaseModel):
    """How one reported number is made from a run's metrics."""

    model_config = ConfigDict(extra="forbid")
    source: str | None = Field(None, description="key (dotted for nested) in the run's metrics")
    reduce: Literal["value", "mean", "last", "first", "auc", "sum", "min", "max"] = Field(
        "value", description="value: a scalar as is; the others reduce a series"
    )
    n: int = Field(1, ge=1, description="last / first: the mean of the last / first n values")
    window: int = Field(1, ge=1, description="moving-average window of the learning-curve plot")
    label: str | None = Field(None, description="axis label in plots and tables")


Selector = str | dict[str, str]


class ClaimSpec(BaseModel):
    """A hypothesis: condition ``a`` beats condition ``b`` on ``metric``.

    ``direction = "greater"`` claims ``mean(a) - mean(b) > margin``;
    ``"less"`` claims ``mean(b) - mean(a) > margin``.  The Welch test is a
    one-sided Welch's t-test of that difference (reproduced if ``p < alpha``);
    ``paired_t`` and ``wilcoxon`` test the per-seed differences of conditions
    that share seeds (paired t-test, Wilcoxon signed-rank; ``p < alpha``);
    the bootstrap test computes a ``confidence`` bootstrap interval of the
    difference (reproduced if its lower end is above ``margin``); the
    binomial test takes a metric that is 0 or 1 per run (a success) and a
    rate ``b`` in (0, 1) instead of a condition: a one-sided exact binomial
    test that condition ``a``'s success rate is above ``b`` (``"less"``:
    below), reproduced if ``p < alpha``.  With ``c``
    and ``d`` (bootstrap only) the claim is a difference of differences:
    ``(a - b) - (c - d) > margin`` (``"less"``: ``(b - a) - (d - c)``).  With
    ``for_each``, the claim is tested within every level combination of the
    named factors and is reproduced only if it holds in every one.
    """

    model_config = ConfigDict(extra="forbid")
    id: str = Field(pattern=NAME)
    text: str = ""
    metric: str
    a: Selector
    b: Selector | float = Field(description="a condition, or a rate (test = \"binomial\")")
    c: Selector | None = Field(None, description="difference of differences: (a - b) - (c - d)")
    d: Selector | None = None
    direction: Literal["greater", "less"] = "greater"
    test: Literal["welch", "paired_t", "wilcoxon", "bootstrap", "binomial"] = "welch"
    alpha: float | None = Field(None, gt=0, lt=1,
                                description="welch, paired_t, wilcoxon: the significance level")
    confidence: float | None = Field(None, gt=0, lt=1, description="bootstrap: the CI level")
    margin: float = Field(0.0, description="the difference the claim must exceed")
    resamples: int = Field(9999, ge=100, description="bootstrap: the number of resamples")
    for_each: list[str] = Field(default_factory=list)

    @model_validator(mode="after")
    def _options_match_test(self) -> ClaimSpec:
        if self.test != "bootstrap" and self.confidence is not None:
            raise ValueError(f"'confidence' applies to test = \"bootstrap\"; {self.test} uses "
                             "'alpha'")
        if self.test == "bootstrap" and self.alpha is not None:
            raise ValueError("'alpha' applies to test = \"welch\", \"paired_t\" or "
                             "\"wilcoxon\"; bootstrap uses 'confidence'")
        if (self.c is None) != (self.d is None):
            raise ValueError("a difference of differences needs both 'c' and 'd'")
        if self.test == "binomial":
            if isinstance(self.b, str | dict) or not 0 < self.b < 1:
                raise ValueError("test = \"binomial\" compares a success rate with b, a rate "
                                 f"in (0, 1); got b = {self.b!r}")
            if self.c is not None or self.margin:
                raise ValueError("test = \"binomial\" takes neither c, d nor a margin")
        elif not isinstance(self.b, str | dict):
            raise ValueError(f"b = {self.b!r} is a number: only test = \"binomial\" compares "
                             "with a rate; the other tests need a condition")
        if self.c is not None and self.test != "bootstrap":
            raise ValueError("a difference of differences (c, d) is tested with "
                             "test = \"bootstrap\"")
        return self

    @property
    def threshold(self) -> float:
        """The number the statistic is compared with: alpha (welch) or margin (bootstrap)."""
        if self.test != "bootstrap":
            return 0.05 if self.alpha is None else self.alpha
        return self.margin

    @property
    def level(self) -> float:
        """The bootstrap confidence level (0.95 unless given)."""
        return 0.95 if self.confidence is None else self.confidence


class FigureCondition(BaseModel):
    """One line of a figure: a condition (a selector naming one cell) and its legend label."""

    model_config = ConfigDict(extra="forbid")
    condition: Selector
    label: str | None = Field(None, description="legend entry (default: the condition's name)")


class FigureSpec(BaseModel):
    """A learning-curve figure of chosen conditions: mean and 95 % t band of a series."""

    model_config = ConfigDict(extra="forbid")
    id: str = Field(pattern=NAME, description="the figure is written as figure_<id>.png")
    title: str | None = Field(None, description="figure and report heading (default: the id)")
    metric: str = Field(min_length=1, description="a series key (dotted) in the runs' metrics")
    conditions: list[FigureCondition] = Field(min_length=1)
    smooth: int = Field(1, ge=1, description="trailing moving-mean window, in episodes")
    logy: bool = Field(False, description="logarithmic y axis")
    ylabel: str | None = Field(None, description="default: the metric (and the window)")
    xlabel: str = "episode"

    @property
    def heading(self) -> str:
        """The figure's title, or its id when it has none."""
        return self.title or self.id

    @property
    def y_label(self) -> str:
        """The y-axis label: ``ylabel``, or the metric with its moving-mean window."""
        if self.ylabel:
            return self.ylabel
        return self.metric + (f" (moving mean of {self.smooth})" if self.smooth > 1 else "")


class QuickSpec(BaseModel):
    """What ``--quick`` changes: fewer seeds, smaller runs, fewer levels."""

    model_config = ConfigDict(extra="forbid")
    seeds: Seeds | None = None
    set: dict[str, Any] = Field(default_factory=dict, description="overrides of the base config")
    levels: dict[str, list[str]] = Field(default_factory=dict, description="levels kept")

    @field_validator("seeds")
    @classmethod
    def _valid_seeds(cls, value: Seeds | None) -> Seeds | None:
        return value if value is None else _check_seeds(value)


Levels = dict[str, dict[str, Any]]


class Study(BaseModel):
    """A whole study, validated; :func:`load_study` reads one from TOML."""

    model_config = ConfigDict(extra="forbid")
    name: str = Field(pattern=NAME)
    description: str = ""
    domain: str
    base: dict[str, Any]
    seeds: Seeds
    factors: dict[str, Levels] = Field(default_factory=dict)
    metrics: dict[str, MetricSpec]
    claims: list[ClaimSpec] = Field(default_factory=list)
    figures: list[FigureSpec] = Field(default_factory=list)
    quick: QuickSpec | None = None
    timeout_s: float | None = Field(None, gt=0, description="wall-clock limit of one run")

    @field_validator("seeds")
    @classmethod
    def _valid_seeds(cls, value: Seeds) -> Seeds:
        return _check_seeds(value)

    @field_validator("factors")
    @classmethod
    def _factor_names(cls, factors: dict[str, Levels]) -> dict[str, Levels]:
        for factor, levels in factors.items():
            _check_name(factor, "factor")
            if not levels:
                raise ValueError(f"factor {factor!r} has no levels")
            for level, overrides in levels.items():
                _check_name(level, f"level of factor {factor!r}")
                if not isinstance(overrides, dict):
                    raise ValueError(f"{factor}.{level}: a level is a table of overrides")
        return factors

    @field_validator("metrics")
    @classmethod
    def _metric_names(cls, metrics: dict[str, MetricSpec]) -> dict[str, MetricSpec]:
        if not metrics:
            raise ValueError("a study needs at least one metric")
        for name in metrics:
            _check_name(name, "metric")
        return metrics

    @model_validator(mode="after")
    def _references(self) -> Study:
        for where, claim in _with_unique_ids(self.claims, "claims"):
            if claim.metric not in self.metrics:
                raise ValueError(
                    f"{where}.metric: unknown metric {claim.metric!r} "
                    f"(the study has: {', '.join(self.metrics)})"
                )
            for side in ("a", "b", "c", "d"):
                if getattr(claim, side) is None or (side == "b" and claim.test == "binomial"):
                    continue
                sel = parse_selector(getattr(claim, side), self.factors, f"{where}.{side}")
                fixed = set(sel) | set(claim.for_each)
                missing = [f for f in self.factors if f not in fixed]
                both = sorted(set(sel) & set(claim.for_each))
                unknown = [f for f in claim.for_each if f not in self.factors]
                if unknown:
                    raise ValueError(f"{where}.for_each: unknown factor {unknown[0]!r} "
                                     f"(factors: {', '.join(self.factors) or 'none'})")
                if both:
                    raise ValueError(f"{where}.{side}: factor {both[0]!r} is also in for_each")
                if missing:
                    raise ValueError(
                        f"{where}.{side}: factor {missing[0]!r} needs a level "
                        "(or list it in for_each)"
                    )
        paths: dict[str, str] = {}
        for factor, levels in self.factors.items():
            for path in sorted({p for overrides in levels.values() for p in overrides}):
                if path in paths:
                    raise ValueError(
                        f"factors: {paths[path]!r} and {factor!r} both set {path!r}; "
                        "a value may belong to one factor only"
                    )
                paths[path] = factor
        if self.quick is not None:
            for factor, kept in self.quick.levels.items():
                if factor not in self.factors:
                    raise ValueError(f"quick.levels: unknown factor {factor!r}")
                for level in kept:
                    if level not in self.factors[factor]:
                        raise ValueError(f"quick.levels.{factor}: unknown level {level!r}")
                if not kept:
                    raise ValueError(f"quick.levels.{factor}: keeps no level")
        _check_figures(self)
        return self


_Identified = TypeVar("_Identified", ClaimSpec, FigureSpec)


def _with_unique_ids(items: list[_Identified], table: str) -> Iterator[tuple[str, _Identified]]:
    """Each item with where it is (``claims[2] (C3)``); ``ValueError`` at an id used twice."""
    ids: set[str] = set()
    for i, item in enumerate(items):
        where = f"{table}[{i}] ({item.id})"
        if item.id in ids:
            raise ValueError(f"{where}: the id is used twice")
        ids.add(item.id)
        yield where, item


def _check_figures(study: Study) -> None:
    """Figure ids are unique, metrics are series keys, every line is one distinct condition."""
    for where, fig in _with_unique_ids(study.figures, "figures"):
        spec = study.metrics.get(fig.metric)
        if spec is not None and (spec.source or fig.metric) != fig.metric:
            raise ValueError(
                f"{where}.metric: {fig.metric!r} is a study metric ({spec.reduce} of "
                f"{spec.source!r}); a figure plots a series of the runs' metrics, "
                f"such as {spec.source!r}"
            )
        seen: dict[str, int] = {}
        labels: dict[str, int] = {}
        for j, line in enumerate(fig.conditions):
            at = f"{where}.conditions[{j}]"
            name = select_one(line.condition, study.factors, f"{at}.condition")
            if name in seen:
                raise ValueError(f"{at}.condition: {name!r} is already conditions[{seen[name]}]")
            seen[name] = j
            label = line.label or name
            if label in labels:
                raise ValueError(f"{at}.label: {label!r} is already conditions[{labels[label]}]")
            labels[label] = j


def figure_sources(study: Study) -> list[str]:
    """The metrics keys the study's figures plot (every run must report each)."""
    return sorted({f.metric for f in study.figures})


def select_one(selector: Selector, factors: dict[str, Levels], where: str) -> str:
    """The name of the one condition ``selector`` matches; ``ValueError`` unless exactly one.

    Conditions are the full factor grid (a ``--quick`` plan may leave some out).
    """
    sel = parse_selector(selector, factors, where)
    free = [f for f in factors if f not in sel]
    if free:
        count = 1
        for f in free:
            count *= len(factors[f])
        if count > 1:
            shown = ",".join(f"{k}={v}" for k, v in sel.items()) or "(nothing)"
            raise ValueError(
                f"{where}: {shown!r} matches {count} conditions, not one; "
                f"give a level of {', '.join(repr(f) for f in free)}"
            )
    return condition_name({f: sel.get(f, next(iter(factors[f]))) for f in factors})


def condition_name(levels: dict[str, str]) -> str:
    """``factor=level`` pairs joined by commas, in factor order (``base`` for no factors)."""
    return ",".join(f"{f}={lv}" for f, lv in levels.items()) or BASE_CONDITION


def _check_name(name: str, what: str) -> None:
    if not re.fullmatch(NAME, name):
        raise ValueError(f"{what} name {name!r} may only use letters, digits, '_', '.' and '-'")


def parse_selector(selector: Selector, factors: dict[str, Levels], where: str) -> dict[str, str]:
    """``"f=l,g=m"`` (or ``{f = "l", g = "m"}``) as a mapping, checked against ``factors``."""
    if isinstance(selector, str):
        pairs: dict[str, str] = {}
        for item in filter(None, (s.strip() for s in selector.split(","))):
            factor, eq, level = (x.strip() for x in item.partition("="))
            if not eq:
                raise ValueError(f"{where}: {item!r} should be 'factor=level'")
            pairs[factor] = level
    else:
        pairs = dict(selector)
    for factor, level in pairs.items():
        if factor not in factors:
            known = ", ".join(factors) or "none"
            raise ValueError(f"{where}: unknown factor {factor!r} (factors: {known})")
        if level not in factors[factor]:
            known = ", ".join(factors[factor])
            raise ValueError(f"{where}: factor {factor!r} has no level {level!r} (levels: {known})")
    return pairs


def resolve_study_path(spec: str | Path) -> Path:
    """A study file path; a bare name like ``bench_example`` finds a bundled study."""
    return STUDIES.resolve(spec)


def _read_toml(path: Path, what: str) -> dict[str, Any]:
    try:
        return read_toml(path)
    except TomlError as exc:
        detail = str(exc).replace("cannot read:", f"cannot read {what}:", 1)
        raise StudyError(f"study error: {path}: {detail}") from None


def parse_study(data: dict[str, Any], source: str = "<study>", base_dir: Path | None = None) -> Study:
    """Validate a study mapping; a string ``base`` is read relative to ``base_dir``.

    File parameters of the base config (``Path``-typed fields of the world's
    and agents' ``Params``) resolve relative to the file they are written in:
    the base config file, or the study file for an inline ``[base]``.
    """
    data = dict(data)
    base = data.get("base")
    files_dir = base_dir or Path.cwd()
    if isinstance(base, str):
        base_path = (base_dir or Path.cwd()) / base
        data["base"] = _read_toml(base_path, "the base config")
        files_dir = base_path.parent
    if isinstance(data.get("base"), dict):
        base_domain = data["base"].get("domain")
        if base_domain is not None and data.get("domain") not in (None, base_domain):
            raise StudyError(
                f"study error: {source}: domain: the study says {data['domain']!r} "
                f"but the base config says {base_domain!r}"
            )
        if data.get("domain") is None and base_domain is not None:
            data["domain"] = base_domain
        data["base"] = resolve_file_params({**data["base"], "domain": data.get("domain")},
                                           files_dir.resolve())
    try:
        return Study.model_validate(data)
    except ValidationError as exc:
        raise StudyError(f"study error: {source}: {format_validation_error(exc, model=Study)}") from None


def load_study(path: str | Path) -> Study:
    """Read and validate a study file (or a bundled study by name)."""
    path = resolve_study_path(path)
    return parse_study(_read_toml(path, "the study"), str(path), path.parent)
