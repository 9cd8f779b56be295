"""How far a player can run and where a kicked ball goes, from the server's parameters.

The movement models of :mod:`coach.opponents.models` never hard-code a
speed: every distance comes from :class:`PlayerDynamics`, built from the
server parameters (:class:`domains.soccer.params.ServerParams`) or from a
heterogeneous player type (anything with the ``player_type`` field names,
e.g. the :class:`~domains.soccer.server.hetero.HeteroType` records of an
rcg log).  The per-cycle update is the server's (``MPObject::_inc``): the
dash's acceleration ``max_dash_power * dash_power_rate * effort`` is capped
at ``player_accel_max``, added to the velocity, the speed is capped at
``player_speed_max``, the position moves by the velocity and the velocity
decays by ``player_decay``.  A ball moves by its velocity and decays by
``ball_decay`` each cycle, its speed capped at ``ball_speed_max``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from domains.soccer.params import ServerParams

#: Cycles a player keeps doing what it did before it reacts to a kick: it hears the new
#: play mode in the next cycle's sensation, so the commands it sent for the kick's cycle
#: are the old situation's (the protocol's sense-act delay).
REACTION_CYCLES = 1


@dataclass(frozen=True)
class PlayerDynamics:
    """The parameters of a player's straight-line run at full power.

    ``accel`` is the acceleration of a full-power dash (already capped at
    ``player_accel_max``), ``speed_max`` the speed cap, ``decay`` the
    per-cycle velocity decay.
    """

    accel: float
    speed_max: float
    decay: float

    @classmethod
    def from_params(cls, params: ServerParams | None = None, player_type: Any = None
                    ) -> PlayerDynamics:
        """The dynamics of a default player (``params``), or of ``player_type`` under ``params``.

        ``player_type`` is any object with ``player_speed_max``,
        ``player_decay``, ``dash_power_rate`` and ``effort_max`` attributes
        (a heterogeneous type as an rcg log lists it); without it the
        server parameters' defaults are used (type 0, ``effort_init``).
        """
        p = params if params is not None else ServerParams()
        if player_type is None:
            rate, effort, speed_max, decay = (p.dash_power_rate, p.effort_init,
                                              p.player_speed_max, p.player_decay)
        else:
            t = player_type
            rate, effort, speed_max, decay = (t.dash_power_rate, t.effort_max,
                                              t.player_speed_max, t.player_decay)
        accel = min(p.max_dash_power * rate * effort, p.player_accel_max)
        if accel <= 0.0 or speed_max <= 0.0 or not 0.0 <= decay < 1.0:
            raise ValueError(f"player dynamics: accel {accel}, speed_max {speed_max} and decay "
                             f"{decay} do not let a player run")
        return cls(float(accel), float(speed_max), float(decay))

    def steps(self, cycles: int, initial_speed: float = 0.0) -> np.ndarray:
        """The distance covered in each of ``cycles`` cycles of full-power dashes straight ahead.

        ``initial_speed`` is the speed along the run before the first dash
        (0 for a player standing, as at a set play).  Entry ``k`` is the
        distance moved in cycle ``k + 1``; the array is non-decreasing from
        rest and tends to the real top speed
        ``min(speed_max, accel / (1 - decay))``.
        """
        if cycles < 0:
            raise ValueError(f"cycles must be >= 0, got {cycles}")
        out = np.empty(cycles)
        v = float(initial_speed)
        for k in range(cycles):
            v = min(v + self.accel, self.speed_max)
            out[k] = v
            v *= self.decay
        return out

    def carry(self, velocity: Any, cycles: int, reaction: int = REACTION_CYCLES) -> np.ndarray:
        """How far a player's motion at the start carries it in ``cycles`` cycles, (..., 2).

        ``velocity`` (..., 2) is its velocity as the server reports it (after
        the cycle's decay).  For the first ``reaction`` cycles it keeps moving
        as it was (a steady run: ``velocity / decay`` a cycle), since it acts
        on the new situation only once it has sensed it; then it coasts, the
        velocity decaying each cycle.  The player's own dashes after that add
        to this by the linearity of the server's update (speed caps aside).
        A player standing still carries nothing.
        """
        if cycles < 0 or reaction < 0:
            raise ValueError(f"cycles and reaction must be >= 0, got {cycles} and {reaction}")
        v = np.asarray(velocity, dtype=float)
        steady = min(reaction, cycles)
        coast = (1.0 - self.decay ** (cycles - steady)) / (1.0 - self.decay)
        run = steady / self.decay if self.decay > 0 else 0.0
        return v * (run + coast)

    def reach(self, cycles: int, initial_speed: float = 0.0) -> float:
        """The farthest a player can be from where it started after ``cycles`` cycles.

        A straight run at full power is the fastest way anywhere, so every
        reachable point lies within this distance of the start.
        """
        return float(self.steps(cycles, initial_speed).sum())


def ball_path(start: Any, velocity: Any, cycles: int, params: ServerParams | None = None
              ) -> np.ndarray:
    """The ball's positions at cycles ``0..cycles`` after it leaves ``start`` with ``velocity``.

    Shape ``(cycles + 1, 2)``; row 0 is ``start``.  The speed is capped at
    ``ball_speed_max`` and decays by ``ball_decay`` per cycle (no noise, no
    wind, no players in the way: the path the kicker means).
    """
    p = params if params is not None else ServerParams()
    pos = np.asarray(start, dtype=float).reshape(2)
    vel = np.asarray(velocity, dtype=float).reshape(2)
    speed = float(np.hypot(*vel))
    if speed > p.ball_speed_max:
        vel = vel * (p.ball_speed_max / speed)
    decay = p.ball_decay ** np.arange(cycles)
    moves = vel[None, :] * decay[:, None]
    return np.vstack([pos, pos + np.cumsum(moves, axis=0)])


def kick_velocity(start: Any, target: Any, cycles: int, params: ServerParams | None = None
                  ) -> np.ndarray:
    """The velocity that brings a ball from ``start`` to ``target`` in ``cycles`` cycles.

    Under the decay ``ball_decay`` the ball covers
    ``|v| (1 - decay**cycles) / (1 - decay)``; the speed is capped at
    ``ball_speed_max``, so a target too far for ``cycles`` is not reached.
    """
    if cycles < 1:
        raise ValueError(f"cycles must be >= 1, got {cycles}")
    p = params if params is not None else ServerParams()
    d = np.asarray(target, dtype=float) - np.asarray(start, dtype=float)
    factor = (1.0 - p.ball_decay**cycles) / (1.0 - p.ball_decay)
    vel = d / factor
    speed = float(np.hypot(*vel))
    if speed > p.ball_speed_max:
        vel *= p.ball_speed_max / speed
    return vel
