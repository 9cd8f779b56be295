"""The UDP server end to end: our teams as client processes on real loopback sockets."""

from __future__ import annotations

import json
from pathlib import Path

from domains.soccer.rcg_reader import read_rcg
from tests.domains.soccer.net.helpers import client_process, play_served, rcl_lines


def test_base_as_eleven_udp_clients_plays_a_full_half_against_base(tmp_path: Path) -> None:
    summary, (proc,) = play_served(tmp_path, left="base", half_time=300,
                                   clients=lambda gw: [client_process(gw.ports[0])])
    m = summary["metrics"]
    assert summary["status"] == "ok"
    assert (m["cycles"], m["play_mode"]) == (3000, "time_over")
    assert (m["team_l"], m["team_r"]) == ("base", "remote")
    assert m["net"]["missed_cycles"] == 0 and m["net"]["lost"] == 0
    assert summary["lost"] == {}
    # the remote team plays: it has the ball, and every one of its players sends commands
    assert m["possession_r"] > 0.2, m
    rcl = rcl_lines(tmp_path)
    for unum in range(1, 12):
        sent = [ln for ln in rcl if f"\tRecv remote_{unum}: " in ln]
        assert len(sent) > 2000, (unum, len(sent))
    assert "Recv remote_1: (init remote (version 19) (goalie))" in rcl[0] + "\n".join(rcl[:40])
    # the game log has the whole half, both teams' 22 players on it
    (rcg,) = tmp_path.glob("*.rcg")
    game = read_rcg(rcg)
    assert game.shows[-1].time == 3000
    out, err = proc.communicate()
    assert proc.returncode == 0, err
    assert "remote: 11 players" in out
    saved = json.loads((tmp_path / "summary.json").read_text())
    assert saved["metrics"]["net"]["datagrams_in"] > 3000 * 11


def _short_game(out: Path) -> dict:
    summary, (proc,) = play_served(out, left="base", half_time=15,
                                   clients=lambda gw: [client_process(gw.ports[0], seed=3)])
    assert proc.returncode == 0
    return summary


def test_synch_mode_with_declared_think_time_gives_the_same_digest_twice(tmp_path: Path) -> None:
    a, b = _short_game(tmp_path / "a"), _short_game(tmp_path / "b")
    assert a["metrics"]["cycles"] == 150
    assert a["metrics"]["commands"] > 150 * 11
    assert a["digest"] == b["digest"]
    def game(m: dict) -> dict:  # the game, not the log names or the traffic's timing
        return {k: v for k, v in m.items() if k not in ("logs", "net")}

    assert game(a["metrics"]) == game(b["metrics"])
    rcl_a, rcl_b = rcl_lines(tmp_path / "a"), rcl_lines(tmp_path / "b")
    assert rcl_a == rcl_b


def test_realtime_mode_paces_cycles_by_the_wall_clock(tmp_path: Path) -> None:
    summary, (proc,) = play_served(
        tmp_path, left="chasers", half_time=2, mode="realtime",
        world={"kick_off_wait": 10},
        clients=lambda gw: [client_process(gw.ports[0], team="chasers")])
    m = summary["metrics"]
    assert (m["cycles"], m["play_mode"]) == (20, "time_over")
    # 30 steps 100 ms apart: the run cannot be faster than the wall clock allows
    assert summary["wall_s"] >= 0.1 * (m["steps"] - 1) - 0.05, summary["wall_s"]
    sent = [ln for ln in rcl_lines(tmp_path) if "\tRecv remote_" in ln and "(init" not in ln]
    assert len({ln.split(",")[0] for ln in sent}) > 10  # remote commands in most cycles
    assert proc.returncode == 0


def test_a_monitor_gets_the_parameters_and_a_show_after_every_step(tmp_path: Path) -> None:
    import socket

    from domains.soccer.net import udp
    from domains.soccer.rcg_reader import parse_show

    got: list[str] = []

    def watch(gw) -> None:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.settimeout(5)
        s.sendto(udp.encode("(dispinit version 5)"), ("127.0.0.1", gw.ports[0]))
        try:
            while True:
                text = udp.decode(s.recv(65536))
                got.append(text)
                if text.startswith("(show 20 "):
                    return
        except TimeoutError:
            return

    summary, _ = play_served(tmp_path, left="statues", half_time=2, during=watch,
                             world={"kick_off_wait": 10},
                             clients=lambda gw: [client_process(gw.ports[0], team="statues")])
    assert got[0].startswith("(server_param (audio_cut_dist 50)")
    assert got[1].startswith("(player_param ")
    assert all(t.startswith("(player_type (id ") for t in got[2:20])
    shows = [t for t in got if t.startswith("(show ")]
    assert shows and shows[-1].startswith("(show 20 (pm 2) (tm statues remote 0 0) ((b) ")
    times = [int(t.split()[1]) for t in shows]
    assert times == sorted(times)
    # the rest of the line is the game log's show record: 22 players
    last = shows[-1]
    record = "(show 20" + last[last.index(") ((b)") + 1:]
    show = parse_show(record)
    assert [p.side for p in show.players].count("r") == 11


