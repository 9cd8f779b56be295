"""The rule base: a coach's game of messages, and what applies to whom (see game.py)."""

from __future__ import annotations

import pytest

from domains.soccer.clang import ast as A
from domains.soccer.clang.eval import ClangEvalError
from domains.soccer.clang.parser import parse
from domains.soccer.clang.rules import RuleBase

from .game import STATE

DEFINITIONS = [
    '(define (definer "Mid" (rec (pt 0 -10) (pt 40 10))) (definec "Ours" (bowner our {0})))',
    '(define (defined "Run" (do our {9 10} (pos "Mid"))) (definea "Go" (dribble "Mid")))',
    "(define (definerule owner direc ((bowner our {X}) (do our {X} (shoot)) (do our {2} (pass {X})))))",
    '(define (definerule run direc ("Ours" "Run" (dont our {1} "Go"))))',
    "(define (definerule late direc ((time > 1000)"
    " ((playm play_on) (do our {9} (hold)))"
    " ((playm ko_our) (do our {9} (intercept))))))",
    "(define (definerule never direc ((time > 5000) ((true) (do our {0} (hold))))))",
    "(define (definerule mine direc ((true) (do our {Y} (pos (pt our Y))))))",
    "(define (definerule opp4 model ((ppos opp {4} 1 1 (arc (pt ball) 0 3 0 360))"
    " (do opp {4} (mark {5})))))",
    "(define (definerule both direc ((bpos \"Mid\") owner late)))",
]


def base_with(*messages: str, cycle: int = 0) -> RuleBase:
    base = RuleBase()
    for text in DEFINITIONS + list(messages):
        assert base.apply(parse(text), cycle) == []
    return base


def actions(advice) -> list[tuple[str | None, str]]:
    return [(a.rule, type(a.directive.actions[0]).__name__) for a in advice]


def test_defined_rules_start_off():
    base = base_with()
    assert set(base.rules) == {"owner", "run", "late", "never", "mine", "opp4", "both"}
    assert base.active == frozenset()
    for unum in range(1, 12):
        assert base.directives_for(STATE, unum) == []


def test_switching_rules_on_and_off():
    base = base_with("(rule (on owner))")
    assert base.is_active("owner")
    [advice] = base.directives_for(STATE, 5)
    assert advice.directive == A.DirCommand(True, "our", A.UnumSet((A.UnumVar("X"),)), (A.ActShoot(),))
    assert advice.variables == {"X": 5} and advice.rule == "owner" and not advice.model
    base.apply(parse("(rule (off owner))"))
    assert base.directives_for(STATE, 5) == []


def test_variables_bound_by_the_condition_reach_every_directive():
    base = base_with("(rule (on owner))")
    [to_2] = base.directives_for(STATE, 2)
    assert to_2.directive.actions == (A.ActPass(A.UnumSet((A.UnumVar("X"),))),)
    assert to_2.variables == {"X": 5}  # pass to the owner, 5
    assert base.directives_for(STATE, 9) == []
    assert base.directives_for(STATE, 5, team="opp") == []


def test_a_free_variable_in_the_directive_is_the_player_asking():
    base = base_with("(rule (on mine))")
    [advice] = base.directives_for(STATE, 9)
    assert advice.variables == {"Y": 9}


def test_named_conditions_directives_and_actions_are_resolved():
    base = base_with("(rule (on run))")
    [nine] = base.directives_for(STATE, 9)
    assert nine.directive == A.DirCommand(True, "our", A.UnumSet((9, 10)), (A.ActPos(A.RegNamed("Mid")),))
    [one] = base.directives_for(STATE, 1)
    assert not one.directive.positive
    assert base.definitions.resolve_action(one.directive.actions[0]) == A.ActDribble(A.RegNamed("Mid"))
    assert base.directives_for(STATE, 9, team="opp") == []


def test_nested_rules_and_their_outer_condition():
    base = base_with("(rule (on (late never)))")
    assert actions(base.directives_for(STATE, 9)) == [("late", "ActHold")]
    kick_off = STATE.model_copy(update={"play_mode": "ko_our"})
    assert actions(base.directives_for(kick_off, 9)) == [("late", "ActIntercept")]
    early = STATE.model_copy(update={"time": 900})
    assert base.directives_for(early, 9) == []  # the outer (time > 1000) fails: nothing inside applies


def test_rules_made_of_other_rules_apply_them_whether_on_or_not():
    base = base_with("(rule (on both))")
    assert not base.is_active("owner")
    assert actions(base.directives_for(STATE, 5)) == [("both", "ActShoot")]
    assert actions(base.directives_for(STATE, 9)) == [("both", "ActHold")]
    away = STATE.model_copy(update={"ball": (-30.0, 0.0)})
    assert base.directives_for(away, 5) == []  # the ball is not in "Mid"


