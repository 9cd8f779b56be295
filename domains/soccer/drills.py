"""Trainer drills: the offline coach sets up a situation again and again and scores it.

:class:`AttackDrill` is a ``trainer`` client (it speaks the trainer's commands and reads
its ``(look)`` replies, as a trainer program on rcssserver does) that runs the attacking
sub-task of study S2:

1. for ``warmup`` cycles nothing moves (the play mode stays ``before_kick_off``, so
   an online coach's advice is heard at once, outside the ``play_on`` limits);
2. each episode the trainer puts the ball at midfield, the ``attackers`` of the left team
   around it (the first at the ball), the ``defenders`` of the right team (a goalie among
   them) in front of their goal, every other player off the pitch behind the attack,
   positions jittered by up to ``jitter`` metres from the run's seeded stream; recovers
   stamina and changes the mode to ``play_on``;
3. the episode ends when the attackers score (the ball in the right goal, as
   ``(check_ball)`` would say ``goal_r``), the defence controls the ball (a defender within
   ``control_radius`` of it, the goalie within ``catch_radius``, and no attacker within
   ``control_radius``, for ``defence_hold`` looks in a row), the ball leaves the field, or ``max_cycles`` pass;
4. after the last episode the trainer ends the game (``(change_mode time_over)``).

Everything is read from the trainer's own ``(look)``, one cycle old as on the server.  Its
agent metrics: ``episode_goal`` (1 or 0 per episode), ``episode_cycles``, ``scoring_rate``,
``outcomes`` (counts of goal / defence / out / timeout).
"""

from __future__ import annotations

import math
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, model_validator

from domains.soccer.protocol.parse import parse_sensation
from mpades.agent import Agent, ThinkContext

HALF_LENGTH, HALF_WIDTH = 52.5, 34.0
OUTCOMES = ("goal", "defence", "out", "timeout")

#: where the attackers start (server coordinates; the left team attacks +x), the first at the ball
ATTACK_SPOTS = ((-0.7, 0.0), (-4.0, 12.0), (-9.0, 22.0), (-10.0, 5.0))
#: where the defence starts: their goalie, then their back line
DEFENCE_SPOTS = ((50.0, 0.0), (36.0, -20.0), (38.0, -7.0), (38.0, 7.0), (36.0, 20.0))


class AttackDrillParams(BaseModel):
    """The drill's parameters (see the module docstring)."""

    model_config = ConfigDict(extra="forbid")
    episodes: int = Field(20, ge=1, le=10_000)
    max_cycles: int = Field(150, ge=10, le=6000, description="N: cycles an episode may last")
    warmup: int = Field(40, ge=0, le=6000, description="cycles before the first episode")
    attackers: list[int] = Field(default_factory=lambda: [10, 11, 9, 8],
                                 description="left-team unums; the first starts at the ball")
    defenders: list[int] = Field(default_factory=lambda: [1, 2, 3, 4, 5],
                                 description="right-team unums (their goalie first)")
    attack_spots: list[tuple[float, float]] = Field(default_factory=lambda: list(ATTACK_SPOTS))
    defence_spots: list[tuple[float, float]] = Field(default_factory=lambda: list(DEFENCE_SPOTS))
    jitter: float = Field(2.0, ge=0.0, le=10.0, description="metres of uniform jitter")
    control_radius: float = Field(1.085, gt=0.0)
    catch_radius: float = Field(1.6, gt=0.0, description="the goalie controls the ball this near")
    defence_hold: int = Field(5, ge=1, description="cycles in a row the defence must control "
                              "the ball to win it")
    goal_width: float = Field(14.02, gt=0.0)

    @model_validator(mode="after")
    def _spots(self) -> AttackDrillParams:
        if len(self.attack_spots) < len(self.attackers):
            raise ValueError(f"{len(self.attackers)} attackers but {len(self.attack_spots)} "
                             "attack_spots")
        if len(self.defence_spots) < len(self.defenders):
            raise ValueError(f"{len(self.defenders)} defenders but {len(self.defence_spots)} "
                             "defence_spots")
        return self


