"""Faults over real UDP: killed, garbled, flooding and silent clients never stop the game."""

from __future__ import annotations

import os
import signal
import socket
from pathlib import Path

from domains.soccer.net import udp
from domains.soccer.net.gateway import Gateway
from tests.domains.soccer.net.helpers import (
    RawPlayer,
    client_process,
    play_served,
    rcl_lines,
    wait_for,
)


def test_a_client_process_killed_mid_game_is_lost_and_the_game_completes(tmp_path: Path) -> None:
    procs: list = []

    def clients(gw: Gateway) -> list:
        procs.append(client_process(gw.ports[0], team="statues"))
        return procs

    def kill_mid_game(gw: Gateway) -> None:
        wait_for(lambda: gw.world is not None and gw.world.stadium is not None
              and gw.world.stadium.state.stoppage + gw.world.stadium.state.time >= 60)
        os.kill(procs[0].pid, signal.SIGKILL)

    summary, _ = play_served(tmp_path, left="statues", half_time=10, clients=clients,
                             during=kill_mid_game)
    assert procs[0].returncode == -signal.SIGKILL
    m = summary["metrics"]
    assert (summary["status"], m["cycles"], m["play_mode"]) == ("ok", 100, "time_over")
    lost = [ln for ln in rcl_lines(tmp_path) if "\tLost remote_" in ln]
    assert sorted(ln.split("\t")[1].split(":")[0] for ln in lost) == sorted(
        f"Lost remote_{u}" for u in range(1, 12))
    assert all(ln.endswith("its port is closed (the client is gone)") for ln in lost)
    assert m["net"]["lost"] == 11


def _raw_eleventh(gw: Gateway, behave, players: int = 10) -> list:
    """Ten statues in a client process, the eleventh player by hand in a thread."""
    import threading

    raw = RawPlayer(gw.ports[0])
    proc = client_process(gw.ports[0], team="statues", players=players)

    def run() -> None:
        wait_for(lambda: len(gw.remotes) >= players)
        behave(raw, raw.connect())

    threading.Thread(target=run, daemon=True).start()
    return [proc, raw]


def _unum(init_reply: str) -> int:
    return int(init_reply.split()[2])


def test_garbage_oversized_and_flooding_get_the_servers_errors(tmp_path: Path) -> None:
    seen: dict = {}

    def behave(raw: RawPlayer, reply: str) -> None:
        seen["unum"] = _unum(reply)
        thinks = 0
        while (text := raw.recv()) is not None:
            if "time_over" in text:
                return
            if text != "(think)":
                continue
            thinks += 1
            if thinks == 3:
                raw.send(b"(dash \xff\xfe garbage")
                raw.send(b"((((((")
                raw.send(b"(turn " + b"9" * 9000 + b")")  # more than the server's 8192 bytes
                raw.send("(kick 100 0)")
            if thinks == 5:
                for _ in range(200):
                    raw.send("(turn 1)")
            if thinks == 8:
                raw.send("(bye)")  # and never a (done) again: nobody waits for it
                return
            raw.send("(done)")

    summary, (proc, raw) = play_served(tmp_path, left="statues", half_time=10,
                                       clients=lambda gw: _raw_eleventh(gw, behave))
    m = summary["metrics"]
    assert (m["cycles"], m["play_mode"]) == (100, "time_over")
    assert raw.received.count("(error illegal_command_form)") >= 3  # 2 garbage, 1 oversized
    u = seen["unum"]
    rcl = rcl_lines(tmp_path)
    mine = [ln.split("\t")[1] for ln in rcl if f" remote_{u}: " in ln]
    assert f"Recv remote_{u}: " + "(" * 6 in mine
    assert any(ln.startswith(f"Recv remote_{u}: (dash ") and "garbage" in ln for ln in mine)
    assert any(ln.startswith(f"Refused remote_{u}: a datagram of more than 8192 bytes") for ln in mine)
    assert any(ln.startswith(f"Flood remote_{u}: more than 64 datagrams") for ln in mine)
    assert m["net"]["oversized"] == 1 and m["net"]["flooded"] > 0
    assert f"Recv remote_{u}: (bye)" in mine
    assert summary["lost"] == {} and m["net"]["lost"] == 0 and m["net"]["missed_cycles"] == 0


