"""A half of base vs base over UDP in synch mode (the right team as 11 clients in one
process) beside the same half in-process: cycles per second and CPU per cycle of both
processes.  Run with ``make bench``."""

from __future__ import annotations

import resource
import time
from pathlib import Path

from domains.soccer.cli import match_config
from mpades.config import parse_config
from mpades.runner import run
from tests.domains.soccer.net.helpers import SHORT, client_process, play_served

HALF = {**SHORT, "half_time": 300}


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def _udp_half(out: Path) -> dict:
    cpu0, child0, wall0 = time.process_time(), _children_cpu(), time.perf_counter()
    summary, (proc,) = play_served(out, left="base", half_time=300,
                                   clients=lambda gw: [client_process(gw.ports[0])])
    wall = time.perf_counter() - wall0
    steps = summary["metrics"]["steps"]
    return {"steps": steps, "wall_s": wall, "steps_per_s": steps / wall,
            "server_cpu_ms_per_step": 1000 * (time.process_time() - cpu0) / steps,
            "client_cpu_ms_per_step": 1000 * (_children_cpu() - child0) / steps}


def _inprocess_half(out: Path) -> dict:
    config = match_config("base", "base", world={**HALF, "log_dir": str(out)})
    cpu0, wall0 = time.process_time(), time.perf_counter()
    summary = run(parse_config(config, "bench"), out)
    wall = time.perf_counter() - wall0
    steps = summary["metrics"]["steps"]
    return {"steps": steps, "wall_s": wall, "steps_per_s": steps / wall,
            "cpu_ms_per_step": 1000 * (time.process_time() - cpu0) / steps}


def test_udp_synch_half_beside_the_same_half_in_process(benchmark, tmp_path: Path) -> None:
    def both() -> dict:
        return {"udp": _udp_half(tmp_path / "udp"), "inprocess": _inprocess_half(tmp_path / "in")}

    result = benchmark.pedantic(both, rounds=1, iterations=1)
    udp, local = result["udp"], result["inprocess"]
    result["cpu_ratio"] = ((udp["server_cpu_ms_per_step"] + udp["client_cpu_ms_per_step"])
                           / local["cpu_ms_per_step"])
    benchmark.extra_info.update(result)
    print(result)
    assert udp["steps"] >= 3000 and local["steps"] >= 3000
