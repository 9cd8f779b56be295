"""Hostile and broken input to the kernel's entry points (issue 18).

Each test reproduces one defect the reliability audit found: the input is
refused in one line (exit code 2), and nothing already written is lost.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from mpades.cli import main
from mpades.config import ConfigError, load_config, parse_config
from mpades.runner import run
from mpades.trace import TRACE_FILE, verify_trace

ROOT = Path(__file__).resolve().parents[2]
MPADES = [sys.executable, "-c", "import sys; from mpades.cli import main; sys.exit(main())"]

BENCH = """
domain = "bench"
end_time = 300
seed = 3
trace = true
[world]
period = 10
[[agents]]
name = "a"
type = "echo"
count = 2
think = { mode = "declared", ticks = 2 }
"""


def one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str], *part: str) -> str:
    """Run ``mpades argv``: exit 2, one line on stderr holding each ``part``."""
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for p in part:
        assert p in err, err
    return err


def measured_run(tmp_path: Path) -> Path:
    """A measured run with a trace, in ``tmp_path/m``."""
    cfg = parse_config({"domain": "bench", "end_time": 300, "seed": 3, "trace": True,
                        "world": {"period": 10},
                        "agents": [{"name": "b", "type": "burn", "count": 2,
                                    "params": {"cpu_ms": 0.2},
                                    "think": {"mode": "measured", "cpu_scale": 20.0}}]})
    run(cfg, tmp_path / "m")
    return tmp_path / "m"


def replay_toml(tmp_path: Path, trace: Path, name: str = "replay.toml") -> Path:
    path = tmp_path / name
    path.write_text(f"""