def test_model_rules_describe_the_opponents():
    base = base_with("(rule (on all))")
    [advice] = base.directives_for(STATE, 4, team="opp", model=True)
    assert advice.model and advice.rule == "opp4"
    assert base.directives_for(STATE, 4, team="opp") == []  # directive rules only, by default
    assert actions(base.directives_for(STATE, 5, model=None)) == [
        ("owner", "ActShoot"), ("mine", "ActPos"), ("both", "ActShoot"),  # definition order
    ]


def test_delete_and_redefine():
    base = base_with("(rule (on all))")
    assert base.apply(parse("(delete owner)")) == []
    assert "owner" not in base.rules and not base.is_active("owner")
    assert base.apply(parse("(delete (owner late))")) == ["no rule named 'owner'"]
    assert base.apply(parse("(rule (on owner))")) == ["no rule named 'owner'"]
    assert base.is_active("mine")
    base.apply(parse("(define (definerule mine direc ((false) (do our {0} (hold)))))"))
    assert not base.is_active("mine")  # a redefined rule starts off again
    base.apply(parse("(delete all)"))
    assert base.rules == {} and base.active == frozenset()
    assert "Mid" in base.definitions.regions  # definitions stay


def test_rule_messages_switch_all_rules():
    base = base_with("(rule (on all) (off (never mine)))")
    assert base.active == {"owner", "run", "late", "opp4", "both"}


def test_errors_skip_the_rule_unless_strict():
    base = base_with(
        '(define (definerule broken direc ("Nope" (do our {0} (hold)))))',
        "(rule (on (broken owner)))",
    )
    assert actions(base.directives_for(STATE, 5)) == [("owner", "ActShoot")]
    assert base.last_errors == [("broken", "no condition named 'Nope' has been defined")]
    with pytest.raises(ClangEvalError):
        base.directives_for(STATE, 5, strict=True)


def test_a_rule_made_of_itself_is_an_error():
    base = base_with("(define (definerule loop direc ((true) loop)))", "(rule (on loop))")
    assert base.directives_for(STATE, 5) == []
    assert base.last_errors == [("loop", "rule 'loop' is defined in terms of itself")]


def test_named_directives_and_actions_follow_chains_and_refuse_cycles():
    base = base_with('(define (defined "D1" "D2") (defined "D2" "D1") (defined "Via" "Run")'
                     ' (definea "A1" "A2") (definea "A2" "A1") (definea "Via" "Go"))',
                     '(define (definerule loopd direc ((true) "D1")))', "(rule (on loopd))")
    assert base.definitions.resolve_directive(A.DirNamed("Via")) == base.definitions.directive("Run")
    assert base.definitions.resolve_action(A.ActNamed("Via")) == A.ActDribble(A.RegNamed("Mid"))
    with pytest.raises(ClangEvalError, match="^directive 'D1' is defined in terms of itself$"):
        base.definitions.resolve_directive(A.DirNamed("D1"))
    with pytest.raises(ClangEvalError, match="^action 'A2' is defined in terms of itself$"):
        base.definitions.resolve_action(A.ActNamed("A2"))
    assert base.directives_for(STATE, 5) == []
    assert base.last_errors == [("loopd", "directive 'D1' is defined in terms of itself")]


def test_version_7_tokens_live_for_their_time_to_live():
    base = base_with()
    base.apply(parse("(advice (250 (true) (do our {9} (hold))))"), cycle=1000)
    base.apply(parse("(info (500 (true) (do opp {4} (shoot))))"), cycle=1000)
    assert actions(base.directives_for(STATE, 9)) == [(None, "ActHold")]  # 1200 < 1000 + 250
    assert base.directives_for(STATE.model_copy(update={"time": 1250}), 9) == []
    assert len(base.directives_for(STATE, 4, team="opp", model=True)) == 1
    base.apply(parse("(advice (clear))"), cycle=1100)
    assert base.directives_for(STATE, 9) == []
    assert len(base.directives_for(STATE, 4, team="opp", model=True)) == 1  # info stays


def test_messages_without_rules_change_nothing():
    base = base_with("(rule (on owner))")
    before = base.directives_for(STATE, 5)
    for text in ['(freeform "hi")', "(meta (ver 8))", "(unsupported_clang)", "(say (meta (ver 7)))"]:
        assert base.apply(parse(text)) == []
    assert base.directives_for(STATE, 5) == before


def test_heard_messages_are_unwrapped():
    base = RuleBase()
    base.apply(parse("(hear 10 online_coach_left 5 (define (definerule r1 direc ((true) (do our {3} (hold))))))"))
    base.apply(parse("(say (rule (on r1)))"))
    assert actions(base.directives_for(STATE, 3)) == [("r1", "ActHold")]
