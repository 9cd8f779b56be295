"""Reading CLang: text in, typed syntax tree (:mod:`.ast`) out.

The parser is lark's LALR(1) parser over the grammar in :mod:`.grammar`, with
the tree built during parsing (no intermediate parse tree).  It is built once,
on first use, and shared; it is safe to call from several threads.

Every failure to read a text is a :class:`ClangSyntaxError` carrying the line,
the column and what was expected there; nothing else escapes :func:`parse`
for any ``str`` input (the fuzz tests check this on random and mutated text).
"""

from __future__ import annotations

import math
import re
import threading
from typing import Any

from lark import Lark, Token, Transformer, v_args
from lark.exceptions import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from domains.soccer.clang import ast
from domains.soccer.clang.grammar import GRAMMAR, INT_RANGE, START_SYMBOLS
from domains.soccer.clang.lexer import ClangLexer, line_column

#: Deepest bracket nesting accepted.  Real messages nest a few dozen levels;
#: the bound keeps printing, hashing and evaluation (which recurse) far from
#: Python's recursion limit, whatever a sender writes.
MAX_DEPTH = 200

_TERMINAL_NAMES = {
    "INT": "integer",
    "REAL": "real number",
    "STR": "quoted name",
    "VAR": "variable",
    "BMOVE": "ball move (p, d, c or s)",
    "COMP": "comparison (<, <=, ==, !=, >=, >)",
    "ADD_OP": '"+" or "-"',
    "MUL_OP": '"*" or "/"',
    "$END": "end of input",
}
_STR_CHARS = "0-9 A-Z a-z ( ) . + - * / ? < > _ and space"


class ClangSyntaxError(ValueError):
    """A text that is not CLang.

    ``line`` and ``column`` are 1-based; ``expected`` lists what would have
    been accepted at that point (empty when the text is well formed but out of
    bounds, e.g. too deeply nested); ``reason`` is a one-line explanation.
    ``internal`` is true only if the parser itself failed, which the tests
    show never happens.
    """

    def __init__(
        self,
        reason: str,
        line: int,
        column: int,
        expected: tuple[str, ...] = (),
        *,
        internal: bool = False,
    ) -> None:
        super().__init__(f"{line}:{column} {reason}")
        self.reason = reason
        self.line = line
        self.column = column
        self.expected = expected
        self.internal = internal


class _OutOfBounds(Exception):
    """Raised while building the tree; turned into a ClangSyntaxError by parse()."""

    def __init__(self, reason: str, pos: int) -> None:
        super().__init__(reason)
        self.reason, self.pos = reason, pos


def _int(tok: Token) -> int:
    digits = tok.lstrip("+-").lstrip("0")
    value = int(tok) if len(digits) <= 10 else None
    if value is None or not INT_RANGE[0] <= value <= INT_RANGE[1]:
        raise _OutOfBounds(f"integer out of range: {tok[:20]}{'...' if len(tok) > 20 else ''}",
                           tok.start_pos)
    return value


def _finite(tok: Token) -> float:
    value = float(tok)
    if not math.isfinite(value):
        raise _OutOfBounds(f"number out of range: {tok[:20]}{'...' if len(tok) > 20 else ''}",
                           tok.start_pos)
    return value


