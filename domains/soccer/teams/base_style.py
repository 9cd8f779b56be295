"""The base team's parameters: everything a coach or an opponent model may vary.

:class:`BaseStyle` is validated (pydantic) from the players' config params, so a
misspelt or out-of-range value is a one-line config error before the game
starts.  The opponent styles of the next teams are ``BaseStyle`` values.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from domains.soccer.player.formation import formation as make_formation

SetPlayDefence = Literal["hold", "chase", "fall_back", "mark"]


class BaseStyle(BaseModel):
    """How a base-team player plays (and its connection params ``team``, ``protocol``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    team: str = "left"
    protocol: Literal["text", "data"] = "data"
    version: int = 19
    unum: int | None = Field(None, ge=1, le=11,
                             description="the unum to connect as (None: the next free one)")
    formation: str | dict[str, Any] = Field(
        "4-4-2", description="a formation name (4-4-2, 4-3-3, 3-5-2, 5-3-2) or a mapping of 11 roles")
    pass_min: float = Field(4.0, ge=1.0, le=60.0, description="shortest pass (m)")
    pass_max: float = Field(32.0, ge=2.0, le=80.0, description="longest pass (m)")
    pass_preferred: float = Field(14.0, ge=1.0, le=80.0,
                                  description="pass length scored best (m): short vs long balls")
    dribble_bias: float = Field(0.0, ge=-5.0, le=5.0,
                                description="added to every dribble's score: > 0 dribbles more, < 0 passes more")
    pressing: int = Field(1, ge=0, le=10,
                          description="players besides the fastest who close down an opponent on the ball")
    defensive_line: float = Field(0.0, ge=-15.0, le=25.0,
                                  description="metres the defenders' homes move up (+) or back (-)")
    set_play_defence: SetPlayDefence = Field(
        "hold", description="at their set plays: hold (home, 9.15 m off), chase (toward the ball's "
        "path to goal), fall_back (toward own goal), mark (the nearest attacker)")
    set_play_follow: int = Field(
        0, ge=0, le=100, description="cycles after their set-play kick in which the players "
        "(but the one first to the ball) keep defending the set_play_defence way: hold stands, "
        "chase runs at the ball, fall_back toward own goal, mark shadows the nearest attacker")
    shoot_range: float = Field(26.0, ge=5.0, le=60.0, description="shoot from within this distance (m)")
    offside_margin: float = Field(1.0, ge=0.0, le=10.0,
                                  description="forwards stay this far on the own side of the offside line")

    @field_validator("formation")
    @classmethod
    def _known_formation(cls, v: Any) -> Any:
        make_formation(v)
        return v
