"""Sweeps on the local pool with real worker processes and a real SQLite file."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
from pathlib import Path

import pytest

from experiments.execute import execute, make_task
from experiments.plan import expand
from experiments.store import ResultStore
from experiments.study import load_study
from experiments.sweep import run_sweep

from .helpers import EPISODES_STUDY, install_test_domain, study_plan

SMALL = """
name = "small"
domain = "bench"
seeds = 3
[base]
end_time = 300
[[base.agents]]
name = "thinker"
type = "experiments.bench_agents:JitterAgent"
count = 2
pending = "latest"
params = { max_ticks = 20 }
[factors.period.p5]
"world.period" = 5
[factors.period.p10]
"world.period" = 10
[metrics.realized]
"""


def _digests(db: Path) -> dict[str, str]:
    with ResultStore(db) as store:
        return {r["run_key"]: r["digest"] for r in store.rows() if r["status"] == "done"}


def test_a_sweep_records_every_run_and_a_second_one_only_fills_gaps(tmp_path: Path) -> None:
    plan = study_plan(SMALL)
    db = tmp_path / "r.sqlite"
    first = run_sweep(plan, db, workers=2, progress=False)
    assert (first.planned, first.skipped, first.done, first.failed) == (6, 0, 6, 0)
    with ResultStore(db) as store:
        rows = store.rows()
    assert sorted(r["run_key"] for r in rows) == sorted(r.run_key for r in plan.runs)
    for row in rows:
        assert row["status"] == "done" and len(row["digest"]) == 64
        assert row["metrics"]["realized"] > 0 and row["wall_s"] > 0
        assert row["config"]["seed"] == row["seed"] and row["version"]
    again = run_sweep(plan, db, workers=2, progress=False)
    assert (again.skipped, again.done) == (6, 0)
    conn = sqlite3.connect(db)
    gone = [k for (k,) in conn.execute("SELECT run_key FROM runs ORDER BY run_key LIMIT 2")]
    with conn:
        conn.execute("DELETE FROM runs WHERE run_key IN (?, ?)", gone)
    conn.close()
    filled = run_sweep(plan, db, workers=2, progress=False)
    assert (filled.skipped, filled.done) == (4, 2)
    assert _digests(db) == {r["run_key"]: r["digest"] for r in rows}


def test_digests_do_not_depend_on_the_number_of_workers(tmp_path: Path) -> None:
    plan = expand(load_study("bench_example"), quick=True)
    run_sweep(plan, tmp_path / "w1.sqlite", workers=1, progress=False)
    run_sweep(plan, tmp_path / "w2.sqlite", workers=2, progress=False)
    one, two = _digests(tmp_path / "w1.sqlite"), _digests(tmp_path / "w2.sqlite")
    assert len(one) == len(plan.runs) and one == two
    # ... and equal the digest of the same run executed in this process.
    run = plan.runs[5]
    here = json.loads(execute(make_task(run.run_key, run.config, ["realized"])))
    assert here["digest"] == one[run.run_key]
    # The seeds matter: the runs of one condition do not all share a digest.
    cond = plan.runs[0].condition
    assert len({one[r.run_key] for r in plan.runs if r.condition == cond}) > 1


FAILING = EPISODES_STUDY.split("[factors.learner.fast]")[0] + """
[factors.mode.ok]
[factors.mode.raises]
"world.fail_at" = 300
[factors.mode.exits]
"world.exit_at" = 300
[metrics.moves]
"""


def test_failed_runs_are_recorded_with_a_reason_and_never_stop_the_sweep(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    install_test_domain(monkeypatch)
    plan = study_plan(FAILING, seeds=2)
    db = tmp_path / "r.sqlite"
    outcome = run_sweep(plan, db, workers=2, progress=False)
    assert (outcome.done, outcome.failed) == (2, 4)
    with ResultStore(db) as store:
        rows = store.rows()
    by_mode: dict[str, list[dict]] = {}
    for row in rows:
        by_mode.setdefault(row["condition"], []).append(row)
    assert [r["status"] for r in by_mode["mode=ok"]] == ["done", "done"]
    for row in by_mode["mode=raises"]:
        assert row["status"] == "failed"
        assert row["error"] == "RuntimeError: episodes world fails on purpose at tick 300"
        assert "Traceback (most recent call last)" in row["traceback"]
        assert "episodes_world.py" in row["traceback"]
    for row in by_mode["mode=exits"]:
        assert row["status"] == "failed"
        assert row["error"] == "worker process died (exit code 3) during the run"
    # Failed runs are retried by a later sweep, unless told not to.
    skipped = run_sweep(plan, db, workers=2, progress=False, retry_failed=False)
    assert (skipped.skipped, skipped.done, skipped.failed) == (6, 0, 0)
    retried = run_sweep(plan, db, workers=2, progress=False)
    assert (retried.skipped, retried.failed) == (2, 4)
    with ResultStore(db) as store:
        attempts = {r["condition"]: r["attempts"] for r in store.rows()}
    assert attempts == {"mode=ok": 1, "mode=raises": 2, "mode=exits": 2}


def test_a_run_past_its_timeout_is_failed_and_the_others_finish(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    install_test_domain(monkeypatch)
    text = EPISODES_STUDY.split("[factors.learner.fast]")[0] + """
