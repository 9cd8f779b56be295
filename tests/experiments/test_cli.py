"""``mpades experiment plan|run|report`` as a user runs them: real processes and files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from .helpers import EPISODES_STUDY, install_test_domain, mpades, write_study

BAD = """
name = "bad"
domain = "bench"
seeds = 2
[base]
end_time = 100
[[base.agents]]
name = "echo"
type = "echo"
[factors.period.fast]
"world.perod" = 5
[metrics.realized]
"""


def test_plan_json_counts_the_runs(tmp_path: Path) -> None:
    proc = mpades("experiment", "plan", "bench_example", "--json")
    assert proc.returncode == 0, proc.stderr
    plan = json.loads(proc.stdout)
    assert plan["runs"] == 120 and len(plan["expanded"]) == 120
    assert [c["name"] for c in plan["conditions"]][:2] == [
        "thinking=fast,period=p10", "thinking=fast,period=p20"]
    quick = json.loads(mpades("experiment", "plan", "bench_example", "--quick", "--json").stdout)
    assert quick["runs"] == 24 and quick["quick"] is True


def test_seeds_and_set_rescale_a_study_with_their_own_run_keys() -> None:
    full = json.loads(mpades("experiment", "plan", "bench_example", "--json").stdout)
    small = json.loads(mpades("experiment", "plan", "bench_example", "--seeds", "2", "--set",
                              "end_time=1500", "--json").stdout)
    assert small["runs"] == 8 and small["seeds"] == [0, 1]
    keys = {r["run_key"] for r in full["expanded"]}
    assert not keys & {r["run_key"] for r in small["expanded"]}  # other configs, other rows
    for args, needle in ((["--set", "end_time"], "--set 'end_time': expected PATH=VALUE"),
                         (["--seeds", "0"], "--seeds must be >= 1, got 0"),
                         (["--set", "agents[nobody].params.x=1"], "no entry named 'nobody'")):
        proc = mpades("experiment", "plan", "bench_example", *args)
        assert proc.returncode == 2 and needle in proc.stderr, proc.stderr
        assert len(proc.stderr.strip().splitlines()) == 1


def test_bad_factor_paths_fail_before_anything_runs(tmp_path: Path) -> None:
    study = write_study(tmp_path, BAD)
    db = tmp_path / "r.sqlite"
    proc = mpades("experiment", "run", str(study), "--db", str(db))
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1] == (
        f"mpades experiment: error: config error: {study} [period=fast]: "
        "world.perod: Extra inputs are not permitted (did you mean 'period'?)")
    assert not db.exists()
    assert mpades("experiment", "plan", str(study)).returncode == 2


@pytest.mark.parametrize(("args", "needle"), [
    (["run", "bench_example", "--workers", "0"], "--workers must be >= 1, got 0"),
    (["run", "bench_example", "--ray-address", "x:1"], "--ray-address needs --backend ray"),
    (["report", "bench_example", "--db", "/nonexistent/r.sqlite"], "no such results database"),
    (["plan", "no_such_study"], "cannot read the study"),
])
def test_user_errors_are_one_line_with_exit_code_2(args: list[str], needle: str) -> None:
    proc = mpades("experiment", *args)
    assert proc.returncode == 2
    last = proc.stderr.strip().splitlines()[-1]
    assert last.startswith("mpades experiment: error: ") and needle in last


def test_series_metrics_end_to_end_with_learning_curves(tmp_path: Path,
                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    env = install_test_domain(monkeypatch)
    study = write_study(tmp_path, EPISODES_STUDY)
    db, out = tmp_path / "r.sqlite", tmp_path / "report"
    run = mpades("experiment", "run", str(study), "--db", str(db), "--workers", "2",
                 "--json", env=env)
    assert run.returncode == 0, run.stderr
    assert json.loads(run.stdout) == {"planned": 12, "skipped": 0, "done": 12, "failed": 0,
                                      "db": str(db)}
    rep = mpades("experiment", "report", str(study), "--db", str(db), "--out", str(out),
                 "--json", "--check", env=env)
    assert rep.returncode == 0, rep.stderr
    claims = json.loads(rep.stdout)["claims"]
    assert [(c["id"], c["reproduced"], c["statistic"]) for c in claims] == [
        ("faster", True, "welch_p")]
    assert claims[0]["value"] < claims[0]["threshold"] == 0.05
    assert {p.name for p in out.glob("*.png")} == {
        "bar_steps_auc.png", "bar_final.png", "bar_episodes.png", "curve_steps.png"}
    data = json.loads((out / "report.json").read_text())
    # 1000 ticks / 50 per episode: episodes end at 50, 100, ..., 1000.
    assert data["metrics"]["episodes"]["learner=fast"]["mean"] == 20
    fast = data["metrics"]["final"]["learner=fast"]["mean"]
    slow = data["metrics"]["final"]["learner=slow"]["mean"]
    # Last 5 episodes (15..19): 100 / (1 + learn * e), noise sd 5 over 30 values per condition.
    assert fast == pytest.approx(sum(100 / (1 + 0.5 * e) for e in range(15, 20)) / 5, abs=4)
    assert slow == pytest.approx(sum(100 / (1 + 0.05 * e) for e in range(15, 20)) / 5, abs=4)
    md = (out / "report.md").read_text()
    assert "![learning curve of steps](curve_steps.png)" in md
    assert "| faster | **reproduced** | welch |" in md


def test_a_report_shows_failed_runs_with_their_traceback(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    env = install_test_domain(monkeypatch)
    text = EPISODES_STUDY.replace('"world.learn" = 0.05', '"world.learn" = 0.05\n'
                                  '"world.fail_at" = 200')
    study = write_study(tmp_path, text)
    db, out = tmp_path / "r.sqlite", tmp_path / "rep"
    run = mpades("experiment", "run", str(study), "--quick", "--db", str(db), "--no-progress",
                 env=env)
    assert run.returncode == 0, run.stderr
    assert "3 done now, 3 failed now" in run.stdout
    rep = mpades("experiment", "report", str(study), "--quick", "--db", str(db), "--out",
                 str(out), env=env)
    assert rep.returncode == 0, rep.stderr
    assert "3 done, 3 failed, 0 missing of 6 runs" in rep.stdout
    assert "faster: inconclusive" in rep.stdout  # the failed runs leave too little data
    assert "needs at least 2 finished runs per condition" in rep.stdout
    md = (out / "report.md").read_text()
    failed = md.split("## Failed runs")[1]
    assert failed.count("| `learner=slow` |") == 3
    assert "RuntimeError: episodes world fails on purpose at tick 200" in failed
    assert "<details><summary>traceback of learner=slow seed 0</summary>" in failed
    check = mpades("experiment", "report", str(study), "--quick", "--db", str(db), "--out",
                   str(out), "--check", env=env)
    assert check.returncode == 3


def test_a_misspelt_metric_stops_the_sweep_after_the_first_run_with_exit_2(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    env = install_test_domain(monkeypatch)
    study = write_study(tmp_path, EPISODES_STUDY.replace('source = "score.episodes"',
                                                         'source = "score.episodez"'))
    db = tmp_path / "r.sqlite"
    run = mpades("experiment", "run", str(study), "--db", str(db), "--workers", "1",
                 "--no-progress", env=env)
    assert run.returncode == 2, run.stderr
    assert run.stderr.strip().splitlines()[-1] == (
        "mpades experiment: error: study episodes: metrics.episodes reads 'score.episodez', "
        "which the first finished run does not report (it reports: moves, score, steps); "
        "sweep stopped after 1 of 12 runs")
    from experiments.store import ResultStore

    with ResultStore(db) as store:
        assert [r["status"] for r in store.rows()] == ["failed"]


def test_a_report_without_data_is_inconclusive_and_hints_at_the_other_variant(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    env = install_test_domain(monkeypatch)
    # a quick variant with shorter runs: its runs are not the full study's
    study = write_study(tmp_path, EPISODES_STUDY + "set = { end_time = 600 }\n")
    db = tmp_path / "r.sqlite"
    run = mpades("experiment", "run", str(study), "--quick", "--db", str(db), "--no-progress",
                 env=env)
    assert run.returncode == 0, run.stderr
    rep = mpades("experiment", "report", str(study), "--db", str(db), "--out",
                 str(tmp_path / "rep"), "--check", "--json", env=env)
    assert rep.returncode == 3, rep.stderr
    data = json.loads(rep.stdout)
    (claim,) = data["claims"]
    assert (claim["verdict"], claim["label"]) == ("inconclusive", "inconclusive: no data")
    assert data["hint"] == ("hint: the database holds 6 runs of the --quick variant of "
                            "episodes; add --quick to report on them")
    assert data["hint"] in rep.stderr
    md = (tmp_path / "rep" / "report.md").read_text()
    assert "| faster | **inconclusive: no data** |" in md
    quick = mpades("experiment", "report", str(study), "--quick", "--db", str(db), "--out",
                   str(tmp_path / "rq"), "--check", env=env)
    assert quick.returncode == 0 and "faster: reproduced" in quick.stdout
