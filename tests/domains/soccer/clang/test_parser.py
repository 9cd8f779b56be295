"""Every alternative of the reference grammar, read into the expected tree."""

from __future__ import annotations

import pytest

from domains.soccer.clang import ast as A
from domains.soccer.clang.parser import ClangSyntaxError, parse, parse_condition, unwrap

P12 = A.PtXY(1, 2)
S5 = A.UnumSet((5,))
TRUE = A.CondTrue()
SHOOT = A.DirCommand(True, "our", S5, (A.ActShoot(),))

MESSAGES = [
    ("(meta (ver 8))", A.MetaMsg((8,))),
    ("(meta (ver 7) (ver 8.0))", A.MetaMsg((7, 8.0))),
    ('(freeform "go left")', A.FreeformMsg("go left")),
    ("(unsupported_clang)", A.UnsupportedMsg()),
    ("(info (100 (true) (do our {5} (shoot))))", A.InfoMsg((A.TokenRule(100, TRUE, (SHOOT,)),))),
    ("(advice (clear) (5 (false) \"D\" \"E\"))",
     A.AdviceMsg((A.TokenClear(), A.TokenRule(5, A.CondFalse(), (A.DirNamed("D"), A.DirNamed("E")))))),
    ('(define (definec "C" (true)))', A.DefineMsg((A.DefCond("C", TRUE),))),
    ('(define (defined "D" (do our {5} (shoot))))', A.DefineMsg((A.DefDir("D", SHOOT),))),
    ('(define (definer "R" (pt 1 2)))', A.DefineMsg((A.DefReg("R", P12),))),
    ('(define (definea "A" (hold)))', A.DefineMsg((A.DefAct("A", A.ActHold()),))),
    ("(define (definerule r1 model ((true) (do our {5} (shoot)))))",
     A.DefineMsg((A.DefRule("r1", True, A.SimpleRule(TRUE, (SHOOT,))),))),
    ('(define (definerule r2 direc r1) (definec "C" (false)))',
     A.DefineMsg((A.DefRule("r2", False, A.IdRule(A.IdList(("r1",)))), A.DefCond("C", A.CondFalse())))),
    ("(rule (on r1))", A.RuleMsg((A.Activation(True, A.IdList(("r1",))),))),
    ("(rule (off (r1 r2)) (on all))",
     A.RuleMsg((A.Activation(False, A.IdList(("r1", "r2"))), A.Activation(True, A.AllIds())))),
    ("(delete r1)", A.DeleteMsg(A.IdList(("r1",)))),
    ("(delete (r1 r2))", A.DeleteMsg(A.IdList(("r1", "r2")))),
    ("(delete all)", A.DeleteMsg(A.AllIds())),
]


@pytest.mark.parametrize(("text", "tree"), MESSAGES)
def test_messages(text, tree):
    assert parse(text) == tree
    assert parse(text, "message") == tree


def test_say_and_hear_wrappers():
    assert parse("(say (delete all))") == A.Say(A.DeleteMsg(A.AllIds()))
    heard = parse("(hear 120 online_coach_right 70 (rule (on r1)))")
    assert heard == A.Hear(120, "right", 70, A.RuleMsg((A.Activation(True, A.IdList(("r1",))),)))
    assert parse("(hear 1 online_coach_left 0 (delete all))").side == "left"
    assert unwrap(heard) == heard.message
    with pytest.raises(ClangSyntaxError) as err:  # a bare message has no wrapper
        parse("(say (delete all))", "message")
    assert (err.value.line, err.value.column) == (1, 2)
    assert err.value.reason.startswith("unexpected 'say'")


RULES = [
    ("((true) (do our {5} (shoot)))", A.SimpleRule(TRUE, (SHOOT,))),
    ('((true) "D" (do our {5} (shoot)))', A.SimpleRule(TRUE, (A.DirNamed("D"), SHOOT))),
    ("((true) ((false) (do our {5} (shoot))) r1)",
     A.NestedRule(TRUE, (A.SimpleRule(A.CondFalse(), (SHOOT,)), A.IdRule(A.IdList(("r1",)))))),
    ("((true) (r1 r2) all)",
     A.NestedRule(TRUE, (A.IdRule(A.IdList(("r1", "r2"))), A.IdRule(A.AllIds())))),
    ("r1", A.IdRule(A.IdList(("r1",)))),
    ("all", A.IdRule(A.AllIds())),
]


@pytest.mark.parametrize(("text", "tree"), RULES)
def test_rules(text, tree):
    assert parse(text, "rule") == tree


ACTIONS = [
    ("(pos (pt 1 2))", A.ActPos(P12)),
    ("(home (null))", A.ActHome(A.RegNull())),
    ("(bto (pt 1 2) {p})", A.ActBallTo(P12, frozenset("p"))),
    ("(bto (pt 1 2) {s c d p})", A.ActBallTo(P12, frozenset("pdcs"))),
    ("(bto (pt 1 2) {pdcs})", A.ActBallTo(P12, frozenset("pdcs"))),
    ("(bto {5})", A.ActBallTo(S5)),
    ("(mark {5})", A.ActMark(S5)),
    ("(markl {5})", A.ActMarkLine(S5)),
    ("(markl (pt 1 2))", A.ActMarkLine(P12)),
    ("(oline (pt 1 2))", A.ActOffsideLine(P12)),
    ("(htype 3)", A.ActHetType(3)),
    ("(pass (pt 1 2))", A.ActPass(P12)),
    ("(pass {5})", A.ActPass(S5)),
    ("(dribble (pt 1 2))", A.ActDribble(P12)),
    ("(clear (pt 1 2))", A.ActClear(P12)),
    ("(shoot)", A.ActShoot()),
    ("(hold)", A.ActHold()),
    ("(intercept)", A.ActIntercept()),
    ("(tackle {5})", A.ActTackle(S5)),
    ('"Act"', A.ActNamed("Act")),
]


