"""Think time: measured CPU (not wall) time, declared costs, and replay of a measured run."""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import time
from contextlib import contextmanager

import pytest

from mpades.benchworld import burn_cpu
from mpades.config import parse_config
from mpades.runner import run
from mpades.think import MeasuredClock, ReplayError
from mpades.trace import read_think_records
from tests.mpades.scripted import LogWorld, ScriptAgent, run_world


class Sleeper(ScriptAgent):
    def think(self, ctx, sensation):
        time.sleep(0.05)
        ctx.act("s")


class Burner(ScriptAgent):
    def think(self, ctx, sensation):
        burn_cpu(0.05)
        ctx.act("b")


# On this kind of virtual machine the thread CPU clock now and then jumps by
# 10-25 ms inside one call (seen in quiet and loaded runs alike), so these tests
# judge the median of five cycles, which one such cycle cannot move.
SENSINGS = {t: ["A"] for t in (10, 100, 200, 300, 400)}  # 1 tick = 10 ms


def _measured_ticks(agent, cpu_scale):
    world = LogWorld(sense_at=SENSINGS)
    engine, _ = run_world(world, {"A": agent},
                          clocks={"A": MeasuredClock(world.tick_seconds, cpu_scale)})
    return engine.think_stats()["A"]


def test_sleeping_50ms_costs_about_zero_think_ticks():
    st = _measured_ticks(Sleeper(), cpu_scale=1.0)
    assert st["cycles"] == 5
    # rounding up gives at most one tick for the few microseconds of real CPU work
    assert st["p50_ticks"] <= 1


@pytest.mark.parametrize("scale", [1.0, 2.0])
def test_burning_50ms_of_cpu_costs_50ms_times_the_scale(scale):
    st = _measured_ticks(Burner(), cpu_scale=scale)
    expected = 0.05 * scale / 0.01  # ticks
    assert st["cycles"] == 5
    assert expected <= st["p50_ticks"] <= expected + 2
    assert st["cpu_s"] >= 5 * 0.05


def test_measured_actions_are_stamped_with_cpu_used_so_far():
    class TwoPhase(ScriptAgent):
        def think(self, ctx, sensation):
            ctx.act("early")
            burn_cpu(0.03)
            ctx.act("late")

    world = LogWorld(sense_at=SENSINGS, act_latency=1)
    run_world(world, {"A": TwoPhase()}, clocks={"A": MeasuredClock(0.01, 1.0)})
    acts = [(e[3], e[1]) for e in world.log if e[0] == "realize"]
    # cycle k starts when sensing k arrives (2 ticks later); actions come in order
    starts = [t + 2 for t in sorted(SENSINGS)]
    early = sorted(t - s for s, (_, t) in zip(starts, acts[0::2], strict=True))
    late = sorted(t - s for s, (_, t) in zip(starts, acts[1::2], strict=True))
    assert [a for a, _ in acts] == ["early", "late"] * 5
    assert early[2] <= 1 + 1  # at most one tick of CPU before it, then latency 1
    assert 3 + 1 <= late[2] <= 5 + 1  # 30 ms of CPU = 3 ticks, then latency 1


def _bench_config(mode_think, trace=False, seed=3):
    return parse_config({
        "domain": "bench", "end_time": 300, "seed": seed, "trace": trace,
        "world": {"period": 10},
        "agents": [{"name": "burn", "type": "burn", "count": 2, "params": {"cpu_ms": 0.5},
                    "pending": "latest", "think": mode_think}],
    })


def test_replay_reproduces_a_measured_run_exactly(tmp_path):
    measured = run(_bench_config({"mode": "measured", "cpu_scale": 20.0}, trace=True),
                   tmp_path / "m")
    # measured think times vary with the machine; replay gives them back bit for bit
    assert measured["think"]["burn-0"]["p50_ticks"] >= 10
    replay_cfg = _bench_config({"mode": "replay", "trace": str(tmp_path / "m")})
    replayed = [run(replay_cfg)["digest"] for _ in range(2)]
    assert replayed == [measured["digest"]] * 2
    records = read_think_records(tmp_path / "m" / "trace.jsonl")
    assert sum(r.total for r in records["burn-0"]) == measured["think"]["burn-0"]["total_ticks"]


