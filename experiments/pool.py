"""The local backend: a pool of worker processes (``spawn`` start method).

Each worker is a fresh interpreter that takes one task at a time over its own
pipe (JSON text both ways) and runs it with :func:`experiments.execute.execute`.
The parent watches every worker's pipe and process sentinel, so it knows
exactly which run a worker was on when it died (a crash, ``os._exit``, the
OOM killer) or overran the per-run timeout: that run is reported ``failed``
with the reason, a fresh worker takes its place, and the sweep goes on.

Workers ignore SIGINT; on Ctrl-C the parent stops them itself (see
:meth:`LocalPool.close`), so an interrupt loses only the runs in flight.
"""

from __future__ import annotations

import json
import multiprocessing as mp
import signal
import time
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Any

from experiments.execute import execute, failure

START_METHOD = "spawn"  # a clean interpreter per worker: no state inherited from the parent
READY = b"\x00ready"  # a worker's first message; a result is JSON, so never equal to it
STARTUP_S = 120.0  # how long a new worker may take to start, on top of a run's timeout


class PoolError(RuntimeError):
    """Worker processes cannot be started; ``str()`` says why in one line."""


def _worker_main(conn: Connection) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides when workers stop
    try:
        conn.send_bytes(READY)
        while True:
            msg = conn.recv_bytes()
            if not msg:  # the stop message
                return
            conn.send_bytes(execute(msg.decode("utf-8")).encode("utf-8"))
    except (EOFError, OSError):  # the parent is gone (killed, or closed our pipe): leave quietly
        return


@dataclass
class _Worker:
    process: BaseProcess
    conn: Connection
    key: str | None = None
    started: float = 0.0
    ready: bool = False


class LocalPool:
    """Runs tasks on ``workers`` local processes; use as a context manager."""

    def __init__(self, workers: int, timeout_s: float | None = None) -> None:
        if workers < 1:
            raise ValueError(f"workers must be >= 1, got {workers}")
        self.workers = workers
        self.timeout_s = timeout_s
        self._ctx = mp.get_context(START_METHOD)
        self._pool: list[_Worker] = []

    def __enter__(self) -> LocalPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _start_worker(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        # Not a daemon: a run may start processes of its own (subprocess agent
        # hosts), which daemonic processes may not.  close() stops workers, and
        # a worker whose parent vanished sees EOF on its pipe and exits.
        proc = self._ctx.Process(target=_worker_main, args=(child,), daemon=False,
                                 name="mpades-experiment-worker")
        proc.start()
        child.close()
        worker = _Worker(proc, parent)
        self._pool.append(worker)
        return worker

    def _retire(self, worker: _Worker, kill: bool) -> None:
        if kill and worker.process.is_alive():
            worker.process.kill()
        worker.process.join(timeout=5)
        worker.conn.close()
        self._pool.remove(worker)

    def run(self, tasks: Iterable[tuple[str, str]]) -> Iterator[dict[str, Any]]:
        """Execute ``(run_key, task_json)`` pairs; yield each result dict as it finishes.

        Raises :class:`PoolError` if worker processes cannot start at all.
        """
        queue = deque(tasks)
        while len(self._pool) < min(self.workers, len(queue)):
            self._start_worker()
        while True:
            for worker in list(self._pool):
                if worker.key is None and queue:
                    key, task = queue.popleft()
                    try:
                        worker.conn.send_bytes(task.encode("utf-8"))
                    except OSError:  # it died while idle: replace it, keep the task
                        queue.appendleft((key, task))
                        self._check_started(worker)
                        self._retire(worker, kill=True)
                        self._start_worker()
                        continue
                    worker.key, worker.started = key, time.monotonic()
            busy = [w for w in self._pool if w.key is not None]
            if not busy:
                return
            wait([w.conn for w in busy] + [w.process.sentinel for w in busy],
                 timeout=self._wait_timeout(busy))
            for worker in busy:
                key = worker.key
                assert key is not None
                result = self._receive(worker)
                if result is not None:
                    worker.key = None
                    yield result
                    continue
                elapsed = time.monotonic() - worker.started
                if not worker.process.is_alive():
                    self._check_started(worker)
                    code = worker.process.exitcode
                    self._retire(worker, kill=True)
                    yield failure(key, f"worker process died (exit code {code}) during the run",
                                  wall_s=elapsed)
                elif self.timeout_s is not None and elapsed > self._limit(worker):
                    self._retire(worker, kill=True)
                    if worker.ready:
                        error = (f"timed out: still running after {self.timeout_s:g} s "
                                 "(the study's timeout_s)")
                    else:
                        error = f"timed out: the worker process did not start in {elapsed:.0f} s"
                    yield failure(key, error, wall_s=elapsed)
                else:
                    continue
                if queue and len(self._pool) < self.workers:
                    self._start_worker()

    def _receive(self, worker: _Worker) -> dict[str, Any] | None:
        """The worker's result if one has arrived (handling its start-up message)."""
        while worker.conn.poll():
            try:
                data = worker.conn.recv_bytes()
            except (EOFError, OSError):
                return None
            if data == READY:
                worker.ready = True
                worker.started = time.monotonic()  # the timeout counts from here
                continue
            return json.loads(data)
        return None

    def _check_started(self, worker: _Worker) -> None:
        """Raise :class:`PoolError` if ``worker`` died before it was ever ready."""
        if worker.ready:
            return
        worker.process.join(timeout=5)
        code = worker.process.exitcode
        self.close()
        raise PoolError(
            f"a worker process exited (code {code}) before it could start; the parent's main "
            "module must be importable by a spawned interpreter (run sweeps from a file, "
            "the mpades command or a notebook, not from `python -` on standard input)"
        )

    def _limit(self, worker: _Worker) -> float:
        """How long ``worker``'s run may take: ``timeout_s`` once the worker is ready;
        before that (it is still starting, a loaded machine may take seconds to
        import) also the start-up allowance."""
        assert self.timeout_s is not None
        return self.timeout_s + (0.0 if worker.ready else STARTUP_S)

    def _wait_timeout(self, busy: list[_Worker]) -> float | None:
        if self.timeout_s is None:
            return None
        now = time.monotonic()
        return max(0.0, min(w.started + self._limit(w) - now for w in busy)) + 0.01

    def close(self) -> None:
        """Stop every worker: idle ones are asked to exit, busy ones are killed."""
        for worker in list(self._pool):
            if worker.key is None:
                try:
                    worker.conn.send_bytes(b"")
                except OSError:
                    pass
        deadline = time.monotonic() + 2.0
        for worker in list(self._pool):
            if worker.key is None:
                worker.process.join(timeout=max(0.0, deadline - time.monotonic()))
            self._retire(worker, kill=True)
