"""External teams launched by the server (``--left "cmd:..."``) over real UDP: the protocol test
client (examples/rcss_client.py, written from the spec alone) plays, and its measured CPU time
makes a 150 ms thinker act one cycle late -- on an idle machine and on a loaded one."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from domains.soccer.rcg_reader import read_rcg
from mpades.cli import main

ROOT = Path(__file__).resolve().parents[4]
CLIENT = ROOT / "examples" / "rcss_client.py"
SHORT = ["--set", "nr_normal_halfs=1", "--set", "nr_extra_halfs=0", "--set", "kick_off_wait=2"]
TAG = re.compile(r'^(\d+),\d+\tRecv left_1: \(say "([ab])(\d+)"\)$')


def _match(out: Path, client_args: str, *extra: str, players: int = 1, half_time: int = 1
           ) -> dict:
    cmd = f"cmd*{players}:{sys.executable} {CLIENT} --team {{team}} --port {{port}} {client_args}"
    code = main(["soccer", "match", "--left", cmd, "--right", "statues", *SHORT,
                 "--set", f"half_time={half_time}", "--done-timeout", "30", "--out", str(out),
                 "--json", *extra])
    assert code == 0
    return json.loads((out / "summary.json").read_text())


def _lateness(out: Path) -> dict[int, tuple[str, int]]:
    """Sensation time -> (b: burned | a, cycles between the sensation and the answer's
    arrival at the server), from the text log, for the sensations of play (time >= 1)."""
    (rcl,) = out.glob("*.rcl")
    late = {}
    for line in rcl.read_text().splitlines():
        m = TAG.match(line)
        if m and int(m.group(3)) >= 1:
            late.setdefault(int(m.group(3)), (m.group(2), int(m.group(1)) - int(m.group(3))))
    return late


def _client_summary(out: Path, unum: int = 1) -> dict:
    return json.loads((out / f"launch-l-{unum}.log").read_text().strip().splitlines()[-1])


@pytest.fixture
def load():
    """Both cores busy with two spinning processes while the game plays."""
    spin = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(2)]
    yield
    for p in spin:
        p.kill()
        p.wait()


def _check_one_cycle_late(out: Path) -> dict[int, tuple[str, int]]:
    late = _lateness(out)
    assert len(late) >= 8
    assert {kind for kind, _ in late.values()} == {"a", "b"}
    for t, (kind, cycles) in late.items():
        # a 150 ms answer arrives one cycle after its sensation; a quick one in the same cycle
        assert cycles == (1 if kind == "b" else 0), (t, kind, cycles)
    return late


BURN_EVERY_OTHER = "--burn-ms 150 --burn-every 2 --tag"


def test_a_150_ms_thinker_acts_one_cycle_late_on_an_idle_machine(tmp_path: Path) -> None:
    summary = _match(tmp_path, BURN_EVERY_OTHER)
    assert summary["metrics"]["net"]["missed_cycles"] == 0
    _check_one_cycle_late(tmp_path)
    assert _client_summary(tmp_path)["burned"] >= 4


def test_and_just_the_same_on_a_loaded_machine(tmp_path: Path, load) -> None:
    _match(tmp_path, BURN_EVERY_OTHER)
    _check_one_cycle_late(tmp_path)


def test_burning_every_cycle_it_is_never_on_time_and_declared_time_is_plain_synch(
        tmp_path: Path) -> None:
    _match(tmp_path / "measured", "--burn-ms 150 --tag")
    late = _lateness(tmp_path / "measured")
    assert late and all(kind == "b" and cycles >= 1 for kind, cycles in late.values())
    # 1.5 cycles of thinking per cycle: it falls further behind with every answer
    behind = [late[t][1] for t in sorted(late)]
    assert behind == sorted(behind) and behind[-1] > behind[0]
    # declared think time (0): the same thinker is waited for, as in rcssserver's synch mode
    _match(tmp_path / "declared", "--burn-ms 150 --tag", "--think", "declared")
    declared = _lateness(tmp_path / "declared")
    assert declared and all(cycles == 0 for _, cycles in declared.values())


def test_the_protocol_client_connects_sees_dashes_kicks_and_hears_the_coach(
        tmp_path: Path) -> None:
    summary = _match(tmp_path, "--timeout 20", "--coach", "l=sayer", players=11, half_time=4)
    assert summary["metrics"]["net"]["lost"] == 0
    clients = [_client_summary(tmp_path, unum) for unum in range(1, 12)]
    assert [c["unum"] for c in clients] == list(range(1, 12))  # launched in unum order
    assert all(c["side"] == "l" and c["synch"] and c["error_count"] == 0 for c in clients)
    assert all(c["received"]["see"] > 0 and c["received"]["sense_body"] > 0 for c in clients)
    assert all(c["coach_heard"] > 0 for c in clients)
    assert any(c["sent"].get("dash", 0) > 0 for c in clients)
    assert any(c["sent"].get("kick", 0) > 0 for c in clients)
    (rcl,) = tmp_path.glob("*.rcl")
    text = rcl.read_text()
    assert "Recv left_" in text and ": (kick " in text and ": (dash 80)" in text
    game = read_rcg(next(tmp_path.glob("*.rcg")))
    assert max(abs(show.ball[0]) + abs(show.ball[1]) for show in game.shows) > 0.5  # kicked


def test_a_team_command_that_fails_ends_the_match_with_one_line(tmp_path: Path, capsys) -> None:
    fail = f"cmd:{sys.executable} -c \"import sys; print('no librcsc here'); sys.exit(3)\""
    code = main(["soccer", "match", "--left", fail, "--right", "statues", "--out", str(tmp_path)])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1
    assert err[0].startswith("mpades soccer: error: l team command `")
    assert err[0].endswith("exited with code 3: no librcsc here")
    code = main(["soccer", "match", "--left", "cmd:./no-such-start.sh {port}", "--right",
                 "statues", "--out", str(tmp_path)])
    assert code == 2
    assert capsys.readouterr().err.strip() == (
        "mpades soccer: error: l team: cannot start './no-such-start.sh': "
        "No such file or directory")
