"""Player command parsing as the server's flex lexer and bison grammar do it."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from domains.soccer.protocol import commands as C
from domains.soccer.protocol.commands import CommandError, parse_player

ILLEGAL = "(error illegal_command_form)"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(dash 100)", C.Dash(100.0, 0.0)),
        ("(dash -50.5 1e2)", C.Dash(-50.5, 100.0)),
        ("(dash .5)", C.Dash(0.5)),
        ("(dash +5)", C.Dash(5.0)),
        ("(dash\t100\n)", C.Dash(100.0)),
        ("( dash 100 )", C.Dash(100.0)),
        ("(dash (l 100 0) (r 50 10))", C.DashLegs((100.0, 0.0), (50.0, 10.0))),
        ("(dash (right 50 10)(left 20 -30))", C.DashLegs((20.0, -30.0), (50.0, 10.0))),
        ("(dash (r 50 10))", C.DashLegs(None, (50.0, 10.0))),
        ("(turn 30)", C.Turn(30.0)),
        ("(turn_neck -90)", C.TurnNeck(-90.0)),
        ("(kick 100 -30)", C.Kick(100.0, -30.0)),
        ("(long_kick 10 10)", C.LongKick(10.0, 10.0)),
        ("(catch 45)", C.Catch(45.0)),
        ("(tackle 50)", C.Tackle(50.0, None)),
        ("(tackle 50 on)", C.Tackle(50.0, True)),
        ("(tackle -30 false)", C.Tackle(-30.0, False)),
        ("(move -10 20)", C.Move(-10.0, 20.0)),
        ("(say hello world)", C.Say("hello world")),
        ('(say "hi there")', C.Say("hi there")),
        ("(say RBV95R<I9U)", C.Say("RBV95R<I9U")),
        ("(change_view wide high)", C.ChangeView("wide", "high")),
        ("(change_view narrow)", C.ChangeView("narrow", None)),
        ("(change_focus 10 5)", C.ChangeFocus(10.0, 5.0)),
        ("(pointto 10 20)", C.PointTo(10.0, 20.0)),
        ("(pointto off)", C.PointTo(None, None)),
        ("(attentionto our 5)", C.AttentionTo("our", 5)),
        ("(attentionto left 5)", C.AttentionTo("l", 5)),
        ("(attentionto HELIOS_base 5)", C.AttentionTo("HELIOS_base", 5)),
        ("(attentionto off)", C.AttentionTo(None)),
        ("(ear (on our partial))", C.Ear(True, "our", "partial")),
        ("(ear (on HELIOS c))", C.Ear(True, "HELIOS", "complete")),
        ("(ear (off opp))", C.Ear(False, "opp", None)),
        ("(ear (on p))", C.Ear(True, None, "partial")),
        ("(ear (off))", C.Ear(False)),
        ("(clang (ver 7 16))", C.Clang(7, 16)),
        ("(compression 3)", C.Compression(3)),
        ("(sense_body)", C.SenseBody()),
        ("(score)", C.Score()),
        ("(synch_see)", C.SynchSee()),
        ("(gaussian_see)", C.GaussianSee()),
        ("(done)", C.Done()),
        ("(bye)", C.Bye()),
    ],
)
def test_every_command_form(text, expected):
    assert parse_player(text) == (expected,)


@pytest.mark.parametrize(
    "text",
    [
        "", "   ", "(foo)", "(dash)", "(dash 1.)", "(dash 10abc)", "(dash 100-5)", "(dash inf)",
        "(dash 1_0)", "(turn 1 2)", "(kick 100)", "(dash (l 1 2)(l 1 2))", "(dash (l 1))",
        "(compression 3.0)", "(attentionto our 5.0)", "(clang (ver 7))", "(change_view huge)",
        "(change_view normal on)", "(tackle 50 maybe)", "(say a,b)", "(dash 100", "dash 100",
        "(dash 100))", "(turn\r30)", "(dashes 100)", "(Dash 100)",
    ],
)
def test_illegal_forms(text):
    with pytest.raises(CommandError) as err:
        parse_player(text)
    assert err.value.reply == ILLEGAL


def test_several_commands_in_one_message():
    assert parse_player("(turn 30)(dash 100)(say hi)") == (
        C.Turn(30.0), C.Dash(100.0), C.Say("hi"))


def test_an_error_keeps_the_commands_before_it():
    # bison runs each command's action when it is reduced: the server has executed the turn.
    with pytest.raises(CommandError) as err:
        parse_player("(turn 30)(change_view normal)(dash abc)(kick 1 2)")
    assert err.value.reply == ILLEGAL
    assert err.value.parsed == (C.Turn(30.0), C.ChangeView("normal"))


def test_unquoted_say_runs_to_the_last_parenthesis():
    # flex's longest match: the say token swallows the following command.
    assert parse_player("(say hi)(dash 100)") == (C.Say("hi)(dash 100"),)
    # a quote ends the say alphabet, so the quoted form is lexed token by token
    assert parse_player('(say "hi")(dash 100)') == (C.Say("hi"), C.Dash(100.0))


def test_keywords_need_the_whole_word_and_numbers_beat_words_on_ties():
    assert parse_player("(dash 1e5)") == (C.Dash(100000.0),)
    assert parse_player("(dash -5 -0.5)") == (C.Dash(-5.0, -0.5),)
    with pytest.raises(CommandError):
        parse_player("(dash 1e)")  # the word "1e" is longer than the number "1"


def test_results_are_cached_and_immutable():
    first = parse_player("(kick 87.25 -13.5)")
    assert parse_player("(kick 87.25 -13.5)") is first
    with pytest.raises(AttributeError):
        first[0].power = 1.0  # type: ignore[misc]


_number = st.one_of(
    st.integers(-1000, 1000).map(str),
    st.floats(-1000, 1000, allow_nan=False).map(lambda x: f"{x:.4f}"),
    st.floats(0.001, 999, allow_nan=False).map(lambda x: f"{x:.2e}"),
)


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(["dash", "turn", "turn_neck", "kick", "catch", "move", "change_focus",
                        "long_kick"]), st.lists(_number, min_size=1, max_size=2))
def test_fast_path_agrees_with_the_general_parser(name, numbers):
    text = f"({name} {' '.join(numbers)})"
    try:
        general = C._parse_general(text)
    except CommandError:
        general = None
    C._CACHE.clear()
    try:
        fast = parse_player(text)
    except CommandError:
        fast = None
    assert fast == general
