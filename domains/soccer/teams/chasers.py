"""``chasers``: every player runs to the ball and kicks it toward the opponent's goal.

The simplest team that plays: it reads only its sensations (``see`` and the
referee's ``hear``), never the world's state.  Each cycle a chaser

* before kick-off and after a goal, walks to its 4-4-2 kick-off spot;
* with the ball within kicking distance, kicks it at full power toward the
  opponent's goal if it sees the goal, else straight ahead;
* with the ball in view, turns toward it if it is more than 10 degrees off,
  else dashes (gently when tired);
* without the ball in view, turns 60 degrees to look for it.

Used by the tests and the benchmark (``mpades bench soccer``); a baseline, not
a team worth coaching.
"""

from __future__ import annotations

from typing import Any

from domains.soccer.protocol.parse import parse
from domains.soccer.teams.formation import kick_off_position
from mpades.agent import Agent, AgentSetup, ThinkContext

KICKABLE = 1.0  # a little under player_size + ball_size + kickable_margin of every type
PLACE_MODES = frozenset({"before_kick_off", "goal_l", "goal_r", "half_time"})


class Chaser(Agent):
    """Runs to the ball, kicks it toward the opponent's goal (see the module docstring)."""

    def __init__(self, **params: Any) -> None:
        self.side = "l"
        self.unum = 1
        self.mode = "before_kick_off"
        self.placed = False
        self.stamina = 8000.0

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        ball = goal = None
        for msg in sensation or ():
            m = parse(msg) if isinstance(msg, str) else msg
            kind = m["type"]
            if kind == "see":
                ball, goal = self._look(m["objects"])
            elif kind == "sense_body":
                self.stamina = m["stamina"]
            elif kind == "hear" and m["sender"] == "referee":
                mode = m["message"]
                if mode.startswith("goal_"):
                    mode = mode[:6]  # goal_l_1 -> goal_l
                if mode != self.mode:
                    self.mode = mode
                    self.placed = False
            elif kind == "init":
                self.side, self.unum = m["side"], m["unum"]
        if self.mode in PLACE_MODES:
            if not self.placed:
                x, y = kick_off_position(self.unum)
                ctx.act(f"(move {x:g} {y:g})")
                self.placed = True
            return
        if ball is None:
            if sensation and any(_is(m, "see") for m in sensation):
                ctx.act("(turn 60)")
            return
        dist, direction = ball
        if dist < KICKABLE:
            ctx.act(f"(kick 100 {goal if goal is not None else 0})")
        elif abs(direction) > 10:
            ctx.act(f"(turn {direction})")
        else:
            ctx.act("(dash 100)" if self.stamina > 2500 else "(dash 30)")

    def _look(self, objects: list[dict[str, Any]]) -> tuple[tuple[float, int] | None, int | None]:
        target = "g r" if self.side == "l" else "g l"
        ball = goal = None
        for o in objects:
            name = o["name"]
            if name == "b":
                ball = (o["dist"], o["dir"])
            elif name == target:
                goal = o["dir"]
        return ball, goal


def _is(msg: Any, kind: str) -> bool:
    return msg.startswith(f"({kind} ") if isinstance(msg, str) else msg.get("type") == kind


def team(side: str, name: str, protocol: str = "data", **_: Any) -> list[dict[str, Any]]:
    """Eleven chasers (unum 1 connects as the goalie) for ``side`` named ``name``."""
    return [
        {"name": f"{side}{unum}", "type": "domains.soccer.teams.chasers:Chaser",
         "role": "goalie" if unum == 1 else "player",
         "params": {"team": name, "protocol": protocol}}
        for unum in range(1, 12)
    ]
