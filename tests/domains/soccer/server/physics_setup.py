"""Shared set-up for the physics tests: a game state with default-type players, noise off."""

from __future__ import annotations

from typing import Any

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.server.hetero import default_type
from domains.soccer.server.physics import Physics
from domains.soccer.server.state import GameState

#: noise off: no motion/turn noise, no kick/tackle noise (kick_rand is the default type's)
QUIET = {"player_rand": 0.0, "ball_rand": 0.0, "kick_rand": 0.0}


class RecordingHooks:
    """TouchHooks that record every call as (name, args...)."""

    def __init__(self) -> None:
        self.calls: list[tuple[Any, ...]] = []
        self.on_caught: Any = None
        self.accel_r: list[float] = []

    def ball_touched(self, i: int) -> None:
        self.calls.append(("ball_touched", i))

    def kick_taken(self, i: int, accel_r: float) -> None:
        self.calls.append(("kick_taken", i))
        self.accel_r.append(accel_r)

    def failed_kick(self, i: int) -> None:
        self.calls.append(("failed_kick", i))

    def tackle_taken(self, i: int, foul: bool, accel_r: float) -> None:
        self.calls.append(("tackle_taken", i, foul))
        self.accel_r.append(accel_r)

    def failed_tackle(self, i: int, foul: bool) -> None:
        self.calls.append(("failed_tackle", i, foul))

    def ball_caught(self, i: int) -> None:
        self.calls.append(("ball_caught", i))
        if self.on_caught is not None:
            self.on_caught(i)

    def ball_punched(self, i: int) -> None:
        self.calls.append(("ball_punched", i))

    def names(self) -> list[str]:
        return [c[0] for c in self.calls]


def make(players: tuple[int, ...] = (0,), *, noise: bool = False, seed: int = 0,
         mode: str = "play_on", **params: Any) -> tuple[Physics, GameState, RecordingHooks]:
    """Physics on a fresh state with ``players`` enabled (far apart, off the field's top edge)."""
    from domains.soccer.server.field import PlayMode

    p = ServerParams(**({} if noise else QUIET), **params)
    s = GameState()
    s.ptype[:] = default_type(p).type_row()
    s.play_mode = PlayMode[mode]
    for k, i in enumerate(players):
        s.enabled[i] = True
        s.pos[i] = (-40.0 + 5.0 * k, 20.0)
    s.pos[22] = (0.0, 30.0)
    hooks = RecordingHooks()
    return Physics(p, s, np.random.default_rng(seed), hooks), s, hooks


def step(ph: Physics) -> None:
    """The physics parts of one play_on step, in Stadium::step order (no referee)."""
    ph.apply_legs()
    ph.reset_command_flags()
    ph.inc_movable_objects()
    ph.update_stamina()
    ph.reset_state_flags()
