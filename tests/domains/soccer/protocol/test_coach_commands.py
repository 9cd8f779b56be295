"""Online-coach, trainer and connection messages, read with the server's sscanf formats."""

from __future__ import annotations

import pytest

from domains.soccer.protocol import coach_commands as K
from domains.soccer.protocol.commands import Bye, CommandError, Compression, Done
from domains.soccer.protocol.connect import (
    CoachInit,
    PlayerInit,
    Reconnect,
    TrainerInit,
    parse_online_coach_init,
    parse_player_init,
    parse_trainer_init,
)
from domains.soccer.protocol.scan import scanf
from domains.soccer.server.field import PlayMode

XPM = ('(team_graphic (3 1 "8 8 1 1" "a c #ffffff"' + ' "aaaaaaaa"' * 8 + "))")


def _reply(fn, text):
    with pytest.raises(CommandError) as err:
        fn(text)
    return err.value.reply


def test_scanf_quirks():
    assert scanf("(move (ball) 1 2 x)", " ( move ( %127[^)] ) %lf %lf %lf ") == (3, ["ball", 1.0, 2.0], None)
    assert scanf("", " ( %s")[0] == -1  # input ran out before the first conversion
    assert scanf("(init", " ( init ( version %lf ) ) ")[0] == -1
    assert scanf("(init)", " ( init ( version %lf ) ) ")[0] == 0
    # "+-_" in a scanset is the range '+'..'_', which includes '.', digits, '<', '@', 'A'-'Z'
    assert scanf("a.b<c@D", "%15[+-_a-z]")[1] == ["a.b<c@D"]
    assert scanf("x y", "%s %n")[2] == 2


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(look)", K.Look()),
        ("( look )", K.Look()),
        ("(look please)", K.Look()),  # trailing text is ignored
        ("(eye on)", K.Eye(True)),
        ("(eye off)", K.Eye(False)),
        ('(say (freeform "ref msg 0 at 0"))', K.CoachSay('(freeform "ref msg 0 at 0")')),
        ('(say (define (definec "A" (true))))', K.CoachSay('(define (definec "A" (true)))')),
        ("(change_player_type 3 5)", K.ChangePlayerType(3, 5)),
        ("(change_player_type 3 goalie)", K.ChangePlayerType(3, None, goalie=True)),
        ("(team_names)", K.TeamNames()),
        ("(check_ball)", K.CheckBall()),
        ("(compression 3)", Compression(3)),
        ("(done)", Done()),
        ("(bye)", Bye()),
    ],
)
def test_online_coach_commands(text, expected):
    assert K.parse_online_coach(text) == expected


def test_online_coach_errors():
    assert _reply(K.parse_online_coach, "(eye maybe)") == "(error illegal_command_form)"
    assert _reply(K.parse_online_coach, "(change_player_type x)") == "(error illegal_command_form)"
    assert _reply(K.parse_online_coach, "(compression 12)") == "(error illegal_command_form)"
    assert _reply(K.parse_online_coach, "(dash 100)") == "(error unknown_command)"
    assert _reply(K.parse_online_coach, "look") == "(error illegal_command_form)"
    assert _reply(K.parse_online_coach, "(say )") == "(error could_not_parse_say)"


def test_team_graphic():
    tg = K.parse_online_coach(XPM)
    assert (tg.x, tg.y, tg.size, tg.xpm_valid()) == (3, 1, (8, 8), True)
    bad = K.parse_online_coach('(team_graphic (0 0 "8 8 1 1" "a c #fff" "aaa"))')
    assert not bad.xpm_valid()


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(start)", K.Start()),
        ("(change_mode play_on)", K.ChangeMode(PlayMode.play_on)),
        ("(change_mode kick_off_l)", K.ChangeMode(PlayMode.kick_off_l)),
        ("(move (ball) 1 2)", K.MoveBall(1.0, 2.0)),
        ("(move (ball) 1 2 3)", K.MoveBall(1.0, 2.0)),  # the server ignores a lone direction
        ("(move (ball) 0.5 0 0 0 0)", K.MoveBall(0.5, 0.0, (0.0, 0.0))),
        ("(move (ball) 1 2 x)", K.MoveBall(1.0, 2.0)),
        ("(move (player HELIOS 3) 1 2)", K.MovePlayer("HELIOS", 3, 1.0, 2.0)),
        ("(move (player l 1) 0 0 90)", K.MovePlayer("l", 1, 0.0, 0.0, 90.0)),
        ("(move (player l 1) 0 0 0 0.5 -1)", K.MovePlayer("l", 1, 0.0, 0.0, 0.0, (0.5, -1.0))),
        ("(look)", K.Look()),
        ("(eye on)", K.Eye(True)),
        ("(ear on)", K.Ear(True)),
        ("(recover)", K.Recover()),
        ("(check_ball)", K.CheckBall()),
        ("(team_names)", K.TeamNames()),
        ("(change_player_type HELIOS 3 5)", K.ChangePlayerType(3, 5, team="HELIOS")),
        ("(say hello world)", K.TrainerSay("hello world")),
        ("(done)", Done()),
    ],
)
def test_trainer_commands(text, expected):
    assert K.parse_trainer(text) == expected