def test_a_client_that_never_sends_done_misses_cycles_then_is_not_waited_for(
        tmp_path: Path) -> None:
    seen: dict = {}

    def behave(raw: RawPlayer, reply: str) -> None:
        seen["unum"] = _unum(reply)
        while (text := raw.recv()) is not None and "time_over" not in text:
            pass  # reads everything, never answers

    summary, _ = play_served(tmp_path, left="statues", half_time=10,
                             clients=lambda gw: _raw_eleventh(gw, behave),
                             done_timeout_s=0.05, max_missed=5)
    m = summary["metrics"]
    assert (m["cycles"], m["play_mode"]) == (100, "time_over")
    assert m["net"]["missed_cycles"] == 5
    u = seen["unum"]
    missed = [ln.split("\t")[1] for ln in rcl_lines(tmp_path) if f"Missed remote_{u}:" in ln]
    assert len(missed) == 5
    assert missed[0] == f"Missed remote_{u}: no (done) within 50 ms"
    assert missed[-1].endswith("5 cycles in a row: no longer waited for")


def test_init_port_errors_and_reconnect(tmp_path: Path) -> None:
    seen: dict = {}

    def ask(text: str | bytes) -> str:
        s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        s.settimeout(5)
        s.sendto(text if isinstance(text, bytes) else udp.encode(text), ("127.0.0.1", port[0]))
        reply = udp.decode(s.recvfrom(65536)[0])
        s.close()
        return reply

    def behave(raw: RawPlayer, reply: str) -> None:
        u = seen["unum"] = _unum(reply)
        seen["errors"] = [ask(t) for t in ("(init bad!name)", "(init )", "(move 1 2)",
                                           "(init third (version 19))",
                                           "(init remote (version 5))", b"x" * 9000,
                                           "(reconnect chasers 3)", "(reconnect remote 12)")]
        raw.sock.sendto(udp.encode("(dash 10)"), ("127.0.0.1", port[0]))  # a client, on 6000
        seen["only_init"] = None
        while seen["only_init"] is None and (text := raw.recv()) is not None:
            if text.startswith("(error only_init"):  # from the init port, any time
                seen["only_init"] = text
            if text == "(think)":
                raw.send("(done)")
        # a new socket takes the player over before kick-off
        new = RawPlayer(port[0])
        new.init = f"(reconnect remote {u})"
        seen["reconnect"] = new.connect()
        while (text := new.recv()) is not None:
            if text == "(think)":
                new.send("(done)")
            if "referee play_on" in text and "during_play" not in seen:
                seen["during_play"] = ask(f"(reconnect remote {u})")
            if "time_over" in text:
                return

    port: list[int] = []

    def clients(gw: Gateway) -> list:
        port.append(gw.ports[0])
        return _raw_eleventh(gw, behave)

    # chasers kick off, so the game gets to play_on
    summary, _ = play_served(tmp_path, left="chasers", half_time=10, clients=clients,
                             world={"kick_off_wait": 60})
    assert summary["metrics"]["cycles"] == 100
    assert summary["metrics"]["net"]["internal_errors"] == 0
    assert seen["errors"] == [
        "(error illegal_teamname_or_too_long_teamname)", "(error illegal_teamname)",
        "(error unknown_command)", "(error no_more_team)",
        "(error no_more_player_or_goalie_or_illegal_client_version)",
        "(error illegal_command_form)",
        "(error no_such_team_or_player)",  # ours, in-process: not to be taken over
        "(error no_such_team_or_player)"]
    assert seen["only_init"] == "(error only_init_allowed_on_init_port)"
    assert seen["reconnect"] == "(reconnect r before_kick_off)"
    assert seen["during_play"] == "(error cannot_reconnect_while_playon)"
    u = seen["unum"]
    assert f"Recv remote_{u}: (reconnect remote {u})" in [
        ln.split("\t")[1] for ln in rcl_lines(tmp_path)]
