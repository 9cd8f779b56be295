"""The world model in a real game with noise on: where it believes itself and the ball,
against the server's truth (which only the test reads)."""

from __future__ import annotations

import math

import numpy as np

from domains.soccer.player import kicking, skills
from domains.soccer.player.commands import Commands
from domains.soccer.player.playmode import Mode, read_referee
from domains.soccer.player.world import WorldModel
from domains.soccer.protocol.parse import parse
from tests.domains.soccer.player.drill import Probe, run_drill


def _play(wm: WorldModel, cmds: Commands, step: int) -> None:
    """Chase the ball and kick it about: the model is exercised moving, turning, kicking."""
    if wm.kickable():
        kicking.kick_at(wm, cmds, 180.0 if wm.unum == 1 else 0.0, 1.6)
    elif wm.ball_age() < 8:
        skills.intercept(wm, cmds)
    else:
        cmds.turn(50)
    skills.face_ball_or_scan(wm, cmds)


def _game(seed: int) -> list[Probe]:
    probes = [Probe(_play), Probe(_play), Probe(_play)]
    run_drill([("A", "player", probes[0]), ("A", "player", probes[1]), ("B", "player", probes[2])],
              ["(change_mode play_on)", "(move (player A 1) -10 0 0 0 0)",
               "(move (player A 2) 5 -10 90 0 0)", "(move (player B 1) 15 5 180 0 0)",
               "(move (ball) 0 0 0 0.8 0.4)"], cycles=400, seed=seed, coach_w_referee=True)
    return probes


def test_self_and_ball_estimates_follow_the_truth_in_play():
    for probe in _game(seed=5):
        # every see after the set-up, on the pitch or just off it (kick-ins are left alone)
        seen = [r for r in probe.rows if r["see"] and r["step"] > 1
                and abs(r["true_me"][0]) < 55.0 and abs(r["true_me"][1]) < 37.0]
        assert len(seen) > 150
        pos_err = [math.dist(r["me"], r["true_me"]) for r in seen]
        assert np.mean(pos_err) < 0.2 and max(pos_err) < 1.0
        # ball velocity from the change info the server shows near the ball: its
        # quantisation (dist_chg in steps of 0.02 d, dir_chg in 0.1 degrees) bounds the error
        vel = [r for r in seen if r["vel_seen"] and math.dist(r["ball"], r["me"]) < 10.0]
        assert len(vel) > 40
        verr = [math.dist(r["ball_vel"], r["true_ball_vel"]) for r in vel]
        bound = [0.01 * math.dist(r["true_ball"], r["true_me"]) + 0.003
                 * math.dist(r["true_ball"], r["true_me"]) + 0.02 for r in vel]
        assert np.mean(verr) < 0.06
        assert sum(e <= b + 0.1 for e, b in zip(verr, bound, strict=True)) >= 0.9 * len(vel)
        # the ball's position when seen
        berr = [math.dist(r["ball"], r["true_ball"]) for r in seen if r["step"] > 2]
        assert np.median(berr) < 0.5


def test_teammates_and_opponents_are_told_apart_by_team_name():
    probes = _game(seed=6)
    a1 = probes[0]
    wm = a1.wm
    assert wm is not None
    assert all(t.ours for t in wm.teammates(60) if t.unum is not None)
    assert all(t.ours is not True for t in wm.opponents(60))
    assert wm.players, "the other two players were seen"


def test_referee_messages_give_the_mode_whose_kick_and_the_score():
    assert read_referee("goal_l_3") == ("goal_l", 3)
    assert read_referee("half_time") == ("before_kick_off", None)
    assert read_referee("yellow_card_l_5") is None
    m = Mode("kick_in_r", "l")
    assert m.their_set_play and not m.our_set_play
    m = Mode("offside_r", "l")  # their offence: our free kick
    assert m.our_set_play and m.stopped
    wm = WorldModel("A")
    wm.update([parse("(init l 2 before_kick_off)"), parse("(hear 0 referee kick_off_l)")])
    assert wm.mode.kind == "kick_off" and wm.mode.ours
    wm.update([parse("(hear 10 referee goal_r_1)")])
    assert wm.score == [0, 1] and wm.mode.kind == "goal" and wm.mode.ours is False


def test_text_and_data_give_the_same_beliefs():
    see = ("(see 12 ((f c) 10.2 0 0 0) ((f c t) 35.9 -72) ((f t 0) 40.9 -75) ((f p r t) 48.4 -16)"
           " ((f p r c) 42.5 8) ((b) 5 10 -0.5 2) ((p \"B\" 3) 12.2 17 0 1.2 -104 -50) ((l r) 62.5 -60))")
    body = ("(sense_body 12 (view_mode high normal) (stamina 7900 1 130000) (speed 0.3 5) "
            "(head_angle 10) (kick 0) (dash 3) (turn 1) (say 0) (turn_neck 1) (catch 0) (move 1) "
            "(change_view 0) (change_focus 0) (arm (movable 0) (expires 0) (target 0 0) (count 0)) "
            "(focus (target none) (count 0)) (tackle (expires 0) (count 0)) (collision none) "
            "(foul (charged 0) (card none)) (focus_point 0 0))")
    init = "(init l 4 play_on)"
    a, b = WorldModel("A"), WorldModel("A")
    a.update([init, body, see])
    b.update([parse(init), parse(body), parse(see)])
    assert (a.me.x, a.me.y, a.me.body, a.ball.x, a.ball.vx) == (b.me.x, b.me.y, b.me.body, b.ball.x, b.ball.vx)
    assert a.me.neck == 10 and a.me.stamina == 7900
    assert len(a.opponents()) == 1 and a.opponents()[0].unum == 3
