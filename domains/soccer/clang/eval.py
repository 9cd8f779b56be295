"""Evaluating CLang points, regions and conditions against a game state.

Conditions may hold variables (``X`` in ``(bowner our {X})``).  A condition
is true when *some* assignment of uniform numbers to its free variables makes
it true; :func:`solutions` yields those assignments (left to right, so in
``(and A B)`` the variables bound by A are seen by B), :func:`holds` asks
whether there is one.  ``(not C)`` is negation as failure: true when C has no
solution, binding nothing.

How each form is read (choices the reference leaves open are marked *):

* unum ``0`` in a set means every player 1..11; an unbound variable in a set
  ranges over 1..11 and is bound by the match;
* ``(ppos T S MIN MAX R)``: the number of distinct players of S (on the field)
  inside R is between MIN and MAX inclusive;
* ``(bowner T S)``: the ball owner is of team T and in S; no owner, false;
* ``(unum X S)``: X (bound) is in S, or X (unbound) is bound to each member;
* ``goal_diff`` is ``our_goals - opp_goals``;
* a point that cannot be placed -- a player not on the field, a division by
  zero -- is *undefined*, and a region built on it contains nothing (*);
* point arithmetic is component-wise: ``(A * B)`` is ``(ax*bx, ay*by)`` (*);
* a point region contains the points within :data:`TOLERANCE` of it; other
  regions include their boundary, within the same tolerance (*);
* ``quad`` and ``tri`` are polygons with the corners in the order given (even-
  odd rule, so a self-crossing quad is a bow tie); ``rec`` takes any two
  opposite corners;
* ``(arc C r1 r2 start span)``: distance from C in [min(r1,r2), max(r1,r2)]
  and direction (degrees, ``atan2(dy, dx)``) in the span from ``start``
  (counter-clockwise for a positive span, clockwise for a negative one, all
  round when ``|span| >= 360``); the centre itself belongs to the arc when
  the small radius is 0 (*).

Unknown names, definition cycles and unbound variables in points are errors
in the advice, reported as :class:`ClangEvalError`.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from domains.soccer.clang import ast
from domains.soccer.clang.state import GameState, Position

TOLERANCE = 1e-6
Bindings = Mapping[str, int]
_EMPTY: Bindings = {}
_ALL = range(1, 12)


class ClangEvalError(ValueError):
    """Advice that cannot be evaluated: unknown name, cycle, unbound variable."""


class CycleGuard:
    """The named definitions being followed now; meeting one of them again is a cycle."""

    def __init__(self) -> None:
        self.active: set[tuple[str, str]] = set()

    def __contains__(self, key: tuple[str, str]) -> bool:
        return key in self.active

    def enter(self, kind: str, name: str) -> None:
        """Start following ``name``; :class:`ClangEvalError` if it is being followed."""
        key = (kind, name)
        if key in self.active:
            raise ClangEvalError(f"{kind} {name!r} is defined in terms of itself")
        self.active.add(key)

    @contextmanager
    def following(self, kind: str, name: str) -> Iterator[None]:
        """Follow ``name`` for the duration of the ``with`` block."""
        self.enter(kind, name)
        try:
            yield
        finally:
            self.active.discard((kind, name))


class Definitions:
    """The coach's named conditions, directives, regions and actions.

    Each kind has its own namespace, as in the server.  A later definition of
    a name replaces the earlier one.
    """

    def __init__(self) -> None:
        self.conditions: dict[str, ast.Condition] = {}
        self.directives: dict[str, ast.Directive] = {}
        self.regions: dict[str, ast.Region] = {}
        self.actions: dict[str, ast.Action] = {}

    def add(self, definition: ast.DefCond | ast.DefDir | ast.DefReg | ast.DefAct) -> None:
        """Record one ``definec``/``defined``/``definer``/``definea``."""
        if isinstance(definition, ast.DefCond):
            self.conditions[definition.name] = definition.condition
        elif isinstance(definition, ast.DefDir):
            self.directives[definition.name] = definition.directive
        elif isinstance(definition, ast.DefReg):
            self.regions[definition.name] = definition.region
        elif isinstance(definition, ast.DefAct):
            self.actions[definition.name] = definition.action
        else:
            raise TypeError(f"not a named definition: {definition!r}")

    def _lookup(self, table: dict[str, Any], kind: str, name: str) -> Any:
        try:
            return table[name]
        except KeyError:
            raise ClangEvalError(f"no {kind} named {name!r} has been defined") from None

    def condition(self, name: str) -> ast.Condition:
        """The condition defined as ``name``."""
        return self._lookup(self.conditions, "condition", name)

    def directive(self, name: str) -> ast.Directive:
        """The directive defined as ``name``."""
        return self._lookup(self.directives, "directive", name)

    def region(self, name: str) -> ast.Region:
        """The region defined as ``name``."""
        return self._lookup(self.regions, "region", name)

    def action(self, name: str) -> ast.Action:
        """The action defined as ``name``."""
        return self._lookup(self.actions, "action", name)

    def resolve_directive(self, directive: ast.Directive) -> ast.DirCommand:
        """The ``(do|dont ...)`` a directive stands for, following named directives."""
        return self._follow(directive, ast.DirNamed, self.directives, "directive")

    def resolve_action(self, action: ast.Action) -> ast.Action:
        """The action a named action stands for (itself if it is not named)."""
        return self._follow(action, ast.ActNamed, self.actions, "action")

    def _follow(self, item: Any, named: type, table: dict[str, Any], kind: str) -> Any:
        guard = CycleGuard()
        while isinstance(item, named):
            guard.enter(kind, item.name)
            item = self._lookup(table, kind, item.name)
        return item


_NO_DEFINITIONS = Definitions()


# -------------------------------------------------------------------- points
def _unum_value(unum: ast.Unum, bindings: Bindings) -> int:
    if isinstance(unum, ast.UnumVar):
        try:
            return bindings[unum.name]
        except KeyError:
            raise ClangEvalError(f"variable {unum.name} is not bound") from None
    return unum


def evaluate_point(
    point: ast.Point,
    state: GameState,
    bindings: Bindings = _EMPTY,
) -> Position | None:
    """Where ``point`` is now, or None if it is undefined (see the module notes)."""
    if isinstance(point, ast.PtXY):
        return (float(point.x), float(point.y))
    if isinstance(point, ast.PtBall):
        x, y = state.ball
        return (float(x), float(y))
    if isinstance(point, ast.PtPlayer):
        pos = state.players(point.team).get(_unum_value(point.unum, bindings))
        return None if pos is None else (float(pos[0]), float(pos[1]))
    if isinstance(point, ast.PtRel):
        origin = evaluate_point(point.origin, state, bindings)
        return None if origin is None else (origin[0] + point.dx, origin[1] + point.dy)
    if isinstance(point, ast.PtArith):
        a = evaluate_point(point.left, state, bindings)
        b = evaluate_point(point.right, state, bindings)
        if a is None or b is None:
            return None
        op = point.op
        if op == "+":
            return (a[0] + b[0], a[1] + b[1])
        if op == "-":
            return (a[0] - b[0], a[1] - b[1])
        if op == "*":
            return (a[0] * b[0], a[1] * b[1])
        if b[0] == 0 or b[1] == 0:
            return None
        return (a[0] / b[0], a[1] / b[1])
    raise TypeError(f"not a CLang point: {point!r}")


# ------------------------------------------------------------------- regions
def _on_segment(p: Position, a: Position, b: Position) -> bool:
    (px, py), (ax, ay), (bx, by) = p, a, b
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy) / length2))
    return math.hypot(px - (ax + t * dx), py - (ay + t * dy)) <= TOLERANCE


def _in_polygon(p: Position, corners: list[Position]) -> bool:
    n = len(corners)
    if any(_on_segment(p, corners[i], corners[(i + 1) % n]) for i in range(n)):
        return True
    x, y = p
    inside = False
    for i in range(n):
        (x1, y1), (x2, y2) = corners[i], corners[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def _in_arc(p: Position, region: ast.RegArc, center: Position) -> bool:
    dx, dy = p[0] - center[0], p[1] - center[1]
    dist = math.hypot(dx, dy)
    low, high = sorted((float(region.r_small), float(region.r_large)))
    if not low - TOLERANCE <= dist <= high + TOLERANCE:
        return False
    span = float(region.span)
    if dist <= TOLERANCE or abs(span) >= 360.0:
        return True
    angle = math.degrees(math.atan2(dy, dx))
    offset = (angle - region.start) % 360.0 if span >= 0 else (region.start - angle) % 360.0
    slack = math.degrees(TOLERANCE / dist)
    return offset <= abs(span) + slack or offset >= 360.0 - slack


def region_contains(
    region: ast.Region,
    position: Position,
    state: GameState,
    bindings: Bindings = _EMPTY,
    definitions: Definitions = _NO_DEFINITIONS,
    _guard: CycleGuard | None = None,
) -> bool:
    """Whether ``position`` lies in ``region`` now."""
    if isinstance(region, ast.RegNull):
        return False
    if isinstance(region, ast.RegUnion):
        return any(
            region_contains(r, position, state, bindings, definitions, _guard) for r in region.regions
        )
    if isinstance(region, ast.RegNamed):
        guard = _guard or CycleGuard()
        with guard.following("region", region.name):
            return region_contains(
                definitions.region(region.name), position, state, bindings, definitions, guard
            )
    if isinstance(region, ast.RegArc):
        center = evaluate_point(region.center, state, bindings)
        return center is not None and _in_arc(position, region, center)
    if isinstance(region, ast.RegQuad | ast.RegTri | ast.RegRec):
        corners = [evaluate_point(p, state, bindings) for p in region.points]
        if any(c is None for c in corners):
            return False
        if isinstance(region, ast.RegRec):
            (x1, y1), (x2, y2) = corners  # type: ignore[misc]
            x, y = position
            return (min(x1, x2) - TOLERANCE <= x <= max(x1, x2) + TOLERANCE
                    and min(y1, y2) - TOLERANCE <= y <= max(y1, y2) + TOLERANCE)
        return _in_polygon(position, corners)  # type: ignore[arg-type]
    # a point used as a region
    at = evaluate_point(region, state, bindings)
    return at is not None and math.hypot(position[0] - at[0], position[1] - at[1]) <= TOLERANCE


# ---------------------------------------------------------------- unum sets
def members(players: ast.UnumSet, bindings: Bindings = _EMPTY) -> Iterator[tuple[int, Bindings]]:
    """Each (uniform number, bindings) a set can stand for, binding free variables."""
    for item in players.items:
        if isinstance(item, ast.UnumVar):
            if item.name in bindings:
                yield bindings[item.name], bindings
            else:
                for u in _ALL:
                    yield u, {**bindings, item.name: u}
        elif item == 0:
            for u in _ALL:
                yield u, bindings
        else:
            yield item, bindings


def _assignments(players: ast.UnumSet, bindings: Bindings) -> Iterator[Bindings]:
    free = list(dict.fromkeys(
        i.name for i in players.items if isinstance(i, ast.UnumVar) and i.name not in bindings
    ))
    if not free:
        yield bindings
        return
    for values in itertools.product(_ALL, repeat=len(free)):
        yield {**bindings, **dict(zip(free, values, strict=True))}


def unums(players: ast.UnumSet, bindings: Bindings = _EMPTY) -> frozenset[int]:
    """The uniform numbers a set names under ``bindings`` (free variables ignored)."""
    out: set[int] = set()
    for item in players.items:
        if isinstance(item, ast.UnumVar):
            if item.name in bindings:
                out.add(bindings[item.name])
        elif item == 0:
            out.update(_ALL)
        else:
            out.add(item)
    return frozenset(out)


# --------------------------------------------------------------- conditions
_COMPARE = {
    "<": lambda a, b: a < b, "<=": lambda a, b: a <= b, "==": lambda a, b: a == b,
    "!=": lambda a, b: a != b, ">=": lambda a, b: a >= b, ">": lambda a, b: a > b,
}


def _quantity(name: str, state: GameState) -> int:
    if name == "time":
        return state.time
    if name == "our_goals":
        return state.our_goals
    if name == "opp_goals":
        return state.opp_goals
    return state.our_goals - state.opp_goals


def _dedupe(found: Iterator[Bindings]) -> Iterator[Bindings]:
    seen: set[frozenset[tuple[str, int]]] = set()
    for b in found:
        key = frozenset(b.items())
        if key not in seen:
            seen.add(key)
            yield b


def solutions(
    condition: ast.Condition,
    state: GameState,
    bindings: Bindings = _EMPTY,
    definitions: Definitions = _NO_DEFINITIONS,
) -> Iterator[Bindings]:
    """Every extension of ``bindings`` under which ``condition`` holds, without repeats."""
    return _dedupe(_solve(condition, state, bindings, definitions, CycleGuard()))


def holds(
    condition: ast.Condition,
    state: GameState,
    bindings: Bindings = _EMPTY,
    definitions: Definitions = _NO_DEFINITIONS,
) -> bool:
    """Whether ``condition`` is true now (for some binding of its free variables)."""
    return next(_solve(condition, state, bindings, definitions, CycleGuard()), None) is not None


def _solve(c: ast.Condition, state: GameState, b: Bindings, defs: Definitions,
           guard: CycleGuard) -> Iterator[Bindings]:
    if isinstance(c, ast.CondTrue):
        yield b
    elif isinstance(c, ast.CondFalse):
        return
    elif isinstance(c, ast.CondAnd):
        yield from _solve_and(c.conditions, 0, state, b, defs, guard)
    elif isinstance(c, ast.CondOr):
        for sub in c.conditions:
            yield from _solve(sub, state, b, defs, guard)
    elif isinstance(c, ast.CondNot):
        if next(_solve(c.condition, state, b, defs, guard), None) is None:
            yield b
    elif isinstance(c, ast.CondPlayMode):
        if state.play_mode == c.mode:
            yield b
    elif isinstance(c, ast.Comparison):
        if _COMPARE[c.op](_quantity(c.quantity, state), c.value):
            yield b
    elif isinstance(c, ast.CondBPos):
        if region_contains(c.region, state.ball, state, b, defs, guard):
            yield b
    elif isinstance(c, ast.CondBOwner):
        owner = state.ball_owner
        if owner is not None and owner[0] == c.team:
            for u, nb in members(c.players, b):
                if u == owner[1]:
                    yield nb
    elif isinstance(c, ast.CondUnum):
        name = c.var.name
        for u, nb in members(c.players, b):
            if name in nb:
                if nb[name] == u:
                    yield nb
            else:
                yield {**nb, name: u}
    elif isinstance(c, ast.CondPPos):
        on_field = state.players(c.team)
        for nb in _assignments(c.players, b):
            count = sum(
                1 for u in unums(c.players, nb)
                if u in on_field and region_contains(c.region, on_field[u], state, nb, defs, guard)
            )
            if c.min <= count <= c.max:
                yield nb
    elif isinstance(c, ast.CondNamed):
        with guard.following("condition", c.name):  # solved eagerly: released before yielding
            found = list(_solve(defs.condition(c.name), state, b, defs, guard))
        yield from found
    else:
        raise TypeError(f"not a CLang condition: {c!r}")


def _solve_and(conds: tuple[ast.Condition, ...], i: int, state: GameState, b: Bindings,
               defs: Definitions, guard: CycleGuard) -> Iterator[Bindings]:
    if i == len(conds):
        yield b
        return
    for nb in list(_solve(conds[i], state, b, defs, guard)):
        yield from _solve_and(conds, i + 1, state, nb, defs, guard)
