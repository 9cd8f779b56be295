"""Play-mode groups the referees test against, and side helpers."""

from __future__ import annotations

from domains.soccer.server.field import STOPPAGE_MODES, PlayMode
from domains.soccer.server.state import LEFT, RIGHT

PM = PlayMode
NEUTRAL = 0

#: Penalty shoot-out modes: every rule but the (unbuilt) penalty referee stands aside in them.
PENALTY_MODES = frozenset({
    PM.penalty_setup_l, PM.penalty_setup_r, PM.penalty_ready_l, PM.penalty_ready_r,
    PM.penalty_taken_l, PM.penalty_taken_r, PM.penalty_miss_l, PM.penalty_miss_r,
    PM.penalty_score_l, PM.penalty_score_r,
})

GOAL_MODES = frozenset({PM.goal_l, PM.goal_r})
GOAL_KICKS = frozenset({PM.goal_kick_l, PM.goal_kick_r})
INDIRECT_FREE_KICKS = frozenset({PM.indirect_free_kick_l, PM.indirect_free_kick_r})

#: Set plays that become play_on when kicked and end in a drop ball if not taken
#: (``FreeKickRef::freeKick``; goal kicks are handled apart).
SET_PLAYS = frozenset({
    PM.kick_off_l, PM.kick_in_l, PM.free_kick_l, PM.corner_kick_l, PM.indirect_free_kick_l,
    PM.kick_off_r, PM.kick_in_r, PM.free_kick_r, PM.corner_kick_r, PM.indirect_free_kick_r,
})

#: Set plays whose announcement makes the named side the kicker (``Stadium::changePlayMode``).
_KICKER_LEFT = frozenset({PM.kick_off_l, PM.kick_in_l, PM.free_kick_l, PM.indirect_free_kick_l,
                          PM.corner_kick_l, PM.goal_kick_l, PM.illegal_defense_r})
_KICKER_RIGHT = frozenset({PM.kick_off_r, PM.kick_in_r, PM.free_kick_r, PM.indirect_free_kick_r,
                           PM.corner_kick_r, PM.goal_kick_r, PM.illegal_defense_l})

#: Modes with the clock stopped plus before_kick_off and time_over: nothing moves the game on.
DEAD_MODES = STOPPAGE_MODES | {PM.before_kick_off, PM.time_over}

#: Modes in which no side is kept away from the ball by ``FreeKickRef::analyse``.
NO_CLEARING_MODES = (STOPPAGE_MODES - GOAL_MODES) | GOAL_KICKS | {PM.play_on, PM.time_over}


def kicker_side_of(pm: PlayMode) -> int | None:
    """The side a mode change hands the kick to (None: unchanged, NEUTRAL for a drop ball)."""
    if pm in _KICKER_LEFT:
        return LEFT
    if pm in _KICKER_RIGHT:
        return RIGHT
    if pm == PM.drop_ball:
        return NEUTRAL
    return None


def by_side(side: int, left: PlayMode, right: PlayMode) -> PlayMode:
    return left if side == LEFT else right


def side_str(side: int) -> str:
    return "l" if side == LEFT else "r"
