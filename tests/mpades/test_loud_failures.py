"""Mistakes of a new domain author show at the first run, in one clear line."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mpades.cli import main

WORLD = "tests.mpades.surprise_world:SurpriseWorld"
AGENTS = "tests.mpades.surprise_world"


def write(tmp_path: Path, agent: str, host: str = "inprocess", world: str = "",
          end_time: int = 500) -> Path:
    cfg = tmp_path / "run.toml"
    cfg.write_text(f'domain = "{WORLD}"\nend_time = {end_time}\ntrace = true\n'
                   f'[world]\n{world}\n'
                   f'[[agents]]\nname = "a"\ntype = "{AGENTS}:{agent}"\nhost = "{host}"\n')
    return cfg


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_all_rejected_actions_warn_with_count_and_first_reason(tmp_path, capsys, host):
    assert main(["run", str(write(tmp_path, "WrongMover", host)), "--out",
                 str(tmp_path / "o")]) == 0
    err = capsys.readouterr().err
    assert ("warning: agent 'a': all 100 of 100 actions rejected; first at t=1: "
            "a move is 1 or -1, got 'north'") in err.splitlines()
    think = json.loads((tmp_path / "o" / "summary.json").read_text())["think"]["a"]
    assert think["first_reject"] == {"t": 1, "reason": "a move is 1 or -1, got 'north'"}


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_returning_an_action_warns_once(tmp_path, capsys, host):
    assert main(["run", str(write(tmp_path, "GymMover", host)), "--out",
                 str(tmp_path / "o")]) == 0
    lines = [ln for ln in capsys.readouterr().err.splitlines() if "returned" in ln]
    assert lines == ["warning: agent 'a': think() returned a int; the return value is "
                     "ignored: send actions with ctx.act(action)"]


@pytest.mark.parametrize("host", ["inprocess", "subprocess"])
def test_an_agent_crash_keeps_its_traceback_in_summary_trace_and_output(tmp_path, capsys,
                                                                         host):
    assert main(["run", str(write(tmp_path, "BuggyMover", host)), "--out",
                 str(tmp_path / "o")]) == 0
    out = capsys.readouterr().out
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["lost"] == {"a": "crashed: RuntimeError: agent bug"}
    tb = summary["think"]["a"]["traceback"]
    assert "surprise_world.py" in tb and "in _choose" in tb and 'raise RuntimeError("agent bug")' in tb
    assert "mpades/engine.py" not in tb and "mpades/hosts" not in tb
    assert tb.endswith("RuntimeError: agent bug")
    footer = json.loads((tmp_path / "o" / "trace.jsonl").read_text().splitlines()[-1])
    assert footer["think"]["a"]["traceback"] == tb
    assert "in _choose" in out


def test_a_world_exception_shows_the_message_and_the_domains_frame(tmp_path, capsys):
    cfg = write(tmp_path, "Mover", world="crash_at = 20")
    assert main(["run", str(cfg), "--out", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err.splitlines()
    assert err[0] == "mpades run: failed: ValueError: no position for a at 20"
    assert err[1].startswith("  at ") and "surprise_world.py" in err[1] and "in sense" in err[1]
    assert "--debug shows the full traceback" in err[2]
    assert len(err) == 3
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert "in sense" in summary["error_at"] and summary["status"] == "error"


def test_debug_shows_the_full_traceback(tmp_path, capsys):
    cfg = write(tmp_path, "Mover", world="crash_at = 20")
    assert main(["run", str(cfg), "--out", str(tmp_path / "o"), "--debug"]) == 1
    err = capsys.readouterr().err
    assert "Traceback (most recent call last)" in err and "mpades/engine.py" in err


def test_profile_of_a_failed_run_says_what_happened(tmp_path, capsys):
    cfg = write(tmp_path, "Mover", world="crash_at = 20")
    main(["run", str(cfg), "--out", str(tmp_path / "o")])
    capsys.readouterr()
    assert main(["profile", str(tmp_path / "o")]) == 1
    err = capsys.readouterr().err
    assert err.startswith("FAILED run ValueError: no position for a at 20; ")
    assert "no think-time profile" in err


def test_measured_time_below_a_tick_gets_a_note(tmp_path, capsys):
    cfg = tmp_path / "m.toml"
    cfg.write_text('domain = "bench"\nend_time = 400\n[world]\nperiod = 10\n'
                   '[[agents]]\nname = "e"\ntype = "echo"\n'
                   'think = { mode = "measured", cpu_scale = 1.0 }\n')
    assert main(["run", str(cfg), "--out", str(tmp_path / "o")]) == 0
    notes = [ln for ln in capsys.readouterr().err.splitlines() if ln.startswith("note:")]
    assert len(notes) == 1 and notes[0].startswith(
        "note: agent 'e': measured think time is at most one tick in 100 % of cycles")
    assert "raise cpu_scale or shorten tick_seconds (docs/think-time.md)" in notes[0]
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["notes"] == notes


def test_profile_plot_has_one_panel_per_agent_and_a_log_axis(tmp_path, capsys):
    from matplotlib.image import imread

    cfg = write(tmp_path, "Mover")
    main(["run", str(cfg), "--out", str(tmp_path / "o")])
    one = tmp_path / "one.png"
    assert main(["profile", str(tmp_path / "o"), "--plot", str(one), "--log"]) == 0
    cfg.write_text(cfg.read_text().replace('name = "a"', 'name = "a"\ncount = 3'))
    main(["run", str(cfg), "--out", str(tmp_path / "o3")])
    three = tmp_path / "three.png"
    assert main(["profile", str(tmp_path / "o3"), "--plot", str(three)]) == 0
    # figure height 1.2 + 1.3 inches per panel, at 100 dpi
    assert (imread(one).shape[0], imread(three).shape[0]) == (250, 510)
