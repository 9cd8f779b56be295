"""`examples/predator_prey.toml` with measured think time: a replay repeats it exactly, also
on a loaded machine."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

from mpades.config import parse_config
from mpades.runner import run

ROOT = Path(__file__).resolve().parents[3]
EXAMPLE = tomllib.loads((ROOT / "examples" / "predator_prey.toml").read_text())


def with_think(think: dict) -> object:
    return parse_config({**EXAMPLE, "think": think, "trace": True}, "predator_prey.toml")


def test_a_measured_run_replays_to_the_same_digest_under_cpu_load(tmp_path):
    # Measured think time depends on the machine (two measured runs need not agree: the
    # coach's first MDP solve alone costs tens of milliseconds of CPU); the trace records
    # each cycle's ticks, and replaying them must give the run back bit for bit.
    measured = run(with_think({"mode": "measured"}), tmp_path / "measured")
    assert measured["think"]["coach"]["cpu_s"] > 0
    assert measured["think"]["coach"]["max_ticks"] > 1  # think time really moved the run
    burners = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    try:
        replayed = run(with_think({"mode": "replay", "trace": str(tmp_path / "measured")}),
                       tmp_path / "replayed")
        assert all(b.poll() is None for b in burners), "the CPU burners must still be running"
    finally:
        for b in burners:
            b.kill()
            b.wait()
    assert replayed["digest"] == measured["digest"]
    assert replayed["metrics"] == measured["metrics"]
    m = measured["metrics"]
    assert measured["stopped_by"] == "world" and m["episodes"] == 300
    assert m["advice_accepted"] > 0  # (a slow coach cycle may see some advice refused)
    # The coached predator ends far below the random policy's ~129 expected steps
    # (measured runs on this machine: 9.9-17.9; declared think time gives less).
    assert m["steps_final"] < 40
