"""The advised player's parts on hand-built world models: what it hears, the game state its
conditions see, the regions it aims for, and how each directive changes a decision."""

from __future__ import annotations

import json
import math

import pytest

from domains.soccer.clang import holds, parse_condition
from domains.soccer.clang.eval import Definitions
from domains.soccer.clang.parser import parse_region
from domains.soccer.clang.state import Snapshot
from domains.soccer.player.playmode import Mode
from domains.soccer.player.world import Track, WorldModel
from domains.soccer.teams import team_agents
from domains.soccer.teams.advised import AdvisedPlayer
from domains.soccer.teams.advised_regions import nearest_inside, nearest_outside
from domains.soccer.teams.advised_state import ModelState
from domains.soccer.teams.base_decide import Action, off_ball_candidates, on_ball_candidates
from domains.soccer.teams.coaches import ScriptParams
from mpades.cli import main


def _wm(unum: int = 7, me=(0.0, 0.0), ball=(0.3, 0.0), mates=(), opps=()) -> WorldModel:
    """A model of player ``unum`` (left side, play on) that sees ``ball`` and the players
    ``mates`` / ``opps`` given as (unum, x, y)."""
    wm = WorldModel("advised")
    wm.unum, wm.side = unum, "l"
    wm.step, wm.time = 100, 100
    wm.mode = Mode("play_on", "l", 0)
    wm.me.x, wm.me.y = me
    wm.ball.x, wm.ball.y = ball
    wm.ball.seen_at, wm.ball.lost = wm.step, False
    wm.players = [Track(True, u, x, y, wm.step) for u, x, y in mates]
    wm.players += [Track(False, u, x, y, wm.step) for u, x, y in opps]
    return wm


def _player(wm: WorldModel, *messages: str) -> AdvisedPlayer:
    """An advised player on ``wm`` that has heard ``messages`` from its coach, orders taken."""
    p = AdvisedPlayer(team="advised")
    p.wm = wm
    wm.heard = [{"type": "hear", "time": wm.time, "sender": "online_coach_left", "kind": "clang",
                 "message": m} for m in messages]
    p._hear(wm)
    p._take_orders(wm)
    return p


def _rule(name: str, body: str) -> list[str]:
    return [f"(define (definerule {name} direc ({body})))", f"(rule (on {name}))"]


# ---- the game state conditions see ------------------------------------------------------------


def test_conditions_are_evaluated_on_the_players_own_model():
    wm = _wm(unum=7, me=(10.0, 5.0), ball=(10.3, 5.0), mates=[(9, 30.0, 0.0)], opps=[(4, 20.0, -3.0)])
    wm.score = [2, 1]
    wm.mode = Mode("kick_in_r", "l")
    state = ModelState(wm)
    assert state.ball_owner == ("our", 7)
    assert state.players("our") == {7: (10.0, 5.0), 9: (30.0, 0.0)}
    for text, expected in [
        ("(bowner our {7})", True), ("(bowner opp {0})", False),
        ("(bpos (rec (pt 0 0) (pt 20 10)))", True), ("(playm ki_opp)", True),
        ("(ppos our {9} 1 1 (rec (pt 25 -5) (pt 35 5)))", True),
        ("(ppos opp {0} 1 11 (rec (pt -52 -34) (pt 0 34)))", False),
        ("(and (goal_diff > 0) (time == 100))", True),
    ]:
        assert holds(parse_condition(text), state) is expected, text


def test_the_owner_is_the_player_nearest_the_ball_within_reach():
    wm = _wm(unum=7, me=(0.0, 0.0), ball=(20.0, 0.0), opps=[(4, 20.8, 0.3)], mates=[(9, 21.5, 0.0)])
    assert ModelState(wm).ball_owner == ("opp", 4)
    wm.ball.seen_at = wm.step - 10  # an old sighting: nobody is known to have it
    assert ModelState(wm).ball_owner is None


