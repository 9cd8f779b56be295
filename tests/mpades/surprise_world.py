"""A small world and agents that make the mistakes a new domain author makes.

``data`` chooses what ``sense()`` returns and ``metrics()`` reports:
``plain`` (JSON data), ``numpy`` (numpy scalars and arrays), ``set`` (a set),
``set-metrics`` (plain sensations, a set in the metrics);
``crash_at`` makes ``sense`` raise at that tick.  Importable by path from
agent processes and Ray actors.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from mpades.agent import Agent, ThinkContext
from mpades.world import ActionError, NotSetUpError, WorldModel


class SurpriseParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    data: str = "plain"
    crash_at: int = -1


class SurpriseWorld(WorldModel):
    """Two cells; agents sense a position vector and a count, and move by +1 or -1."""

    Params = SurpriseParams

    def __init__(self, data: str = "plain", crash_at: int = -1) -> None:
        self.data, self.crash_at = data, crash_at
        self.ctx: Any = None
        self.moves: dict[str, int] = {}

    def setup(self, ctx: Any) -> None:
        self.ctx = ctx
        self.moves = {a.name: 0 for a in ctx.agents}
        ctx.sense_every([a.name for a in ctx.agents], 5, first=0)

    def sense(self, agent: str, t: int) -> Any:
        if self.ctx is None:
            raise NotSetUpError("sense before setup")
        if t == self.crash_at:
            raise ValueError(f"no position for {agent} at {t}")
        if self.data == "numpy":
            return {"pos": np.array([t, self.moves[agent]], dtype=np.int64),
                    "scale": np.float32(0.1), "moves": np.int64(self.moves[agent])}
        if self.data == "set":
            return {"pos": [t, self.moves[agent]], "seen": {1, 2}}
        return {"pos": [t, self.moves[agent]], "scale": float(np.float32(0.1)),
                "moves": self.moves[agent]}

    def parse_action(self, agent: str, raw: Any) -> Any:
        if raw not in (1, -1):
            raise ActionError(f"a move is 1 or -1, got {raw!r}")
        return raw

    def realize(self, agent: str, action: Any, t: int) -> None:
        self.moves[agent] += 1

    def metrics(self) -> dict[str, Any]:
        total = sum(self.moves.values())
        if self.data == "numpy":
            return {"moves": np.int64(total), "mean": np.float64(total / 2),
                    "per_agent": np.array(list(self.moves.values()))}
        if self.data.startswith("set"):
            return {"moves": total, "agents": set(self.moves)}
        return {"moves": total, "mean": total / 2, "per_agent": list(self.moves.values())}


class Mover(Agent):
    """Moves +1 if the sensed position vector sums to an even number, else -1."""

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        assert type(sensation["pos"]) is list, type(sensation["pos"])  # same data on every host
        ctx.act(1 if sum(sensation["pos"]) % 2 == 0 else -1)


class WrongMover(Agent):
    """Sends actions the world rejects."""

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        ctx.act("north")


class GymMover(Agent):
    """Returns its action, as a Gym policy would, instead of calling ``ctx.act``."""

    def think(self, ctx: ThinkContext, sensation: Any) -> Any:
        return 1


class NumpyMover(Agent):
    """Acts with numpy integers (converted exactly, like sensations)."""

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        ctx.act(np.int64(1))


class SetMover(Agent):
    """Acts with a set, which is not JSON data."""

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        ctx.act({1})


class BuggyMover(Agent):
    """Crashes in a helper on its second cycle."""

    def __init__(self) -> None:
        self.cycles = 0

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        self.cycles += 1
        ctx.act(self._choose(sensation))

    def _choose(self, sensation: Any) -> int:
        if self.cycles == 2:
            raise RuntimeError("agent bug")
        return 1


class CounterParams(BaseModel):
    model_config = ConfigDict(extra="forbid")
    step: int = Field(1, ge=1)
    label: str = "counter"
    notes: Path | None = None  # a file parameter: relative to the config file


class Counter(Agent):
    """Moves +1 each cycle and reports metrics: its cycles, its label, its notes' length."""

    Params = CounterParams

    def __init__(self, step: int = 1, label: str = "counter", notes: str | None = None) -> None:
        self.step, self.label = step, label
        self.notes = Path(notes).read_text() if notes else ""
        self.cycles = 0

    def setup(self, ctx: Any) -> None:
        super().setup(ctx)
        self.given = dict(ctx.params)

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        self.cycles += self.step
        ctx.act(1)
        ctx.metric("cycles", np.int64(self.cycles))
        ctx.metric("label", self.label)
        ctx.metric("notes_chars", len(self.notes))
        ctx.metric("given", self.given)
