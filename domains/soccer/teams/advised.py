"""``advised``: the base team with its decisions taken through the coach's CLang rules.

Each :class:`AdvisedPlayer` is a :class:`~domains.soccer.teams.base.BasePlayer`
that

1. announces ``(clang (ver 7 8))`` with its first command, so the server
   passes it every message of the online coach (define, rule, delete and the
   version-7 info, advice and meta);
2. parses what its own online coach says (``(hear T online_coach_left
   (...))``) and keeps it in a :class:`~domains.soccer.clang.rules.RuleBase`:
   definitions, rules turned on and off, deletions, advice tokens with their
   time to live;
3. each cycle asks the rule base which directives apply to it, evaluating the
   conditions on its *own* world model (:class:`~.advised_state.ModelState`),
   and
4. follows them where the base team decides (:mod:`.advised_orders` says
   how each directive changes a decision).

With nothing said, or every rule off, no decision changes: the team plays
exactly like ``base`` (the one extra command is the ``clang`` announcement).
What the player heard and how often advice changed a decision is its agent
metric ``advice`` (``summary.json``: ``agent_metrics.l5.advice``).
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from domains.soccer.clang import ast
from domains.soccer.clang.eval import ClangEvalError
from domains.soccer.clang.parser import ClangSyntaxError, parse, unwrap
from domains.soccer.clang.printer import to_clang
from domains.soccer.clang.rules import RuleBase
from domains.soccer.player.commands import Commands
from domains.soccer.player.world import WorldModel
from domains.soccer.teams import base
from domains.soccer.teams.advised_orders import Order, Orders
from domains.soccer.teams.advised_state import ModelState
from domains.soccer.teams.base_decide import Action
from mpades.agent import ThinkContext

#: the CLang versions an advised player announces: 7 (info, advice, meta) and 8 (rules)
CLANG_VERSIONS = (7, 8)
#: at most this many problems are kept in the ``advice`` metric
_MAX_PROBLEMS = 20


class AdviceLog:
    """What one player heard and did with it; reported as its ``advice`` metric."""

    def __init__(self) -> None:
        self.heard: list[tuple[int, str]] = []  #: (cycle, message type) of each CLang message
        self.unsupported = 0  #: ``(unsupported_clang)`` heard
        self.problems: list[str] = []  #: parse errors, unknown rules, conditions not evaluable
        self.changed = 0  #: decisions advice changed
        self.last_changed = -1  #: game time of the last one
        self.followed: Counter[str] = Counter()  #: cycles each directive action applied
        self.chosen: Counter[str] = Counter()  #: kinds of the actions advice made the player take
        self.not_followed: Counter[str] = Counter()  #: cycles a directive could not be followed
        self.dirty = False

    def problem(self, cycle: int, text: str) -> None:
        if len(self.problems) < _MAX_PROBLEMS:
            self.problems.append(f"{cycle}: {text}")
        self.dirty = True

    def summary(self) -> dict[str, Any]:
        return {"heard": [list(h) for h in self.heard], "unsupported": self.unsupported,
                "problems": list(self.problems), "changed": self.changed,
                "last_changed": self.last_changed, "followed": dict(sorted(self.followed.items())),
                "chosen": dict(sorted(self.chosen.items())),
                "not_followed": dict(sorted(self.not_followed.items()))}


class AdvisedPlayer(base.BasePlayer):
    """A base player that follows its online coach's CLang directives (module docstring)."""

    def __init__(self, **params: Any) -> None:
        super().__init__(**params)
        self.rules = RuleBase()
        self.log = AdviceLog()
        self.orders = Orders.none()
        self._announced = False
        self._home_cache: tuple[int, tuple[float, float]] = (-1, (0.0, 0.0))

    # ---- hearing and the rule base -------------------------------------------------------------------

    def think(self, ctx: ThinkContext, sensation: Any) -> None:
        super().think(ctx, sensation)
        if self.log.dirty:
            ctx.metric("advice", self.log.summary())
            self.log.dirty = False

    def play(self, wm: WorldModel, cmds: Commands) -> None:
        if not self._announced:
            cmds.clang_versions(*CLANG_VERSIONS)
            self._announced = True
        self._hear(wm)
        self._take_orders(wm)
        super().play(wm, cmds)

    def _hear(self, wm: WorldModel) -> None:
        coach = "online_coach_left" if wm.side == "l" else "online_coach_right"
        log = self.log
        for m in wm.heard:
            if m.get("sender") != coach:
                continue
            kind = m.get("kind")
            if kind == "unsupported_clang":
                log.unsupported += 1
                log.dirty = True
            if kind != "clang":
                continue  # freeform text is not advice a program can follow
            try:
                message = unwrap(parse(m["message"]))
            except ClangSyntaxError as exc:
                log.problem(wm.time, f"not CLang: {exc}")
                continue
            for problem in self.rules.apply(message, cycle=wm.time):
                log.problem(wm.time, problem)
            log.heard.append((wm.time, ast.message_type(message)))
            log.dirty = True

    def _take_orders(self, wm: WorldModel) -> None:
        """This cycle's directives, evaluated on this player's world model."""
        if not self.log.heard:
            return
        state = ModelState(wm)
        advice = self.rules.directives_for(state, wm.unum, "our")
        for rule, error in self.rules.last_errors:
            self.log.problem(wm.time, f"rule {rule}: {error}")
        orders: list[Order] = []
        for a in advice:
            for action in a.directive.actions:
                try:
                    action = self.rules.definitions.resolve_action(action)
                except ClangEvalError as exc:
                    self.log.problem(wm.time, str(exc))
                    continue
                if isinstance(action, ast.ActHetType):
                    # only the coach changes player types: a player cannot follow this
                    self.log.not_followed["htype"] += 1
                    continue
                orders.append(Order(a.directive.positive, action, a.variables))
        self.orders = Orders(orders, state, self.rules.definitions, self.log)
        for o in orders:
            self.log.followed[_keyword(o.action)] += 1
        if advice:
            self.log.dirty = True

    # ---- where advice enters the base team's decisions -----------------------------------------------

    def _home(self, wm: WorldModel) -> tuple[float, float]:
        home = super()._home(wm)
        if not self.orders or wm.goalie:
            return home  # the goalie keeps its goal: its place is not a home position
        if self._home_cache[0] != wm.step:
            defender = self.formation.role(wm.unum).line == "defender"
            self._home_cache = (wm.step, self.orders.place(wm, home, defender))
        return self._home_cache[1]

    def advise(self, wm: WorldModel, candidates: list[Action], chosen: Action) -> Action:
        if not self.orders:
            return chosen
        if any(a.kind == "clear" for a in candidates):
            a = self.orders.on_ball(wm, candidates, chosen)
        else:
            a = self.orders.off_ball(wm, candidates, chosen, self._home(wm))
        if a is not chosen:
            log = self.log
            log.changed += 1
            log.last_changed = wm.time
            log.chosen[a.kind] += 1
            log.dirty = True
        return a


def _keyword(action: ast.Action) -> str:
    """The CLang keyword of an action: ``pos``, ``pass``, ``markl`` ..."""
    return to_clang(action)[1:].split(None, 1)[0].rstrip(")")


def team(side: str, name: str, protocol: str = "data", host: str | None = None,
         **style: Any) -> list[dict[str, Any]]:
    """Eleven advised players for ``side`` named ``name`` (options as for ``base``)."""
    entries = base.team(side, name, protocol=protocol, host=host, **style)
    for e in entries:
        e["type"] = "domains.soccer.teams.advised:AdvisedPlayer"
    return entries
