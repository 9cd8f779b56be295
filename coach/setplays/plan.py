"""A set play as a plan: a MASTN of who does what when, plus where each action goes.

The template (:func:`pass_play`) is a two-pass play of three agents: the
kicker ``K`` passes to receiver ``A``, who runs to a waypoint to meet the
ball, ``A`` passes to ``B`` who runs to a second waypoint, and ``B`` shoots.
Its eight time points, in order:

====  ========  =====  ===============================================
 #    name      owner  what happens
====  ========  =====  ===============================================
 0    start     K      the plan starts (the cycle its last chunk is heard)
 1    kick1     K      K kicks the ball toward ``A``'s waypoint
 2    goA       A      A starts running to its waypoint
 3    recvA     A      A has the ball at its feet
 4    kick2     A      A kicks it toward ``B``'s waypoint
 5    goB       B      B starts running to its waypoint
 6    recvB     B      B has the ball
 7    shoot     B      B shoots at the goal point
====  ========  =====  ===============================================

``kick1`` is observable: it is the set play's kick, which every teammate
learns from the referee's ``play_on``.  Every other point is learned from its
owner's notice (a player ``say`` of at most 10 characters,
:func:`coach.mastn.execute.notice`), so the plan needs four messages.

Each point carries an :class:`Action` (kind, target, ball speed); a plan
travels as the MASTN's chunks (:func:`coach.mastn.encode_plan`) followed by
its action chunks ``<id>A<k><n><payload>`` (chunk ``k`` of ``n + 1``, base 36;
the payload lists each point's ``kind x y speed``, as many of those numbers as
the kind needs, joined by ``+``), each a CLang ``freeform`` message.
Positions are in the planning team's coordinates (its own goal at x = -52.5).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

from coach.mastn import MASTN, PlanError, decode_plan, encode_plan
from coach.mastn.serial import is_plan_chunk
from coach.stn import STN

#: the template's points: (name, role, observable)
POINTS = (("start", "K", True), ("kick1", "K", True), ("goA", "A", False),
          ("recvA", "A", False), ("kick2", "A", False), ("goB", "B", False),
          ("recvB", "B", False), ("shoot", "B", False))
START, KICK1, GO_A, RECV_A, KICK2, GO_B, RECV_B, SHOOT = range(len(POINTS))
#: what a point's owner does: kick the ball, run to a point, take the ball, or nothing
KINDS = {"start": "start", "kick1": "kick", "goA": "go", "recvA": "receive", "kick2": "kick",
         "goB": "go", "recvB": "receive", "shoot": "kick"}
ACTION_CHUNK = re.compile(r"([a-z])A([0-9a-z])([0-9a-z])(.*)", re.DOTALL)
DIGITS = "0123456789abcdefghijklmnopqrstuvwxyz"


@dataclass(frozen=True)
class Action:
    """What a point's owner does: ``kind`` (start, kick, go, receive), a target and a ball speed."""

    kind: str
    x: float = 0.0
    y: float = 0.0
    speed: float = 0.0


@dataclass(frozen=True)
class Timing:
    """The physics of one play, in whole cycles (:mod:`coach.setplays.planner` computes them).

    ``wait``: earliest kick after the start; ``kick_window``: how long after
    ``wait`` the kick may still come; ``pass1``/``pass2``: the ball's travel
    cycles to each waypoint; ``run_a``/``run_b``: each receiver's run;
    ``slack``: the ball's arrival may differ by this much either way;
    ``early``: how long a receiver may wait at its waypoint; ``control``:
    the most cycles between taking the ball and kicking it on; ``horizon``:
    the shot must come within this many cycles of the start.
    """

    pass1: int
    pass2: int
    run_a: int
    run_b: int
    wait: int = 3
    kick_window: int = 12
    slack: int = 4
    early: int = 10
    control: int = 6
    horizon: int = 80


def pass_play(agents: Sequence[str], timing: Timing, plan_id: str = "p") -> MASTN:
    """The template's MASTN for ``agents`` = (K, A, B) with ``timing`` (module docstring)."""
    if len(agents) != 3 or len(set(agents)) != 3:
        raise PlanError(f"a pass play needs three distinct agents, got {list(agents)}")
    t = timing
    role = dict(zip("KAB", agents, strict=True))
    stn = STN([name for name, _, _ in POINTS])
    stn.add(START, KICK1, t.wait, t.wait + t.kick_window)
    stn.add(START, GO_A, 0)
    stn.add(START, GO_B, 0)
    for kick, go, recv, travel, run in ((KICK1, GO_A, RECV_A, t.pass1, t.run_a),
                                        (KICK2, GO_B, RECV_B, t.pass2, t.run_b)):
        stn.add(kick, recv, max(1, travel - t.slack), travel + t.slack)
        stn.add(go, recv, run, run + t.early)
    stn.add(RECV_A, KICK2, 0, t.control)  # 0: a first-time pass or shot
    stn.add(RECV_B, SHOOT, 0, t.control)
    stn.add(START, SHOOT, 0, t.horizon)
    owners = [role[r] for _, r, _ in POINTS]
    return MASTN(stn, owners, [o for _, _, o in POINTS], plan_id=plan_id, origin=START)


