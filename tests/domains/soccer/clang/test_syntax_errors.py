"""Tokens exactly as the server reads them, and the forms it rejects."""

from __future__ import annotations

import pytest

from domains.soccer.clang import ast as A
from domains.soccer.clang.grammar import KEYWORDS, is_variable
from domains.soccer.clang.parser import MAX_DEPTH, ClangSyntaxError, parse, parse_condition


def error(text: str, start: str = "command") -> ClangSyntaxError:
    with pytest.raises(ClangSyntaxError) as info:
        parse(text, start)
    return info.value


# ------------------------------------------------------------------ variables
@pytest.mark.parametrize("name", ["a1", "b", "e_x", "our_team", "q", "r2", "t", "zz", "X", "C1", "D", "P",
                                  "S", "_x", "ourx", "alls", "onx"])
def test_what_may_be_a_variable(name):
    assert parse(f"(rule (on {name}))") == A.RuleMsg((A.Activation(True, A.IdList((name,))),))
    assert is_variable(name)


@pytest.mark.parametrize("name", ["cx", "dx", "px", "sx", "c", "d", "p", "s", "pass1", "defend"])
def test_variables_cannot_start_with_c_d_p_or_s(name):
    exc = error(f"(rule (on {name}))")
    assert (exc.line, exc.column) == (1, 11)
    assert "variable" in exc.expected
    assert not is_variable(name)


@pytest.mark.parametrize("word", sorted(KEYWORDS - {"c", "d", "p", "s"}))
def test_keywords_are_never_variables(word):
    exc = error(f"(delete (x {word}))")
    assert exc.column == 12, exc
    assert not is_variable(word)


@pytest.mark.parametrize(("start", "glued", "spaced"), [
    ("message", "(define (defineruler1 direc r2))", "(define (definerule r1 direc r2))"),
    ("directive", "(dontour {1} (shoot))", "(dont our {1} (shoot))"),
    ("condition", "(playmplay_on)", "(playm play_on)"),
    ("action", "(bto (pt 0 0) {pdcs})", "(bto (pt 0 0) {p d c s})"),
])
def test_words_split_at_the_longest_keyword_like_flex_does(start, glued, spaced):
    assert parse(glued, start) == parse(spaced, start)


def test_digits_cannot_start_a_variable():
    exc = error("(delete 1abc)")
    assert exc.column == 9 and "variable" in exc.expected


# -------------------------------------------------------------------- numbers
@pytest.mark.parametrize(("text", "value"), [
    ("5", 5), ("+5", 5), ("-5", -5), ("007", 7), ("1.5", 1.5), (".5", 0.5), ("-.5", -0.5),
    ("+2.25", 2.25), ("1e3", 1000.0), ("1E3", 1000.0), ("1e+3", 1000.0), ("2.5e-1", 0.25),
    ("-2.5E-1", -0.25), (".5e1", 5.0),
])
def test_number_forms(text, value):
    point = parse(f"(pt {text} 0)", "point")
    assert point.x == value
    assert type(point.x) is (int if text.lstrip("+-").isdigit() else float)


@pytest.mark.parametrize(("text", "column"), [
    ("1.", 6), (".", 5), ("1.e3", 6), ("1e", 6), ("--1", 5), ("0x1F", 6), ("1,5", 6),
])
def test_malformed_numbers(text, column):
    exc = error(f"(pt {text} 0)", "point")
    assert (exc.line, exc.column) == (1, column), exc.reason


@pytest.mark.parametrize(("text", "column"), [
    ("(htype 1.5)", 8), ("(htype 1e2)", 8), ("(tackle {1.0})", 10), ("(pass {1e1})", 8),
])
def test_integer_places_take_only_integers(text, column):
    exc = error(text, "action")
    assert "integer" in exc.expected and exc.column == column


@pytest.mark.parametrize(("text", "ok"), [
    ("2147483647", True), ("-2147483648", True), ("+0002147483647", True),
    ("2147483648", False), ("-2147483649", False), ("9" * 5000, False),
])
def test_integers_are_32_bit_like_the_servers(text, ok):
    if ok:
        assert parse(f"(htype {text})", "action") == A.ActHetType(int(text))
    else:
        exc = error(f"(htype {text})", "action")
        assert exc.column == 8 and "integer out of range" in exc.reason and not exc.internal


def test_non_finite_numbers_are_rejected_with_their_position():
    exc = error("(pt 1e999 0)", "point")
    assert (exc.line, exc.column) == (1, 5)
    assert "out of range" in exc.reason


# ---------------------------------------------------------------- quoted names
@pytest.mark.parametrize("name", ["a", "A b", "x.y+z-w*v/u?t<s>r_q", "(paren)", "0 9"])
def test_quoted_name_characters(name):
    assert parse_condition(f'"{name}"') == A.CondNamed(name)


@pytest.mark.parametrize(("text", "column"), [
    ('""', 1), ('"a,b"', 1), ('"a"b"', 4), ('"tab\there"', 1), ('"new\nline"', 1), ('"é"', 1),
    ('"unterminated', 1),
])
def test_bad_quoted_names(text, column):
    exc = error(text, "condition")
    assert (exc.line, exc.column) == (1, column), exc.reason


# ------------------------------------------------------------------ ball moves
def test_ball_move_sets_lex_letter_by_letter():
    together = parse("(bto (pt 0 0) {pdcs})", "action")
    spaced = parse("(bto (pt 0 0) { p d c s })", "action")
    repeated = parse("(bto (pt 0 0) {sp ps dc})", "action")
    assert together == spaced == repeated
    assert together.moves == frozenset("pdcs")


