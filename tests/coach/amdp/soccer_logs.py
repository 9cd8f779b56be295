"""Real .rcg v6 files, written by the domain's RcgWriter from cheap scripted state sequences.

Used by the soccer AMDP tests (games of known structure) and by the benchmark (full-length
games: a seeded random play of 6000 cycles written cycle by cycle, as the server writes
its log, and read back by the coach with the domain's reader).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np

from domains.soccer.params import PlayerParams, ServerParams
from domains.soccer.rcg import RcgWriter
from domains.soccer.server.field import PlayMode
from domains.soccer.server.hetero import generate_types_from_seed
from domains.soccer.server.state import STAND, GameState

SP = ServerParams()
PP = PlayerParams(random_seed=1)
TYPES = generate_types_from_seed(SP, PP, 1)
START = datetime(2026, 1, 1, 12, 0, 0)
#: where players not on the ball stand: off the pitch beyond the far touch line
PARKED = np.stack([np.linspace(-50, 50, 22), np.full(22, 39.0)], axis=1)


@dataclass(frozen=True)
class Leg:
    """``cycles`` cycles in ``mode`` with the ball moving from ``start`` to ``end``
    (left-team frame), at the feet of player ``holder`` (0-10 left, 11-21 right, None: loose)."""

    mode: str
    cycles: int
    start: tuple[float, float]
    end: tuple[float, float]
    holder: int | None = None


def _state(names: tuple[str, str]) -> GameState:
    s = GameState()
    s.team_names = list(names)
    s.enabled[:] = True
    s.flags[:] = STAND
    s.pos[:22] = PARKED
    return s


def write_game(directory: Path, legs: Iterable[Leg], names: tuple[str, str] = ("ours", "them"),
               name: str = "game") -> Path:
    """Write the game the legs describe; a ``goal_l``/``goal_r`` leg also counts the goal."""
    directory.mkdir(parents=True, exist_ok=True)
    sp = SP.changed(game_log_fixed=True, game_log_fixed_name=name)
    w = RcgWriter(directory, sp, PP, TYPES, start_time=START)
    s = _state(names)
    t = 1
    for leg in legs:
        mode = PlayMode[leg.mode]
        if mode in (PlayMode.goal_l, PlayMode.goal_r):
            s.score[0 if mode == PlayMode.goal_l else 1] += 1
        for k in range(leg.cycles):
            f = k / max(leg.cycles - 1, 1)
            ball = (1 - f) * np.asarray(leg.start) + f * np.asarray(leg.end)
            s.time, s.play_mode = t, mode
            s.pos[:22] = PARKED
            s.pos[22] = ball
            if leg.holder is not None:
                s.pos[leg.holder] = ball + (0.5, 0.0)
            w.write_cycle(s)
            if mode == PlayMode.play_on:
                t += 1
    s.play_mode = PlayMode.time_over
    w.write_cycle(s)
    path = w.close(s)
    assert path is not None
    return path


def episode(path: Sequence[tuple[tuple[float, float], int]], goal: str,
            cycles: int = 8) -> list[Leg]:
    """A kick-off by the left team, then the ball from waypoint to waypoint, ``cycles``
    cycles per leg -- dribbled when the next waypoint's player is the same, passed (in
    flight, nobody near it) when not -- then ``goal`` (``goal_l`` or ``goal_r``)."""
    legs = [Leg("kick_off_l", 2, (0.0, 0.0), (0.0, 0.0), 0)]
    for (a, holder), (b, receiver) in zip(path, path[1:], strict=False):
        legs.append(Leg("play_on", cycles, a, b, holder if receiver == holder else None))
    last, holder = path[-1]
    legs.append(Leg("play_on", cycles, last, last, holder))
    legs.append(Leg(goal, 3, last, last, None))
    return legs


def random_full_game(directory: Path, seed: int, cycles: int = 6000) -> Path:
    """A full-length game (``cycles`` play_on cycles, two halves) of seeded random play:
    every player jitters about a formation spot, the ball goes from holder to holder (a
    dribble, a pass, a loss), now and then a goal and its kick-off.  The show lines are the
    server's, so reading it costs what reading a real game of that length costs."""
    rng = np.random.default_rng(seed)
    directory.mkdir(parents=True, exist_ok=True)
    sp = SP.changed(game_log_fixed=True, game_log_fixed_name=f"random{seed:03d}")
    w = RcgWriter(directory, sp, PP, TYPES, start_time=START)
    s = _state(("ours", "them"))
    home = np.concatenate([np.stack([np.linspace(-45, -5, 11), np.linspace(-25, 25, 11)], 1),
                           np.stack([np.linspace(45, 5, 11), np.linspace(25, -25, 11)], 1)])
    holder, ball, target = 9, np.zeros(2), None
    t, mode, pause = 1, PlayMode.kick_off_l, 2
    while t <= cycles:
        s.pos[:22] = home + rng.normal(0.0, 3.0, (22, 2))
        s.vel[:22] = rng.normal(0.0, 0.3, (22, 2))
        if mode in (PlayMode.goal_l, PlayMode.goal_r):
            pause -= 1
            if pause <= 0:
                mode, pause = (PlayMode.kick_off_r if mode == PlayMode.goal_l
                               else PlayMode.kick_off_l), 2
        elif mode != PlayMode.play_on:
            pause -= 1
            if pause <= 0:
                mode = PlayMode.play_on
        elif target is not None:  # the ball in flight toward ``target``'s player
            ball = ball + 0.3 * (s.pos[target] - ball)
            if np.hypot(*(s.pos[target] - ball)) < 1.0:
                holder, target = target, None
        else:
            r = rng.random()
            if r < 0.05:  # pass or lose it
                target = int(rng.integers(0, 22))
                holder = None
            elif r < 0.052:  # a goal
                scorer = 0 if holder is not None and holder < 11 else 1
                s.score[scorer] += 1
                mode, pause = (PlayMode.goal_l, PlayMode.goal_r)[scorer], 50
                ball, holder = np.zeros(2), (9 if scorer == 1 else 20)
        if holder is not None:
            s.pos[holder] = ball + rng.normal(0.0, 0.3, 2)
            ball = ball + rng.normal(0.0, 0.4, 2)
        ball = np.clip(ball, (-52.0, -33.5), (52.0, 33.5))
        s.pos[22] = ball
        s.time, s.play_mode = t, mode
        w.write_cycle(s)
        if mode == PlayMode.play_on:
            t += 1
    s.play_mode = PlayMode.time_over
    w.write_cycle(s)
    path = w.close(s)
    assert path is not None
    return path
