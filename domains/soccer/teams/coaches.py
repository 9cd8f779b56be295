"""Trivial online coaches for tests and demos (real coaches live in ``coach/``).

``ScriptCoach`` turns on its eye, then says the CLang messages of its
``script`` -- ``[cycle, message]`` pairs -- each from its game cycle on, in
order, one per cycle: a message the channel refuses (``(error ...)``, e.g.
the one-``rule``-message-per-300-cycles window in play_on) is offered again
each cycle until it is taken (``(ok say)``).  The script is checked before the
game: a message that is not CLang is a config error naming it.

``SayerCoach`` is a script whose messages are all due at once (default: a
short session of definitions and rules).  Both show the coach channel's
limits at work.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from mpades.agent import Agent, AgentSetup, ThinkContext

DEFAULT_MESSAGES = (
    '(define (definer "OppBox" (rec (pt 36 -20.16) (pt 52.5 20.16))))',
    "(define (definerule finish direc ((bpos \"OppBox\") (do our {9 10 11} (shoot)))))",
    "(rule (on finish))",
)

_TIME = re.compile(r"\((?:see_global|look) (\d+)")


class ScriptError(ValueError):
    """A script file that cannot be read; the message names the file and line."""


def script_problem(script: list[tuple[int, str]]) -> tuple[int, str] | None:
    """(index, reason) of the first entry of ``script`` that is not CLang or goes back in
    time; None if every entry is good."""
    from domains.soccer.clang.parser import ClangSyntaxError, parse

    last = 0
    for k, (cycle, message) in enumerate(script):
        if cycle < last:
            return k, f"cycle {cycle} is before the previous entry's {last}"
        last = cycle
        try:
            parse(message)
        except ClangSyntaxError as exc:
            return k, f"{message[:40]!r}: {str(exc).splitlines()[0]}"
    return None


def read_script(path: Path) -> list[tuple[int, str]]:
    """The ``[cycle, message]`` pairs of a script file: one ``CYCLE MESSAGE`` a line (blank
    lines and ``#`` comments skipped), each message CLang, cycles never going back."""
    try:
        lines = path.read_text().splitlines()
    except OSError as exc:
        raise ScriptError(f"{path}: {exc.strerror}") from None
    script: list[tuple[int, str]] = []
    numbers: list[int] = []
    for n, line in enumerate(lines, 1):
        text = line.strip()
        if not text or text.startswith("#"):
            continue
        cycle, _, message = text.partition(" ")
        if not cycle.isdigit() or not message.strip():
            raise ScriptError(f"{path}:{n}: expected 'CYCLE MESSAGE', got {text[:40]!r}")
        script.append((int(cycle), message.strip()))
        numbers.append(n)
    problem = script_problem(script)
    if problem is not None:
        raise ScriptError(f"{path}:{numbers[problem[0]]}: {problem[1]}")
    return script


class ScriptParams(BaseModel):
    """``script``: ``[cycle, message]`` pairs; ``team``/``protocol`` as for every coach."""

    model_config = ConfigDict(extra="forbid")

    team: str = "left"
    protocol: str = "text"
    version: int = 19
    script: list[tuple[int, str]] = Field(default_factory=list)

    @field_validator("script")
    @classmethod
    def _clang(cls, script: list[tuple[int, str]]) -> list[tuple[int, str]]:
        problem = script_problem(script)
        if problem is not None:
            raise ValueError(f"entry {problem[0]}: {problem[1]}")
        return script


class ScriptCoach(Agent):
    """Eye on, then each ``script`` message from its cycle on (see the module docstring)."""

    Params = ScriptParams

    def __init__(self, script: list[tuple[int, str]] | None = None, **params: Any) -> None:
        self.queue = [(int(c), str(m)) for c, m in (script or [])]
        self.time = 0
        self.eye_sent = False
        self.accepted: list[tuple[int, str]] = []  #: (cycle said, message)
        self.refused: list[str] = []
        self._offered: tuple[int, str] | None = None
        self._changed = False

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        for msg in sensation or []:
            if isinstance(msg, dict):
                kind = msg.get("type")
                if kind in ("see_global", "look"):
                    self.time = int(msg["time"])
                text = "(ok say)" if kind == "ok" and msg.get("what") == "say" else ""
                if kind == "error":
                    text = f"(error {msg.get('message', '')})"
            else:
                text = msg
                m = _TIME.match(text)
                if m:
                    self.time = int(m.group(1))
            if text.startswith("(ok say") and self._offered is not None:
                self.accepted.append((self.time, self._offered[1]))
                self._changed = True
                self.queue.remove(self._offered)
                self._offered = None
            elif text.startswith("(error") and self._offered is not None:
                self.refused.append(text)
                self._offered = None
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
        if self.queue and self.queue[0][0] <= self.time and self._offered is None:
            self._offered = self.queue[0]
            ctx.act(f"(say {self._offered[1]})")
        if self._changed:
            ctx.metric("said", [[c, m] for c, m in self.accepted])
            self._changed = False


class SayerCoach(ScriptCoach):
    """A script whose ``messages`` are all due at once."""

    Params = None

    def __init__(self, messages: list[str] | None = None, **params: Any) -> None:
        super().__init__([(0, m) for m in (messages if messages is not None else DEFAULT_MESSAGES)])
