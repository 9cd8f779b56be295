"""STNs as JSON: reading a network file with precise errors, writing results.

Input: ``{"points": [names], "constraints": [[i, j, lo, hi], ...]}`` -- each
constraint ``lo <= X[j] - X[i] <= hi`` with ``i``, ``j`` indices into ``points``.
JSON has no infinity, so ``null`` stands for an unbounded side: ``lo = null`` is
``-inf``, ``hi = null`` is ``+inf`` (Python's ``-Infinity`` / ``Infinity`` are
accepted too).  In output, a distance of ``null`` means unbounded (``+inf``);
whole numbers are written as integers.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from coach.stn.network import STN, Conflict


class STNFileError(ValueError):
    """A network file that cannot be read: the message names what and where."""


def parse_stn(text: str, source: str = "<input>") -> STN:
    """The network in ``text``; :class:`STNFileError` naming the place of the first mistake."""
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise STNFileError(f"{source}:{exc.lineno}:{exc.colno}: bad JSON: {exc.msg}") from None
    if not isinstance(data, dict):
        raise STNFileError(f"{source}: expected an object with \"points\" and \"constraints\", "
                           f"got {_kind(data)}")
    for key in ("points", "constraints"):
        if key not in data:
            raise STNFileError(f"{source}: missing \"{key}\"")
    extra = sorted(set(data) - {"points", "constraints"})
    if extra:
        raise STNFileError(f"{source}: unknown key \"{extra[0]}\" (expected points, constraints)")
    points = data["points"]
    if not isinstance(points, list):
        raise STNFileError(f"{source}: points: expected a list of names, got {_kind(points)}")
    seen: dict[str, int] = {}
    for k, name in enumerate(points):
        if not isinstance(name, str):
            raise STNFileError(f"{source}: points[{k}]: expected a name (string), got {_kind(name)}")
        if name in seen:
            raise STNFileError(f"{source}: points[{k}]: \"{name}\" repeats points[{seen[name]}]")
        seen[name] = k
    constraints = data["constraints"]
    if not isinstance(constraints, list):
        raise STNFileError(f"{source}: constraints: expected a list of [i, j, lo, hi], "
                           f"got {_kind(constraints)}")
    stn = STN(points)
    n = len(points)
    for k, c in enumerate(constraints):
        where = f"{source}: constraints[{k}]"
        if not isinstance(c, list) or len(c) != 4:
            got = f"a list of {len(c)}" if isinstance(c, list) else _kind(c)
            raise STNFileError(f"{where}: expected [i, j, lo, hi], got {got}")
        i, j, lo, hi = c
        for label, v in (("i", i), ("j", j)):
            if not isinstance(v, int) or isinstance(v, bool):
                raise STNFileError(f"{where}: {label} must be a point index (integer), got {_kind(v)}")
            if not 0 <= v < n:
                raise STNFileError(f"{where}: {label}={v} is out of range (points 0..{n - 1})")
        lo = _bound(where, "lo", lo, -math.inf)
        hi = _bound(where, "hi", hi, math.inf)
        if lo == math.inf or hi == -math.inf:
            raise STNFileError(f"{where}: lo cannot be +inf nor hi -inf")
        if lo > hi:
            raise STNFileError(f"{where}: lo {_fmt(lo)} > hi {_fmt(hi)}")
        stn.add(i, j, lo, hi)
    return stn


def read_stn(path: str | Path) -> STN:
    """The network in the JSON file ``path`` (see :func:`parse_stn`)."""
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise STNFileError(f"{path}: cannot read: {exc}") from None
    return parse_stn(text, str(path))


def _bound(where: str, label: str, v: Any, none: float) -> float:
    if v is None:
        return none
    if isinstance(v, bool) or not isinstance(v, int | float):
        raise STNFileError(f"{where}: {label} must be a number or null, got {_kind(v)}")
    if isinstance(v, float) and math.isnan(v):
        raise STNFileError(f"{where}: {label} is NaN")
    return float(v)


def _kind(v: Any) -> str:
    if v is None:
        return "null"
    return {bool: "a boolean", int: "a number", float: "a number", str: f"the string {json.dumps(v)}",
            list: "a list", dict: "an object"}.get(type(v), type(v).__name__)


def _fmt(x: float) -> str:
    return "inf" if x == math.inf else "-inf" if x == -math.inf else f"{x:g}"


def number(x: float) -> int | float | None:
    """A distance for JSON: ``None`` for ``+inf``, an ``int`` when whole."""
    if x == math.inf:
        return None
    if x == -math.inf or math.isnan(x):
        raise ValueError(f"no JSON form for {x}")
    return int(x) if float(x).is_integer() and abs(x) < 2**53 else float(x)


def distance_json(stn: STN, distance: np.ndarray) -> dict[str, Any]:
    """``{"consistent": true, "points": [...], "distance": [[...]]}``."""
    return {"consistent": True, "points": stn.points,
            "distance": [[number(x) for x in row] for row in distance.tolist()]}


def conflict_json(stn: STN, conflict: Conflict) -> dict[str, Any]:
    """``{"consistent": false, "conflict": [...], "weight": w}``: the negative cycle, edge by edge.

    Each entry names its constraint (index into the input), which bound the edge
    comes from, and the edge itself: ``X[to] - X[from] <= weight``.
    """
    edges = [{"constraint": e.constraint, "bound": e.bound, "from": e.src, "to": e.dst,
              "weight": number(e.weight)} for e in conflict.edges]
    return {"consistent": False, "points": stn.points, "conflict": edges,
            "weight": number(conflict.weight)}
