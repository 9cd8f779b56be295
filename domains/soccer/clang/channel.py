"""The coach channel: the soccer server's limits on what an online coach may say.

:class:`CoachChannel` is a pure component -- no clock, no I/O, the same
answers for the same calls -- that the soccer world drives once per cycle:

* :meth:`CoachChannel.submit` for each message the coach sends during cycle
  *t*: the answer is :class:`Accepted` (with the cycle it is due to be
  heard, if the play mode stays as it is) or :class:`Refused` (with the
  server's reason);
* :meth:`CoachChannel.step` at the end of cycle *t*: the messages players
  hear at *t*.

The rules, all numbers in :class:`ChannelLimits`, follow rcssserver's
``OnlineCoach::parse_command`` and ``check_message_queue``:

* outside ``play_on`` every message is accepted (subject to the length
  limits) and not counted; in ``play_on`` each type (define, rule, delete,
  info, advice, meta) may be said ``per_window`` times per window of
  ``window`` cycles.  Windows are fixed blocks: the server refills its
  counters at the start of each step whose time is a multiple of 300 after
  the first, which it does *after* handling the messages stamped with that
  time, so the windows are cycles 1-300, 301-600, ... (``window_start`` = 1);
* accepted messages wait in one first-in first-out queue.  At the end of each
  cycle the queue releases up to ``per_cycle`` messages from its head, each
  only if the play mode is not ``play_on`` or ``delay`` cycles have passed
  since it was sent -- so outside ``play_on`` a message is heard the cycle it
  is sent, in ``play_on`` 50 cycles later, and a message sent in play_on is
  heard at once if play stops before then;
* freeform messages are allowed outside ``play_on`` and, in ``play_on``,
  when more than ``freeform_wait`` cycles of continuous play have passed and
  the time since play resumed, modulo ``freeform_wait``, is below
  ``freeform_send`` (the server's ``canSendFreeform``: cycles 601-619,
  1200-1219, 1800-1819, ... after play_on starts); at most
  ``freeform_per_game`` of them, each at most ``freeform_max_length``
  characters between the quotes;
* a message longer than ``max_length`` characters is refused, and names
  longer than ``max_name_length`` are refused as the server's parser refuses
  them (see :func:`long_names`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from domains.soccer.clang import ast
from domains.soccer.clang.parser import ClangSyntaxError, parse
from domains.soccer.clang.printer import to_clang

COUNTED_TYPES = ("define", "rule", "delete", "info", "advice", "meta")


class ChannelLimits(BaseModel):
    """The coach channel's limits; defaults are the reference server's."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    window: int = Field(default=300, ge=1, description="cycles per bandwidth window")
    window_start: int = Field(default=1, description="first cycle of the first window")
    per_window: dict[str, int] = Field(
        default_factory=lambda: dict.fromkeys(COUNTED_TYPES, 1),
        description="messages of each type per window in play_on (negative: unlimited)",
    )
    delay: int = Field(default=50, ge=0, description="cycles from sending to hearing in play_on")
    per_cycle: int | None = Field(
        default=1, ge=1, description="messages released per cycle (None: all that are due)"
    )
    max_length: int = Field(default=8154, ge=1, description="longest message, in characters")
    max_name_length: int | None = Field(
        default=8, ge=1, description="longest name the server's parser takes (None: any)"
    )
    freeform_enabled: bool = True
    freeform_max_length: int = Field(default=128, ge=1)
    freeform_per_game: int | None = Field(default=128, description="None or negative: unlimited")
    freeform_wait: int = Field(default=600, ge=1)
    freeform_send: int = Field(default=20, ge=0)


#: server parameter -> ChannelLimits field (the per-type window counts are ``clang_*_win``)
_PARAM_FIELDS = {"clang_win_size": "window", "clang_mess_delay": "delay",
                 "clang_mess_per_cycle": "per_cycle", "freeform_wait_period": "freeform_wait",
                 "freeform_send_period": "freeform_send", "say_coach_cnt_max": "freeform_per_game",
                 "say_coach_msg_size": "freeform_max_length"}
_WINDOW_PARAMS = {"define": "clang_define_win", "rule": "clang_rule_win",
                  "delete": "clang_del_win", "info": "clang_info_win",
                  "advice": "clang_advice_win", "meta": "clang_meta_win"}


def limits_from_params(params: Mapping[str, Any]) -> ChannelLimits:
    """The channel's limits from server parameters by their names -- the server's own
    ``ServerParams``, a coach's ``(server_param ...)``, an rcg header; missing ones keep
    the defaults."""
    values: dict[str, Any] = {f: params[name] for name, f in _PARAM_FIELDS.items()
                              if name in params}
    per_window = {kind: params[name] for kind, name in _WINDOW_PARAMS.items() if name in params}
    if per_window:
        values["per_window"] = {**ChannelLimits().per_window, **per_window}
    return ChannelLimits(**values)