@pytest.mark.parametrize(("text", "tree"), ACTIONS)
def test_actions(text, tree):
    assert parse(text, "action") == tree


def test_directives():
    assert parse("(dont opp {0} (hold) (shoot))", "directive") == A.DirCommand(
        False, "opp", A.UnumSet((0,)), (A.ActHold(), A.ActShoot()))
    assert parse('"Dir"', "directive") == A.DirNamed("Dir")


CONDITIONS = [
    ("(true)", TRUE),
    ("(false)", A.CondFalse()),
    ("(ppos opp {1 2} 1 2 (pt 1 2))", A.CondPPos("opp", A.UnumSet((1, 2)), 1, 2, P12)),
    ("(bpos (null))", A.CondBPos(A.RegNull())),
    ("(bowner our {X})", A.CondBOwner("our", A.UnumSet((A.UnumVar("X"),)))),
    ("(and (true) (false))", A.CondAnd((TRUE, A.CondFalse()))),
    ("(or (true))", A.CondOr((TRUE,))),
    ("(not (true))", A.CondNot(TRUE)),
    ("(time >= 100)", A.Comparison("time", ">=", 100)),
    ("(opp_goals == 2)", A.Comparison("opp_goals", "==", 2)),
    ("(our_goals != 0)", A.Comparison("our_goals", "!=", 0)),
    ("(goal_diff < -1)", A.Comparison("goal_diff", "<", -1)),
    ("(3 < time)", A.Comparison("time", ">", 3)),
    ("(3 <= our_goals)", A.Comparison("our_goals", ">=", 3)),
    ("(3 > goal_diff)", A.Comparison("goal_diff", "<", 3)),
    ("(3 >= opp_goals)", A.Comparison("opp_goals", "<=", 3)),
    ("(3 == time)", A.Comparison("time", "==", 3)),
    ("(unum X {1 2})", A.CondUnum(A.UnumVar("X"), A.UnumSet((1, 2)))),
    ('(unum "X" {0})', A.CondUnum(A.UnumVar("X", True), A.UnumSet((0,)))),
    ('"Cond"', A.CondNamed("Cond")),
]


@pytest.mark.parametrize(("text", "tree"), CONDITIONS)
def test_conditions(text, tree):
    assert parse_condition(text) == tree


@pytest.mark.parametrize("mode", A.PLAY_MODES)
def test_every_play_mode(mode):
    assert parse_condition(f"(playm {mode})") == A.CondPlayMode(mode)


REGIONS = [
    ("(null)", A.RegNull()),
    ("(pt 1 2)", P12),
    ("(quad (pt 0 0) (pt 1 0) (pt 1 1) (pt 0 1))",
     A.RegQuad((A.PtXY(0, 0), A.PtXY(1, 0), A.PtXY(1, 1), A.PtXY(0, 1)))),
    ("(arc (pt 1 2) 0 5.5 -90 180)", A.RegArc(P12, 0, 5.5, -90, 180)),
    ("(reg (null) (pt 1 2))", A.RegUnion((A.RegNull(), P12))),
    ("(tri (pt 0 0) (pt 1 0) (pt 1 2))", A.RegTri((A.PtXY(0, 0), A.PtXY(1, 0), P12))),
    ("(rec (pt 0 0) (pt 1 2))", A.RegRec((A.PtXY(0, 0), P12))),
    ('"Reg"', A.RegNamed("Reg")),
]


@pytest.mark.parametrize(("text", "tree"), REGIONS)
def test_regions(text, tree):
    assert parse(text, "region") == tree


POINTS = [
    ("(pt 1 2)", P12),
    ("(pt -1.5 .5)", A.PtXY(-1.5, 0.5)),
    ("(pt 1 2 (pt ball))", A.PtRel(1, 2, A.PtBall())),
    ("(pt ball)", A.PtBall()),
    ("(pt our 7)", A.PtPlayer("our", 7)),
    ("(pt opp X)", A.PtPlayer("opp", A.UnumVar("X"))),
    ('(pt opp "X")', A.PtPlayer("opp", A.UnumVar("X", True))),
    ("((pt 1 2))", P12),
    ("((pt 1 2) + (pt ball))", A.PtArith("+", P12, A.PtBall())),
    ("((pt 1 2) - (pt ball) - (pt 3 4))",  # left-associative
     A.PtArith("-", A.PtArith("-", P12, A.PtBall()), A.PtXY(3, 4))),
    ("((pt 1 2) + (pt ball) * (pt 3 4))",  # * binds tighter than +
     A.PtArith("+", P12, A.PtArith("*", A.PtBall(), A.PtXY(3, 4)))),
    ("((pt 1 2) / (pt ball) - (pt 3 4))",
     A.PtArith("-", A.PtArith("/", P12, A.PtBall()), A.PtXY(3, 4))),
    ("(((pt 1 2) + (pt ball)) * (pt 3 4))",
     A.PtArith("*", A.PtArith("+", P12, A.PtBall()), A.PtXY(3, 4))),
]


@pytest.mark.parametrize(("text", "tree"), POINTS)
def test_points(text, tree):
    assert parse(text, "point") == tree


def test_unum_sets_keep_ints_variables_and_quoted_names_in_order():
    cond = parse_condition('(bowner our {0 11 X "Y 1" -3})')
    assert cond.players.items == (0, 11, A.UnumVar("X"), A.UnumVar("Y 1", True), -3)


def test_start_symbols_are_checked():
    with pytest.raises(ValueError):
        parse("(true)", "nonsense")
    with pytest.raises(TypeError):
        parse(b"(true)")  # type: ignore[arg-type]
