"""The soccer world's state as numpy arrays over all 23 movable objects.

Index conventions (used by every server module):

* players ``0..21``: left team unums 1..11 at ``0..10``, right team 1..11 at
  ``11..21`` (:func:`player_index`); the ball is object ``BALL = 22`` in the
  per-object arrays ``pos``, ``vel``, ``acc`` (shape ``(23, 2)``);
* ``side`` is ``+1`` for left, ``-1`` for right, as the server's ``Side``;
* angles are radians, normalised to ``(-pi, pi]``; ``neck`` is relative to
  the body, as the server stores it.

The state holds what the physics, the referee, vision and the logs share.
Module-private bookkeeping (the referee's memory of the last kicker, vision's
timers) lives in those modules' own objects, not here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from domains.soccer.server.field import PlayMode

N_PLAYERS = 22
N_TEAM = 11
BALL = 22
N_OBJECTS = 23
LEFT, RIGHT = 1, -1

# Player state bits (types.h).
DISABLE = 0x0
STAND = 0x1
KICK = 0x2
KICK_FAULT = 0x4
GOALIE = 0x8
CATCH = 0x10
CATCH_FAULT = 0x20
BALL_TO_PLAYER = 0x40
PLAYER_TO_BALL = 0x80
DISCARD = 0x100
LOST = 0x200
BALL_COLLIDE = 0x400
PLAYER_COLLIDE = 0x800
TACKLE = 0x1000
TACKLE_FAULT = 0x2000
BACK_PASS = 0x4000
FREE_KICK_FAULT = 0x8000
POST_COLLIDE = 0x10000
FOUL_CHARGED = 0x20000
YELLOW_CARD = 0x40000
RED_CARD = 0x80000
ILLEGAL_DEFENSE = 0x100000

# Columns of ``GameState.counts``: the order of the rcg ``(c ...)`` block.
COUNT_NAMES = (
    "kick", "dash", "turn", "catch", "move", "turn_neck",
    "change_view", "say", "tackle", "pointto", "attentionto", "change_focus",
)
(C_KICK, C_DASH, C_TURN, C_CATCH, C_MOVE, C_TURN_NECK, C_CHANGE_VIEW, C_SAY, C_TACKLE,
 C_POINTTO, C_ATTENTIONTO, C_CHANGE_FOCUS) = range(12)

VIEW_NARROW, VIEW_NORMAL, VIEW_WIDE = 0, 1, 2
VIEW_WIDTH_NAMES = ("narrow", "normal", "wide")
QUALITY_LOW, QUALITY_HIGH = 0, 1

# Per-player heterogeneous parameters copied from the player's type (columns of ``ptype``).
TYPE_FIELDS = (
    "player_speed_max", "stamina_inc_max", "player_decay", "inertia_moment", "dash_power_rate",
    "player_size", "kickable_margin", "kick_rand", "extra_stamina", "effort_max", "effort_min",
    "kick_power_rate", "foul_detect_probability", "catchable_area_l_stretch",
)
(T_SPEED_MAX, T_STAMINA_INC_MAX, T_DECAY, T_INERTIA_MOMENT, T_DASH_POWER_RATE, T_SIZE,
 T_KICKABLE_MARGIN, T_KICK_RAND, T_EXTRA_STAMINA, T_EFFORT_MAX, T_EFFORT_MIN, T_KICK_POWER_RATE,
 T_FOUL_DETECT_PROBABILITY, T_CATCH_STRETCH) = range(len(TYPE_FIELDS))


def player_index(side: int, unum: int) -> int:
    """Index of player ``unum`` (1..11) of ``side`` (+1 left, -1 right)."""
    if not 1 <= unum <= N_TEAM:
        raise ValueError(f"unum must be 1..11, got {unum}")
    return unum - 1 if side == LEFT else N_TEAM + unum - 1


def side_of(i: int) -> int:
    """+1 for left players (0..10), -1 for right players (11..21)."""
    return LEFT if i < N_TEAM else RIGHT


def unum_of(i: int) -> int:
    return i % N_TEAM + 1


def side_char(side: int) -> str:
    return "l" if side == LEFT else "r"


#: side of every player index, shape (22,)
SIDES = np.array([LEFT] * N_TEAM + [RIGHT] * N_TEAM, dtype=np.int64)
SIDES.setflags(write=False)
UNUMS = np.array(list(range(1, 12)) * 2, dtype=np.int64)
UNUMS.setflags(write=False)


def _zeros(*shape: int, dtype: Any = np.float64) -> np.ndarray:
    return np.zeros(shape, dtype=dtype)


@dataclass(eq=False)
class GameState:
    """Everything the server modules share about one game (see the module docstring)."""

    # --- clock and game -----------------------------------------------------------
    time: int = 0
    stoppage: int = 0
    play_mode: PlayMode = PlayMode.before_kick_off
    team_names: list[str | None] = field(default_factory=lambda: [None, None])
    score: np.ndarray = field(default_factory=lambda: _zeros(2, dtype=np.int64))
    #: penalty shoot-out (score_l, miss_l, score_r, miss_r); all zero when none was taken
    penalties: np.ndarray = field(default_factory=lambda: _zeros(4, dtype=np.int64))

    # --- kinematics, 23 objects (players then ball) --------------------------------
    pos: np.ndarray = field(default_factory=lambda: _zeros(23, 2))
    vel: np.ndarray = field(default_factory=lambda: _zeros(23, 2))
    acc: np.ndarray = field(default_factory=lambda: _zeros(23, 2))

    # --- player orientation (radians) ----------------------------------------------
    #: body angle as commands change it (turn applies at once) ...
    body: np.ndarray = field(default_factory=lambda: _zeros(22))
    #: ... and as committed at the last step (what vision and logs show)
    body_committed: np.ndarray = field(default_factory=lambda: _zeros(22))
    neck: np.ndarray = field(default_factory=lambda: _zeros(22))
    neck_committed: np.ndarray = field(default_factory=lambda: _zeros(22))

    # --- who is there ----------------------------------------------------------------
    enabled: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=bool))
    goalie: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=bool))
    type_id: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    #: heterogeneous parameters of each player's type, columns in TYPE_FIELDS order
    ptype: np.ndarray = field(default_factory=lambda: _zeros(22, len(TYPE_FIELDS)))

    # --- body ----------------------------------------------------------------------------
    stamina: np.ndarray = field(default_factory=lambda: np.full(22, 8000.0))
    effort: np.ndarray = field(default_factory=lambda: np.ones(22))
    recovery: np.ndarray = field(default_factory=lambda: np.ones(22))
    capacity: np.ndarray = field(default_factory=lambda: np.full(22, 130600.0))

    #: state bits (STAND, KICK, ...) shown in the rcg; reset each cycle after logging
    flags: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    #: command counters, columns in COUNT_NAMES order
    counts: np.ndarray = field(default_factory=lambda: _zeros(22, 12, dtype=np.int64))

    # --- sensors and pointing --------------------------------------------------------------
    view_width: np.ndarray = field(default_factory=lambda: np.full(22, VIEW_NORMAL, dtype=np.int64))
    view_quality: np.ndarray = field(default_factory=lambda: np.full(22, QUALITY_HIGH, dtype=np.int64))
    focus_dist: np.ndarray = field(default_factory=lambda: _zeros(22))
    focus_dir: np.ndarray = field(default_factory=lambda: _zeros(22))  # radians, relative to face
    #: the point the arm points at (absolute), as ``Arm::M_dest``
    arm_target: np.ndarray = field(default_factory=lambda: _zeros(22, 2))
    #: cycles since the last pointto (``Arm::M_timer``, aged every step; starts at
    #: point_to_duration 20): pointing while ``< point_to_duration``, movable once ``>= point_to_ban``
    arm_timer: np.ndarray = field(default_factory=lambda: np.full(22, 20, dtype=np.int64))
    #: attentionto target (player index) or -1
    attention: np.ndarray = field(default_factory=lambda: np.full(22, -1, dtype=np.int64))

    # --- command bookkeeping -------------------------------------------------------------------
    command_done: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=bool))
    turn_neck_done: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=bool))
    kick_cycles: np.ndarray = field(default_factory=lambda: np.full(22, -1, dtype=np.int64))
    dash_cycles: np.ndarray = field(default_factory=lambda: np.full(22, -1, dtype=np.int64))
    tackle_cycles: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    foul_cycles: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    catch_ban: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    goalie_moves: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    #: legs (column 0 left, 1 right): dash (power, dir degrees) as normalised by ``Leg::dash``,
    #: whether the leg got any command this cycle (``Leg::commandDone``: dash, turn, move,
    #: tackle; a kick does not mark the legs), and whether that command was a dash
    leg_power: np.ndarray = field(default_factory=lambda: _zeros(22, 2))
    leg_dir: np.ndarray = field(default_factory=lambda: _zeros(22, 2))
    leg_set: np.ndarray = field(default_factory=lambda: _zeros(22, 2, dtype=bool))
    leg_dash: np.ndarray = field(default_factory=lambda: _zeros(22, 2, dtype=bool))

    # --- discipline ------------------------------------------------------------------------------
    yellow: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=np.int64))
    red: np.ndarray = field(default_factory=lambda: _zeros(22, dtype=bool))

    #: index of the goalie holding the ball, or -1
    ball_catcher: int = -1

    # --- what happened this cycle (drained by the world each step) ------------------------------
    #: referee messages said since the last drain, in order (``play_on``, ``goal_l_1``, ...)
    referee_said: list[str] = field(default_factory=list)

    def player(self, side: int, unum: int) -> int:
        """Index of a player (see :func:`player_index`)."""
        return player_index(side, unum)

    @property
    def ball_pos(self) -> np.ndarray:
        return self.pos[BALL]

    @property
    def ball_vel(self) -> np.ndarray:
        return self.vel[BALL]

    def copy(self) -> GameState:
        """A deep copy (arrays copied), for tests and trainers' checkpoints."""
        out = GameState()
        for name, value in vars(self).items():
            if isinstance(value, np.ndarray):
                setattr(out, name, value.copy())
            elif isinstance(value, list):
                setattr(out, name, list(value))
            else:
                setattr(out, name, value)
        return out
