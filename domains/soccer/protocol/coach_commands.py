"""Online-coach and trainer (offline coach) commands, read as the reference server does.

Both coaches' parsers are ``sscanf`` calls on the command name and then on
the arguments (``OnlineCoach::parse_command``, ``Coach::parse_command``,
``Coach::parse_move`` in ``coach.cpp``; the init messages in ``stadium.cpp``),
reproduced with :func:`~domains.soccer.protocol.scan.scanf` and the same
format strings, so the same texts pass and fail: trailing text after the
arguments is ignored, ``(move (ball) 1 2 x)`` is a move to (1, 2).  Errors
are :class:`~domains.soccer.protocol.commands.CommandError` with the server's
reply (``(error illegal_command_form)``, ``(error unknown_command)``,
``(error illegal_object_form)``, ``(error illegal_mode)``, ...).

The online coach's ``say`` payload (CLang) is returned verbatim for the CLang
parser of :mod:`domains.soccer.clang`.  What depends on the game (play mode,
substitutions left, team names) is the world's to check.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from domains.soccer.protocol.commands import (
    ILLEGAL_COMMAND_FORM,
    UNKNOWN_COMMAND,
    Bye,
    CommandError,
    Compression,
    Done,
)
from domains.soccer.protocol.scan import scanf
from domains.soccer.server.field import PLAYMODE_BY_NAME, PlayMode

_NAME = " ( %127[-0-9a-zA-Z.+*/?<>_] "


@dataclass(frozen=True, slots=True)
class Look:
    pass


@dataclass(frozen=True, slots=True)
class Eye:
    on: bool


@dataclass(frozen=True, slots=True)
class Ear:
    on: bool


@dataclass(frozen=True, slots=True)
class CheckBall:
    pass


@dataclass(frozen=True, slots=True)
class TeamNames:
    pass


@dataclass(frozen=True, slots=True)
class CoachSay:
    """The online coach's ``(say CLANG)``: ``payload`` is the CLang message text, verbatim."""

    payload: str


@dataclass(frozen=True, slots=True)
class ChangePlayerType:
    """``team`` only for the trainer (a team name); ``goalie`` for ``(change_player_type U goalie)``."""

    unum: int
    type_id: int | None
    team: str | None = None
    goalie: bool = False


@dataclass(frozen=True, slots=True)
class TeamGraphic:
    """``(team_graphic (X Y "xpm line" ...))``; ``xpm`` holds the quoted lines."""

    x: int
    y: int
    xpm: tuple[str, ...]

    def xpm_valid(self) -> bool:
        """An XPM header ``W H NCOLORS CPP``, NCOLORS colour lines, H rows of W*CPP characters."""
        try:
            w, h, ncolors, cpp = (int(v) for v in self.xpm[0].split()[:4])
        except (ValueError, IndexError):
            return False
        rows = self.xpm[1 + ncolors:]
        return len(rows) == h and all(len(r) == w * cpp for r in rows)

    @property
    def size(self) -> tuple[int, int]:
        w, h = self.xpm[0].split()[:2]
        return int(w), int(h)


@dataclass(frozen=True, slots=True)
class Start:
    pass


@dataclass(frozen=True, slots=True)
class ChangeMode:
    mode: PlayMode


@dataclass(frozen=True, slots=True)
class MoveBall:
    """``vel`` is ``None`` when only a position (and possibly an ignored direction) was given."""

    x: float
    y: float
    vel: tuple[float, float] | None = None


@dataclass(frozen=True, slots=True)
class MovePlayer:
    """``dir`` in degrees as given (the server bounds it to [minmoment, maxmoment])."""

    team: str
    unum: int
    x: float
    y: float
    dir: float | None = None
    vel: tuple[float, float] | None = None


@dataclass(frozen=True, slots=True)
class Recover:
    pass


@dataclass(frozen=True, slots=True)
class TrainerSay:
    message: str


def _fail(reply: str, text: str) -> CommandError:
    return CommandError(reply, detail=repr(text))


def _command_name(text: str) -> str:
    count, values, _ = scanf(text, _NAME)
    if count != 1:
        raise _fail(ILLEGAL_COMMAND_FORM, text)
    return values[0]


def _compression(text: str) -> Compression:
    count, values, _ = scanf(text, " ( compression %d ) ")
    if count != 1 or values[0] > 9:
        raise _fail(ILLEGAL_COMMAND_FORM, text)
    return Compression(values[0])


def _on_off(text: str, fmt: str, cls: type) -> Eye | Ear:
    count, values, _ = scanf(text, fmt)
    if count != 1 or values[0] not in ("on", "off"):
        raise _fail(ILLEGAL_COMMAND_FORM, text)
    return cls(values[0] == "on")


