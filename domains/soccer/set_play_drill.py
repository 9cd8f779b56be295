"""A trainer drill: set plays for one side, one after another, drawn from the run's seed.

:class:`SetPlayDrill` is an agent with the ``trainer`` role.  From step
``first`` on, every ``period`` steps it sets up one set play for ``side``
(the attacking side): it puts the ball on a spot drawn from its seeded
stream, changes the play mode to the set play's (``free_kick_r``,
``corner_kick_r``, ``kick_in_r`` for ``side = "r"``) and optionally restores
everyone's stamina (``recover``).  ``settle`` steps later it looks
(``(look)``) and, if the ball still lies on its spot, puts the attackers'
player ``taker`` 0.7 m behind it, so the set play is taken a few cycles
later, after the defenders have taken their places, and their reaction can
be watched for the rest of the period.  The teams play it as their code
says; nothing else is scripted.

Spots, for the side attacking the left-hand goal (mirrored for the other):

* ``free_kick``: x in [-35, -15], y in [-25, 25] (outside the penalty area);
* ``corner_kick``: (-51.5, +-33), either corner;
* ``kick_in``: x in [-45, -5] on either touch line (y = +-34).

Steps are the world's simulation steps (``simulator_step`` ms each,
``cycle_ms``): the drill's commands for step ``k`` reach the server before
step ``k + 1``, as a scenario script's cycle ``k`` does
(:mod:`domains.soccer.script`).
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from mpades.agent import Agent, AgentSetup, ThinkContext

Kind = Literal["free_kick", "corner_kick", "kick_in"]


class DrillParams(BaseModel):
    """The drill's parameters (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    side: Literal["l", "r"] = Field("r", description="the side that takes the set plays")
    kinds: list[Kind] = Field(["free_kick", "corner_kick", "kick_in"], min_length=1,
                              description="set plays drawn from, uniformly")
    first: int = Field(60, ge=0, description="step of the first set play")
    period: int = Field(50, ge=5, description="steps from one set play to the next")
    count: int = Field(10, ge=1, le=1000, description="set plays in the drill")
    taker: int = Field(10, ge=0, le=11, description="the attacker put behind the ball (0: none)")
    settle: int = Field(10, ge=0, description="steps after the set-up before the taker is put "
                        "at the ball (if the ball has not moved): the defenders settle first")
    recover: bool = Field(True, description="restore everyone's stamina at each set play")
    cycle_ms: int = Field(100, ge=1, description="the world's simulator_step (ms)")


def set_play_spot(kind: str, side: str, rng: np.random.Generator) -> tuple[float, float]:
    """A spot for a set play of ``kind`` taken by ``side`` (see the module docstring)."""
    if kind == "free_kick":
        x, y = rng.uniform(-35.0, -15.0), rng.uniform(-25.0, 25.0)
    elif kind == "corner_kick":
        x, y = -51.5, 33.0 * (1 if rng.random() < 0.5 else -1)
    elif kind == "kick_in":
        x, y = rng.uniform(-45.0, -5.0), 34.0 * (1 if rng.random() < 0.5 else -1)
    else:
        raise ValueError(f"unknown set play {kind!r} (free_kick, corner_kick, kick_in)")
    return (x, y) if side == "r" else (-x, y)


class SetPlayDrill(Agent):
    """Sets up ``count`` set plays for ``side``, one every ``period`` steps (trainer role).

    ``setups`` lists them (step, kind, spot, whether the taker was put at the ball).
    """

    Params = DrillParams

    def __init__(self, **params: Any) -> None:
        self.p = DrillParams(**params)
        self.ticks_per_step = 10
        self.next = 0  # the next set play's number
        self.scheduled = False
        self.looking: dict[str, Any] | None = None  # the set play whose (look) is out
        self.setups: list[dict[str, Any]] = []

    def setup(self, ctx: AgentSetup) -> None:
        super().setup(ctx)
        self.ticks_per_step = max(1, round(self.p.cycle_ms / 1000.0 / ctx.tick_seconds))

    def _due(self, k: int, settle: bool = False) -> int:
        """The tick of set play ``k``'s set-up (after step ``first + k * period``), or of its look."""
        return (self.p.first + k * self.p.period + (self.p.settle if settle else 0)
                ) * self.ticks_per_step

    def set_up(self, kind: str, x: float, y: float) -> list[str]:
        """The trainer commands that set up one set play of ``kind`` at (x, y)."""
        out = [f"(move (ball) {x:.2f} {y:.2f} 0 0 0)", f"(change_mode {kind}_{self.p.side})"]
        return out + (["(recover)"] if self.p.recover else [])

    def place_taker(self, x: float, y: float) -> str:
        """The command that puts the taker 0.7 m behind the ball at (x, y), facing the goal."""
        side = self.p.side
        behind, facing = (0.7, 180) if side == "r" else (-0.7, 0)
        return f"(move (player {side} {self.p.taker}) {x + behind:.2f} {y:.2f} {facing} 0 0)"

    def _looked(self, sensation: Any) -> None:
        """Put the taker at the ball if the look shows it still on its spot."""
        from domains.soccer.protocol.parse import parse_sensation

        for msg in parse_sensation(sensation):
            if msg.get("type") != "look" or self.looking is None:
                continue
            play, self.looking = self.looking, None
            ball = next((o for o in msg["objects"] if o["name"] == "b"), None)
            if ball is not None and abs(ball["x"] - play["x"]) + abs(ball["y"] - play["y"]) < 0.1 \
                    and abs(ball["vx"]) + abs(ball["vy"]) < 1e-6:
                play["taker"] = True
                self._pending.append(self.place_taker(play["x"], play["y"]))

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        self._pending: list[str] = []
        if not self.scheduled:
            self.scheduled = True
            for k in range(self.p.count):
                for settle in (False, True) if self.p.taker else (False,):
                    if self._due(k, settle) > ctx.now:
                        ctx.wake_at(self._due(k, settle))
        self._looked(sensation)
        if self.p.taker and self.setups and self.looking is None \
                and "looked" not in self.setups[-1] and ctx.now >= self._due(self.next - 1, True):
            self.setups[-1]["looked"] = True
            self.looking = self.setups[-1]
            self._pending.append("(look)")
        while self.next < self.p.count and ctx.now >= self._due(self.next):
            kind = self.p.kinds[int(self.rng.integers(len(self.p.kinds)))]
            x, y = set_play_spot(kind, self.p.side, self.rng)
            self._pending += self.set_up(kind, x, y)
            self.setups.append({"step": self.p.first + self.next * self.p.period,
                                "kind": kind, "x": round(x, 2), "y": round(y, 2), "taker": False})
            self.looking = None
            self.next += 1
        for text in self._pending:
            ctx.act(text)
        ctx.metric("set_plays_set_up", self.next)
        ctx.metric("takers_placed", sum(p["taker"] for p in self.setups))
        ctx.metric("setups", self.setups)
