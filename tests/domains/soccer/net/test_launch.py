"""Launching external teams: real processes (the protocol test client, shell scripts) that
connect to a real UDP socket; clients mapped to processes by source port; nothing left behind."""

from __future__ import annotations

import os
import socket
import sys
import time
from pathlib import Path

import pytest

from domains.soccer.net.cpu import proc_stat
from domains.soccer.net.launch import Launcher, LaunchError, TeamCommand, is_command

ROOT = Path(__file__).resolve().parents[4]
CLIENT = ROOT / "examples" / "rcss_client.py"
PY = sys.executable


def test_parse_placeholders_and_counts():
    cmd = TeamCommand.parse("cmd:./start.sh -h {host} -p {port} -t '{team} x' --log={out}")
    assert cmd.count is None
    assert cmd.argvs(host="127.0.0.1", port=6000, team="A", out="/o", side="l",
                     olcoach_port=6002, coach_port=6001) == [
        ["./start.sh", "-h", "127.0.0.1", "-p", "6000", "-t", "A x", "--log=/o"]]
    per = TeamCommand.parse("cmd*3:client {unum} {{literal}} {side}")
    assert [a[1:] for a in per.argvs(side="r", host="", port=0, team="", out="",
                                     olcoach_port=0, coach_port=0)] == [
        ["1", "{literal}", "r"], ["2", "{literal}", "r"], ["3", "{literal}", "r"]]
    assert is_command("cmd:x") and is_command("cmd*2:x") and not is_command("base")


@pytest.mark.parametrize("spec, message", [
    ("cmd:run {prot}", "--left: unknown placeholder {prot} in '{prot}' (known: {host}, "),
    ("cmd:run {unum}", "--left: {unum} needs one process per player: write cmd*N:COMMAND"),
    ("cmd*0:run", "--left: cmd*N needs 1 <= N <= 12, got 0"),
    ("cmd:  ", "--left: empty command after 'cmd:'"),
    ("cmd:run 'open", "--left: cannot split the command: No closing quotation"),
    ("cmd:run {", "--left: bad placeholder in '{': "),
])
def test_parse_errors_are_one_line(spec, message):
    with pytest.raises(LaunchError) as err:
        TeamCommand.parse(spec, "--left")
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


@pytest.fixture
def server():
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    sock.bind(("127.0.0.1", 0))
    sock.settimeout(10)
    yield sock
    sock.close()


def _inits(sock, n):
    got = []
    while len(got) < n:
        data, addr = sock.recvfrom(8192)
        got.append((data.rstrip(b"\0").decode(), addr))
    return got


def _gone(pids, timeout=5.0):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if all(proc_stat(p) is None for p in pids):
            return True
        time.sleep(0.02)
    return False


def test_one_process_per_player_in_unum_order_mapped_by_source_port(server, tmp_path):
    port = server.getsockname()[1]
    cmd = TeamCommand.parse(f"cmd*3:{PY} {CLIENT} --team {{team}} --port {{port}} "
                            "--host {host} --timeout 20")
    with Launcher("127.0.0.1", port, tmp_path) as launcher:
        started = launcher.start(cmd, "l", "netx")
        assert [s.unum for s in started] == [1, 2, 3]
        inits = _inits(server, 3)
        assert {text for text, _ in inits} == {"(init netx (version 19))"}
        owners = [launcher.owner(addr[1]) for _, addr in inits]
        # launched one after the other once each had its socket: they connect in unum order
        assert owners == [s.proc.pid for s in started]
        meter = launcher.meter(inits[0][1][1])
        assert meter is not None and meter.pid == started[0].proc.pid and meter.read_ns() > 0
        assert launcher.owner(server.getsockname()[1]) is None  # not a launched process's
        pids = [s.proc.pid for s in started]
    assert _gone(pids)
    assert (tmp_path / "launch-l-2.log").exists()


START_SH = """#!/bin/sh
# a team's start script: its players in the background, as teams ship them
for i in 1 2; do
  "{py}" "{client}" --team "$1" --port "$2" --timeout 20 &
  sleep 0.05
done
"{py}" -c "import os, time; os.setsid(); time.sleep(60)" &
wait
"""


def test_a_start_script_players_are_found_under_it_and_all_are_ended(server, tmp_path):
    script = tmp_path / "start.sh"
    script.write_text(START_SH.format(py=PY, client=CLIENT))
    script.chmod(0o755)
    port = server.getsockname()[1]
    launcher = Launcher("127.0.0.1", port, tmp_path / "out", grace_s=0.5)
    try:
        (team,) = launcher.start(TeamCommand.parse(f"cmd:{script} {{team}} {{port}}"), "r", "B")
        inits = _inits(server, 2)
        owners = [launcher.owner(addr[1]) for _, addr in inits]
        # the players, children of the script, not the script itself
        assert len(set(owners)) == 2 and team.proc.pid not in owners
        assert all(proc_stat(pid)[0] == team.proc.pid for pid in owners)
        deadline = time.monotonic() + 10
        while len(launcher._live_tree()) < 4 and time.monotonic() < deadline:
            time.sleep(0.02)  # the one that leaves the session
        tree = launcher._live_tree()
        assert len(tree) == 4
    finally:
        launcher.close()
    assert _gone(list(tree))  # including the one in a session of its own
    assert launcher.launched == []


def test_a_missing_program_is_one_line(tmp_path):
    with Launcher("127.0.0.1", 6000, tmp_path) as launcher:
        with pytest.raises(LaunchError) as err:
            launcher.start(TeamCommand.parse("cmd:./no-such-start.sh {port}"), "l", "A")
    assert str(err.value) == ("l team: cannot start './no-such-start.sh': "
                              "No such file or directory")


def test_a_command_that_fails_is_reported_with_its_last_words(tmp_path):
    with Launcher("127.0.0.1", 6000, tmp_path) as launcher:
        launcher.start(TeamCommand.parse(
            f"cmd:{PY} -c \"import sys; print('cannot find librcsc'); sys.exit(3)\""), "l", "A")
        deadline = time.monotonic() + 10
        while launcher.failed() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        message = launcher.failed()
    assert message is not None and message.endswith("exited with code 3: cannot find librcsc")
    assert message.startswith("l team command `")


def test_close_is_safe_to_repeat_and_leaves_other_processes_alone(tmp_path):
    launcher = Launcher("127.0.0.1", 6000, tmp_path)
    launcher.start(TeamCommand.parse(f"cmd:{PY} -c \"import time; time.sleep(60)\""), "l", "A")
    launcher.close()
    launcher.close()
    assert proc_stat(os.getpid()) is not None
