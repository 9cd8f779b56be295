"""A pool worker that takes three seconds to start, as one may on a loaded machine."""

from __future__ import annotations

import time
from multiprocessing.connection import Connection

from experiments import pool

START_S = 3.0


def slow_worker_main(conn: Connection) -> None:
    time.sleep(START_S)
    pool._worker_main(conn)
