"""Seeded, bounded fuzzing of the kernel's inputs: run configs, traces, agent messages.

Every mutated input must end in one of the documented ways -- a run, or a
one-line error with exit code 2 (1 for ``trace verify`` of a bad trace) --
never a traceback, never a hang, never a half-written output folder.  The
seeds are fixed, so a failure names an input that reproduces it; the whole
file runs in a few seconds.
"""

from __future__ import annotations

import contextlib
import json
import random
import signal
from collections.abc import Iterator
from pathlib import Path

import pytest

from mpades.cli import main
from mpades.trace import TRACE_FILE, verify_trace

CASE_BUDGET_S = 10.0  # any single input taking longer than this is a hang

BASE = """domain = "bench"
end_time = 200
seed = 5
trace = true
[world]
period = 10
[think]
mode = "declared"
ticks = 2
[hosts]
think_budget_s = 5.0
[[agents]]
name = "a"
type = "echo"
count = 3
pending = "latest"
[[agents]]
name = "b"
type = "burn"
params = { cpu_ms = 0.1 }
think = { mode = "measured", cpu_scale = 2.0 }
"""

# Pieces a hostile or careless author might type; mutations splice them in.
TOKENS = ["inf", "nan", "-1", "0", "1e999", "10000000000000000000", "[", "]", "{", "}", '"',
          "'", "=", "\n", "\n[[agents]]\n", "[world]", "\xff", "\x00", "\u2028", "true",
          "{ a = " * 80, "count = 99999", "end_time = 5", 'type = "x:Y"', 'mode = "replay"',
          'trace = "/nonexistent"', "period = 0", "cpu_scale = 0", "\\u0000", "ticks = -3"]


class Hang(Exception):
    """An input took longer than :data:`CASE_BUDGET_S`."""


@contextlib.contextmanager
def time_limit(what: str) -> Iterator[None]:
    def expired(signum: int, frame: object) -> None:
        raise Hang(f"{what}: no answer within {CASE_BUDGET_S} s")

    old = signal.signal(signal.SIGALRM, expired)
    signal.setitimer(signal.ITIMER_REAL, CASE_BUDGET_S)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)


def mutate_bytes(rng: random.Random, data: bytes, most: int = 3) -> bytes:
    """``data`` changed in one to ``most`` places: bytes flipped, tokens spliced, cut short."""
    for _ in range(rng.randint(1, most)):
        kind = rng.randrange(5)
        i = rng.randint(0, len(data))
        if kind == 0 and data:
            data = data[:i] + bytes([rng.randrange(256)]) + data[i + 1:]
        elif kind == 1:
            data = data[:i] + rng.choice(TOKENS).encode("utf-8", "surrogatepass") + data[i:]
        elif kind == 2 and data:
            data = data[:i] + data[i + rng.randint(1, 20):]
        elif kind == 3:
            j = rng.randint(i, min(len(data), i + 40))
            data = data[:j] + data[i:j] + data[j:]
        else:
            data = data[:rng.randint(0, len(data))]
    return data


VALUES = ["0", "1", "-1", "inf", "-inf", "nan", "1e999", "0.5", "10000000000000000000",
          "2", '"x"', '""', "[]", "{}", "true", '"echo"', '"burn"', '"replay"', '"latest"',
          "{ a = 1 }", "[1, [2, [3]]]", '"\\u0000"', "99999", "0.000001"]


def mutate_value(rng: random.Random, text: str) -> str:
    """``text`` (TOML) with one value replaced: mostly still TOML, often still valid."""
    lines = text.splitlines()
    candidates = [i for i, line in enumerate(lines) if " = " in line]
    i = rng.choice(candidates)
    key = lines[i].split(" = ", 1)[0]
    lines[i] = f"{key} = {rng.choice(VALUES)}"
    return "\n".join(lines) + "\n"