@dataclass(frozen=True)
class SetPlayPlan:
    """A MASTN and each point's :class:`Action` (one per point, in point order)."""

    mastn: MASTN
    actions: tuple[Action, ...]
    #: what the planner thought of it (the model's success estimate, the waypoints ...)
    info: dict = field(default_factory=dict, compare=False)

    def __post_init__(self) -> None:
        if len(self.actions) != self.mastn.n:
            raise PlanError(f"{len(self.actions)} actions for {self.mastn.n} points")

    def action(self, point: int) -> Action:
        return self.actions[point]


def _num(x: float) -> str:
    return f"{x:.1f}".rstrip("0").rstrip(".") if math.isfinite(x) else "0"


def encode(plan: SetPlayPlan, max_length: int = 128) -> list[str]:
    """The freeform messages that say ``plan``: the MASTN's chunks, then the action chunk."""
    chunks = encode_plan(plan.mastn, max_length)
    body = "+".join(" ".join([a.kind[0], *(_num(v) for v in (a.x, a.y, a.speed)[:_FIELDS[a.kind]])])
                    for a in plan.actions)
    size = max_length - 4  # <id> A <k> <n>
    pieces = [body[k:k + size] for k in range(0, len(body), size)]
    if len(pieces) > len(DIGITS):
        raise PlanError(f"the actions need {len(pieces)} chunks of {max_length} characters; "
                        f"at most {len(DIGITS)}")
    last = DIGITS[len(pieces) - 1]
    return [*chunks, *(f"{plan.mastn.plan_id}A{DIGITS[k]}{last}{piece}"
                       for k, piece in enumerate(pieces))]


_KIND_OF = {"s": "start", "k": "kick", "g": "go", "r": "receive"}
#: how many of (x, y, speed) each kind says
_FIELDS = {"start": 0, "kick": 3, "go": 2, "receive": 0}


def is_chunk(text: str) -> bool:
    """Whether ``text`` is part of a set-play plan (a MASTN chunk or an action chunk)."""
    return is_plan_chunk(text) or ACTION_CHUNK.fullmatch(text) is not None


def _count(text: str) -> int:
    """How many chunks of its kind the plan has, read off a chunk's header."""
    return DIGITS.index(text[3]) + 1


def decode(chunks: Iterable[str]) -> SetPlayPlan:
    """The plan said by ``chunks``; :class:`~coach.mastn.PlanError` naming what is wrong."""
    mastn_chunks, parts = [], {}
    last = None
    for text in chunks:
        m = ACTION_CHUNK.fullmatch(text)
        if m is not None:
            parts[DIGITS.index(m.group(2))] = m.group(4)
            last = DIGITS.index(m.group(3))
        else:
            mastn_chunks.append(text)
    mastn = decode_plan(mastn_chunks)
    if last is None or sorted(parts) != list(range(last + 1)):
        raise PlanError(f"plan {mastn.plan_id}: action chunks missing")
    out = []
    for item in "".join(parts[k] for k in range(last + 1)).split("+"):
        parts = item.split(" ")
        kind = _KIND_OF.get(parts[0])
        if kind is None or len(parts) != 1 + _FIELDS[kind]:
            raise PlanError(f"plan {mastn.plan_id}: bad action {item!r}")
        try:
            values = [float(p) for p in parts[1:]] + [0.0] * (3 - _FIELDS[kind])
        except ValueError:
            raise PlanError(f"plan {mastn.plan_id}: bad action {item!r}") from None
        out.append(Action(kind, *values))
    return SetPlayPlan(mastn, tuple(out))


class ChunkCollector:
    """Collects the chunks of plans as they are heard; a plan is complete once all arrived."""

    def __init__(self) -> None:
        self._chunks: dict[str, dict[str, str]] = {}

    @property
    def pending(self) -> bool:
        """Whether a plan is partly heard."""
        return bool(self._chunks)

    def add(self, text: str) -> SetPlayPlan | None:
        """Take one heard chunk; returns the plan when this chunk completes it.

        A plan that cannot be read raises :class:`~coach.mastn.PlanError` once complete.
        """
        if not is_chunk(text):
            return None
        got = self._chunks.setdefault(text[0], {})
        got[text[:3]] = text  # "<id>P<k>" or "<id>A<k>": a chunk heard again replaces itself
        for kind in "PA":
            mine = [c for k, c in got.items() if k[1] == kind]
            if not mine or len(mine) < _count(mine[0]):
                return None
        del self._chunks[text[0]]
        return decode(got.values())
