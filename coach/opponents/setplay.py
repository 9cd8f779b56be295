"""A set play as the opponent models see it: who stood where, where the ball went, who ended where.

:class:`SetPlay` holds the *situation* (the defending opponents' and our
attackers' positions when the set play is taken, the ball's path over the
``delta`` cycles that follow, the goal the opponents defend and each
opponent's running dynamics) and, for an observed set play, where each
opponent was ``delta`` cycles later.  Positions are in the server's global
coordinates (metres, x toward the right-hand goal).

Positions can come from anywhere: synthetic generators
(:mod:`coach.opponents.synthetic`), or a game log through
:func:`set_plays_from_log`, which is how the soccer teams' games plug in.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from coach.opponents.reach import PlayerDynamics
from domains.soccer.params import ServerParams, split_params
from domains.soccer.rcg_reader import RcgLog

#: Half the pitch's length and width (rcssserver's ``PITCH_LENGTH / 2`` and ``PITCH_WIDTH / 2``;
#: not server parameters, so not in :mod:`domains.soccer.params`).
GOAL_X = 52.5
HALF_WIDTH = 34.0
#: Play modes that start a set play, without the side suffix (``kick_in`` -> ``kick_in_l``).
SET_PLAY_MODES = ("kick_off", "kick_in", "corner_kick", "goal_kick", "free_kick",
                  "indirect_free_kick")


class SetPlayError(ValueError):
    """A set play whose arrays do not fit together; the message is one line."""


def _points(value: Any, name: str, rows: int | None = None) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise SetPlayError(f"set play: {name} must be an (n, 2) array of positions, got shape "
                           f"{arr.shape}")
    if rows is not None and arr.shape[0] != rows:
        raise SetPlayError(f"set play: {name} has {arr.shape[0]} rows, expected {rows}")
    if not np.isfinite(arr).all():
        raise SetPlayError(f"set play: {name} holds a non-finite position")
    return arr


@dataclass(frozen=True, eq=False)
class SetPlay:
    """One set play: the situation and, once observed, the opponents' positions ``delta`` later.

    ``opponents`` (n, 2) and ``attackers`` (m, 2) are the start positions;
    ``attacker_path`` (delta + 1, m, 2) is where the attackers were at each
    cycle (default: they stand); ``ball`` (delta + 1, 2) is the ball's path,
    row 0 at the start; ``goal`` is the point the opponents defend;
    ``dynamics`` gives each opponent's running dynamics (default: the
    server's default player); ``observed`` (n, 2) is where the opponents
    were after ``delta`` cycles, or ``None`` for a situation to predict;
    ``velocity`` (n, 2) is each opponent's velocity at the start, as the
    server reports it (default: standing still); ``seen`` (delta, n, m) says
    whether opponent ``i`` could know of attacker ``a`` during cycle ``k + 1``
    (:func:`view_seen`: in its view cone lately; default None: every attacker
    known to every opponent).
    """

    opponents: np.ndarray
    attackers: np.ndarray
    ball: np.ndarray
    goal: np.ndarray
    observed: np.ndarray | None = None
    attacker_path: np.ndarray | None = None
    dynamics: tuple[PlayerDynamics, ...] = field(default=())
    roles: np.ndarray | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    velocity: np.ndarray | None = None
    seen: np.ndarray | None = None

    def __post_init__(self) -> None:
        opp = _points(self.opponents, "opponents")
        att = _points(self.attackers, "attackers")
        ball = _points(self.ball, "ball path")
        if ball.shape[0] < 2:
            raise SetPlayError("set play: the ball path needs at least 2 positions (delta >= 1)")
        goal = np.asarray(self.goal, dtype=float).reshape(-1)
        if goal.shape != (2,):
            raise SetPlayError(f"set play: goal must be one (x, y) point, got {self.goal!r}")
        n, delta = opp.shape[0], ball.shape[0] - 1
        if n == 0:
            raise SetPlayError("set play: no opponents")
        observed = None if self.observed is None else _points(self.observed, "observed", n)
        velocity = (np.zeros((n, 2)) if self.velocity is None
                    else _points(self.velocity, "velocity", n))
        if self.attacker_path is None:
            path = np.broadcast_to(att, (delta + 1, *att.shape))
        else:
            path = np.asarray(self.attacker_path, dtype=float)
            if path.shape != (delta + 1, *att.shape):
                raise SetPlayError(f"set play: attacker_path has shape {path.shape}, expected "
                                   f"{(delta + 1, *att.shape)}")
        dyn = self.dynamics or (PlayerDynamics.from_params(),) * n
        if len(dyn) == 1 and n > 1:
            dyn = tuple(dyn) * n
        if len(dyn) != n:
            raise SetPlayError(f"set play: {len(dyn)} dynamics for {n} opponents")
        seen = None if self.seen is None else np.asarray(self.seen)
        if seen is not None and (seen.shape != (delta, n, att.shape[0]) or seen.dtype != bool):
            raise SetPlayError(f"set play: seen must be a bool array of shape "
                               f"{(delta, n, att.shape[0])}, got {seen.dtype} {seen.shape}")
        roles = np.arange(n) if self.roles is None else np.asarray(self.roles)
        if roles.shape != (n,) or not np.issubdtype(roles.dtype, np.integer) or (roles < 0).any():
            raise SetPlayError(f"set play: roles must be {n} non-negative ints, got {self.roles!r}")
        for name, value in (("opponents", opp), ("roles", roles), ("attackers", att), ("ball", ball),
                            ("goal", goal), ("observed", observed), ("attacker_path", path),
                            ("dynamics", tuple(dyn)), ("velocity", velocity), ("seen", seen)):
            object.__setattr__(self, name, value)

    @property
    def delta(self) -> int:
        """Cycles from the start to the observation."""
        return self.ball.shape[0] - 1

    @property
    def n_opponents(self) -> int:
        return self.opponents.shape[0]

    def with_observed(self, observed: Any) -> SetPlay:
        """The same situation with ``observed`` positions."""
        return replace(self, observed=np.asarray(observed, dtype=float))

    def memo(self, key: Hashable, compute: Callable[[], np.ndarray]) -> np.ndarray:
        """``compute()``, once per set play and ``key``: for values that depend on this set
        play alone (a model weighed at nine paces asks for the same reach nine times).  The
        array comes back read-only; :func:`dataclasses.replace` gives a new set play with an
        empty cache."""
        cache = self.__dict__.setdefault("_memo", {})
        if key not in cache:
            value = np.asarray(compute())
            value.setflags(write=False)
            cache[key] = value
        return cache[key]

    def reach(self) -> np.ndarray:
        """(n,) the farthest each opponent can be from its start after ``delta`` cycles."""
        return self.memo("reach", lambda: np.array([d.reach(self.delta) for d in self.dynamics]))

    def carry(self) -> np.ndarray:
        """(n, 2) how far each opponent's motion at the start carries it in ``delta`` cycles
        (:meth:`~coach.opponents.reach.PlayerDynamics.carry`; zero for one standing still)."""
        return self.memo("carry", lambda: np.array([d.carry(v, self.delta) for d, v in
                                                    zip(self.dynamics, self.velocity, strict=True)]))

    def carried(self) -> np.ndarray:
        """(n, 2) where each opponent's motion at the start alone takes it: the start plus
        :meth:`carry`, where the models' movements begin."""
        return self.memo("carried", lambda: self.opponents + self.carry())

    def steps(self) -> np.ndarray:
        """(n, delta) the distance each opponent can cover in each cycle, from rest."""
        return self.memo("steps", lambda: np.array([d.steps(self.delta) for d in self.dynamics]))


