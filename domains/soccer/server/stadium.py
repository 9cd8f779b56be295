"""The stadium: one soccer game, independent of how clients reach it.

:class:`Stadium` owns the game state and the server's modules (physics,
referee, vision, hearing, logs) and does what rcssserver's ``Stadium`` does:
it connects players and coaches, takes their command strings as they arrive,
runs one simulation step (``Stadium::step`` of ``rcssserver19.md`` §3), and
produces what each client is sent after the step.  The mpades world
(:mod:`domains.soccer.server.world`) drives it on the kernel's clock; the UDP
gateway can drive it from sockets.

What a client is sent is a list of messages, each either the server's text
(``protocol="text"``) or the same content as structured data
(``protocol="data"``, see :mod:`domains.soccer.protocol.parse`).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from datetime import datetime
from time import thread_time
from typing import Any

import numpy as np

from domains.soccer.clang.channel import ChannelLimits, CoachChannel
from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.protocol import init_msgs, render
from domains.soccer.protocol.parse import parse
from domains.soccer.rcg import RcgWriter
from domains.soccer.rcl import RclWriter
from domains.soccer.server import hetero, online_coach
from domains.soccer.server.audio import Audio
from domains.soccer.server.body import sense_bodies
from domains.soccer.server.field import PLAYMODE_BY_NAME, STOPPAGE_MODES, PlayMode
from domains.soccer.server.online_coach import OnlineCoachDesk
from domains.soccer.server.physics import Physics
from domains.soccer.server.player_desk import PlayerDesk
from domains.soccer.server.referee import Referee
from domains.soccer.server.state import (
    GOALIE,
    LEFT,
    N_PLAYERS,
    N_TEAM,
    RIGHT,
    SIDES,
    STAND,
    UNUMS,
    GameState,
    player_index,
    side_char,
)
from domains.soccer.server.stats import GameStats
from domains.soccer.server.vision import Vision

TEAM_NAME_CHARS = frozenset("+-_abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789")


class ConnectError(ValueError):
    """A client the server refuses; ``reply`` is the server's ``(error ...)`` text."""

    def __init__(self, reply: str) -> None:
        super().__init__(reply)
        self.reply = reply


@dataclass
class Client:
    """A connected player or coach: who it is and what it is waiting to be sent."""

    kind: str  # "player" | "coach"
    side: int
    index: int  # player index, or -1 for a coach
    version: float
    protocol: str = "text"
    outbox: list[Any] = field(default_factory=list)
    clang: tuple[int, int] | None = None
    eye: bool = False  # online coach: see_global every cycle
    #: a scenario's player: its commands come from the script, nobody reads what it is sent
    silent: bool = False


