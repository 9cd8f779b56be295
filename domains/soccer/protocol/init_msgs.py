"""The server's connection messages: ``init`` replies and the parameter lines.

Texts as ``InitSenderCommonV8`` and the player / coach serializers write them
(``src/initsender.cpp``, ``src/serializercommonstdv8.cpp``,
``src/serializerplayerstdv*.cpp``):

* ``(server_param (name value)...)``: every parameter whose protocol version is
  at most the client's, in alphabetical order (the server iterates a
  ``std::map``), raw configuration values (``(half_time 300)``), floats
  ``%g``, bools ``0``/``1``, strings quoted.  The game log passes version 999
  and gets all 204, including the five v999 ones (``random_seed`` ...).
* ``(player_param ...)`` likewise for the 29 player parameters.
* ``(player_type (id N)(player_speed_max ...)...)``: 11 fields for clients
  below v14, 14 below v18, 25 below v19, 29 from v19.

Messages are returned without the NUL terminator the server appends to each
datagram; the transport adds it.  Protocol versions 7 and lower get the
parameters as unnamed positional lists, which is not reproduced
(:func:`server_param_msg` refuses them).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from domains.soccer.params import (
    PLAYER_PARAM_SPECS,
    SERVER_PARAM_SPECS,
    ParamSpec,
    PlayerParams,
    ServerParams,
)
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import HeteroType, printed_field_count

#: the version the game log uses to get every parameter
ALL_VERSIONS = 999

_SERVER_SPECS = tuple(sorted(SERVER_PARAM_SPECS, key=lambda s: s.name))
_PLAYER_SPECS = tuple(sorted(PLAYER_PARAM_SPECS, key=lambda s: s.name))


def param_value(value: bool | int | float | str) -> str:
    """One value as ``SerializerCommonStdv8::serializeParam`` writes it."""
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return f"{value:g}"
    return f'"{value}"'


def _params_msg(head: str, specs: Sequence[ParamSpec], values: dict, version: float) -> str:
    if version < 8:
        raise ValueError(f"{head}: protocol version {version:g} < 8 gets positional parameter "
                         "lists, which are not supported")
    body = "".join(
        f"({s.name} {param_value(values[s.name])})" for s in specs if s.version <= version
    )
    return f"({head} {body})"


def server_param_msg(sp: ServerParams, version: float = ALL_VERSIONS) -> str:
    """``(server_param ...)`` for a client of protocol ``version`` (999: the game log's 204)."""
    return _params_msg("server_param", _SERVER_SPECS, sp.model_dump(), version)


def player_param_msg(pp: PlayerParams, version: float = ALL_VERSIONS) -> str:
    """``(player_param ...)`` for a client of protocol ``version``."""
    return _params_msg("player_param", _PLAYER_SPECS, pp.model_dump(), version)


def player_type_msg(htype: HeteroType, version: float = ALL_VERSIONS) -> str:
    """``(player_type (id N)...)`` with the fields a client of ``version`` gets."""
    fields = htype.printed()[: printed_field_count(version)]
    body = "".join(f"({name} {value:g})" for name, value in fields)
    return f"(player_type (id {htype.id}){body})"


def init_reply(side: str, unum: int, play_mode: PlayMode) -> str:
    """``(init l 3 before_kick_off)``."""
    return f"(init {side} {unum} {play_mode.text})"


def reconnect_reply(side: str, play_mode: PlayMode) -> str:
    """``(reconnect l play_mode)``."""
    return f"(reconnect {side} {play_mode.text})"


def online_coach_init_reply(side: str) -> str:
    """``(init l ok)`` — the online coach's reply from protocol 6 on."""
    return f"(init {side} ok)"


def trainer_init_reply() -> str:
    """``(init ok)`` — the offline coach's (trainer's) reply."""
    return "(init ok)"


def change_player_type_msg(unum: int, type_id: int | None = None) -> str:
    """To teammates and the own coach ``(change_player_type UNUM TYPE)``; to opponents
    (``type_id=None``) ``(change_player_type UNUM)``."""
    if type_id is None:
        return f"(change_player_type {unum})"
    return f"(change_player_type {unum} {type_id})"


def change_to_goalie_msg(side: str, unum: int) -> str:
    """``(change_player_type l 5 goalie)`` to every client of v16 and later."""
    return f"(change_player_type {side} {unum} goalie)"


def substitution_board_msg(side: str, unum: int, type_id: int) -> str:
    """``(change_player_type l 5 3)``: what monitors (and the text log) are told of a substitution."""
    return f"(change_player_type {side} {unum} {type_id})"


def changed_players_msgs(
    own_side: int, sides: Iterable[int], unums: Iterable[int], type_ids: Iterable[int]
) -> list[str]:
    """``sendChangedPlayers``: one message per player whose type is not 0, in player order;
    with the type for the receiver's own side, without it for the other side."""
    out = []
    for side, unum, type_id in zip(sides, unums, type_ids, strict=True):
        if type_id == 0:
            continue
        out.append(change_player_type_msg(int(unum), int(type_id) if side == own_side else None))
    return out


def player_init_sequence(
    side: str,
    unum: int,
    play_mode: PlayMode,
    version: float,
    sp: ServerParams,
    pp: PlayerParams,
    types: Sequence[HeteroType],
    changed: Sequence[str] = (),
    reconnect: bool = False,
) -> list[str]:
    """Everything a newly connected player receives, in order (``Player::sendInit`` and
    ``initObservationMode``): the init (or reconnect) reply, ``server_param``,
    ``player_param``, the player types, ``changed`` (from :func:`changed_players_msgs`),
    and ``(ok synch_see)`` for protocol 18 and later (synch see is switched on)."""
    head = reconnect_reply(side, play_mode) if reconnect else init_reply(side, unum, play_mode)
    msgs = [head, server_param_msg(sp, version), player_param_msg(pp, version)]
    msgs.extend(player_type_msg(t, version) for t in types)
    msgs.extend(changed)
    if version >= 18 and not reconnect:
        msgs.append("(ok synch_see)")
    return msgs


def coach_init_sequence(
    side: str | None,
    version: float,
    sp: ServerParams,
    pp: PlayerParams,
    types: Sequence[HeteroType],
    changed: Sequence[str] = (),
) -> list[str]:
    """What a coach receives on connecting: the online coach (``side`` ``"l"``/``"r"``)
    ``(init l ok)``, the trainer (``side=None``) ``(init ok)``; then the parameter lines,
    types and ``changed`` (online coach only; the trainer gets none, as on the server)."""
    head = trainer_init_reply() if side is None else online_coach_init_reply(side)
    msgs = [head, server_param_msg(sp, version), player_param_msg(pp, version)]
    msgs.extend(player_type_msg(t, version) for t in types)
    if side is not None:
        msgs.extend(changed)
    return msgs
