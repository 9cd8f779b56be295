"""The soccer world: rcssserver 19 on the mpades kernel.

**Time.**  1 tick = 10 ms; one simulation cycle is ``simulator_step`` ms
(100: 10 ticks).  The step of cycle *c* is a world event at tick
``10 * (c + 1)``; at that tick the kernel first realises the actions that
arrive then, then runs the step, then senses, so a command that arrives at
or before the step's tick takes part in it.

**Software in the loop.**  Players are sensed right after each step
(``sense_latency`` 0: the server sends ``sense_body`` and the synch ``see``
at once).  A command a player sends after ``k`` ticks of thinking arrives
``k + act_latency`` ticks after the sensation; effects apply as they arrive
(turn, kick, tackle, catch, move at once; dash at the next step), so a
player that thinks longer than a cycle acts a cycle late, as on the real
server, and in ``measured`` think time that is decided by CPU time, not by
the machine's load.

**Agents.**  Roles: ``player``, ``goalie`` (a player that connects with
``(goalie)``), ``coach`` (the online coach) and ``trainer``.  Players and
coaches name their team in ``params.team``; unums follow config order within
a team, as connection order does on the server, unless ``params.unum`` asks for
one (as a reconnecting client does; a set-play scenario with a few players).  ``params.protocol`` is
``"text"`` (default: the server's own messages) or ``"data"`` (the same
content as structured data, see :mod:`domains.soccer.protocol.parse`);
``params.version`` is the client's protocol version (default 19).

**Remote clients.**  An agent whose params say ``remote = true`` is a slot
for a client that connects over the network (``host = "external"``, see
:mod:`domains.soccer.net`): it is not connected at set-up; the world's
``gateway`` (set before set-up by the program that serves the game) connects
clients into the slots as their ``init`` arrives -- waiting, at set-up, until
every player slot is taken or its connect time is up -- and is called once
per step to serve connections, monitors and the trainer.

**Sensations** are lists of messages: at tick 0 the ``init`` sequence, then
after every step any command replies, what the player hears, ``sense_body``
and, when its view is due, ``see``; the coach gets ``see_global`` each cycle
once it has sent ``(eye on)``, and so does the trainer.  **Actions** are command strings in the
server's syntax (``"(dash 100)"``), one command per action.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, create_model

from domains.soccer.params import PLAYER_PARAM_SPECS, ServerParams, split_params
from domains.soccer.server.field import PlayMode
from domains.soccer.server.stadium import ConnectError, Stadium
from domains.soccer.server.trainer import Trainer
from mpades.config import ConfigError
from mpades.world import ActionError, NotSetUpError, SimTime, WorldContext, WorldModel

ROLES = ("player", "goalie", "coach", "trainer")
MAX_COMMAND_LENGTH = 8192  # the server's receive buffer


class _Extras(BaseModel):
    log_dir: str | None = Field(
        default=None,
        description="folder for the game log (.rcg v6) and the command log (.rcl), named as the "
        "server names them (game_log_fixed, game_log_fixed_name, ...); none when unset",
    )
    script: str | None = Field(
        default=None,
        description="a scenario file (JSON lines, see domains.soccer.script): its trainer and "
        "player commands are received by cycle, and the players it names take part",
    )
    auto_kick_off: bool = Field(
        default=True,
        description="kick off by itself (the server's auto_mode) kick_off_wait cycles into each "
        "before_kick_off; off in trainer mode (coach = true) unless set",
    )


SoccerParams = create_model(
    "SoccerParams",
    __base__=ServerParams,
    __module__=__name__,
    **{s.name: (type(s.default), Field(default=s.default)) for s in PLAYER_PARAM_SPECS},
    **{name: (f.annotation, f) for name, f in _Extras.model_fields.items()},
)
SoccerParams.__doc__ = (
    "The soccer world's parameters: every server_param and player_param under the server's "
    "names and defaults, plus log_dir, script and auto_kick_off."
)
SoccerParams.model_config = ConfigDict(frozen=True, extra="forbid")


class SoccerWorld(WorldModel):
    """A game of soccer as rcssserver 19 plays it (see the module docstring)."""

    tick_seconds = 0.01
    sense_latency = 0
    act_latency = 1
    min_sense_latency = 0
    min_act_latency = 1

    Params = SoccerParams
    agent_types = {
        "statue": "domains.soccer.teams.statues:Statue",
        "chaser": "domains.soccer.teams.chasers:Chaser",
        "sayer": "domains.soccer.teams.coaches:SayerCoach",
    }

    #: the network server's side of the game (:class:`domains.soccer.net.gateway.Gateway`),
    #: set before set-up; ``None`` for a game of agents only
    gateway: Any = None

    def __init__(self, **params: Any) -> None:
        try:
            p = SoccerParams.model_validate(params)
        except ValidationError as exc:
            first = exc.errors()[0]
            loc = ".".join(str(x) for x in first["loc"])
            raise ValueError(f"{loc}: {first['msg']}") from None
        values = p.model_dump()
        server, player, extras = split_params(values)
        from domains.soccer.params import PlayerParams

        self.server_params = ServerParams(**server)
        self.player_params = PlayerParams(**player)
        self.extras = extras
        step_ms = self.server_params.simulator_step
        if step_ms % 10 != 0 or step_ms <= 0:
            raise ValueError(f"simulator_step: must be a positive multiple of 10 ms, got {step_ms}")
        self.cycle_ticks = step_ms // 10
        self.stadium: Stadium | None = None
        self.trainer: Trainer | None = None
        self._ctx: WorldContext | None = None
        self._clients: dict[str, tuple[str, int]] = {}
        self._scripted: dict[tuple[str, int], int] = {}
        self._pending: dict[str, list[Any]] = {}
        self._over = False
        self._early_log: list[tuple[str, int, str]] | None = []
        self._remote: frozenset[str] = frozenset()  # the agent slots of remote clients
        self._steps = 0
        self._before_kick_off_steps = 0
        self.late_or_refused = 0

    # ---- set-up ----------------------------------------------------------------------

    def setup(self, ctx: WorldContext) -> None:
        self._ctx = ctx
        ex = self.extras
        # Logs are opened only once every client is accepted: a refused config writes nothing.
        self.stadium = st = Stadium(self.server_params, self.player_params, rng=ctx.rng)
        self.trainer = Trainer(st)
        self._script: list[Any] = []
        if ex["script"]:
            from domains.soccer.script import ScriptError, load_script, players_named

            try:
                self._script = load_script(ex["script"])
            except ScriptError as exc:
                raise ConfigError(f"world.script: {exc}") from None
            for team, unum in players_named(self._script):
                self._scripted[(team, unum)] = st.connect_player(team, unum=unum, silent=True)
        remote = [info.name for info in ctx.agents if info.params.get("remote")]
        self._remote = frozenset(remote)
        if remote and self.gateway is None:
            raise ConfigError(f"agent {remote[0]!r}: a remote client's slot needs a network "
                              "server (mpades soccer serve)")
        for info in ctx.agents:
            if info.params.get("remote"):
                if info.name == remote[0]:  # the remote clients connect here, in order
                    self.gateway.accept(self, remote)
                continue
            role = info.role
            if role not in ROLES and (role == info.name or info.name.startswith(f"{role}-")):
                role = "player"  # no role given: the config uses the agent's name for it
            if role not in ROLES:
                raise ConfigError(f"agent {info.name!r}: role must be one of {', '.join(ROLES)}, "
                                  f"got {role!r}")
            params = info.params
            protocol = params.get("protocol", "text")
            if protocol not in ("text", "data"):
                raise ConfigError(f"agent {info.name!r}: params.protocol must be 'text' or 'data'")
            version = params.get("version", 19)
            if role == "trainer":
                self._clients[info.name] = ("trainer", 0)
                self._pending[info.name] = ["(init ok)"]
                continue
            # Without a team name a client joins "left" (or "right" with side = "r").
            team = params.get("team") or ("right" if params.get("side") == "r" else "left")
            if not isinstance(team, str):
                raise ConfigError(f"agent {info.name!r}: params.team must be a team name, got "
                                  f"{team!r}")
            try:
                if role == "coach":
                    side = st.connect_coach(team, version=version, protocol=protocol)
                    self._clients[info.name] = ("coach", side)
                else:
                    unum = params.get("unum")
                    if unum is not None and (isinstance(unum, bool) or unum not in range(1, 12)):
                        raise ConfigError(f"agent {info.name!r}: params.unum must be 1..11, "
                                          f"got {unum!r}")
                    i = st.connect_player(team, goalie=role == "goalie", version=version,
                                          protocol=protocol, unum=unum)
                    self._clients[info.name] = ("player", i)
            except ConnectError as exc:
                raise ConfigError(f"agent {info.name!r} (team {team!r}): the server refuses it: "
                                  f"{exc.reply}") from None
        if ex["log_dir"] is not None:
            st.open_logs(ex["log_dir"])
            if st.rcl is not None:
                for team, unum, text in self._early_log or ():
                    st.rcl.player(st.state, team, unum, text)
        self._early_log = None  # from now on the logs are open, or there are none
        self._collect()
        ctx.sense_at(0, list(self._pending))
        ctx.schedule(self.cycle_ticks, "step")

    def _collect(self) -> None:
        """Move what the stadium has for each client into the next sensations."""
        assert self.stadium is not None
        by_key = self.stadium.sensations()
        for name, key in self._clients.items():
            if key[0] == "trainer":  # its replies are pending already; its eye, as the coach's
                if self.trainer is not None and self.trainer.eye:
                    self._pending.setdefault(name, []).append(self.trainer.see_global())
                continue
            msgs = by_key.get(key)
            if msgs:
                self._pending.setdefault(name, []).extend(msgs)

    # ---- remote clients (the gateway's calls) ---------------------------------------------------

    def connect_remote(self, slot: str, kind: str, team: str, *, version: float = 19,
                       goalie: bool = False) -> tuple[int, list[str]]:
        """Connect a remote ``player`` or ``coach`` of ``team`` into the agent slot ``slot``;
        returns its player index (or coach side) and what it is sent at once (the init
        sequence).  Raises :class:`ConnectError` with the server's reply."""
        st = self.stadium
        assert st is not None
        if kind == "coach":
            key = st.connect_coach(team, version=version)
            client = st.coaches[key]
        else:
            key = st.connect_player(team, goalie=goalie, version=version)
            client = st.players[key]
            self._log_received(team, key % 11 + 1,
                               f"(init {team} (version {version:g}){' (goalie)' if goalie else ''})")
        self._clients[slot] = (kind, key)
        msgs, client.outbox = client.outbox, []
        return key, msgs

    def reconnect_remote(self, team: str, unum: int) -> tuple[str, list[str]]:
        """``(reconnect TEAM UNUM)``: the slot of that player and what it is sent at once.
        Only a remote client's player can be taken over (``no_such_team_or_player`` for
        one of our in-process players, as for a player that is not there)."""
        st = self.stadium
        assert st is not None
        remote = {key: name for name, key in self._clients.items() if name in self._remote}
        names = st.state.team_names
        k = 0 if team == names[0] else 1 if team == names[1] else -1
        if k >= 0 and 1 <= unum <= 11 and ("player", k * 11 + unum - 1) not in remote:
            raise ConnectError("(error no_such_team_or_player)")
        i = st.reconnect_player(team, unum)
        slot = remote[("player", i)]
        client = st.players[i]
        self._log_received(team, unum, f"(reconnect {team} {unum})")
        msgs, client.outbox = client.outbox, []
        return slot, msgs

    def _log_received(self, team: str, unum: int, text: str) -> None:
        """``Recv TEAM_UNUM: TEXT`` in the text log, kept until the log is open if it is not
        yet (clients connect at set-up, before the logs are opened)."""
        st = self.stadium
        assert st is not None
        if st.rcl is not None:
            st.rcl.player(st.state, team, unum, text)
        elif self._early_log is not None:
            self._early_log.append((team, unum, text))

    def remote_note(self, slot: str, what: str, reason: str) -> None:
        """Write ``WHAT TEAM_UNUM: REASON`` in the text log for a remote player (``Lost``
        when its client is gone, ``Missed`` for a cycle without ``(done)``...)."""
        st = self.stadium
        kind, key = self._clients.get(slot, ("", 0))
        if st is None or st.rcl is None or kind != "player":
            return
        s = st.state
        st.rcl.write(s.time, s.stoppage,
                     f"{what} {s.team_names[0 if key < 11 else 1]}_{key % 11 + 1}: {reason}")

    # ---- the kernel's calls ---------------------------------------------------------------------

    def sense(self, agent: str, t: SimTime) -> Any:
        if self.stadium is None:
            raise NotSetUpError("SoccerWorld.sense before setup")
        return self._pending.pop(agent, None)

    def parse_action(self, agent: str, raw: Any) -> Any:
        if not isinstance(raw, str):
            raise ActionError(f"a soccer command is a string such as '(dash 100)', got "
                              f"{type(raw).__name__}")
        if len(raw) > MAX_COMMAND_LENGTH:
            raise ActionError(f"command longer than {MAX_COMMAND_LENGTH} characters")
        return raw

    def realize(self, agent: str, action: Any, t: SimTime) -> None:
        if self.stadium is None:
            raise NotSetUpError("SoccerWorld.realize before setup")
        kind, key = self._clients[agent]
        if kind == "player":
            self.stadium.player_command(key, action)
        elif kind == "coach":
            self.stadium.coach_command(key, action)
        else:
            assert self.trainer is not None
            reply = self.trainer.execute(action)
            if reply:
                self._pending.setdefault(agent, []).append(reply)

    def on_event(self, payload: Any, t: SimTime) -> None:
        if payload != "step" or self._over:
            return
        st = self.stadium
        assert st is not None and self._ctx is not None
        if self.gateway is not None:
            self.gateway.service(self)
        self._run_script()
        st.step()
        if self.gateway is not None:
            self.gateway.after_step(self)
        self._steps += 1
        s = st.state
        if s.play_mode == PlayMode.before_kick_off:
            self._before_kick_off_steps += 1
            if (self.extras["auto_kick_off"] and not self.server_params.coach
                    and self._before_kick_off_steps >= self.server_params.kick_off_wait):
                st.start()
                self._before_kick_off_steps = 0
        if s.play_mode == PlayMode.time_over:
            self._over = True
        self._collect()
        sensed = [name for name in self._pending if self._pending[name]
                  and not self._ctx.is_lost(name)]
        if sensed:
            self._ctx.sense_at(t, sensed)
        if not self._over:
            self._ctx.schedule(t + self.cycle_ticks, "step")

    def _run_script(self) -> None:
        """Receive the scenario's commands for the cycle about to be stepped."""
        st, trainer = self.stadium, self.trainer
        assert st is not None and trainer is not None
        while self._script and self._script[0].cycle <= self._steps:
            line = self._script.pop(0)
            for text in line.trainer:
                reply = trainer.execute(text)
                if reply.startswith("(error"):
                    st.stats["trainer_errors"] += 1
            for team, unum, text in line.commands:
                st.player_command(self._scripted[(team, unum)], text)

    def agent_lost(self, agent: str, reason: str) -> None:
        kind, key = self._clients.get(agent, ("", 0))
        if kind == "player" and self.stadium is not None:
            # As on the server, which cannot tell a dead client from a silent one: the body
            # stays on the pitch and stops acting; the text log records why.
            self.stadium.player_lost(key, reason)
        self._pending.pop(agent, None)

    def done(self) -> bool:
        return self._over

    def finish(self) -> None:
        if self.gateway is not None and self.stadium is not None:
            # the last step's messages (time_over) reach remote clients, so they stop
            self.gateway.farewell(self, {name: self._pending.pop(name) for name in
                                         list(self._pending)})
        if self.stadium is not None:
            self.stadium.close()
            self._log_paths = list(self.stadium.log_paths)

    # ---- results ----------------------------------------------------------------------------

    def metrics(self) -> dict[str, Any]:
        if self.stadium is None:
            return {}
        st = self.stadium
        s = st.state
        out = st.game_stats.summary(s)
        out.update(
            cycles=int(s.time),
            steps=self._steps,
            play_mode=s.play_mode.name,
            team_l=s.team_names[0],
            team_r=s.team_names[1],
            commands=int(st.stats["commands"]),
            command_errors=int(st.stats["command_errors"]),
            coach_messages_l=int(st.stats["coach_said_l"]),
            coach_messages_r=int(st.stats["coach_said_r"]),
            logs=[p.rpartition("/")[2] for p in getattr(self, "_log_paths", [])],
        )
        return out

    def snapshot(self) -> Any:
        if self.stadium is None:
            return None
        s = self.stadium.state
        return {
            "time": int(s.time), "stoppage": int(s.stoppage), "play_mode": s.play_mode.name,
            "score": s.score.tolist(), "pos": s.pos.round(6).tolist(),
            "vel": s.vel.round(6).tolist(), "body": s.body_committed.round(6).tolist(),
            "stamina": s.stamina.round(3).tolist(),
        }

    def sample_action(self, agent: str, rng: Any) -> Any:
        kind, _ = self._clients.get(agent, ("player", 0))
        if kind == "coach":
            return "(eye on)"
        if kind == "trainer":
            return "(check_ball)"
        choice = int(rng.integers(4))
        if choice == 0:
            return f"(dash {int(rng.integers(-100, 101))})"
        if choice == 1:
            return f"(turn {int(rng.integers(-180, 181))})"
        if choice == 2:
            return f"(kick {int(rng.integers(0, 101))} {int(rng.integers(-180, 181))})"
        return "(turn_neck 30)"

