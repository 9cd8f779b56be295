"""Geometry the referees use: field areas, ball spots for restarts, and moving players.

These are the server's ``Referee`` helpers (``truncateToPitch``,
``moveOutOfPenalty``, ``crossGoalLine``, ``clearPlayersFromBall``, ...) and
the ``Stadium`` placement helpers (``placePlayersInField``), written over the
:class:`~domains.soccer.server.state.GameState` arrays.  Positions are
``(x, y)`` numpy arrays in server coordinates; ``side`` is ``LEFT`` (+1),
``RIGHT`` (-1) or ``NEUTRAL`` (0).

Detection is vectorised over the 22 players (it runs every cycle of a set
play); the rare offenders are then moved one by one in index order, as the
server loops over its players.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from domains.soccer.server.field import (
    CENTER_CIRCLE_R,
    EPS,
    GOAL_AREA_LENGTH,
    GOAL_AREA_WIDTH,
    GOAL_POST_RADIUS,
    PENALTY_AREA_LENGTH,
    PENALTY_AREA_WIDTH,
    PITCH_HALF_LENGTH,
    PITCH_HALF_WIDTH,
    PITCH_MARGIN,
    PlayMode,
)
from domains.soccer.server.state import BALL, LEFT, N_PLAYERS, RIGHT, SIDES, TYPE_FIELDS, GameState

NEUTRAL = 0
L, W = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
_SIZE = TYPE_FIELDS.index("player_size")
_KICKABLE_MARGIN = TYPE_FIELDS.index("kickable_margin")


def player_sizes(state: GameState) -> np.ndarray:
    """Each player's body radius (from its heterogeneous type), shape (22,)."""
    return state.ptype[:, _SIZE]


def kickable(state: GameState, ball_size: float) -> np.ndarray:
    """Mask of players who can kick the ball now (``Player::ballKickable``)."""
    area = state.ptype[:, _SIZE] + ball_size + state.ptype[:, _KICKABLE_MARGIN]
    d2 = ((state.pos[:N_PLAYERS] - state.pos[BALL]) ** 2).sum(axis=1)
    return d2 <= area * area


# --- ball spots -------------------------------------------------------------------------------


def truncate_to_pitch(pos: np.ndarray) -> np.ndarray:
    return np.array([min(max(pos[0], -L), L), min(max(pos[1], -W), W)])


def move_out_of_penalty(side: int, pos: np.ndarray) -> np.ndarray:
    """Out of the penalty area of ``side`` (both for NEUTRAL), to its front corner line."""
    x, y = float(pos[0]), float(pos[1])
    edge_x, half_w = L - PENALTY_AREA_LENGTH, PENALTY_AREA_WIDTH / 2
    if side != RIGHT and x <= -edge_x and abs(y) <= half_w:
        x = -edge_x + EPS
        y = half_w + EPS if y > 0 else -half_w - EPS
    if side != LEFT and x >= edge_x and abs(y) <= half_w:
        x = edge_x - EPS
        y = half_w + EPS if y > 0 else -half_w - EPS
    return np.array([x, y])


def move_out_of_goal_area(side: int, pos: np.ndarray) -> np.ndarray:
    """Out of the goal area of ``side`` (both for NEUTRAL), straight forward."""
    x, y = float(pos[0]), float(pos[1])
    edge_x, half_w = L - GOAL_AREA_LENGTH, GOAL_AREA_WIDTH / 2
    if side != RIGHT and x <= -edge_x and abs(y) <= half_w:
        x = -edge_x + EPS
    if side != LEFT and x >= edge_x and abs(y) <= half_w:
        x = edge_x - EPS
    return np.array([x, y])


def in_penalty_area(side: int, pos: np.ndarray, ball_size: float) -> bool:
    """Whether ``pos`` is in ``side``'s penalty area widened by the ball size (FIFA: partly in)."""
    x, y = float(pos[0]), float(pos[1])
    if abs(y) > PENALTY_AREA_WIDTH / 2 + ball_size:
        return False
    front = L - PENALTY_AREA_LENGTH - ball_size
    back = L + ball_size
    if side != RIGHT and -back <= x <= -front:
        return True
    return side != LEFT and front <= x <= back


