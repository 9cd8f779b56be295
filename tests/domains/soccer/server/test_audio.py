"""Hearing: say, referee, online coach and trainer messages as rcssserver delivers them."""

from __future__ import annotations

import math

import numpy as np

from domains.soccer.params import ServerParams
from domains.soccer.protocol.parse import parse
from domains.soccer.protocol.render import render
from domains.soccer.server.audio import Audio, clang_supported, message_versions
from domains.soccer.server.state import C_SAY, LEFT, RIGHT, GameState, player_index
from tests.domains.soccer.sensor_messages import COACH_HEAR, HEAR_ONLINE_COACH, HEAR_TEAMMATE

L1, L2, L3, R1, R2 = (player_index(LEFT, 1), player_index(LEFT, 2), player_index(LEFT, 3),
                      player_index(RIGHT, 1), player_index(RIGHT, 2))


def setup(params: ServerParams | None = None, seed: int = 0) -> tuple[GameState, Audio]:
    s = GameState()
    s.team_names = ["HELIOS_L", "HELIOS_R"]
    for i, pos in ((L1, (0.0, 0.0)), (L2, (10.0, 0.0)), (L3, (0.0, 10.0)), (R1, (-10.0, 0.0)),
                   (R2, (60.0, 0.0))):
        s.enabled[i] = True
        s.pos[i] = pos
    return s, Audio(params or ServerParams(), s, np.random.default_rng(seed))


def texts(audio: Audio, i: int) -> list[str]:
    return [render(h) for h in audio.deliver(i)]


def test_say_is_heard_next_cycle_with_direction_relative_to_the_body():
    s, audio = setup()
    s.time = 41
    s.body_committed[L2] = math.radians(100.0)  # L1 is at 180 deg absolute: 80 relative
    assert audio.say(L1, "hello")
    assert s.counts[L1, C_SAY] == 1
    s.time = 42  # the step
    assert texts(audio, L2) == ['(hear 42 80 our 1 "hello")']
    assert texts(audio, L1) == ['(hear 42 self "hello")']
    assert texts(audio, R1) == ['(hear 42 0 opp "hello")']  # L1 straight ahead of R1 (facing 0)
    assert texts(audio, R2) == []  # 60 m away: beyond audio_cut_dist 50
    assert texts(audio, L2) == []  # delivered once


def test_direction_is_truncated_toward_zero():
    s, audio = setup()
    s.pos[L1] = (10.0 + 10 * math.cos(math.radians(-145.7)), 10 * math.sin(math.radians(-145.7)))
    audio.say(L1, "x")
    assert texts(audio, L2) == ['(hear 0 -145 our 1 "x")']


def test_too_long_messages_are_dropped_silently():
    s, audio = setup()
    assert not audio.say(L1, "x" * 11)  # say_msg_size 10
    assert s.counts[L1, C_SAY] == 0
    assert texts(audio, L2) == [] and texts(audio, L1) == []
    assert audio.say(L1, "x" * 10)


def test_one_message_per_team_per_cycle_in_full_then_capacity_recovers():
    s, audio = setup()
    audio.say(L2, "from2")
    audio.say(L3, "from3")
    audio.say(R1, "fromR")
    heard = audio.deliver(L1)
    # hear_max 1, hear_decay 1: one teammate and one opponent message in full, the other
    # teammate's is lost (partial ear off by default)
    assert sorted(h["sender"] for h in heard) == ["opp", "our"]
    audio.update_capacity()  # hear_inc 1 back up to hear_max 1
    audio.say(L2, "again")
    assert [h["message"] for h in audio.deliver(L1)] == ["again"]


def test_the_lost_message_is_a_random_one_and_partial_ears_get_the_short_form():
    counts = {2: 0, 3: 0}
    for seed in range(200):
        s, audio = setup(seed=seed)
        audio.say(L2, "a")
        audio.say(L3, "b")
        counts[audio.deliver(L1)[0]["unum"]] += 1
    assert 70 < counts[2] < 130  # fair coin: 100 +- 30 is beyond 4 standard deviations
    s, audio = setup()
    audio.ear(L1, True, LEFT, "partial")
    audio.say(L2, "a")
    audio.say(L3, "b")
    full, short = audio.deliver(L1)  # the first taken is heard in full, the other in short
    assert full["message"] is not None and short["message"] is None
    assert {full["unum"], short["unum"]} == {2, 3}
    assert render(short) == f"(hear 0 our {short['unum']})"


def test_attentionto_target_is_heard_first():
    for seed in range(20):
        s, audio = setup(seed=seed)
        s.attention[L1] = L3
        audio.say(L2, "a")
        audio.say(L3, "b")
        assert [h["message"] for h in audio.deliver(L1)] == ["b"]


def test_ear_off_for_a_side_hears_nothing_from_it():
    s, audio = setup()
    audio.ear(L1, False, RIGHT)
    audio.say(R1, "opp")
    audio.say(L2, "our")
    assert [h["message"] for h in audio.deliver(L1)] == ["our"]
    audio.ear(L1, True)  # (ear (on)): everything again
    audio.say(R1, "opp")
    assert [h["message"] for h in audio.deliver(L1)] == ["opp"]


def test_online_coach_freeform_and_unsupported_clang():
    s, audio = setup()
    audio.set_clang(L2, 7, 16)
    audio.coach_message(LEFT, '(freeform "ref msg 0 at 0")')
    assert texts(audio, L2) == [HEAR_ONLINE_COACH[0]]
    assert texts(audio, L1) == ["(hear 0 online_coach_left (unsupported_clang))"]  # no (clang ...)
    assert texts(audio, R1) == []  # the other team does not hear it
    audio.coach_message(LEFT, "(info (6000 (true) (do our {2} (pos (pt 10 20)))))")
    assert texts(audio, L2) == ["(hear 0 online_coach_left (info (6000 (true) (do our {2} (pos (pt 10 20))))))"]


def test_clang_versions_as_isSupported():
    assert message_versions('(freeform "x")') == (8, 7)
    assert message_versions("(rule (on a))") == (8, 8)
    assert clang_supported((8, 7), (7, 8)) and clang_supported((8, 7), (7, 7))
    assert clang_supported((8, 7), (8, 16)) and not clang_supported((8, 7), (0, 0))
    assert clang_supported((8, 8), (7, 16)) and not clang_supported((8, 8), (7, 7))


def test_referee_trainer_and_what_the_online_coach_hears():
    s, audio = setup()
    audio.coach_listening[LEFT] = True
    s.goalie[L1] = True
    s.time = 241
    audio.say(L1, "Bbh/KK*6(*")
    audio.say(R1, "fromR")
    assert render(audio.referee("kick_off_l")) == "(hear 241 referee kick_off_l)"
    audio.trainer_say("go")
    coach = [render(h) for h in audio.deliver_coach(LEFT)]
    assert coach == [COACH_HEAR[3], '(hear 241 (p "HELIOS_R" 1) "fromR")',
                     "(hear 241 referee kick_off_l)", "(hear 241 referee go)"]
    assert audio.deliver_coach(RIGHT) == []  # no right coach connected: nothing kept
    s.time = 242
    got = texts(audio, L2)
    assert got[0] == "(hear 241 referee kick_off_l)" and got[1] == '(hear 242 coach "go")'


def test_literal_teammate_messages_parse():
    for line in HEAR_TEAMMATE:
        d = parse(line)
        assert d["sender"] == "our" and len(d["message"]) == 10
