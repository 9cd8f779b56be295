"""The set-play trainer: sets up seeded set plays and judges how each one ends.

:class:`SetPlayTrainer` is a ``trainer`` agent (the offline coach).  Every
``spacing`` cycles from ``first`` on, ``plays`` times, it puts the ball on a
set-play spot drawn from its seeded stream, our kicker at the ball and our
receivers and the opponents around it, restores everyone's stamina and gives
the ``kind`` set play to the left team.  Each cycle it ``look``s at the field
and records who touches the ball: a touch is a change of the ball's velocity
other than its decay (``touch_threshold``), credited to the player nearest to
where the ball was, within ``touch_distance``.

A set play **succeeds** when, within ``horizon`` cycles of its kick and
before any opponent touches the ball, the ball reaches one of our players
other than the kicker (a pass completed) and one of our players other than
the kicker then shoots: his touch sends the ball, rolling freely, over the
goal line between the posts (or a goal is seen).  Metrics (each a list, one
value per set play, and its mean): ``success``, ``reached`` (a pass
completed), ``shot``, ``goal``, ``intercepted`` (an opponent touched first),
``kicked`` (the set play was taken at all).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from domains.soccer.params import ServerParams
from mpades.agent import Agent, AgentSetup, ThinkContext

HALF_LENGTH, HALF_WIDTH = 52.5, 34.0


class TrainerParams(BaseModel):
    """Where and when the set plays are, and how they are judged."""

    model_config = ConfigDict(extra="forbid")

    team: str = Field("left", description="our team's name (the left team)")
    kind: Literal["free_kick", "corner_kick", "kick_in"] = "free_kick"
    plays: int = Field(5, ge=1, le=100)
    first: int = Field(2, ge=1, description="cycle of the first set play")
    spacing: int = Field(70, ge=20, description="cycles from one set play to the next")
    horizon: int = Field(45, ge=5, description="cycles from the kick for a success")
    ours: list[int] = Field(default_factory=lambda: [9, 10, 11],
                            description="our kicker (first) and receivers, left team unums")
    theirs: list[int] = Field(default_factory=lambda: [1, 2, 3, 4, 5, 6],
                              description="opponent unums (1, if listed, keeps goal)")
    touch_threshold: float = Field(0.12, gt=0.0, description="m/cycle of unexplained velocity")
    touch_distance: float = Field(2.2, gt=0.0)


class SetPlayTrainer(Agent):
    """Sets up and judges set plays (see the module docstring)."""

    Params = TrainerParams

    def __init__(self, **params: Any) -> None:
        self.p = TrainerParams(**params)
        self.params = ServerParams()
        self.step = 0
        self.plays: list[dict[str, Any]] = []
        self._prev: tuple[np.ndarray, np.ndarray] | None = None
        self._changed = False

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)
        self.rng = ctx.rng

    # ---- setting up ---------------------------------------------------------------------------

    def _spot(self) -> np.ndarray:
        r, kind = self.rng, self.p.kind
        if kind == "corner_kick":
            return np.array([HALF_LENGTH - 0.5, float(r.choice([-1.0, 1.0])) * (HALF_WIDTH - 0.5)])
        if kind == "kick_in":
            return np.array([r.uniform(10.0, 38.0), float(r.choice([-1.0, 1.0])) * HALF_WIDTH])
        return np.array([r.uniform(14.0, 30.0), r.uniform(-20.0, 20.0)])

    def _set_up(self, ctx: ThinkContext) -> None:
        r = self.rng
        ball = self._spot()
        toward = np.array([HALF_LENGTH, 0.0]) - ball
        toward /= np.linalg.norm(toward)
        kicker, *receivers = self.p.ours
        k = ball - 0.8 * toward
        ctx.act(f"(move (ball) {ball[0]:.2f} {ball[1]:.2f})")
        ctx.act(f"(move (player l {kicker}) {k[0]:.2f} {k[1]:.2f} "
                f"{math.degrees(math.atan2(toward[1], toward[0])):.0f} 0 0)")
        base = math.atan2(toward[1], toward[0])
        for n, u in enumerate(receivers):
            a = base + r.uniform(-1.1, 1.1) + (0.5 if n % 2 else -0.5)
            d = r.uniform(9.0, 16.0)
            x, y = np.clip(ball + d * np.array([math.cos(a), math.sin(a)]),
                           [-HALF_LENGTH + 2, -HALF_WIDTH + 2], [HALF_LENGTH - 4, HALF_WIDTH - 2])
            ctx.act(f"(move (player l {u}) {x:.2f} {y:.2f} 0 0 0)")
        for u in self.p.theirs:
            if u == 1:
                x, y = HALF_LENGTH - 2.0, float(np.clip(ball[1] * 0.2, -5, 5))
            else:
                while True:
                    x, y = r.uniform(ball[0] + 4.0, HALF_LENGTH - 4.0), r.uniform(-22.0, 22.0)
                    if math.hypot(x - ball[0], y - ball[1]) > 10.0:
                        break
            ctx.act(f"(move (player r {u}) {x:.2f} {y:.2f} 180 0 0)")
        ctx.act("(recover)")
        ctx.act(f"(change_mode {self.p.kind}_l)")
        self.plays.append({"set_at": self.step, "ball": ball.round(2).tolist(), "touches": [],
                           "kick": None, "success": 0, "reached": 0, "shot": 0, "goal": 0,
                           "intercepted": 0})
        self._prev = None
        self._changed = True

    # ---- watching -----------------------------------------------------------------------------

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        from domains.soccer.protocol.parse import ParseError, parse

        for raw in sensation or []:
            if not isinstance(raw, str) or not raw.startswith("(ok look"):
                continue
            try:
                self._look(parse(raw))
            except ParseError:
                continue
            self.step += 1
        n = len(self.plays)
        if n < self.p.plays and self.step >= self.p.first + n * self.p.spacing:
            self._set_up(ctx)
        ctx.act("(look)")
        if self._changed:
            self._report(ctx)

    def _look(self, msg: dict[str, Any]) -> None:
        pos = vel = None
        players: list[tuple[str, int, float, float]] = []
        for o in msg["objects"]:
            if o["name"] == "b":
                pos = np.array([o["x"], o["y"]], dtype=float)
                vel = np.array([o.get("vx", 0.0), o.get("vy", 0.0)], dtype=float)
            elif o["name"] == "p":
                side = "l" if o["team"] == self.p.team else "r"
                players.append((side, int(o["unum"]), float(o["x"]), float(o["y"])))
        if pos is None or vel is None or not self.plays:
            return
        play = self.plays[-1]
        prev = self._prev
        self._prev = (pos, vel)
        if prev is None or self.step <= play["set_at"]:
            return
        p0, v0 = prev
        expected = v0 * self.params.ball_decay
        if np.hypot(*(vel - expected)) > self.p.touch_threshold:
            self._touch(play, p0, players)
        self._judge(play, pos, vel)

    def _touch(self, play: dict[str, Any], where: np.ndarray,
               players: list[tuple[str, int, float, float]]) -> None:
        best, who = self.p.touch_distance, None
        for side, unum, x, y in players:
            d = math.hypot(x - where[0], y - where[1])
            if d < best:
                best, who = d, (side, unum)
        if who is None:
            return
        side = who[0]
        touches = play["touches"]
        if touches and touches[-1][1:] == [side, who[1]]:
            return  # the same player again (a two-step kick, dribbling)
        touches.append([self.step, side, who[1]])
        if play["kick"] is None and side == "l":
            play["kick"] = self.step
        self._changed = True

    def _judge(self, play: dict[str, Any], pos: np.ndarray, vel: np.ndarray) -> None:
        """Update the set play's outcome with this cycle's ball."""
        if play["kick"] is None or play["success"] or play["intercepted"]:
            return
        if self.step - play["kick"] > self.p.horizon:
            return
        touches = play["touches"]
        kicker = touches[0][2] if touches else None
        others = [t for t in touches if t[1] == "l" and t[2] != kicker]
        if any(t[1] == "r" for t in touches):
            play["intercepted"] = 1
            self._changed = True
            return
        if others and not play["reached"]:
            play["reached"] = 1
            self._changed = True
        half_goal = self.params.goal_width / 2
        if pos[0] > HALF_LENGTH and abs(pos[1]) < half_goal:
            play["goal"] = 1
        if others and touches[-1][1] == "l" and touches[-1][2] != kicker:
            # does the ball, rolling freely from here, cross the goal line between the posts?
            speed = float(np.hypot(*vel))
            if vel[0] > 0 and speed > 0:
                reach = speed / (1 - self.params.ball_decay)
                gap = HALF_LENGTH - pos[0]
                if gap <= 0 or reach * vel[0] / speed > gap:
                    y = pos[1] + vel[1] / vel[0] * max(gap, 0.0)
                    if abs(y) < half_goal:
                        play["shot"] = 1
        if play["goal"]:
            play["shot"] = 1
        if play["shot"] and play["reached"]:
            play["success"] = 1
        self._changed = self._changed or bool(play["shot"])

    def _report(self, ctx: ThinkContext) -> None:
        for key in ("success", "reached", "shot", "goal", "intercepted"):
            values = [p[key] for p in self.plays]
            ctx.metric(key, values)
            ctx.metric(f"{key}_rate", float(np.mean(values)))
        ctx.metric("kicked", [int(p["kick"] is not None) for p in self.plays])
        ctx.metric("plays", self.plays)
        self._changed = False
