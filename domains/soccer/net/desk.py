"""The init ports: connecting players, online coaches, the trainer and monitors.

:class:`InitPorts` is the part of :class:`~domains.soccer.net.gateway.Gateway`
that answers what arrives on the player (6000), trainer (6001) and online-coach
(6002) ports, as ``Stadium::parsePlayerInit``, ``parseOnlineCoachInit``,
``parseCoachInit`` and ``parseMonitorInit`` do: each accepted client gets a
socket of its own (a new port) and the server's init sequence from it; what
is refused gets the server's ``(error ...)`` from the init port.  The trainer
(6001, only in coach mode) is a client of the gateway's own, not a slot: its
commands run just before each step (:meth:`InitPorts._run_trainer`), its
``see_global`` and ``(think)`` go out after it (:meth:`InitPorts._trainer_sees`).
It uses the gateway's sockets, slots and world (``_free``, ``remotes``,
``_by_addr``, ``world``, ``_sel``, ``_attach``, ``_drop``, ``_reply``,
``_new_socket``, ``_send``, ``_wait_done``).
"""

from __future__ import annotations

import selectors
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from domains.soccer.net import udp
from domains.soccer.params import ServerParams
from domains.soccer.protocol.commands import CommandError
from domains.soccer.protocol.connect import (
    CoachInit,
    PlayerInit,
    Reconnect,
    parse_online_coach_init,
    parse_player_init,
    parse_trainer_init,
)
from domains.soccer.server.stadium import ConnectError

if TYPE_CHECKING:
    from domains.soccer.server.world import SoccerWorld

#: the protocol versions whose messages the server writes (7 and older get positional lists)
MIN_VERSION, MAX_VERSION = 8.0, 19.0
ILLEGAL_FORM = "(error illegal_command_form)"


@dataclass
class Monitor:
    """A connected monitor: its own socket and the protocol version it asked for."""

    sock: socket.socket
    addr: tuple[str, int]
    version: float


