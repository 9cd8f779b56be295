"""Declared figures: validation, real runs on the test domain, drawing, and the curve rule."""

from __future__ import annotations

import json
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from matplotlib.colors import to_rgb
from scipy import stats

from experiments.figures import draw_figure
from experiments.plan import expand
from experiments.report import MAX_ALL_CONDITIONS, build_report, write_report
from experiments.store import ResultStore
from experiments.study import StudyError, parse_study
from experiments.sweep import MetricNamesError, run_sweep

from .helpers import ROOT, cli_env, mpades, study_plan, write_study

FIGS = """
name = "figs"
domain = "tests.experiments.episodes_world:EpisodesWorld"
seeds = 4

[base]
end_time = 1000
world = { episode_ticks = 50 }

[[base.agents]]
name = "walker"
type = "walker"

[factors.learner.fast]
"world.learn" = 0.5
[factors.learner.mid]
"world.learn" = 0.2
[factors.learner.slow]
"world.learn" = 0.05
[factors.noise.low]
"world.noise" = 1.0
[factors.noise.mid]
"world.noise" = 5.0
[factors.noise.high]
"world.noise" = 10.0

[metrics.steps_auc]
source = "steps"
reduce = "auc"

[[figures]]
id = "speed"
title = "Fast against slow learners"
metric = "steps"
smooth = 3
logy = true
conditions = [
  { condition = "learner=fast,noise=low", label = "fast" },
  { condition = { learner = "slow", noise = "low" }, label = "slow" },
  { condition = "noise=high,learner=mid" },
]

[[figures]]
id = "plain"
metric = "steps"
conditions = [{ condition = "learner=slow,noise=high" }]

[quick]
levels = { noise = ["low", "mid"] }
"""

SLOW_LOW = "learner=slow,noise=low"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Iterator[list[dict[str, Any]]]:
    """The rows of a real sweep of FIGS: 9 conditions x 4 seeds on the episodes world."""
    db = tmp_path_factory.mktemp("figs") / "r.sqlite"
    with pytest.MonkeyPatch.context() as mp:
        mp.syspath_prepend(str(ROOT))
        outcome = run_sweep(study_plan(FIGS), db, workers=2, progress=False)
        assert (outcome.done, outcome.failed) == (36, 0)
        with ResultStore(db) as store:
            yield store.rows()


def _report(rows: list[dict[str, Any]], out: Path, quick: bool = False, **edits: Any):
    plan = study_plan(FIGS, use_quick=quick, **edits)
    report = build_report(plan, rows)
    assert report.counts["missing"] == 0  # figures and quick.levels leave the run keys alone
    write_report(report, out, "r.sqlite")
    return report


