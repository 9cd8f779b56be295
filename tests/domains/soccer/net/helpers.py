"""Serving a game on free loopback ports, with our teams as client processes."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import threading
import time
import zlib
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
    """A client speaking the protocol by hand (stdlib sockets and zlib), for fault tests: a
    player, or with ``init`` any client (the trainer's ``(init (version 19))``...).

    It compresses as the reference's rcssclient does, written here from the protocol with
    zlib alone: from a received ``(ok compression N)`` on (N >= 0) every datagram it sends
    is deflated at level N and sync-flushed, every one it receives is inflated on its own."""

    def __init__(self, port: int, team: str = "remote", version: int = 19,
                 init: str | None = None) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.sock.bind(("127.0.0.1", 0))
        self.sock.settimeout(5)
        self.port = port
        self.init = init or f"(init {team} (version {version}))"
        self.server: tuple[str, int] | None = None
        self.received: list[str] = []
        self.level = -1  # compression acknowledged by the server (-1: plain)
        #: (level it was read at, the datagram) for each datagram received
        self.datagrams: list[tuple[int, bytes]] = []

    def connect(self) -> str:
        self.sock.sendto(udp.encode(self.init), ("127.0.0.1", self.port))
        data, self.server = self.sock.recvfrom(65536)
        return udp.decode(data)

    def send(self, data: bytes | str) -> None:
        """Send text (NUL-terminated, deflated while compressing) or raw bytes as they are."""
        assert self.server is not None
        if isinstance(data, str):
            data = data.encode("latin-1") + b"\0"
            if self.level >= 0:
                z = zlib.compressobj(self.level)
                data = z.compress(data) + z.flush(zlib.Z_SYNC_FLUSH)
        self.sock.sendto(data, self.server)

    def recv(self) -> str | None:
        try:
            data = self.sock.recv(65536)
        except (TimeoutError, OSError):
            return None
        self.datagrams.append((self.level, data))
        if self.level >= 0:
            data = zlib.decompressobj().decompress(data)
        text = data.split(b"\0", 1)[0].decode("latin-1")
        self.received.append(text)
        if text.startswith("(ok compression "):
            self.level = int(text[len("(ok compression "):-1])
        return text
