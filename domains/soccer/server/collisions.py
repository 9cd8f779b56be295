"""Collisions (``Stadium::collisions``): overlapping ball–player and player–player pairs separated.

The methods of :class:`Collisions` are those of
:class:`~domains.soccer.server.physics.Physics` that resolve overlaps, after
motion (``inc_movable_objects``), after a player's move before kick-off, a
goalie's catch, and when the referee places players.  Detection and the
new positions are computed for all pairs at once (positions as complex
numbers); the referee hears ``ball_touched`` for each player touching the
ball, in player order.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from domains.soccer.server.angles import normalize
from domains.soccer.server.field import EPS, PlayMode
from domains.soccer.server.state import (
    BALL,
    BALL_COLLIDE,
    BALL_TO_PLAYER,
    N_PLAYERS,
    PLAYER_COLLIDE,
    GameState,
)

if TYPE_CHECKING:
    from domains.soccer.server.physics import TouchHooks

#: the strict upper triangle of the player pairs (i < j), the server's collision loop order
_UPPER = np.triu(np.ones((N_PLAYERS, N_PLAYERS), dtype=bool), 1)


class Collisions:
    """Collision handling of :class:`~domains.soccer.server.physics.Physics` (see the module docstring)."""

    state: GameState
    hooks: TouchHooks
    _size: np.ndarray
    _limits_key: bytes
    _limits: tuple[np.ndarray, np.ndarray]

    if TYPE_CHECKING:  # provided by Physics and CommandEffects

        def _refresh_constants(self) -> None: ...
        def _z(self, arr: np.ndarray) -> np.ndarray: ...
        def _uniform(self, lo: float, hi: float) -> float: ...

    def collisions(self) -> None:
        """``Stadium::collisions``: separate overlapping ball–player and player–player pairs.

        Up to 10 rounds; in each, every overlapping pair (found on the
        positions at the start of the round) proposes new positions and each
        object moves to the mean of its proposals.  Ball–player: the player
        holding the ball is exempt; the referee hears ``ball_touched``; in
        play_on both move apart from the midpoint, otherwise only the player
        is pushed off the ball.  Every object that collided ends with
        ``vel *= -0.1``.
        """
        self._refresh_constants()
        self._collide()

    def _collide(self) -> None:
        s = self.state
        size = self._size
        zpos = self._z(s.pos)
        players = zpos[:N_PLAYERS]
        ball_limit, pair_limit = self._collision_limits()
        if s.ball_catcher >= 0:
            ball_limit = ball_limit.copy()
            ball_limit[s.ball_catcher] = -1.0
        collided = None
        for _ in range(10):
            ball_hit = np.abs(players - zpos[BALL]) < ball_limit
            pair_hit = np.abs(players[:, None] - players[None, :]) < pair_limit
            any_ball, any_pair = ball_hit.any(), pair_hit.any()
            if not any_ball and not any_pair:
                break
            if collided is None:
                collided = np.zeros(23, dtype=bool)
            total = np.zeros(23, dtype=np.complex128)
            count = np.zeros(23)
            if any_ball:
                hit = np.flatnonzero(ball_hit)
                s.flags[hit] |= BALL_TO_PLAYER | BALL_COLLIDE
                for i in hit.tolist():
                    self.hooks.ball_touched(i)
                ball = zpos[BALL]
                if s.play_mode == PlayMode.play_on:
                    ball_new, player_new = self._separate_pairs(np.full(hit.size, BALL), hit)
                    total[BALL] += ball_new.sum()
                else:  # only the player is pushed off the ball, which stays (but counts as collided)
                    b2p = zpos[hit] - ball
                    for k in np.flatnonzero(b2p == 0).tolist():
                        b2p[k] = np.exp(1j * self._uniform(-math.pi, math.pi))
                    player_new = ball + b2p * ((size[BALL] + size[hit] + EPS) / np.maximum(np.abs(b2p), EPS))
                    total[BALL] += ball * hit.size
                count[BALL] += hit.size
                total[hit] += player_new
                count[hit] += 1
            if any_pair:
                first, second = np.nonzero(pair_hit)
                s.flags[first] |= PLAYER_COLLIDE
                s.flags[second] |= PLAYER_COLLIDE
                a_new, b_new = self._separate_pairs(first, second)
                who = np.concatenate([first, second])
                where = np.concatenate([a_new, b_new])
                total[:N_PLAYERS] += np.bincount(who, where.real, N_PLAYERS)
                total[:N_PLAYERS] += 1j * np.bincount(who, where.imag, N_PLAYERS)
                count[:N_PLAYERS] += np.bincount(who, minlength=N_PLAYERS)
            moved = count > 0
            zpos[moved] = total[moved] / count[moved]
            collided |= moved
        if collided is not None:
            s.vel[collided] *= -0.1

    def _collision_limits(self) -> tuple[np.ndarray, np.ndarray]:
        """Touching distances ball–player (22,) and player–player (22, 22; i < j), -1 where no pair.

        Cached until the enabled players or their sizes change.
        """
        s = self.state
        key = s.enabled.tobytes() + self._size.tobytes()
        if key != self._limits_key:
            on, size = s.enabled, self._size
            self._limits = (
                np.where(on, size[BALL] + size[:N_PLAYERS], -1.0),
                np.where(_UPPER & on[:, None] & on[None, :],
                         size[:N_PLAYERS, None] + size[None, :N_PLAYERS], -1.0),
            )
            self._limits_key = key
        return self._limits

    def _separate_pairs(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``Stadium::calcCollisionPos`` for the pairs (a[k], b[k]) at once (complex positions).

        Each pair is placed (sum of sizes)/2 + EPS either side of its midpoint
        (at a random angle if they coincide), then pushed apart by 0.01 % steps
        (at most 10) while rounding still leaves them overlapping.
        """
        zpos, size = self._z(self.state.pos), self._size
        pa, pb = zpos[a], zpos[b]
        mid = (pa + pb) / 2.0
        ma, mb = pa - mid, pb - mid
        sum_size = size[a] + size[b]
        half = sum_size / 2.0 + EPS
        ra, rb = np.abs(ma), np.abs(mb)
        ma *= half / np.maximum(ra, EPS)
        mb *= half / np.maximum(rb, EPS)
        same = (pa == pb) | ((ra < EPS) & (rb < EPS))
        for k in np.flatnonzero(same).tolist():
            ang = self._uniform(-math.pi, math.pi)
            ma[k] = half[k] * np.exp(1j * ang)
            mb[k] = half[k] * np.exp(1j * normalize(ang + math.pi))
        apos, bpos = mid + ma, mid + mb
        limit = sum_size * sum_size
        for _ in range(10):
            gap = apos - bpos
            short = gap.real * gap.real + gap.imag * gap.imag < limit
            if not short.any():
                break
            ma = np.where(short, ma * 1.0001, ma)
            mb = np.where(short, mb * 1.0001, mb)
            apos, bpos = mid + ma, mid + mb
        return apos, bpos
