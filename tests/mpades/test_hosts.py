"""Agent hosts against real processes: same digests as serial runs, faults, protocol."""

from __future__ import annotations

import os
import signal
import sys
import threading
import time
from pathlib import Path

import pytest

from mpades.config import parse_config
from mpades.hosts.protocol import FrameReader, ProtocolError, decode_body, encode_message
from mpades.runner import run
from mpades.trace import read_think_records

ROOT = Path(__file__).resolve().parents[2]
ECHO_CLIENT = [sys.executable, str(ROOT / "examples" / "protocol" / "echo_agent.py")]


def children() -> list[int]:
    """Pids of live child processes of this process (zombies excluded)."""
    me = os.getpid()
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            stat = Path(f"/proc/{entry}/stat").read_text()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if int(fields[1]) == me and fields[0] != "Z":
            out.append(int(entry))
    return out


@pytest.fixture(autouse=True)
def no_process_left_behind():
    before = set(children())
    yield
    deadline = time.monotonic() + 5
    while set(children()) - before and time.monotonic() < deadline:
        time.sleep(0.05)
    assert set(children()) - before == set()


def config(agents, kind="inprocess", workers=1, end_time=600, seed=11, **hosts):
    return parse_config({
        "domain": "bench", "end_time": end_time, "seed": seed,
        "world": {"period": 10},
        "think": {"mode": "declared", "ticks": 2},
        "hosts": {"kind": kind, "workers": workers, **hosts},
        "agents": agents,
    })


RICH = [{"name": "rich", "type": "tests.mpades.host_agents:RichAgent", "count": 5},
        {"name": "echo", "type": "echo", "count": 3, "pending": "latest"}]


@pytest.fixture(scope="module")
def serial_digest():
    return run(config(RICH))["digest"]


@pytest.mark.parametrize("workers", [1, 2, 4])
def test_subprocess_digest_equals_serial(serial_digest, workers):
    assert run(config(RICH, "subprocess", workers))["digest"] == serial_digest


def test_explicit_groupings_and_mixed_hosts_give_the_serial_digest(serial_digest):
    grouped = [dict(RICH[0], group="g-rich"), dict(RICH[1], group="g-echo")]
    assert run(config(grouped, "subprocess"))["digest"] == serial_digest
    mixed = [dict(RICH[0], host="subprocess"), dict(RICH[1], host="inprocess")]
    assert run(config(mixed, workers=3))["digest"] == serial_digest


def test_a_host_the_program_gives_serves_external_agents(serial_digest):
    from mpades.config import ConfigError
    from mpades.hosts import HostOptions
    from mpades.hosts.subprocess_host import SubprocessHost

    external = [dict(RICH[0], host="external"), dict(RICH[1], host="external")]
    given = SubprocessHost(HostOptions())
    assert run(config(external), hosts={"external": given})["digest"] == serial_digest
    with pytest.raises(ConfigError, match="host 'external' needs a host given by the program"):
        run(config(external))


def test_ray_actors_give_the_serial_digest(serial_digest):
    summary = run(config(RICH, "ray", workers=2))
    assert summary["digest"] == serial_digest
    assert summary["lost"] == {}


def test_a_client_that_does_not_import_mpades_gives_the_echo_digest():
    inproc = run(config([{"name": "echo", "type": "echo", "count": 2}]))
    external = run(config([{"name": "echo", "count": 2, "host": "subprocess",
                            "command": ECHO_CLIENT}]))
    assert external["digest"] == inproc["digest"]
    assert external["metrics"]["realized"] == inproc["metrics"]["realized"] > 0


def test_measured_think_time_is_taken_where_the_agent_runs(tmp_path):
    agents = [{"name": "burn", "type": "burn", "count": 2, "params": {"cpu_ms": 4.0},
               "think": {"mode": "measured", "cpu_scale": 1.0}, "pending": "latest"}]
    cfg = config(agents, "subprocess", workers=2, end_time=300).model_copy(update={"trace": True})
    summary = run(cfg, tmp_path / "m")
    st = summary["think"]["burn-0"]
    assert 4 <= st["p50_ticks"] <= 6  # 4 ms of CPU at 1 ms a tick, rounded up
    assert st["cpu_s"] >= 0.004 * st["cycles"]
    # the recorded think times replay exactly, here in-process
    replay = [dict(agents[0], think={"mode": "replay", "trace": str(tmp_path / "m")})]
    assert run(config(replay, end_time=300))["digest"] == summary["digest"]
    assert len(read_think_records(tmp_path / "m")["burn-0"]) == st["cycles"]


def _faulty(fault, **params):
    return [{"name": "bad", "type": "tests.mpades.host_agents:FaultyAgent",
             "params": {"fault": fault, **params}, "host": "subprocess", "group": "bad"},
            {"name": "good", "type": "echo", "count": 2, "host": "subprocess", "group": "good"}]


def _assert_run_went_on(summary, lost_reason_part):
    assert list(summary["lost"]) == ["bad"], summary["lost"]
    assert lost_reason_part in summary["lost"]["bad"], summary["lost"]["bad"]
    assert summary["think"]["good-0"]["cycles"] == 59  # every sensing of the run
    assert summary["think"]["bad"]["lost"] == summary["lost"]["bad"]


def test_agent_exception_loses_the_agent_only():
    summary = run(config(_faulty("crash"), workers=1))
    _assert_run_went_on(summary, "crashed: RuntimeError: faulty agent crashed")


