"""Run configs and the command line: one-line errors, exit code 2, nothing written."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from mpades.cli import main

GOOD = """
domain = "bench"
end_time = 200
seed = 1
trace = true
[world]
period = 10
[[agents]]
name = "a"
type = "echo"
count = 2
think = { mode = "declared", ticks = 2 }
"""


def write(tmp_path: Path, text: str, name: str = "run.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


BAD = [
    (GOOD.replace('mode = "declared"', 'mode = "guess"'),
     "agents[0].think.mode: Input should be 'declared', 'measured' or 'replay'"),
    (GOOD.replace("period = 10", "period = 0"),
     "world.period: Input should be greater than or equal to 1"),
    (GOOD.replace("period = 10", "perod = 10"), "world.perod: Extra inputs are not permitted"),
    (GOOD.replace('domain = "bench"', 'domain = "nope"'), "domain: unknown domain 'nope'"),
    (GOOD.replace('type = "echo"', 'type = "teleport"'),
     "agents[0].type: unknown agent type 'teleport'"),
    (GOOD.replace('type = "echo"', 'type = "no.such.module:Agent"'),
     "agents[0].type: cannot load 'no.such.module:Agent'"),
    (GOOD.replace("end_time = 200", "end_time = -5"),
     "end_time: Input should be greater than or equal to 0"),
    (GOOD.replace("end_time = 200\n", ""), "end_time: Field required"),
    (GOOD.replace('think = { mode = "declared", ticks = 2 }', 'think = { mode = "replay" }'),
     "agents[0].think: replay mode needs 'trace'"),
    (GOOD.replace('think = { mode = "declared", ticks = 2 }',
                  'think = { mode = "replay", trace = "missing/trace.jsonl" }'),
     "agents[0].think.trace: trace missing/trace.jsonl: cannot read"),
    (GOOD + '[[agents]]\nname = "a-1"\ntype = "echo"\n', "agent name 'a-1' is used twice"),
    (GOOD.replace("seed = 1", "seed = [1"), "invalid TOML"),
    (GOOD.replace('name = "a"', 'name = "a b"'), "agents[0].name: String should match pattern"),
]


@pytest.mark.parametrize("text, message", BAD)
def test_bad_config_one_line_error_exit_2_nothing_written(tmp_path, capsys, text, message):
    cfg = write(tmp_path, text)
    out = tmp_path / "out"
    assert main(["run", str(cfg), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert message in err, err
    assert err.count("\n") == 1 and err.startswith("mpades run: error: config error: ")
    assert not out.exists()


@pytest.mark.parametrize("argv, message", [
    (["run", "missing.toml"], "cannot read"),
    (["run", "{cfg}", "--seed", "-1"], "--seed must be >= 0"),
    (["run", "{cfg}", "--seed", "x"], "invalid int value: 'x'"),
    (["bench", "kernel", "--agents", "0"], "--agents and --ticks must be >= 1"),
    (["profile", "nowhere"], "cannot read"),
])
def test_bad_cli_input(tmp_path, capsys, argv, message):
    cfg = write(tmp_path, GOOD)
    argv = [a.replace("{cfg}", str(cfg)) for a in argv]
    assert exit_code(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err


def exit_code(argv: list[str]) -> int:
    """The exit status of ``mpades ARGV``, whether main returns it or argparse exits."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_run_writes_summary_and_trace_and_same_digest_twice(tmp_path, capsys):
    cfg = write(tmp_path, GOOD)
    for out in ("o1", "o2"):
        assert main(["run", str(cfg), "--out", str(tmp_path / out)]) == 0
    s1, s2 = (json.loads((tmp_path / o / "summary.json").read_text()) for o in ("o1", "o2"))
    for key in ("digest", "events", "sim_time", "wall_s", "metrics", "think"):
        assert key in s1
    assert s1["digest"] == s2["digest"] and len(s1["digest"]) == 64
    assert s1["metrics"] == {"realized": 38}  # 2 agents x 19 sensings realized by tick 200
    assert s1["think"]["a-0"]["cycles"] == 19
    lines = (tmp_path / "o1" / "trace.jsonl").read_text().splitlines()
    assert json.loads(lines[0])["mpades_trace"] == 1
    assert json.loads(lines[-1])["digest"] == s1["digest"]
    assert len(lines) == s1["events"] + 2
    assert main(["trace", "verify", str(tmp_path / "o1")]) == 0
    assert main(["run", str(cfg), "--out", str(tmp_path / "o3"), "--seed", "9"]) == 0
    s3 = json.loads((tmp_path / "o3" / "summary.json").read_text())
    assert s3["seed"] == 9