# ---- regions -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("region", "p", "expected"), [
    ("(rec (pt -40 -30) (pt -20 -10))", (0.0, 0.0), (-20.0, -10.0)),
    ("(rec (pt -40 -30) (pt -20 -10))", (-30.0, -20.0), (-30.0, -20.0)),
    ("(tri (pt 0 0) (pt 10 0) (pt 0 10))", (10.0, 10.0), (5.0, 5.0)),
    ("(arc (pt 0 0) 5 10 0 90)", (0.0, -8.0), (8.0, 0.0)),
    ("(reg (pt 3 3) (rec (pt 10 10) (pt 20 20)))", (4.0, 4.0), (3.0, 3.0)),
    ("(null)", (1.0, 1.0), None),
])
def test_nearest_point_inside_a_region(region, p, expected):
    q = nearest_inside(parse_region(region), p, Snapshot(), {}, Definitions())
    if expected is None:
        assert q is None
    else:
        assert q == pytest.approx(expected, abs=1e-6)


def test_nearest_point_outside_a_region_is_near_and_out():
    region = parse_region("(rec (pt -5 -5) (pt 5 5))")
    q = nearest_outside(region, (4.0, 0.0), Snapshot(), {}, Definitions())
    assert q[0] > 5.0 and math.hypot(q[0] - 4.0, q[1]) < 2.5
    assert nearest_outside(region, (9.0, 0.0), Snapshot(), {}, Definitions()) == (9.0, 0.0)


# ---- hearing ----------------------------------------------------------------------------------


def test_rules_are_turned_on_off_and_deleted_by_what_the_coach_says():
    wm = _wm()
    p = _player(wm, *_rule("r", "(true) (do our {7} (hold))"))
    assert p.rules.active == {"r"} and p.orders
    for message, active in [("(rule (off r))", set()), ("(rule (on r))", {"r"}),
                            ("(delete r)", set())]:
        wm.heard = [{"sender": "online_coach_left", "kind": "clang", "message": message}]
        p._hear(wm)
        p._take_orders(wm)
        assert p.rules.active == active
        assert bool(p.orders) is bool(active)
    assert [h[1] for h in p.log.heard] == ["define", "rule", "rule", "rule", "delete"]


def test_a_text_hear_message_reaches_the_rule_base():
    wm = _wm()
    p = _player(wm)
    wm.update(["(hear 0 online_coach_left (define (definerule r direc ((true) (do our {7} (hold))))))",
               "(hear 0 online_coach_left (rule (on r)))"])
    p._hear(wm)
    p._take_orders(wm)
    assert p.rules.active == {"r"} and p.log.followed == {"hold": 1}


def test_the_other_coach_unsupported_and_broken_messages():
    wm = _wm()
    p = _player(wm)
    wm.heard = [
        {"sender": "online_coach_right", "kind": "clang", "message": _rule("r", "(true) (do our {0} (hold))")[0]},
        {"sender": "online_coach_left", "kind": "unsupported_clang", "message": None},
        {"sender": "online_coach_left", "kind": "clang", "message": "(rule (on"},
        {"sender": "online_coach_left", "kind": "clang", "message": "(rule (on nosuch))"},
        {"sender": "online_coach_left", "kind": "freeform", "message": "hello"},
    ]
    p._hear(wm)
    assert p.rules.rules == {} and p.log.unsupported == 1
    assert len(p.log.problems) == 2 and "nosuch" in p.log.problems[1]
    assert [h[1] for h in p.log.heard] == ["rule"]


def test_advice_tokens_apply_for_their_time_to_live():
    wm = _wm()
    p = _player(wm, "(advice (50 (true) (do our {7} (hold))))")
    assert p.orders
    wm.time += 60
    p._take_orders(wm)
    assert not p.orders


def test_htype_is_counted_as_not_followed():
    p = _player(_wm(), *_rule("r", "(true) (do our {7} (htype 3))"))
    assert not p.orders and p.log.not_followed == {"htype": 1}


# ---- directives on the ball -----------------------------------------------------------------


def _on_ball(p: AdvisedPlayer) -> tuple[Action, Action]:
    wm = p.wm
    candidates = on_ball_candidates(wm, p.style)
    best = max(candidates, key=lambda a: a.score)
    return best, p.advise(wm, candidates, best)


MATES = [(9, 15.0, 10.0), (10, 15.0, -10.0), (6, -10.0, 0.0)]


def test_pass_to_a_player_and_dont_pass():
    wm = _wm(mates=MATES)
    base, _ = _on_ball(_player(wm))
    chosen = {}
    for unum in (9, 10, 6):
        _, chosen[unum] = _on_ball(_player(_wm(mates=MATES), *_rule("r", f"(true) (do our {{7}} (pass {{{unum}}}))")))
        assert chosen[unum].kind == "pass" and chosen[unum].unum == unum
    _, a = _on_ball(_player(_wm(mates=MATES), *_rule("r", "(true) (dont our {7} (pass {0}) (dribble (rec (pt -52 -34) (pt 52 34))))")))
    assert a.kind not in ("pass", "dribble")
    assert base.kind != "hold"
    _, a = _on_ball(_player(_wm(mates=MATES), *_rule("r", "(true) (do our {7} (hold))")))
    assert a.kind == "hold"


