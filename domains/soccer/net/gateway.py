"""The UDP gateway: remote clients as agents of the soccer world.

A client that connects over UDP is an ordinary mpades agent of the
:class:`~domains.soccer.server.world.SoccerWorld` in a slot of the run
config (``host = "external"``, ``params.remote = true``), so the same
stadium, referee, logs and digest apply as for in-process agents.
:class:`Gateway` is both the kernel's host of those agents and the world's
``gateway``:

* **Connecting.**  ``(init TEAM (version V)[ (goalie)])`` on the player port
  (6000), the online coach's ``(init TEAM (version V))`` on 6002 and the
  trainer's ``(init (version V))`` on 6001 are answered from a new socket per
  client (its own port), as the server does; the client is connected into
  the next free slot of its kind.  At set-up the world waits until every
  player slot is taken (or ``connect_timeout_s`` is up); later inits are
  served once per step.  ``(reconnect TEAM UNUM)`` (not in play_on) gives a
  player slot a new client.  Messages other than an init to an init port get
  the server's errors (``only_init_allowed_on_init_port`` for a known client).
* **A cycle.**  A slot's sensation (the server's messages) goes out as
  datagrams, one per message, NUL-terminated; in ``synch`` mode followed by
  ``(think)``.  The commands the client sends are the cycle's actions; in
  ``synch`` mode the cycle ends at its ``(done)`` -- or after
  ``done_timeout_s`` (the server's 1250 ms), which counts as a missed cycle,
  is written to the ``.rcl`` (``Missed TEAM_UNUM: ...``), and after
  ``max_missed`` missed cycles in a row the client is no longer waited for
  (until it sends ``(done)`` again).  In ``realtime`` mode the kernel paces
  the run (``realtime = 1.0`` in the run config: steps 100 ms apart on the
  wall clock) and a cycle takes what arrived within 95 % of ``cycle_s``.  Commands that come later belong
  to the next cycle: they act a cycle late, as on the server.
* **The trainer** (6001, coach mode only) is no slot: its commands wait for
  the next step and run just before it, in order, after the players'.  With
  its ``(eye on)`` it is sent ``see_global`` after every step and, in synch
  mode, ``(think)``; the step waits for its ``(done)`` as for a player's.
* **Faults.**  A client whose port is closed (killed: loopback answers
  "unreachable") is gone: the ``.rcl`` gets ``Lost TEAM_UNUM: REASON``, its
  body stays on the pitch, and it is no longer waited for.  Datagrams longer
  than the server's 8192-byte buffer get ``(error illegal_command_form)``, as
  does garbage (the stadium's parser answers); more than ``max_datagrams``
  in one cycle are dropped and counted (``Flood`` in the ``.rcl``, once per
  cycle).  Nothing received is ever executed: it is text for the command
  parser.  The gateway binds only the host it is given (loopback by default).
* **Compression.**  A client's ``(compression N)`` is answered by the stadium
  (the trainer's by the trainer); the gateway sees the ``(ok compression N)``
  it sends, and from then on deflates every datagram to that client and inflates
  every datagram from it, each on its own (:mod:`domains.soccer.net.udp`); a
  datagram that does not inflate gets ``(error illegal_command_form)``
  (``not_inflated`` in the counts, ``Refused`` in the ``.rcl``).
* **Monitors.**  ``(dispinit version V)`` on the player port gets the
  parameters and then the monitor protocol's ``(show ...)`` after every step
  (``(dispstart)`` kicks off, ``(dispbye)`` leaves).

**Think time** (the hook for measured CPU, see ``domains/soccer/net/cpu.py``):
``cpu_meter(slot)`` -- if given -- returns the CPU nanoseconds the client of
``slot`` has used so far (its process and children), or ``None``.  It is read
when the sensation goes out, at each command and at ``(done)``; the
differences are the cycle's CPU time and each action's offset, which the
slot's think clock turns into ticks (``think = { mode = "measured" }``).  With
the default declared clock (0 ticks) the CPU time is reported but not
charged, and a synch game's digest depends only on what the clients send.
Wiring it: ``Gateway(..., cpu_meter=meter)`` and
``serve_config(..., remote_think={"mode": "measured", "cpu_scale": 1.0})``.
"""

