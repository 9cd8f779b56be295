"""Structured sensations and replies → the reference server's exact text.

:func:`render` takes the dicts the server modules produce (``see``,
``sense_body``, ``hear``, ``see_global``, ...; their layouts are documented in
:mod:`domains.soccer.protocol.parse`, the reference for agent authors) and
returns the text rcssserver 19 sends for them, byte for byte (without the
trailing NUL of the UDP datagram).  Numbers print as the server's
``std::ostream`` does: ``%g`` (6 significant digits) for doubles, decimal ints.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from domains.soccer.protocol.numbers import fmt

__all__ = ["render", "render_object", "as_shown", "SENSE_BODY_COUNTS"]

#: the command counts of ``sense_body`` in the server's order (SerializerPlayerStdv1/5/7/18)
SENSE_BODY_COUNTS = ("kick", "dash", "turn", "say", "turn_neck", "catch", "move", "change_view",
                     "change_focus")


def _g(x: float) -> str:
    return format(x, "g")  # identical to C's %g, as fmt() prints floats


def as_shown(x: float) -> float:
    """``x`` as the text shows it: rounded to the 6 significant digits of ``%g``.

    Structured sensations hold such values, so that ``parse(render(d)) == d``.
    """
    return float(format(x, "g"))


def _player_name(o: dict[str, Any]) -> str:
    team = o["team"]
    if team is None:
        return "p"
    if o["unum"] is None:
        return f'p "{team}"'
    return f'p "{team}" {o["unum"]} goalie' if o["goalie"] else f'p "{team}" {o["unum"]}'


def render_object(o: dict[str, Any]) -> str:
    """One object of a ``see``: ``((f c t) 24.5 -35)``, ``((p "T" 4) 11 29 0 -0 54 105)``, ..."""
    name = o["name"]
    if name != "p":
        if o["dist"] is None:
            return f"(({name}) {o['dir']})"
        if o["dist_chg"] is None:
            return f"(({name}) {o['dist']:g} {o['dir']})"
        return f"(({name}) {o['dist']:g} {o['dir']} {o['dist_chg']:g} {o['dir_chg']:g})"
    parts = [f"({_player_name(o)})"]
    if o["dist"] is not None:
        parts.append(_g(o["dist"]))
    parts.append(str(o["dir"]))
    if o["dist_chg"] is not None:
        parts.append(_g(o["dist_chg"]))
        parts.append(_g(o["dir_chg"]))
    if o["body"] is not None:
        parts.append(str(o["body"]))
        parts.append(str(o["head"]))
    if o["point"] is not None:
        parts.append(str(o["point"]))
    if o["action"] is not None:
        parts.append(o["action"])
    return "(" + " ".join(parts) + ")"


def _see(d: dict[str, Any]) -> str:
    # Flags, goals, the ball and lines are most of a see: formatted inline, without a call.
    out = [f"(see {d['time']}"]
    append = out.append
    for o in d["objects"]:
        name = o["name"]
        if name == "p":
            append(render_object(o))
            continue
        dist = o["dist"]
        if dist is None:
            append(f"(({name}) {o['dir']})")
        elif o["dist_chg"] is None:
            append(f"(({name}) {dist:g} {o['dir']})")
        else:
            append(f"(({name}) {dist:g} {o['dir']} {o['dist_chg']:g} {o['dir_chg']:g})")
    return " ".join(out) + ")"


def _sense_body(d: dict[str, Any]) -> str:
    counts = d["counts"]
    arm, focus, tackle, foul, fp = d["arm"], d["focus"], d["tackle"], d["foul"], d["focus_point"]
    target = "none" if focus["side"] is None else f"{focus['side']} {focus['unum']}"
    collision = "".join(f" ({c})" for c in d["collision"]) or " none"
    return (
        f"(sense_body {d['time']} (view_mode {d['view_quality']} {d['view_width']})"
        f" (stamina {_g(d['stamina'])} {_g(d['effort'])} {_g(d['capacity'])})"
        f" (speed {_g(d['speed'])} {d['speed_dir']}) (head_angle {d['head_angle']})"
        + "".join(f" ({name} {counts[name]})" for name in SENSE_BODY_COUNTS)
        + f" (arm (movable {arm['movable']}) (expires {arm['expires']})"
        f" (target {_g(arm['dist'])} {arm['dir']}) (count {arm['count']}))"
        f" (focus (target {target}) (count {focus['count']}))"
        f" (tackle (expires {tackle['expires']}) (count {tackle['count']}))"
        f" (collision{collision})"
        f" (foul (charged {foul['charged']}) (card {foul['card']}))"
        f" (focus_point {_g(fp['dist'])} {_g(fp['dir'])}))"
    )


def _hear(d: dict[str, Any]) -> str:
    t, sender = d["time"], d["sender"]
    if sender == "referee":
        return f"(hear {t} referee {d['message']})"
    if sender in ("self", "coach"):
        return f'(hear {t} {sender} "{d["message"]}")'
    if sender == "our":
        if d["message"] is None:
            return f"(hear {t} our {d['unum']})"
        return f'(hear {t} {d["dir"]} our {d["unum"]} "{d["message"]}")'
    if sender == "opp":
        if d["message"] is None:
            return f"(hear {t} opp)"
        return f'(hear {t} {d["dir"]} opp "{d["message"]}")'
    if sender in ("online_coach_left", "online_coach_right"):
        kind = d["kind"]
        if kind == "freeform":
            payload = f'(freeform "{d["message"]}")'
        elif kind == "unsupported_clang":
            payload = "(unsupported_clang)"
        else:
            payload = d["message"]
        return f"(hear {t} {sender} {payload})"
    if sender == "player":  # what the online coach hears from players
        return f'(hear {t} ({_player_name(d)}) "{d["message"]}")'
    raise ValueError(f"render: unknown hear sender {sender!r}")


def _global(d: dict[str, Any]) -> str:
    head = "(see_global" if d["type"] == "see_global" else "(ok look"
    parts = [f"{head} {d['time']}"]
    for o in d["objects"]:
        name = o["name"]
        if name == "p":
            text = (f"(({_player_name(o)}) {_g(o['x'])} {_g(o['y'])} {_g(o['vx'])} {_g(o['vy'])}"
                    f" {o['body']} {o['neck']}")
            if o["point"] is not None:
                text += f" {o['point']}"
            if o["action"] is not None:
                text += " " + o["action"]
            if o["card"] is not None:
                text += " " + o["card"]
            parts.append(text + ")")
        elif name == "b":
            parts.append(f"((b) {_g(o['x'])} {_g(o['y'])} {_g(o['vx'])} {_g(o['vy'])})")
        else:
            parts.append(f"(({name}) {_g(o['x'])} {_g(o['y'])})")
    return " ".join(parts) + ")"


def _params(d: dict[str, Any]) -> str:
    body = "".join(f"({name} {_value(value)})" for name, value in d["params"].items())
    return f"({d['type']} {body})"


def _player_type(d: dict[str, Any]) -> str:
    return "(player_type " + "".join(f"({k} {_value(v)})" for k, v in d["params"].items()) + ")"


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "1" if v else "0"
    if isinstance(v, str):
        return f'"{v}"'
    return fmt(v)


def _init(d: dict[str, Any]) -> str:
    if d["unum"] is not None:
        return f"(init {d['side']} {d['unum']} {d['play_mode']})"
    if d["side"] is not None:
        return f"(init {d['side']} ok)"
    return "(init ok)"


def _change_player_type(d: dict[str, Any]) -> str:
    parts = ["(change_player_type"]
    if d["side"] is not None:
        parts.append(d["side"])
    parts.append(str(d["unum"]))
    if d["type_id"] is not None:
        parts.append(str(d["type_id"]))
    if d["goalie"]:
        parts.append("goalie")
    return " ".join(parts) + ")"


def _clang(d: dict[str, Any]) -> str:
    return f"(clang (ver ({_player_name(d)}) {d['min']} {d['max']}))"


def _with_text(word: str) -> Callable[[dict[str, Any]], str]:
    def out(d: dict[str, Any]) -> str:
        return f"({word} {d['message']})"
    return out


def _ok(d: dict[str, Any]) -> str:
    return f"(ok {d['what']} {d['args']})" if d["args"] else f"(ok {d['what']})"


_RENDERERS: dict[str, Callable[[dict[str, Any]], str]] = {
    "see": _see,
    "sense_body": _sense_body,
    "hear": _hear,
    "see_global": _global,
    "look": _global,
    "server_param": _params,
    "player_param": _params,
    "player_type": _player_type,
    "init": _init,
    "reconnect": lambda d: f"(reconnect {d['side']} {d['play_mode']})",
    "change_player_type": _change_player_type,
    "clang": _clang,
    "score": lambda d: f"(score {d['time']} {d['our']} {d['opp']})",
    "error": _with_text("error"),
    "warning": _with_text("warning"),
    "ok": _ok,
    "think": lambda d: "(think)",
}


def render(d: dict[str, Any]) -> str:
    """The server's text for the structured message ``d`` (see :mod:`~domains.soccer.protocol.parse`)."""
    try:
        out = _RENDERERS[d["type"]]
    except KeyError:
        raise ValueError(f"render: unknown message type {d.get('type')!r}") from None
    return out(d)