class Stadium(PlayerDesk, OnlineCoachDesk):
    """One game: state, rules, senses and logs.  See the module docstring."""

    def __init__(
        self,
        params: ServerParams | None = None,
        player_params: PlayerParams | None = None,
        *,
        rng: np.random.Generator | None = None,
        log_dir: str | None = None,
        channel_limits: ChannelLimits | None = None,
    ) -> None:
        self.params = params or ServerParams()
        self.player_params = player_params or PlayerParams()
        root = rng if rng is not None else np.random.default_rng(0)
        # Independent streams: vision draws never change the game's physics.
        type_rng, physics_rng, referee_rng, vision_rng, audio_rng = root.spawn(5)
        self.state = GameState()
        # The player params then carry the seed of the types, as the server reports it.
        self.player_params, self.types = hetero.player_types_for_game(
            self.params, self.player_params, type_rng)
        for i in range(22):
            hetero.apply_type(self.state, i, self.types[0])
        # Physics and referee call each other (touch hooks, recovery, collisions).
        self.referee = Referee(
            self.params, self.state, referee_rng,
            enabled=not self.params.coach or self.params.coach_w_referee,
            recover=lambda i: self.physics.recover_all(i),
            on_first_kick_off=self._assign_types,
            collisions=lambda: self.physics.collisions(),
            on_half_time=self._turn_wind,
        )
        self.physics = Physics(self.params, self.state, physics_rng, self.referee)
        self.vision = Vision(self.params, self.state, vision_rng)
        self.audio = Audio(self.params, self.state, audio_rng)
        limits = channel_limits or online_coach.channel_limits(self.params)
        self.channels = {LEFT: CoachChannel(limits), RIGHT: CoachChannel(limits)}
        self.players: dict[int, Client] = {}
        self.coaches: dict[int, Client] = {}
        self.subs_done = {LEFT: 0, RIGHT: 0}
        self.substituted: set[int] = set()
        #: substitutions to each type after the first kick-off (Team::ptypeUsedCount)
        self.type_used: dict[int, Counter[int]] = {LEFT: Counter(), RIGHT: Counter()}
        self.rcg: RcgWriter | None = None
        self.rcl: RclWriter | None = None
        self.log_paths: list[str] = []
        if log_dir is not None:
            self.open_logs(log_dir)
        self.stats: Counter[str] = Counter()
        self.game_stats = GameStats(self.params.ball_decay, self.params.goal_width)
        #: wall seconds spent per part (physics, referee, vision, messages, logs), for benchmarks
        self.timing: dict[str, float] = dict.fromkeys(
            ("physics", "referee", "vision", "messages", "logs"), 0.0)
        self._kicked_off = False
        self._step_flags = self.state.flags.copy()
        self._last_mode = self.state.play_mode

    def open_logs(self, log_dir: str) -> None:
        """Start the game's logs as the server writes them (``game_logging``, ``text_logging``)
        in ``log_dir``.  Without a log folder (tests, sweeps) nothing is written."""
        p = self.params
        start = datetime.now()  # one date for both logs' names, as the server's logger
        if p.game_logging and self.rcg is None:
            self.rcg = RcgWriter(log_dir, p, self.player_params, self.types, start_time=start)
        if p.text_logging and self.rcl is None:
            self.rcl = RclWriter(log_dir, p, start_time=start)

    # ---- connecting ---------------------------------------------------------------------

    def _team_side(self, team: str) -> int:
        if not team or len(team) > 15 or not set(team) <= TEAM_NAME_CHARS:
            raise ConnectError("(error illegal_teamname)")
        names = self.state.team_names
        for side, k in ((LEFT, 0), (RIGHT, 1)):
            if names[k] == team:
                return side
        for side, k in ((LEFT, 0), (RIGHT, 1)):
            if names[k] is None:
                names[k] = team
                return side
        raise ConnectError("(error no_more_team)")

    def connect_player(self, team: str, *, goalie: bool = False, version: float = 19,
                       protocol: str = "text", unum: int | None = None,
                       silent: bool = False) -> int:
        """Connect a player as ``(init TEAM (version V)[ (goalie)])``; returns its index.

        Unums follow the order of connection within the team, as on the server,
        unless ``unum`` asks for one (as ``(reconnect TEAM UNUM)`` does).
        """
        side = self._team_side(team)
        taken = [i for i in self.players if (i < N_TEAM) == (side == LEFT)]
        if len(taken) >= N_TEAM or (goalie and any(self.state.goalie[i] for i in taken)):
            raise ConnectError("(error no_more_player_or_goalie_or_illegal_client_version)")
        if unum is None:
            unum = next(u for u in range(1, N_TEAM + 1) if player_index(side, u) not in taken)
        elif player_index(side, unum) in taken:
            raise ConnectError("(error no_more_player_or_goalie_or_illegal_client_version)")
        i = player_index(side, unum)
        s = self.state
        s.enabled[i] = True
        s.goalie[i] = goalie
        s.flags[i] = STAND | (GOALIE if goalie else 0)
        # Player::Player: x = -3 * unum * side, y = -37 until the player moves.
        s.pos[i] = (-3.0 * unum * side, -37.0)
        # Appendix B: the committed angle starts at pi for the right side, the body at 0.
        s.body[i] = 0.0
        s.body_committed[i] = 0.0 if side == LEFT else np.pi
        client = Client("player", side, i, version, protocol, silent=silent)
        self.players[i] = client
        for text in init_msgs.player_init_sequence(
                side_char(side), unum, s.play_mode, version, self.params, self.player_params,
                self.types, self._changed_players(side)):
            client.outbox.append(self._out(client, text))
        return i

    def reconnect_player(self, team: str, unum: int) -> int:
        """``(reconnect TEAM UNUM)`` (``Stadium::reconnectPlayer``): the player comes back
        onto the field and is sent ``(reconnect l PLAYMODE)`` and the parameters; returns
        its index.  Refused during play_on, and for a team or player that is not there."""
        s = self.state
        if s.play_mode == PlayMode.play_on:
            raise ConnectError("(error cannot_reconnect_while_playon)")
        names = s.team_names
        side = LEFT if team == names[0] else RIGHT if team == names[1] else 0
        i = player_index(side, unum) if side and 1 <= unum <= N_TEAM else -1
        client = self.players.get(i)
        if client is None:
            raise ConnectError("(error no_such_team_or_player)")
        if not s.enabled[i]:  # back after a (bye)
            s.enabled[i] = True
            s.flags[i] = STAND | (GOALIE if s.goalie[i] else 0)
        client.outbox.clear()
        for text in init_msgs.player_init_sequence(
                side_char(side), unum, s.play_mode, client.version, self.params,
                self.player_params, self.types, self._changed_players(side), reconnect=True):
            client.outbox.append(self._out(client, text))
        return i

    def connect_coach(self, team: str, *, version: float = 19, protocol: str = "text") -> int:
        """Connect the online coach of ``team`` (``(init TEAM (version V))`` on 6002)."""
        side = self._team_side(team)
        if side in self.coaches:
            raise ConnectError("(error said_too_many_coaches)")
        client = Client("coach", side, -1, version, protocol)
        self.coaches[side] = client
        self.audio.coach_listening[side] = True
        for text in init_msgs.coach_init_sequence(side_char(side), version, self.params,
                                                  self.player_params, self.types,
                                                  self._changed_players(side)):
            client.outbox.append(self._out(client, text))
        return side

    def _changed_players(self, side: int) -> list[str]:
        s = self.state
        return init_msgs.changed_players_msgs(
            side, SIDES.tolist(), UNUMS.tolist(),
            [int(t) if s.enabled[j] else 0 for j, t in enumerate(s.type_id)])

    def _out(self, client: Client, text: str) -> Any:
        return text if client.protocol == "text" else parse(text)

    # ---- commands -------------------------------------------------------------------------

    def _reply(self, client: Client, text: str) -> None:
        client.outbox.append(self._out(client, text))


    def disconnect_player(self, i: int) -> None:
        """``(bye)``: the player leaves the field, as on the server."""
        s = self.state
        s.enabled[i] = False
        s.flags[i] = 0
        s.pos[i] = (-3.0 * (i % N_TEAM + 1) * (1 if i < N_TEAM else -1), -37.0)
        s.vel[i] = 0.0

    def player_lost(self, i: int, reason: str) -> None:
        """Player ``i``'s agent is gone (crashed, hung, garbled): its body stays where it is
        and does nothing more; the ``.rcl`` gets a ``Lost TEAM_UNUM: REASON`` line."""
        s = self.state
        if self.rcl is not None:
            self.rcl.lost(s, s.team_names[0 if i < N_TEAM else 1], i % N_TEAM + 1, reason)

    def _assign_types(self) -> None:
        self._kicked_off = True
        changes = hetero.first_kick_off_assignment(self.state, self.types, self.player_params,
                                                   self.params, self.substituted)
        for i, type_id in changes:
            self._substitute(i, type_id)

    def _turn_wind(self) -> None:
        """``Weather::halfTime``: the teams change ends, so the wind turns round."""
        np.negative(self.physics.wind_vector, out=self.physics.wind_vector)

    # ---- trainer --------------------------------------------------------------------------------

    def change_mode(self, mode: PlayMode | str) -> None:
        """Change the play mode as the trainer's ``(change_mode PM)`` does."""
        pm = PLAYMODE_BY_NAME[mode] if isinstance(mode, str) else mode
        self.referee.change_mode(pm)

    def start(self) -> None:
        """Kick off (the trainer's ``(start)``, or auto mode)."""
        if self.state.play_mode == PlayMode.before_kick_off:
            self.referee.kick_off()

    # ---- the step -------------------------------------------------------------------------------

    def step(self) -> None:
        """One simulation step, in the order of ``Stadium::step()`` (spec §3)."""
        s, ph, ref = self.state, self.physics, self.referee
        timing = self.timing
        t0 = thread_time()
        ph.apply_legs()
        ph.reset_command_flags()
        pm = s.play_mode
        analyse = True
        if pm == PlayMode.before_kick_off:
            ph.turn_movable_objects()
            s.stoppage += 1
        elif pm in STOPPAGE_MODES:
            s.ball_catcher = -1
            ph.inc_movable_objects()
            s.stoppage += 1
        elif pm != PlayMode.time_over:
            ph.inc_movable_objects()
            s.time += 1
            s.stoppage = 0
        else:
            s.stoppage += 1
            analyse = False
        t1 = thread_time()
        if analyse:
            ref.analyse()
            if pm in STOPPAGE_MODES and s.play_mode != pm:
                s.time += 1
                s.stoppage = 0
        t2 = thread_time()
        ph.update_stamina()
        self.audio.update_capacity()
        t3 = thread_time()
        if self.rcg is not None:
            self.rcg.write_cycle(s)
        t4 = thread_time()
        self.game_stats.observe(s)
        # sense_body reports this step's collisions, which the state bits lose at the reset
        self._step_flags = s.flags.copy()
        ph.reset_state_flags()
        self._deliver_coach_messages()
        t5 = thread_time()
        timing["physics"] += (t1 - t0) + (t3 - t2)
        timing["referee"] += t2 - t1
        timing["logs"] += t4 - t3
        timing["messages"] += t5 - t4

    def _deliver_coach_messages(self) -> None:
        s = self.state
        for side, channel in self.channels.items():
            for delivery in channel.step(s.time, s.play_mode.text):
                self.audio.coach_message(side, delivery.text)

    # ---- what clients are sent ------------------------------------------------------------------

    def _drain_referee(self) -> list[str]:
        said, self.state.referee_said = self.state.referee_said, []
        if self.rcl is not None:
            for msg in said:
                self.rcl.referee(self.state, msg)
        return said

    def sensations(self) -> dict[tuple[str, int], list[Any]]:
        """After a step: what each client is sent, keyed ``("player", i)`` / ``("coach", side)``.

        In order: replies to its commands, what it hears (referee first), then
        for players ``sense_body`` and, when due, ``see``; for a coach with its
        eye on, ``see_global``.  Each as text or data, as the client asked.
        """
        s = self.state
        t0 = thread_time()
        referee = [{"type": "hear", "time": int(s.time), "sender": "referee", "message": m}
                   for m in self._drain_referee()]
        out: dict[tuple[str, int], list[Any]] = {}
        v0 = thread_time()
        listening = [i for i, c in self.players.items() if not c.silent and s.enabled[i]]
        # text clients get the see and sense_body texts built straight from the state's arrays
        text = [False] * N_PLAYERS
        for i, c in self.players.items():
            text[i] = c.protocol == "text"
        bodies = dict(zip(listening, sense_bodies(self.params, s, listening, self._step_flags,
                                                  text), strict=True))
        sees = self.vision.see_all(text) if listening else []
        vision_s = thread_time() - v0
        for i, client in self.players.items():
            msgs, client.outbox = client.outbox, []
            if client.silent:
                continue
            data = list(referee)
            data.extend(self.audio.deliver(i))
            if i in bodies:
                data.append(bodies[i])
                see = sees[i]
                if see is not None:
                    data.append(see)
            if client.protocol == "text":
                msgs.extend(d if isinstance(d, str) else render.render(d) for d in data)
            else:
                msgs.extend(data)
            out[("player", i)] = msgs
        for side, client in self.coaches.items():
            msgs, client.outbox = client.outbox, []
            data = list(referee)
            data.extend(self.audio.deliver_coach(side))
            if client.eye:
                v0 = thread_time()
                data.append(self.vision.see_global(s.time, side))
                vision_s += thread_time() - v0
            if client.protocol == "text":
                msgs.extend(render.render(d) for d in data)
            else:
                msgs.extend(data)
            out[("coach", side)] = msgs
        self.timing["vision"] += vision_s
        self.timing["messages"] += thread_time() - t0 - vision_s
        return out

    def close(self) -> None:
        """Write the logs' tails and close them."""
        for log in (self.rcg, self.rcl):
            if log is not None:
                path = log.close(self.state)
                if path is not None:
                    self.log_paths.append(str(path))
        self.rcg = self.rcl = None

