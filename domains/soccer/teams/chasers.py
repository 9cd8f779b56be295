"""``chasers``: every player runs to the ball and kicks it toward the opponent's goal.

The simplest team that plays: it reads only its sensations (``see`` and the
referee's ``hear``), never the world's state.  Each cycle a chaser

* before kick-off and after a goal, walks to its 4-4-2 kick-off spot;
* in the opponents' set plays (kick-off, kick-in, corner, goal and free
  kicks), stands still while the ball is within 10 m, as the 9.15 m rule
  wants, instead of running into the referee's push;
* with the ball within kicking distance, kicks it at full power toward the
  opponent's goal if it sees the goal, else straight ahead;
* with the ball in view, turns toward it if it is more than 10 degrees off,
  else dashes (gently when tired);
* without the ball in view, turns 60 degrees to look for it.

Used by the tests and the benchmark (``mpades bench soccer``); a baseline, not
a team worth coaching.  With ``protocol = "text"`` a chaser reads the server's
text with a few regular expressions for just what it needs (the ball, the goal,
the referee, its stamina), as lean clients do; with ``"data"`` it reads the
structured messages.
"""

from __future__ import annotations

import re
from typing import Any

from domains.soccer.teams.formation import kick_off_position
from mpades.agent import Agent, AgentSetup, ThinkContext

KICKABLE = 1.0  # a little under player_size + ball_size + kickable_margin of every type
PLACE_MODES = frozenset({"before_kick_off", "goal_l", "goal_r", "half_time"})
SET_PLAYS = ("kick_off_", "kick_in_", "corner_kick_", "goal_kick_", "free_kick_",
             "indirect_free_kick_")

_NUM = r"(-?[0-9.e+-]+)"
_GOAL_NAME = {"l": "((g r) ", "r": "((g l) "}  # the goal a side attacks
_STAMINA = re.compile(rf"\(stamina {_NUM} ")
_REFEREE = re.compile(r"\(hear \d+ referee ([a-z_0-9]+)\)")
_INIT = re.compile(r"\(init ([lr]) (\d+) ")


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
            if isinstance(msg, str):
                ball, goal = self._read_text(msg, ball, goal)
                continue
            kind = msg["type"]
            if kind == "see":
                ball, goal = self._look(msg["objects"])
            elif kind == "sense_body":
                self.stamina = msg["stamina"]
            elif kind == "hear" and msg["sender"] == "referee":
                self._referee(msg["message"])
            elif kind == "init":
                self.side, self.unum = msg["side"], msg["unum"]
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
        if dist < 10.0 and self._theirs(self.mode):
            return
        if dist < KICKABLE:
            ctx.act(f"(kick 100 {goal if goal is not None else 0})")
        elif abs(direction) > 10:
            ctx.act(f"(turn {direction})")
        else:
            ctx.act("(dash 100)" if self.stamina > 2500 else "(dash 30)")

    def _theirs(self, mode: str) -> bool:
        """Whether ``mode`` is a set play of the other side."""
        return mode.startswith(SET_PLAYS) and mode[-1] != self.side

    def _referee(self, mode: str) -> None:
        if mode.startswith("goal_"):
            mode = mode[:6]  # goal_l_1 -> goal_l
        if mode != self.mode:
            self.mode = mode
            self.placed = False

    def _read_text(self, msg: str, ball: Any, goal: Any) -> tuple[Any, Any]:
        if msg.startswith("(see "):
            ball = _dist_dir(msg, "((b) ")
            g = _dist_dir(msg, _GOAL_NAME[self.side])
            goal = int(g[1]) if g is not None else None
        elif msg.startswith("(sense_body "):
            m = _STAMINA.search(msg)
            if m:
                self.stamina = float(m.group(1))
        elif msg.startswith("(hear "):
            m = _REFEREE.match(msg)
            if m:
                self._referee(m.group(1))
        elif msg.startswith("(init "):
            m = _INIT.match(msg)
            if m:
                self.side, self.unum = m.group(1), int(m.group(2))
        return ball, goal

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


def _dist_dir(see: str, head: str) -> tuple[float, int] | None:
    """The distance and direction after ``head`` (such as ``((b) ``) in a see's text, if seen.

    A plain substring search: a see is long, and a chaser needs two objects of it.
    """
    at = see.find(head)
    if at < 0:
        return None
    fields = see[at + len(head):see.find(")", at + len(head))].split(" ")
    if len(fields) < 2:  # behind the player, or too close to tell
        return None
    return float(fields[0]), int(fields[1])


def _is(msg: Any, kind: str) -> bool:
    return msg.startswith(f"({kind} ") if isinstance(msg, str) else msg.get("type") == kind


def team(side: str, name: str, protocol: str = "text", **_: Any) -> list[dict[str, Any]]:
    """Eleven chasers (unum 1 connects as the goalie) for ``side`` named ``name``."""
    return [
        {"name": f"{side}{unum}", "type": "domains.soccer.teams.chasers:Chaser",
         "role": "goalie" if unum == 1 else "player",
         "params": {"team": name, "protocol": protocol}}
        for unum in range(1, 12)
    ]
