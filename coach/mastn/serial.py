"""A plan as short text messages that fit the coach channel.

The coach says a plan in chunks (CLang ``freeform`` text: at most 128
characters each by default, and only the characters CLang allows in a quoted
string -- letters, digits, space and ``( ) . + - * / ? < > _``).  Each chunk is
``<id>P<k><n><payload>``: the plan id, ``P``, the chunk's number and the number
of chunks (base 36, one character each).  The payloads together read::

    agents / owners / observable / names / origin / edges

``agents`` and point ``names`` joined by ``+``; ``owners`` one base-36 digit per
point (the agent's index); ``observable`` one ``1`` or ``0`` per point;
``origin`` a point index or empty; ``edges`` space-separated ``i.j.lo.hi``,
``lo <= X[j] - X[i] <= hi`` with ``*`` for an unbounded side.  The edges are
the plan's dispatchable form (the fewest that keep its minimal network), so a
player rebuilds the same minimal network from fewer constraints than the
planner wrote.  Bounds are whole cycles.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable

import numpy as np

from coach.mastn.plan import MASTN, PlanError
from coach.stn import STN, dispatchable_form

DIGITS = "0123456789abcdefghijklmnopqrstuvwxyz"
HEADER = 4  # <id> P <k> <n>
CHUNK = re.compile(r"([a-z])P([0-9a-z])([0-9a-z])(.*)", re.DOTALL)


def _bound(x: float) -> str:
    if math.isinf(x):
        return "*"
    if not float(x).is_integer():
        raise PlanError(f"bound {x}: the channel carries whole cycles")
    return str(int(x))


def encode_plan(plan: MASTN, max_length: int = 128) -> list[str]:
    """The chunks that say ``plan``, each at most ``max_length`` characters."""
    agents = plan.agents
    if len(agents) > len(DIGITS):
        raise PlanError(f"{len(agents)} agents; at most {len(DIGITS)}")
    w = dispatchable_form(plan.distance)
    edges = []
    for i in range(plan.n):
        for j in range(i + 1, plan.n):
            if math.isfinite(w[i, j]) or math.isfinite(w[j, i]):
                edges.append(f"{i}.{j}.{_bound(-w[j, i])}.{_bound(w[i, j])}")
    body = "/".join([
        "+".join(agents),
        "".join(DIGITS[agents.index(a)] for a in plan.owners),
        "".join("1" if o else "0" for o in plan.observable),
        "+".join(plan.stn.points),
        "" if plan.origin is None else str(plan.origin),
        " ".join(edges),
    ])
    size = max_length - HEADER
    if size < 1:
        raise PlanError(f"chunks of {max_length} characters cannot hold a header")
    pieces = [body[k:k + size] for k in range(0, len(body), size)] or [""]
    if len(pieces) > len(DIGITS):
        raise PlanError(f"the plan needs {len(pieces)} chunks of {max_length} characters; "
                        f"at most {len(DIGITS)}")
    n = DIGITS[len(pieces) - 1]  # the last chunk's number: 0 for one chunk
    return [f"{plan.plan_id}P{DIGITS[k]}{n}{piece}" for k, piece in enumerate(pieces)]


def is_plan_chunk(text: str) -> bool:
    return CHUNK.fullmatch(text) is not None


def decode_plan(chunks: Iterable[str]) -> MASTN:
    """The plan said by ``chunks`` (in any order); :class:`PlanError` saying what is wrong."""
    parts: dict[int, str] = {}
    plan_id = last = None
    for text in chunks:
        m = CHUNK.fullmatch(text)
        if m is None:
            raise PlanError(f"not a plan chunk: {text[:20]!r}")
        pid, k, n, payload = m.group(1), DIGITS.index(m.group(2)), DIGITS.index(m.group(3)), m.group(4)
        if plan_id not in (None, pid) or last not in (None, n):
            raise PlanError(f"chunk {text[:6]!r} belongs to another plan")
        plan_id, last = pid, n
        parts[k] = payload
    if plan_id is None:
        raise PlanError("no chunks")
    missing = [k for k in range(last + 1) if k not in parts]
    if missing:
        raise PlanError(f"plan {plan_id}: chunks {missing} of 0..{last} missing")
    body = "".join(parts[k] for k in range(last + 1))
    fields = body.split("/")
    if len(fields) != 6:
        raise PlanError(f"plan {plan_id}: {len(fields)} sections, expected 6")
    agents_f, owners_f, flags_f, names_f, origin_f, edges_f = fields
    agents = agents_f.split("+")
    names = names_f.split("+") if names_f else []
    if not len(owners_f) == len(flags_f) == len(names):
        raise PlanError(f"plan {plan_id}: {len(names)} names, {len(owners_f)} owners, "
                        f"{len(flags_f)} observability flags")
    try:
        owners = [agents[DIGITS.index(c)] for c in owners_f]
    except (ValueError, IndexError):
        raise PlanError(f"plan {plan_id}: owners {owners_f!r} name unknown agents") from None
    if set(flags_f) - {"0", "1"}:
        raise PlanError(f"plan {plan_id}: observability {flags_f!r} is not 0s and 1s")
    stn = STN(names)
    for item in edges_f.split(" ") if edges_f else []:
        m = re.fullmatch(r"(\d+)\.(\d+)\.(\*|-?\d+)\.(\*|-?\d+)", item)
        if m is None:
            raise PlanError(f"plan {plan_id}: bad edge {item!r}")
        i, j = int(m.group(1)), int(m.group(2))
        lo = -math.inf if m.group(3) == "*" else int(m.group(3))
        hi = math.inf if m.group(4) == "*" else int(m.group(4))
        try:
            stn.add(i, j, lo, hi)
        except ValueError as exc:
            raise PlanError(f"plan {plan_id}: edge {item!r}: {exc}") from None
    origin = int(origin_f) if origin_f.isdigit() else None
    if origin_f and origin is None:
        raise PlanError(f"plan {plan_id}: bad origin {origin_f!r}")
    return MASTN(stn, owners, [c == "1" for c in flags_f], plan_id=plan_id, origin=origin)


def same_plan(a: MASTN, b: MASTN) -> bool:
    """Whether two plans agree on points, owners, observability, origin and minimal network."""
    return (a.stn.points == b.stn.points and a.owners == b.owners
            and a.observable == b.observable and a.origin == b.origin
            and a.plan_id == b.plan_id and np.array_equal(a.distance, b.distance))