def test_ball_directives_made_when_no_candidate_matches():
    # no teammate is seen: a pass into a region is a kick to its spot; a clear goes there
    _, a = _on_ball(_player(_wm(), *_rule("r", "(true) (do our {7} (pass (rec (pt 20 20) (pt 30 30))))")))
    assert (a.kind, a.x, a.y) == ("pass", 20.0, 20.0)
    _, a = _on_ball(_player(_wm(), *_rule("r", "(true) (do our {7} (clear (rec (pt -10 25) (pt 0 34))))")))
    assert (a.kind, a.x, a.y) == ("clear", 0.0, 25.0)
    _, a = _on_ball(_player(_wm(), *_rule("r", "(true) (do our {7} (dribble (rec (pt -10 20) (pt 10 34))))")))
    assert a.kind == "dribble" and a.y > 5.0
    _, a = _on_ball(_player(_wm(me=(0.0, 0.0)), *_rule("r", "(true) (do our {7} (shoot))")))
    assert a.kind == "shoot" and a.x > 52.0
    _, a = _on_ball(_player(_wm(mates=MATES), *_rule("r", "(true) (do our {7} (bto {10}))")))
    assert (a.kind, a.unum) == ("pass", 10)


def test_conditions_select_the_rule_that_applies():
    rules = [*_rule("left", "(bpos (rec (pt -52 0) (pt 52 34))) (do our {7} (pass {9}))"),
             *_rule("right", "(bpos (rec (pt -52 -34) (pt 52 0))) (do our {7} (pass {10}))")]
    _, a = _on_ball(_player(_wm(me=(0.0, 1.0), ball=(0.3, 1.0), mates=MATES), *rules))
    assert a.unum == 9
    _, a = _on_ball(_player(_wm(me=(0.0, -1.0), ball=(0.3, -1.0), mates=MATES), *rules))
    assert a.unum == 10


# ---- directives off the ball -----------------------------------------------------------------


def _off_ball(p: AdvisedPlayer) -> tuple[Action, Action]:
    wm = p.wm
    candidates = off_ball_candidates(wm, p.style, p._home(wm))
    best = max(candidates, key=lambda a: a.score)
    return best, p.advise(wm, candidates, best)


def test_pos_and_home_move_the_home_position_into_the_region():
    wm = _wm(unum=7, me=(0.0, 0.0), ball=(30.0, 20.0))
    base_home = AdvisedPlayer(team="advised")._home(wm)
    p = _player(_wm(unum=7, ball=(30.0, 20.0)), *_rule("r", "(true) (do our {0} (pos (rec (pt -40 -30) (pt -20 -10))))"))
    x, y = p._home(p.wm)
    assert -40 <= x <= -20 and -30 <= y <= -10 and (x, y) != base_home
    p = _player(_wm(unum=7, ball=(30.0, 20.0)), *_rule("r", f"(true) (dont our {{7}} (home (rec (pt {base_home[0] - 3} {base_home[1] - 3}) (pt {base_home[0] + 3} {base_home[1] + 3}))))"))
    x, y = p._home(p.wm)
    assert max(abs(x - base_home[0]), abs(y - base_home[1])) >= 3.0


def test_oline_moves_defenders_only():
    rule = _rule("r", "(true) (do our {0} (oline (pt -10 0)))")
    for unum, moved in ((2, True), (7, False)):
        wm = _wm(unum=unum, ball=(30.0, 0.0))
        base_home = AdvisedPlayer(team="advised")._home(wm)
        p = _player(_wm(unum=unum, ball=(30.0, 0.0)), *rule)
        home = p._home(p.wm)
        assert (home[0] == pytest.approx(-10.0)) is moved and home[1] == pytest.approx(base_home[1])


