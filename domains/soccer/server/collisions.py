"""Collisions (``Stadium::collisions``): overlapping ball–player and player–player pairs separated.

The methods of :class:`Collisions` are those of
:class:`~domains.soccer.server.physics.Physics` that resolve overlaps, after
motion (``inc_movable_objects``), after a player's move before kick-off, a
goalie's catch, and when the referee places players.  The rounds run
compiled (:func:`~domains.soccer.server.collide_kernel.collide_rounds`: in
set plays there are tens of rounds a step) until one needs a random draw,
the rest in Python; the referee hears ``ball_touched`` for each player
touching the ball, in player order.
"""

from __future__ import annotations

import cmath
import math
from typing import TYPE_CHECKING

import numpy as np

from domains.soccer.server import collide_kernel
from domains.soccer.server.angles import normalize
from domains.soccer.server.collide_kernel import collide_rounds
from domains.soccer.server.field import EPS, PlayMode
from domains.soccer.server.state import (
    BALL,
    BALL_COLLIDE,
    BALL_TO_PLAYER,
    N_PLAYERS,
    PLAYER_COLLIDE,
    T_SIZE,
    GameState,
)

if TYPE_CHECKING:
    from domains.soccer.server.physics import TouchHooks

collide_kernel.warm_up()

#: the strict upper triangle of the player pairs (i < j), the server's collision loop order
_UPPER = np.triu(np.ones((N_PLAYERS, N_PLAYERS), dtype=bool), 1)