def call(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """``mpades argv`` in this process: its exit code and standard error."""
    with time_limit(" ".join(argv)):
        code = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err, err
    return code, err


def one_error(err: str) -> bool:
    """A user error: one line, or a config error's heading with one indented line per field."""
    first, *rest = err.rstrip("\n").split("\n")
    return first.startswith("mpades ") and ": error: " in first and all(
        line.startswith("  ") for line in rest)


def assert_complete_run_folder(out: Path) -> None:
    """What a finished run leaves: a summary that parses, a trace that verifies."""
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "ok"
    if (out / TRACE_FILE).exists():
        assert verify_trace(out).intact
    assert not [p for p in out.parent.iterdir() if p.name.endswith(".partial")]


@pytest.mark.parametrize("seed", [1, 2])
def test_mutated_run_configs_run_or_are_refused_in_one_line(tmp_path, capsys, seed):
    rng = random.Random(seed)
    ran = refused = 0
    for case in range(60):
        path = tmp_path / f"c{case}.toml"
        if case % 2:
            path.write_text(mutate_value(rng, BASE))
        else:
            path.write_bytes(mutate_bytes(rng, BASE.encode(), most=1))
        out = tmp_path / f"out{case}"
        code, err = call(["run", str(path), "--out", str(out), "--end-time", "200"], capsys)
        if code == 0:
            ran += 1
            assert_complete_run_folder(out)
        else:
            refused += 1
            assert code == 2, (path.read_bytes(), err)
            assert one_error(err), (path.read_bytes(), err)
            assert not out.exists()
    assert ran >= 3 and refused >= 20  # both paths exercised


def test_mutated_traces_verify_or_are_refused_and_never_replay_unverified(tmp_path, capsys):
    source = tmp_path / "measured.toml"
    source.write_text(BASE)
    assert main(["run", str(source), "--out", str(tmp_path / "m")]) == 0
    capsys.readouterr()
    good = (tmp_path / "m" / TRACE_FILE).read_bytes()
    lines = good.splitlines(keepends=True)
    rng = random.Random(18)
    outcomes: dict[int, int] = {}
    for case in range(40):
        bad = list(lines)
        i = rng.randrange(len(bad))
        kind = rng.randrange(4)
        if kind == 0:
            bad[i] = mutate_bytes(rng, bad[i])
        elif kind == 1:
            del bad[i]
        elif kind == 2:
            bad.insert(i, bad[rng.randrange(len(bad))])
        else:
            bad[i] = b"[" * 5000 + b"]" * 5000 + b"\n"
        folder = tmp_path / f"t{case}"
        folder.mkdir()
        (folder / TRACE_FILE).write_bytes(b"".join(bad))
        code, err = call(["trace", "verify", str(folder)], capsys)
        outcomes[code] = outcomes.get(code, 0) + 1
        assert code in (0, 1, 2), err
        assert code == 0 or err.count("\n") == 1, err
        replay = tmp_path / f"r{case}.toml"
        replay.write_text(BASE.replace('[think]\nmode = "declared"\nticks = 2',
                                       f'[think]\nmode = "replay"\ntrace = "{folder}"')
                          .replace('think = { mode = "measured", cpu_scale = 2.0 }', ""))
        out = tmp_path / f"ro{case}"
        rcode, rerr = call(["run", str(replay), "--out", str(out)], capsys)
        if rcode == 0:
            assert code == 0, "a trace that does not verify was replayed"
            assert_complete_run_folder(out)
        else:
            assert rcode == 2 and one_error(rerr), rerr
            assert not out.exists()
    assert outcomes.get(1, 0) + outcomes.get(2, 0) >= 30


def _valid_done() -> dict:
    return {"type": "done", "agent": "a-0", "cycle": 3, "actions": [[10, 0, {"x": [1, 2]}]],
            "wakes": [40], "cpu_ns": 1200, "spent": 0}


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_mutated_agent_messages_only_ever_raise_protocol_errors(seed):
    from mpades.hosts.protocol import ProtocolError, decode_body, validate_done, validate_reply

    rng = random.Random(seed)
    samples = [json.dumps(_valid_done()).encode(),
               json.dumps({"type": "error", "agent": "a-0", "cycle": 3, "message": "x"}).encode(),
               json.dumps({"type": "ready", "protocol": 1, "agents": ["a-0"]}).encode()]
    accepted = 0
    with time_limit("message fuzz"):
        for _ in range(3000):
            body = mutate_bytes(rng, rng.choice(samples))
            try:
                msg = decode_body(body)
                validate_reply(msg)
                if msg["type"] == "done":
                    validate_done(msg)
                    assert isinstance(msg["agent"], str) and 0 <= msg["cpu_ns"] <= 10**15
                accepted += 1
            except ProtocolError as exc:
                assert "\n" not in str(exc)[:300]
    assert 50 < accepted < 2900


def test_an_agent_speaking_random_frames_is_lost_and_the_run_completes(tmp_path):
    from mpades.config import parse_config
    from mpades.runner import run

    from .test_hosts import HOSTILE

    agents = [{"name": f"fuzz{s}", "host": "subprocess", "command": [*HOSTILE, "fuzz", str(s)]}
              for s in range(3)] + [{"name": "good", "type": "echo"}]
    cfg = parse_config({"domain": "bench", "end_time": 400, "seed": 1, "trace": True,
                        "world": {"period": 10}, "hosts": {"think_budget_s": 5.0},
                        "agents": agents})
    with time_limit("random frames"):
        summary = run(cfg, tmp_path / "out")
    assert summary["status"] == "ok" and "good" not in summary["lost"]
    assert summary["think"]["good"]["cycles"] == 39
    assert verify_trace(tmp_path / "out").intact