@pytest.mark.parametrize(
    ("text", "reply"),
    [
        ("(change_mode foo)", "(error illegal_mode)"),
        ("(change_mode)", "(error illegal_command_form)"),
        ("(move (ball) 1 2 3 4)", "(error illegal_command_form)"),
        ("(move (player l 1) 1 2 3 4)", "(error illegal_command_form)"),
        ("(move (ball) 1 x)", "(error illegal_object_form)"),
        ("(move (ball) nan 0)", "(error illegal_object_form)"),
        ("(move (player HELIOS 12) 1 2)", "(error illegal_object_form)"),
        ("(move (goal) 1 2)", "(error illegal_object_form)"),
        ('(say "hi")', "(error illegal_command_form)"),
        ("(ear foo)", "(error illegal_command_form)"),
        ("(change_player_type HELIOS 3)", "(error illegal_command_form)"),
        ("(kick 10 0)", "(error unknown_command)"),
    ],
)
def test_trainer_errors(text, reply):
    assert _reply(K.parse_trainer, text) == reply


def test_trainer_say_is_cut_to_freeform_msg_size():
    assert K.parse_trainer("(say " + "a" * 200 + ")", freeform_msg_size=128).message == "a" * 128


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(init HELIOS_L (version 19))", PlayerInit("HELIOS_L", 19.0)),
        ("(init PYRUS (version 18)(goalie))", PlayerInit("PYRUS", 18.0, True)),
        ("(init H (goalie) (version 18))", PlayerInit("H", 18.0, True)),
        ("(init HELIOS)", PlayerInit("HELIOS", 3.0)),
        ("(reconnect HELIOS 3)", Reconnect("HELIOS", 3)),
    ],
)
def test_player_init(text, expected):
    assert parse_player_init(text) == expected


@pytest.mark.parametrize(
    ("text", "reply"),
    [
        ("(init (version 19))", "(error illegal_teamname)"),
        ("(init HELIOS_base_too_long (version 19))", "(error illegal_teamname_or_too_long_teamname)"),
        ("(init HELIOS (version 19)", "(error illegal_command_form)"),
        ("(init HELIOS (goalies))", "(error illegal_command_form)"),
        ("(init HELIOS (version x))", "(error illegal_command_form)"),
        ("(reconnect HELIOS)", "(error illegal_command_form)"),
        ("(dash 100)", "(error unknown_command)"),
    ],
)
def test_player_init_errors(text, reply):
    assert _reply(parse_player_init, text) == reply


def test_coach_inits():
    assert parse_online_coach_init("(init HELIOS_L (version 19))") == CoachInit("HELIOS_L", "", 19.0)
    assert parse_online_coach_init("(init HELIOS coachy (version 19))") == CoachInit("HELIOS", "coachy", 19.0)
    assert _reply(parse_online_coach_init, "(init HELIOS (version 4))") == "(error illegal_client_version)"
    # the server's quirk: without a version the coach-name scan fails on ")"
    assert _reply(parse_online_coach_init, "(init HELIOS)") == "(error illegal_command_form)"
    assert _reply(parse_online_coach_init, "(look)") == "(error illegal_command_form)"
    assert parse_trainer_init("(init (version 19))") == TrainerInit(19.0)
    assert parse_trainer_init("(init)") == TrainerInit(3.0)
    assert _reply(parse_trainer_init, "(init") == "(error illegal_command_form)"
    assert _reply(parse_trainer_init, "(init (version 0.5))") == "(error illegal_command_form)"