[factors.mode.ok]
[factors.mode.hangs]
"world.sleep_s" = 60
[metrics.moves]
"""
    plan = study_plan(text, seeds=1, timeout_s=1.5)
    outcome = run_sweep(plan, tmp_path / "r.sqlite", workers=2, progress=False)
    assert (outcome.done, outcome.failed) == (1, 1)
    with ResultStore(tmp_path / "r.sqlite") as store:
        hung = next(r for r in store.rows() if r["condition"] == "mode=hangs")
    assert hung["error"].startswith("timed out: still running after 1.5 s")
    assert 1.5 <= hung["wall_s"] < 10


def test_a_slow_worker_start_does_not_count_against_the_run_timeout(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from experiments import pool

    from .slow_start import START_S, slow_worker_main

    monkeypatch.setattr(pool, "_worker_main", slow_worker_main)  # the spawned target
    plan = study_plan(SMALL, seeds=1, factors={}, timeout_s=START_S / 2)
    outcome = run_sweep(plan, tmp_path / "r.sqlite", workers=1, progress=False)
    assert (outcome.done, outcome.failed) == (1, 0)


def test_a_run_without_a_declared_metric_is_failed(tmp_path: Path,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    plan = study_plan(SMALL, seeds=1, factors={})
    run = plan.runs[0]
    result = json.loads(execute(make_task(run.run_key, run.config, ["realized", "score.left"])))
    assert result["status"] == "failed" and result["digest"]
    assert result["error"] == ("metric 'score.left' is not in the run's metrics "
                               "(the world reports: realized)")


def test_workers_that_cannot_start_stop_the_sweep_with_a_clear_error(tmp_path: Path) -> None:
    # A parent whose main module is standard input cannot be re-imported by a spawned
    # worker: no run may be blamed (or recorded) for that.
    script = f"""
import tomllib
from experiments.plan import expand
from experiments.pool import PoolError
from experiments.study import parse_study
from experiments.sweep import run_sweep
plan = expand(parse_study(tomllib.loads({SMALL!r}), "s"))
try:
    run_sweep(plan, {str(tmp_path / "r.sqlite")!r}, workers=2, progress=False)
except PoolError as exc:
    print("POOL ERROR:", exc)
"""
    proc = subprocess.run([sys.executable, "-"], input=script, capture_output=True, text=True,
                          cwd=tmp_path, timeout=120)
    assert "POOL ERROR: a worker process exited (code 1) before it could start" in proc.stdout
    with ResultStore(tmp_path / "r.sqlite") as store:
        assert store.rows() == []


def test_runs_whose_agents_think_in_subprocesses_work_inside_workers(tmp_path: Path) -> None:
    text = """
name = "hosts"
domain = "bench"
seeds = 2
[base]
end_time = 300
hosts = { kind = "subprocess", workers = 2 }
[[base.agents]]
name = "echo"
type = "echo"
count = 2
think = { mode = "declared", ticks = 1 }
[factors.host.subprocess]
[factors.host.inprocess]
"hosts.kind" = "inprocess"
[metrics.realized]
"""
    db = tmp_path / "r.sqlite"
    outcome = run_sweep(study_plan(text), db, workers=2, progress=False)
    assert (outcome.done, outcome.failed) == (4, 0)
    with ResultStore(db) as store:
        rows = store.rows()
    for seed in (0, 1):
        digests = {r["condition"]: r["digest"] for r in rows if r["seed"] == seed}
        assert digests["host=subprocess"] == digests["host=inprocess"]
