"""Interrupting a sweep for real: ``kill -9`` of its process group, and Ctrl-C.

Either way every run recorded before the interruption is kept as it was,
nothing is half-written, and running the same command again completes the
sweep with exactly one row per run key.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .helpers import MPADES, ROOT, mpades, write_study

RUNS = 16
# Each run is paced to last at least 1.5 s of wall time (20 simulated seconds at
# realtime 13.3), so the sweep lasts at least 12 s however fast the machine is:
# the test cannot miss the moment to interrupt because a loaded machine starved it
# while the runs went by, and pacing (sleep) costs little CPU.
SLOW = f"""
name = "slow"
domain = "bench"
seeds = {RUNS // 2}
[base]
end_time = 20000
realtime = 13.3
[[base.agents]]
name = "thinker"
type = "experiments.bench_agents:JitterAgent"
count = 2
pending = "latest"
params = {{ max_ticks = 20 }}
[factors.period.p5]
"world.period" = 5
[factors.period.p10]
"world.period" = 10
[metrics.realized]
"""


def _rows(db: Path) -> dict[str, tuple]:
    if not db.exists():
        return {}
    conn = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=10)
    try:
        return {k: rest for k, *rest in conn.execute(
            "SELECT run_key, status, digest, finished_at, attempts FROM runs")}
    except sqlite3.OperationalError:  # the table is being created
        return {}
    finally:
        conn.close()


#: Starts the command with SIGINT at its default action, as a terminal's shell does: a test
#: run started in the background (``make test &``) ignores SIGINT, and an ignored signal
#: stays ignored across exec, so the sweep would never see the Ctrl-C this test sends.
_AS_FROM_A_TERMINAL = ("import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); "
                       "os.execv(sys.argv[1], sys.argv[1:])")


def _start(study: Path, db: Path) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-c", _AS_FROM_A_TERMINAL,
         str(MPADES), "experiment", "run", str(study), "--db", str(db), "--workers", "2",
         "--no-progress"],
        cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        start_new_session=True)


def _wait_for_rows(proc: subprocess.Popen[str], db: Path, at_least: int) -> None:
    deadline = time.monotonic() + 120
    while len(_rows(db)) < at_least:
        assert proc.poll() is None, f"the sweep ended early: {proc.communicate()}"
        assert time.monotonic() < deadline, "no rows appeared"
        time.sleep(0.05)


def _group_gone(pgid: int, wait_s: float = 10.0) -> bool:
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.05)
    return False


def _resume_and_check(study: Path, db: Path, before: dict[str, tuple]) -> None:
    done = mpades("experiment", "run", str(study), "--db", str(db), "--no-progress", "--json")
    assert done.returncode == 0, done.stderr
    after = _rows(db)
    assert len(after) == RUNS
    conn = sqlite3.connect(db)
    total, distinct = conn.execute("SELECT COUNT(*), COUNT(DISTINCT run_key) FROM runs").fetchone()
    conn.close()
    assert total == distinct == RUNS
    assert all(row[0] == "done" for row in after.values())
    # No finished row was lost or redone: each is exactly as it was before the interruption.
    for key, row in before.items():
        assert after[key] == row


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT], ids=["kill-9", "ctrl-c"])
def test_an_interrupted_sweep_resumes_without_loss_or_duplicates(tmp_path: Path,
                                                                 sig: signal.Signals) -> None:
    study = write_study(tmp_path, SLOW)
    db = tmp_path / "r.sqlite"
    proc = _start(study, db)
    pgid = proc.pid  # start_new_session: the sweep leads its own process group
    try:
        _wait_for_rows(proc, db, 3)
        os.killpg(pgid, sig)  # the whole group, as a terminal's Ctrl-C or `kill -9 -PGID`
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(pgid, signal.SIGKILL)
            proc.wait()
    assert _group_gone(pgid), "worker processes outlived the sweep"
    before = _rows(db)
    assert 3 <= len(before) < RUNS
    if sig == signal.SIGINT:
        assert proc.returncode == 130
        assert err.strip().splitlines()[-1] == "mpades: interrupted"
        assert "Traceback" not in err
    else:
        assert proc.returncode == -signal.SIGKILL
    _resume_and_check(study, db, before)


def test_sigterm_to_the_sweep_stops_it_like_ctrl_c(tmp_path: Path) -> None:
    study = write_study(tmp_path, SLOW)
    db = tmp_path / "r.sqlite"
    proc = _start(study, db)
    try:
        _wait_for_rows(proc, db, 3)
        proc.send_signal(signal.SIGTERM)  # the parent alone, as `timeout` does
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 128 + signal.SIGTERM, err
    assert err.strip().splitlines()[-1] == "mpades: terminated"
    assert "Traceback" not in err
    assert _group_gone(proc.pid), "worker processes outlived the sweep"
    _resume_and_check(study, db, _rows(db))


def test_workers_of_a_killed_sweep_leave_quietly(tmp_path: Path) -> None:
    study = write_study(tmp_path, SLOW)
    db = tmp_path / "r.sqlite"
    proc = _start(study, db)
    try:
        _wait_for_rows(proc, db, 2)
        os.kill(proc.pid, signal.SIGKILL)  # the parent only: its workers lose their pipe
        _, err = proc.communicate(timeout=60)  # read until every worker has closed stderr
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert _group_gone(proc.pid, wait_s=30), "worker processes outlived the sweep"
    assert "Traceback" not in err and "BrokenPipeError" not in err, err


def test_a_second_sweep_on_the_same_database_is_refused(tmp_path: Path) -> None:
    study = write_study(tmp_path, SLOW)
    db = tmp_path / "r.sqlite"
    first = _start(study, db)
    try:
        _wait_for_rows(first, db, 1)
        second = mpades("experiment", "run", str(study), "--db", str(db), "--no-progress")
        assert second.returncode == 2
        assert second.stderr.count("\n") == 1, second.stderr
        assert f"another sweep is running on this database (pid {first.pid})" in second.stderr
        first.communicate(timeout=300)
    finally:
        if first.poll() is None:
            os.killpg(first.pid, signal.SIGKILL)
            first.wait()
    assert first.returncode == 0
    assert len(_rows(db)) == RUNS