def cross_goal_line(side: int, prev: np.ndarray, cur: np.ndarray, ball_size: float,
                    goal_width: float) -> bool:
    """Whether the ball went into ``side``'s goal between ``prev`` and ``cur`` (``crossGoalLine``).

    The segment from the previous position must cross the line ``|x| = 52.5 + ball_size``
    on ``side``'s end within the posts (``|y| <= goal_width/2 + post radius``).
    """
    (px, py), (cx, cy) = (float(v) for v in prev), (float(v) for v in cur)
    if px == cx:
        return False
    line = L + ball_size
    if abs(cx) <= line or abs(px) > line:
        return False
    if side * cx >= 0:
        return False
    half_mouth = goal_width / 2 + GOAL_POST_RADIUS
    if abs(py) > half_mouth and abs(px) > L:
        return False
    gradient = (cy - py) / (cx - px)
    offset = py - gradient * px
    y_at_line = gradient * (line * -side) + offset
    return abs(y_at_line) <= half_mouth


def offside_ball_spot(offside_pos: np.ndarray, corner_kick_margin: float) -> np.ndarray:
    """Where the free kick after an offside is taken (``OffsideRef::callOffside``)."""
    x, y = float(offside_pos[0]), float(offside_pos[1])
    goal_x, goal_y = L - GOAL_AREA_LENGTH, GOAL_AREA_WIDTH / 2
    in_goal_area = goal_x <= abs(x) <= L and abs(y) <= goal_y
    if x > L or (x > 0 and in_goal_area):
        return np.array([goal_x, goal_y if y > 0 else -goal_y])
    if x < -L or (x < 0 and in_goal_area):
        return np.array([-goal_x, goal_y if y > 0 else -goal_y])
    hx, hy = L - corner_kick_margin, W - corner_kick_margin
    if abs(x) <= hx and abs(y) <= hy:
        return np.array([x, y])
    return rect_nearest_edge(np.array([x, y]), -hx, hx, -hy, hy)


# --- rectangles and circles (RArea / CArea) ----------------------------------------------------


def rect_nearest_edge(p: np.ndarray, left: float, right: float, top: float,
                      bottom: float) -> np.ndarray:
    """``RArea::nearestEdge``: onto the nearer of the vertical or horizontal edges."""
    x, y = float(p[0]), float(p[1])
    if min(abs(x - left), abs(x - right)) < min(abs(y - top), abs(y - bottom)):
        return rect_nearest_vedge(p, left, right, top, bottom)
    return np.array([min(max(x, left), right), top if abs(y - top) < abs(y - bottom) else bottom])


def rect_nearest_vedge(p: np.ndarray, left: float, right: float, top: float,
                       bottom: float) -> np.ndarray:
    """``RArea::nearestVEdge``: onto the nearer vertical edge, y clamped."""
    x, y = float(p[0]), float(p[1])
    return np.array([left if abs(x - left) < abs(x - right) else right, min(max(y, top), bottom)])


def circle_nearest_edge(p: np.ndarray, center: np.ndarray, radius: float) -> np.ndarray:
    """``CArea::nearestEdge``: radially onto the circle (a point at the centre goes to +x+y)."""
    dif = p - center
    norm = float(np.hypot(dif[0], dif[1]))
    if norm == 0.0:
        dif, norm = np.array([EPS, EPS]), float(np.hypot(EPS, EPS))
    return center + dif * (radius / norm)


# --- moving players ----------------------------------------------------------------------------

_FIELD_X, _FIELD_Y = L + PITCH_MARGIN, W + PITCH_MARGIN


def place_players_in_field(state: GameState) -> None:
    """Players outside the field with its 5 m margin go to its nearest edge (``placePlayersInField``)."""
    p = state.pos[:N_PLAYERS]
    out = state.enabled & ((np.abs(p[:, 0]) > _FIELD_X) | (np.abs(p[:, 1]) > _FIELD_Y))
    for i in np.flatnonzero(out):
        state.pos[i] = rect_nearest_edge(state.pos[i], -_FIELD_X, _FIELD_X, -_FIELD_Y, _FIELD_Y)


