"""The pitch, its landmarks and the play modes, as the reference server defines them.

Coordinates are the server's: metres, origin at the centre spot, x toward
the right-hand goal, **y downward** (``t`` = top = negative y).  Landmark
order is the server's default order (``LandmarkReader::loadDefaults``), which
is the order flags appear in a ``see`` message.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

PITCH_LENGTH = 105.0
PITCH_WIDTH = 68.0
PITCH_HALF_LENGTH = PITCH_LENGTH / 2
PITCH_HALF_WIDTH = PITCH_WIDTH / 2
PITCH_MARGIN = 5.0
CENTER_CIRCLE_R = 9.15
PENALTY_AREA_LENGTH = 16.5
PENALTY_AREA_WIDTH = 40.32
GOAL_AREA_LENGTH = 5.5
GOAL_AREA_WIDTH = 18.32
GOAL_DEPTH = 2.44
PENALTY_SPOT_DIST = 11.0
CORNER_ARC_R = 1.0
GOAL_POST_RADIUS = 0.06
KICK_OFF_CLEAR_DISTANCE = CENTER_CIRCLE_R
#: sqrt(105^2 + 68^2): the longest distance on the pitch (max observation length).
MAX_OBSERVATION_LENGTH = float(np.hypot(PITCH_LENGTH, PITCH_WIDTH))

# The server's EPS (param.h) used in referee geometry.
EPS = 1.0e-10


class PlayMode(IntEnum):
    """Play modes with the server's enum values (``PLAYMODE_STRINGS`` in types.h)."""

    null = 0
    before_kick_off = 1
    time_over = 2
    play_on = 3
    kick_off_l = 4
    kick_off_r = 5
    kick_in_l = 6
    kick_in_r = 7
    free_kick_l = 8
    free_kick_r = 9
    corner_kick_l = 10
    corner_kick_r = 11
    goal_kick_l = 12
    goal_kick_r = 13
    goal_l = 14
    goal_r = 15
    drop_ball = 16
    offside_l = 17
    offside_r = 18
    penalty_kick_l = 19
    penalty_kick_r = 20
    first_half_over = 21
    pause = 22
    human_judge = 23
    foul_charge_l = 24
    foul_charge_r = 25
    foul_push_l = 26
    foul_push_r = 27
    foul_multiple_attack_l = 28
    foul_multiple_attack_r = 29
    foul_ballout_l = 30
    foul_ballout_r = 31
    back_pass_l = 32
    back_pass_r = 33
    free_kick_fault_l = 34
    free_kick_fault_r = 35
    catch_fault_l = 36
    catch_fault_r = 37
    indirect_free_kick_l = 38
    indirect_free_kick_r = 39
    penalty_setup_l = 40
    penalty_setup_r = 41
    penalty_ready_l = 42
    penalty_ready_r = 43
    penalty_taken_l = 44
    penalty_taken_r = 45
    penalty_miss_l = 46
    penalty_miss_r = 47
    penalty_score_l = 48
    penalty_score_r = 49
    illegal_defense_l = 50
    illegal_defense_r = 51

    @property
    def text(self) -> str:
        """The name the server prints (``""`` for the null mode)."""
        return "" if self is PlayMode.null else self.name


PLAYMODE_BY_NAME = {m.name: m for m in PlayMode if m is not PlayMode.null}

#: Modes in which the game clock stands still and the ball is dead (server's stoppage modes).
STOPPAGE_MODES = frozenset(
    {
        PlayMode.goal_l, PlayMode.goal_r, PlayMode.offside_l, PlayMode.offside_r,
        PlayMode.illegal_defense_l, PlayMode.illegal_defense_r,
        PlayMode.foul_charge_l, PlayMode.foul_charge_r, PlayMode.foul_push_l, PlayMode.foul_push_r,
        PlayMode.back_pass_l, PlayMode.back_pass_r,
        PlayMode.free_kick_fault_l, PlayMode.free_kick_fault_r,
        PlayMode.catch_fault_l, PlayMode.catch_fault_r,
    }
)


