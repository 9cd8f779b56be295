"""The trainer (offline coach): set up situations for tests and studies.

:class:`Trainer` offers the reference trainer's commands as a Python API
(``move_ball``, ``move_player``, ``change_mode``, ``recover``, ``start``,
``check_ball``, ``look``) and :meth:`Trainer.execute` takes the same
commands in the server's trainer syntax (``"(move (ball) 0 0)"``,
``"(move (player l 1) -10 0 0 0 0)"``, ``"(change_mode play_on)"``), where
a side ``l``/``r`` may stand for the team name.  It returns the server's
reply text.  Positions are the server's field coordinates (not mirrored).
``(eye on)`` sets :attr:`Trainer.eye`: the trainer is then sent ``see_global``
every cycle (and in synch mode waited for), as ``doSendCoachMessages`` does.
"""

from __future__ import annotations

import math

from domains.soccer.protocol import coach_commands as cmd
from domains.soccer.protocol import render
from domains.soccer.protocol.commands import CommandError
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import BALL, LEFT, RIGHT, player_index


class Trainer:
    """Move the ball and players, change the play mode, recover players."""

    def __init__(self, stadium) -> None:  # noqa: ANN001 - a Stadium (avoids an import cycle)
        self.stadium = stadium
        #: ``(eye on)``: sent ``see_global`` every cycle
        self.eye = False

    @property
    def state(self):  # noqa: ANN201
        return self.stadium.state

    def _side(self, team: str) -> int:
        names = self.state.team_names
        if team in ("l", names[0]):
            return LEFT
        if team in ("r", names[1]):
            return RIGHT
        raise ValueError(f"no team {team!r} (teams: {names[0]}, {names[1]})")

    def move_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Put the ball at (x, y) with velocity (vx, vy); a held ball is released."""
        s = self.state
        s.pos[BALL] = (x, y)
        s.vel[BALL] = (vx, vy)
        s.acc[BALL] = 0.0
        s.ball_catcher = -1

    def move_player(self, team: str, unum: int, x: float, y: float, body_deg: float | None = None,
                    vx: float = 0.0, vy: float = 0.0) -> None:
        """Put a player at (x, y), facing ``body_deg`` (degrees) if given, with velocity."""
        s = self.state
        i = player_index(self._side(team), unum)
        if not s.enabled[i]:
            raise ValueError(f"player {team} {unum} is not on the field")
        s.pos[i] = (x, y)
        s.vel[i] = (vx, vy)
        s.acc[i] = 0.0
        if body_deg is not None:
            angle = math.remainder(math.radians(body_deg), 2 * math.pi)
            s.body[i] = s.body_committed[i] = angle

    def change_mode(self, mode: str | PlayMode) -> None:
        """Set the play mode as ``(change_mode PM)`` does."""
        self.stadium.change_mode(mode)

    def recover(self) -> None:
        """Restore every player's stamina, effort, recovery and capacity."""
        self.stadium.physics.recover_all_players()

    def start(self) -> None:
        """Kick off, as ``(start)`` does."""
        self.stadium.start()

    def check_ball(self) -> str:
        return self.stadium._ball_position_word()

    def change_player_type(self, team: str, unum: int, type_id: int) -> str:
        """``(change_player_type TEAM UNUM TYPE)`` as ``Coach::change_player_type``: the team
        by its name, no limits on substitutions; returns the server's reply."""
        names = self.state.team_names
        side = LEFT if team == names[0] else RIGHT if team == names[1] else None
        if side is None:
            return "(warning no_team_found)"
        if not 0 <= type_id < self.stadium.player_params.player_types:
            return "(error out_of_range_player_type)"
        i = player_index(side, unum) if 1 <= unum <= 11 else -1
        if i not in self.stadium.players:
            return "(warning no_such_player)"
        self.stadium._substitute(i, type_id)
        return f"(ok change_player_type {team} {unum} {type_id})"

    def see_global(self) -> str:
        """The trainer's ``(see_global T ...)`` now: the online coach's, seen from no side."""
        return render.render(self.stadium.vision.see_global(self.state.time))

    def execute(self, text: str) -> str:
        """Run one trainer command in the server's syntax; return the server's reply."""
        try:
            c = cmd.parse_trainer(text)
        except CommandError as exc:
            return exc.reply
        s = self.state
        try:
            if isinstance(c, cmd.MoveBall):
                vx, vy = c.vel or (0.0, 0.0)
                self.move_ball(c.x, c.y, vx, vy)
                return "(ok move)"
            if isinstance(c, cmd.MovePlayer):
                vx, vy = c.vel or (0.0, 0.0)
                self.move_player(c.team, c.unum, c.x, c.y, c.dir, vx, vy)
                return "(ok move)"
            if isinstance(c, cmd.ChangeMode):
                self.change_mode(c.mode)
                return "(ok change_mode)"
            if isinstance(c, cmd.Recover):
                self.recover()
                return "(ok recover)"
            if isinstance(c, cmd.Start):
                self.start()
                return "(ok start)"
            if isinstance(c, cmd.CheckBall):
                return f"(ok check_ball {s.time} {self.check_ball()})"
            if isinstance(c, cmd.TeamNames):
                return self.stadium._team_names_text()
            if isinstance(c, cmd.Look):
                return render.render(self.stadium.vision.look(s.time))
            if isinstance(c, cmd.Eye):
                self.eye = c.on
                return f"(ok eye {'on' if c.on else 'off'})"
            if isinstance(c, cmd.Ear):
                return f"(ok ear {'on' if c.on else 'off'})"
            if isinstance(c, cmd.TrainerSay):
                self.stadium.audio.trainer_say(c.message)
                return "(ok say)"
            if isinstance(c, cmd.ChangePlayerType):
                assert c.team is not None and c.type_id is not None
                return self.change_player_type(c.team, c.unum, c.type_id)
            if isinstance(c, cmd.Compression):
                return f"(ok compression {c.level})"
            if isinstance(c, cmd.Done):
                return ""
        except ValueError:
            return "(error illegal_object_form)"
        return "(ok)"
