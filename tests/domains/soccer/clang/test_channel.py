"""The coach channel on timelines worked out by hand.

Defaults: windows of 300 cycles numbered from cycle 1 (cycles 1-300, 301-600,
...), one message of each type per window in play_on, heard 50 cycles later;
outside play_on uncounted and heard the same cycle, one per cycle; freeform
in play_on only at 601-619, 1200-1219, ... cycles after play_on began.
"""

from __future__ import annotations

import pytest

from domains.soccer.clang import ast as A
from domains.soccer.clang.channel import Accepted, ChannelLimits, CoachChannel, Refused, long_names
from domains.soccer.clang.parser import parse

DEFINE = "(define (definec \"C\" (true)))"
RULE = "(rule (on r1))"
DELETE = "(delete r1)"
FREE = '(freeform "hello")'


def run(channel: CoachChannel, start: int, end: int, mode: str) -> list[tuple[int, str]]:
    """Step cycles start..end inclusive; return (cycle, text) of what was heard."""
    heard = []
    for cycle in range(start, end + 1):
        heard += [(d.cycle, d.text) for d in channel.step(cycle, mode)]
    return heard


def test_play_on_messages_are_heard_50_cycles_later():
    ch = CoachChannel()
    result = ch.submit(100, "play_on", DEFINE)
    assert result == Accepted(100, 150, "define", counted=True)
    assert run(ch, 100, 149, "play_on") == []
    assert run(ch, 150, 150, "play_on") == [(150, DEFINE)]
    assert ch.pending == ()


def test_one_message_of_each_type_per_window():
    ch = CoachChannel()
    assert ch.submit(10, "play_on", DEFINE).accepted
    assert ch.submit(11, "play_on", RULE).accepted          # another type: its own allowance
    assert ch.submit(12, "play_on", DELETE).accepted
    refused = ch.submit(300, "play_on", DEFINE)            # cycle 300 is still in window 1-300
    assert refused == Refused(300, "said_too_many_define_messages", refused.detail)
    assert ch.remaining("define", 300) == 0
    assert ch.remaining("define", 301) == 1
    assert ch.submit(301, "play_on", DEFINE) == Accepted(301, 351, "define", True)
    assert not ch.submit(600, "play_on", DEFINE).accepted   # 301-600 used up
    assert ch.submit(601, "play_on", DEFINE).accepted


def test_window_boundaries_follow_the_first_cycle():
    ch = CoachChannel()
    assert [ch.window_index(c) for c in (1, 300, 301, 600, 601)] == [0, 0, 1, 1, 2]
    shifted = CoachChannel(ChannelLimits(window_start=0))
    assert [shifted.window_index(c) for c in (0, 299, 300)] == [0, 0, 1]


def test_outside_play_on_messages_are_uncounted_and_heard_at_once_one_per_cycle():
    ch = CoachChannel()
    answers = [ch.submit(5, "bko", text) for text in (DEFINE, DEFINE, RULE)]
    assert [a.delivery for a in answers] == [5, 6, 7]
    assert all(a.accepted and not a.counted for a in answers)
    assert run(ch, 5, 8, "bko") == [(5, DEFINE), (6, DEFINE), (7, RULE)]
    assert ch.remaining("define", 5) == 1


def test_a_message_sent_after_the_cycle_was_stepped_goes_out_next_cycle():
    ch = CoachChannel()
    ch.step(20, "fk_our")
    assert ch.submit(20, "fk_our", RULE).delivery == 21
    assert run(ch, 21, 21, "fk_our") == [(21, RULE)]


def test_a_stoppage_releases_play_on_messages_early():
    ch = CoachChannel()
    assert ch.submit(100, "play_on", DEFINE).delivery == 150
    assert run(ch, 100, 119, "play_on") == []
    assert run(ch, 120, 121, "fk_opp") == [(120, DEFINE)]     # play stopped at 120


