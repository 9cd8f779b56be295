"""The SQLite results store: WAL, one row per run key, done rows kept, errors."""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from experiments.execute import failure
from experiments.store import ResultStore, StoreError, open_existing

CONFIG = {"domain": "bench", "seed": 1}


def _done(key: str, digest: str = "d1") -> dict:
    return {"run_key": key, "status": "done", "digest": digest, "metrics": {"realized": 3},
            "summary": {"events": 9}, "wall_s": 0.5, "version": "0.1.0", "host": "h",
            "error": None, "traceback": None}


def test_rows_round_trip_with_json_columns(tmp_path: Path) -> None:
    db = tmp_path / "sub" / "r.sqlite"
    with ResultStore(db) as store:
        store.record("s", "c=a", 1, CONFIG, _done("k1"))
        store.record("s", "c=b", 2, CONFIG, failure("k2", "RuntimeError: boom", "Traceback..."))
        assert store.statuses() == {"k1": "done", "k2": "failed"}
        rows = {r["run_key"]: r for r in store.rows()}
    assert rows["k1"]["metrics"] == {"realized": 3} and rows["k1"]["config"] == CONFIG
    assert rows["k1"]["summary"] == {"events": 9} and rows["k1"]["digest"] == "d1"
    assert (rows["k1"]["condition"], rows["k1"]["seed"], rows["k1"]["wall_s"]) == ("c=a", 1, 0.5)
    assert rows["k2"]["status"] == "failed" and rows["k2"]["metrics"] is None
    assert rows["k2"]["error"] == "RuntimeError: boom" and rows["k2"]["traceback"] == "Traceback..."
    with open_existing(db) as store:
        assert [r["run_key"] for r in store.rows(["k2"])] == ["k2"]


def test_the_database_is_in_wal_mode_with_the_documented_columns(tmp_path: Path) -> None:
    db = tmp_path / "r.sqlite"
    ResultStore(db).close()
    conn = sqlite3.connect(db)
    assert conn.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
    cols = {row[1] for row in conn.execute("PRAGMA table_info(runs)")}
    assert cols >= {"run_key", "condition", "seed", "status", "digest", "metrics", "wall_s",
                    "version", "config", "traceback"}
    conn.close()


def test_one_row_per_key_failed_rows_are_replaced_done_rows_kept(tmp_path: Path) -> None:
    with ResultStore(tmp_path / "r.sqlite") as store:
        store.record("s", "c", 1, CONFIG, failure("k", "boom"))
        store.record("s", "c", 1, CONFIG, _done("k", "first"))
        store.record("s", "c", 1, CONFIG, _done("k", "second"))
        store.record("s", "c", 1, CONFIG, failure("k", "late failure"))
        rows = store.rows()
    assert len(rows) == 1
    assert (rows[0]["status"], rows[0]["digest"], rows[0]["attempts"]) == ("done", "first", 2)


def test_unusable_files_are_one_line_errors(tmp_path: Path) -> None:
    junk = tmp_path / "junk.sqlite"
    junk.write_bytes(b"this is not a database at all" * 100)
    with pytest.raises(StoreError, match="not a usable results database"):
        ResultStore(junk)
    with pytest.raises(StoreError, match="no such results database"):
        open_existing(tmp_path / "missing.sqlite")
    other = tmp_path / "other.sqlite"
    conn = sqlite3.connect(other)
    conn.execute("PRAGMA user_version = 99")
    conn.close()
    with pytest.raises(StoreError, match="schema version 99"):
        ResultStore(other)


def _filled(tmp_path: Path, n: int = 200) -> Path:
    db = tmp_path / "r.sqlite"
    with ResultStore(db) as store:
        for i in range(n):
            store.record("s", "c", i, {"x": "y" * 200}, _done(f"k{i}"))
    conn = sqlite3.connect(db)
    conn.execute("PRAGMA wal_checkpoint(TRUNCATE)")
    conn.close()
    return db


def test_a_garbage_page_is_a_one_line_error_in_run_and_report(tmp_path: Path) -> None:
    from .helpers import mpades

    db = _filled(tmp_path)
    data = bytearray(db.read_bytes())
    page = 4096
    assert len(data) > 4 * page
    data[2 * page:3 * page] = bytes(range(256)) * (page // 256)
    db.write_bytes(bytes(data))
    with pytest.raises(StoreError, match="not a usable results database"):
        ResultStore(db)
    for action in ("run", "report"):
        proc = mpades("experiment", action, "bench_example", "--quick", "--db", str(db),
                      "--no-progress" if action == "run" else "--json")
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.count("\n") == 1 and "not a usable results database" in proc.stderr


@pytest.mark.parametrize("column, value", [("metrics", "{not json"), ("summary", "[" * 5000),
                                           ("config", "1" * 5000)])
def test_a_column_that_is_not_json_is_a_one_line_error(tmp_path: Path, column, value) -> None:
    db = _filled(tmp_path, 3)
    conn = sqlite3.connect(db)
    with conn:
        conn.execute(f"UPDATE runs SET {column} = ? WHERE run_key = 'k1'", (value,))
    conn.close()
    with ResultStore(db) as store, pytest.raises(StoreError, match=f"run 'k1': column '{column}'"):
        store.rows()


def test_an_emptied_database_is_refused_not_silently_restarted(tmp_path: Path) -> None:
    db = _filled(tmp_path, 3)
    db.write_bytes(b"")
    for suffix in ("-wal", "-shm"):
        Path(f"{db}{suffix}").unlink(missing_ok=True)
    with pytest.raises(StoreError, match=r"empty \(0 bytes\)"):
        ResultStore(db)
    assert db.stat().st_size == 0  # left as found