def test_kill_minus_9_mid_think_loses_the_agent(tmp_path):
    pid_file = tmp_path / "pid"

    def killer():
        deadline = time.monotonic() + 30
        while not pid_file.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        time.sleep(0.05)
        os.kill(int(pid_file.read_text()), signal.SIGKILL)

    thread = threading.Thread(target=killer)
    thread.start()
    summary = run(config(_faulty("sleep", pid_file=str(pid_file))))
    thread.join()
    _assert_run_went_on(summary, "exited with code -9")


def test_think_past_the_wall_clock_budget_loses_the_agent():
    t0 = time.monotonic()
    summary = run(config(_faulty("sleep"), think_budget_s=0.5))
    assert time.monotonic() - t0 < 20  # the engine did not wait out the 60 s sleep
    _assert_run_went_on(summary, "hung: bad gave no result within 0.5 s")


def test_action_that_is_not_json_loses_the_agent():
    summary = run(config(_faulty("garbage")))
    _assert_run_went_on(summary, "bad action: ctx.act(): object is not JSON data")


@pytest.mark.parametrize("mode, reason", [
    (["--garbage"], "protocol error: message is not JSON"),
    (["--oversize"], "protocol error: message of 2147483648 bytes exceeds the limit"),
    (["--exit-after", "2"], "exited with code 3"),
    (["--hang"], "hung: bad gave no result within 1 s"),
])
def test_misbehaving_external_agent_is_lost_and_the_run_goes_on(mode, reason):
    agents = [{"name": "bad", "host": "subprocess", "command": ECHO_CLIENT + mode},
              {"name": "good", "type": "echo", "count": 2}]
    summary = run(config(agents, think_budget_s=1.0))
    assert list(summary["lost"]) == ["bad"]
    assert reason in summary["lost"]["bad"], summary["lost"]["bad"]
    assert summary["think"]["good-0"]["cycles"] == 59


def test_missing_agent_program_is_a_clear_error():
    from mpades.hosts import HostError

    agents = [{"name": "x", "host": "subprocess", "command": ["/no/such/agent"]}]
    with pytest.raises(HostError, match="agent 'x': cannot start '/no/such/agent'"):
        run(config(agents))


def test_frames_split_anywhere_are_reassembled_and_limits_enforced():
    data = encode_message({"type": "shutdown"}) + encode_message({"type": "ready", "protocol": 1,
                                                                    "agents": ["a"]})
    reader = FrameReader()
    bodies = []
    for i in range(len(data)):  # one byte at a time
        bodies += reader.feed(data[i:i + 1])
    assert [decode_body(b)["type"] for b in bodies] == ["shutdown", "ready"]
    with pytest.raises(ProtocolError, match="exceeds the limit of 64 bytes"):
        FrameReader(max_message=64).feed(encode_message({"type": "x" * 100}))
    with pytest.raises(ProtocolError, match="done message lacks"):
        decode_body(b'{"type": "done", "agent": "a"}')
    with pytest.raises(ProtocolError, match="unknown message type 'hello'"):
        decode_body(b'{"type": "hello"}')


def test_a_lost_process_loses_every_agent_in_it():
    agents = [dict(a, group="shared") for a in _faulty("sleep")]
    summary = run(config(agents, think_budget_s=0.5))
    assert sorted(summary["lost"]) == ["bad", "good-0", "good-1"]
    assert all("hung: bad gave no result" in r for r in summary["lost"].values())


def test_trace_of_a_run_with_a_lost_agent_verifies(tmp_path):
    from mpades.trace import verify_trace

    cfg = config(_faulty("crash")).model_copy(update={"trace": True})
    summary = run(cfg, tmp_path / "o")
    info = verify_trace(tmp_path / "o")
    assert info.intact and info.events == summary["events"]
    lines = (tmp_path / "o" / "trace.jsonl").read_text().splitlines()
    assert sum(1 for line in lines if line.startswith("[") and ',"lost",' in line) == 1


# ---- issue 18: framed but malformed messages, forked children ------------------------

HOSTILE = [sys.executable, str(ROOT / "tests" / "mpades" / "hostile_agent.py")]


@pytest.mark.parametrize("mode, reason", [
    ("deep", "protocol error: message nests deeper than 64 levels"),
    ("bigint", "protocol error: message is not JSON data: Exceeds the limit"),
    ("agentlist", "protocol error: done.agent must be an agent name"),
    ("cpu_huge", "protocol error: done.cpu_ns (<= 1000000000000000)"),
])
def test_a_framed_but_malformed_message_loses_only_that_agent(tmp_path, mode, reason):
    agents = [{"name": "bad", "host": "subprocess", "command": [*HOSTILE, mode]},
              {"name": "good", "type": "echo", "count": 2}]
    cfg = config(agents).model_dump()
    cfg["trace"] = True
    summary = run(parse_config(cfg), tmp_path / "out")
    assert summary["status"] == "ok"
    assert list(summary["lost"]) == ["bad"]
    assert summary["lost"]["bad"].startswith(reason), summary["lost"]["bad"]
    assert len(summary["lost"]["bad"]) < 400
    assert summary["think"]["good-0"]["cycles"] == 59
    from mpades.trace import verify_trace

    assert verify_trace(tmp_path / "out").intact


def _gone(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return True
    return state in ("Z", "X")


@pytest.mark.parametrize("mode", ["fork-sleep", "fork-daemon", "fork-popen"])
def test_processes_an_agent_forked_do_not_outlive_the_run(tmp_path, mode):
    pid_file = tmp_path / "grandchild.pid"
    agents = [{"name": "parent", "host": "subprocess",
               "command": [*HOSTILE, mode, str(pid_file)]}]
    run(config(agents, end_time=100))
    pid = int(pid_file.read_text())
    deadline = time.monotonic() + 5
    while not _gone(pid) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert _gone(pid), f"grandchild {pid} ({mode}) is still running"
