"""Game statistics read off the state each cycle: possession, shots, passes, set plays, fouls.

The counts are the domain's own (the reference server keeps none); they are
defined from what the log shows, so the same numbers can be computed from an
``.rcg`` of either server:

* a *kick* is a cycle in which a player's ``KICK`` bit is set;
* *possession* of a side is the share of play_on cycles whose last kick was
  by that side;
* a *pass* is a kick followed by the next kick of a teammate (a *completed*
  pass) or of an opponent (an *intercepted* one);
* a *shot* is a kick after which the ball, moving freely with the ball decay,
  would cross the opponent's goal line between the posts;
* *set plays* count entries into kick_in, corner_kick, goal_kick, free_kick and
  indirect_free_kick modes per side; *fouls* entries into foul_charge modes;
  *offsides* entries into offside modes; *cards* the yellow and red cards shown.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from domains.soccer.server.field import PITCH_HALF_LENGTH, PlayMode
from domains.soccer.server.state import BALL, KICK, N_TEAM, GameState

SET_PLAYS = ("kick_in", "corner_kick", "goal_kick", "free_kick", "indirect_free_kick")


class GameStats:
    """Accumulates the statistics of one game; :meth:`observe` once per step."""

    def __init__(self, ball_decay: float, goal_width: float) -> None:
        self.decay = ball_decay
        self.goal_half = goal_width / 2
        self.counts: Counter[str] = Counter()
        self.last_kicker = -1
        self.last_mode = PlayMode.before_kick_off

    def observe(self, s: GameState) -> None:
        """Read one cycle (call after the step, before the state bits are reset)."""
        c = self.counts
        mode = s.play_mode
        if mode != self.last_mode:
            name = mode.name
            for base in SET_PLAYS:
                if name in (f"{base}_l", f"{base}_r"):
                    c[f"set_plays_{name[-1]}"] += 1
                    c[f"{base}_{name[-1]}"] += 1
            if name.startswith("foul_charge_"):
                c[f"fouls_{name[-1]}"] += 1
            if name.startswith("offside_"):
                c[f"offsides_{name[-1]}"] += 1
            self.last_mode = mode
        kickers = np.flatnonzero(s.flags[:22] & KICK)
        for k in kickers.tolist():
            side = "l" if k < N_TEAM else "r"
            prev = self.last_kicker
            if prev >= 0 and prev != k:
                same = (prev < N_TEAM) == (k < N_TEAM)
                passer = "l" if prev < N_TEAM else "r"
                c[f"passes_{passer}" if same else f"intercepted_{passer}"] += 1
            self.last_kicker = k
            if self._is_shot(s, side):
                c[f"shots_{side}"] += 1
        if mode == PlayMode.play_on and self.last_kicker >= 0:
            c["possession_cycles_l" if self.last_kicker < N_TEAM else "possession_cycles_r"] += 1

    def _is_shot(self, s: GameState, side: str) -> bool:
        (x, y), (vx, vy) = s.pos[BALL], s.vel[BALL]
        goal_x = PITCH_HALF_LENGTH if side == "l" else -PITCH_HALF_LENGTH
        if (goal_x - x) * vx <= 0:
            return False
        # The ball travels at most |v| / (1 - decay) more; it reaches the goal line if that is enough.
        reach = np.hypot(vx, vy) / (1.0 - self.decay) if self.decay < 1 else np.inf
        t = (goal_x - x) / vx
        if np.hypot(goal_x - x, vy * t) > reach:
            return False
        return abs(y + vy * t) <= self.goal_half

    def summary(self, s: GameState) -> dict[str, Any]:
        """The statistics as JSON data."""
        c = self.counts
        total = c["possession_cycles_l"] + c["possession_cycles_r"]
        out: dict[str, Any] = {
            "score_l": int(s.score[0]),
            "score_r": int(s.score[1]),
            "goal_diff_l": int(s.score[0] - s.score[1]),  # the left team's goal difference
            "possession_l": round(c["possession_cycles_l"] / total, 4) if total else 0.0,
            "possession_r": round(c["possession_cycles_r"] / total, 4) if total else 0.0,
        }
        for key in ("shots", "passes", "intercepted", "set_plays", "fouls", "offsides",
                    *SET_PLAYS):
            for side in "lr":
                out[f"{key}_{side}"] = int(c[f"{key}_{side}"])
        out["yellow_cards_l"] = int(s.yellow[:N_TEAM].sum())
        out["yellow_cards_r"] = int(s.yellow[N_TEAM:].sum())
        out["red_cards_l"] = int(s.red[:N_TEAM].sum())
        out["red_cards_r"] = int(s.red[N_TEAM:].sum())
        return out