@pytest.mark.parametrize(("text", "column"), [
    ("(bto (pt 0 0) {})", 16), ("(bto (pt 0 0) {x})", 16), ("(bto (pt 0 0) {pq})", 17),
    ("(bto (pt 0 0) {1})", 16), ("(bto (pt 0 0) {do})", 16), ("(mark {p})", 8),
    ("(bto (pt 0 0))", 14),
])
def test_bad_ball_move_sets(text, column):
    exc = error(text, "action")
    assert (exc.line, exc.column) == (1, column), exc.reason


# ------------------------------------------------------------------ whitespace
def test_space_tab_and_newline_separate_tokens():
    assert parse("(rule\t(on\n x)  )") == parse("(rule (on x))")


@pytest.mark.parametrize("char", ["\r", "\f", "\v", "\x00", "\u00a0"])
def test_other_whitespace_is_an_error(char):
    exc = error(f"(rule{char}(on x))")
    assert exc.column == 6
    assert "character" in exc.reason


# ------------------------------------------------------------------- structure
@pytest.mark.parametrize(("text", "column"), [
    ("", 1),
    ("(", 2),
    ("(rule", 6),
    ("(rule (on x)", 13),
    ("(rule (on x)))", 14),
    ("(rule (on x)) (rule (on y))", 15),
    ("(rule)", 6),
    ("(rule (on))", 10),
    ("(delete)", 8),
    ("(delete ())", 10),
    ("(meta)", 6),
    ("(meta (ver x))", 12),
    ("(define)", 8),
    ("(define (definec C (true)))", 18),
    ('(define (definerule "r1" direc r2))', 21),
    ("(define (definerule r1 rule r2))", 24),
    ("(define (definerule r1 direc ((true))))", 37),
    ("(info)", 6),
    ("(info (1 (true)))", 16),
    ("(info (1.5 (true) \"D\"))", 8),
    ("(freeform hello)", 11),
    ("(unsupported_clang x)", 20),
    ("(say (say (delete all)))", 7),
    ("(hear 1 online_coach_left (delete all))", 27),
    ("(hear 1 online_coach_up 2 (delete all))", 9),
    ("(shoot)", 2),
])
def test_rejected_messages(text, column):
    exc = error(text)
    assert (exc.line, exc.column) == (1, column), exc.reason
    assert exc.reason.startswith("unexpected")


@pytest.mark.parametrize(("text", "column"), [
    ("(ppos our {1} 1 (null))", 17), ("(ppos our {} 1 2 (null))", 12), ("(ppos 1 2 (null))", 7),
    ("(bowner {1})", 9), ("(bowner our 1)", 13), ("(playm play)", 8), ("(playm ko)", 8),
    ("(playm ko_left)", 8), ("(and)", 5), ("(or)", 4), ("(not)", 5), ("(not (true) (true))", 13),
    ("(time = 1)", 7), ("(time => 1)", 7), ("(time < x)", 9), ("(1 < 2)", 6), ("(time < time)", 9),
    ("(unum 1 {1})", 7), ("(unum X)", 8), ("(true x)", 7), ("true", 1), ("(bpos)", 6),
    ("(bpos (pt ball) (pt ball))", 17),
])
def test_rejected_conditions(text, column):
    exc = error(text, "condition")
    assert (exc.line, exc.column) == (1, column), exc.reason


@pytest.mark.parametrize(("text", "column"), [
    ("(pt 1)", 6), ("(pt 1 2 3)", 9), ("(pt our)", 8), ("(pt our 1.5)", 9), ("(pt all 1)", 5),
    ("(pt ball 1)", 10), ("()", 2), ("((pt 1 2) +)", 12), ("((pt 1 2) + + (pt 1 2))", 13),
    ("((pt 1 2) % (pt 1 2))", 11), ("(pt 1 2 (null))", 10),
])
def test_rejected_points(text, column):
    exc = error(text, "point")
    assert (exc.line, exc.column) == (1, column), exc.reason


@pytest.mark.parametrize(("text", "column"), [
    ("(quad (pt 0 0) (pt 1 0) (pt 1 1))", 33), ("(tri (pt 0 0) (pt 1 0))", 23),
    ("(rec (pt 0 0))", 14), ("(arc (pt 0 0) 1 2 3)", 20), ("(reg)", 5), ("(null 1)", 7),
    ("(rec (null) (pt 1 1))", 7), ("(arc (null) 1 2 3 4)", 7),
])
def test_rejected_regions(text, column):
    exc = error(text, "region")
    assert (exc.line, exc.column) == (1, column), exc.reason


def test_error_positions_count_lines_and_columns():
    exc = error("(rule\n  (on\n    our))")
    assert (exc.line, exc.column) == (3, 5)
    assert exc.expected == ('"("', '"all"', "variable")
    assert str(exc).startswith("3:5 unexpected 'our'")


def test_end_of_input_is_reported_at_the_end():
    exc = error("(rule\n (on x)")
    assert (exc.line, exc.column) == (2, 8)
    assert "end of input" in exc.reason


def test_nesting_is_bounded_and_reported_where_it_gets_too_deep():
    deep = "(not " * (MAX_DEPTH - 1) + "(true)" + ")" * (MAX_DEPTH - 1)
    assert isinstance(parse_condition(deep), A.CondNot)
    exc = error("(not " * MAX_DEPTH + "(true)" + ")" * MAX_DEPTH, "condition")
    assert (exc.line, exc.column) == (1, 5 * MAX_DEPTH + 1)
    assert "nested deeper" in exc.reason


def test_syntax_errors_are_value_errors_with_no_internal_flag():
    exc = error("(")
    assert isinstance(exc, ValueError)
    assert exc.internal is False