@dataclass(frozen=True, slots=True)
class Accepted:
    """The message was taken; it is due to be heard at ``delivery``.

    ``delivery`` assumes the play mode stays as it was when it was sent; if
    play stops sooner, it is heard sooner.  ``counted`` tells whether it used
    up its type's allowance for the window.
    """

    cycle: int
    delivery: int
    message_type: str
    counted: bool
    accepted = True


@dataclass(frozen=True, slots=True)
class Refused:
    """The message was not taken; ``reason`` is the server's error word."""

    cycle: int
    reason: str
    detail: str
    accepted = False


@dataclass(frozen=True, slots=True)
class Delivery:
    """A message heard by the players at ``cycle``, sent at ``sent``."""

    cycle: int
    sent: int
    message: ast.Message
    text: str


@dataclass(slots=True)
class _Queued:
    sent: int
    message: ast.Message
    text: str


def _named_lengths(node: Any, quoted: bool = False) -> Iterator[tuple[str, int]]:
    """Every name in ``node`` with the length the server's parser checks."""
    if isinstance(node, ast.CondNamed):
        yield node.name, len(node.name) + 2  # the server keeps the quotes here
        return
    if isinstance(node, ast.CondUnum):
        yield node.var.name, len(node.var.name) + (2 if node.var.quoted else 0)
        yield from _named_lengths(node.players)
        return
    if isinstance(node, ast.PtPlayer):
        if isinstance(node.unum, ast.UnumVar):
            yield node.unum.name, len(node.unum.name) + (2 if node.unum.quoted else 0)
        return
    if isinstance(node, ast.UnumVar):
        yield node.name, len(node.name)
        return
    if isinstance(node, ast.IdList):
        for name in node.names:
            yield name, len(name)
        return
    if isinstance(node, ast.FreeformMsg):
        return
    name = getattr(node, "name", None)
    if isinstance(name, str):
        yield name, len(name)
    for field in getattr(node, "__slots__", ()):
        value = getattr(node, field)
        for child in value if isinstance(value, tuple) else (value,):
            if hasattr(child, "__slots__"):
                yield from _named_lengths(child)


def long_names(message: ast.Message, limit: int) -> list[str]:
    """The names in ``message`` the server's parser refuses as longer than ``limit``.

    The server allows 8 characters per name, rule identifier and variable,
    and -- a quirk kept here so that what is accepted here is accepted there --
    counts the quotes of a named condition, of a quoted ``unum`` variable and
    of a quoted player variable in ``(pt our "X")``.
    """
    return [name for name, length in _named_lengths(message) if length > limit]


