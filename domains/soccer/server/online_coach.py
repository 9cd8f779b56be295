"""The online coach's side of the stadium: its commands, substitutions, the channel's limits.

:class:`OnlineCoachDesk` is a part of :class:`~domains.soccer.server.stadium.Stadium`
(a mixin over the same state): ``coach_command`` takes an online coach's command
as ``OnlineCoach::parse_command`` does, and substitutions follow
``OnlineCoach::change_player_type`` and ``Team::substitute``.
"""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING, Any

from domains.soccer.clang.channel import ChannelLimits, limits_from_params
from domains.soccer.params import ServerParams
from domains.soccer.protocol import coach_commands as coach_cmd
from domains.soccer.protocol import render
from domains.soccer.protocol.commands import CommandError, Compression
from domains.soccer.server import hetero
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import BALL, LEFT, N_TEAM, RIGHT, player_index, side_char

if TYPE_CHECKING:
    from domains.soccer.server.stadium import Client


class OnlineCoachDesk:
    """Online coach commands and substitutions (see the module docstring)."""

    type_used: dict[int, Counter[int]]
    substituted: set[int]
    subs_done: dict[int, int]
    stats: Counter[str]

    if TYPE_CHECKING:  # provided by Stadium
        state: Any
        params: ServerParams
        player_params: Any
        types: list[Any]
        players: dict[int, Client]
        coaches: dict[int, Client]
        channels: dict[int, Any]
        rcl: Any
        vision: Any
        physics: Any

        def _reply(self, client: Client, text: str) -> None: ...

    def coach_command(self, side: int, text: str) -> None:
        """An online coach's command string as it arrives."""
        client = self.coaches[side]
        s = self.state
        if self.rcl is not None:
            self.rcl.online_coach(s, s.team_names[0 if side == LEFT else 1], text)
        try:
            c = coach_cmd.parse_online_coach(text)
        except CommandError as exc:
            self._reply(client, exc.reply)
            return
        if isinstance(c, coach_cmd.CoachSay):
            verdict = self.channels[side].submit(s.time, s.play_mode.text, c.payload)
            if verdict.accepted:
                self._reply(client, "(ok say)")
                self.stats[f"coach_said_{side_char(side)}"] += 1
            else:
                self._reply(client, f"(error {verdict.reason})")
        elif isinstance(c, coach_cmd.Eye):
            client.eye = c.on
            self._reply(client, f"(ok eye {'on' if c.on else 'off'})")
        elif isinstance(c, coach_cmd.Look):
            self._reply(client, render.render(self.vision.look(s.time, side)))
        elif isinstance(c, coach_cmd.ChangePlayerType):
            if c.goalie:
                self._reply(client, "(warning cannot_change_goalie)")
            else:
                self._change_player_type(client, side, c.unum, c.type_id)
        elif isinstance(c, coach_cmd.TeamNames):
            self._reply(client, self._team_names_text())
        elif isinstance(c, coach_cmd.CheckBall):
            self._reply(client, f"(ok check_ball {s.time} {self._ball_position_word()})")
        elif isinstance(c, Compression):
            self._reply(client, f"(ok compression {c.level})")
        # (done), (bye), (team_graphic ...) need nothing here

    def _team_names_text(self) -> str:
        names = self.state.team_names
        parts = [f"(team {c} {n})" for c, n in (("l", names[0]), ("r", names[1])) if n]
        return "(ok team_names " + " ".join(parts) + ")"

    def _ball_position_word(self) -> str:
        x, y = self.state.pos[BALL]
        half_l, half_w = 52.5, 34.0
        if abs(x) > half_l and abs(y) < self.params.goal_width / 2:
            return "goal_l" if x < 0 else "goal_r"
        if abs(x) > half_l or abs(y) > half_w:
            return "out_of_field"
        return "in_field"

    def _change_player_type(self, client: Client, side: int, unum: int, type_id: int) -> None:
        """``(change_player_type UNUM TYPE)`` as ``OnlineCoach::change_player_type`` checks it."""
        s, sp, pp = self.state, self.params, self.player_params
        total = sp.half_time * 10 * sp.nr_normal_halfs + sp.extra_half_time * 10 * sp.nr_extra_halfs
        if s.play_mode == PlayMode.play_on:
            self._reply(client, "(warning cannot_sub_while_playon)")
            return
        if sp.half_time >= 0 and s.time >= total:
            self._reply(client, "(warning cannot_sub_while_penalty_shootouts)")
            return
        if self.subs_done[side] >= pp.subs_max:
            self._reply(client, "(warning no_subs_left)")
            return
        if not 0 <= type_id < pp.player_types:
            self._reply(client, "(error out_of_range_player_type)")
            return
        free_default = type_id == 0 and pp.allow_mult_default_type
        if not free_default and 0 < self.type_used[side][type_id] >= pp.pt_max:
            self._reply(client, "(warning no_left_of_that_type)")
            return
        i = player_index(side, unum)
        if i not in self.players or not s.enabled[i]:
            self._reply(client, "(warning no_such_player)")
            return
        on_field = sum(1 for j in self.substituted
                       if (j < N_TEAM) == (side == LEFT) and s.type_id[j] == type_id)
        if not free_default and on_field >= pp.pt_max and not (
                i in self.substituted and s.type_id[i] == type_id):
            self._reply(client, "(warning max_of_that_type_on_field)")
            return
        self._substitute(i, type_id)
        self._reply(client, f"(ok change_player_type {unum} {type_id})")

    def _substitute(self, i: int, type_id: int) -> None:
        """``Stadium::substitute``: the new type, a full recovery, the broadcast; counted after
        the first kick-off."""
        s = self.state
        side = LEFT if i < N_TEAM else RIGHT
        hetero.apply_type(s, i, self.types[type_id])
        self.substituted.add(i)
        self.physics.recover_all(i)
        if s.time > 0:
            self.subs_done[side] += 1
            self.type_used[side][type_id] += 1
        unum = i % N_TEAM + 1
        for other in self.players.values():
            mine = other.side == side
            self._reply(other, f"(change_player_type {unum} {type_id})" if mine
                        else f"(change_player_type {unum})")
        for coach in self.coaches.values():  # the same texts as the players (broadcastSubstitution)
            mine = coach.side == side
            self._reply(coach, f"(change_player_type {unum} {type_id})" if mine
                        else f"(change_player_type {unum})")

    # ---- referee callbacks ------------------------------------------------------------------


def channel_limits(params: ServerParams) -> ChannelLimits:
    """The coach channel's limits from the server parameters of the same names."""
    return limits_from_params(params.model_dump())