def test_a_figure_has_one_line_and_one_t_band_per_condition(recorded: list[dict[str, Any]],
                                                            tmp_path: Path) -> None:
    report = _report(recorded, tmp_path)
    speed, plain = report.study_figures
    assert [(ln.label, ln.condition, ln.runs) for ln in speed.lines] == [
        ("fast", "learner=fast,noise=low", 4), ("slow", SLOW_LOW, 4),
        ("learner=mid,noise=high", "learner=mid,noise=high", 4)]
    # The band is the trailing moving mean of 3 episodes, then a 95 % t interval over runs.
    runs = [np.array(r["metrics"]["steps"]) for r in recorded if r["condition"] == SLOW_LOW]
    at10 = np.array([r[7:10].mean() for r in runs])
    band = speed.lines[1].band
    assert band.episode[9] == 10 and band.n[9] == 4
    assert band.mean[9] == pytest.approx(at10.mean())
    half = stats.t.ppf(0.975, 3) * at10.std(ddof=1) / 2
    assert band.high[9] - band.mean[9] == pytest.approx(half)
    assert band.mean[0] == pytest.approx(np.mean([r[0] for r in runs]))

    fig = draw_figure(speed)
    (ax,) = fig.axes
    assert len(ax.lines) == 3 and len(ax.collections) == 3  # a line and a band each
    assert [t.get_text() for t in ax.get_legend().get_texts()] == [
        "fast", "slow", "learner=mid,noise=high"]
    for line, poly in zip(ax.lines, ax.collections, strict=True):
        assert tuple(poly.get_facecolor()[0][:3]) == pytest.approx(to_rgb(line.get_color()))
    np.testing.assert_allclose(ax.lines[1].get_ydata(), band.mean)
    assert (ax.get_title(), ax.get_xlabel(), ax.get_ylabel(), ax.get_yscale()) == (
        "Fast against slow learners", "episode", "steps (moving mean of 3)", "log")
    (pax,) = draw_figure(plain).axes
    assert (len(pax.lines), len(pax.collections), pax.get_yscale()) == (1, 1, "linear")
    assert (pax.get_title(), pax.get_ylabel()) == ("plain", "steps")

    for name in ("figure_speed.png", "figure_plain.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    md = (tmp_path / "report.md").read_text()
    figures = md.split("## Figures")[1].split("## Metric")[0]
    assert "### Fast against slow learners\n\n![Fast against slow learners](figure_speed.png)" \
        in figures
    assert "- fast: `learner=fast,noise=low` (4 runs)" in figures
    assert "trailing moving mean of 3 episodes, log scale." in figures
    assert "### plain\n\n![plain](figure_plain.png)" in figures
    data = json.loads((tmp_path / "report.json").read_text())
    assert [f["file"] for f in data["study_figures"]] == ["figure_speed.png", "figure_plain.png"]
    assert data["study_figures"][0]["lines"][1] == {"label": "slow", "condition": SLOW_LOW,
                                                    "runs": 4}


def test_all_conditions_curves_are_left_out_beyond_8_conditions_with_figures(
        recorded: list[dict[str, Any]], tmp_path: Path) -> None:
    full = _report(recorded, tmp_path / "full")
    assert len(full.plan.conditions) == 9 and not full.all_condition_curves
    assert not (tmp_path / "full" / "curve_steps.png").exists()
    md = (tmp_path / "full" / "report.md").read_text()
    assert "Not drawn for all 9 conditions at once (more than 8)" in md
    assert "curve_steps.png" not in md

    # The quick variant keeps 6 conditions (the same runs): the curves are drawn, and
    # figure lines of conditions it leaves out are noted, not drawn.
    quick = _report(recorded, tmp_path / "quick", quick=True)
    assert len(quick.plan.conditions) == 6 and quick.all_condition_curves
    assert (tmp_path / "quick" / "curve_steps.png").exists()
    speed, plain = quick.study_figures
    assert [ln.label for ln in speed.lines] == ["fast", "slow"]
    assert speed.notes == ["`learner=mid,noise=high` (learner=mid,noise=high) is not in this plan"]
    assert plain.lines == [] and not (tmp_path / "quick" / "figure_plain.png").exists()
    assert len(draw_figure(speed).axes[0].lines) == 2
    qmd = (tmp_path / "quick" / "report.md").read_text()
    assert "### plain\n\n`steps` per episode" in qmd and "![plain]" not in qmd

    # Without declared figures every series gets its all-conditions curves, as before.
    bare = _report(recorded, tmp_path / "bare", figures=[])
    assert bare.all_condition_curves and (tmp_path / "bare" / "curve_steps.png").exists()
    assert not list((tmp_path / "bare").glob("figure_*.png"))
    assert [r.run_key for r in bare.plan.runs] == [r.run_key for r in full.plan.runs]


BENCH = """
name = "wide"
domain = "bench"
seeds = 1
[base]
end_time = 50
[[base.agents]]
name = "echo"
type = "echo"
[metrics.realized]
"""


@pytest.mark.parametrize(("levels", "drawn"), [(MAX_ALL_CONDITIONS, True),
                                               (MAX_ALL_CONDITIONS + 1, False)])
def test_the_limit_is_8_conditions(levels: int, drawn: bool) -> None:
    factors = {"period": {f"p{i}": {"world.period": i + 2} for i in range(levels)}}
    figure = {"id": "f", "metric": "x", "conditions": [{"condition": "period=p0"}]}
    with_figures = study_plan(BENCH, factors=factors, figures=[figure])
    assert build_report(with_figures, []).all_condition_curves is drawn
    assert build_report(study_plan(BENCH, factors=factors), []).all_condition_curves


def _line(condition: Any, label: str | None = None) -> dict[str, Any]:
    return {"condition": condition} if label is None else {"condition": condition,
                                                           "label": label}


def _figure(**fields: Any) -> dict[str, Any]:
    return {"id": "f", "metric": "steps", "conditions": [_line("learner=fast,noise=low")],
            **fields}


@pytest.mark.parametrize(("figures", "needle"), [
    ([_figure(conditions=[_line("learner=fast")])],
     "figures[0] (f).conditions[0].condition: 'learner=fast' matches 3 conditions, not one; "
     "give a level of 'noise'"),
    ([_figure(conditions=[_line("")])],
     "'(nothing)' matches 9 conditions, not one; give a level of 'learner', 'noise'"),
    ([_figure(conditions=[_line({"learner": "fast"})])], "matches 3 conditions, not one"),
    ([_figure(conditions=[_line("learner=quick,noise=low")])],
     "figures[0] (f).conditions[0].condition: factor 'learner' has no level 'quick' "
     "(levels: fast, mid, slow)"),
    ([_figure(conditions=[_line("speed=x")])], "unknown factor 'speed' (factors: learner, noise)"),
    ([_figure(conditions=[_line("learner")])], "'learner' should be 'factor=level'"),
    ([_figure(conditions=[_line("learner=fast,noise=low"), _line("noise=low,learner=fast")])],
     "figures[0] (f).conditions[1].condition: 'learner=fast,noise=low' is already conditions[0]"),
    ([_figure(conditions=[_line("learner=fast,noise=low", "a"),
                          _line("learner=slow,noise=low", "a")])],
     "figures[0] (f).conditions[1].label: 'a' is already conditions[0]"),
    ([_figure(), _figure()], "figures[1] (f): the id is used twice"),
    ([_figure(metric="steps_auc")],
     "figures[0] (f).metric: 'steps_auc' is a study metric (auc of 'steps'); a figure plots a "
     "series of the runs' metrics, such as 'steps'"),
    ([_figure(smooth=0)], "figures[0].smooth: Input should be greater than or equal to 1"),
    ([_figure(conditions=[])], "figures[0].conditions: List should have at least 1 item"),
    ([_figure(colour="red")], "figures[0].colour: Extra inputs are not permitted"),
    ([_figure(id="a b")], "figures[0].id: String should match pattern"),
    ([{"id": "f", "conditions": [_line("learner=fast,noise=low")]}],
     "figures[0].metric: Field required"),
])
def test_bad_figures_are_one_line_errors_naming_the_field(figures: list[dict[str, Any]],
                                                          needle: str) -> None:
    data = tomllib.loads(FIGS)
    data["figures"] = figures
    with pytest.raises(StudyError) as err:
        parse_study(data, "figs.toml")
    msg = str(err.value)
    assert "\n" not in msg and msg.startswith("study error: figs.toml: ")
    assert needle in msg


def test_plan_rejects_a_selector_matching_several_conditions(tmp_path: Path) -> None:
    study = write_study(tmp_path, FIGS.replace('"noise=high,learner=mid"', '"noise=high"'))
    proc = mpades("experiment", "plan", str(study), env=cli_env(ROOT))
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        f"mpades experiment: error: study error: {study}: figures[0] (speed).conditions[2]"
        ".condition: 'noise=high' matches 3 conditions, not one; give a level of 'learner'"]