@v_args(inline=True)
class _Build(Transformer):
    """Builds :mod:`.ast` nodes; one method per grammar rule or alias."""

    # -- keywords kept by "!" rules
    def _kw(self, tok: Token) -> str:
        return tok.value

    team = do_dont = on_off = rule_kind = quantity = play_mode = coach_side = _kw

    # -- commands and messages
    def say(self, message):
        return ast.Say(message)

    def command(self, message):
        return message

    def hear(self, cycle, side, sent, message):
        return ast.Hear(_int(cycle), "left" if side.endswith("left") else "right", _int(sent), message)

    def meta(self, *versions):
        return ast.MetaMsg(versions)

    def meta_ver(self, version):
        return version

    def freeform(self, text):
        return ast.FreeformMsg(text[1:-1])

    def unsupported(self):
        return ast.UnsupportedMsg()

    def info(self, *tokens):
        return ast.InfoMsg(tokens)

    def advice(self, *tokens):
        return ast.AdviceMsg(tokens)

    def token_rule(self, ttl, condition, *directives):
        return ast.TokenRule(_int(ttl), condition, directives)

    def token_clear(self):
        return ast.TokenClear()

    def define(self, *definitions):
        return ast.DefineMsg(definitions)

    def def_cond(self, name, condition):
        return ast.DefCond(name[1:-1], condition)

    def def_dir(self, name, directive):
        return ast.DefDir(name[1:-1], directive)

    def def_reg(self, name, region):
        return ast.DefReg(name[1:-1], region)

    def def_act(self, name, action):
        return ast.DefAct(name[1:-1], action)

    def def_rule(self, name, kind, rule):
        return ast.DefRule(name.value, kind == "model", rule)

    def rulemsg(self, *activations):
        return ast.RuleMsg(activations)

    def activation(self, on_off, ids):
        return ast.Activation(on_off == "on", ids)

    def delete(self, ids):
        return ast.DeleteMsg(ids)

    def ids_one(self, name):
        return ast.IdList((name.value,))

    def ids_many(self, *names):
        return ast.IdList(tuple(n.value for n in names))

    def ids_all(self):
        return ast.AllIds()

    def rule_simple(self, condition, *directives):
        return ast.SimpleRule(condition, directives)

    def rule_nested(self, condition, *rules):
        return ast.NestedRule(condition, rules)

    def rule_ids(self, ids):
        return ast.IdRule(ids)

    # -- directives and actions
    def dir_command(self, do_dont, team, players, *actions):
        return ast.DirCommand(do_dont == "do", team, players, actions)

    def dir_named(self, name):
        return ast.DirNamed(name[1:-1])

    def act_pos(self, region):
        return ast.ActPos(region)

    def act_home(self, region):
        return ast.ActHome(region)

    def act_bto_region(self, region, moves):
        return ast.ActBallTo(region, moves)

    def act_bto_players(self, players):
        return ast.ActBallTo(players)

    def bmoves(self, *letters):
        return frozenset(t.value for t in letters)

    def act_mark(self, players):
        return ast.ActMark(players)

    def act_markl_players(self, players):
        return ast.ActMarkLine(players)

    act_markl_region = act_markl_players

    def act_oline(self, region):
        return ast.ActOffsideLine(region)

    def act_htype(self, kind):
        return ast.ActHetType(_int(kind))

    def act_pass_region(self, target):
        return ast.ActPass(target)

    act_pass_players = act_pass_region

    def act_dribble(self, region):
        return ast.ActDribble(region)

    def act_clear(self, region):
        return ast.ActClear(region)

    def act_shoot(self):
        return ast.ActShoot()

    def act_hold(self):
        return ast.ActHold()

    def act_intercept(self):
        return ast.ActIntercept()

    def act_tackle(self, players):
        return ast.ActTackle(players)

    def act_named(self, name):
        return ast.ActNamed(name[1:-1])

    # -- conditions
    def cond_true(self):
        return ast.CondTrue()

    def cond_false(self):
        return ast.CondFalse()

    def cond_ppos(self, team, players, low, high, region):
        return ast.CondPPos(team, players, _int(low), _int(high), region)

    def cond_bpos(self, region):
        return ast.CondBPos(region)

    def cond_bowner(self, team, players):
        return ast.CondBOwner(team, players)

    def cond_playm(self, mode):
        return ast.CondPlayMode(mode)

    def cond_and(self, *conditions):
        return ast.CondAnd(conditions)

    def cond_or(self, *conditions):
        return ast.CondOr(conditions)

    def cond_not(self, condition):
        return ast.CondNot(condition)

    def cond_comp(self, quantity, op, value):
        return ast.Comparison(quantity, op.value, _int(value))

    def cond_comp_rev(self, value, op, quantity):
        return ast.Comparison(quantity, _SWAPPED[op.value], _int(value))

    def cond_unum(self, var, players):
        return ast.CondUnum(ast.UnumVar(var.value), players)

    def cond_unum_str(self, var, players):
        return ast.CondUnum(ast.UnumVar(var[1:-1], True), players)

    def cond_named(self, name):
        return ast.CondNamed(name[1:-1])

    # -- regions and points
    def reg_null(self):
        return ast.RegNull()

    def reg_quad(self, p1, p2, p3, p4):
        return ast.RegQuad((p1, p2, p3, p4))

    def reg_arc(self, center, r_small, r_large, start, span):
        return ast.RegArc(center, r_small, r_large, start, span)

    def reg_union(self, *regions):
        return ast.RegUnion(regions)

    def reg_tri(self, p1, p2, p3):
        return ast.RegTri((p1, p2, p3))

    def reg_rec(self, p1, p2):
        return ast.RegRec((p1, p2))

    def reg_named(self, name):
        return ast.RegNamed(name[1:-1])

    def region(self, region):
        return region

    def pt_xy(self, x, y):
        return ast.PtXY(x, y)

    def pt_rel(self, dx, dy, origin):
        return ast.PtRel(dx, dy, origin)

    def pt_ball(self):
        return ast.PtBall()

    def pt_player(self, team, unum):
        return ast.PtPlayer(team, _int(unum))

    def pt_player_var(self, team, var):
        return ast.PtPlayer(team, ast.UnumVar(var.value))

    def pt_player_str(self, team, var):
        return ast.PtPlayer(team, ast.UnumVar(var[1:-1], True))

    def pt_arith(self, left, op, right):
        return ast.PtArith(op.value, left, right)

    def point(self, point):  # "(" pt_sum ")" and the start symbol
        return point

    def num(self, tok):
        return _int(tok) if tok.type == "INT" else _finite(tok)

    def unumset(self, *items):
        return ast.UnumSet(items)

    def unum_int(self, tok):
        return _int(tok)

    def unum_var(self, tok):
        return ast.UnumVar(tok.value)

    def unum_str(self, tok):
        return ast.UnumVar(tok[1:-1], True)


