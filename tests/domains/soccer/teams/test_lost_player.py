"""Reliability: a player whose agent process is killed (SIGKILL) mid-game.  The game plays
to its end, the body stays on the pitch and stops acting (as on the server, which cannot
tell a dead client from a silent one), and the run's summary and text log record it."""

from __future__ import annotations

import os
import signal
import threading
import time
from pathlib import Path

from domains.soccer.cli import match_config
from domains.soccer.rcg_reader import read_rcg
from mpades.config import parse_config
from mpades.runner import run

HALVES = {"half_time": 15, "extra_half_time": 0}  # two 150-cycle halves
VICTIM = 7  # the left team's player 7 (a midfielder)


def test_a_killed_player_process_leaves_its_body_standing_and_the_game_completes(tmp_path: Path):
    pid_file = tmp_path / "pid"
    config = match_config("base", "chasers", seed=5, world={**HALVES, "log_dir": str(tmp_path)})
    victim = config["agents"][VICTIM - 1]
    assert victim["name"] == f"l{VICTIM}"
    victim.update(type="tests.domains.soccer.teams.pid_player:PidPlayer", host="subprocess")
    victim["params"].update(pid_file=str(pid_file), at_cycle=180)
    killed: list[int] = []

    def killer() -> None:
        deadline = time.monotonic() + 300
        while not pid_file.exists() and time.monotonic() < deadline:
            time.sleep(0.01)
        pid = int(pid_file.read_text())
        os.kill(pid, signal.SIGKILL)
        killed.append(pid)

    thread = threading.Thread(target=killer)
    thread.start()
    summary = run(parse_config(config), tmp_path)
    thread.join()
    assert killed and killed[0] != os.getpid()

    # the game completes, and the summary says who was lost and why
    assert summary["metrics"]["cycles"] == 300 and summary["metrics"]["play_mode"] == "time_over"
    assert list(summary["lost"]) == [f"l{VICTIM}"]
    assert "exited with code -9" in summary["lost"][f"l{VICTIM}"]

    # the text log records it
    rcl = next(tmp_path.glob("*.rcl")).read_text()
    lost_lines = [line for line in rcl.splitlines() if "\tLost " in line]
    assert len(lost_lines) == 1 and f"Lost base_{VICTIM}: " in lost_lines[0]
    assert "exited with code -9" in lost_lines[0]
    lost_at = int(lost_lines[0].split(",", 1)[0])
    assert 20 <= lost_at < 280  # mid-game (the pid is written after kick-off)
    before = [line for line in rcl.splitlines() if int(line.split(",", 1)[0]) < lost_at]
    assert any(f"Recv base_{VICTIM}: (" in line for line in before)
    after = [line for line in rcl.splitlines() if int(line.split(",", 1)[0]) > lost_at]
    assert not any(f"Recv base_{VICTIM}:" in line for line in after)

    # the body stands: on the pitch to the end, enabled, no command counted after the loss
    log = read_rcg(next(tmp_path.glob("*.rcg")))
    a = log.arrays()
    i = VICTIM - 1
    later = a["time"] > lost_at + 1
    assert later.sum() > 50
    assert (a["state"][later, i] != 0).all()
    pos = a["pos"][later, i]
    assert (abs(pos[:, 0]) < 52.5).all() and (abs(pos[:, 1]) < 34.0).all()
    counts = [show.players[i].counts for show, keep in zip(log.shows, later, strict=True) if keep]
    assert all(c == counts[0] for c in counts)
    # ... while the teammates play on
    mate = [show.players[VICTIM].counts for show, keep in zip(log.shows, later, strict=True) if keep]
    assert mate[-1] != mate[0]
