"""Connection messages, read as the reference server reads them (``stadium.cpp``).

A player's ``(init TEAM[ (version V)][ (goalie)])`` or ``(reconnect TEAM UNUM)``
on the init port (``Stadium::parsePlayerInit``), the online coach's ``(init
TEAM[ COACHNAME][ (version V)])`` (``parseOnlineCoachInit``) and the trainer's
``(init[ (version V)])`` (``parseCoachInit``), with the server's ``sscanf``
formats (:func:`~domains.soccer.protocol.scan.scanf`), so the same texts pass
and fail.  Two quirks kept on purpose: a team name is up to 15 characters of
``[+-_a-zA-Z0-9]`` where glibc reads ``+-_`` as the range ``'+'..'_'``; and an
online coach's ``(init TEAM)`` without a version is refused
(``illegal_command_form``: the coach-name scan fails on the ``)``).

What depends on the game (team full, one goalie, reconnect during play_on,
``version >= 8``-only rules) is the world's to check.
"""

from __future__ import annotations

from dataclasses import dataclass

from domains.soccer.protocol.commands import ILLEGAL_COMMAND_FORM, UNKNOWN_COMMAND, CommandError
from domains.soccer.protocol.scan import scanf


@dataclass(frozen=True, slots=True)
class PlayerInit:
    team: str
    version: float = 3.0
    goalie: bool = False


@dataclass(frozen=True, slots=True)
class Reconnect:
    team: str
    unum: int


@dataclass(frozen=True, slots=True)
class CoachInit:
    """The online coach's ``(init TEAM[ COACHNAME][ (version V)])`` (default version 5)."""

    team: str
    coach_name: str = ""
    version: float = 5.0


@dataclass(frozen=True, slots=True)
class TrainerInit:
    version: float = 3.0


_SPACE = " \t\n\r\f\v"


def _skip_space(text: str, pos: int) -> int:
    while pos < len(text) and text[pos] in _SPACE:
        pos += 1
    return pos


def _bad_follow(text: str, pos: int) -> bool:
    """The server's ``*msg != '(' && *msg != ')' && !isspace(*msg)`` (the end of text is bad)."""
    return pos >= len(text) or (text[pos] not in "()" and text[pos] not in _SPACE)


def parse_player_init(text: str) -> PlayerInit | Reconnect:
    """``(init TEAM[ (version V)][ (goalie)])`` or ``(reconnect TEAM UNUM)``, read as the
    server's ``sscanf`` calls do; errors are the server's replies (``illegal_teamname``,
    ``illegal_teamname_or_too_long_teamname``, ``illegal_command_form``, ``unknown_command``).
    The server refuses a reconnect during play_on before parsing it; that is the world's check."""
    if text.startswith("(init "):
        return _parse_init(text)
    if text.startswith("(reconnect "):
        count, values, _ = scanf(text, " ( reconnect %127s %d ) ")
        if count < 2:
            raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
        return Reconnect(values[0], values[1])
    raise CommandError(UNKNOWN_COMMAND, detail=repr(text))


def _parse_init(text: str) -> PlayerInit:
    count, values, pos = scanf(text, " ( init %15[+-_a-zA-Z0-9] %n ")
    if count != 1 or not pos:
        raise CommandError("(error illegal_teamname)", detail=repr(text))
    team = values[0]
    if _bad_follow(text, pos):
        raise CommandError("(error illegal_teamname_or_too_long_teamname)", detail=repr(text))
    version, goalie = 3.0, False
    while pos < len(text) and text[pos] != "(":
        pos += 1
    while pos < len(text) and text[pos] != ")":
        if text.startswith("(version ", pos):
            count, values, n = scanf(text[pos:], " ( version %lf ) %n ")
            if count != 1 or not n:
                raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
            version = values[0]
            pos += n
        elif text.startswith("(goalie)", pos):
            goalie = True
            pos += len("(goalie)")
        else:
            raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
        if _bad_follow(text, pos):
            raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
        pos = _skip_space(text, pos)
    return PlayerInit(team, version, goalie)


def parse_trainer_init(text: str) -> TrainerInit:
    """``(init[ (version V)])`` on the trainer port (default version 3, V >= 1)."""
    count, values, _ = scanf(text, " ( init ( version %lf ) ) ")
    if count not in (0, 1) or (values and values[0] < 1.0):
        raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
    return TrainerInit(values[0] if values else 3.0)


def parse_online_coach_init(text: str) -> CoachInit:
    """``(init TEAM[ COACHNAME][ (version V)])`` (``Stadium::parseOnlineCoachInit``)."""
    if not text.startswith("(init"):
        raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
    count, values, n = scanf(text, " ( init %15[+-_a-zA-Z0-9] %n ")
    if count != 1 or not n:
        raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
    team, rest = values[0], text[n:].lstrip(" \t\n\r\f\v")
    coach_name, version = "", 5.0
    if not rest.startswith("("):
        count, values, n = scanf(rest, " %127[+-_a-zA-Z0-9] %n ")
        if count != 1:
            raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
        coach_name, rest = values[0], rest[n:]
        if not rest or rest[0] not in "() \t\n\r\f\v":
            raise CommandError("(error illegal_coachname_or_too_long_coachname)", detail=repr(text))
    rest = rest[rest.find("("):] if "(" in rest else ""
    if rest.startswith("(version"):
        count, values, n = scanf(rest, " ( version %lf ) %n ")
        if count != 1 or not n:
            raise CommandError(ILLEGAL_COMMAND_FORM, detail=repr(text))
        rest = rest[n:]
        if not rest or rest[0] not in "() \t\n\r\f\v":
            raise CommandError("(error illegal_client_version)", detail=repr(text))
        version = values[0]
        if version < 5.0:
            raise CommandError("(error illegal_client_version)", detail=repr(text))
    return CoachInit(team, coach_name, version)