_SWAPPED = {"<": ">", "<=": ">=", "==": "==", "!=": "!=", ">=": "<=", ">": "<"}

_lock = threading.Lock()
_lark: Lark | None = None


def _parser() -> Lark:
    global _lark
    if _lark is None:
        with _lock:
            if _lark is None:
                _lark = Lark(
                    GRAMMAR,
                    parser="lalr",
                    lexer=ClangLexer,
                    start=list(START_SYMBOLS),
                    transformer=_Build(),
                    maybe_placeholders=False,
                )
    return _lark


def _describe(name: str) -> str:
    if name in _TERMINAL_NAMES:
        return _TERMINAL_NAMES[name]
    try:
        pattern = _parser().get_terminal(name).pattern
    except (KeyError, LarkError):
        return name
    return f'"{pattern.value}"' if pattern.type == "str" else name


def _end_position(text: str) -> tuple[int, int]:
    return text.count("\n") + 1, len(text) - text.rfind("\n")


def _expected(names: Any) -> tuple[str, ...]:
    return tuple(sorted({_describe(n) for n in names or ()}))


def _convert(exc: UnexpectedInput, text: str) -> ClangSyntaxError:
    if isinstance(exc, UnexpectedToken):
        expected = _expected(exc.expected)
        if exc.token.type == "$END":
            line, column = _end_position(text)
            found = "end of input"
        else:
            line, column = line_column(text, exc.token.start_pos or 0)
            found = repr(exc.token.value)
    elif isinstance(exc, UnexpectedCharacters):
        try:
            expected = _expected(exc.interactive_parser.accepts())
        except Exception:  # the state is only a hint; fall back to no list
            expected = ()
        line, column = exc.line, exc.column
        found = f"character {exc.char!r}"
        if exc.char == '"':
            found += f" (a quoted name is 1 or more of {_STR_CHARS}, then '\"')"
    else:  # UnexpectedEOF and future kinds
        line, column = _end_position(text)
        expected, found = _expected(getattr(exc, "expected", ())), "end of input"
    reason = f"unexpected {found}"
    if expected:
        reason += ", expected " + (expected[0] if len(expected) == 1 else "one of " + ", ".join(expected))
    return ClangSyntaxError(reason, line, column, expected)


