"""The players' side of the stadium: their commands as they arrive, and the rules on them.

:class:`PlayerDesk` is a part of :class:`~domains.soccer.server.stadium.Stadium`
(a mixin over the same state, as :class:`~domains.soccer.server.online_coach.OnlineCoachDesk`
is for the online coach): ``player_command`` parses a player's command string as
``Player::parseCommand`` does and applies each command -- the one-body-command
rule, the neck, say, view and focus, pointto, attentionto, ear, clang, score,
the synch/gaussian see and compression requests, ``(bye)`` -- and ``(move)``
under ``Player::move``'s play-mode rules (``rcssserver19.md`` §3, §5).
"""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING, Any

from domains.soccer.params import ServerParams
from domains.soccer.protocol import commands as cmd
from domains.soccer.protocol.commands import CommandError
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import (
    C_ATTENTIONTO,
    C_MOVE,
    LEFT,
    N_TEAM,
    RIGHT,
    TYPE_FIELDS,
    player_index,
)

if TYPE_CHECKING:
    from domains.soccer.server.stadium import Client


class PlayerDesk:
    """Player commands and their rules (see the module docstring)."""

    stats: Counter[str]
    if TYPE_CHECKING:  # provided by Stadium
        state: Any
        params: ServerParams
        players: dict[int, Client]
        rcl: Any
        audio: Any
        vision: Any
        physics: Any

        def _reply(self, client: Client, text: str) -> None: ...
        def disconnect_player(self, i: int) -> None: ...

    def player_command(self, i: int, text: str) -> None:
        """A player's command string as it arrives (effects apply at once, dash at the step)."""
        client = self.players[i]
        s = self.state
        if self.rcl is not None:
            self.rcl.player(s, s.team_names[0 if client.side == LEFT else 1], i % N_TEAM + 1, text)
        self.stats["commands"] += 1
        error = None
        try:
            commands = cmd.parse_player(text)
        except CommandError as exc:
            # The server has executed the complete commands before the error.
            commands, error = exc.parsed, exc.reply
        if s.enabled[i]:
            for command in commands:
                self._dispatch(client, i, command)
        if error is not None:
            self.stats["command_errors"] += 1
            self._reply(client, error)

    def _dispatch(self, client: Client, i: int, c: Any) -> None:
        s, ph = self.state, self.physics
        if isinstance(c, cmd.DashLegs):
            # The leg form bypasses the one-body-command rule (the server's quirk, spec §3).
            for leg, value in ((0, c.left), (1, c.right)):
                if value is not None:
                    ph.dash_leg(i, leg, value[0], value[1])
            return
        if isinstance(c, cmd.BODY_COMMANDS):
            if s.command_done[i]:
                return
            if isinstance(c, cmd.Move):  # an ignored move leaves the body command unused
                self._move(client, i, c.x, c.y)
                return
            s.command_done[i] = True
            if isinstance(c, cmd.Dash):
                ph.dash(i, c.power, c.dir)
            elif isinstance(c, cmd.Turn):
                ph.turn(i, c.moment)
            elif isinstance(c, cmd.Kick):
                ph.kick(i, c.power, c.dir)
            elif isinstance(c, cmd.Catch):
                ph.catch(i, c.dir)
            else:
                ph.tackle(i, c.power, bool(c.foul))
            return
        if isinstance(c, cmd.TurnNeck):
            if not s.turn_neck_done[i]:
                s.turn_neck_done[i] = True
                ph.turn_neck(i, c.moment)
        elif isinstance(c, cmd.Say):
            self.audio.say(i, c.message)
        elif isinstance(c, cmd.ChangeView):
            self.vision.change_view(i, c.width, c.quality)
        elif isinstance(c, cmd.ChangeFocus):
            self.vision.change_focus(i, c.dist, c.dir)
        elif isinstance(c, cmd.PointTo):
            if c.on:
                ph.pointto(i, c.dist, c.dir)
            else:
                ph.pointto_off(i)
        elif isinstance(c, cmd.AttentionTo):
            self._attentionto(client, i, c)
        elif isinstance(c, cmd.Ear):
            side = None if c.team is None else self._side_word(client.side, c.team)
            self.audio.ear(i, c.on, side, c.mode)
        elif isinstance(c, cmd.Clang):
            client.clang = (c.min_ver, c.max_ver)
            self.audio.set_clang(i, c.min_ver, c.max_ver)
            self._reply(client, f"(ok clang (ver {c.min_ver} {c.max_ver}))")
        elif isinstance(c, cmd.Score):
            our, opp = (0, 1) if client.side == LEFT else (1, 0)
            self._reply(client, f"(score {s.time} {s.score[our]} {s.score[opp]})")
        elif isinstance(c, cmd.SynchSee):
            self._reply(client, "(ok synch_see)")
        elif isinstance(c, cmd.GaussianSee):
            self.vision.gaussian_see(i)
            self._reply(client, "(ok gaussian_see)")
        elif isinstance(c, cmd.Compression):
            if c.level <= 9:  # Player::compression: a level over 9 is ignored, unanswered
                self._reply(client, f"(ok compression {c.level})")
        elif isinstance(c, cmd.Bye):
            self.disconnect_player(i)
        # (sense_body), (done), (long_kick) need nothing here: sense_body is sent every
        # cycle, (done) is for synch mode over the network, long_kick is disabled.

    def _attentionto(self, client: Client, i: int, c: Any) -> None:
        s = self.state
        if c.team is None:
            s.attention[i] = -1
            s.counts[i, C_ATTENTIONTO] += 1
            return
        side = self._side_word(client.side, c.team)
        if side is None or not 1 <= c.unum <= N_TEAM:
            self._reply(client, "(error illegal_command_form)")
            return
        target = player_index(side, c.unum)
        if target == i or not s.enabled[target]:
            return
        s.attention[i] = target
        s.counts[i, C_ATTENTIONTO] += 1

    def _side_word(self, own: int, word: str) -> int | None:
        """The side a player means by ``our``/``opp``/``l``/``r``/``left``/``right``/a team name."""
        if word == "our":
            return own
        if word == "opp":
            return -own
        if word in ("l", "left"):
            return LEFT
        if word in ("r", "right"):
            return RIGHT
        names = self.state.team_names
        return LEFT if word == names[0] else RIGHT if word == names[1] else None

    def _move(self, client: Client, i: int, x: float, y: float) -> None:
        """``(move X Y)`` as ``Player::move``: before kick-off and after a goal, or for the
        goalie holding the ball in a free kick (at most ``goalie_max_moves``, < 0: any)."""
        s, p = self.state, self.params
        pm = s.play_mode
        side = client.side
        if pm in (PlayMode.before_kick_off, PlayMode.goal_l, PlayMode.goal_r):
            if (pm == PlayMode.before_kick_off and p.forbid_kick_off_offside
                    and x >= -float(s.ptype[i, TYPE_FIELDS.index("player_size")])):
                self._reply(client, "(warning moving_to_opponent_field)")
            self.physics.move_to(i, x * side, y * side)
        elif pm in (PlayMode.free_kick_l, PlayMode.free_kick_r) and s.ball_catcher == i:
            if p.goalie_max_moves < 0 or s.goalie_moves[i] < p.goalie_max_moves:
                s.goalie_moves[i] += 1
                self.physics.move_to(i, x * side, y * side)
            else:
                # the server still counts the move and uses up the body command
                self._reply(client, "(error too_many_moves)")
                s.counts[i, C_MOVE] += 1
        else:
            return  # ignored
        s.command_done[i] = True
