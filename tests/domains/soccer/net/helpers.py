"""Serving a game on free loopback ports, with our teams as client processes."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from domains.soccer.net import udp
from domains.soccer.net.gateway import Gateway
from domains.soccer.net.serve import serve, serve_config

#: a short game: one half of ``half_time`` seconds, no extra time
SHORT = {"nr_normal_halfs": 1, "nr_extra_halfs": 0}


def client_process(port: int, team: str = "base", name: str = "remote", players: int = 11,
                   seed: int = 0) -> subprocess.Popen:
    """``mpades soccer client TEAM`` as its own process."""
    cmd = [sys.executable, "-m", "mpades.cli", "soccer", "client", team, "--name", name,
           "--port", str(port), "--players", str(players), "--seed", str(seed), "--timeout", "60"]
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env={**os.environ, "PYTHONHASHSEED": "0"})


def play_served(out: Path, *, left: str = "base", half_time: int = 10,
                clients: Callable[[Gateway], list[Any]], world: dict[str, Any] | None = None,
                during: Callable[[Gateway], None] | None = None,
                **gateway: Any) -> tuple[dict[str, Any], list[Any]]:
    """Serve ``left`` in-process against remote clients (started by ``clients(gateway)``
    once the ports are bound); ``during`` runs in a thread while the game plays.
    Returns the summary and what ``clients`` returned (processes are waited for)."""
    # generous: a loaded machine must not make a client miss a cycle (that changes the game)
    gateway = {"connect_timeout_s": 120.0, "done_timeout_s": 30.0, **gateway}
    gw = Gateway("127.0.0.1", (0, 0, 0), **gateway)
    config = serve_config(left, None, mode=gw.mode,
                          world={**SHORT, "half_time": half_time, "log_dir": str(out),
                                 **(world or {})})
    started = clients(gw)
    helper = threading.Thread(target=during, args=(gw,), daemon=True) if during else None
    if helper is not None:
        helper.start()
    try:
        summary = serve(config, out, gw)
    finally:
        for c in started:
            if isinstance(c, subprocess.Popen):
                try:
                    c.wait(timeout=30)
                except subprocess.TimeoutExpired:
                    c.kill()
                    c.wait()
    if helper is not None:
        helper.join(timeout=10)
    return summary, started


def wait_for(cond: Callable[[], bool], timeout: float = 30.0) -> None:
    """Sleep in small steps until ``cond()`` holds (fails after ``timeout`` seconds)."""
    end = time.monotonic() + timeout
    while not cond():
        assert time.monotonic() < end, "timed out"
        time.sleep(0.01)


def rcl_lines(out: Path) -> list[str]:
    (path,) = out.glob("*.rcl")
    return path.read_text().splitlines()


class RawPlayer:
    """A player speaking the protocol by hand (stdlib sockets), for fault tests."""

    def __init__(self, port: int, team: str = "remote", version: int = 19) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(5)
        self.port = port
        self.init = f"(init {team} (version {version}))"
        self.server: tuple[str, int] | None = None
        self.received: list[str] = []

    def connect(self) -> str:
        self.sock.sendto(udp.encode(self.init), ("127.0.0.1", self.port))
        data, self.server = self.sock.recvfrom(65536)
        return udp.decode(data)

    def send(self, data: bytes | str) -> None:
        assert self.server is not None
        self.sock.sendto(data if isinstance(data, bytes) else udp.encode(data), self.server)

    def recv(self) -> str | None:
        try:
            data = self.sock.recv(65536)
        except (TimeoutError, OSError):
            return None
        text = udp.decode(data)
        self.received.append(text)
        return text
