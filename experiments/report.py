"""Reports: per-condition tables with 95 % CIs, plots, claim verdicts, failed runs.

:func:`build_report` reads the rows of a plan's runs (rows of other studies,
or of an edited study, have other run keys and are ignored) and computes
everything; :func:`write_report` renders ``report.md``, ``report.json`` and
the PNG figures into a directory.  A report is a pure function of the study
and the database: it carries no timestamps, so the same data give the same
Markdown.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from experiments.claims import ClaimResult, evaluate_claims
from experiments.execute import DONE
from experiments.figures import FigureData, build_figures, draw_figure, figure_markdown
from experiments.metrics import MetricError, as_series, lookup, reduce_metric, source_of
from experiments.plan import Plan
from experiments.plots import bar_chart, learning_curves, save_figure
from experiments.stats import Band, Described, curve_band, describe

CONFIDENCE = 0.95
#: With declared figures, the all-conditions learning curves are drawn up to this many conditions.
MAX_ALL_CONDITIONS = 8


@dataclass
class Report:
    """Everything a report shows, computed from a plan and its recorded rows."""

    plan: Plan
    counts: dict[str, int]
    values: dict[str, dict[str, list[float]]]
    tables: dict[str, dict[str, Described]]
    curves: dict[str, dict[str, Band]]
    claims: list[ClaimResult]
    failures: list[dict[str, Any]]
    problems: list[dict[str, Any]]
    versions: list[str]
    study_figures: list[FigureData] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)

    @property
    def all_condition_curves(self) -> bool:
        """Whether the all-conditions learning curves are drawn.

        Always without declared figures; with them, only for plans of at most
        :data:`MAX_ALL_CONDITIONS` conditions (beyond that they are unreadable
        and the declared figures say what matters).
        """
        return not self.study_figures or len(self.plan.conditions) <= MAX_ALL_CONDITIONS

    def claims_json(self) -> list[dict[str, Any]]:
        """The claim verdicts as JSON data."""
        return [c.to_json() for c in self.claims]

    def to_json(self) -> dict[str, Any]:
        """The whole report as JSON data (NaN written as null)."""
        def d(x: Described) -> dict[str, Any]:
            return {k: _num(v) for k, v in x.__dict__.items()}

        return {
            "study": self.plan.study.name, "quick": self.plan.quick, "runs": self.counts,
            "versions": self.versions, "claims": self.claims_json(),
            "metrics": {m: {c: d(x) for c, x in t.items()} for m, t in self.tables.items()},
            "failed": [{k: f[k] for k in ("run_key", "condition", "seed", "error")}
                       for f in self.failures],
            "metric_problems": self.problems, "figures": self.figures,
            "study_figures": [f.to_json() for f in self.study_figures],
        }


def _num(x: Any) -> Any:
    return None if isinstance(x, float) and not math.isfinite(x) else x


def build_report(plan: Plan, rows: list[dict[str, Any]]) -> Report:
    """Compute tables, curves and claim verdicts from the rows of ``plan``'s runs."""
    study = plan.study
    wanted = {r.run_key for r in plan.runs}
    rows = [r for r in rows if r["run_key"] in wanted]
    done = [r for r in rows if r["status"] == DONE]
    failures = sorted((r for r in rows if r["status"] != DONE),
                      key=lambda r: (r["condition"], r["seed"]))
    order = [c.name for c in plan.conditions]
    values: dict[str, dict[str, list[float]]] = {m: {c: [] for c in order} for m in study.metrics}
    seeded: dict[str, dict[str, list[tuple[int, float]]]] = {
        m: {c: [] for c in order} for m in study.metrics}
    problems: list[dict[str, Any]] = []
    series: dict[str, dict[str, list[np.ndarray]]] = {}
    windows: dict[str, int] = {}
    done = sorted(done, key=lambda r: (order.index(r["condition"]), r["seed"]))
    for row in done:
        metrics = row["metrics"] or {}
        for name, spec in study.metrics.items():
            try:
                value = reduce_metric(metrics, name, spec)
                values[name][row["condition"]].append(value)
                seeded[name][row["condition"]].append((row["seed"], value))
            except MetricError as exc:
                problems.append({"run_key": row["run_key"], "condition": row["condition"],
                                 "seed": row["seed"], "metric": name, "error": str(exc)})
            source = source_of(name, spec)
            raw = lookup(metrics, source)
            if isinstance(raw, list):
                windows.setdefault(source, spec.window)
                try:
                    arr = as_series(raw, source)
                except MetricError:
                    continue  # already reported as a problem of this metric
                series.setdefault(source, {c: [] for c in order})[row["condition"]].append(arr)
    tables = {m: {c: describe(v, CONFIDENCE) for c, v in per.items()}
              for m, per in values.items()}
    curves = {src: {c: curve_band(s, CONFIDENCE, windows[src]) for c, s in per.items() if s}
              for src, per in series.items()}
    counts = {"planned": len(plan.runs), "done": len(done), "failed": len(failures),
              "missing": len(plan.runs) - len(rows)}
    versions = sorted({r["version"] for r in rows})
    figures, figure_problems = build_figures(plan, done, CONFIDENCE)
    return Report(plan, counts, values, tables, curves, evaluate_claims(plan, seeded),
                  failures, problems + figure_problems, versions, figures)


