"""``statues``: players that walk to their kick-off spot once and never move again.

A baseline for tests and benchmarks: the cheapest team that is on the pitch.
"""

from __future__ import annotations

from typing import Any

from domains.soccer.protocol.parse import parse
from domains.soccer.teams.formation import kick_off_position
from mpades.agent import Agent, AgentSetup, ThinkContext


class Statue(Agent):
    """Moves to its 4-4-2 kick-off spot when it learns its unum (``init``), then does nothing."""

    def __init__(self, **params: Any) -> None:
        self.placed = False

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        if self.placed:
            return
        for msg in sensation or ():
            m = parse(msg) if isinstance(msg, str) else msg
            if m["type"] == "init":
                x, y = kick_off_position(m["unum"])
                ctx.act(f"(move {x:g} {y:g})")
                self.placed = True


def team(side: str, name: str, protocol: str = "data", **_: Any) -> list[dict[str, Any]]:
    """Eleven statues (unum 1 the goalie) for ``side`` named ``name``."""
    return [
        {"name": f"{side}{unum}", "type": "domains.soccer.teams.statues:Statue",
         "role": "goalie" if unum == 1 else "player",
         "params": {"team": name, "protocol": protocol}}
        for unum in range(1, 12)
    ]
