"""The Ray backend: every run is a Ray task on a local instance or a cluster.

Tasks are :func:`experiments.execute.execute` (JSON text in and out, as on
the local pool), so a run's digest does not depend on where it ran.  At most
``workers`` tasks are in flight (default: the cluster's CPUs), so the time
since submission approximates run time for the per-run timeout, and an
interrupt loses at most those.  A Ray instance this backend started is shut
down on close; one that was already running (``ray.init`` by the caller) is
left alone.  A local instance listens on 127.0.0.1 only and ignores
``RAY_ADDRESS`` (see :func:`mpades.hosts.ray_host.init_ray`).
"""

from __future__ import annotations

import json
import sys
import time
from collections import deque
from collections.abc import Iterable, Iterator
from typing import Any

from experiments.execute import execute, failure

POLL_S = 0.5


class RayUnavailable(RuntimeError):
    """Ray is not installed."""


def _import_ray() -> Any:
    try:
        import ray
    except ImportError:
        raise RayUnavailable(
            "the ray backend needs Ray: pip install 'mpades[ray]'"
        ) from None
    return ray


class RayPool:
    """Runs tasks as Ray tasks; use as a context manager."""

    def __init__(self, workers: int | None = None, address: str | None = None,
                 timeout_s: float | None = None) -> None:
        if workers is not None and workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.address = address
        self.timeout_s = timeout_s
        self._ray: Any = None
        self._started = False
        self._pending: dict[Any, tuple[str, float]] = {}

    def __enter__(self) -> RayPool:
        ray = self._ray = _import_ray()
        if not ray.is_initialized():
            from mpades.hosts.ray_host import init_ray

            if self.address:
                said = init_ray(self.address)
            else:
                said = init_ray(None, num_cpus=self.workers, include_dashboard=False)
            print(f"mpades: {said}", file=sys.stderr)
            self._started = True
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _in_flight_limit(self) -> int:
        if self.workers is not None:
            return self.workers
        return max(1, int(self._ray.cluster_resources().get("CPU", 1)))

    def run(self, tasks: Iterable[tuple[str, str]]) -> Iterator[dict[str, Any]]:
        """Execute ``(run_key, task_json)`` pairs; yield each result dict as it finishes."""
        ray = self._ray
        if ray is None:
            raise RuntimeError("RayPool.run needs 'with RayPool(...)'")
        # No retries: a run that kills its worker is recorded as failed, and the
        # next sweep retries failed runs anyway (as on the local pool).
        remote = ray.remote(num_cpus=1, max_retries=0)(execute)
        queue = deque(tasks)
        limit = self._in_flight_limit()
        while queue or self._pending:
            while queue and len(self._pending) < limit:
                key, task = queue.popleft()
                self._pending[remote.remote(task)] = (key, time.monotonic())
            ready, _ = ray.wait(list(self._pending), num_returns=1, timeout=POLL_S)
            for ref in ready:
                key, started = self._pending.pop(ref)
                try:
                    yield json.loads(ray.get(ref))
                except Exception as exc:  # a task Ray itself lost (worker crash, node loss)
                    yield failure(key, f"ray task failed: {type(exc).__name__}: "
                                  f"{str(exc).splitlines()[0] if str(exc) else ''}",
                                  wall_s=time.monotonic() - started)
            if self.timeout_s is not None:
                now = time.monotonic()
                for ref, (key, started) in list(self._pending.items()):
                    if now - started > self.timeout_s:
                        ray.cancel(ref, force=True)
                        del self._pending[ref]
                        yield failure(key, f"timed out: still running after {self.timeout_s:g} s "
                                      "(the study's timeout_s)", wall_s=now - started)

    def close(self) -> None:
        """Cancel tasks still in flight; shut Ray down if this pool started it."""
        ray = self._ray
        if ray is None:
            return
        for ref in list(self._pending):
            try:
                ray.cancel(ref, force=True)
            except Exception:  # already finished or gone: nothing left to stop
                pass
        self._pending.clear()
        if self._started:
            ray.shutdown()
            self._started = False
        self._ray = None
