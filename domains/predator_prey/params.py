"""The predator-prey world's parameters: a pydantic model validated before a run starts."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from domains.predator_prey.rules import (
    ACTION_NAMES,
    ACTION_SETS,
    MAX_STATE_IDS,
    STAY,
    parse_action_names,
)


class PredatorPreyParams(BaseModel):
    """Every setting of the world; the defaults are those of study S1."""

    model_config = ConfigDict(extra="forbid")

    grid: int = Field(10, ge=3, le=64, description="side of the toroidal grid")
    prey: int = Field(2, ge=1, le=3, description="number of prey")
    prey_policy: Literal["random", "still", "flee"] = Field(
        "random", description="how prey move (see domains.predator_prey.rules)")
    capture_radius: int = Field(0, ge=0, description="Chebyshev distance that captures")
    actions: Literal[9, 5] = Field(9, description="the predator's action set: 9 or 5 actions")
    blocked: list[str | int] = Field(
        default_factory=list, description="actions the predator cannot execute (names or numbers)")
    episode_limit: int = Field(200, ge=1, description="steps before an episode is cut off")
    episodes: int | None = Field(None, ge=1, le=10**7,
                                 description="stop the run after this many episodes")
    step_period: int = Field(20, ge=3, description="ticks between grid steps (1 tick = 1 ms)")
    advice_bandwidth: int | None = Field(
        1, ge=0, description="B: pieces of advice accepted per window (None: unlimited)")
    advice_window: int = Field(1, ge=1, description="K: the bandwidth window, in steps")
    advice_latency: int = Field(1, ge=0, description="ticks from the channel to the predator")
    coach_sees_actions: bool = Field(True, description="the coach sees the predator's choices")
    final_episodes: int = Field(50, ge=1, description="episodes averaged by steps_final")

    @field_validator("blocked")
    @classmethod
    def _known_actions(cls, value: list[str | int]) -> list[str | int]:
        blocked = parse_action_names(value, "blocked")
        if STAY in blocked:
            raise ValueError("blocked: stay cannot be blocked (a blocked action *is* staying)")
        return [ACTION_NAMES[a] for a in blocked]

    @model_validator(mode="after")
    def _blocked_in_action_set(self) -> PredatorPreyParams:
        ids = self.grid ** (2 * self.prey)
        if ids > MAX_STATE_IDS:
            raise ValueError(f"grid {self.grid} with {self.prey} prey gives {ids} state ids; "
                             f"at most {MAX_STATE_IDS} are supported (tables are dense)")
        allowed = ACTION_SETS[self.actions]
        outside = [a for a in parse_action_names(self.blocked) if a not in allowed]
        if outside:
            names = ", ".join(ACTION_NAMES[a] for a in outside)
            raise ValueError(f"blocked: {names} not in the {self.actions}-action set")
        return self