def test_uncounted_messages_do_not_refill_the_window():
    ch = CoachChannel()
    assert ch.submit(100, "play_on", DEFINE).counted
    assert not ch.submit(120, "ki_our", DEFINE).counted       # outside play_on: no limit
    assert ch.submit(121, "ki_our", DEFINE).accepted
    assert not ch.submit(130, "play_on", DEFINE).accepted     # back in play_on, same window


def test_the_queue_is_first_in_first_out_with_one_message_per_cycle():
    ch = CoachChannel()
    first = ch.submit(100, "play_on", DEFINE)
    second = ch.submit(100, "play_on", RULE)
    assert run(ch, 100, 109, "play_on") == []
    third = ch.submit(110, "play_on", DELETE)
    assert (first.delivery, second.delivery, third.delivery) == (150, 151, 160)
    assert run(ch, 110, 170, "play_on") == [(150, DEFINE), (151, RULE), (160, DELETE)]


def test_all_due_messages_at_once_when_per_cycle_is_unlimited():
    ch = CoachChannel(ChannelLimits(per_cycle=None))
    for text in (DEFINE, RULE, DELETE):
        assert ch.submit(7, "bko", text).delivery == 7
    assert [c for c, _ in run(ch, 7, 7, "bko")] == [7, 7, 7]


def test_freeform_periods_in_play_on():
    ch = CoachChannel(ChannelLimits(freeform_per_game=None))
    ch.step(1000, "play_on")                                   # play_on begins at 1000
    expected = {1600: False, 1601: True, 1619: True, 1620: False, 1700: False,
                2199: False, 2200: True, 2219: True, 2220: False, 2801: True}
    for cycle, allowed in expected.items():
        answer = ch.submit(cycle, "play_on", FREE)
        assert answer.accepted is allowed, cycle
        if not allowed:
            assert answer.reason == "cannot_say_freeform_while_playon"


def test_freeform_outside_play_on_and_after_a_stoppage():
    ch = CoachChannel()
    assert ch.submit(10, "bko", FREE).accepted                 # always allowed outside play_on
    ch.step(1000, "play_on")
    ch.step(1500, "fk_our")
    assert ch.submit(1500, "fk_our", FREE).accepted
    ch.step(1510, "play_on")                                   # play resumes: the count restarts
    assert not ch.submit(2101, "play_on", FREE).accepted       # 591 cycles of play
    assert ch.submit(2111, "play_on", FREE).accepted           # 601
    assert ch.freeform_said == 3


def test_freeform_count_length_and_switch():
    ch = CoachChannel(ChannelLimits(freeform_per_game=2))
    assert ch.submit(1, "bko", FREE).accepted
    assert ch.submit(2, "bko", FREE).accepted
    assert ch.submit(3, "bko", FREE).reason == "said_too_many_freeform_messages"
    wide = CoachChannel()
    assert wide.submit(1, "bko", f'(freeform "{"x" * 128}")').accepted
    assert wide.submit(2, "bko", f'(freeform "{"x" * 129}")').reason == "could_not_parse_say"
    off = CoachChannel(ChannelLimits(freeform_enabled=False))
    assert off.submit(1, "bko", FREE).reason == "freeform_disabled"


def test_message_length_limit():
    ch = CoachChannel()
    padded = RULE + " " * (8154 - len(RULE))
    assert len(padded) == 8154 and ch.submit(1, "bko", padded).accepted
    refused = ch.submit(2, "bko", padded + " ")
    assert refused.reason == "message_too_long" and "8155" in refused.detail


def test_the_servers_name_length_limit():
    ch = CoachChannel()
    assert ch.submit(1, "bko", "(rule (on abcdefgh))").accepted            # 8 characters
    assert ch.submit(2, "bko", "(rule (on abcdefghi))").reason == "could_not_parse_say"
    assert ch.submit(3, "bko", '(define (definec "ABCDEF" (true)))').accepted
    # a named condition is measured with its quotes, as the server does
    assert not ch.submit(4, "bko", '(define (definec "X" "ABCDEFG"))').accepted
    assert ch.submit(5, "bko", '(define (definec "X" "ABCDEF"))').accepted
    free = CoachChannel(ChannelLimits(max_name_length=None))
    assert free.submit(1, "bko", "(rule (on a_very_long_rule_name))").accepted