class CoachChannel:
    """The limits of one online coach's channel to its players."""

    def __init__(self, limits: ChannelLimits | None = None) -> None:
        self.limits = limits or ChannelLimits()
        self._queue: deque[_Queued] = deque()
        self._counts: dict[tuple[str, int], int] = {}
        self._freeform_said = 0
        self._cycle: int | None = None
        self._mode: str | None = None
        self._play_on_start: int | None = None
        self._stepped: int | None = None

    # ------------------------------------------------------------- queries
    @property
    def pending(self) -> tuple[ast.Message, ...]:
        """Messages accepted but not yet heard, oldest first."""
        return tuple(q.message for q in self._queue)

    @property
    def freeform_said(self) -> int:
        """Freeform messages accepted so far this game."""
        return self._freeform_said

    def window_index(self, cycle: int) -> int:
        """Which bandwidth window ``cycle`` falls in."""
        return (cycle - self.limits.window_start) // self.limits.window

    def remaining(self, message_type: str, cycle: int) -> int | None:
        """How many more ``message_type`` messages fit in ``cycle``'s window (None: no limit)."""
        allowed = self.limits.per_window.get(message_type, -1)
        if allowed < 0:
            return None
        return max(0, allowed - self._counts.get((message_type, self.window_index(cycle)), 0))

    def freeform_allowed(self, cycle: int, play_mode: str) -> bool:
        """Whether a freeform message may be said at ``cycle`` (the server's canSendFreeform)."""
        if play_mode != "play_on":
            return True
        playing = self._mode == "play_on" and self._play_on_start is not None
        played = cycle - self._play_on_start if playing else 0  # type: ignore[operator]
        wait = self.limits.freeform_wait
        return played > wait and played % wait < self.limits.freeform_send

    # ------------------------------------------------------------- driving
    def _observe(self, cycle: int, play_mode: str) -> None:
        if self._cycle is not None and cycle < self._cycle:
            raise ValueError(f"cycle {cycle} is before cycle {self._cycle}; time only goes forward")
        if play_mode == "play_on" and self._mode != "play_on":
            self._play_on_start = cycle
        self._cycle, self._mode = cycle, play_mode

    def submit(self, cycle: int, play_mode: str, message: str | ast.Command) -> Accepted | Refused:
        """Offer one coach message sent during ``cycle`` in ``play_mode`` (CLang names).

        ``message`` is CLang text (with or without ``(say ...)``) or a parsed
        command.  Text is measured as given; a parsed message by its
        canonical text.
        """
        if isinstance(message, str):
            text = message
            try:
                command = parse(message)
            except ClangSyntaxError as exc:
                self._observe(cycle, play_mode)
                return Refused(cycle, "could_not_parse_say", str(exc))
        else:
            command, text = message, to_clang(message)
        self._observe(cycle, play_mode)
        limits = self.limits
        if isinstance(command, ast.Hear):
            return Refused(cycle, "not_sendable", "a coach says messages; (hear ...) is what players get")
        msg = command.message if isinstance(command, ast.Say) else command
        kind = ast.message_type(msg)
        if kind == "unsupported":
            return Refused(cycle, "not_sendable", "(unsupported_clang) is sent by the server only")
        if len(text) > limits.max_length:
            return Refused(cycle, "message_too_long",
                           f"{len(text)} characters; at most {limits.max_length}")
        if limits.max_name_length is not None:
            long = long_names(msg, limits.max_name_length)
            if long:
                return Refused(cycle, "could_not_parse_say",
                               f"names longer than {limits.max_name_length} characters: "
                               + ", ".join(long))
        counted = False
        if kind == "freeform":
            assert isinstance(msg, ast.FreeformMsg)
            if not limits.freeform_enabled:
                return Refused(cycle, "freeform_disabled", "freeform messages are switched off")
            if len(msg.text) > limits.freeform_max_length:
                return Refused(cycle, "could_not_parse_say",
                               f"freeform text of {len(msg.text)} characters; "
                               f"at most {limits.freeform_max_length}")
            if not self.freeform_allowed(cycle, play_mode):
                return Refused(cycle, "cannot_say_freeform_while_playon",
                               "freeform is allowed in play_on only in its periods")
            cap = limits.freeform_per_game
            if cap is not None and 0 <= cap <= self._freeform_said:
                return Refused(cycle, "said_too_many_freeform_messages",
                               f"{cap} freeform messages per game")
            self._freeform_said += 1
        elif play_mode == "play_on":
            left = self.remaining(kind, cycle)
            if left is not None:
                if left == 0:
                    return Refused(cycle, f"said_too_many_{kind}_messages",
                                   f"{limits.per_window.get(kind)} per {limits.window}-cycle window")
                key = (kind, self.window_index(cycle))
                self._counts[key] = self._counts.get(key, 0) + 1
                counted = True
        self._queue.append(_Queued(cycle, msg, to_clang(msg)))
        return Accepted(cycle, self._predict(cycle, play_mode), kind, counted)

    def _due(self, item: _Queued, cycle: int, play_mode: str) -> bool:
        return play_mode != "play_on" or cycle - item.sent >= self.limits.delay

    def _predict(self, cycle: int, play_mode: str) -> int:
        """When the last queued message is heard if ``play_mode`` lasts."""
        per_cycle = self.limits.per_cycle
        at = cycle if self._stepped is None or self._stepped < cycle else cycle + 1
        used = 0
        for item in self._queue:
            earliest = at if play_mode != "play_on" else max(at, item.sent + self.limits.delay)
            if earliest > at:
                at, used = earliest, 0
            if per_cycle is not None and used >= per_cycle:
                at, used = at + 1, 0
            used += 1
        return at

    def step(self, cycle: int, play_mode: str) -> list[Delivery]:
        """End of a simulation step at game time ``cycle``: release what players hear now.

        The same ``cycle`` may be stepped again while the game clock stands
        (before kick-off and in stoppages the server keeps stepping and
        delivering, one message per step); going back in time is an error.
        """
        if self._stepped is not None and cycle < self._stepped:
            raise ValueError(f"cycle {cycle} is before the last step's cycle {self._stepped}")
        self._observe(cycle, play_mode)
        self._stepped = cycle
        out: list[Delivery] = []
        while self._queue and (self.limits.per_cycle is None or len(out) < self.limits.per_cycle):
            head = self._queue[0]
            if not self._due(head, cycle, play_mode):
                break
            self._queue.popleft()
            out.append(Delivery(cycle, head.sent, head.message, head.text))
        return out
