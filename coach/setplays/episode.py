"""The run config of a set-play episode: trainer, our three plan players, our coach, the opponents.

One episode is ``plays`` trainer-set-up set plays (:mod:`coach.setplays.trainer`)
of our kicker (unum 9) and two receivers (10, 11), :class:`~coach.setplays.player.PlanPlayer`\\ s,
coached by :class:`~coach.setplays.coach.SetPlayCoach`, against a goalie and
``defenders`` field players of one of the four opponent teams
(:data:`domains.soccer.teams.opponents.STYLES`), each following its set-play
defence for 15 cycles after the kick.  Offside is off (``use_offside``): the
plans are about timing and the opponents' movement, and the trainer's
receivers may start beyond the line.  Study S4 (``experiments/studies/set_plays.toml``)
is this config with its factors.
"""

from __future__ import annotations

from typing import Any

from domains.soccer.teams.opponents import STYLES

#: the movement model each opponent team's set-play defence follows
TRUE_MODEL = {"short_pass": "hold", "long_ball": "chase_ball", "dribblers": "fall_back",
              "pressing": "mark_nearest"}
OURS = (9, 10, 11)


def episode_config(opponent: str = "short_pass", *, plays: int = 5, seed: int = 1,
                   plan: str = "mastn", model: str = "oracle", defenders: int = 5,
                   spacing: int = 70, kind: str = "free_kick", hold_back: dict[int, int] | None = None,
                   world: dict[str, Any] | None = None) -> dict[str, Any]:
    """The run config (a mapping) of one episode (see the module docstring)."""
    if opponent not in STYLES:
        raise ValueError(f"unknown opponent {opponent!r} (opponents: {', '.join(STYLES)})")
    theirs = list(range(1, defenders + 2))
    agents: list[dict[str, Any]] = [{
        "name": "trainer", "type": "coach.setplays.trainer:SetPlayTrainer", "role": "trainer",
        "params": {"team": "ours", "kind": kind, "plays": plays, "spacing": spacing,
                   "ours": list(OURS), "theirs": theirs}}]
    for u in OURS:
        params: dict[str, Any] = {"team": "ours", "unum": u}
        if hold_back and u in hold_back:
            params["hold_back"] = hold_back[u]
        agents.append({"name": f"l{u}", "type": "coach.setplays.player:PlanPlayer",
                       "role": "player", "params": params})
    agents.append({"name": "coach", "type": "coach.setplays.coach:SetPlayCoach", "role": "coach",
                   "params": {"team": "ours", "plan": plan, "model": model,
                              "truth": TRUE_MODEL[opponent], "kicker": OURS[0],
                              "receivers": list(OURS[1:])}})
    for u in theirs:
        agents.append({"name": f"r{u}", "type": "domains.soccer.teams.base:BasePlayer",
                       "role": "goalie" if u == 1 else "player",
                       "params": {"team": "opp", "unum": u, **STYLES[opponent]}})
    return {"domain": "soccer", "seed": seed, "end_time": (plays * spacing + 6) * 10,
            "world": {"use_offside": False, **(world or {})}, "agents": agents}