def test_a_run_without_a_figures_series_fails_and_a_report_names_the_problem(
        recorded: list[dict[str, Any]], tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.syspath_prepend(str(ROOT))
    data = tomllib.loads(FIGS)
    data["figures"] = [_figure(metric="nope")]
    data["quick"] = {"seeds": [0], "levels": {"learner": ["fast"], "noise": ["low"]}}
    plan = expand(parse_study(data, "figs"), quick=True)
    db = tmp_path / "r.sqlite"
    with pytest.raises(MetricNamesError, match="figures.f reads 'nope', which the first"):
        run_sweep(plan, db, workers=1, progress=False)
    with ResultStore(db) as store:  # the run that showed it is recorded, failed
        (row,) = store.rows()
    assert row["error"].startswith("metric 'nope' is not in the run's metrics")

    # Rows recorded before the figure was added: the figure is not drawn, the problem shown.
    report = _report(recorded, tmp_path / "rep", figures=[_figure(metric="moves")])
    (fig,) = report.study_figures
    assert fig.lines == [] and fig.notes == [
        "`learner=fast,noise=low` (learner=fast,noise=low) has no finished runs with this series"]
    assert [p["error"] for p in report.problems] == [
        "metric 'moves' is not a series (got int) (figure f)"] * 4
    assert not (tmp_path / "rep" / "figure_f.png").exists()
    md = (tmp_path / "rep" / "report.md").read_text()
    assert "| `learner=fast,noise=low` | 0 | moves | metric 'moves' is not a series" in md
