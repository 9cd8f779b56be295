"""Four opponent teams: the base team in four styles a coach can tell apart.

Each is a :class:`~domains.soccer.teams.base_style.BaseStyle` (:data:`STYLES`),
so they differ only where a coach's models look -- formation, passing style,
defensive line and how they defend set plays (the movement models of study
S3):

* ``short_pass``: 4-4-2, passes of 3-18 m (8 m preferred), a deep line (-6 m);
  at the other side's set plays it holds its place;
* ``long_ball``: 3-5-2, passes of 16-45 m (32 m preferred); it chases the ball;
* ``dribblers``: 5-3-2, dribbles first (+2.5 on every dribble's score), a deep
  line (-8 m); it falls back toward its goal;
* ``pressing``: 4-3-3, three press the ball besides the fastest, a high line
  (+12 m); it marks the nearest attacker.

At the other side's set plays they keep to that movement for the first
:data:`FOLLOW` cycles after the kick (``set_play_follow``), so a coach watching
the set play sees it.  A factory takes the same options as
:func:`domains.soccer.teams.base.team`; any style value given overrides the
team's own.  In a run config (a study's TOML) a player names its style instead:
``type = "domains.soccer.teams.opponents:StyledPlayer"``, ``params.style = "long_ball"``
(:class:`StyledPlayer`).
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import model_validator

from domains.soccer.teams import base
from domains.soccer.teams.base_style import BaseStyle

#: cycles after their set-play kick the players keep to their set-play defence (S3's window)
FOLLOW = 15

STYLES: dict[str, dict[str, Any]] = {
    "short_pass": {"formation": "4-4-2", "pass_min": 3.0, "pass_max": 18.0, "pass_preferred": 8.0,
                   "dribble_bias": -1.0, "pressing": 1, "defensive_line": -6.0,
                   "set_play_defence": "hold", "set_play_follow": FOLLOW},
    "long_ball": {"formation": "3-5-2", "pass_min": 16.0, "pass_max": 45.0, "pass_preferred": 32.0,
                  "dribble_bias": -1.5, "pressing": 1, "defensive_line": 0.0,
                  "set_play_defence": "chase", "set_play_follow": FOLLOW},
    "dribblers": {"formation": "5-3-2", "pass_min": 4.0, "pass_max": 25.0, "pass_preferred": 12.0,
                  "dribble_bias": 2.5, "pressing": 1, "defensive_line": -8.0,
                  "set_play_defence": "fall_back", "set_play_follow": FOLLOW},
    "pressing": {"formation": "4-3-3", "pass_min": 4.0, "pass_max": 30.0, "pass_preferred": 14.0,
                 "dribble_bias": 0.0, "pressing": 3, "defensive_line": 12.0,
                 "offside_margin": 0.5, "set_play_defence": "mark", "set_play_follow": FOLLOW},
}


def _styled(style: str):
    def factory(side: str, name: str, protocol: str = "data", host: str | None = None,
                **overrides: Any) -> list[dict[str, Any]]:
        return base.team(side, name, protocol=protocol, host=host,
                         **{**STYLES[style], **overrides})

    factory.__name__ = style
    factory.__doc__ = (f"Eleven base players in the ``{style}`` style "
                       f"({STYLES[style]['formation']}, {STYLES[style]['set_play_defence']} "
                       "at their set plays) for ``side`` named ``name``.")
    return factory


short_pass = _styled("short_pass")
long_ball = _styled("long_ball")
dribblers = _styled("dribblers")
pressing = _styled("pressing")


class StyledParams(BaseStyle):
    """A base player's parameters with ``style``: one of :data:`STYLES` (its values are the
    defaults; any value given overrides the style's own)."""

    style: Literal["short_pass", "long_ball", "dribblers", "pressing"] = "short_pass"

    @model_validator(mode="before")
    @classmethod
    def _style_first(cls, data: Any) -> Any:
        if isinstance(data, dict) and data.get("style", "short_pass") in STYLES:
            return {**STYLES[data.get("style", "short_pass")], **data}
        return data


class StyledPlayer(base.BasePlayer):
    """A player of the opponent team named by ``params.style``."""

    Params = StyledParams

    def __init__(self, style: str = "short_pass", **params: Any) -> None:
        super().__init__(**{**STYLES[style], **params})
