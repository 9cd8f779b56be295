"""``mpades soccer client TEAM``: one of our teams as UDP clients of a soccer server.

::

    mpades soccer client TEAM [--name NAME] [--host 127.0.0.1] [--port 6000] [--players N]
        [--version 19] [--seed N] [--timeout S]

Each player of ``TEAM`` (``base``, ``chasers``, ... or ``module:function``) is
its own UDP client, connected in unum order (``(init NAME (version 19)
[(goalie)])``, then talking to the port the reply came from), all in one
process.  A player collects what the server sends; in synch mode it thinks
at ``(think)``, sends its commands and ``(done)``; otherwise it thinks once
the cycle's messages are in (after ``sense_body``, when nothing more
waits).  It stops when the referee says ``time_over`` or the server has been
silent for ``--timeout`` seconds.  The same code plays against our server
and against rcssserver.
"""

from __future__ import annotations

import argparse
import selectors
import socket
import sys
import time
from typing import Any

import numpy as np

from domains.soccer.net import udp
from mpades.agent import AgentSetup, ThinkContext
from mpades.cli import UserError

INIT_TRIES = 5
INIT_WAIT_S = 2.0


class ClientError(RuntimeError):
    """The server refused a player or did not answer; the message is one line."""


def register(ssub: argparse._SubParsersAction) -> None:
    """Add ``client`` to ``mpades soccer``."""
    c = ssub.add_parser("client", help="one of our teams as UDP clients of a soccer server")
    c.add_argument("team", help="base, chasers, statues, ... or package.module:function")
    c.add_argument("--name", help="the team name sent in (init NAME) (default: TEAM)")
    c.add_argument("--host", default="127.0.0.1", help="the server's address")
    c.add_argument("--port", type=int, default=6000, help="the server's player port")
    c.add_argument("--players", type=int, default=11, metavar="N",
                   help="connect only the first N players (default 11)")
    c.add_argument("--version", type=float, default=19.0, help="protocol version (default 19)")
    c.add_argument("--seed", type=int, default=0, help="root seed of the players' streams")
    c.add_argument("--timeout", type=float, default=10.0, metavar="S",
                   help="stop after S seconds without a message from the server (default 10)")
    c.set_defaults(func=cmd_client)


class RemotePlayer:
    """One player: an agent of ours and its UDP socket."""

    def __init__(self, entry: dict[str, Any], team: str, seed: np.random.SeedSequence,
                 version: float) -> None:
        from mpades.config import agent_params
        from mpades.plugins import load_object

        cls = load_object(entry["type"])
        params = agent_params(cls, {**entry.get("params", {}), "team": team}, entry["name"])
        self.name = entry["name"]
        self.role = entry.get("role", "player")
        self.agent = cls(**params)
        rng = np.random.Generator(np.random.PCG64(seed))
        self.agent.setup(AgentSetup(self.name, self.role, params, rng, 0.01, seed))
        self.ctx = ThinkContext(self.name, rng, None)
        self.init = (f"(init {team} (version {version:g})"
                     f"{' (goalie)' if self.role == 'goalie' else ''})")
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.server: tuple[str, int] | None = None
        self.batch: list[str] = []
        self.synch = False
        self.cycles = 0
        self.finished = False

    def connect(self, addr: tuple[str, int]) -> None:
        """Send the init until the server answers (from the player's own port)."""
        self.sock.bind(("0.0.0.0" if addr[0] not in ("127.0.0.1", "localhost") else "127.0.0.1",
                        0))
        self.sock.settimeout(INIT_WAIT_S)
        for _ in range(INIT_TRIES):
            self.sock.sendto(udp.encode(self.init), addr)
            try:
                data, server = self.sock.recvfrom(udp.MAX_DATAGRAM + 1)
            except TimeoutError:
                continue
            text = udp.decode(data)
            if text.startswith("(error"):
                raise ClientError(f"{self.name}: the server refused {self.init}: {text}")
            self.server = server
            self.batch.append(text)
            self.sock.setblocking(False)
            return
        raise ClientError(f"{self.name}: no answer from {addr[0]}:{addr[1]} to {self.init} "
                          f"after {INIT_TRIES} tries")

    def receive(self, text: str) -> bool:
        """Take one message; returns whether it is time to think."""
        if text == "(think)":
            return True
        if text.startswith("(server_param") and "(synch_mode 1)" in text:
            self.synch = True
        if "referee time_over" in text:
            self.finished = True
        self.batch.append(text)
        return False

    def think(self) -> None:
        """Think on what came since the last cycle; send the commands (and ``(done)``)."""
        ctx = self.ctx
        ctx.actions.clear()
        ctx.offsets.clear()
        ctx.spent = 0
        ctx.now = self.cycles
        batch, self.batch = self.batch, []
        self.agent.think(ctx, batch)
        self.cycles += 1
        for action in ctx.actions:
            if isinstance(action, str):
                self._send(action)
        if self.synch:
            self._send("(done)")

    def _send(self, text: str) -> None:
        try:
            self.sock.sendto(udp.encode(text), self.server)
        except OSError:
            self.finished = True  # the server is gone