# Quoted names and signed numbers are skipped; what is left of + - * / are operators.
_NESTING = re.compile(r'"[^"]*"|[-+](?=[.0-9])|(?P<open>[({])|(?P<close>[)}])|(?P<op>[-+*/])')


def _check_depth(text: str) -> None:
    """Refuse texts nested deeper than :data:`MAX_DEPTH`, counted as written canonically.

    Brackets count one level each; point arithmetic counts one level per
    operator, since ``(A + B + C)`` is written ``((A + B) + C)`` -- a chain of
    500 terms in one bracket is 499 levels deep for the printer and for
    hashing, which both recurse.
    """
    if text.count("(") + text.count("{") + sum(map(text.count, "+-*/")) <= MAX_DEPTH:
        return
    depth, line, column = 0, 1, 0
    for ch in text:
        column += 1
        if ch == "(" or ch == "{":
            depth += 1
            if depth > MAX_DEPTH:
                raise ClangSyntaxError(f"brackets nested deeper than {MAX_DEPTH}", line, column)
        elif ch == ")" or ch == "}":
            depth -= 1
        elif ch == "\n":
            line, column = line + 1, 0
    # Each open bracket: [its offset, operators directly in it, deepest bracket inside].
    stack: list[list[int]] = [[0, 0, 0]]
    for match in _NESTING.finditer(text):
        if match.group("open"):
            stack.append([match.start(), 0, 0])
        elif match.group("op"):
            stack[-1][1] += 1
        elif match.group("close"):
            if len(stack) == 1:
                return  # unbalanced: the parser reports it
            start, ops, inner = stack.pop()
            weight = max(1, ops) + inner
            if weight > MAX_DEPTH:
                line, column = line_column(text, start)
                raise ClangSyntaxError(
                    f"nested deeper than {MAX_DEPTH} levels when written out "
                    f"(point arithmetic counts one level per operator)", line, column)
            stack[-1][2] = max(stack[-1][2], weight)


def parse(text: str, start: str = "command") -> Any:
    """Parse ``text`` as one CLang ``start`` (by default a whole command).

    ``start`` is one of :data:`~domains.soccer.clang.grammar.START_SYMBOLS`:
    ``command`` (a message, optionally in ``(say ...)`` or ``(hear ...)``),
    ``message``, ``condition``, ``directive``, ``action``, ``region``,
    ``point`` or ``rule``.  Returns the :mod:`.ast` node; raises
    :class:`ClangSyntaxError` (and nothing else) if ``text`` is not one.
    """
    if not isinstance(text, str):
        raise TypeError(f"CLang text must be str, not {type(text).__name__}")
    if start not in START_SYMBOLS:
        raise ValueError(f"unknown start symbol {start!r}; one of {', '.join(START_SYMBOLS)}")
    try:
        _check_depth(text)
        return _parser().parse(text, start=start)
    except ClangSyntaxError:
        raise
    except _OutOfBounds as exc:
        raise ClangSyntaxError(exc.reason, *line_column(text, exc.pos)) from None
    except UnexpectedInput as exc:
        raise _convert(exc, text) from None
    except Exception as exc:  # a bug here must still surface as the one error type
        raise ClangSyntaxError(f"internal parser error: {type(exc).__name__}: {exc}", 1, 1,
                               internal=True) from exc


def parse_message(text: str) -> ast.Message:
    """Parse one bare message (no ``say``/``hear`` wrapper)."""
    return parse(text, "message")


def parse_condition(text: str) -> ast.Condition:
    """Parse one condition, e.g. ``(bowner our {5})``."""
    return parse(text, "condition")


def parse_region(text: str) -> ast.Region:
    """Parse one region, e.g. ``(rec (pt 0 0) (pt 10 10))``."""
    return parse(text, "region")


def unwrap(command: ast.Command) -> ast.Message:
    """The message inside a command (itself if it is a bare message)."""
    if isinstance(command, ast.Say | ast.Hear):
        return command.message
    return command
