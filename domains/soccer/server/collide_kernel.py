"""The collision rounds of ``Stadium::collisions`` compiled with numba (the game's hot loop).

In set plays the chasing players crowd the ball and the 9.15 m circle, and
the referee's clearing calls ``collisions()`` up to 10 times a step, each
up to 10 rounds: tens of rounds a step.  In numpy and Python a round costs
about 20 us (a 23 x 23 detection, then each overlapping pair in Python);
compiled, the ten rounds together cost about a microsecond.

:func:`collide_rounds` is exactly the Python rounds of
:meth:`~domains.soccer.server.collisions.Collisions._collide`, operation for
operation, including how CPython does complex arithmetic with a real
operand (``z * f`` is ``(x*f - y*0.0, x*0.0 + y*f)``, ``z / n`` divides
``x + y*0.0`` and ``y - x*0.0``), so positions come out bit for bit the same.
What it cannot do is draw random numbers (two objects on the same spot are
separated at a random angle): it stops before such a round and the caller
finishes in Python.  It also does not call the referee: it reports which
players touched the ball in which round, and the positions each round
started from, for the caller to tell the referee as the server does.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from domains.soccer.server.field import EPS
from domains.soccer.server.state import BALL, PLAYER_COLLIDE

N = BALL + 1  # objects: the players, then the ball


@njit(cache=True)
def _times(x: float, y: float, f: float) -> tuple[float, float]:
    # CPython's complex * float: the float becomes complex(f, 0.0)
    return x * f - y * 0.0, x * 0.0 + y * f


@njit(cache=True)
def _divide(x: float, y: float, d: float) -> tuple[float, float]:
    # CPython's complex / real d (d > 0): Smith's division with ratio 0.0
    ratio = 0.0 / d
    denom = d + 0.0 * ratio
    return (x + y * ratio) / denom, (y - x * ratio) / denom


@njit(cache=True)
def _separate(ax: float, ay: float, bx: float, by: float, sum_size: float
              ) -> tuple[bool, float, float, float, float]:
    """``calcCollisionPos``; (False, ...) when the pair coincides (a random angle is needed)."""
    mx, my = _divide(ax + bx, ay + by, 2.0)
    max_, may = ax - mx, ay - my
    mbx, mby = bx - mx, by - my
    half = sum_size / 2.0 + EPS
    ra = np.sqrt(max_ * max_ + may * may)
    rb = np.sqrt(mbx * mbx + mby * mby)
    if (ax == bx and ay == by) or (ra < EPS and rb < EPS):
        return False, 0.0, 0.0, 0.0, 0.0
    max_, may = _times(max_, may, half / (ra if ra > EPS else EPS))
    mbx, mby = _times(mbx, mby, half / (rb if rb > EPS else EPS))
    apx, apy, bpx, bpy = mx + max_, my + may, mx + mbx, my + mby
    limit = sum_size * sum_size
    for _ in range(10):
        gx, gy = apx - bpx, apy - bpy
        if gx * gx + gy * gy >= limit:
            break
        max_, may = _times(max_, may, 1.0001)
        mbx, mby = _times(mbx, mby, 1.0001)
        apx, apy, bpx, bpy = mx + max_, my + may, mx + mbx, my + mby
    return True, apx, apy, bpx, bpy


@njit(cache=True)
def collide_rounds(pos: np.ndarray, vel: np.ndarray, flags: np.ndarray, limit2: np.ndarray,
                   size: np.ndarray, play_on: bool, catcher: int, xy: np.ndarray,
                   start: np.ndarray, touches: np.ndarray, marks: np.ndarray) -> tuple[int, int]:
    """Up to 10 collision rounds from ``pos`` (23, 2), the result in ``xy``.

    When all rounds were done and nobody touched the ball (the referee has nothing
    to hear), the result is also applied: ``pos = xy``, ``vel *= -0.1`` for every
    object that collided, ``flags |= PLAYER_COLLIDE`` for players that collided
    with players.  Otherwise the caller applies it.

    ``limit2[i, j]`` is the squared touching distance of players ``i < j``
    (column 22: player ``i`` and the ball), -1 where there is no pair; the
    ball catcher (-1: none) does not collide with the ball.  Fills
    ``start[r]`` with the positions round ``r`` started from, ``touches[k]``
    with (round, player) of each ball touch in order, ``marks[0]`` for every
    object that moved and ``marks[1]`` for players that collided with players.
    Returns (rounds done, touches); rounds done is ``-(rounds done) - 1``
    when the next round needs a random draw (it is left undone).
    """
    xy[:, :] = pos
    marks[:, :] = False
    collided = marks[0]
    pushed = marks[1]
    tx = np.zeros(N)
    ty = np.zeros(N)
    count = np.zeros(N, dtype=np.int64)
    pa = np.empty(N * N, dtype=np.int64)
    pb = np.empty(N * N, dtype=np.int64)
    balls = np.empty(N, dtype=np.int64)
    n_touches = 0
    for r in range(10):
        n_pairs = 0
        n_balls = 0
        for i in range(N - 1):
            xi, yi = xy[i, 0], xy[i, 1]
            moved_i = r == 0 or count[i] > 0
            for j in range(i + 1, N):
                # after the first round, only pairs with an object that moved can overlap
                # (the others were apart in the last round and still are)
                if not (moved_i or count[j] > 0):
                    continue
                gx, gy = xi - xy[j, 0], yi - xy[j, 1]
                if gx * gx + gy * gy < limit2[i, j]:
                    if j != BALL:
                        pa[n_pairs] = i
                        pb[n_pairs] = j
                        n_pairs += 1
                    elif i != catcher:
                        balls[n_balls] = i
                        n_balls += 1
        if n_pairs == 0 and n_balls == 0:
            break
        tx[:] = 0.0
        ty[:] = 0.0
        count[:] = 0  # from here: this round's proposals per object
        bx, by = xy[BALL, 0], xy[BALL, 1]
        for k in range(n_balls):
            i = balls[k]
            px, py = xy[i, 0], xy[i, 1]
            if play_on:
                ok, nbx, nby, npx, npy = _separate(bx, by, px, py, size[BALL] + size[i])
                if not ok:
                    return -r - 1, n_touches
            else:  # the ball stays; the player is pushed off it
                dx, dy = px - bx, py - by
                if dx == 0.0 and dy == 0.0:
                    return -r - 1, n_touches
                length = np.sqrt(dx * dx + dy * dy)
                fx, fy = _times(dx, dy, (size[BALL] + size[i] + EPS) / max(length, EPS))
                nbx, nby, npx, npy = bx, by, bx + fx, by + fy
            tx[BALL] += nbx
            ty[BALL] += nby
            tx[i] += npx
            ty[i] += npy
            count[BALL] += 1
            count[i] += 1
        for k in range(n_pairs):
            a, b = pa[k], pb[k]
            ok, nax, nay, nbx, nby = _separate(xy[a, 0], xy[a, 1], xy[b, 0], xy[b, 1],
                                               size[a] + size[b])
            if not ok:
                return -r - 1, n_touches
            tx[a] += nax
            ty[a] += nay
            tx[b] += nbx
            ty[b] += nby
            count[a] += 1
            count[b] += 1
        # the round is complete: record it and move
        start[r, :, :] = xy
        for k in range(n_balls):
            touches[n_touches, 0] = r
            touches[n_touches, 1] = balls[k]
            n_touches += 1
        for k in range(n_pairs):
            pushed[pa[k]] = True
            pushed[pb[k]] = True
        for k in range(N):
            if count[k]:
                xy[k, 0], xy[k, 1] = _divide(tx[k], ty[k], float(count[k]))
                collided[k] = True
    else:
        r = 10
    if n_touches == 0 and r > 0:
        pos[:, :] = xy
        for k in range(N):
            if collided[k]:
                vel[k, 0] = vel[k, 0] * -0.1
                vel[k, 1] = vel[k, 1] * -0.1
        for k in range(N - 1):
            if pushed[k]:
                flags[k] |= PLAYER_COLLIDE
    return r, n_touches


def buffers() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The output arrays :func:`collide_rounds` fills: xy, start, touches, marks."""
    return (np.empty((N, 2)), np.empty((10, N, 2)), np.empty((10 * N, 2), dtype=np.int64),
            np.zeros((2, N), dtype=np.bool_))


def warm_up() -> None:
    """Load (or compile) the kernel now, not at the game's first collision (about 0.3 s)."""
    collide_rounds(np.zeros((N, 2)), np.zeros((N, 2)), np.zeros(N - 1, dtype=np.int64),
                   np.full((N, N), -1.0), np.zeros(N), True, -1, *buffers())