def test_long_names_finds_every_kind_of_name():
    message = parse(
        '(define (definerule longrule1 direc ((and "LongCon" (unum "Var1234" {Var123456}))'
        ' (do our {1} (pos (pt our "Pvar123")) "LongAct12"))))'
    )
    assert long_names(message, 8) == ["longrule1", "LongCon", "Var1234", "Var123456", "Pvar123",
                                      "LongAct12"]


@pytest.mark.parametrize(("text", "reason"), [
    ("(rule (on", "could_not_parse_say"),
    ("(unsupported_clang)", "not_sendable"),
    ("(hear 1 online_coach_left 1 (delete all))", "not_sendable"),
])
def test_refused_forms(text, reason):
    assert CoachChannel().submit(1, "bko", text).reason == reason


def test_say_wrappers_and_parsed_messages():
    ch = CoachChannel()
    said = ch.submit(100, "play_on", f"(say {DEFINE})")
    assert said == Accepted(100, 150, "define", True)
    tree = A.RuleMsg((A.Activation(True, A.AllIds()),))
    assert ch.submit(101, "play_on", tree) == Accepted(101, 151, "rule", True)
    assert [text for _, text in run(ch, 150, 151, "play_on")] == [DEFINE, "(rule (on all))"]


def test_every_limit_is_configurable():
    limits = ChannelLimits(window=100, per_window={"define": 2}, delay=10, max_length=40)
    ch = CoachChannel(limits)
    assert ch.submit(1, "play_on", DEFINE).delivery == 11
    assert ch.submit(2, "play_on", DEFINE).accepted
    assert not ch.submit(3, "play_on", DEFINE).accepted
    assert ch.submit(101, "play_on", DEFINE).accepted
    assert ch.submit(102, "play_on", RULE).counted is False      # no limit given for rules
    assert ch.submit(103, "play_on", "(rule (on a))" + " " * 30).reason == "message_too_long"
    with pytest.raises(ValueError):
        ChannelLimits(window=0)


def test_time_only_goes_forward():
    ch = CoachChannel()
    ch.submit(10, "bko", RULE)
    with pytest.raises(ValueError):
        ch.submit(9, "bko", RULE)
    assert [d.cycle for d in ch.step(10, "bko")] == [10]
    with pytest.raises(ValueError):
        ch.step(9, "bko")


def test_steps_while_the_clock_stands_deliver_one_message_each():
    # Before kick-off the game time stays 0 while the server keeps stepping.
    ch = CoachChannel()
    for _ in range(3):
        assert ch.submit(0, "before_kick_off", RULE).accepted
    assert [len(ch.step(0, "before_kick_off")) for _ in range(4)] == [1, 1, 1, 0]


def test_limits_from_server_params_by_name_one_mapping_for_server_and_coach():
    from domains.soccer.clang.channel import limits_from_params
    from domains.soccer.params import ServerParams
    from domains.soccer.server.online_coach import channel_limits

    assert channel_limits(ServerParams()) == ChannelLimits() == limits_from_params({})
    got = limits_from_params({"clang_win_size": 100, "clang_rule_win": 3, "clang_mess_delay": 5,
                              "say_coach_cnt_max": 7, "unrelated": 1})
    assert (got.window, got.delay, got.freeform_per_game) == (100, 5, 7)
    assert got.per_window == {**ChannelLimits().per_window, "rule": 3}
    assert channel_limits(ServerParams(clang_win_size=100, clang_rule_win=3)) == \
        limits_from_params({"clang_win_size": 100, "clang_rule_win": 3})
