"""Maze layouts: the plain-text format, its parser, and the seeded generator.

A layout is a grid of cells.  In the text format every character is one cell
and every non-comment line one row (row 0 is the top line; ``x`` grows to
the right, ``y`` downwards)::

    ; lines starting with ';' are comments; blank lines are ignored
    #######
    #S..#.#
    #.#.0.#
    #.#.#.#
    #...1G#
    #######

``#`` a fixed wall, ``.`` an open cell, ``S`` a start cell (open; one or
more), ``G`` the goal (open; exactly one), and a digit ``d`` a *moving-wall*
cell: a wall while the maze is in phase ``d``, open in every other phase.
The maze has ``max digit + 1`` phases (1 when no digit is used); walls shift
between the cells of different digits as the phases cycle.  Cells outside
the grid count as walls.  Every row must have the same width, and the goal
must be reachable from every start when all moving walls are open.  A bad
layout raises :class:`LayoutError` naming the file, line and column.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np

from mpades.bundled import BundledFiles

WALL, OPEN, START, GOAL, COMMENT = "#", ".", "S", "G", ";"
Cell = tuple[int, int]
MOVES: dict[str, Cell] = {"N": (0, -1), "E": (1, 0), "S": (0, 1), "W": (-1, 0)}
"""Move names and their (dx, dy); ``y`` grows downwards, so ``N`` is ``dy = -1``."""


class LayoutError(ValueError):
    """A bad layout; ``str()`` is one line naming the source, line and column."""


@dataclass(frozen=True, eq=False)
class Layout:
    """A maze: fixed walls, moving walls with their phase, starts and the goal.

    ``fixed[y, x]`` is true for a fixed wall; ``moving[y, x]`` is the phase in
    which the cell is a wall, or -1.  Arrays are read-only.
    """

    fixed: np.ndarray
    moving: np.ndarray
    starts: tuple[Cell, ...]
    goal: Cell
    _walls: dict[int, np.ndarray] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.fixed.setflags(write=False)
        self.moving.setflags(write=False)

    @property
    def width(self) -> int:
        """Number of columns."""
        return int(self.fixed.shape[1])

    @property
    def height(self) -> int:
        """Number of rows."""
        return int(self.fixed.shape[0])

    @cached_property
    def n_phases(self) -> int:
        """How many wall phases the maze cycles through (1 without moving walls)."""
        return int(self.moving.max()) + 1 if (self.moving >= 0).any() else 1

    @property
    def n_moving(self) -> int:
        """Number of moving-wall cells."""
        return int((self.moving >= 0).sum())

    def walls(self, phase: int) -> np.ndarray:
        """Boolean ``(height, width)`` grid of the cells that are walls in ``phase``."""
        phase = int(phase) % self.n_phases
        grid = self._walls.get(phase)
        if grid is None:
            grid = self.fixed | (self.moving == phase)
            grid.setflags(write=False)
            self._walls[phase] = grid
        return grid

    def in_bounds(self, x: int, y: int) -> bool:
        """Whether ``(x, y)`` is a cell of the grid."""
        return 0 <= x < self.width and 0 <= y < self.height

    def is_wall(self, x: int, y: int, phase: int) -> bool:
        """Whether ``(x, y)`` blocks movement in ``phase`` (outside the grid always does)."""
        return not self.in_bounds(x, y) or bool(self.walls(phase)[y, x])

    @cached_property
    def always_open(self) -> tuple[Cell, ...]:
        """Cells open in every phase, in row-major order."""
        ys, xs = np.nonzero(~self.fixed & (self.moving < 0))
        return tuple((int(x), int(y)) for x, y in zip(xs, ys, strict=True))

    def distances(self, target: Cell, phase: int | None = None) -> np.ndarray:
        """Shortest number of moves from every cell to ``target`` (-1: unreachable).

        ``phase`` picks the walls; ``None`` means every moving wall open.
        """
        walls = self.fixed if phase is None else self.walls(phase)
        return bfs_distances(walls, [target])

    def to_text(self) -> str:
        """The layout in the text format (parsing it gives an equal layout)."""
        rows = []
        starts = set(self.starts)
        for y in range(self.height):
            row = []
            for x in range(self.width):
                if (x, y) == self.goal:
                    row.append(GOAL)
                elif (x, y) in starts:
                    row.append(START)
                elif self.moving[y, x] >= 0:
                    row.append(str(int(self.moving[y, x])))
                else:
                    row.append(WALL if self.fixed[y, x] else OPEN)
            rows.append("".join(row))
        return "\n".join(rows) + "\n"


def bfs_distances(walls: np.ndarray, targets: list[Cell]) -> np.ndarray:
    """Moves from each cell to the nearest of ``targets`` over non-wall cells (-1: none)."""
    h, w = walls.shape
    dist = np.full((h, w), -1, dtype=np.int64)
    queue: deque[Cell] = deque()
    for x, y in targets:
        if 0 <= x < w and 0 <= y < h and dist[y, x] < 0:
            dist[y, x] = 0
            queue.append((x, y))
    while queue:
        x, y = queue.popleft()
        d = dist[y, x] + 1
        for dx, dy in MOVES.values():
            nx, ny = x + dx, y + dy
            if 0 <= nx < w and 0 <= ny < h and dist[ny, nx] < 0 and not walls[ny, nx]:
                dist[ny, nx] = d
                queue.append((nx, ny))
    return dist


def parse_layout(text: str, source: str = "<layout>") -> Layout:
    """Parse the text format; raises :class:`LayoutError` naming line and column."""
    rows: list[str] = []
    line_of: list[int] = []
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.rstrip()
        if not line or line.lstrip().startswith(COMMENT):
            continue
        if rows and len(line) != len(rows[0]):
            raise LayoutError(
                f"{source}:{lineno}: row is {len(line)} cells wide, expected {len(rows[0])} "
                f"like line {line_of[0]}"
            )
        rows.append(line)
        line_of.append(lineno)
    if not rows:
        raise LayoutError(f"{source}: the layout has no rows")
    h, w = len(rows), len(rows[0])
    fixed = np.zeros((h, w), dtype=bool)
    moving = np.full((h, w), -1, dtype=np.int8)
    starts: list[Cell] = []
    goal: Cell | None = None

    def where(cell: Cell) -> str:
        return f"{line_of[cell[1]]}:{cell[0] + 1}"

    for y, row in enumerate(rows):
        for x, ch in enumerate(row):
            if ch == WALL:
                fixed[y, x] = True
            elif ch == START:
                starts.append((x, y))
            elif ch == GOAL:
                if goal is not None:
                    raise LayoutError(f"{source}:{where((x, y))}: a second goal 'G' "
                                      f"(the first is at {where(goal)})")
                goal = (x, y)
            elif ch.isdigit() and ch.isascii():
                moving[y, x] = int(ch)
            elif ch != OPEN:
                raise LayoutError(f"{source}:{where((x, y))}: unknown cell character {ch!r} "
                                  "(expected one of # . S G or a phase digit 0-9)")
    if (moving >= 0).any() and moving.max() == 0:
        ys, xs = np.nonzero(moving == 0)
        raise LayoutError(f"{source}:{where((int(xs[0]), int(ys[0])))}: a moving wall needs at "
                          "least two phases (digits 0 and 1 at least); with only 0 it never moves")
    if goal is None:
        raise LayoutError(f"{source}: no goal 'G' in the layout")
    if not starts:
        raise LayoutError(f"{source}: no start 'S' in the layout")
    dist = bfs_distances(fixed, [goal])
    for s in starts:
        if dist[s[1], s[0]] < 0:
            raise LayoutError(f"{source}:{where(s)}: the goal at {where(goal)} cannot be reached "
                              "from this start, even with every moving wall open")
    return Layout(fixed, moving, tuple(starts), goal)


LAYOUTS = BundledFiles(Path(__file__).parent / "layouts", ".txt")


def resolve_layout_path(spec: str | Path) -> Path:
    """A layout file path; a bare name like ``moving15`` finds a bundled layout."""
    return LAYOUTS.resolve(spec)


def bundled_layouts() -> list[str]:
    """Names of the layouts shipped with the domain."""
    return LAYOUTS.names()


def load_layout(path: str | Path) -> Layout:
    """Read and parse a layout file (or a bundled layout by name); raises
    :class:`LayoutError` (also for I/O errors)."""
    path = resolve_layout_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise LayoutError(f"{path}: cannot read the layout: {exc.strerror}") from None
    except UnicodeDecodeError:
        raise LayoutError(f"{path}: the layout is not UTF-8 text") from None
    return parse_layout(text, str(path))


def generate_layout(
    rng: np.random.Generator,
    width: int = 15,
    height: int = 15,
    *,
    loops: float = 0.1,
    moving_walls: int = 0,
    phases: int = 2,
) -> Layout:
    """A random maze drawn from ``rng``: a perfect maze with extra openings and moving walls.

    Rooms sit on odd coordinates of a ``width`` x ``height`` grid (both odd,
    at least 5).  A randomised depth-first search carves a spanning tree; then
    a fraction ``loops`` of the remaining inner walls between rooms is opened,
    so that alternative routes exist; then ``moving_walls`` open doorways
    become moving walls, their phases dealt out in turn over ``phases``; a
    doorway whose shutting would cut the goal off from the start in its phase
    is passed over.  The start is the top-left room, the goal the bottom-right
    one, so the goal is reachable from the start in every phase.  The same ``rng`` state
    always gives the same maze, and the maze before moving walls are placed
    does not depend on ``moving_walls``.
    """
    if width < 5 or height < 5 or width % 2 == 0 or height % 2 == 0:
        raise ValueError(f"maze width and height must be odd and >= 5, got {width} x {height}")
    if not 0.0 <= loops <= 1.0:
        raise ValueError(f"loops must be in [0, 1], got {loops}")
    if not 1 <= phases <= 10:
        raise ValueError(f"phases must be in 1..10, got {phases}")
    if moving_walls < 0:
        raise ValueError(f"moving_walls must be >= 0, got {moving_walls}")
    fixed = np.ones((height, width), dtype=bool)
    rooms_w, rooms_h = (width - 1) // 2, (height - 1) // 2
    seen = np.zeros((rooms_h, rooms_w), dtype=bool)
    stack = [(0, 0)]
    seen[0, 0] = True
    fixed[1, 1] = False
    while stack:
        rx, ry = stack[-1]
        nbrs = [(rx + dx, ry + dy) for dx, dy in MOVES.values()
                if 0 <= rx + dx < rooms_w and 0 <= ry + dy < rooms_h and not seen[ry + dy, rx + dx]]
        if not nbrs:
            stack.pop()
            continue
        nx, ny = nbrs[int(rng.integers(len(nbrs)))]
        seen[ny, nx] = True
        fixed[2 * ny + 1, 2 * nx + 1] = False
        fixed[ry + ny + 1, rx + nx + 1] = False  # the doorway between the two rooms
        stack.append((nx, ny))
    # Inner walls between two rooms: exactly one of x, y is even, not on the border.
    inner = [(x, y) for y in range(1, height - 1) for x in range(1, width - 1)
             if (x % 2) != (y % 2) and fixed[y, x]]
    n_open = int(round(loops * len(inner)))
    if n_open:
        for i in rng.choice(len(inner), size=n_open, replace=False):
            x, y = inner[int(i)]
            fixed[y, x] = False
    start, goal = (1, 1), (width - 2, height - 2)
    moving = np.full((height, width), -1, dtype=np.int8)
    if moving_walls:
        doors = [(x, y) for y in range(1, height - 1) for x in range(1, width - 1)
                 if (x % 2) != (y % 2) and not fixed[y, x]
                 and abs(x - start[0]) + abs(y - start[1]) > 1
                 and abs(x - goal[0]) + abs(y - goal[1]) > 1]
        if moving_walls > len(doors):
            raise ValueError(f"cannot place {moving_walls} moving walls: the maze has only "
                             f"{len(doors)} doorways")
        # Doorways in random order; each becomes a moving wall (phases dealt out in turn)
        # unless shutting it in its phase would cut the goal off from the start.
        placed = 0
        for i in rng.permutation(len(doors)):
            if placed == moving_walls:
                break
            x, y = doors[int(i)]
            phase = placed % phases
            moving[y, x] = phase
            if bfs_distances(fixed | (moving == phase), [goal])[start[1], start[0]] >= 0:
                placed += 1
            else:
                moving[y, x] = -1
        if placed < moving_walls:
            raise ValueError(f"could not place {moving_walls} moving walls keeping the goal "
                             f"reachable in every phase (only {placed} fit); use fewer moving "
                             "walls or more loops")
    return Layout(fixed, moving, (start,), goal)