def _fmt(x: float | None) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "–"
    return f"{x:.4g}"


def _metric_label(plan: Plan, name: str) -> str:
    spec = plan.study.metrics[name]
    if spec.label:
        return spec.label
    if spec.reduce == "value":
        return name
    extra = f" {spec.n}" if spec.reduce in ("last", "first") else ""
    return f"{name} ({spec.reduce}{extra} of {source_of(name, spec)})"


def write_figures(report: Report, out: Path) -> list[str]:
    """Draw the study's figures, a bar chart per metric and the learning curves into ``out``.

    The all-conditions learning curves (``curve_<source>.png``) are drawn
    unless the study declares figures and the plan has more than
    :data:`MAX_ALL_CONDITIONS` conditions.  Returns the file names written.
    """
    plan = report.plan
    names = []
    for data in report.study_figures:
        if data.lines:
            names.append(save_figure(draw_figure(data, CONFIDENCE), out / data.file).name)
    for metric, table in report.tables.items():
        conds = list(table)
        path = bar_chart(out / f"bar_{metric}.png", f"{plan.study.name}: {metric}",
                         _metric_label(plan, metric), conds, [table[c] for c in conds],
                         [report.values[metric][c] for c in conds], CONFIDENCE)
        names.append(path.name)
    curves = report.curves if report.all_condition_curves else {}
    for source, bands in curves.items():
        path = learning_curves(out / f"curve_{source}.png", f"{plan.study.name}: {source}",
                               source, bands, CONFIDENCE)
        names.append(path.name)
    return names