class AttackDrill(Agent):
    """The attacking sub-task, run by the trainer (module docstring)."""

    Params = AttackDrillParams

    def __init__(self, **params: Any) -> None:
        self.p = AttackDrillParams(**params)
        self.teams: tuple[str, str] | None = None
        self.episode = -1  # -1: warming up
        self.started = 0  # cycle the current episode started
        self.goals: list[int] = []
        self.lengths: list[int] = []
        self.outcomes = dict.fromkeys(OUTCOMES, 0)
        self.finished = False
        self.waited = 0
        self.defence_looks = 0

    # ---- reading the look -----------------------------------------------------------------
    def _outcome(self, look: dict[str, Any]) -> str | None:
        assert self.teams is not None
        ball = next((o for o in look["objects"] if o["name"] == "b"), None)
        if ball is None:
            return None
        bx, by = ball["x"], ball["y"]
        if bx > HALF_LENGTH and abs(by) < self.p.goal_width / 2:
            return "goal"
        if abs(bx) > HALF_LENGTH or abs(by) > HALF_WIDTH:
            return "out"
        defence = attack = False
        for o in look["objects"]:
            if o["name"] != "p":
                continue
            d = math.hypot(o["x"] - bx, o["y"] - by)
            if o["team"] == self.teams[1] and o["unum"] in self.p.defenders:
                defence |= d <= (self.p.catch_radius if o["goalie"] else self.p.control_radius)
            elif o["team"] == self.teams[0] and o["unum"] in self.p.attackers:
                attack |= d <= self.p.control_radius
        self.defence_looks = self.defence_looks + 1 if defence and not attack else 0
        if self.defence_looks >= self.p.defence_hold:
            return "defence"
        if look["time"] - self.started >= self.p.max_cycles:
            return "timeout"
        return None

    # ---- setting the scene ------------------------------------------------------------------
    def _jitter(self) -> tuple[float, float]:
        j = self.p.jitter
        return tuple(float(v) for v in self.rng.uniform(-j, j, size=2))  # type: ignore[return-value]

    def _start(self, ctx: ThinkContext, now: int) -> None:
        p = self.p
        dx, dy = self._jitter()
        bx, by = p.attack_spots[0][0] + 0.7 + dx, p.attack_spots[0][1] + dy
        ctx.act(f"(move (ball) {bx:.2f} {by:.2f} 0 0 0)")
        for k, unum in enumerate(p.attackers):
            x, y = p.attack_spots[k]
            jx, jy = (dx, dy) if k == 0 else self._jitter()
            ctx.act(f"(move (player l {unum}) {x + jx:.2f} {y + jy:.2f} 0 0 0)")
        for k, unum in enumerate(p.defenders):
            x, y = p.defence_spots[k]
            jx, jy = self._jitter()
            ctx.act(f"(move (player r {unum}) {x + jx:.2f} {y + jy:.2f} 180 0 0)")
        ctx.act("(recover)")
        ctx.act("(change_mode play_on)")
        self.started = now
        self.defence_looks = 0

    def _park(self, ctx: ThinkContext, look: dict[str, Any]) -> None:
        """Every player not in the drill, off the pitch behind the attack (once)."""
        assert self.teams is not None
        k = 0
        for o in look["objects"]:
            if o["name"] != "p":
                continue
            ours = o["team"] == self.teams[0]
            if o["unum"] in (self.p.attackers if ours else self.p.defenders):
                continue
            ctx.act(f"(move (player {'l' if ours else 'r'} {o['unum']}) {-50.0 + 2.5 * k:g} "
                    f"{-HALF_WIDTH - 3.0:g} 90 0 0)")
            k += 1

    # ---- each cycle ---------------------------------------------------------------------------
    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        if self.finished:
            return
        look = None
        for msg in parse_sensation(sensation):
            if msg.get("type") == "look":
                look = msg
            elif msg.get("type") == "ok" and msg.get("what") == "team_names":
                names = dict(part.split()[1:3] for part in msg["args"].strip("()").split(") ("))
                self.teams = (names.get("l", ""), names.get("r", ""))
        if self.teams is None:
            ctx.act("(team_names)")
            return
        if look is not None:
            now = look["time"]
            if self.episode < 0:
                self.waited += 1  # the clock stands before kick-off: count the looks
                if self.waited >= self.p.warmup:
                    self._park(ctx, look)
                    self.episode = 0
                    self._start(ctx, now)
            else:
                outcome = self._outcome(look)
                if outcome is not None:
                    self._end(ctx, outcome, now)
                    if self.finished:
                        return
                    self._start(ctx, now)
        ctx.act("(look)")

    def _end(self, ctx: ThinkContext, outcome: str, now: int) -> None:
        self.outcomes[outcome] += 1
        self.goals.append(int(outcome == "goal"))
        self.lengths.append(now - self.started)
        ctx.metric("episode_goal", self.goals)
        ctx.metric("episode_cycles", self.lengths)
        ctx.metric("scoring_rate", sum(self.goals) / len(self.goals))
        ctx.metric("outcomes", self.outcomes)
        self.episode += 1
        if self.episode >= self.p.episodes:
            ctx.act("(change_mode time_over)")
            self.finished = True