def parse_online_coach(text: str) -> object:
    """One online-coach command (``look``, ``eye``, ``say``, ``change_player_type``, ``team_names``,
    ``team_graphic``, ``check_ball``, ``compression``, ``done``, ``bye``)."""
    name = _command_name(text)
    if name in _SIMPLE:
        return _SIMPLE[name]
    if name == "say":
        return CoachSay(_say_payload(text))
    if name == "eye":
        return _on_off(text, " ( eye %15[^ ()] ) ", Eye)
    if name == "change_player_type":
        count, values, _ = scanf(text, " ( change_player_type %d %d )")
        if count == 2:
            return ChangePlayerType(values[0], values[1])
        count, values, _ = scanf(text, " ( change_player_type %d %15[^ ( )] ) ")
        if count == 2 and values[1].startswith("goalie"):
            return ChangePlayerType(values[0], None, goalie=True)
        raise _fail(ILLEGAL_COMMAND_FORM, text)
    if name == "compression":
        return _compression(text)
    if name == "team_graphic":
        count, values, _ = scanf(text, " ( team_graphic ( %d %d ")
        if count != 2:
            raise _fail(ILLEGAL_COMMAND_FORM, text)
        return TeamGraphic(values[0], values[1], tuple(re.findall(r'"([^"]*)"', text)))
    raise _fail(UNKNOWN_COMMAND, text)


_SIMPLE = {"check_ball": CheckBall(), "look": Look(), "team_names": TeamNames(), "done": Done(),
           "bye": Bye()}
_SAY = re.compile(r"\s*\(\s*say\s(.*)\)\s*\Z", re.S)


def _say_payload(text: str) -> str:
    m = _SAY.match(text)
    if m is None or not m.group(1).strip():
        raise _fail("(error could_not_parse_say)", text)
    return m.group(1).strip()


def parse_trainer(text: str, freeform_msg_size: int = 128) -> object:
    """One trainer command (``start``, ``change_mode``, ``move``, ``look``, ``eye``, ``ear``,
    ``recover``, ``check_ball``, ``team_names``, ``change_player_type``, ``say``, ``done``,
    ``compression``); ``init`` is :func:`~domains.soccer.protocol.connect.parse_trainer_init`."""
    name = _command_name(text)
    if name in _TRAINER_SIMPLE:
        return _TRAINER_SIMPLE[name]
    if name == "change_mode":
        count, values, _ = scanf(text, " ( change_mode %127[-0-9a-zA-Z.+*/?<>_] ) %n ")
        if count != 1:
            raise _fail(ILLEGAL_COMMAND_FORM, text)
        mode = PLAYMODE_BY_NAME.get(values[0])
        if mode is None:
            raise _fail("(error illegal_mode)", text)
        return ChangeMode(mode)
    if name == "move":
        return _trainer_move(text)
    if name == "say":
        count, values, _ = scanf(text, " ( %s %[-0-9a-zA-Z ().+*/?<>_]")
        if count != 2:
            raise _fail(ILLEGAL_COMMAND_FORM, text)
        msg = values[1]
        msg = msg[:freeform_msg_size] if len(msg) > freeform_msg_size else msg.removesuffix(")")
        return TrainerSay(msg)
    if name == "ear":
        return _on_off(text, " ( ear %15[^ ()] ) ", Ear)
    if name == "eye":
        return _on_off(text, " ( eye %15[^ ()] ) ", Eye)
    if name == "change_player_type":
        count, values, _ = scanf(text, " ( change_player_type %127s %d %d ) ")
        if count != 3:
            raise _fail(ILLEGAL_COMMAND_FORM, text)
        return ChangePlayerType(values[1], values[2], team=values[0])
    if name == "compression":
        return _compression(text)
    raise _fail(UNKNOWN_COMMAND, text)


_TRAINER_SIMPLE = {"start": Start(), "look": Look(), "team_names": TeamNames(), "recover": Recover(),
                   "check_ball": CheckBall(), "done": Done()}


def _trainer_move(text: str) -> MoveBall | MovePlayer:
    count, values, _ = scanf(text, " ( move ( %127[^)] ) %lf %lf %lf %lf %lf ) %n ")
    if count < 3 or any(math.isnan(v) for v in values[1:]):
        raise _fail("(error illegal_object_form)", text)
    obj, nums = "(" + values[0] + ")", values[1:]
    if obj == "(ball)":
        if len(nums) in (2, 3):
            return MoveBall(nums[0], nums[1])
        if len(nums) == 5:
            return MoveBall(nums[0], nums[1], (nums[3], nums[4]))
        raise _fail(ILLEGAL_COMMAND_FORM, text)
    pcount, pvalues, _ = scanf(obj, "(player %s %d)")
    if pcount != 2 or not 1 <= pvalues[1] <= 11:
        raise _fail("(error illegal_object_form)", text)
    team, unum = pvalues
    if len(nums) == 2:
        return MovePlayer(team, unum, nums[0], nums[1])
    if len(nums) == 3:
        return MovePlayer(team, unum, nums[0], nums[1], nums[2])
    if len(nums) == 5:
        return MovePlayer(team, unum, nums[0], nums[1], nums[2], (nums[3], nums[4]))
    raise _fail(ILLEGAL_COMMAND_FORM, text)
