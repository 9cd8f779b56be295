"""Distributed execution: never a broken constraint; a missed window stops everyone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from coach.mastn import (
    ABORTED,
    DONE,
    MASTN,
    RUNNING,
    Channel,
    PlanExecutor,
    random_behaviour,
    simulate,
)
from coach.mastn.execute import abort_message, notice
from coach.stn import STN, DispatchError

from .plans import pass_play, random_plan


def assert_clean(plan: MASTN, out) -> None:
    """No constraint broken; all done, or all aborted and nobody acting once it knew."""
    assert out.violated(plan) == []
    statuses = set(out.status.values())
    assert statuses in ({DONE}, {ABORTED}), out.status
    if statuses == {DONE}:
        assert not np.isnan(out.times).any()
    else:
        for p, t in enumerate(out.times):
            owner = plan.owners[p]
            if not math.isnan(t) and p != plan.origin:
                assert t < out.aborted_at[owner]


@pytest.mark.parametrize("seed", range(6))
def test_random_plans_never_break_a_constraint(seed):
    rng = np.random.default_rng(600 + seed)
    done = 0
    runs = 30
    for _ in range(runs):
        plan = random_plan(rng, int(rng.integers(2, 12)), int(rng.integers(2, 5)),
                           extra=int(rng.integers(0, 4)))
        observe = int(rng.integers(0, 3))
        channel = Channel(delay=int(rng.integers(1, 3)), max_length=10)
        out = simulate(plan, int(rng.integers(0, 1000)), rng, observe_latency=observe,
                       channel=channel, behaviour=random_behaviour(float(rng.uniform(0.1, 0.9))))
        assert_clean(plan, out)
        done += all(s == DONE for s in out.status.values())
    assert done >= runs // 2  # the rules do not simply give up


def test_executors_told_news_is_instant_do_break_constraints():
    """The check above can fail: without the wait rule (latency 0 while news takes
    up to 2 cycles) some executions break the plan."""
    rng = np.random.default_rng(600)
    broken = 0
    for _ in range(60):
        plan = random_plan(rng, int(rng.integers(2, 12)), int(rng.integers(2, 5)),
                           extra=int(rng.integers(0, 4)))
        out = simulate(plan, 0, rng, observe_latency=2, channel=Channel(delay=2), latency=0)
        broken += bool(out.violated(plan))
    assert broken > 0


def test_with_generous_windows_every_run_completes():
    rng = np.random.default_rng(42)
    for _ in range(40):
        plan = random_plan(rng, int(rng.integers(2, 10)), 3, slack=12, min_slack=5, extra=0)
        out = simulate(plan, 0, rng, observe_latency=2, channel=Channel(delay=2))
        assert_clean(plan, out)
        assert set(out.status.values()) == {DONE}


def test_the_pass_play_runs_inside_its_windows():
    plan = pass_play()
    for seed in range(30):
        out = simulate(plan, 500, np.random.default_rng(seed), observe_latency=2)
        assert_clean(plan, out)
        assert set(out.status.values()) == {DONE}
        assert out.messages == 0  # every point is observable: no message needed


def test_a_missed_window_aborts_the_pass_play_for_everyone():
    plan = pass_play()
    lazy_b = {"B": lambda agent, point, now, hi, rng: point != 2}  # B never takes the ball
    for seed in range(10):
        rng = np.random.default_rng(seed)
        out = simulate(plan, 500, rng, observe_latency=2, behaviours=lazy_b)
        assert_clean(plan, out)
        assert set(out.status.values()) == {ABORTED}
        b = out.executors["B"]
        assert b.abort.point == 2 and b.abort.agent == "B"
        assert "recvB" in b.abort.reason
        for other in ("A", "C"):
            assert out.executors[other].abort.point == 2
        # A kicked; nobody passed or shot
        assert not math.isnan(out.times[1]) and np.isnan(out.times[2:]).all()
        # B gave up on the cycle after recvB's window closed: A's kick + 15
        assert out.aborted_at["B"] == out.times[1] + 15 + 1


def test_unobservable_points_are_told_by_message_within_the_channels_limits():
    rng = np.random.default_rng(9)
    sent = 0
    for _ in range(20):
        plan = random_plan(rng, 8, 3, p_observable=0.0, slack=10)
        channel = Channel(delay=2, max_length=10, per_window=2, window=1)
        out = simulate(plan, 0, rng, observe_latency=1, channel=channel)
        assert_clean(plan, out)
        sent += out.messages
    assert sent > 0


def test_the_wait_rule_makes_a_point_follow_news_it_cannot_outrun():
    # b's point y may trail a's x by at most 2 cycles; news takes up to 3
    stn = STN(["start", "x", "y"], [(0, 1, 0, 20), (1, 2, -5, 2)])
    plan = MASTN(stn, ["a", "a", "b"], origin=0)
    a, b = PlanExecutor(plan, "a", 0, latency=3), PlanExecutor(plan, "b", 0, latency=3)
    assert b.ready(1) == [2]  # y may run first: x can still follow within 5 cycles
    assert a.ready(1) == []   # x must wait for y: y could not follow within 2 after news of x
    b.execute(2, 4)
    a.observe(2, 4)
    assert a.ready(6) == [1]
    assert a.ready(10) == []  # x at most 5 after y
    assert a.tick(10) == ABORTED and a.abort.point == 1
    assert a.outbox == [abort_message(plan, 1)]


def test_no_news_of_a_teammate_past_its_window_aborts():
    stn = STN(["start", "x", "y"], [(0, 1, 0, 5), (1, 2, 1, 5)])
    plan = MASTN(stn, ["a", "a", "b"], origin=0)
    b = PlanExecutor(plan, "b", 100, latency=2)
    assert b.tick(107) == RUNNING  # x's window closes at 105, news may take 2 more
    assert b.tick(108) == ABORTED and b.abort.point == 1 and "no news" in b.abort.reason


def test_a_report_outside_its_window_aborts():
    stn = STN(["start", "x", "y"], [(0, 1, 3, 5), (1, 2, 1, 5)])
    plan = MASTN(stn, ["a", "a", "b"], origin=0)
    b = PlanExecutor(plan, "b", 0, latency=1)
    b.observe(1, 9)
    assert b.status == ABORTED and "outside its window" in b.abort.reason


def test_messages_notices_and_aborts():
    stn = STN(["start", "x", "y"], [(0, 1, 0, 5), (1, 2, 1, 5)])
    plan = MASTN(stn, ["a", "a", "b"], [True, False, True], plan_id="q", origin=0)
    a, b = PlanExecutor(plan, "a", 50, latency=1), PlanExecutor(plan, "b", 50, latency=1)
    sent = a.execute(1, 52)
    assert sent == [notice(plan, 1, 2)] == ["qx1.2"] and len(sent[0]) <= 10
    b.receive("px1.2")  # another plan's: ignored
    assert b.ready(53) == []
    b.receive(sent[0])
    assert b.time_of(1) == 52 and b.ready(53) == [2]
    b.receive("qa2")
    assert b.status == ABORTED and b.ready(53) == []
    with pytest.raises(DispatchError, match="aborted"):
        b.execute(2, 53)
    assert a.status == RUNNING
    a.receive("qa2")  # a's own points are done; it still learns the plan failed
    assert a.status == ABORTED


def test_an_agent_executes_only_its_own_points():
    plan = pass_play()
    a = PlanExecutor(plan, "A", 0, latency=1)
    with pytest.raises(DispatchError, match="B's"):
        a.execute(2, 5)
    with pytest.raises(DispatchError):
        a.execute(1, 1)  # before its window opens at 2


def test_points_that_would_wait_for_each_other_abort_at_once():
    # b's y must follow a's x within 1 cycle: with news 2 cycles old neither can go first
    stn = STN(["start", "x", "y"], [(0, 1, 0, math.inf), (1, 2, 0, 1)])
    plan = MASTN(stn, ["a", "a", "b"], origin=0)
    assert plan.deadlocks(2) == [(1, 2)] and plan.deadlocks(1) == []
    out = simulate(plan, 0, np.random.default_rng(0), observe_latency=2)
    assert_clean(plan, out)
    assert out.aborted_at == {"a": 0, "b": 0}
    assert "would each wait for news of the other" in out.executors["a"].abort.reason
    # with news one cycle old, x goes first and y follows at once
    out = simulate(plan, 0, np.random.default_rng(0), observe_latency=1)
    assert_clean(plan, out)
    assert set(out.status.values()) == {DONE} and out.times[2] - out.times[1] == 1
