"""Formations learned from game logs, and roles assigned with the Hungarian algorithm.

A team's *formation* is where each of its players tends to be while the
ball is in play: the mean position of every player over the ``play_on``
shows of a log (:func:`learn_formation`), optionally one per ball region
(the pitch cut into a grid by where the ball is), because teams shift with
the ball.  Positions are kept in the team's *own frame* (:func:`own_frame`:
a right-side team is mirrored through the centre spot, as the server
mirrors its ``move`` commands), so formations of games played on either
side compare directly.

*Roles*: which player of one formation plays which position of another
(a template such as a 4-4-2, or the same team in another game, where the
uniform numbers may have been swapped).  :func:`assign_roles` solves that
as a minimum-cost matching of squared distances with
``scipy.optimize.linear_sum_assignment``: the assignment that moves the
players least overall, in total squared metres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from coach.opponents.setplay import GOAL_X, HALF_WIDTH
from domains.soccer.rcg_reader import RcgLog


def own_frame(points: np.ndarray, side: str) -> np.ndarray:
    """Positions in a team's own frame: unchanged for ``"l"``, mirrored (x, y -> -x, -y) for ``"r"``."""
    if side not in ("l", "r"):
        raise ValueError(f"side must be 'l' or 'r', got {side!r}")
    return np.asarray(points, dtype=float) * (1.0 if side == "l" else -1.0)


@dataclass(frozen=True)
class RegionGrid:
    """The pitch cut into ``columns`` x ``rows`` equal cells by the ball's own-frame position.

    Cell ``c * rows + r`` holds column ``c`` (from the team's own goal) and
    row ``r`` (from the top, negative y); a ball off the pitch counts in the
    nearest cell.
    """

    columns: int = 3
    rows: int = 1

    def __post_init__(self) -> None:
        if self.columns < 1 or self.rows < 1:
            raise ValueError(f"region grid: columns and rows must be >= 1, got "
                             f"{self.columns} x {self.rows}")

    @property
    def size(self) -> int:
        return self.columns * self.rows

    def region(self, ball: np.ndarray) -> np.ndarray:
        """(N,) the cell of each own-frame ball position in ``ball`` (N, 2)."""
        b = np.asarray(ball, dtype=float).reshape(-1, 2)
        col = np.floor((b[:, 0] + GOAL_X) / (2 * GOAL_X) * self.columns)
        row = np.floor((b[:, 1] + HALF_WIDTH) / (2 * HALF_WIDTH) * self.rows)
        col = np.clip(col, 0, self.columns - 1).astype(np.int64)
        row = np.clip(row, 0, self.rows - 1).astype(np.int64)
        return col * self.rows + row


@dataclass(frozen=True, eq=False)
class Formation:
    """Mean own-frame positions: ``home`` (n, 2) overall, ``by_region`` (cells, n, 2) per ball cell.

    ``samples`` counts the shows behind ``home``; ``region_samples`` those
    behind each cell (a cell with fewer than the learner's minimum takes
    ``home``).  Player ``i`` is row ``i`` (uniform number ``i + 1`` for a
    team read from a log).
    """

    home: np.ndarray
    samples: int
    grid: RegionGrid | None = None
    by_region: np.ndarray | None = None
    region_samples: np.ndarray | None = None

    def positions(self, ball: np.ndarray | None = None) -> np.ndarray:
        """(n, 2) the formation for an own-frame ball position (``home`` without a grid or ball)."""
        if ball is None or self.grid is None or self.by_region is None:
            return self.home
        return self.by_region[int(self.grid.region(ball)[0])]


def mean_formation(positions: np.ndarray, ball: np.ndarray | None = None,
                   grid: RegionGrid | None = None, min_samples: int = 10) -> Formation:
    """The formation of own-frame ``positions`` (T, n, 2), per ``grid`` cell of ``ball`` (T, 2).

    A position that is not finite (a player absent from a show) is left out
    of its player's mean.
    """
    pos = np.asarray(positions, dtype=float)
    if pos.ndim != 3 or pos.shape[2] != 2 or pos.shape[0] == 0:
        raise ValueError(f"formation: positions must be a non-empty (T, n, 2) array, got "
                         f"{pos.shape}")
    home = np.nanmean(np.where(np.isfinite(pos), pos, np.nan), axis=0)
    if grid is None:
        return Formation(home, pos.shape[0])
    if ball is None or np.asarray(ball).shape != (pos.shape[0], 2):
        raise ValueError(f"formation: a region grid needs the ball's (T, 2) positions for "
                         f"{pos.shape[0]} shows")
    cells = grid.region(ball)
    by_region = np.broadcast_to(home, (grid.size, *home.shape)).copy()
    counts = np.bincount(cells, minlength=grid.size)
    for c in np.flatnonzero(counts >= min_samples):
        by_region[c] = np.nanmean(pos[cells == c], axis=0)
    return Formation(home, pos.shape[0], grid, by_region, counts)


def learn_formation(log: RcgLog, side: str, grid: RegionGrid | None = None,
                    min_samples: int = 10) -> Formation:
    """The formation of the ``side`` team ("l"/"r") over the ``play_on`` shows of ``log``.

    Positions and the ball are taken into the team's own frame
    (:func:`own_frame`); with ``grid``, also one formation per ball cell.
    A player not on the pitch in a show (state 0) is left out of it.
    """
    a = log.arrays()
    on = a["play_mode"] == "play_on"
    if not on.any():
        raise ValueError("formation: the log has no play_on shows to learn from")
    team = slice(0, 11) if side == "l" else slice(11, 22)
    pos = own_frame(a["pos"][on][:, team], side)
    pos[a["state"][on][:, team] == 0] = np.nan
    ball = own_frame(a["ball"][on][:, 0:2], side)
    return mean_formation(pos, ball, grid, min_samples)


@dataclass(frozen=True)
class RoleAssignment:
    """Which template role each player takes: ``role[i]`` for player ``i``, and the total cost.

    ``cost`` is the summed squared distance (m^2) between the players and
    their roles; ``rms`` its root mean per player.
    """

    role: np.ndarray
    cost: float

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.cost / max(len(self.role), 1)))

    def player_of(self) -> dict[int, int]:
        """Role -> player (only the roles taken)."""
        return {int(r): i for i, r in enumerate(self.role)}


def assign_roles(players: np.ndarray, template: np.ndarray) -> RoleAssignment:
    """The assignment of ``players`` (n, 2) to distinct ``template`` roles (r >= n, 2) that
    minimises the total squared distance (the Hungarian algorithm)."""
    p = np.asarray(players, dtype=float)
    t = np.asarray(template, dtype=float)
    if p.ndim != 2 or t.ndim != 2 or p.shape[1] != 2 or t.shape[1] != 2:
        raise ValueError(f"assign_roles: players and template must be (n, 2) arrays, got "
                         f"{p.shape} and {t.shape}")
    if p.shape[0] > t.shape[0]:
        raise ValueError(f"assign_roles: {p.shape[0]} players for only {t.shape[0]} roles")
    cost = np.sum((p[:, None, :] - t[None, :, :]) ** 2, axis=2)
    rows, cols = linear_sum_assignment(cost)
    role = np.empty(p.shape[0], dtype=np.int64)
    role[rows] = cols
    return RoleAssignment(role, float(cost[rows, cols].sum()))


def match_formations(reference: Formation, other: Formation) -> RoleAssignment:
    """Which player of ``reference`` each player of ``other`` corresponds to (between games)."""
    return assign_roles(other.home, reference.home)
