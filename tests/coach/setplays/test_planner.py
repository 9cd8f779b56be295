"""The set-play planner: timings from the server's physics, plans the model predicts safe,
MASTNs that hold together at the executors' latency, and chunks that fit the coach channel."""

from __future__ import annotations

import numpy as np
import pytest

from coach.mastn import PlanError
from coach.opponents import ChaseBall, FallBack, Hold, MarkNearest, PlayerDynamics, ball_path
from coach.setplays.plan import GO_A, KICK1, RECV_A, RECV_B, SHOOT, START, ChunkCollector, encode
from coach.setplays.planner import (
    SetPlayPlanner,
    ball_cycles,
    run_cycles,
    situation_from_positions,
)
from domains.soccer.clang.channel import CoachChannel
from domains.soccer.params import ServerParams

OPPONENTS = np.array([[51.0, 0.0], [40.0, -8.0], [40.0, 8.0], [36.0, 0.0], [33.0, -14.0],
                      [33.0, 14.0]])
SITUATION = situation_from_positions((25.0, -10.0), {9: (24.0, -10.5), 10: (30.0, -2.0),
                                                     11: (34.0, -15.0)}, OPPONENTS, kicker=9)


@pytest.mark.parametrize("decay", [0.94, 0.9])
def test_ball_cycles_are_the_servers_ball_path(decay):
    params = ServerParams(ball_decay=decay)
    for distance, speed in ((5.0, 1.0), (12.0, 1.8), (20.0, 2.4)):
        n = ball_cycles(distance, speed, decay)
        path = ball_path([0, 0], [speed, 0], n, params)
        assert path[n, 0] >= distance > path[n - 1, 0]
    assert ball_cycles(30.0, 1.0, 0.94) is None  # it stops at 1 / 0.06 = 16.7 m


def test_run_cycles_follow_the_dash_dynamics():
    slow = PlayerDynamics.from_params(ServerParams(player_speed_max=0.6))
    fast = PlayerDynamics.from_params()
    assert run_cycles(10.0, slow) > run_cycles(10.0, fast) > run_cycles(4.0, fast) > 0
    covered = np.cumsum(fast.steps(run_cycles(10.0, fast, turn=0)))
    assert covered[-1] >= 9.5 > covered[-2]


@pytest.mark.parametrize("model", [Hold(), ChaseBall(), FallBack(), MarkNearest()])
def test_the_plan_holds_together_and_keeps_to_its_safe_windows(model):
    planner = SetPlayPlanner(model)
    plan = planner.plan(SITUATION, "q")
    m = plan.mastn
    d = m.distance
    assert m.plan_id == "q" and m.origin == START and not m.deadlocks(planner.config.latency)
    assert d[START, SHOOT] <= 80 and -d[SHOOT, START] > 0  # the shot comes, within the horizon
    assert set(m.owners) == {"p9", "p10", "p11"} and m.owners[KICK1] == "p9"
    # the receptions come after the kicks that feed them, by the ball's travel time
    assert -d[RECV_A, KICK1] >= 1 and -d[RECV_B, RECV_A] >= 1
    # what the model predicts for the plan is what the search scored it with
    assert planner.predicted(SITUATION, plan) == pytest.approx(plan.info["predicted"], abs=1e-3)
    assert planner.predicted(SITUATION, plan) >= planner.predicted(SITUATION, planner.fixed(SITUATION))


def test_plans_follow_the_model():
    hold, chase = (SetPlayPlanner(m).plan(SITUATION) for m in (Hold(), ChaseBall()))
    assert hold.info["waypoints"] != chase.info["waypoints"]
    # each is the better of the two under its own model
    for planner, own, other in ((SetPlayPlanner(Hold()), hold, chase),
                                (SetPlayPlanner(ChaseBall()), chase, hold)):
        assert planner.predicted(SITUATION, own) >= planner.predicted(SITUATION, other)
    # opponents running at the ball make every pass riskier than opponents standing still
    assert chase.info["predicted"] < hold.info["predicted"]


def test_a_reception_the_model_expects_an_opponent_at_gets_a_deadline():
    # an opponent standing 2 m from receiver 10, in the way of any pass to it
    crowd = np.vstack([OPPONENTS, [[30.5, -3.5]]])
    sit = situation_from_positions(SITUATION.ball, dict([SITUATION.kicker, *SITUATION.receivers]),
                                   crowd, kicker=9)
    plan = SetPlayPlanner(ChaseBall()).plan(sit)
    bounds = [(c.i, c.j) for c in plan.mastn.stn.constraints]
    assert (KICK1, RECV_A) in bounds or (KICK1, RECV_B) in bounds  # tightened windows
    assert plan.mastn.stn.constraints[-1].hi < np.inf


@pytest.mark.parametrize("size", [128, 48])
def test_the_plan_travels_in_freeform_chunks_the_coach_channel_takes(size):
    plan = SetPlayPlanner(FallBack()).plan(SITUATION)
    chunks = encode(plan, size)
    channel = CoachChannel()
    for k, text in enumerate(chunks):
        assert len(text) <= size
        assert channel.submit(k, "free_kick_l", f'(freeform "{text}")').accepted, text
    collector = ChunkCollector()
    got = [collector.add(text) for text in reversed(chunks)]  # any order
    assert got[:-1] == [None] * (len(chunks) - 1) and not collector.pending
    heard = got[-1]
    assert heard.mastn.owners == plan.mastn.owners
    assert np.array_equal(heard.mastn.distance, plan.mastn.distance)
    assert [a.kind for a in heard.actions] == [a.kind for a in plan.actions]
    for a, b in zip(heard.actions, plan.actions, strict=True):
        assert abs(a.x - b.x) <= 0.05 and abs(a.y - b.y) <= 0.05 and abs(a.speed - b.speed) <= 0.05
    assert heard.action(GO_A).kind == "go"


def test_a_set_play_without_two_receivers_is_a_one_line_error():
    with pytest.raises(PlanError, match=r"two receivers besides the kicker, got \[10\]"):
        situation_from_positions((25, 0), {9: (24, 0), 10: (30, 0)}, OPPONENTS, kicker=9)