def place_players_in_their_field(state: GameState, rng: np.random.Generator, kick_off_side: int,
                                 kick_off_offside: bool) -> None:
    """Own-half placement before a kick-off (``Referee::placePlayersInTheirField``).

    A player in the opponents' half goes to a random spot of his own half, or,
    when ``kick_off_offside`` (kick-off modes with forbid_kick_off_offside), just
    behind the half-way line.  Players of the side not kicking off are pushed
    out of the centre circle (radius 9.15 m + their size).
    """
    sizes = player_sizes(state)
    x = state.pos[:N_PLAYERS, 0]
    wrong_half = state.enabled & (SIDES * x > 0)
    for i in np.flatnonzero(wrong_half):
        side = int(SIDES[i])
        if kick_off_offside:
            state.pos[i] = (-side * sizes[i], state.pos[i, 1])
        else:
            # fld_l.randomize(): drand(left, right), then drand(bottom, top)
            px = rng.uniform(0.0, L) * -side
            py = rng.uniform(-W, W)
            state.pos[i] = (px, py)
    radius = CENTER_CIRCLE_R + sizes
    dist = np.hypot(state.pos[:N_PLAYERS, 0], state.pos[:N_PLAYERS, 1])
    inside = state.enabled & (SIDES != kick_off_side) & (dist <= radius)
    for i in np.flatnonzero(inside):
        state.pos[i] = circle_nearest_edge(state.pos[i], np.zeros(2), radius[i])


def clear_distance(pm: PlayMode, ball: np.ndarray, ball_size: float) -> float:
    """9.15 m, or 5.5 m in back-pass / illegal-defence modes and fouls in a penalty area."""
    short = (
        pm in (PlayMode.illegal_defense_l, PlayMode.illegal_defense_r,
               PlayMode.back_pass_l, PlayMode.back_pass_r)
        or (pm in (PlayMode.foul_charge_l, PlayMode.foul_push_l)
            and in_penalty_area(LEFT, ball, ball_size))
        or (pm in (PlayMode.foul_charge_r, PlayMode.foul_push_r)
            and in_penalty_area(RIGHT, ball, ball_size))
    )
    return GOAL_AREA_LENGTH if short else CENTER_CIRCLE_R


_INDIRECT_CLEAR = frozenset({
    PlayMode.back_pass_l, PlayMode.back_pass_r, PlayMode.foul_charge_l, PlayMode.foul_charge_r,
    PlayMode.foul_push_l, PlayMode.foul_push_r,
    PlayMode.indirect_free_kick_l, PlayMode.indirect_free_kick_r,
})


def _rotate_about(p: np.ndarray, c: np.ndarray) -> np.ndarray:
    return 2 * c - p  # rotation by pi about c


