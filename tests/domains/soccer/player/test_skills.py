"""Skills in trainer-set scenes on the real server, with its noise on: interception,
kicks to a point and at a speed (multi-step), the goalie's catch."""

from __future__ import annotations

import math

import pytest

from domains.soccer.player import kicking, skills
from domains.soccer.player.commands import Commands
from domains.soccer.player.world import WorldModel
from tests.domains.soccer.player.drill import Probe, run_drill

KICKABLE = 0.3 + 0.085 + 0.7  # type 0 (trainer mode assigns no other types)
PLAY_ON = "(change_mode play_on)"


def _true_gap(row: dict) -> float:
    (x, y), (bx, by) = row["true_me"], row["true_ball"]
    return math.hypot(bx - x, by - y)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_intercept_reaches_a_moving_ball(seed: int):
    def chase(wm: WorldModel, cmds: Commands, step: int) -> None:
        if wm.ball_age() < 10 and not wm.kickable():
            skills.intercept(wm, cmds)
        skills.face_ball_or_scan(wm, cmds)

    p = Probe(chase)
    run_drill([("A", "player", p)], [PLAY_ON, "(move (player A 1) -10 0 0 0 0)",
                                      "(move (ball) 6 10 0 -1.2 -0.7)"], cycles=40, seed=seed)
    reached = [r["step"] for r in p.rows if _true_gap(r) <= KICKABLE]
    assert reached, min(_true_gap(r) for r in p.rows)
    # the ball rolls 20 m before it stops: a player that runs straight at it is in time
    assert reached[0] <= 25


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_kick_to_point_lands_within_tolerance(seed: int):
    target = (20.0, 8.0)
    state = {"kicks": 0, "done": False}

    def kick(wm: WorldModel, cmds: Commands, step: int) -> None:
        if state["done"] or not wm.kickable() or wm.see_step < 0:
            return
        state["kicks"] += 1
        if kicking.kick_to(wm, cmds, *target, end_speed=0.0) == 0:
            state["done"] = True

    p = Probe(kick)
    run_drill([("A", "player", p)], [PLAY_ON, "(move (player A 1) 0 0 0 0 0)",
                                      "(move (ball) 0.6 0 0 0 0)"], cycles=80, seed=seed)
    assert state["done"] and state["kicks"] <= 2
    bx, by = p.rows[-1]["true_ball"]
    assert math.hypot(bx - target[0], by - target[1]) < 2.0


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_multi_step_kick_reaches_the_requested_speed(seed: int):
    state: dict = {"kicks": 0, "done_step": None}

    def kick(wm: WorldModel, cmds: Commands, step: int) -> None:
        if state["done_step"] is not None or not wm.kickable() or wm.see_step < 0:
            return
        state["kicks"] += 1
        if kicking.kick_at(wm, cmds, 0.0, 2.6) == 0:
            state["done_step"] = step

    p = Probe(kick)
    # the ball behind the player: one kick there reaches well under 2 m/cycle
    run_drill([("A", "player", p)], [PLAY_ON, "(move (player A 1) 0 0 0 0 0)",
                                      "(move (ball) -0.55 0.35 0 0 0)"], cycles=12, seed=seed)
    assert state["done_step"] is not None
    assert 2 <= state["kicks"] <= 4  # it could not be done in one
    after = next(r for r in p.rows if r["step"] == state["done_step"] + 1)
    vx, vy = after["true_ball_vel"]
    speed = math.hypot(vx, vy) / 0.94  # the step decays the kicked speed once
    assert abs(speed - 2.6) < 0.25
    assert abs(math.degrees(math.atan2(vy, vx))) < 6.0


def test_one_kick_when_one_is_enough():
    state = {"kicks": 0}

    def kick(wm: WorldModel, cmds: Commands, step: int) -> None:
        if state["kicks"] == 0 and wm.kickable() and wm.see_step >= 0:
            assert kicking.kick_at(wm, cmds, 30.0, 1.5) == 0
            state["kicks"] += 1

    p = Probe(kick)
    run_drill([("A", "player", p)], [PLAY_ON, "(move (player A 1) 0 0 0 0 0)",
                                      "(move (ball) 0.5 0 0 0 0)"], cycles=6, seed=4)
    assert state["kicks"] == 1


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_goalie_catches_a_shot(seed: int):
    def keep(wm: WorldModel, cmds: Commands, step: int) -> None:
        if skills.can_catch(wm):
            skills.catch(wm, cmds)
        elif wm.kickable():
            skills.turn_to_point(wm, cmds, wm.ball.x, wm.ball.y)  # catch next cycle
        elif wm.ball_age() < 6:
            skills.intercept(wm, cmds)
        skills.view_for_ball(wm, cmds)
        skills.face_ball_or_scan(wm, cmds)

    p = Probe(keep)
    run_drill([("A", "goalie", p)], [PLAY_ON, "(move (player A 1) -50 0 0 0 0)",
                                      "(move (ball) -32 6 0 -2.2 -0.5)"], cycles=30, seed=seed,
              coach_w_referee=True)
    assert any(r["catcher"] == 0 for r in p.rows)  # held: free kick for the goalie's side
    assert p.rows[-1]["mode"] == "free_kick_l"
