"""The Ray backend: a local Ray instance gives the same digests as the local pool."""

from __future__ import annotations

from pathlib import Path

import pytest

from experiments.plan import expand
from experiments.store import ResultStore
from experiments.study import load_study
from experiments.sweep import run_sweep

from .helpers import EPISODES_STUDY, install_test_domain, mpades, write_study


def test_ray_backend_reproduces_the_local_digests(tmp_path: Path) -> None:
    plan = expand(load_study("bench_example"), quick=True)
    local_db, ray_db = tmp_path / "local.sqlite", tmp_path / "ray.sqlite"
    run_sweep(plan, local_db, workers=1, progress=False)
    # The CLI starts a local Ray instance (2 CPUs, no dashboard) and shuts it down.
    proc = mpades("experiment", "run", "bench_example", "--quick", "--backend", "ray",
                  "--workers", "2", "--db", str(ray_db), "--no-progress")
    assert proc.returncode == 0, proc.stderr
    assert "24 done now, 0 failed now" in proc.stdout
    with ResultStore(local_db) as a, ResultStore(ray_db) as b:
        local = {r["run_key"]: (r["status"], r["digest"], r["metrics"]) for r in a.rows()}
        ray = {r["run_key"]: (r["status"], r["digest"], r["metrics"]) for r in b.rows()}
    assert len(local) == 24 and local == ray


def test_ray_backend_records_failures_crashes_and_timeouts(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    env = install_test_domain(monkeypatch)
    text = EPISODES_STUDY.split("[factors.learner.fast]")[0] + """
[factors.mode.ok]
[factors.mode.raises]
"world.fail_at" = 300
[factors.mode.exits]
"world.exit_at" = 300
[factors.mode.hangs]
"world.sleep_s" = 120
[metrics.moves]
"""
    study = write_study(tmp_path, text.replace("seeds = 6", "seeds = 1"))
    db = tmp_path / "r.sqlite"
    # The budget covers a Ray worker's start-up too: 5 s timed the "ok" run out when the
    # machine was loaded; 30 s still catches the run that sleeps 120 s.
    proc = mpades("experiment", "run", str(study), "--backend", "ray", "--workers", "2",
                  "--timeout", "30", "--db", str(db), "--no-progress", env=env)
    assert proc.returncode == 0, proc.stderr
    assert "1 done now, 3 failed now" in proc.stdout
    with ResultStore(db) as store:
        rows = {r["condition"]: r for r in store.rows()}
    assert rows["mode=ok"]["status"] == "done"
    assert rows["mode=raises"]["error"] == (
        "RuntimeError: episodes world fails on purpose at tick 300")
    assert "Traceback" in rows["mode=raises"]["traceback"]
    assert rows["mode=exits"]["error"].startswith("ray task failed: WorkerCrashedError")
    assert rows["mode=hangs"]["error"].startswith("timed out: still running after 30 s")


def test_a_local_ray_instance_listens_on_loopback_and_ignores_ray_address(
        monkeypatch: pytest.MonkeyPatch) -> None:
    import ray

    from mpades.hosts.ray_host import init_ray

    monkeypatch.setenv("RAY_ADDRESS", "192.0.2.77:6379")  # a cluster nobody asked to join
    said = init_ray(None, num_cpus=1, include_dashboard=False)
    try:
        gcs = ray.get_runtime_context().gcs_address
        node_ip = ray._private.worker.global_worker.node.node_ip_address
    finally:
        ray.shutdown()
    assert gcs.startswith("127.0.0.1:") and node_ip == "127.0.0.1"
    assert said == f"ray: started a local instance at {gcs} (RAY_ADDRESS ignored: give the " \
                   "address to join a cluster)"