def _flags() -> list[tuple[str, float, float]]:
    L, W = PITCH_HALF_LENGTH, PITCH_HALF_WIDTH
    g = 7.01  # goal half width as the server's flag positions use it
    pa_x, pa_y = L - PENALTY_AREA_LENGTH, PENALTY_AREA_WIDTH / 2
    out = [
        ("f c", 0.0, 0.0), ("f c t", 0.0, -W), ("f c b", 0.0, W),
        ("f r t", L, -W), ("f r b", L, W), ("f l t", -L, -W), ("f l b", -L, W),
        ("f g r b", L, g), ("g r", L, 0.0), ("f g r t", L, -g),
        ("f g l b", -L, g), ("g l", -L, 0.0), ("f g l t", -L, -g),
        ("f p r b", pa_x, pa_y), ("f p r c", pa_x, 0.0), ("f p r t", pa_x, -pa_y),
        ("f p l b", -pa_x, pa_y), ("f p l c", -pa_x, 0.0), ("f p l t", -pa_x, -pa_y),
    ]
    top, bottom = -(W + PITCH_MARGIN), W + PITCH_MARGIN
    right, left = L + PITCH_MARGIN, -(L + PITCH_MARGIN)
    out.append(("f t 0", 0.0, top))
    out += [(f"f t r {d}", float(d), top) for d in (10, 20, 30, 40, 50)]
    out += [(f"f t l {d}", -float(d), top) for d in (10, 20, 30, 40, 50)]
    out.append(("f b 0", 0.0, bottom))
    out += [(f"f b r {d}", float(d), bottom) for d in (10, 20, 30, 40, 50)]
    out += [(f"f b l {d}", -float(d), bottom) for d in (10, 20, 30, 40, 50)]
    out.append(("f r 0", right, 0.0))
    out += [(f"f r t {d}", right, -float(d)) for d in (10, 20, 30)]
    out += [(f"f r b {d}", right, float(d)) for d in (10, 20, 30)]
    out.append(("f l 0", left, 0.0))
    out += [(f"f l t {d}", left, -float(d)) for d in (10, 20, 30)]
    out += [(f"f l b {d}", left, float(d)) for d in (10, 20, 30)]
    return out


_LANDMARKS = _flags()
#: The 55 flags and goals in the server's default landmark order.
LANDMARK_NAMES: tuple[str, ...] = tuple(name for name, _, _ in _LANDMARKS)
#: Their positions, shape (55, 2).
LANDMARK_POS: np.ndarray = np.array([(x, y) for _, x, y in _LANDMARKS], dtype=np.float64)
LANDMARK_POS.setflags(write=False)
#: True for the two goals (``g l``, ``g r``), which use the ``(G)`` behind-name.
LANDMARK_IS_GOAL: np.ndarray = np.array([n.startswith("g ") for n in LANDMARK_NAMES])
LANDMARK_IS_GOAL.setflags(write=False)

#: Lines in the order the server checks them: name, and the x or y the line lies on.
LINES: tuple[tuple[str, str, float], ...] = (
    ("l l", "x", -PITCH_HALF_LENGTH),
    ("l r", "x", PITCH_HALF_LENGTH),
    ("l t", "y", -PITCH_HALF_WIDTH),
    ("l b", "y", PITCH_HALF_WIDTH),
)

#: Goal posts as the server places them (centre of each post), shape (4, 2).
GOAL_POSTS: np.ndarray = np.array(
    [
        (PITCH_HALF_LENGTH - GOAL_POST_RADIUS, -(7.01 + GOAL_POST_RADIUS)),
        (PITCH_HALF_LENGTH - GOAL_POST_RADIUS, 7.01 + GOAL_POST_RADIUS),
        (-(PITCH_HALF_LENGTH - GOAL_POST_RADIUS), -(7.01 + GOAL_POST_RADIUS)),
        (-(PITCH_HALF_LENGTH - GOAL_POST_RADIUS), 7.01 + GOAL_POST_RADIUS),
    ]
)
GOAL_POSTS.setflags(write=False)
