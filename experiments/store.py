"""The results store: one SQLite file, one row per run, written as each run finishes.

The database runs in WAL mode with ``synchronous = FULL``, and every finished
run is one transaction, so a sweep killed at any point (Ctrl-C, ``kill -9``)
keeps every run it had recorded and nothing half-written.  ``run_key`` is the
primary key: running a sweep again never duplicates a row.  A ``done`` row is
never overwritten; a ``failed`` row is replaced when the run is retried
(``attempts`` counts the tries).

Table ``runs``: ``run_key``, ``study``, ``condition``, ``seed``, ``status``
(``done`` | ``failed``), ``digest``, ``metrics`` (JSON), ``wall_s``,
``version`` (mpades), ``config`` (the run config, JSON), ``summary`` (the
run summary without metrics, JSON), ``error`` (one line), ``traceback``,
``host``, ``attempts``, ``finished_at`` (UTC, ISO 8601).

A damaged file -- a garbage page, a column that is not JSON, a database
emptied to 0 bytes -- is a :class:`StoreError` naming the file, never a
traceback and never a silent fresh start.  A sweep holds :class:`SweepLock`
on the database, so a second sweep on the same file is refused while the
first runs (reports may read at any time).
"""

from __future__ import annotations

import fcntl
import json
import os
import sqlite3
from collections.abc import Iterable
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from mpades.canonical import encode

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS runs (
    run_key     TEXT PRIMARY KEY,
    study       TEXT NOT NULL,
    condition   TEXT NOT NULL,
    seed        INTEGER NOT NULL,
    status      TEXT NOT NULL CHECK (status IN ('done', 'failed')),
    digest      TEXT,
    metrics     TEXT,
    wall_s      REAL,
    version     TEXT NOT NULL,
    config      TEXT NOT NULL,
    summary     TEXT,
    error       TEXT,
    traceback   TEXT,
    host        TEXT,
    attempts    INTEGER NOT NULL DEFAULT 1,
    finished_at TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS runs_by_condition ON runs (study, condition, seed);
"""

_COLUMNS = ("run_key", "study", "condition", "seed", "status", "digest", "metrics", "wall_s",
            "version", "config", "summary", "error", "traceback", "host", "finished_at")

_UPSERT = f"""
INSERT INTO runs ({", ".join(_COLUMNS)}) VALUES ({", ".join("?" for _ in _COLUMNS)})
ON CONFLICT (run_key) DO UPDATE SET
    {", ".join(f"{c} = excluded.{c}" for c in _COLUMNS if c != "run_key")},
    attempts = runs.attempts + 1
WHERE runs.status != 'done'
"""


class StoreError(RuntimeError):
    """The database cannot be used; ``str()`` is one line naming the file."""


class ResultStore:
    """A results database; use as a context manager or call :meth:`close`."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        if self.path.is_file() and self.path.stat().st_size == 0:
            raise StoreError(f"{self.path}: the file is empty (0 bytes), not a results database; "
                             "remove it to start the study afresh")
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.conn = sqlite3.connect(self.path, timeout=30.0)
            damage = self.conn.execute("PRAGMA quick_check").fetchone()[0]
            if damage != "ok":
                detail = " ".join(damage.replace("*** in database main ***", "").split())
                raise sqlite3.DatabaseError(f"damaged ({detail[:200]})")
            version = self.conn.execute("PRAGMA user_version").fetchone()[0]
            if version not in (0, SCHEMA_VERSION):
                raise StoreError(f"{self.path}: results schema version {version} is not "
                                 f"{SCHEMA_VERSION} (made by another mpades version)")
            self.conn.execute("PRAGMA journal_mode = WAL")
            self.conn.execute("PRAGMA synchronous = FULL")
            with self.conn:
                self.conn.executescript(_SCHEMA)
                self.conn.execute(f"PRAGMA user_version = {SCHEMA_VERSION}")
        except sqlite3.DatabaseError as exc:
            raise StoreError(f"{self.path}: not a usable results database: {exc}") from None
        except OSError as exc:
            raise StoreError(f"{self.path}: cannot open: {exc.strerror}") from None
        self.conn.row_factory = sqlite3.Row

    def __enter__(self) -> ResultStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Close the connection (everything recorded is already committed)."""
        self.conn.close()

    def _damaged(self, exc: sqlite3.Error) -> StoreError:
        return StoreError(f"{self.path}: not a usable results database: {exc}")

    def statuses(self) -> dict[str, str]:
        """``run_key -> status`` of every recorded run."""
        try:
            return dict(self.conn.execute("SELECT run_key, status FROM runs").fetchall())
        except sqlite3.Error as exc:
            raise self._damaged(exc) from None

    def record(self, study: str, condition: str, seed: int, config: dict[str, Any],
               result: dict[str, Any]) -> None:
        """Write one finished run in its own transaction (a ``done`` row is kept as is)."""
        row = {
            "run_key": result["run_key"], "study": study, "condition": condition, "seed": seed,
            "status": result["status"], "digest": result.get("digest"),
            "metrics": None if result.get("metrics") is None else encode(result["metrics"]),
            "wall_s": result.get("wall_s"), "version": result.get("version") or "unknown",
            "config": encode(config),
            "summary": None if result.get("summary") is None else encode(result["summary"]),
            "error": result.get("error"), "traceback": result.get("traceback"),
            "host": result.get("host"),
            "finished_at": datetime.now(UTC).isoformat(timespec="milliseconds"),
        }
        try:
            with self.conn:
                self.conn.execute(_UPSERT, [row[c] for c in _COLUMNS])
        except sqlite3.Error as exc:
            raise self._damaged(exc) from None

    def rows(self, run_keys: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Recorded runs as dicts (JSON columns decoded), optionally only ``run_keys``."""
        wanted = None if run_keys is None else set(run_keys)
        out = []
        try:
            cur = self.conn.execute("SELECT * FROM runs ORDER BY study, condition, seed, run_key")
            for row in cur:
                if wanted is not None and row["run_key"] not in wanted:
                    continue
                item = dict(row)
                for col in ("metrics", "config", "summary"):
                    if item[col] is not None:
                        item[col] = _json_column(self.path, item, col)
                out.append(item)
        except sqlite3.Error as exc:
            raise self._damaged(exc) from None
        return out


def _json_column(path: Path, row: dict[str, Any], col: str) -> Any:
    try:
        return json.loads(row[col])
    except (TypeError, ValueError, RecursionError):  # not text, not JSON, or absurdly deep
        raise StoreError(f"{path}: run {row['run_key']!r}: column {col!r} is not JSON data "
                         "(the database was changed outside mpades)") from None


class SweepLock:
    """An exclusive lock on a results database for the length of one sweep.

    It is an ``flock`` on ``<db>.lock`` (released by the kernel if the sweep
    dies, so it never goes stale); a second sweep on the same database gets a
    :class:`StoreError` naming the process that holds it.
    """

    def __init__(self, db: str | Path) -> None:
        self.path = Path(f"{db}.lock")
        self.fd: int | None = None

    def __enter__(self) -> SweepLock:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.read(fd, 64).decode("ascii", "replace").strip() or "another process"
            os.close(fd)
            raise StoreError(f"{self.path.with_suffix('')}: another sweep is running on this "
                             f"database (pid {holder}); wait for it, or use another --db"
                             ) from None
        os.ftruncate(fd, 0)
        os.write(fd, str(os.getpid()).encode())
        self.fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        if self.fd is not None:
            os.close(self.fd)  # closing releases the lock
            self.fd = None


def open_existing(path: str | Path) -> ResultStore:
    """Open a database that must already exist (for reports); raises :class:`StoreError`."""
    if not Path(path).is_file():
        raise StoreError(f"{path}: no such results database (run the sweep first)")
    return ResultStore(path)