def test_replay_of_a_run_whose_last_cycle_starts_too_late_to_be_applied(tmp_path):
    """Sensed at 300, each agent starts a cycle at 301 (sense latency 1) whose result is
    due at 302 (min_act 1), after the end: it is never applied, so the trace has no
    think record of it, and the replay must not need one."""
    # 0.5 ms of CPU a cycle at 1 ms ticks: every cycle ends well before the next sensing
    original = _bench_config({"mode": "measured", "cpu_scale": 1.0}, trace=True)
    original = original.model_copy(update={"end_time": 301})
    measured = run(original, tmp_path / "m")
    assert measured["think"]["burn-0"]["cycles"] == 29  # started at 11 .. 291, and applied
    assert len(read_think_records(tmp_path / "m")["burn-0"]) == 29  # 301's is not recorded
    replay = _bench_config({"mode": "replay", "trace": str(tmp_path / "m")})
    replay = replay.model_copy(update={"end_time": 301})
    assert run(replay)["digest"] == measured["digest"]


def test_replay_of_a_different_run_is_refused(tmp_path):
    run(_bench_config({"mode": "measured", "cpu_scale": 20.0}, trace=True), tmp_path / "m")
    longer = _bench_config({"mode": "replay", "trace": str(tmp_path / "m")})
    longer = longer.model_copy(update={"end_time": 600})
    with pytest.raises(ReplayError, match="replay trace has"):
        run(longer)


class TimedBurner(ScriptAgent):
    """Burns 20 ms of CPU a cycle and records each cycle's wall and CPU time."""

    def __init__(self):
        super().__init__()
        self.wall: list[float] = []
        self.cpu: list[float] = []

    def think(self, ctx, sensation):
        wall, cpu = time.perf_counter(), time.thread_time()
        burn_cpu(0.02)
        self.wall.append(time.perf_counter() - wall)
        self.cpu.append(time.thread_time() - cpu)
        ctx.act("b")


@contextmanager
def _hog_on_this_core():
    """A busy loop pinned to the core this process is pinned to, for the ``with`` block."""
    mask = os.sched_getaffinity(0)
    core = min(mask)
    hog = subprocess.Popen([sys.executable, "-c", "while True: pass"],
                           preexec_fn=lambda: os.sched_setaffinity(0, {core}))
    os.sched_setaffinity(0, {core})
    try:
        yield
        assert hog.poll() is None, "the CPU hog must still be running"
    finally:
        os.sched_setaffinity(0, mask)
        hog.kill()
        hog.wait()


def test_a_load_on_the_same_core_slows_the_wall_clock_but_not_the_think_ticks():
    # 20 ms of CPU x 10 = 20 ticks (21 when rounding up) in a 90-tick sensing gap
    quiet_agent, loaded_agent = TimedBurner(), TimedBurner()
    quiet = _measured_ticks(quiet_agent, cpu_scale=10.0)
    with _hog_on_this_core():
        loaded = _measured_ticks(loaded_agent, cpu_scale=10.0)
    assert quiet["cycles"] == loaded["cycles"] == 5
    # The hog really shares the core: a loaded cycle takes at least 1.5x its CPU time...
    wall, cpu = statistics.median(loaded_agent.wall), statistics.median(loaded_agent.cpu)
    assert wall >= 1.5 * cpu, (wall, cpu)
    # ...yet it costs the ticks of a quiet one (a wall clock would count about 40).
    assert 20 <= quiet["p50_ticks"] <= 22
    assert abs(loaded["p50_ticks"] - quiet["p50_ticks"]) <= 2


def test_a_measured_run_replays_exactly_under_load_on_the_same_core(tmp_path):
    cfg = _bench_config({"mode": "measured", "cpu_scale": 10.0}, trace=True)
    quiet = run(cfg, tmp_path / "quiet")
    replay_cfg = _bench_config({"mode": "replay", "trace": str(tmp_path / "quiet")})
    with _hog_on_this_core():
        replayed = run(replay_cfg)
    assert replayed["digest"] == quiet["digest"]
    assert replayed["think"]["burn-0"]["total_ticks"] == quiet["think"]["burn-0"]["total_ticks"]
