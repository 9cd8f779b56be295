"""Real-time pacing: ``realtime = F`` keeps simulated time behind the wall clock times F.

Only lower bounds on wall time are asserted: a loaded machine can make a run
slower, never faster, so these cannot fail from load.
"""

from __future__ import annotations

import json
import time

import pytest

from mpades.benchworld import BenchWorld, EchoAgent
from mpades.cli import main
from mpades.config import ConfigError, parse_config
from mpades.engine import AgentEntry, Engine
from mpades.runner import run
from mpades.think import DeclaredClock


def bench(end_time: int, realtime: float | None) -> dict:
    data = {"domain": "bench", "end_time": end_time, "world": {"period": 10},
            "think": {"mode": "declared", "ticks": 2},
            "agents": [{"name": "a", "type": "echo", "count": 4}]}
    if realtime is not None:
        data["realtime"] = realtime
    return run(parse_config(data))


def test_realtime_one_takes_at_least_the_simulated_time_and_changes_no_event():
    # 500 ticks of 1 ms: at realtime 1.0 the last tick (500) waits for 0.5 s of wall time.
    t0 = time.perf_counter()
    paced = bench(500, 1.0)
    elapsed = time.perf_counter() - t0
    assert paced["sim_time"] == 500
    assert paced["wall_s"] >= 0.5 and elapsed >= 0.5
    unpaced = bench(500, None)
    assert unpaced["wall_s"] < paced["wall_s"]
    assert paced["digest"] == unpaced["digest"] == bench(500, 0)["digest"]
    assert paced["events"] == unpaced["events"] and paced["metrics"] == unpaced["metrics"]


def test_the_factor_scales_the_pace():
    # 200 ticks of 1 ms at 0.5: simulated time at half the wall clock's pace, >= 0.4 s.
    assert bench(200, 0.5)["wall_s"] >= 0.4


def test_pacing_in_the_engine_waits_per_tick_from_the_start():
    """An engine built directly: each tick is reached no sooner than its wall time."""
    reached: list[tuple[int, float]] = []

    class Watched(BenchWorld):
        tick_seconds = 0.01

        def advance(self, to_time: int) -> None:
            reached.append((to_time, time.perf_counter()))
            super().advance(to_time)

    agents = [AgentEntry("a", EchoAgent(), DeclaredClock(2))]
    engine = Engine(Watched(period=10), agents, end_time=50, realtime=1.0)
    engine.run()
    start = engine._wall_start
    assert [t for t, _ in reached][-1] == 50
    for t, wall in reached:  # tick t (10 ms each) no sooner than t * 10 ms after the start
        assert wall - start >= t * 0.01


def test_an_unpaced_config_dumps_as_before_so_headers_and_run_keys_do_not_change():
    unpaced = parse_config({"domain": "bench", "end_time": 5})
    assert "realtime" not in unpaced.model_dump(mode="json")
    paced = parse_config({"domain": "bench", "end_time": 5, "realtime": 2.0})
    assert paced.model_dump(mode="json")["realtime"] == 2.0


@pytest.mark.parametrize("bad", [-1.0, "fast", float("inf")])
def test_a_bad_factor_is_one_line_naming_the_field(bad):
    with pytest.raises(ConfigError) as err:
        parse_config({"domain": "bench", "end_time": 5, "realtime": bad})
    assert str(err.value).startswith("config error: <config>: realtime: ")
    assert "\n" not in str(err.value)


def test_the_engine_refuses_an_impossible_factor():
    with pytest.raises(ValueError, match="realtime must be a finite factor >= 0"):
        Engine(BenchWorld(), [], end_time=5, realtime=-2.0)


def test_run_realtime_on_the_command_line_is_recorded_in_the_trace_header(tmp_path):
    cfg = tmp_path / "run.toml"
    cfg.write_text('domain = "bench"\nend_time = 200\ntrace = true\n[world]\nperiod = 10\n'
                   '[[agents]]\nname = "a"\ntype = "echo"\nthink = { mode = "declared", ticks = 2 }\n')
    assert main(["run", str(cfg), "--out", str(tmp_path / "paced"), "--realtime", "1"]) == 0
    assert main(["run", str(cfg), "--out", str(tmp_path / "fast")]) == 0
    paced, fast = (json.loads((tmp_path / o / "summary.json").read_text())
                   for o in ("paced", "fast"))
    assert paced["wall_s"] >= 0.2 and paced["digest"] == fast["digest"]
    header = json.loads((tmp_path / "paced" / "trace.jsonl").read_text().splitlines()[0])
    assert header["config"]["realtime"] == 1.0
    header = json.loads((tmp_path / "fast" / "trace.jsonl").read_text().splitlines()[0])
    assert "realtime" not in header["config"]