def _side_indices(side: str) -> slice:
    return slice(0, 11) if side == "l" else slice(11, 22)


def defended_goal(defending: str) -> np.ndarray:
    """The goal the ``defending`` side ("l"/"r") defends: ``(-GOAL_X, 0)`` for the left side,
    ``(GOAL_X, 0)`` for the right (the server does not swap sides at half time)."""
    return np.array([-GOAL_X if defending == "l" else GOAL_X, 0.0])


#: The view of a player in synch mode at ``normal`` width (degrees; rcssserver's ``synch_see``).
NORMAL_VIEW_ANGLE = 120.0
#: How long a base player keeps a player it saw for its marking (cycles; ``WorldModel.opponents``).
VIEW_MEMORY = 20


def view_seen(pos: np.ndarray, face: np.ndarray, start: int, delta: int, defending: str,
              defenders: Sequence[int] | None = None, attackers: Sequence[int] | None = None,
              *, memory: int = VIEW_MEMORY,
              view_angle: float = NORMAL_VIEW_ANGLE) -> np.ndarray:
    """(delta, n, m) whether each defender can know of each attacker during each cycle of the
    set play taken at row ``start``: the attacker was inside the defender's view cone
    (``|direction - face| < view_angle / 2``) at some row of the ``memory`` rows up to row
    ``start + k`` (for cycle ``k + 1``).

    ``pos`` (T, 22, 2) and ``face`` (T, 22) are the rows' positions and face directions
    (body + neck, degrees, global) of the left side's players then the right side's;
    ``defenders`` and ``attackers`` are the players kept of each side (0-based unum - 1;
    default all eleven).  A missing player (NaN) sees nothing and is never seen.  In the
    view cone the server always names a player's team (rcssserver 19's ``team_far_length``
    covers the pitch); a player within ``visible_distance`` outside it shows no team and is
    not counted.
    """
    if memory < 1 or not 0 < view_angle <= 360:
        raise ValueError(f"view_seen: memory >= 1 and 0 < view_angle <= 360 are required, "
                         f"got {memory}, {view_angle}")
    team, other = _side_indices(defending), _side_indices("r" if defending == "l" else "l")
    keep = np.arange(11) if defenders is None else np.asarray(defenders, dtype=int)
    kept = np.arange(11) if attackers is None else np.asarray(attackers, dtype=int)
    first, last = max(0, start - memory + 1), start + delta - 1
    me = pos[first:last + 1, team][:, keep]                      # (R, n, 2)
    them = pos[first:last + 1, other][:, kept]                   # (R, m, 2)
    gap = them[:, None, :, :] - me[:, :, None, :]                # (R, n, m, 2)
    direction = np.degrees(np.arctan2(gap[..., 1], gap[..., 0]))
    rel = (direction - face[first:last + 1, team][:, keep][:, :, None] + 180.0) % 360.0 - 180.0
    with np.errstate(invalid="ignore"):
        in_cone = np.abs(rel) < view_angle / 2                   # NaN compares False
    seen = np.empty((delta, *in_cone.shape[1:]), dtype=bool)
    for k in range(delta):
        hi = start + k - first
        seen[k] = in_cone[max(0, hi - memory + 1):hi + 1].any(axis=0)
    return seen