class Collisions:
    """Collision handling of :class:`~domains.soccer.server.physics.Physics` (see the module docstring)."""

    state: GameState
    hooks: TouchHooks
    #: rounds run compiled (:mod:`~domains.soccer.server.collide_kernel`); False: all in
    #: Python (the tests compare the two bit for bit)
    compiled: bool = True
    _size: np.ndarray
    _buffers: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # collide_rounds' outputs
    _limits_key: bytes
    _limits: np.ndarray

    if TYPE_CHECKING:  # provided by Physics and CommandEffects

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
        self._size[:N_PLAYERS] = self.state.ptype[:, T_SIZE]  # types change at substitutions
        self._collide()

    def _collide(self) -> None:
        # The rounds run compiled (collide_kernel) up to a round that needs a random draw;
        # that round and the rest run here in Python, pair by pair in the server's order.
        s = self.state
        limit2 = self._collision_limits()
        play_on = s.play_mode == PlayMode.play_on
        if not self.compiled:
            marks = np.zeros((2, 23), dtype=bool)
            self._python_rounds(limit2, play_on, 10, marks[0], marks[1])
        else:
            xy, start, touches, marks = self._buffers
            done, n_touches = collide_rounds(s.pos, s.vel, s.flags, limit2, self._size, play_on,
                                             s.ball_catcher, xy, start, touches, marks)
            if done >= 0 and n_touches == 0:
                return  # nothing collided, or the kernel applied the result
            # the referee hears each touch as the server tells it: in player order, while
            # the positions are those the round started from
            last = -1
            for r, i in touches[:n_touches].tolist():
                if r != last:
                    s.pos[:] = start[r]
                    last = r
                s.flags[i] |= BALL_TO_PLAYER | BALL_COLLIDE
                self.hooks.ball_touched(i)
            s.pos[:] = xy
            if done < 0:
                self._python_rounds(limit2, play_on, 10 + done + 1, marks[0], marks[1])
        collided, pushed = marks
        # (x * 1.0 is x: one multiplication instead of a masked update)
        s.vel *= np.where(collided, -0.1, 1.0)[:, None]
        s.flags |= pushed[:N_PLAYERS] * PLAYER_COLLIDE

    def _python_rounds(self, limit2: np.ndarray, play_on: bool, rounds: int,
                       collided: np.ndarray, pushed: np.ndarray) -> None:
        """Up to ``rounds`` collision rounds in Python (the same as the compiled ones, with the
        random separation of coinciding objects); marks ``collided`` and ``pushed``."""
        # Detection is one numpy comparison over all 23 x 23 pairs (squared distances, as the
        # server's distance2 < (size + size)^2); the pairs that overlap are resolved in the
        # server's order: ball-player pairs by player, then player pairs (i < j), each pair's
        # proposals added to both objects, whose new position is their mean.
        s = self.state
        if s.ball_catcher >= 0:
            limit2 = limit2.copy()
            limit2[s.ball_catcher, BALL] = -1.0
        zpos = self._z(s.pos)
        size = self._size.tolist()
        column = zpos[:, None]
        for _ in range(rounds):
            gap = column - zpos
            first, second = np.nonzero(gap.real * gap.real + gap.imag * gap.imag < limit2)
            if not first.size:
                break
            pos = zpos.tolist()
            total = [0j] * 23
            count = [0] * 23
            between = []
            for i, j in zip(first.tolist(), second.tolist(), strict=True):
                if j == BALL:
                    self._touch_ball(pos, size, i, play_on, total, count)
                else:
                    between.append((i, j))
            for a, b in between:
                apos, bpos = self._separate(pos, size, a, b)
                total[a] += apos
                total[b] += bpos
                count[a] += 1
                count[b] += 1
                pushed[a] = pushed[b] = True
            for k, n in enumerate(count):
                if n:
                    pos[k] = total[k] / n
                    collided[k] = True
            zpos[:] = pos

    def _touch_ball(self, pos: list[complex], size: list[float], i: int, play_on: bool,
                    total: list[complex], count: list[int]) -> None:
        """Player ``i`` on the ball: both apart in play_on, else only the player pushed off it."""
        s = self.state
        s.flags[i] |= BALL_TO_PLAYER | BALL_COLLIDE
        self.hooks.ball_touched(i)
        ball = pos[BALL]
        if play_on:
            ball_new, player_new = self._separate(pos, size, BALL, i)
        else:  # the ball stays (but counts as collided)
            b2p = pos[i] - ball
            if b2p == 0:
                b2p = cmath.exp(1j * self._uniform(-math.pi, math.pi))
            length = math.sqrt(b2p.real * b2p.real + b2p.imag * b2p.imag)
            ball_new, player_new = ball, ball + b2p * ((size[BALL] + size[i] + EPS) / max(length, EPS))
        total[BALL] += ball_new
        total[i] += player_new
        count[BALL] += 1
        count[i] += 1

    def _collision_limits(self) -> np.ndarray:
        """Squared touching distances (23, 23): players i < j, player i and the ball in column 22.

        -1 where no pair (the lower triangle, disabled players); cached until the
        enabled players or their sizes change.
        """
        s = self.state
        key = s.enabled.tobytes() + self._size.tobytes()
        if key != self._limits_key:
            on, size = s.enabled, self._size
            limits = np.full((23, 23), -1.0)
            limits[:N_PLAYERS, :N_PLAYERS] = np.where(
                _UPPER & on[:, None] & on[None, :],
                (size[:N_PLAYERS, None] + size[None, :N_PLAYERS]) ** 2, -1.0)
            limits[:N_PLAYERS, BALL] = np.where(on, (size[BALL] + size[:N_PLAYERS]) ** 2, -1.0)
            self._limits = limits
            self._limits_key = key
        return self._limits

    def _separate(self, pos: list[complex], size: list[float], a: int, b: int
                  ) -> tuple[complex, complex]:
        """``Stadium::calcCollisionPos`` for the pair (a, b): their new positions.

        The pair is placed (sum of sizes)/2 + EPS either side of its midpoint
        (at a random angle if they coincide), then pushed apart by 0.01 % steps
        (at most 10) while rounding still leaves them overlapping.
        """
        pa, pb = pos[a], pos[b]
        mid = (pa + pb) / 2.0
        ma, mb = pa - mid, pb - mid
        sum_size = size[a] + size[b]
        half = sum_size / 2.0 + EPS
        # lengths as the server's PVector::r(), sqrt(x*x + y*y)
        ra = math.sqrt(ma.real * ma.real + ma.imag * ma.imag)
        rb = math.sqrt(mb.real * mb.real + mb.imag * mb.imag)
        ma *= half / max(ra, EPS)
        mb *= half / max(rb, EPS)
        if pa == pb or (ra < EPS and rb < EPS):
            ang = self._uniform(-math.pi, math.pi)
            ma = half * cmath.exp(1j * ang)
            mb = half * cmath.exp(1j * normalize(ang + math.pi))
        apos, bpos = mid + ma, mid + mb
        limit = sum_size * sum_size
        for _ in range(10):
            gap = apos - bpos
            if gap.real * gap.real + gap.imag * gap.imag >= limit:
                break
            ma *= 1.0001
            mb *= 1.0001
            apos, bpos = mid + ma, mid + mb
        return apos, bpos