def test_a_remote_online_coach_on_its_port_is_heard_by_its_players(tmp_path: Path) -> None:
    import threading

    from tests.domains.soccer.net.helpers import RawPlayer, wait_for

    seen: dict = {"coach": [], "heard": []}

    def clients(gw) -> list:
        raw = RawPlayer(gw.ports[0])
        proc = client_process(gw.ports[0], team="statues", players=10)

        def player() -> None:
            wait_for(lambda: len(gw.remotes) >= 10)
            raw.connect()
            raw.send("(clang (ver 7 8))")
            while (text := raw.recv()) is not None and "time_over" not in text:
                if "online_coach" in text:
                    seen["heard"].append(text)
                if text == "(think)":
                    raw.send("(done)")

        def coach() -> None:  # at set-up, once its team exists: before kick-off
            wait_for(lambda: len(gw.remotes) >= 1)
            c = RawPlayer(gw.ports[2], init="(init remote (version 19))")
            seen["coach"].append(c.connect())
            c.send("(eye on)")
            c.send('(say (freeform "hello"))')
            c.send("(compression 10)")  # a coach's level over 9: an error (Coach::compression)
            c.send("(compression 3)")  # then deflated both ways
            seen["raw_coach"] = c
            while (text := c.recv()) is not None:
                seen["coach"].append(text)
                if text == "(think)":
                    c.send("(done)")

        for f in (player, coach):
            threading.Thread(target=f, daemon=True).start()
        return [proc]

    summary, _ = play_served(tmp_path, left="statues", half_time=3, clients=clients,
                             world={"kick_off_wait": 30})
    assert summary["metrics"]["cycles"] == 30
    coach = seen["coach"]
    assert coach[0] == "(init r ok)"
    assert "(ok eye on)" in coach and "(ok say)" in coach
    assert any(t.startswith("(see_global ") for t in coach) and "(think)" in coach
    assert "(error illegal_command_form)" in coach
    raw = seen["raw_coach"]
    at = coach.index("(ok compression 3)")
    levels = [level for level, _ in raw.datagrams]
    assert levels[at - 1] == -1 and set(levels[at:]) == {3}  # the ack plain, the rest deflated
    assert any(t.startswith("(see_global ") for t in coach[at + 1:]) and "(think)" in coach[at:]
    assert any(t.endswith(' online_coach_right (freeform "hello"))') for t in seen["heard"])
    assert summary["metrics"]["coach_messages_r"] == 1


def test_the_cpu_meter_hook_charges_a_remote_players_think_time(tmp_path: Path) -> None:
    """The hook for measured CPU: what ``cpu_meter`` reports between the sensation and
    the commands is the slot's think time (here a fake meter: 150 ms a reading for r3)."""
    from domains.soccer.net.gateway import Gateway
    from domains.soccer.net.serve import serve, serve_config
    from tests.domains.soccer.net.helpers import SHORT

    readings: dict[str, int] = {}

    def meter(slot: str) -> int:
        readings[slot] = readings.get(slot, 0) + (150_000_000 if slot == "r3" else 0)
        return readings[slot]

    gw = Gateway("127.0.0.1", (0, 0, 0), cpu_meter=meter, done_timeout_s=30.0)
    config = serve_config("statues", None, world={**SHORT, "half_time": 2, "kick_off_wait": 5,
                                                  "log_dir": str(tmp_path)},
                          remote_think={"mode": "measured"})
    proc = client_process(gw.ports[0], team="chasers")
    summary = serve(config, tmp_path, gw)
    proc.wait(timeout=30)
    think = summary["think"]
    assert think["r3"]["mode"] == "measured" and min(map(int, think["r3"]["histogram"])) >= 15
    assert think["r4"]["max_ticks"] == 0
    # r3 thinks 15 ticks a cycle: it starts a cycle every other step, the others every step
    assert think["r3"]["cycles"] < 0.6 * think["r4"]["cycles"]


def test_serve_refuses_a_taken_port_in_one_line(tmp_path: Path, capsys) -> None:
    import socket

    from mpades.cli import main

    taken = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    taken.bind(("127.0.0.1", 0))
    port = taken.getsockname()[1]
    try:
        code = main(["soccer", "serve", "--left", "base", "--port", str(port),
                     "--out", str(tmp_path / "out")])
    finally:
        taken.close()
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert err.startswith("mpades soccer: error: cannot bind 127.0.0.1 ports (") and "\n" not in err
    assert not (tmp_path / "out").exists()


def test_serve_coach_option_takes_a_name_and_params() -> None:
    """``serve --coach`` is parsed as ``match --coach`` is (``[SIDE=]NAME[:KEY=VALUE...]``):
    the in-process coach gets its name and params."""
    from domains.soccer.cli import _coaches
    from domains.soccer.net.serve import serve_config

    config = serve_config("statues", None, coaches=_coaches(["l=sayer:every=7"]))
    coaches = [a for a in config["agents"] if a["role"] == "coach" and a["name"] == "l-coach"]
    assert len(coaches) == 1
    assert coaches[0]["params"] == {"team": "statues", "every": 7}