class InitPorts:
    """What arrives on the init ports (a part of the gateway; see the module docstring)."""

    world: SoccerWorld | None
    _free: dict[str, list[str]]
    remotes: dict[str, Any]
    _by_addr: dict[tuple[str, int], Any]
    monitors: list[Monitor]
    _trainer: Any
    _init_socks: list[socket.socket]
    _sel: selectors.BaseSelector
    _feed: Any
    stats: Any
    log: Callable[[str], None]
    _attach: Callable[..., None]
    _drop: Callable[[Any], None]
    _reply: Callable[[socket.socket, tuple[str, int], str], None]
    _new_socket: Callable[[tuple[str, int]], socket.socket]
    mode: str
    _send: Callable[[Any, str], None]
    _wait_done: Callable[[Any], None]

    # ---- the init ports -----------------------------------------------------------------------

    def _on_player_port(self, sock: socket.socket, data: bytes, addr: tuple[str, int]) -> None:
        try:
            text = udp.decode(data)
        except udp.DatagramTooLong:
            self.stats.oversized += 1
            self._reply(sock, addr, ILLEGAL_FORM)
            return
        if text.startswith("(dispinit"):
            self._monitor_init(text, addr)
            return
        if addr in self._by_addr and self._by_addr[addr].kind == "player":
            self._reply(sock, addr, "(error only_init_allowed_on_init_port)")
            return
        try:
            init = parse_player_init(text)
        except CommandError as exc:
            self.stats.refused_inits += 1
            self._reply(sock, addr, exc.reply)
            return
        world = self.world
        if world is None:
            return  # not set up yet: the client sends its init again
        try:
            if isinstance(init, Reconnect):
                slot, msgs = world.reconnect_remote(init.team, init.unum)
                r = self.remotes[slot]
                self._drop(r)
                self._attach(slot, "player", r.key, addr, msgs)
                self.log(f"player {init.team} {init.unum} reconnected from {addr[0]}:{addr[1]}")
                return
            assert isinstance(init, PlayerInit)
            names = world.stadium.state.team_names if world.stadium is not None else ()
            if init.team not in names and all(names):
                raise ConnectError("(error no_more_team)")
            if not MIN_VERSION <= init.version < MAX_VERSION + 1 or not self._free["player"]:
                raise ConnectError("(error no_more_player_or_goalie_or_illegal_client_version)")
            slot = self._free["player"][0]
            key, msgs = world.connect_remote(slot, "player", init.team, version=init.version,
                                             goalie=init.goalie)
        except ConnectError as exc:
            self.stats.refused_inits += 1
            self._reply(sock, addr, exc.reply)
            return
        self._free["player"].pop(0)
        self._attach(slot, "player", key, addr, msgs)
        self.log(f"player {init.team} {key % 11 + 1} connected from {addr[0]}:{addr[1]} "
                 f"(version {init.version:g}{', goalie' if init.goalie else ''})")

    def _on_coach_port(self, sock: socket.socket, data: bytes, addr: tuple[str, int]) -> None:
        try:
            text = udp.decode(data)
            init = parse_online_coach_init(text)
        except udp.DatagramTooLong:
            self.stats.oversized += 1
            self._reply(sock, addr, ILLEGAL_FORM)
            return
        except CommandError as exc:
            self.stats.refused_inits += 1
            self._reply(sock, addr, exc.reply)
            return
        assert isinstance(init, CoachInit)
        world = self.world
        if world is None or world.stadium is None:
            return
        if not self._free["coach"] or init.version >= MAX_VERSION + 1:
            self.stats.refused_inits += 1
            self._reply(sock, addr, "(error said_too_many_coaches)" if not self._free["coach"]
                        else "(error illegal_client_version)")
            return
        # the slot of the coach's side: l-coach / r-coach (any free one for a new team)
        names = world.stadium.state.team_names
        side = "l" if names[0] == init.team else "r" if names[1] == init.team else None
        free = [s for s in self._free["coach"] if side is None or s.startswith(side)]
        if not free:
            self._reply(sock, addr, "(error said_too_many_coaches)")
            return
        try:
            key, msgs = world.connect_remote(free[0], "coach", init.team, version=init.version)
        except ConnectError as exc:
            self.stats.refused_inits += 1
            self._reply(sock, addr, exc.reply)
            return
        self._free["coach"].remove(free[0])
        self._attach(free[0], "coach", key, addr, msgs)
        self.log(f"online coach of {init.team} connected from {addr[0]}:{addr[1]}")

    def _on_trainer_port(self, sock: socket.socket, data: bytes, addr: tuple[str, int]) -> None:
        world = self.world
        try:
            text = udp.decode(data)
        except udp.DatagramTooLong:
            self.stats.oversized += 1
            self._reply(sock, addr, ILLEGAL_FORM)
            return
        if world is None or world.stadium is None or world.trainer is None:
            return
        sp: ServerParams = world.server_params
        if not (sp.coach or sp.coach_w_referee):
            self._reply(sock, addr, "(error connected_offline_coach_without_coach_mode)")
            return
        if self._trainer is not None and not self._trainer.gone:
            self._reply(sock, addr, "(error said_too_many_coaches)" if text.startswith("(init")
                        else "(error only_init_allowed_on_init_port)")
            return
        try:
            init = parse_trainer_init(text)
        except CommandError as exc:
            self._reply(sock, addr, exc.reply)
            return
        from domains.soccer.protocol import init_msgs

        st = world.stadium
        world.trainer.eye = False  # a new trainer starts with its eye off
        self._attach("trainer", "trainer", 0, addr, init_msgs.coach_init_sequence(
            None, init.version, st.params, st.player_params, st.types))
        self.log(f"trainer connected from {addr[0]}:{addr[1]}")

    def _run_trainer(self, world: SoccerWorld) -> None:
        """Before a step: the trainer's commands since the last one (in synch mode, with its
        eye on, once it sent ``(done)`` or its time is up), in the order they came."""
        t = self._trainer
        if t is None or world.trainer is None:
            return
        if self.mode == "synch" and not t.gone:
            self._wait_done(t)
        commands, t.inbox = t.inbox, []
        st = world.stadium
        for _, text in commands:
            if st is not None and st.rcl is not None:
                st.rcl.trainer(st.state, text)
            reply = world.trainer.execute(text)
            if reply and not t.gone:
                self._send(t, reply)

    def _trainer_sees(self, world: SoccerWorld) -> None:
        """After a step: ``see_global`` to the trainer if its eye is on, and ``(think)`` in
        synch mode (the next step waits for its ``(done)``)."""
        t = self._trainer
        if t is None or t.gone or world.trainer is None:
            return
        t.received, t.flooded = 0, False
        if world.trainer.eye:
            self._send(t, world.trainer.see_global())
            if self.mode == "synch":
                self._send(t, "(think)")
                t.done = not t.waited
                t.sent_at = time.monotonic()

    # ---- monitors -----------------------------------------------------------------------------

    def _monitor_init(self, text: str, addr: tuple[str, int]) -> None:
        from domains.soccer.net.monitor import monitor_init_messages, parse_dispinit

        version = parse_dispinit(text)
        world = self.world
        if version is None or world is None or world.stadium is None:
            self._reply(self._init_socks[0], addr, ILLEGAL_FORM)
            return
        sock = self._new_socket(addr)
        mon = Monitor(sock, addr, version)
        self.monitors.append(mon)
        self.stats.monitors += 1
        self._sel.register(sock, selectors.EVENT_READ, self._monitor_handler(mon))
        for msg in monitor_init_messages(world.stadium):
            self._reply(sock, addr, msg)
        self.log(f"monitor (version {version:g}) connected from {addr[0]}:{addr[1]}")

    def _monitor_handler(self, mon: Monitor) -> Callable[..., None]:
        def handle(sock: socket.socket, data: bytes, addr: tuple[str, int]) -> None:
            from domains.soccer.net.monitor import monitor_command

            world = self.world
            try:
                text = udp.decode(data)
            except udp.DatagramTooLong:
                self._reply(sock, addr, ILLEGAL_FORM)
                return
            if world is None or world.stadium is None:
                return
            if text.strip() == "(dispbye)":
                self._sel.unregister(sock)
                sock.close()
                self.monitors.remove(mon)
                return
            reply = monitor_command(world.stadium, text)
            if reply:
                self._reply(sock, addr, reply)
        return handle

    def _send_show(self, world: SoccerWorld) -> None:
        from domains.soccer.net.monitor import ShowFeed

        st = world.stadium
        assert st is not None
        if self._feed is None or self._feed.stadium is not st:
            self._feed = ShowFeed(st)
        text = self._feed.show()
        for mon in list(self.monitors):
            try:
                udp.send(mon.sock, text)
                self.stats.datagrams_out += 1
            except OSError:  # the monitor is gone
                self._sel.unregister(mon.sock)
                mon.sock.close()
                self.monitors.remove(mon)
