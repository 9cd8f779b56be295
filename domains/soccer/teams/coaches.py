"""Trivial online coaches for tests and demos (real coaches live in ``coach/``).

``SayerCoach`` turns on its eye, then says the CLang messages of its
``messages`` parameter (default: a short session of definitions and rules)
one per cycle while the channel takes them, and a freeform greeting when it
may.  It shows the coach channel's limits at work: refusals come back as
``(error ...)`` replies, accepted messages as ``(ok say)``.
"""

from __future__ import annotations

from typing import Any

from mpades.agent import Agent, AgentSetup, ThinkContext

DEFAULT_MESSAGES = (
    '(define (definer "OppBox" (rec (pt 36 -20.16) (pt 52.5 20.16))))',
    "(define (definerule finish direc ((bpos \"OppBox\") (do our {9 10 11} (shoot)))))",
    "(rule (on finish))",
)


class SayerCoach(Agent):
    """Eye on, then one message per cycle from ``messages`` until all were accepted."""

    def __init__(self, messages: list[str] | None = None, **params: Any) -> None:
        self.queue = list(messages if messages is not None else DEFAULT_MESSAGES)
        self.eye_sent = False
        self.accepted = 0
        self.refused: list[str] = []

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        for msg in sensation or []:
            text = msg if isinstance(msg, str) else msg.get("text", "")
            if isinstance(msg, dict) and msg.get("type") == "ok" and msg.get("what") == "say":
                text = "(ok say)"
            if text.startswith("(ok say"):
                self.accepted += 1
                self.queue.pop(0)
            elif text.startswith("(error") and self.queue:
                self.refused.append(text)
        if not self.eye_sent:
            ctx.act("(eye on)")
            self.eye_sent = True
        if self.queue:
            ctx.act(f"(say {self.queue[0]})")