def play(team: str, *, name: str | None = None, host: str = "127.0.0.1", port: int = 6000,
         players: int = 11, version: float = 19.0, seed: int = 0, timeout_s: float = 10.0,
         log: Any = None) -> list[RemotePlayer]:
    """Connect ``players`` players of ``team`` to the server at ``host:port`` and play until
    time over (or ``timeout_s`` of silence); returns the players."""
    from domains.soccer.teams import team_agents

    name = name or team.rpartition(":")[2]
    entries = [e for e in team_agents(team, "l", name) if e.get("role") != "coach"][:players]
    seeds = np.random.SeedSequence(seed).spawn(len(entries))
    team_players = [RemotePlayer(e, name, s, version) for e, s in zip(entries, seeds,
                                                                       strict=True)]
    addr = (host, port)
    sel = selectors.DefaultSelector()
    try:
        for p in team_players:  # in unum order: the server numbers them as they connect
            p.connect(addr)
            sel.register(p.sock, selectors.EVENT_READ, p)
        heard = time.monotonic()
        while not all(p.finished for p in team_players):
            events = sel.select(min(timeout_s, 0.5))
            now = time.monotonic()
            if not events:
                if now - heard > timeout_s:
                    if log:
                        log(f"no message from the server for {timeout_s:g} s: stopping")
                    break
                continue
            heard = now
            for key, _ in events:
                _serve_player(key.data)
    finally:
        for p in team_players:
            p.sock.close()
        sel.close()
    return team_players


def _serve_player(p: RemotePlayer) -> None:
    """Read what waits for ``p``; think when its cycle is in."""
    got_body = False
    while True:
        try:
            data = p.sock.recv(udp.MAX_DATAGRAM + 1)
        except (BlockingIOError, InterruptedError):
            break
        except OSError:
            p.finished = True
            return
        text = udp.decode(data)
        if p.receive(text):
            p.think()
        elif text.startswith("(sense_body"):
            got_body = True
    if got_body and not p.synch:
        p.think()


def cmd_client(args: argparse.Namespace) -> int:
    from domains.soccer.teams import TeamError

    if not 1 <= args.players <= 11:
        raise UserError(f"--players must be 1..11, got {args.players}")

    def log(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    try:
        team_players = play(args.team, name=args.name, host=args.host, port=args.port,
                            players=args.players, version=args.version, seed=args.seed,
                            timeout_s=args.timeout, log=log)
    except (TeamError, ClientError) as exc:
        raise UserError(str(exc)) from None
    cycles = max((p.cycles for p in team_players), default=0)
    print(f"{args.name or args.team}: {len(team_players)} players, {cycles} cycles")
    return 0