from __future__ import annotations

import selectors
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from domains.soccer.net import udp
from domains.soccer.net.desk import ILLEGAL_FORM, InitPorts, Monitor
from mpades.agent import Agent, ThinkContext
from mpades.config import ConfigError
from mpades.hosts import store_result

if TYPE_CHECKING:
    from domains.soccer.server.world import SoccerWorld
    from mpades.agent_state import AgentState

MODES = ("synch", "realtime")
#: realtime mode: the share of a cycle whose commands still act in the next step
REALTIME_WINDOW = 0.95


class RemoteClient(Agent):
    """The agent type of a remote client's slot: it thinks on the client's machine, reached
    through the :class:`Gateway` (``host = "external"``), never in this process."""

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        raise RuntimeError("a remote client's slot thinks over the network (host 'external')")


@dataclass
class Remote:
    """One connected client: its socket, its slot and its current cycle."""

    slot: str
    kind: str  # "player" | "coach" | "trainer"
    sock: socket.socket
    addr: tuple[str, int]
    key: int  # the player's index, or the coach's side
    #: commands received since the last result, each with the CPU ns used when it came
    inbox: list[tuple[int, str]] = field(default_factory=list)
    cpu_start: int = 0
    sent_at: float = 0.0
    done: bool = False
    missed: int = 0
    waited: bool = True
    gone: str | None = None
    received: int = 0  # datagrams in this cycle
    flooded: bool = False
    #: the compression level its ``(ok compression N)`` set (``udp.PLAIN``: none)
    level: int = udp.PLAIN


@dataclass
class GatewayStats:
    """What the gateway counted (reported in the summary's metrics as ``net``)."""

    datagrams_in: int = 0
    datagrams_out: int = 0
    oversized: int = 0
    not_inflated: int = 0
    flooded: int = 0
    missed_cycles: int = 0
    lost: int = 0
    refused_inits: int = 0
    monitors: int = 0
    internal_errors: int = 0