domain = "bench"
end_time = 300
seed = 3
trace = true
[world]
period = 10
[[agents]]
name = "b"
type = "burn"
count = 2
params = {{ cpu_ms = 0.2 }}
think = {{ mode = "replay", trace = "{trace}" }}
""")
    return path


def reseal(path: Path, edit) -> None:
    """Apply ``edit(lines)`` to a trace, then recompute its digest and seal (a forgery
    that passes every hash: only the value checks can catch it)."""
    import hashlib

    from mpades.trace import seal_of

    lines = path.read_text().splitlines(keepends=True)
    lines = edit(lines)
    footer = json.loads(lines[-1])
    footer["digest"] = hashlib.sha256("".join(lines[1:-1]).encode()).hexdigest()
    footer["seal"] = seal_of(lines[0], footer)
    from mpades.canonical import encode

    lines[-1] = encode(footer) + "\n"
    path.write_text("".join(lines))


# ---- 1. files that are not UTF-8 -------------------------------------------------------

def test_a_config_that_is_not_utf8_is_one_line(tmp_path, capsys):
    path = tmp_path / "run.toml"
    path.write_bytes(BENCH.replace('"echo"', '"ech\xff"').encode("latin-1"))
    one_line_error(capsys, ["run", str(path), "--out", str(tmp_path / "o")],
                   "config error:", "not UTF-8 text: byte 0xff")
    assert not (tmp_path / "o").exists()


def test_a_trace_and_a_summary_that_are_not_utf8_are_one_line(tmp_path, capsys):
    out = tmp_path / "r"
    run(load_config_text(tmp_path, BENCH), out)
    data = (out / TRACE_FILE).read_bytes()
    (out / TRACE_FILE).write_bytes(data[:200] + b"\xfe" + data[201:])
    one_line_error(capsys, ["trace", "verify", str(out)], "not UTF-8 text")
    (out / "summary.json").write_bytes(b'{"think": {"\xff": {}}}')
    one_line_error(capsys, ["profile", str(out)], "not UTF-8 text")


def load_config_text(tmp_path: Path, text: str):
    path = tmp_path / "cfg.toml"
    path.write_text(text)
    return load_config(path)


# ---- 2. deep nesting -------------------------------------------------------------------

def test_deeply_nested_toml_and_json_are_one_line(tmp_path, capsys):
    path = tmp_path / "deep.toml"
    path.write_text(BENCH + "[world.x]\ny = " + "{ a = " * 500 + "1" + " }" * 500 + "\n")
    one_line_error(capsys, ["run", str(path)], "nested deeper than 64 levels")
    run_dir = tmp_path / "s"
    run_dir.mkdir()
    (run_dir / "summary.json").write_text('{"think": ' + "[" * 100_000 + "]" * 100_000 + "}")
    one_line_error(capsys, ["profile", str(run_dir)], "nested too deeply")
    trace = tmp_path / "t.jsonl"
    trace.write_text('{"mpades_trace": 1}\n[1, "sense", "a", ' + "[" * 100_000 + "]" * 100_000
                     + "]\n")
    one_line_error(capsys, ["trace", "verify", str(trace)], "line 2: JSON nested too deeply")


# ---- 3. unbounded sizes ----------------------------------------------------------------

@pytest.mark.parametrize("old, new, message", [
    ("count = 2", "count = 1_000_000_000_000_000_000", "agents[0].count: Input should be less"),
    ('{ mode = "declared", ticks = 2 }', '{ mode = "measured", cpu_scale = inf }',
     "agents[0].think.cpu_scale: Input should be a finite number"),
    ("end_time = 300", "end_time = 1_000_000_000_000_000_000", "end_time: Input should be less"),
    ("[world]", "[hosts]\nthink_budget_s = 1e18\n[world]", "hosts.think_budget_s: Input should"),
    ("[world]", "[hosts]\nworkers = 1_000_000_000\n[world]", "hosts.workers: Input should"),
])
def test_absurd_sizes_are_refused_before_anything_runs(tmp_path, capsys, old, new, message):
    path = tmp_path / "big.toml"
    path.write_text(BENCH.replace(old, new))
    t0 = time.monotonic()
    one_line_error(capsys, ["run", str(path), "--out", str(tmp_path / "o")], message)
    assert time.monotonic() - t0 < 10


def test_many_agent_entries_are_bounded_in_total():
    with pytest.raises(ConfigError, match="more than the 100000 allowed"):
        parse_config({"domain": "bench", "end_time": 1,
                      "agents": [{"name": f"a{i}", "type": "echo", "count": 60_000}
                                 for i in range(2)]})


def test_episodes_of_the_domains_are_bounded(tmp_path):
    from mpades.config import resolve_world

    for domain in ("maze", "predator_prey"):
        cfg = parse_config({"domain": domain, "end_time": 1, "world": {"episodes": 10**18}})
        with pytest.raises(ConfigError, match="world.episodes: Input should be less"):
            resolve_world(cfg)


# ---- 4. replay verifies its trace first ------------------------------------------------

def test_replay_refuses_a_trace_that_does_not_verify(tmp_path, capsys):
    src = measured_run(tmp_path)
    trace = src / TRACE_FILE
    lines = trace.read_text().splitlines(keepends=True)
    think = next(i for i, line in enumerate(lines) if line.startswith("[") and ',"think",' in line)
    rec = json.loads(lines[think])
    rec[3] += 1  # one more tick of think time than was measured
    lines[think] = json.dumps(rec, separators=(",", ":")) + "\n"
    trace.write_text("".join(lines))
    assert main(["trace", "verify", str(src)]) == 1
    capsys.readouterr()
    one_line_error(capsys, ["run", str(replay_toml(tmp_path, src)), "--out", str(tmp_path / "r")],
                   "corrupt", "replay needs a verified trace")
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize("field, value", [(3, -5), (4, [-3])])
def test_replay_refuses_impossible_think_values_even_in_a_resealed_trace(
        tmp_path, capsys, field, value):
    src = measured_run(tmp_path)

    def edit(lines):
        i = next(i for i, line in enumerate(lines) if line.startswith("[") and ',"think",' in line)
        rec = json.loads(lines[i])
        rec[field] = value
        lines[i] = json.dumps(rec, separators=(",", ":")) + "\n"
        return lines

    reseal(src / TRACE_FILE, edit)
    assert verify_trace(src).intact  # every hash matches: only the values are wrong
    one_line_error(capsys, ["run", str(replay_toml(tmp_path, src)), "--out", str(tmp_path / "r")],
                   "impossible think record")


# ---- 5. replay into its own source folder ----------------------------------------------

def test_replay_into_its_own_folder_is_refused_and_the_measured_trace_kept(
        tmp_path, capsys, monkeypatch):
    src = measured_run(tmp_path)
    before = (src / TRACE_FILE).read_bytes()
    one_line_error(capsys, ["run", str(replay_toml(tmp_path, src)), "--out", str(src)],
                   "is in the output folder", "write the replay elsewhere")
    # ... also with the default output folder, runs/<config name>
    monkeypatch.chdir(tmp_path)
    (tmp_path / "runs").mkdir()
    src.rename(tmp_path / "runs" / "replay")
    config = replay_toml(tmp_path, Path("runs/replay"))
    one_line_error(capsys, ["run", str(config)], "is in the output folder")
    assert (tmp_path / "runs" / "replay" / TRACE_FILE).read_bytes() == before
    # Elsewhere, the replay runs and reproduces the measured digest.
    assert main(["run", str(config), "--out", "runs/again"]) == 0
    replayed = json.loads((tmp_path / "runs/again/summary.json").read_text())
    measured = json.loads((tmp_path / "runs/replay/summary.json").read_text())
    assert replayed["digest"] == measured["digest"]


# ---- 6. a config error writes nothing --------------------------------------------------

def test_a_config_error_found_in_setup_keeps_the_previous_runs_files(tmp_path, capsys):
    text = (ROOT / "examples" / "predator_prey.toml").read_text()
    text = text.replace("episodes = 300", "episodes = 3")
    good = tmp_path / "pp.toml"
    good.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(good), "--out", str(out), "--trace"]) == 0
    capsys.readouterr()
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('name = "predator"', 'name = "predator"\nrole = "prey"'))
    one_line_error(capsys, ["run", str(bad), "--out", str(out), "--trace"],
                   "config error:", "exactly one agent with role 'predator'")
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no leftovers


# ---- 10. mpades profile on malformed summaries ------------------------------------------

MALFORMED_SUMMARIES = [
    [], "think", {"think": []}, {"think": {"a": 5}}, {"think": {"a": None}},
    {"think": {"a": {"cycles": "x"}}}, {"think": {"a": {"cycles": -1}}},
    {"think": {"a": {"cycles": 1.5}}}, {"think": {"a": {"mean_s": "fast"}}},
    {"think": {"a": {"mean_s": None, "total_s": [1]}}}, {"think": {"a": {"share": {}}}},
    {"think": {"a": {"histogram": [1, 2]}}}, {"think": {"a": {"histogram": {"x": 1}}}},
    {"think": {"a": {"histogram": {"1": "many"}}}}, {"think": {}, "sim_time": "long"},
    {"think": {}, "tick_seconds": 0}, {"think": {}, "tick_seconds": "1"},
    {"think": {"a": {"p95_s": 1e999}}},
]


@pytest.mark.parametrize("summary", MALFORMED_SUMMARIES, ids=range(len(MALFORMED_SUMMARIES)))
def test_profile_of_a_malformed_summary_is_one_line(tmp_path, capsys, summary):
    (tmp_path / "summary.json").write_text(json.dumps(summary).replace("Infinity", "1e999"))
    for extra in ([], ["--json"], ["--plot", str(tmp_path / "h.png")]):
        one_line_error(capsys, ["profile", str(tmp_path), *extra], "summary.json")


def test_profile_shows_agent_names_as_text_not_markup(tmp_path, capsys):
    (tmp_path / "summary.json").write_text(json.dumps(
        {"think": {"[/bold]x": {"cycles": 1, "mode": "[red]"}}, "sim_time": 10}))
    assert main(["profile", str(tmp_path)]) == 0
    assert "[/bold]x" in capsys.readouterr().out


# ---- 11. SIGTERM is handled like SIGINT ------------------------------------------------

def wait_for_first_events(folder: Path, proc: subprocess.Popen, timeout: float = 120.0) -> None:
    """Until the run writing into ``folder/out`` has event lines in its staged trace on
    disk: it is in the event loop, with its signal handlers in place."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        for trace in folder.glob(f".out.*.partial/{TRACE_FILE}"):
            with trace.open("rb") as f:
                if f.readline().endswith(b"\n") and f.readline():  # the header, then events
                    return
        assert proc.poll() is None, "the run ended before it wrote any event"
        time.sleep(0.05)
    raise AssertionError(f"no event written within {timeout} s")