def render_markdown(report: Report, db: str) -> str:
    """The report as Markdown (figures referenced by file name)."""
    plan, study, n = report.plan, report.plan.study, report.counts
    lines = [f"# Study `{study.name}`{' (quick)' if plan.quick else ''}", ""]
    if study.description:
        lines += [study.description, ""]
    lines += [
        f"- study: `{plan.source}`; results: `{db}`; mpades {', '.join(report.versions) or '–'}",
        f"- {len(plan.conditions)} conditions x {len(plan.seeds)} seeds = {n['planned']} runs: "
        f"{n['done']} done, {n['failed']} failed, {n['missing']} not run yet",
        "",
        "## Claims",
        "",
        "| claim | verdict | test | statistic | value | threshold | comparison |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in report.claims:
        s = c.spec
        arrow = ">" if s.direction == "greater" else "<"
        margin = f" by > {s.margin:g}" if s.margin else ""
        each = f" for each {', '.join(s.for_each)}" if s.for_each else ""
        verdict = f"**{c.label}**"
        compared = f"`{_sel(s.a)}` {arrow} `{_sel(s.b)}`"
        if s.c is not None:
            compared = (f"(`{_sel(s.a)}` - `{_sel(s.b)}`) {arrow} "
                        f"(`{_sel(s.c)}` - `{_sel(s.d)}`)")
        lines.append(f"| {s.id} | {verdict} | {s.test} | {c.statistic} | {_fmt(c.value)} | "
                     f"{c.threshold:g} | {s.metric}: {compared}{margin}{each} |")
    lines.append("")
    for c in report.claims:
        text = " ".join(filter(None, [f"- **{c.spec.id}**", c.spec.text,
                                      f"— {c.note}" if c.note else ""]))
        lines.append(text)
        for case in c.cases:
            did = f" minus `{case.c}` vs `{case.d}`" if case.c is not None else ""
            lines.append(f"  - `{case.a}` (n={case.n_a}, mean {_fmt(case.mean_a)}) vs "
                         f"`{case.b}` (n={case.n_b}, mean {_fmt(case.mean_b)})"
                         f"{did}: {c.statistic} = {_fmt(case.value)}"
                         + "".join(f", {k} = {_fmt(v)}" for k, v in case.detail.items()))
    lines.append("")
    if report.study_figures:
        lines += ["## Figures", ""]
        for data in report.study_figures:
            lines += figure_markdown(data, data.file in report.figures, CONFIDENCE)
    for metric, table in report.tables.items():
        lines += [f"## Metric `{metric}`", "", _metric_label(plan, metric), "",
                  "| condition | n | mean | 95 % CI | sd |", "|---|---:|---:|---|---:|"]
        for cond, d in table.items():
            lines.append(f"| `{cond}` | {d.n} | {_fmt(d.mean)} | "
                         f"[{_fmt(d.ci_low)}, {_fmt(d.ci_high)}] | {_fmt(d.sd)} |")
        if f"bar_{metric}.png" in report.figures:
            lines += ["", f"![{metric} per condition](bar_{metric}.png)"]
        lines.append("")
    if report.curves:
        lines += ["## Learning curves", ""]
        if not report.all_condition_curves:
            lines += [f"Not drawn for all {len(plan.conditions)} conditions at once (more than "
                      f"{MAX_ALL_CONDITIONS}): see the figures above.", ""]
        for source in report.curves:
            if f"curve_{source}.png" in report.figures:
                lines += [f"![learning curve of {source}](curve_{source}.png)", ""]
    if report.problems:
        lines += ["## Metric problems", "", "| condition | seed | metric | problem |",
                  "|---|---:|---|---|"]
        lines += [f"| `{p['condition']}` | {p['seed']} | {p['metric']} | {p['error']} |"
                  for p in report.problems]
        lines.append("")
    lines += ["## Failed runs", ""]
    if not report.failures:
        lines += ["None.", ""]
    else:
        lines += ["| condition | seed | run_key | error |", "|---|---:|---|---|"]
        lines += [f"| `{f['condition']}` | {f['seed']} | `{f['run_key']}` | "
                  f"{(f['error'] or '').replace('|', '/')} |" for f in report.failures]
        lines.append("")
        for f in report.failures:
            if f.get("traceback"):
                lines += [f"<details><summary>traceback of {f['condition']} seed {f['seed']}"
                          "</summary>", "", "```", f["traceback"].rstrip(), "```", "",
                          "</details>", ""]
    return "\n".join(lines)


def _sel(selector: Any) -> str:
    if isinstance(selector, dict):
        return ",".join(f"{k}={v}" for k, v in selector.items())
    return str(selector)


def write_report(report: Report, out: str | Path, db: str) -> Path:
    """Write figures, ``report.md`` and ``report.json`` into ``out``; returns report.md."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    report.figures = write_figures(report, out)
    md = out / "report.md"
    md.write_text(render_markdown(report, db), encoding="utf-8")
    (out / "report.json").write_text(
        json.dumps(report.to_json(), indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return md
