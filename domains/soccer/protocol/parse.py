"""Parse what rcssserver 19 sends a player or online coach into structured data.

``parse(text)`` returns exactly the dict the server modules produce for that
message, so an in-process agent may take the data directly and a networked one
may parse the text, with the same result (``parse(render(x)) == x``).  This
module is the reference for agent authors; every message is a dict with a
``"type"``:

``see`` (player, ``(see T ...)``)
    ``{"type": "see", "time": T, "objects": [OBJ, ...]}`` in the server's order.
    Flags, goals, ball, lines, behind objects (``"F"``, ``"G"``, ``"B"``, ``"P"``)::

        {"name": "f c t", "dist": 24.5, "dir": -35, "dist_chg": 0.0 | None, "dir_chg": 0.0 | None}

    players (``"p"``; ``team``/``unum`` ``None`` when too far to tell)::

        {"name": "p", "team": "HELIOS_L" | None, "unum": 4 | None, "goalie": bool,
         "dist": 11.0, "dir": 29, "dist_chg": float | None, "dir_chg": float | None,
         "body": int | None, "head": int | None, "point": int | None,
         "action": "t" | "k" | None}

    (``dist`` is ``None`` only in low view quality, which synch see never uses.)

``sense_body`` (player)::

    {"type": "sense_body", "time": T, "view_quality": "high", "view_width": "normal",
     "stamina": 8000.0, "effort": 1.0, "capacity": 130600.0, "speed": 0.0, "speed_dir": 0,
     "head_angle": 0, "counts": {"kick": 0, "dash": 0, "turn": 0, "say": 0, "turn_neck": 0,
     "catch": 0, "move": 0, "change_view": 0, "change_focus": 0},
     "arm": {"movable": 0, "expires": 0, "dist": 0.0, "dir": 0, "count": 0},
     "focus": {"side": "l" | None, "unum": 7 | None, "count": 0},
     "tackle": {"expires": 0, "count": 0}, "collision": [] | ["ball", "player", "post"],
     "foul": {"charged": 0, "card": "none" | "yellow" | "red"},
     "focus_point": {"dist": 0.0, "dir": 0.0}}

``hear`` (player or coach), by ``sender``:

* ``"referee"``: ``{"type": "hear", "time": T, "sender": "referee", "message": "kick_off_l"}``
* ``"self"``, ``"coach"`` (trainer): ``{..., "sender": "self", "message": "text"}``
* ``"our"``: ``{..., "sender": "our", "dir": 145 | None, "unum": 1, "message": "text" | None}``
  (``dir``/``message`` ``None`` in the partial form ``(hear T our UNUM)``)
* ``"opp"``: ``{..., "sender": "opp", "dir": 18 | None, "message": "text" | None}``
* ``"online_coach_left"``/``"online_coach_right"``: ``{..., "kind": "freeform", "message": "text"}``,
  ``{..., "kind": "clang", "message": "(info ...)"}`` (the CLang payload as text), or
  ``{..., "kind": "unsupported_clang", "message": None}``
* ``"player"`` (what the online coach hears): ``{..., "sender": "player", "team": "HELIOS_L",
  "unum": 7, "goalie": False, "message": "text"}``

``see_global`` / ``look`` (online coach; ``look`` is the ``(ok look T ...)`` reply)::

    {"type": "see_global", "time": T, "objects": [
        {"name": "g r", "x": 52.5, "y": 0.0}, {"name": "g l", "x": -52.5, "y": 0.0},
        {"name": "b", "x": 0.0, "y": 0.0, "vx": 0.0, "vy": 0.0},
        {"name": "p", "team": "HELIOS_L", "unum": 1, "goalie": True, "x": -49.0, "y": 0.0,
         "vx": 0.0, "vy": 0.0, "body": -24, "neck": 0, "point": int | None,
         "action": "t" | "k" | "f" | None, "card": "y" | "r" | None}, ...]}

Others:

* ``{"type": "init", "side": "l", "unum": 11, "play_mode": "before_kick_off"}``; the coach's
  ``(init l ok)`` has ``unum``/``play_mode`` ``None``, the trainer's ``(init ok)`` also ``side``
* ``{"type": "reconnect", "side": "l", "play_mode": "play_on"}``
* ``{"type": "server_param" | "player_param", "params": {name: value}}`` and
  ``{"type": "player_type", "params": {"id": 0, "player_speed_max": 1.05, ...}}``: values are
  typed as the parameter is (bool, int, float, str; unknown names: int if the text is an
  integer, else float, quoted text str)
* ``{"type": "change_player_type", "side": None | "l", "unum": 1, "type_id": 11 | None,
  "goalie": False}``
* ``{"type": "clang", "team": "HELIOS_L", "unum": 1, "goalie": True, "min": 7, "max": 8}``
  (the coach's ``(clang (ver (p ...) MIN MAX))``)
* ``{"type": "score", "time": T, "our": 0, "opp": 0}``
* ``{"type": "error" | "warning", "message": "illegal_command_form"}``
* ``{"type": "ok", "what": "say", "args": ""}`` (``args`` is the rest as text: ``"on"``
  for ``(ok eye on)``, ``"(ver 7 16)"`` for ``(ok clang (ver 7 16))``)
* ``{"type": "think"}``

Parse errors raise :class:`ParseError` naming the message.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from typing import Any

from domains.soccer.params import PLAYER_PARAM_NAMES, SERVER_PARAM_NAMES, PlayerParams, ServerParams
from domains.soccer.protocol.render import SENSE_BODY_COUNTS

__all__ = ["parse", "parse_sensation", "ParseError", "read_sexp"]


class ParseError(ValueError):
    """A server message this parser cannot read."""


class Quoted(str):
    """A token that was a quoted string in the text (the quotes removed)."""


_TOKEN = re.compile(r'"[^"]*"|[()]|[^\s()"]+')


def read_sexp(text: str) -> list[Any]:
    """The S-expression ``text`` as nested lists of atoms (``str``) and :class:`Quoted` strings."""
    stack: list[list[Any]] = [[]]
    for tok in _TOKEN.findall(text):
        if tok == "(":
            stack.append([])
        elif tok == ")":
            if len(stack) < 2:
                raise ParseError(f"unbalanced ')' in {text[:60]!r}")
            done = stack.pop()
            stack[-1].append(done)
        elif tok[0] == '"':
            stack[-1].append(Quoted(tok[1:-1]))
        else:
            stack[-1].append(tok)
    if len(stack) != 1 or len(stack[0]) != 1 or not isinstance(stack[0][0], list):
        raise ParseError(f"not one S-expression: {text[:60]!r}")
    return stack[0][0]


# ---- see ------------------------------------------------------------------------------------


def _player_head(name: list[Any]) -> tuple[str | None, int | None, bool]:
    team = str(name[1]) if len(name) > 1 else None
    unum = int(name[2]) if len(name) > 2 else None
    goalie = len(name) > 3 and name[3] == "goalie"
    return team, unum, goalie


def _see_object(item: list[Any]) -> dict[str, Any]:
    name = item[0]
    rest = item[1:]
    if name[0] == "p":
        team, unum, goalie = _player_head(name)
        action = None
        if rest and rest[-1] in ("t", "k"):
            action = rest[-1]
            rest = rest[:-1]
        o: dict[str, Any] = {"name": "p", "team": team, "unum": unum, "goalie": goalie,
                             "dist": None, "dir": 0, "dist_chg": None, "dir_chg": None,
                             "body": None, "head": None, "point": None, "action": action}
        n = len(rest)
        if team is None or n == 2:  # (p) D DIR, (p "T") D DIR
            o["dist"], o["dir"] = float(rest[0]), int(rest[1])
        elif unum is None or n == 3:  # (p "T") D DIR POINT
            o["dist"], o["dir"], o["point"] = float(rest[0]), int(rest[1]), int(rest[2])
        else:  # D DIR DCHG ACHG BODY HEAD [POINT]
            o["dist"], o["dir"] = float(rest[0]), int(rest[1])
            o["dist_chg"], o["dir_chg"] = float(rest[2]), float(rest[3])
            o["body"], o["head"] = int(rest[4]), int(rest[5])
            if n > 6:
                o["point"] = int(rest[6])
        return o
    n = len(rest)
    if n == 1:
        return {"name": " ".join(name), "dist": None, "dir": int(rest[0]), "dist_chg": None, "dir_chg": None}
    o = {"name": " ".join(name), "dist": float(rest[0]), "dir": int(rest[1]), "dist_chg": None, "dir_chg": None}
    if n >= 4:
        o["dist_chg"], o["dir_chg"] = float(rest[2]), float(rest[3])
    return o


def _see(e: list[Any]) -> dict[str, Any]:
    return {"type": "see", "time": int(e[1]), "objects": [_see_object(item) for item in e[2:]]}


# ---- sense_body ------------------------------------------------------------------------------


def _sense_body(e: list[Any]) -> dict[str, Any]:
    f = {item[0]: item[1:] for item in e[2:]}
    arm = {k[0]: k[1:] for k in f["arm"]}
    focus = {k[0]: k[1:] for k in f["focus"]}
    tackle = {k[0]: k[1:] for k in f["tackle"]}
    foul = {k[0]: k[1:] for k in f["foul"]}
    target = focus["target"]
    collision = [] if f["collision"] == ["none"] else [c[0] for c in f["collision"]]
    return {
        "type": "sense_body", "time": int(e[1]),
        "view_quality": f["view_mode"][0], "view_width": f["view_mode"][1],
        "stamina": float(f["stamina"][0]), "effort": float(f["stamina"][1]),
        "capacity": float(f["stamina"][2]),
        "speed": float(f["speed"][0]), "speed_dir": int(f["speed"][1]),
        "head_angle": int(f["head_angle"][0]),
        "counts": {name: int(f[name][0]) for name in SENSE_BODY_COUNTS},
        "arm": {"movable": int(arm["movable"][0]), "expires": int(arm["expires"][0]),
                "dist": float(arm["target"][0]), "dir": int(arm["target"][1]),
                "count": int(arm["count"][0])},
        "focus": {"side": None if target == ["none"] else target[0],
                  "unum": None if target == ["none"] else int(target[1]),
                  "count": int(focus["count"][0])},
        "tackle": {"expires": int(tackle["expires"][0]), "count": int(tackle["count"][0])},
        "collision": collision,
        "foul": {"charged": int(foul["charged"][0]), "card": foul["card"][0]},
        "focus_point": {"dist": float(f["focus_point"][0]), "dir": float(f["focus_point"][1])},
    }


# ---- hear ----------------------------------------------------------------------------------


def _hear(e: list[Any], text: str) -> dict[str, Any]:
    t = int(e[1])
    who = e[2]
    base: dict[str, Any] = {"type": "hear", "time": t}
    if isinstance(who, list):  # the online coach hears a player: (hear T (p "TEAM" UNUM) "MSG")
        team, unum, goalie = _player_head(who)
        return {**base, "sender": "player", "team": team, "unum": unum, "goalie": goalie,
                "message": str(e[3])}
    if who == "referee":
        # the message is the rest of the text, verbatim (e.g. "training Keepaway 1")
        return {**base, "sender": "referee", "message": _after(text, 3)}
    if who in ("self", "coach"):
        return {**base, "sender": who, "message": str(e[3])}
    if who in ("online_coach_left", "online_coach_right"):
        payload = e[3]
        if payload[0] == "freeform":
            return {**base, "sender": who, "kind": "freeform", "message": str(payload[1])}
        if payload[0] == "unsupported_clang":
            return {**base, "sender": who, "kind": "unsupported_clang", "message": None}
        return {**base, "sender": who, "kind": "clang", "message": _after(text, 3)}
    if who == "our":  # partial: (hear T our UNUM)
        return {**base, "sender": "our", "dir": None, "unum": int(e[3]), "message": None}
    if who == "opp":
        return {**base, "sender": "opp", "dir": None, "message": None}
    direction = int(who)
    if e[3] == "our":
        return {**base, "sender": "our", "dir": direction, "unum": int(e[4]), "message": str(e[5])}
    if e[3] == "opp":
        return {**base, "sender": "opp", "dir": direction, "message": str(e[4])}
    raise ParseError(f"unknown hear form: {text[:80]!r}")


# ---- the online coach -------------------------------------------------------------------------


def _global(e: list[Any], kind: str, items: list[Any]) -> dict[str, Any]:
    objects: list[dict[str, Any]] = []
    for item in items:
        name, rest = item[0], item[1:]
        if name[0] == "p":
            team, unum, goalie = _player_head(name)
            o: dict[str, Any] = {"name": "p", "team": team, "unum": unum, "goalie": goalie,
                                 "x": float(rest[0]), "y": float(rest[1]),
                                 "vx": float(rest[2]), "vy": float(rest[3]),
                                 "body": int(rest[4]), "neck": int(rest[5]),
                                 "point": None, "action": None, "card": None}
            for tok in rest[6:]:
                if tok in ("t", "k", "f"):
                    o["action"] = tok
                elif tok in ("y", "r"):
                    o["card"] = tok
                else:
                    o["point"] = int(tok)
            objects.append(o)
        elif name[0] == "b":
            objects.append({"name": "b", "x": float(rest[0]), "y": float(rest[1]),
                            "vx": float(rest[2]), "vy": float(rest[3])})
        else:
            objects.append({"name": " ".join(name), "x": float(rest[0]), "y": float(rest[1])})
    return {"type": kind, "time": int(e[0]), "objects": objects}


# ---- parameters and replies ----------------------------------------------------------------------

_SERVER_TYPES = {name: type(getattr(ServerParams(), name)) for name in SERVER_PARAM_NAMES}
_PLAYER_TYPES = {name: type(getattr(PlayerParams(), name)) for name in PLAYER_PARAM_NAMES}


def _typed(value: Any, kind: type | None) -> Any:
    if isinstance(value, Quoted):
        return str(value)
    if kind is bool:
        return value not in ("0", "false")
    if kind is int:
        return int(value)
    if kind is float:
        return float(value)
    if kind is str:
        return str(value)
    try:
        return int(value)
    except ValueError:
        return float(value)


def _params(e: list[Any]) -> dict[str, Any]:
    kind = e[0]
    types = _SERVER_TYPES if kind == "server_param" else _PLAYER_TYPES if kind == "player_param" else {}
    params = {}
    for item in e[1:]:
        name = item[0]
        if kind == "player_type":
            params[name] = int(item[1]) if name == "id" else float(item[1])
        else:
            params[name] = _typed(item[1], types.get(name))
    return {"type": kind, "params": params}


def _init(e: list[Any]) -> dict[str, Any]:
    if len(e) == 2:  # (init ok)
        return {"type": "init", "side": None, "unum": None, "play_mode": None}
    if e[2] == "ok":
        return {"type": "init", "side": e[1], "unum": None, "play_mode": None}
    return {"type": "init", "side": e[1], "unum": int(e[2]), "play_mode": e[3]}


def _change_player_type(e: list[Any]) -> dict[str, Any]:
    rest = e[1:]
    side = None
    if rest[0] in ("l", "r"):
        side, rest = rest[0], rest[1:]
    goalie = rest[-1] == "goalie"
    if goalie:
        rest = rest[:-1]
    return {"type": "change_player_type", "side": side, "unum": int(rest[0]),
            "type_id": int(rest[1]) if len(rest) > 1 else None, "goalie": goalie}


def _after(text: str, words: int) -> str:
    """The text after the first ``words`` words inside the outer parentheses, verbatim."""
    inner = text[1:text.rindex(")")]
    parts = inner.split(None, words)
    return parts[words] if len(parts) > words else ""


def parse(text: str) -> dict[str, Any]:
    """The structured form of one server message (see the module docstring)."""
    text = text.rstrip("\x00").strip()
    try:
        e = read_sexp(text)
        head = e[0]
        if head == "see":
            return _see(e)
        if head == "sense_body":
            return _sense_body(e)
        if head == "hear":
            return _hear(e, text)
        if head == "see_global":
            return _global(e[1:], "see_global", e[2:])
        if head == "ok":
            what = e[1]
            if what == "look":
                return _global(e[2:], "look", e[3:])
            return {"type": "ok", "what": what, "args": _after(text, 2)}
        if head in ("server_param", "player_param", "player_type"):
            return _params(e)
        if head == "init":
            return _init(e)
        if head == "reconnect":
            return {"type": "reconnect", "side": e[1], "play_mode": e[2]}
        if head == "change_player_type":
            return _change_player_type(e)
        if head == "clang":
            ver = e[1]
            team, unum, goalie = _player_head(ver[1])
            return {"type": "clang", "team": team, "unum": unum, "goalie": goalie,
                    "min": int(ver[2]), "max": int(ver[3])}
        if head == "score":
            return {"type": "score", "time": int(e[1]), "our": int(e[2]), "opp": int(e[3])}
        if head in ("error", "warning"):
            return {"type": head, "message": _after(text, 1)}
        if head == "think":
            return {"type": "think"}
    except ParseError:
        raise
    except (IndexError, KeyError, ValueError, TypeError) as exc:
        raise ParseError(f"cannot parse server message {text[:80]!r}: {exc}") from None
    raise ParseError(f"unknown server message {text[:80]!r}")


def parse_sensation(sensation: Iterable[str | dict[str, Any]] | None) -> Iterator[dict[str, Any]]:
    """Each message of a sensation in order, as :func:`parse` reads it; a message that is
    already a dict (an in-process agent's data) passes as it is, one that cannot be parsed
    is skipped."""
    for raw in sensation or ():
        if isinstance(raw, str):
            try:
                msg = parse(raw)
            except ParseError:
                continue
        else:
            msg = raw
        yield msg
