"""Teams that play on the soccer world, and how a match config names them.

A team is a function ``team(side, name, **options) -> list[dict]`` returning
the run-config entries (``[[agents]]`` tables) of its players, and optionally
of its coach.  :data:`TEAMS` lists the teams this package ships; any other
``package.module:function`` works too.  Players see only their sensations:
nothing here imports the server.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from mpades.plugins import PluginError, load_object

TeamFactory = Callable[..., list[dict[str, Any]]]

TEAMS: dict[str, str] = {
    "statues": "domains.soccer.teams.statues:team",
    "chasers": "domains.soccer.teams.chasers:team",
    "base": "domains.soccer.teams.base:team",
    "advised": "domains.soccer.teams.advised:team",
    "utility": "domains.soccer.teams.utility:team",
    "short_pass": "domains.soccer.teams.opponents:short_pass",
    "long_ball": "domains.soccer.teams.opponents:long_ball",
    "dribblers": "domains.soccer.teams.opponents:dribblers",
    "pressing": "domains.soccer.teams.opponents:pressing",
}

COACHES: dict[str, str] = {
    "sayer": "domains.soccer.teams.coaches:SayerCoach",
    "script": "domains.soccer.teams.coaches:ScriptCoach",
    # a coach package plugs in by name only: the domain imports no coach module
    "amdp": "coach.soccer_amdp:AmdpCoach",
}


class TeamError(ValueError):
    """An unknown or broken team; the message is one line."""


def team_agents(team: str, side: str, name: str | None = None, **options: Any) -> list[dict]:
    """The ``[[agents]]`` entries of ``team`` playing on ``side`` ("l" or "r") as ``name``."""
    target = TEAMS.get(team, team if ":" in team else None)
    if target is None:
        raise TeamError(f"unknown team {team!r} (teams: {', '.join(sorted(TEAMS))}, "
                        "or package.module:function)")
    try:
        factory = load_object(target)
    except PluginError as exc:
        raise TeamError(f"team {team!r}: {exc}") from None
    return factory(side, name or team, **options)


def coach_agent(coach: str, side: str, team_name: str, **params: Any) -> dict[str, Any]:
    """The ``[[agents]]`` entry of the online coach ``coach`` for ``team_name`` (``params``:
    the coach's own, e.g. a ``script``)."""
    target = COACHES.get(coach, coach if ":" in coach else None)
    if target is None:
        raise TeamError(f"unknown coach {coach!r} (coaches: {', '.join(sorted(COACHES))}, "
                        "or package.module:Class)")
    return {"name": f"{side}-coach", "type": target, "role": "coach",
            "params": {"team": team_name, **params}}
