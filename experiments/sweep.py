"""Running a study's sweep: skip what is done, run the rest, record each as it finishes.

The parent process alone writes the database, one transaction per finished
run, so a sweep stopped at any moment keeps every run it had recorded; the
same command run again picks up the runs that are missing (and, unless told
otherwise, retries the failed ones).
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
    TimeRemainingColumn,
)

from experiments.execute import DONE, make_task
from experiments.metrics import source_of
from experiments.plan import Plan
from experiments.pool import LocalPool
from experiments.store import ResultStore, SweepLock
from experiments.study import figure_sources

Backend = Literal["local", "ray"]


class MetricNamesError(ValueError):
    """The first finished run lacks a metric the study reads: a misspelt name, most likely.

    The sweep stops at once (the run is recorded as failed); ``str()`` names
    the study metric, its source and what the world reports.
    """


@dataclass
class SweepOutcome:
    """What a sweep did: runs planned, skipped (already recorded), done and failed now."""

    planned: int
    skipped: int
    done: int
    failed: int
    db: str

    def to_json(self) -> dict[str, Any]:
        """The outcome as JSON data."""
        return {"planned": self.planned, "skipped": self.skipped, "done": self.done,
                "failed": self.failed, "db": self.db}


def default_workers() -> int:
    """Local workers by default: one per CPU this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


def _progress(console: Console, enabled: bool) -> Progress:
    return Progress(
        TextColumn("[bold]{task.description}"), BarColumn(), MofNCompleteColumn(),
        TextColumn("{task.fields[failed]} failed"), TimeElapsedColumn(),
        TextColumn("ETA"), TimeRemainingColumn(), console=console, disable=not enabled,
    )


def run_sweep(
    plan: Plan,
    db: str | Path,
    *,
    backend: Backend = "local",
    workers: int | None = None,
    ray_address: str | None = None,
    timeout_s: float | None = None,
    retry_failed: bool = True,
    progress: bool = True,
    console: Console | None = None,
) -> SweepOutcome:
    """Execute the runs of ``plan`` not yet recorded in ``db``; record each as it finishes.

    ``timeout_s`` (default: the study's) bounds one run's wall-clock time.
    Raises :class:`~experiments.store.StoreError` for an unusable database
    or one another sweep is running on,
    :class:`~experiments.ray_backend.RayUnavailable` if Ray is asked for but
    missing; ``KeyboardInterrupt`` stops the workers and propagates, with
    every finished run already recorded.
    """
    study = plan.study
    # Every run must report what the study's metrics and figures read.
    sources = sorted({source_of(n, m) for n, m in study.metrics.items()}
                     | set(figure_sources(study)))
    timeout = timeout_s if timeout_s is not None else study.timeout_s
    console = console or Console(stderr=True)
    readers = {source_of(n, m): f"metrics.{n}" for n, m in study.metrics.items()}
    readers.update({f.metric: f"figures.{f.id}" for f in study.figures
                    if f.metric not in readers})
    with SweepLock(db), ResultStore(db) as store:
        recorded = store.statuses()
        skip = {DONE} if retry_failed else {DONE, "failed"}
        todo = [r for r in plan.runs if recorded.get(r.run_key) not in skip]
        by_key = {r.run_key: r for r in todo}
        outcome = SweepOutcome(len(plan.runs), len(plan.runs) - len(todo), 0, 0, str(db))
        if not todo:
            return outcome
        tasks = [(r.run_key, make_task(r.run_key, r.config, sources)) for r in todo]
        pool: Any
        if backend == "ray":
            from experiments.ray_backend import RayPool

            pool = RayPool(workers, ray_address, timeout)
        else:
            pool = LocalPool(min(workers or default_workers(), len(todo)), timeout)
        with _progress(console, progress) as bar, pool:
            task_id = bar.add_task(study.name, total=len(todo), failed=0)
            checked = False  # metric names, against the first run that reported metrics
            for result in pool.run(tasks):
                planned = by_key[result["run_key"]]
                store.record(study.name, planned.condition, planned.seed, planned.config, result)
                if not checked and result.get("metrics") is not None:
                    checked = True
                    missing = result.get("missing_metrics") or []
                    if missing:
                        have = ", ".join(sorted(result["metrics"])) or "nothing"
                        raise MetricNamesError(
                            f"study {study.name}: {readers.get(missing[0], 'the study')} reads "
                            f"{missing[0]!r}, which the first finished run does not report "
                            f"(it reports: {have}); sweep stopped after 1 of {len(todo)} runs")
                if result["status"] == DONE:
                    outcome.done += 1
                else:
                    outcome.failed += 1
                bar.update(task_id, advance=1, failed=outcome.failed)
    return outcome