class Gateway(InitPorts):
    """The network side of one game; see the module docstring.

    ``host`` is the address every socket binds to; ``ports`` the player, trainer
    and online-coach ports (0: any free one, see :attr:`ports` after binding).
    """

    def __init__(self, host: str = "127.0.0.1", ports: tuple[int, int, int] = (6000, 6001, 6002),
                 *, mode: str = "synch", done_timeout_s: float = 1.25, max_missed: int = 20,
                 connect_timeout_s: float = 60.0, cycle_s: float = 0.1,
                 max_datagrams: int = 64,
                 cpu_meter: Callable[[str], int | None] | None = None,
                 log: Callable[[str], None] | None = None) -> None:
        if mode not in MODES:
            raise ValueError(f"mode must be one of {', '.join(MODES)}, got {mode!r}")
        self.host = host
        self.mode = mode
        self.done_timeout_s = done_timeout_s
        self.max_missed = max_missed
        self.connect_timeout_s = connect_timeout_s
        self.cycle_s = cycle_s
        self.max_datagrams = max_datagrams
        self.cpu_meter = cpu_meter
        #: checked while waiting for players: a message ends the wait as a ConfigError
        self.abort_wait: Callable[[], str | None] | None = None
        self.log = log or (lambda line: None)
        self.stats = GatewayStats()
        self._sel = selectors.DefaultSelector()
        self._init_socks: list[socket.socket] = []
        self.world: SoccerWorld | None = None
        self._states: dict[str, AgentState] = {}
        self._free: dict[str, list[str]] = {"player": [], "coach": []}
        self.remotes: dict[str, Remote] = {}
        self._by_addr: dict[tuple[str, int], Remote] = {}
        self.monitors: list[Monitor] = []
        self._trainer: Remote | None = None  # the trainer on 6001: not a slot
        self._feed: Any = None  # the monitors' ShowFeed, made when the first one connects
        self._closing = False  # the game is over
        try:
            for port, handler in zip(ports, (self._on_player_port, self._on_trainer_port,
                                             self._on_coach_port), strict=True):
                sock = udp.open_socket(host, port)
                self._init_socks.append(sock)
                self._sel.register(sock, selectors.EVENT_READ, handler)
        except OSError:
            self.shutdown()
            raise
        #: the bound (player, trainer, online coach) ports
        self.ports = tuple(s.getsockname()[1] for s in self._init_socks)

    # ---- the kernel's host --------------------------------------------------------------------

    def start(self, agents: list[AgentState], seed: int, tick_seconds: float) -> None:
        """The slots: player slots in config order, then coach slots."""
        for st in agents:
            self._states[st.name] = st
            kind = "coach" if st.role == "coach" else "player"
            self._free[kind].append(st.name)

    def submit(self, state: AgentState, t: int, sensation: Any, woken: bool, sent: int) -> None:
        """Send the slot's messages to its client (then ``(think)`` in synch mode)."""
        state.cycle.ready = False  # the result is collected when the engine needs it
        r = self.remotes.get(state.name)
        if r is None or r.gone:
            return
        # read before sending: the client starts thinking as the first datagram arrives
        r.cpu_start = self._cpu(r)
        for msg in sensation or ():
            self._send(r, msg)
        world = self.world
        eye = True
        if r.kind == "coach" and world is not None and world.stadium is not None:
            client = world.stadium.coaches.get(r.key)
            eye = bool(client and client.eye)
        if self.mode == "synch" and eye:
            self._send(r, "(think)")
        r.done = not (self.mode == "synch" and eye and r.waited)
        r.sent_at = time.monotonic()
        r.received = 0
        r.flooded = False

    def collect(self, state: AgentState) -> None:
        """The slot's cycle: the commands until ``(done)`` (synch) or within the cycle."""
        r = self.remotes.get(state.name)
        if r is not None and not r.gone:
            if self.mode == "synch":
                self._wait_done(r)
            else:
                left = r.sent_at + self.cycle_s * REALTIME_WINDOW - time.monotonic()
                if left > 0:
                    self._pump_until(time.monotonic() + left)
            self._pump(0)
        if r is None:
            store_result(state, [], [], 0, 0)
            return
        cpu = (self._cpu(r) - r.cpu_start) if self.cpu_meter else 0
        actions = [(max(c - r.cpu_start, 0), 0, text) for c, text in r.inbox]
        r.inbox = []
        store_result(state, actions, [], max(cpu, 0), 0)

    def close(self) -> None:
        """The kernel's host closes: nothing to do yet (the world still says goodbye;
        :meth:`shutdown` closes the sockets)."""

    def shutdown(self) -> None:
        """Close every socket."""
        for r in self.remotes.values():
            r.sock.close()
        for m in self.monitors:
            m.sock.close()
        if self._trainer is not None:
            self._trainer.sock.close()
        for sock in self._init_socks:
            sock.close()
        self._sel.close()

    # ---- the world's gateway ------------------------------------------------------------------

    def accept(self, world: SoccerWorld, slots: list[str]) -> None:
        """At set-up: serve inits until every player slot is taken (or time is up)."""
        self.world = world
        end = time.monotonic() + self.connect_timeout_s
        while self._free["player"] and time.monotonic() < end:
            why = self.abort_wait() if self.abort_wait is not None else None
            if why:  # e.g. a launched team's command failed: nobody will come
                raise ConfigError(why)
            self._pump(min(0.5, max(end - time.monotonic(), 0)))
        if self._free["player"]:
            self.log(f"{len(self._free['player'])} player slots still free after "
                     f"{self.connect_timeout_s:g} s: kicking off without them")

    def service(self, world: SoccerWorld) -> None:
        """Once per step, before it: serve what waits on every socket, then run the
        trainer's commands of the cycle (:meth:`InitPorts._run_trainer`)."""
        self.world = world
        self._pump(0)
        self._run_trainer(world)

    def after_step(self, world: SoccerWorld) -> None:
        """After a step: the monitors' ``show``; the trainer's ``see_global`` if its eye is
        on (:meth:`InitPorts._trainer_sees`)."""
        if self.monitors:
            self._send_show(world)
        self._trainer_sees(world)

    def farewell(self, world: SoccerWorld, pending: dict[str, list[Any]]) -> None:
        """The game is over: send what the last step left for each remote client (a client
        that stops at ``time_over`` may close its port meanwhile: it is not lost)."""
        self._closing = True
        for slot, msgs in pending.items():
            r = self.remotes.get(slot)
            if r is not None and not r.gone:
                for msg in msgs:
                    self._send(r, msg)

    def metrics(self) -> dict[str, int]:
        """The gateway's counts (:class:`GatewayStats`) as a mapping."""
        return dict(vars(self.stats))

    # ---- sockets ------------------------------------------------------------------------------

    def _cpu(self, r: Remote) -> int:
        if self.cpu_meter is None or r.kind == "trainer":
            return 0
        value = self.cpu_meter(r.slot)
        return int(value) if value is not None else 0

    def _pump_until(self, end: float) -> None:
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return
            self._pump(left)

    def _pump(self, timeout: float) -> None:
        """Wait up to ``timeout`` seconds for datagrams and handle all that are there."""
        for key, _ in self._sel.select(timeout):
            sock = key.fileobj
            for _ in range(self.max_datagrams + 1):  # bounded: a flood cannot starve the rest
                try:
                    got = udp.receive(sock)  # type: ignore[arg-type]
                except ConnectionRefusedError:
                    self._gone(key.data, "its port is closed (the client is gone)")
                    break
                except OSError:
                    break
                if got is None:
                    break
                self.stats.datagrams_in += 1
                try:
                    key.data(sock, *got)
                except Exception as exc:  # a bug here must not stop the game: say it, go on
                    self.stats.internal_errors += 1
                    self.log(f"error handling a datagram from {got[1][0]}:{got[1][1]}: "
                             f"{type(exc).__name__}: {exc}")

    def _send(self, r: Remote, text: str) -> None:
        """Send ``text`` to ``r`` at its compression level; an ``(ok compression N)`` goes at
        the level before it, and sets the level of what follows, both ways."""
        try:
            udp.send(r.sock, text, level=r.level)
            self.stats.datagrams_out += 1
            level = udp.compression_ack(text)
            if level is not None:
                r.level = level
        except ConnectionRefusedError:
            self._gone(r, "its port is closed (the client is gone)")
        except OSError as exc:
            self._gone(r, f"cannot send to it: {exc.strerror or exc}")

    def _reply(self, sock: socket.socket, addr: tuple[str, int], text: str) -> None:
        try:
            udp.send(sock, text, addr)
            self.stats.datagrams_out += 1
        except OSError:
            pass  # an init port's reply to a client that is already gone

    def _new_socket(self, addr: tuple[str, int]) -> socket.socket:
        """The client's own socket: a new port, connected to the client (so only its
        datagrams arrive, and a closed client port shows as ``ConnectionRefusedError``)."""
        sock = udp.open_socket(self.host, 0)
        sock.connect(addr)
        return sock

    # ---- clients ------------------------------------------------------------------------------

    def _attach(self, slot: str, kind: str, key: int, addr: tuple[str, int],
                msgs: list[str]) -> None:
        """Give a new client its socket and send it ``msgs``: into ``slot``, or as the
        trainer (``kind`` "trainer": not a slot, not waited for until its eye is on)."""
        sock = self._new_socket(addr)
        r = Remote(slot, kind, sock, addr, key)
        if kind == "trainer":
            if self._trainer is not None:  # the one before is gone (unregistered then)
                self._trainer.sock.close()
            r.done = True
            self._trainer = r
        else:
            self.remotes[slot] = r
            self._by_addr[addr] = r
        self._sel.register(sock, selectors.EVENT_READ, self._client_handler(r))
        for msg in msgs:
            self._send(r, msg)

    def _drop(self, r: Remote) -> None:
        """Forget ``r``'s socket (its slot gets a new client)."""
        r.gone, r.done = "replaced by a reconnect", True  # a cycle waiting for it ends
        try:
            self._sel.unregister(r.sock)
        except (KeyError, ValueError):
            pass
        r.sock.close()
        self._by_addr.pop(r.addr, None)

    def _client_handler(self, r: Remote) -> Callable[..., None]:
        def handle(sock: socket.socket, data: bytes, addr: tuple[str, int]) -> None:
            self._on_client(r, data)
        handle.remote = r  # type: ignore[attr-defined]
        return handle

    def _on_client(self, r: Remote, data: bytes) -> None:
        if r.gone:
            return
        r.received += 1
        flood = r.received > self.max_datagrams
        try:
            text = udp.decode(data, r.level)
        except (udp.DatagramTooLong, udp.NotDeflated) as exc:
            if flood:
                text = ""
            else:
                if isinstance(exc, udp.NotDeflated):
                    self.stats.not_inflated += 1
                else:
                    self.stats.oversized += 1
                assert self.world is not None
                self.world.remote_note(r.slot, "Refused", f"{exc}; answered {ILLEGAL_FORM}")
                self._send(r, ILLEGAL_FORM)
                return
        if flood:
            if text.strip() == "(done)":  # costs nothing: the cycle still ends
                r.done = True
                return
            self.stats.flooded += 1
            if not r.flooded:
                r.flooded = True
                assert self.world is not None
                self.world.remote_note(r.slot, "Flood", f"more than {self.max_datagrams} "
                                       "datagrams in one cycle; the rest of the cycle is dropped")
            return
        if text.strip() == "(done)":
            r.done = True
            if not r.waited:
                r.waited = True
                r.missed = 0
            return
        r.inbox.append((self._cpu(r), text))
        # the stadium takes the player off: nobody to wait for (a trainer's is an unknown command)
        if text.strip() == "(bye)" and r.kind != "trainer":
            r.gone, r.done = "said (bye)", True
            self._sel.unregister(r.sock)
            self.log(f"{r.slot}: said (bye)")

    def _wait_done(self, r: Remote) -> None:
        """Synch mode: serve the sockets until ``r`` sent ``(done)`` (or is gone), at most
        ``done_timeout_s`` after its ``(think)``; past that it missed the cycle."""
        deadline = r.sent_at + self.done_timeout_s
        while not r.done and not r.gone:
            left = deadline - time.monotonic()
            if left <= 0:
                self._missed(r)
                return
            self._pump(left)

    def _missed(self, r: Remote) -> None:
        """No ``(done)`` within the timeout: a missed cycle."""
        self.stats.missed_cycles += 1
        r.missed += 1
        world = self.world
        assert world is not None
        reason = f"no (done) within {self.done_timeout_s * 1000:g} ms"
        if r.missed >= self.max_missed:
            r.waited = False
            reason += f", {r.missed} cycles in a row: no longer waited for"
        world.remote_note(r.slot, "Missed", reason)
        self.log(f"{r.slot}: missed a cycle ({reason})")

    def _gone(self, handler_or_remote: Any, reason: str) -> None:
        r = handler_or_remote if isinstance(handler_or_remote, Remote) else getattr(
            handler_or_remote, "remote", None)
        if r is None or r.gone or self._closing:
            return
        r.gone = reason
        r.done = True
        self.stats.lost += 1
        try:
            self._sel.unregister(r.sock)
        except (KeyError, ValueError):
            pass
        if self.world is not None:
            self.world.remote_note(r.slot, "Lost", reason)
        self.log(f"{r.slot}: lost: {reason}")