def test_sigterm_writes_the_summary_and_the_trace_footer(tmp_path):
    config = tmp_path / "long.toml"
    config.write_text(BENCH.replace("end_time = 300", "end_time = 900_000_000_000"))
    out = tmp_path / "out"
    proc = subprocess.Popen([*MPADES, "run", str(config), "--out", str(out)], cwd=ROOT,
                            stderr=subprocess.PIPE, text=True)
    wait_for_first_events(tmp_path, proc)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1] == "mpades: terminated"
    assert "Traceback" not in err
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "error" and summary["error"].startswith("Terminated")
    assert summary["events"] > 0
    info = verify_trace(out)
    assert info.footer is not None and info.footer["status"] == "error" and info.sealed
    assert info.footer["events"] == info.events and info.footer["digest"] == info.digest
    check = subprocess.run([*MPADES, "trace", "verify", str(out)], cwd=ROOT, capture_output=True,
                           text=True, timeout=120)
    assert check.returncode == 1 and check.stderr.startswith("FAILED run Terminated")
    lines = (out / TRACE_FILE).read_text().splitlines(keepends=True)
    lines[5] = lines[5].replace(",", ", ", 1)  # the events of a failed run are checked too
    (out / TRACE_FILE).write_text("".join(lines))
    check = subprocess.run([*MPADES, "trace", "verify", str(out)], cwd=ROOT, capture_output=True,
                           text=True, timeout=120)
    assert check.returncode == 1 and check.stderr.startswith("CORRUPT"), check.stderr