def test_corrupt_trace_is_detected_and_named(tmp_path, capsys):
    cfg = write(tmp_path, GOOD)
    main(["run", str(cfg), "--out", str(tmp_path / "o")])
    trace = tmp_path / "o" / "trace.jsonl"
    lines = trace.read_text().splitlines(keepends=True)
    tampered = lines[:5] + [lines[5].replace('"echo"', '"ecko"').replace("10", "11", 1)] + lines[6:]
    trace.write_text("".join(tampered))
    assert main(["trace", "verify", str(trace)]) == 1
    assert "CORRUPT" in capsys.readouterr().err
    trace.write_text("".join(lines[:5] + ["{not json\n"] + lines[6:]))
    assert main(["trace", "verify", str(trace)]) == 2
    assert f"trace {trace} line 6: not JSON" in capsys.readouterr().err


def test_domains_lists_the_bench_world(capsys):
    assert main(["domains", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["bench"]["target"] == "mpades.benchworld:BenchWorld"


def test_profile_json_and_plot(tmp_path, capsys):
    cfg = write(tmp_path, GOOD)
    main(["run", str(cfg), "--out", str(tmp_path / "o")])
    capsys.readouterr()
    png = tmp_path / "h.png"
    assert main(["profile", str(tmp_path / "o"), "--json", "--plot", str(png)]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [r["agent"] for r in rows] == ["a-0", "a-1"]
    assert rows[0]["p95_s"] == pytest.approx(0.002)  # 2 ticks of 1 ms
    assert rows[0]["share"] == pytest.approx(19 * 2 / 200)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_console_script_and_bench_kernel_json():
    out = subprocess.run([sys.executable, "-m", "mpades.cli", "bench", "kernel", "--agents", "10",
                          "--ticks", "1000", "--json"], capture_output=True, text=True, check=True)
    result = json.loads(out.stdout)
    assert result["cycles"] == 10 * 99  # sensed at 10..990, realized by 994
    for key in ("agents", "ticks", "events", "wall_s", "cycles_per_s", "events_per_s"):
        assert key in result


def test_a_run_that_fails_midway_keeps_its_trace_and_summary(tmp_path, capsys):
    world = tmp_path / "failing_world.py"
    world.write_text(
        "from mpades.benchworld import BenchWorld\n"
        "class FailingWorld(BenchWorld):\n"
        "    def realize(self, agent, action, t):\n"
        "        if t > 50:\n"
        "            raise RuntimeError('world broke at ' + str(t))\n"
        "        super().realize(agent, action, t)\n")
    cfg = write(tmp_path, GOOD.replace('domain = "bench"', 'domain = "failing_world:FailingWorld"'))
    import sys
    sys.path.insert(0, str(tmp_path))
    try:
        assert main(["run", str(cfg), "--out", str(tmp_path / "o")]) == 1
    finally:
        sys.path.remove(str(tmp_path))
    assert "mpades run: failed: RuntimeError: world broke at 54" in capsys.readouterr().err
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "error" and "world broke at 54" in summary["error"]
    assert summary["events"] > 0
    assert main(["trace", "verify", str(tmp_path / "o")]) == 1
    assert "FAILED run RuntimeError: world broke at 54" in capsys.readouterr().err


def test_a_typo_shows_every_error_unknown_fields_first(tmp_path, capsys):
    cfg = write(tmp_path, GOOD.replace("end_time = 200", "end_tme = 200")
                .replace('mode = "declared"', 'mode = "guess"'))
    assert main(["run", str(cfg), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [
        f"mpades run: error: config error: {cfg}: 3 errors:",
        "  end_tme: Extra inputs are not permitted (did you mean 'end_time'?)",
        "  end_time: Field required",
        "  agents[0].think.mode: Input should be 'declared', 'measured' or 'replay'",
    ]
    assert not (tmp_path / "out").exists()


def test_json_lists_every_config_error(tmp_path, capsys):
    cfg = write(tmp_path, GOOD.replace("end_time = 200", "end_tme = 200"))
    assert main(["run", str(cfg), "--json"]) == 2
    data = json.loads(capsys.readouterr().out)
    assert data["errors"] == [
        {"loc": "end_tme", "msg": "Extra inputs are not permitted (did you mean 'end_time'?)"},
        {"loc": "end_time", "msg": "Field required"},
    ]
    assert data["status"] == "config error"
