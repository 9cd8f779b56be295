"""A player's (or a coach's) rule base: what the coach has said, and what applies now.

:class:`RuleBase` takes messages in the order they are heard
(:meth:`RuleBase.apply`) and answers "which directives apply to player N now"
(:meth:`RuleBase.directives_for`).

* ``define`` records named conditions, directives, regions and actions (in
  :class:`~domains.soccer.clang.eval.Definitions`) and rules.  Rules start
  **off**; redefining a rule replaces it and turns it off again.
* ``rule`` turns rules on or off (``all``: every rule defined so far).
* ``delete`` forgets rules (``all``: every rule); named conditions, regions,
  directives and actions stay, since no message can delete them.
* version-7 ``info`` and ``advice`` tokens are anonymous rules that apply for
  their time to live, counted from the cycle they were heard; ``(clear)``
  drops the earlier tokens of the same kind.  Advice tokens are directive
  rules, info tokens model rules.

A nested rule applies its inner rules only where its condition holds, with
the bindings that condition made; a rule that names other rules
(``(C r1 r2)`` or just ``r1``) applies them under the same conditions,
whether or not they are switched on themselves.

A directive applies to player N of team T when its team is T and N is in its
unum set; a still-free variable in that set is bound to N (so
``(do our {X} (pos (pt our X)))`` tells each player where it itself is).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from domains.soccer.clang import ast
from domains.soccer.clang.eval import (
    Bindings,
    ClangEvalError,
    CycleGuard,
    Definitions,
    members,
    solutions,
)
from domains.soccer.clang.parser import unwrap
from domains.soccer.clang.state import GameState


@dataclass(frozen=True, slots=True)
class Advice:
    """One directive that applies now, with the variable bindings that made it apply."""

    directive: ast.DirCommand
    bindings: tuple[tuple[str, int], ...]
    rule: str | None  # the rule's identifier; None for a version-7 token
    model: bool  # True for a model rule (or info token), False for a directive rule

    @property
    def variables(self) -> dict[str, int]:
        """The bindings as a dictionary."""
        return dict(self.bindings)


@dataclass(frozen=True, slots=True)
class _Token:
    rule: ast.SimpleRule
    expires: int
    model: bool


class RuleBase:
    """The definitions and rules heard from a coach, and their on/off state."""

    def __init__(self) -> None:
        self.definitions = Definitions()
        self._rules: dict[str, ast.DefRule] = {}
        self._active: set[str] = set()
        self._tokens: list[_Token] = []
        #: Errors met by the last non-strict :meth:`directives_for` (rule, message).
        self.last_errors: list[tuple[str | None, str]] = []

    # ------------------------------------------------------------ contents
    @property
    def rules(self) -> Mapping[str, ast.DefRule]:
        """Every defined rule by identifier, in definition order."""
        return dict(self._rules)

    @property
    def active(self) -> frozenset[str]:
        """The identifiers of the rules switched on."""
        return frozenset(self._active)

    def is_active(self, name: str) -> bool:
        """Whether rule ``name`` is defined and on."""
        return name in self._active

    # ------------------------------------------------------------ messages
    def apply(self, message: ast.Command, cycle: int = 0) -> list[str]:
        """Take in one heard message; return the problems found (unknown ids).

        ``cycle`` is when it was heard; it only matters for version-7 tokens.
        Messages that carry no rules (meta, freeform, unsupported) change
        nothing.
        """
        message = unwrap(message)
        if isinstance(message, ast.DefineMsg):
            for definition in message.definitions:
                if isinstance(definition, ast.DefRule):
                    self._rules.pop(definition.name, None)  # a redefinition moves to the end
                    self._rules[definition.name] = definition
                    self._active.discard(definition.name)
                else:
                    self.definitions.add(definition)
            return []
        if isinstance(message, ast.RuleMsg):
            problems: list[str] = []
            for activation in message.activations:
                problems += self.set_active(activation.ids, activation.on)
            return problems
        if isinstance(message, ast.DeleteMsg):
            return self.delete(message.ids)
        if isinstance(message, ast.InfoMsg | ast.AdviceMsg):
            model = isinstance(message, ast.InfoMsg)
            for token in message.tokens:
                if isinstance(token, ast.TokenClear):
                    self._tokens = [t for t in self._tokens if t.model != model]
                else:
                    rule = ast.SimpleRule(token.condition, token.directives)
                    self._tokens.append(_Token(rule, cycle + token.ttl, model))
            return []
        return []

    def _names(self, ids: ast.Ids) -> tuple[list[str], list[str]]:
        if isinstance(ids, ast.AllIds):
            return list(self._rules), []
        known = [n for n in ids.names if n in self._rules]
        unknown = [f"no rule named {n!r}" for n in ids.names if n not in self._rules]
        return known, unknown

    def set_active(self, ids: ast.Ids, on: bool) -> list[str]:
        """Switch rules on or off; return the problems (unknown ids)."""
        names, problems = self._names(ids)
        if on:
            self._active.update(names)
        else:
            self._active.difference_update(names)
        return problems

    def delete(self, ids: ast.Ids) -> list[str]:
        """Forget rules; return the problems (unknown ids)."""
        names, problems = self._names(ids)
        for name in names:
            del self._rules[name]
            self._active.discard(name)
        return problems

    # ---------------------------------------------------------- evaluation
    def directives_for(
        self,
        state: GameState,
        unum: int,
        team: ast.Team = "our",
        *,
        model: bool | None = False,
        strict: bool = False,
    ) -> list[Advice]:
        """The directives that apply to player ``unum`` of ``team`` now.

        ``model`` selects directive rules (False, the default), model rules
        (True) or both (None).  Rules are visited in definition order, then
        version-7 tokens in the order heard; repeats are dropped.  A rule that
        cannot be evaluated (unknown name, cycle, unbound variable) raises
        :class:`ClangEvalError` if ``strict``, and is otherwise skipped and
        recorded in :attr:`last_errors`.
        """
        self.last_errors = []
        found: dict[Advice, None] = {}
        sources: list[tuple[str | None, ast.Rule, bool]] = [
            (name, d.rule, d.model) for name, d in self._rules.items() if name in self._active
        ]
        sources += [(None, t.rule, t.model) for t in self._tokens if state.time < t.expires]
        for name, rule, is_model in sources:
            if model is not None and is_model != model:
                continue
            guard = CycleGuard()
            try:
                if name:
                    guard.enter("rule", name)
                advice = list(self._collect(rule, state, {}, unum, team, guard))
            except ClangEvalError as exc:
                if strict:
                    raise
                self.last_errors.append((name, str(exc)))
                continue
            for directive, bindings in advice:
                found.setdefault(Advice(directive, tuple(sorted(bindings.items())), name, is_model))
        return list(found)

    def _collect(self, rule: ast.Rule, state: GameState, bindings: Bindings, unum: int,
                 team: str, guard: CycleGuard) -> Iterator[tuple[ast.DirCommand, Bindings]]:
        if isinstance(rule, ast.IdRule):
            every = isinstance(rule.ids, ast.AllIds)
            for name in list(self._rules) if every else rule.ids.names:
                if every and ("rule", name) in guard:
                    continue  # "all" inside a rule means the other rules
                if name not in self._rules:
                    raise ClangEvalError(f"no rule named {name!r}")
                with guard.following("rule", name):
                    yield from self._collect(self._rules[name].rule, state, bindings, unum, team,
                                             guard)
            return
        for b in list(solutions(rule.condition, state, bindings, self.definitions)):
            if isinstance(rule, ast.NestedRule):
                for inner in rule.rules:
                    yield from self._collect(inner, state, b, unum, team, guard)
                continue
            for directive in rule.directives:
                command = self.definitions.resolve_directive(directive)
                if command.team != team:
                    continue
                for u, nb in members(command.players, b):
                    if u == unum:
                        yield command, nb