def clear_players_from_ball(state: GameState, side: int, pm: PlayMode, ball_size: float,
                            collisions: Callable[[], None] | None = None) -> None:
    """Push ``side``'s players (everyone for NEUTRAL) out of the circle around the ball.

    ``Referee::clearPlayersFromBall``: the radius is :func:`clear_distance` plus
    the player's size; in indirect modes a defender on the goal line stays, and
    a pushed player is kept on the goal line and inside the field's margin.
    Players are *placed* (velocity and acceleration zeroed).  Up to 10 rounds,
    with ``collisions()`` after each round that moved someone.
    """
    ball = state.pos[BALL].copy()
    clear_dist = clear_distance(pm, ball, ball_size)
    indirect = pm in _INDIRECT_CLEAR
    ball_at_corner = abs(ball[0]) > _FIELD_X - clear_dist and abs(ball[1]) > _FIELD_Y - clear_dist
    sizes = player_sizes(state)
    chosen = state.enabled if side == NEUTRAL else state.enabled & (SIDES == side)
    for _ in range(10):
        p = state.pos[:N_PLAYERS]
        radius = clear_dist + sizes
        inside = chosen & (np.hypot(p[:, 0] - ball[0], p[:, 1] - ball[1]) <= radius)
        if indirect:
            inside &= np.abs(p[:, 0]) < L
        movers = np.flatnonzero(inside)
        if movers.size == 0:
            break
        for i in movers:
            r = float(radius[i])
            new = circle_nearest_edge(state.pos[i], ball, r + 1.0e-5)
            if ball_at_corner and abs(new[0]) > L and abs(new[1]) > W:
                new = _rotate_about(new, ball)
            if indirect and abs(new[0]) > L:
                tangent = (new[1] - ball[1]) / (new[0] - ball[0])
                new[0] = L if new[0] > 0 else -L
                new[1] = ball[1] + tangent * (new[0] - ball[0])
            if abs(new[0]) > _FIELD_X:
                theta = np.arccos(min(1.0, (_FIELD_X - abs(ball[0])) / r))
                tmp_y = abs(r * np.sin(theta))
                new[0] = -_FIELD_X if new[0] < 0 else _FIELD_X
                new[1] = ball[1] + (-tmp_y - 1.0e-5 if new[1] < ball[1] else tmp_y + 1.0e-5)
            if abs(new[1]) > _FIELD_Y:
                theta = np.arccos(min(1.0, (_FIELD_Y - abs(ball[1])) / r))
                tmp_x = abs(r * np.sin(theta))
                new[0] = ball[0] + (-tmp_x - 1.0e-5 if new[0] < ball[0] else tmp_x + 1.0e-5)
                new[1] = -_FIELD_Y if new[1] < 0 else _FIELD_Y
            if abs(new[0]) > _FIELD_X or abs(new[1]) > _FIELD_Y:
                new = _rotate_about(new, ball)
            state.pos[i] = new
            state.vel[i] = 0.0
            state.acc[i] = 0.0
        if collisions is not None:
            collisions()


def place_players_for_goal_kick(state: GameState, pm: PlayMode) -> None:
    """Opponents of the goal-kicking side out of its penalty area (``placePlayersForGoalkick``)."""
    kicker_side = LEFT if pm == PlayMode.goal_kick_l else RIGHT
    opp = -kicker_side
    half_w = PENALTY_AREA_WIDTH / 2
    if kicker_side == LEFT:
        left, right = -L, -L + PENALTY_AREA_LENGTH
    else:
        left, right = L - PENALTY_AREA_LENGTH, L
    sizes = player_sizes(state)
    p = state.pos[:N_PLAYERS]
    inside = (state.enabled & (SIDES == opp)
              & (p[:, 0] >= left - sizes) & (p[:, 0] <= right + sizes)
              & (p[:, 1] >= -half_w - sizes) & (p[:, 1] <= half_w + sizes))
    for i in np.flatnonzero(inside):
        s = float(sizes[i])
        new = rect_nearest_edge(state.pos[i], left - s, right + s, -half_w - s, half_w + s)
        if new[0] * opp >= L:
            new[0] = (L - PENALTY_AREA_LENGTH - s) * opp
        state.pos[i] = new


def check_players_after_offside(state: GameState, offside_side: int, offside_pos: np.ndarray,
                                kick_margin: float) -> None:
    """Offending players off the offside spot (2.5 m) and back behind the line by ``kick_margin``.

    ``OffsideRef::checkPlayerAfterOffside``: players of ``offside_side`` within
    2.5 m of the spot go to that circle's edge; those beyond the offside line
    go to the line minus ``offside_kick_margin`` (toward their own goal).
    """
    ox = float(offside_pos[0])
    if offside_side == RIGHT:
        left, right = ox, L
    else:
        left, right = -L, ox
    idx = np.flatnonzero(state.enabled & (SIDES == offside_side))
    for i in idx:
        if np.hypot(*(state.pos[i] - offside_pos)) <= 2.5:
            state.pos[i] = circle_nearest_edge(state.pos[i], offside_pos, 2.5)
        x, y = state.pos[i]
        if not (left <= x <= right and -W <= y <= W):
            edge = rect_nearest_vedge(state.pos[i], left, right, -W, W)
            edge[0] += kick_margin if offside_side == RIGHT else -kick_margin
            state.pos[i] = edge