# ---- 12. verification covers the header and the footer ---------------------------------

@pytest.mark.parametrize("line, old, new", [
    (0, '"seed":3', '"seed":4'),
    (0, '"mpades":"', '"mpades":"9'),
    (0, '"period":10', '"period":11'),
    (-1, '"sim_time":', '"sim_time":1'),
    (-1, '"stopped_by":"', '"stopped_by":"x'),
])
def test_verify_notices_edits_to_the_header_and_the_footer(tmp_path, capsys, line, old, new):
    out = tmp_path / "r"
    run(load_config_text(tmp_path, BENCH), out)
    assert main(["trace", "verify", str(out)]) == 0
    lines = (out / TRACE_FILE).read_text().splitlines(keepends=True)
    assert old in lines[line]
    lines[line] = lines[line].replace(old, new, 1)
    (out / TRACE_FILE).write_text("".join(lines))
    capsys.readouterr()
    assert main(["trace", "verify", str(out)]) == 1
    assert "CORRUPT" in capsys.readouterr().err


# ---- security: the working directory, symlinks -----------------------------------------

def test_a_module_in_the_working_directory_does_not_shadow_a_real_one(tmp_path):
    (tmp_path / "rich.py").write_text("raise SystemExit('the rich.py of the working dir ran')\n")
    (tmp_path / "summary.json").write_text(json.dumps({"think": {"a": {"cycles": 1}}}))
    proc = subprocess.run(
        [str(Path(sys.executable).parent / "mpades"), "profile", str(tmp_path)],
        cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "the rich.py of the working dir ran" not in proc.stderr


def test_a_module_class_in_the_working_directory_is_still_found(tmp_path, monkeypatch, capsys):
    (tmp_path / "my_agents.py").write_text(
        "from mpades.agent import Agent\n"
        "class Quiet(Agent):\n"
        "    def think(self, ctx, sensation):\n"
        "        pass\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path if p not in ("", ".")])
    (tmp_path / "run.toml").write_text(BENCH.replace('"echo"', '"my_agents:Quiet"'))
    assert main(["run", "run.toml", "--out", "o"]) == 0
    assert sys.path[-1] == ""  # appended, not put first


def test_writes_never_follow_a_symlink_planted_in_the_output_folder(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    victim = tmp_path / "victim"
    victim.write_text("precious\n")
    for name in ("summary.json", "summary.json.tmp", TRACE_FILE, f"{TRACE_FILE}.tmp"):
        os.symlink(victim, out / name)
    run(load_config_text(tmp_path, BENCH), out)
    assert victim.read_text() == "precious\n"
    assert not (out / "summary.json").is_symlink()
    assert json.loads((out / "summary.json").read_text())["status"] == "ok"
    assert verify_trace(out).intact


def test_an_interrupt_inside_a_trace_flush_takes_effect_after_it(monkeypatch):
    """A SIGTERM (or Ctrl-C) that arrives while the trace recorder flushes is held until the
    chunk is hashed, counted and written: the footer never counts lines the file lacks.
    (Masking the signal in the main thread is not enough: with other native threads, a
    BLAS pool say, the signal is delivered to one of those and Python still runs the
    handler in the main thread, inside the flush; that once left a trace 4096 lines short.)"""
    import io

    from mpades import runner
    from mpades.canonical import Recorder
    from mpades.cli import Terminated, _on_sigterm

    old = signal.signal(signal.SIGTERM, _on_sigterm)
    flushed = Recorder.flush

    def flush_with_a_signal_inside(self):
        os.kill(os.getpid(), signal.SIGTERM)  # delivered now; its handler must wait
        time.sleep(0.05)
        flushed(self)

    monkeypatch.setattr(Recorder, "flush", flush_with_a_signal_inside)
    recorder = runner._TraceRecorder()
    out = io.BytesIO()
    recorder.attach(out)
    recorder.buffer.extend([f"{i}\n" for i in range(10)])
    try:
        with pytest.raises(Terminated):
            recorder.flush()
    finally:
        signal.signal(signal.SIGTERM, old)
    assert recorder.lines == 10 and out.getvalue().count(b"\n") == 10 and not recorder.buffer


BIG_INT = ("not JSON: Exceeds the limit (4300 digits) for integer string conversion: "
           "value has 5000 digits")
NOT_JSON = [  # text, what profile says of it as a summary, what trace verify says of it as line 2
    ("{not json", "not JSON: Expecting property name enclosed in double quotes at line 1",
     "not JSON: Expecting property name enclosed in double quotes"),
    ("[1,\n\n", "not JSON: Expecting value at line 3", None),  # a trace line is one line
    ("[" * 100_000 + "]" * 100_000, "not an mpades run summary (JSON nested too deeply)",
     "JSON nested too deeply"),
    ("1" * 5000, BIG_INT, BIG_INT),
]


@pytest.mark.parametrize("text, summary_says, trace_says", NOT_JSON, ids=range(len(NOT_JSON)))
def test_text_that_is_not_json_is_named_in_one_line_by_profile_and_trace(
        tmp_path, capsys, text, summary_says, trace_says):
    summary = tmp_path / "summary.json"
    summary.write_text(text)
    one_line_error(capsys, ["profile", str(tmp_path)], f"{summary}: {summary_says}")
    if trace_says is not None:
        trace = tmp_path / "t.jsonl"
        trace.write_text('{"mpades_trace": 1}\n' + text + "\n")
        one_line_error(capsys, ["trace", "verify", str(trace)],
                       f"trace {trace} line 2: {trace_says}")