def test_intercept_mark_and_pos_off_the_ball():
    # a teammate is nearer the ball: the base player goes home; told to intercept, it goes
    near = dict(unum=7, me=(-10.0, 0.0), ball=(10.0, 0.0), mates=[(8, 9.0, 0.0)],
                opps=[(5, 0.0, 10.0)])
    base, a = _off_ball(_player(_wm(**near)))
    assert base.kind == "home" and a is base
    _, a = _off_ball(_player(_wm(**near), *_rule("r", "(true) (do our {7} (intercept))")))
    assert a.kind == "intercept"
    _, a = _off_ball(_player(_wm(**near), *_rule("r", "(true) (do our {7} (mark {5}))")))
    assert a.kind == "mark" and a.unum == 5 and math.hypot(a.x - 0.0, a.y - 10.0) == pytest.approx(1.5)
    _, a = _off_ball(_player(_wm(**near), *_rule("r", "(true) (do our {7} (markl {5}))")))
    assert a.kind == "mark" and 0.0 < a.x < 10.0 and 0.0 < a.y < 10.0
    # the fastest to the ball goes for it, unless pos keeps it in a region the ball is not in
    first = dict(unum=7, me=(9.0, 0.0), ball=(10.0, 0.0))
    base, a = _off_ball(_player(_wm(**first)))
    assert base.kind == "intercept" and a is base
    _, a = _off_ball(_player(_wm(**first), *_rule("r", "(true) (do our {7} (pos (rec (pt -40 -30) (pt -20 -10))))")))
    assert a.kind == "home" and -40 <= a.x <= -20
    _, a = _off_ball(_player(_wm(**first), *_rule("r", "(true) (dont our {7} (intercept))")))
    assert a.kind == "home"


def test_tackle_an_opponent_of_the_set():
    # opponent 5 has the ball, a tackle would succeed with p = 0.6: the base team does not try
    wm_args = dict(unum=7, me=(0.0, 0.0), ball=(1.72, 0.0), mates=[(8, 1.0, 1.2)], opps=[(5, 2.1, 0.0)])
    base, a = _off_ball(_player(_wm(**wm_args), *_rule("r", "(true) (do our {7} (tackle {5}))")))
    assert base.kind != "tackle" and a.kind == "tackle"
    _, a = _off_ball(_player(_wm(**wm_args), *_rule("r", "(true) (do our {7} (tackle {4}))")))
    assert a.kind != "tackle"


# ---- the team and the coach ----------------------------------------------------------------------


def test_the_team_and_the_script_are_checked_up_front():
    agents = team_agents("advised", "l", "blue", pressing=2)
    assert len(agents) == 11 and agents[0]["type"].endswith("advised:AdvisedPlayer")
    with pytest.raises(ValueError, match="entry 1"):
        ScriptParams(script=[(0, "(rule (on r))"), (5, "(rule (on")])
    with pytest.raises(ValueError, match="before the previous"):
        ScriptParams(script=[(10, "(rule (on r))"), (5, "(rule (on r))")])


def test_match_with_advice_from_a_script_file(tmp_path, capsys):
    script = tmp_path / "advice.clang"
    script.write_text("# hold the ball whenever you have it\n"
                      "0 (define (definerule keep direc ((true) (do our {0} (hold)))))\n"
                      "0 (rule (on keep))\n")
    short = ["--set", "half_time=3", "--set", "extra_half_time=0", "--set", "kick_off_wait=2"]
    out = tmp_path / "game"
    assert main(["soccer", "match", "--left", "advised", "--right", "statues", "--advice",
                 str(script), "--out", str(out), "--json", *short]) == 0
    assert json.loads(capsys.readouterr().out)["coach_messages_l"] == 2
    summary = json.loads((out / "summary.json").read_text())
    heard = summary["agent_metrics"]["l5"]["advice"]["heard"]
    assert heard == [[0, "define"], [0, "rule"]]


@pytest.mark.parametrize(("text", "needle"), [
    ("0 (rule (on keep)\n", "advice.clang:1: '(rule (on keep)': 1:"),
    ("# fine\n10 (rule (on keep))\n5 (rule (off keep))\n", "advice.clang:3: cycle 5 is before"),
    ("soon (rule (on keep))\n", "advice.clang:1: expected 'CYCLE MESSAGE'"),
])
def test_a_bad_advice_file_is_a_one_line_error(tmp_path, capsys, text, needle):
    script = tmp_path / "advice.clang"
    script.write_text(text)
    assert main(["soccer", "match", "--left", "advised", "--right", "statues", "--advice",
                 str(script), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert needle in err and err.count("\n") == 1
    assert not (tmp_path / "x").exists()
