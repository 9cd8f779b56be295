"""Player commands as the reference server parses them (protocol 19).

:func:`parse_player` reads one message the way ``player_command_tok.lpp``
(flex, longest match) and ``player_command_parser.ypp`` (bison) do: a message
is one or more commands, ``(turn 30)(dash 100)``; numbers are the lexer's
``INT`` / ``REAL`` / ``EXP`` (``1.``, ``inf`` or ``1_0`` are not numbers); a
word that is longer than a keyword is a plain string; ``(say hello world)``
is one token up to the *last* ``)`` whose text stays within the say
alphabet ``[-0-9A-Za-z().+*/?<>_ ]``.  Any failure is ``(error
illegal_command_form)``; the server has then already executed the complete
commands before the failing one, so :class:`CommandError` carries them in
``parsed``.

Connection messages (``(init TEAM (version V)(goalie))``, ``(reconnect TEAM
UNUM)``) are read by :mod:`domains.soccer.protocol.connect`; online-coach and
trainer commands by :mod:`domains.soccer.protocol.coach_commands`.

Results are small frozen dataclasses; the same text always gives the same
(cached) objects.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

ILLEGAL_COMMAND_FORM = "(error illegal_command_form)"
UNKNOWN_COMMAND = "(error unknown_command)"


class CommandError(ValueError):
    """A command the server rejects; ``reply`` is its exact answer, ``parsed`` the commands
    of the same message that come before the error (the server has executed those)."""

    def __init__(self, reply: str, parsed: tuple = (), detail: str = "") -> None:
        super().__init__(f"{reply}{': ' + detail if detail else ''}")
        self.reply = reply
        self.parsed = parsed


# --- player commands ------------------------------------------------------------------------


@dataclass(frozen=True, slots=True)
class Dash:
    power: float
    dir: float = 0.0


@dataclass(frozen=True, slots=True)
class DashLegs:
    """v19 bipedal ``(dash (l P D) (r P D))``; a leg not given is ``None``."""

    left: tuple[float, float] | None
    right: tuple[float, float] | None


@dataclass(frozen=True, slots=True)
class Turn:
    moment: float


@dataclass(frozen=True, slots=True)
class TurnNeck:
    moment: float


@dataclass(frozen=True, slots=True)
class Kick:
    power: float
    dir: float


@dataclass(frozen=True, slots=True)
class LongKick:
    power: float
    dir: float


@dataclass(frozen=True, slots=True)
class Catch:
    dir: float


@dataclass(frozen=True, slots=True)
class Tackle:
    """``foul`` is ``None`` when no ``on``/``off``/``true``/``false`` was given."""

    power: float
    foul: bool | None = None


@dataclass(frozen=True, slots=True)
class Move:
    x: float
    y: float


@dataclass(frozen=True, slots=True)
class Say:
    message: str


@dataclass(frozen=True, slots=True)
class ChangeView:
    width: str  # narrow | normal | wide
    quality: str | None = None  # low | high


@dataclass(frozen=True, slots=True)
class ChangeFocus:
    dist: float
    dir: float


@dataclass(frozen=True, slots=True)
class PointTo:
    """``(pointto DIST DIR)``; ``(pointto off)`` is ``PointTo(None, None)``."""

    dist: float | None
    dir: float | None

    @property
    def on(self) -> bool:
        return self.dist is not None


@dataclass(frozen=True, slots=True)
class AttentionTo:
    """``team`` is ``our``/``opp``/``l``/``r`` or a team name; ``(attentionto off)`` has ``team=None``."""

    team: str | None
    unum: int = 0


@dataclass(frozen=True, slots=True)
class Ear:
    """``team``: ``our``/``opp``/``l``/``r``/a name or ``None``; ``mode``: partial/complete/``None``."""

    on: bool
    team: str | None = None
    mode: str | None = None


@dataclass(frozen=True, slots=True)
class Clang:
    min_ver: int
    max_ver: int


@dataclass(frozen=True, slots=True)
class Compression:
    level: int


@dataclass(frozen=True, slots=True)
class SenseBody:
    pass


@dataclass(frozen=True, slots=True)
class Score:
    pass


@dataclass(frozen=True, slots=True)
class SynchSee:
    pass


@dataclass(frozen=True, slots=True)
class GaussianSee:
    pass


@dataclass(frozen=True, slots=True)
class Done:
    pass


@dataclass(frozen=True, slots=True)
class Bye:
    pass


PlayerCommand = (
    Dash | DashLegs | Turn | TurnNeck | Kick | LongKick | Catch | Tackle | Move | Say | ChangeView
    | ChangeFocus | PointTo | AttentionTo | Ear | Clang | Compression | SenseBody | Score | SynchSee
    | GaussianSee | Done | Bye
)

#: body commands: at most one per cycle (they share the server's ``M_command_done``)
BODY_COMMANDS = (Dash, Turn, Kick, Catch, Move, Tackle)

# --- the lexer (player_command_tok.lpp) -----------------------------------------------------------

_SAY_CHARS = r"0-9A-Za-z().+\-*/?<>_ "
_UNQ_SAY = re.compile(rf"\(say [{_SAY_CHARS}]+\)")
_QUOTED = re.compile(rf'"[{_SAY_CHARS}]+"')
_WS = re.compile(r"[ \t\n]+")
_WORD = re.compile(r"[-_a-zA-Z0-9]+")
_NUM = re.compile(r"[+-]?(?:[0-9]*\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?")
_KEYWORDS = frozenset(
    "dash turn turn_neck change_focus kick long_kick catch say sense_body score move change_view "
    "compression bye done pointto attentionto tackle clang ear synch_see gaussian_see narrow normal "
    "wide low high on off our opp left right l r partial complete p c ver true false".split()
)
_STR_MAX = 8192

# token kinds
_LP, _RP, _INT, _REAL, _STR, _KW, _UNQ, _ERR = range(8)


def _lex(text: str) -> list[tuple[int, object]]:
    tokens: list[tuple[int, object]] = []
    pos, n = 0, len(text)
    while pos < n:
        c = text[pos]
        if c in " \t\n":
            pos = _WS.match(text, pos).end()
            continue
        if c == "(":
            m = _UNQ_SAY.match(text, pos) if text.startswith("(say ", pos) else None
            if m is not None:
                if m.end() - pos - 5 > _STR_MAX:
                    tokens.append((_ERR, None))
                    return tokens
                tokens.append((_UNQ, text[pos + 5 : m.end() - 1]))
                pos = m.end()
            else:
                tokens.append((_LP, None))
                pos += 1
            continue
        if c == ")":
            tokens.append((_RP, None))
            pos += 1
            continue
        if c == '"':
            m = _QUOTED.match(text, pos)
            if m is None:
                tokens.append((_ERR, None))
                return tokens
            tokens.append((_STR, m.group()))
            pos = m.end()
            continue
        num = _NUM.match(text, pos)
        word = _WORD.match(text, pos)
        wlen = word.end() - pos if word else 0
        if num is not None and num.end() - pos >= wlen:
            s = num.group()
            if "." in s or "e" in s or "E" in s:
                tokens.append((_REAL, float(s)))
            else:
                tokens.append((_INT, int(s)))
            pos = num.end()
            continue
        if word is not None:
            s = word.group()
            if len(s) > _STR_MAX:
                tokens.append((_ERR, None))
                return tokens
            tokens.append((_KW, s) if s in _KEYWORDS else (_STR, s))
            pos = word.end()
            continue
        tokens.append((_ERR, None))
        return tokens
    return tokens


# --- the grammar (player_command_parser.ypp) -----------------------------------------------------------


class _Fail(Exception):
    pass


class _Parser:
    __slots__ = ("tokens", "i")

    def __init__(self, tokens: list[tuple[int, object]]) -> None:
        self.tokens = tokens
        self.i = 0

    def peek(self) -> tuple[int, object]:
        return self.tokens[self.i] if self.i < len(self.tokens) else (_ERR, None)

    def take(self) -> tuple[int, object]:
        tok = self.peek()
        self.i += 1
        return tok

    def expect(self, kind: int, value: object = None) -> object:
        k, v = self.take()
        if k != kind or (value is not None and v != value):
            raise _Fail
        return v

    def number(self) -> float:
        k, v = self.take()
        if k == _INT or k == _REAL:
            return float(v)
        raise _Fail

    def is_number(self) -> bool:
        return self.peek()[0] in (_INT, _REAL)

    def kw(self, *words: str) -> str:
        k, v = self.take()
        if k != _KW or v not in words:
            raise _Fail
        return v  # type: ignore[return-value]

    def peek_kw(self, *words: str) -> bool:
        k, v = self.peek()
        return k == _KW and v in words

    def end(self) -> None:
        self.expect(_RP)

    def command(self) -> PlayerCommand:
        k, v = self.take()
        if k == _UNQ:
            return Say(v)  # type: ignore[arg-type]
        if k != _LP:
            raise _Fail
        k, name = self.take()
        if k != _KW:
            raise _Fail
        handler = _HANDLERS.get(name)  # type: ignore[arg-type]
        if handler is None:
            raise _Fail
        return handler(self)

    # one method per command; each consumes through the closing parenthesis
    def dash(self) -> PlayerCommand:
        if self.is_number():
            power = self.number()
            if self.is_number():
                d = self.number()
                self.end()
                return Dash(power, d)
            self.end()
            return Dash(power)
        legs: dict[str, tuple[float, float]] = {}
        while self.peek()[0] == _LP and len(legs) < 2:
            self.take()
            side = self.kw("l", "left", "r", "right")[0]
            if side in legs:
                raise _Fail
            legs[side] = (self.number(), self.number())
            self.end()
        if not legs:
            raise _Fail
        self.end()
        return DashLegs(legs.get("l"), legs.get("r"))

    def one(self, cls: type) -> PlayerCommand:
        x = self.number()
        self.end()
        return cls(x)

    def two(self, cls: type) -> PlayerCommand:
        x, y = self.number(), self.number()
        self.end()
        return cls(x, y)

    def bare(self, cls: type) -> PlayerCommand:
        self.end()
        return cls()

    def say(self) -> PlayerCommand:
        text = self.expect(_STR)
        self.end()
        return Say(_strip_quotes(text))  # type: ignore[arg-type]

    def change_view(self) -> PlayerCommand:
        width = self.kw("narrow", "normal", "wide")
        quality = self.kw("low", "high") if self.peek()[0] == _KW else None
        self.end()
        return ChangeView(width, quality)

    def compression(self) -> PlayerCommand:
        level = self.expect(_INT)
        self.end()
        return Compression(level)  # type: ignore[arg-type]

    def pointto(self) -> PlayerCommand:
        if self.peek_kw("off"):
            self.take()
            self.end()
            return PointTo(None, None)
        return self.two(PointTo)

    def attentionto(self) -> PlayerCommand:
        k, v = self.take()
        if k == _KW and v == "off":
            self.end()
            return AttentionTo(None)
        if k == _KW and v in _TEAM_SIDES:
            team = _TEAM_SIDES[v]  # type: ignore[index]
        elif k == _STR:
            team = v
        else:
            raise _Fail
        unum = self.expect(_INT)
        self.end()
        return AttentionTo(team, unum)  # type: ignore[arg-type]

    def tackle(self) -> PlayerCommand:
        power = self.number()
        foul = None
        if self.peek()[0] == _KW:
            foul = self.kw("on", "off", "true", "false") in ("on", "true")
        self.end()
        return Tackle(power, foul)

    def clang(self) -> PlayerCommand:
        self.expect(_LP)
        self.kw("ver")
        lo, hi = self.expect(_INT), self.expect(_INT)
        self.end()
        self.end()
        return Clang(lo, hi)  # type: ignore[arg-type]

    def ear(self) -> PlayerCommand:
        self.expect(_LP)
        on = self.kw("on", "off") == "on"
        team = mode = None
        k, v = self.peek()
        if (k == _KW and v in _TEAM_SIDES) or k == _STR:
            self.take()
            team = _TEAM_SIDES.get(v, v) if k == _KW else v  # type: ignore[call-overload]
        if self.peek_kw(*_EAR_MODES):
            mode = _EAR_MODES[self.take()[1]]  # type: ignore[index]
        self.end()
        self.end()
        return Ear(on, team, mode)  # type: ignore[arg-type]


_TEAM_SIDES = {"our": "our", "opp": "opp", "l": "l", "left": "l", "r": "r", "right": "r"}
_EAR_MODES = {"partial": "partial", "p": "partial", "complete": "complete", "c": "complete"}

_HANDLERS = {
    "dash": _Parser.dash,
    "turn": lambda p: p.one(Turn),
    "turn_neck": lambda p: p.one(TurnNeck),
    "catch": lambda p: p.one(Catch),
    "kick": lambda p: p.two(Kick),
    "long_kick": lambda p: p.two(LongKick),
    "move": lambda p: p.two(Move),
    "change_focus": lambda p: p.two(ChangeFocus),
    "say": _Parser.say,
    "sense_body": lambda p: p.bare(SenseBody),
    "score": lambda p: p.bare(Score),
    "bye": lambda p: p.bare(Bye),
    "done": lambda p: p.bare(Done),
    "synch_see": lambda p: p.bare(SynchSee),
    "gaussian_see": lambda p: p.bare(GaussianSee),
    "change_view": _Parser.change_view,
    "compression": _Parser.compression,
    "pointto": _Parser.pointto,
    "attentionto": _Parser.attentionto,
    "tackle": _Parser.tackle,
    "clang": _Parser.clang,
    "ear": _Parser.ear,
}


def _strip_quotes(text: str) -> str:
    """``rcss::stripQuotes``: drop one leading and one trailing double quote."""
    if text.startswith('"'):
        text = text[1:]
    if text.endswith('"'):
        text = text[:-1]
    return text


# The common shapes "(dash 100)", "(kick 100 -30)" skip the general parser.
_FAST = re.compile(
    r"\((dash|turn|turn_neck|kick|catch|move|change_focus|long_kick) "
    r"([+-]?(?:[0-9]*\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?)"
    r"(?: ([+-]?(?:[0-9]*\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?))?\)"
)
_FAST_ONE = {"dash": Dash, "turn": Turn, "turn_neck": TurnNeck, "catch": Catch}
_FAST_TWO = {"dash": Dash, "kick": Kick, "move": Move, "change_focus": ChangeFocus,
             "long_kick": LongKick}

_CACHE: dict[str, tuple[PlayerCommand, ...]] = {}
_CACHE_MAX = 8192


def parse_player(text: str) -> tuple[PlayerCommand, ...]:
    """All commands of one player message, in order.

    Raises :class:`CommandError` with ``(error illegal_command_form)`` when the
    message does not parse; its ``parsed`` holds the complete commands before the
    error, which the server executes anyway.
    """
    cached = _CACHE.get(text)
    if cached is not None:
        return cached
    m = _FAST.fullmatch(text)
    result: tuple[PlayerCommand, ...] | None = None
    if m is not None:
        name, a, b = m.groups()
        cls = _FAST_ONE.get(name) if b is None else _FAST_TWO.get(name)
        if cls is not None:
            result = (cls(float(a)) if b is None else cls(float(a), float(b)),)
    if result is None:
        result = _parse_general(text)
    if len(_CACHE) >= _CACHE_MAX:
        _CACHE.clear()
    _CACHE[text] = result
    return result


def _parse_general(text: str) -> tuple[PlayerCommand, ...]:
    parser = _Parser(_lex(text))
    out: list[PlayerCommand] = []
    try:
        out.append(parser.command())
        while parser.i < len(parser.tokens):
            out.append(parser.command())
    except _Fail:
        raise CommandError(ILLEGAL_COMMAND_FORM, tuple(out), repr(text)) from None
    return tuple(out)