def observed_set_play(pos: np.ndarray, ball: np.ndarray, start: int, delta: int, defending: str,
                      dynamics: Sequence[PlayerDynamics] = (),
                      defenders: Sequence[int] | None = None,
                      meta: dict[str, Any] | None = None,
                      vel: np.ndarray | None = None,
                      face: np.ndarray | None = None,
                      attackers: Sequence[int] | None = None) -> SetPlay:
    """The set play taken at row ``start`` of a game's rows, observed ``delta`` rows later.

    ``pos`` (T, 22, 2) are the players' positions per row (left side's unums
    1..11, then the right side's), ``ball`` (T, 2) the ball's; row ``start``
    is the last one before play resumes.  ``defenders`` are the defending
    side's players kept (0-based unum - 1; default all eleven), which are also
    their ``roles``; ``dynamics`` one per defender kept (default: the
    server's default player); ``vel`` (T, 22, 2) the players' velocities per
    row, of which row ``start`` gives the defenders' (default: standing); ``face`` (T, 22)
    the players' face directions per row (body + neck, degrees), from which the defenders'
    views give the set play's ``seen`` (:func:`view_seen` with its defaults; default None:
    every attacker known); ``attackers`` the attacking side's players kept (default all
    eleven).
    """
    team, other = _side_indices(defending), _side_indices("r" if defending == "l" else "l")
    keep = np.arange(11) if defenders is None else np.asarray(defenders, dtype=int)
    kept = np.arange(11) if attackers is None else np.asarray(attackers, dtype=int)
    end = start + delta
    return SetPlay(
        opponents=pos[start, team][keep], attackers=pos[start, other][kept],
        ball=ball[start:end + 1], goal=defended_goal(defending),
        observed=pos[end, team][keep], attacker_path=pos[start:end + 1, other][:, kept],
        dynamics=tuple(dynamics), roles=keep, meta=dict(meta or {}),
        velocity=None if vel is None else vel[start, team][keep],
        seen=None if face is None else view_seen(pos, face, start, delta, defending, keep, kept))


def set_plays_from_log(log: RcgLog, defending: str, delta: int,
                       modes: Sequence[str] = SET_PLAY_MODES) -> list[SetPlay]:
    """Every set play of the other side in ``log``, seen from the ``defending`` side ("l"/"r").

    A set play starts at the last show of one of the attackers' set-play
    modes (``modes``, e.g. ``kick_in`` for ``kick_in_l`` when the right side
    defends) before play resumes (``play_on``); it is observed ``delta``
    shows later if the game is still in ``play_on`` all that while (a set
    play cut short by a new stoppage is skipped).  The goal defended is
    :func:`defended_goal`'s.  Each opponent's dynamics are its logged player
    type's, and what each could know of the attackers is what its logged views showed
    (:func:`view_seen`).
    """
    if defending not in ("l", "r"):
        raise ValueError(f"defending side must be 'l' or 'r', got {defending!r}")
    if delta < 1:
        raise ValueError(f"delta must be >= 1, got {delta}")
    attacking = "r" if defending == "l" else "l"
    wanted = {f"{m}_{attacking}" for m in modes}
    if not log.shows:
        return []
    a = log.arrays()
    mode = a["play_mode"]
    types = {t.id: t for t in log.player_types}
    params = ServerParams(**split_params(log.server_params)[0]) if log.server_params else None
    dsl = _side_indices(defending)
    face = a["body"] + a["neck"]
    plays = []
    for k in range(len(mode) - 1):
        if mode[k] not in wanted or mode[k + 1] != "play_on":
            continue
        end = k + delta
        if end >= len(mode) or not (mode[k + 1:end + 1] == "play_on").all():
            continue
        dyn = tuple(PlayerDynamics.from_params(params, types.get(int(tid)))
                    for tid in a["type_id"][k, dsl])
        plays.append(observed_set_play(a["pos"], a["ball"][:, 0:2], k, delta, defending, dyn,
                                       meta={"mode": str(mode[k]), "time": int(a["time"][k])},
                                       vel=a["vel"], face=face))
    return plays
