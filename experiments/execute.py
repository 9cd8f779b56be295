"""Executing one run: what a worker process (or a Ray task) does.

A task and its result cross the process boundary as JSON text, never as
pickled objects, so the same function serves the local pool and Ray and a
result is exactly what the store records.  The function never raises: a
run that fails becomes a ``failed`` result carrying its traceback.
"""

from __future__ import annotations

import json
import socket
import time
import traceback
from typing import Any

import mpades
from experiments.metrics import missing_sources
from mpades.canonical import encode
from mpades.config import parse_config
from mpades.runner import run

DONE = "done"
FAILED = "failed"


def make_task(run_key: str, config: dict[str, Any], sources: list[str]) -> str:
    """The JSON text of a task: run ``config`` and check ``sources`` are in its metrics."""
    return encode({"run_key": run_key, "config": config, "sources": sources})


def failure(run_key: str, error: str, tb: str | None = None, wall_s: float | None = None
            ) -> dict[str, Any]:
    """A ``failed`` result for a run that produced none of its own (e.g. a dead worker)."""
    return {
        "run_key": run_key, "status": FAILED, "error": error, "traceback": tb,
        "digest": None, "metrics": None, "summary": None, "wall_s": wall_s,
        "version": mpades.__version__, "host": socket.gethostname(),
    }


def _first_line(exc: BaseException) -> str:
    text = f"{type(exc).__name__}: {exc}"
    return text.splitlines()[0] if text else type(exc).__name__


def execute(task_json: str) -> str:
    """Run the task in ``task_json``; return the result as JSON text (never raises)."""
    task = json.loads(task_json)
    key = task["run_key"]
    start = time.perf_counter()
    try:
        config = parse_config(task["config"], f"run {key}")
        summary = run(config, out_dir=None, source=f"run {key}")
    except (Exception, SystemExit) as exc:  # a failing run must never stop the sweep
        result = failure(key, _first_line(exc), traceback.format_exc(),
                         time.perf_counter() - start)
        return encode(result)
    wall_s = time.perf_counter() - start
    metrics = summary.pop("metrics", {})
    reported = {a: m for a, m in (summary.get("agent_metrics") or {}).items() if m}
    if reported and "agents" not in metrics:  # a study reads agents.<agent>.<name>
        metrics["agents"] = reported
    result = {
        "run_key": key, "status": DONE, "error": None, "traceback": None,
        "digest": summary.get("digest"), "metrics": metrics, "summary": summary,
        "wall_s": wall_s, "version": mpades.__version__, "host": socket.gethostname(),
    }
    missing = missing_sources(metrics, task.get("sources", []))
    if missing:
        have = ", ".join(sorted(metrics)) or "nothing"
        result.update(status=FAILED, missing_metrics=missing, error=(
            f"metric {missing[0]!r} is not in the run's metrics (the world reports: {have})"))
    return encode(result)
