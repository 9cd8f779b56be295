"""The world model: conformance, timing of steps, the advice channel, metrics, errors."""

from __future__ import annotations

import pytest

from domains.predator_prey.world import PredatorPreyWorld
from mpades.benchworld import burn_cpu
from mpades.config import ConfigError, parse_config, resolve_world
from mpades.testing import check_world
from mpades.world import ActionError

from .helpers import Recorder, run_world, stay

ROLES = [("predator", "predator"), ("coach", "coach")]


@pytest.mark.parametrize("params", [
    {},
    {"grid": 6, "blocked": ["NE", "SW"], "coach_sees_actions": False, "advice_window": 3},
    {"grid": 5, "prey": 1, "actions": 5, "prey_policy": "flee", "capture_radius": 1,
     "advice_bandwidth": None, "advice_latency": 0, "episode_limit": 7},
])
def test_conformance_checker_passes(params):
    assert check_world(PredatorPreyWorld, params, agents=ROLES, end_time=3000) == []


def test_one_step_per_period_and_sensations_after_each_step():
    pred = Recorder(stay)
    world, engine = run_world([("predator", "predator", pred)], end_time=200,
                              step_period=20, grid=7)
    assert world.steps == 10  # steps at ticks 20, 40, ..., 200
    # Sensed at 0, 20, ..., 200; the last one would arrive at 201, after the end.
    assert [s["t"] for s in pred.seen] == list(range(10))
    assert "rules" in pred.seen[0] and "rules" not in pred.seen[1]
    assert pred.seen[0]["rules"]["actions"] == list(range(9))
    assert world.counts["missed_steps"] == 0
    assert all(s["applied"] == s["t"] - 1 for s in pred.seen[1:])


def test_a_predator_thinking_past_the_step_misses_it():
    # Declared think time of 19 ticks: stamped at t+1+19, realized at t+21 > t+20.
    pred = Recorder(stay)
    world, _ = run_world([("predator", "predator", pred)], end_time=400, think_ticks=19,
                         step_period=20, grid=7)
    assert world.steps == 20
    assert world.counts["missed_steps"] == 20
    # Step 1 (tick 20) has no answer yet; each later step finds the previous step's answer,
    # realized one tick after that step: 19 late actions.
    assert world.counts["late_actions"] == 19
    assert all(s["applied"] is None for s in pred.seen)
    fast, _ = run_world([("predator", "predator", Recorder(stay))], end_time=400,
                        think_ticks=18, step_period=20, grid=7)
    assert fast.counts["missed_steps"] == 0


class Burner(Recorder):
    """A predator that burns CPU before answering: slow thinking, measured."""

    def __init__(self, cpu_ms: float) -> None:
        super().__init__(stay)
        self.cpu_ms = cpu_ms

    def think(self, ctx, sensation):
        burn_cpu(self.cpu_ms / 1000)
        super().think(ctx, sensation)


def test_in_measured_mode_slow_thinking_costs_steps():
    # 1 tick = 1 ms of CPU; a step every 20 ticks.  30 ms of thinking always misses.
    slow, _ = run_world([("predator", "predator", Burner(30.0))], measured={"predator"},
                        end_time=800, step_period=20, grid=7)
    assert slow.steps == 40
    assert slow.counts["missed_steps"] == 40
    quick, _ = run_world([("predator", "predator", Burner(0.0))], measured={"predator"},
                         end_time=800, step_period=20, grid=7)
    assert quick.counts["missed_steps"] == 0


def advice_coach(pieces_per_step: int):
    def policy(s):
        # Advise "stay" for a handful of valid states, every step.
        return {"advice": [[s["state"], 0]] * pieces_per_step}
    return Recorder(policy)


def test_bandwidth_refuses_and_counts_the_excess():
    coach = advice_coach(5)
    world, _ = run_world([("predator", "predator", Recorder(stay)), ("coach", "coach", coach)],
                         end_time=20 * 30, step_period=20, grid=7,
                         advice_bandwidth=2, advice_window=3)
    # 31 coach messages (t = 0..30) of 5 pieces; windows of 3 steps accept 2 pieces each.
    sent = 5 * len(coach.seen)
    windows = {s["t"] // 3 for s in coach.seen}
    assert world.counts["advice_accepted"] == 2 * len(windows)
    assert world.counts["advice_refused"] == sent - 2 * len(windows)
    budgets = [s["budget"] for s in coach.seen]
    assert budgets[0] == 2 and all(b == (2 if s["t"] % 3 == 0 else 0)
                                   for s, b in zip(coach.seen, budgets, strict=True))


def test_advice_reaches_the_predator_in_its_next_sensation():
    pred = Recorder(stay)
    world, _ = run_world([("predator", "predator", pred), ("coach", "coach", advice_coach(1))],
                         end_time=200, step_period=20, grid=7, advice_latency=5)
    assert "advice" not in pred.seen[0]
    # Advice sent after sensation t arrives with sensation t + 1 (stamped t*20 + 3 + 5).
    for before, after in zip(pred.seen, pred.seen[1:], strict=False):
        assert after["advice"] == [[before["state"], 0]]
    assert world.counts["advice_delivered"] == world.counts["advice_accepted"]


def test_advice_slower_than_a_step_arrives_a_sensation_later():
    pred = Recorder(stay)
    run_world([("predator", "predator", pred), ("coach", "coach", advice_coach(1))],
              end_time=200, step_period=20, grid=7, advice_latency=25)
    assert "advice" not in pred.seen[1]
    assert pred.seen[2]["advice"] == [[pred.seen[0]["state"], 0]]


def test_coach_sees_choices_only_when_allowed():
    def north(s):
        return {"step": s["t"], "action": 1}

    for visible in (True, False):
        coach = Recorder()
        run_world([("predator", "predator", Recorder(north)), ("coach", "coach", coach)],
                  end_time=100, grid=7, blocked=["N"], coach_sees_actions=visible)
        later = coach.seen[1:]
        assert all(s["moved"] == 0 for s in later)  # a blocked move looks like staying
        if visible:
            assert all(s["chosen"] == 1 for s in later)
        else:
            assert all("chosen" not in s for s in later)


def test_episodes_metrics_and_stop():
    world, _ = run_world([("predator", "predator", Recorder(stay)),
                          ("coach", "coach", Recorder())],
                         grid=5, episodes=12, episode_limit=15, final_episodes=5)
    m = world.metrics()
    assert m["episodes"] == 12 and world.done()
    assert len(m["episode_steps"]) == len(m["episode_captured"]) == 12
    assert len(m["coach_belief_errors"]) == 12 and m["coach_belief_errors"][0] == 0
    assert all(1 <= s <= 15 for s in m["episode_steps"])
    assert m["steps"] == sum(m["episode_steps"]) == m["steps_auc"]
    assert m["steps_final"] == pytest.approx(sum(m["episode_steps"][-5:]) / 5)
    captured = [c for c, s in zip(m["episode_captured"], m["episode_steps"], strict=True)
                if s < 15]
    assert all(c == 2 for c in captured)
    assert m["capture_rate"] == pytest.approx(len(captured) / 12)


def test_belief_is_scored_against_the_truth():
    def believer(s):
        return {"belief": ["NE"]} if s["t"] == 0 else None

    world, _ = run_world([("predator", "predator", Recorder(stay)),
                          ("coach", "coach", Recorder(believer))],
                         grid=5, episodes=4, episode_limit=10, blocked=["NE", "E"])
    m = world.metrics()
    assert m["coach_belief"] == ["NE"]
    assert m["coach_belief_errors"] == [1, 1, 1, 1]
    assert not m["limitations_learned"] and m["limitations_learned_episode"] == 4


def test_follow_flags_are_counted():
    def follower(s):
        return {"step": s["t"], "action": 0, "followed": s["t"] % 2 == 0}

    world, _ = run_world([("predator", "predator", Recorder(follower))], grid=5, episodes=3)
    m = world.metrics()
    # Every episode has an even number of steps, so exactly every other one was followed.
    assert all(n % 2 == 0 for n in m["episode_steps"])
    assert m["advice_followed"] == m["advice_ignored"] == m["steps"] // 2
    assert m["episode_follow_rate"] == [0.5, 0.5, 0.5]
    assert m["advice_trust"] == m["advice_follow_rate"] == 0.5


def test_parse_action_rejects_garbage_with_a_reason():
    world = PredatorPreyWorld(grid=5, actions=5)
    world.predator, world.coach = "p", "c"
    with pytest.raises(ActionError, match="'action' must be one of"):
        world.parse_action("p", {"step": 0, "action": 2})  # NE is not in the 5-action set
    with pytest.raises(ActionError, match="'step' must be"):
        world.parse_action("p", {"action": 1})
    with pytest.raises(ActionError, match="must be a JSON object"):
        world.parse_action("p", [0, 1])
    with pytest.raises(ActionError, match="advice\\[0\\].*valid non-terminal state"):
        world.parse_action("c", {"advice": [[0, 1]]})
    with pytest.raises(ActionError, match="advice\\[1\\]: action 2"):
        world.parse_action("c", {"advice": [[1, 1], [1, 2]]})
    with pytest.raises(ActionError, match="belief: unknown action"):
        world.parse_action("c", {"belief": ["up"]})
    with pytest.raises(ActionError, match="no role"):
        world.parse_action("x", {})
    assert world.parse_action("c", {"advice": [[1, 3]], "belief": ["N"]}) == (((1, 3),), (1,))


def test_roles_are_checked_with_a_one_line_error():
    with pytest.raises(ConfigError, match="exactly one agent with role 'predator'"):
        run_world([("a", "predator", Recorder()), ("b", "predator", Recorder())], end_time=5)
    with pytest.raises(ConfigError, match="others 'x' \\(role 'scout'\\)"):
        run_world([("a", "predator", Recorder()), ("x", "scout", Recorder())], end_time=5)


@pytest.mark.parametrize("world, msg", [
    ({"blocked": ["stay"]}, "stay cannot be blocked"),
    ({"blocked": ["up"]}, "unknown action 'up'"),
    ({"actions": 5, "blocked": ["NE"]}, "NE not in the 5-action set"),
    ({"grid": 40}, "at most 2000000 are supported"),
    ({"step_period": 2}, "step_period"),
    ({"episodes": 0}, "episodes"),
    ({"gird": 10}, "gird"),
])
def test_bad_parameters_are_reported_by_field(world, msg):
    config = parse_config({"domain": "predator_prey", "end_time": 10, "world": world})
    with pytest.raises(ConfigError, match=msg) as info:
        resolve_world(config, "pp.toml")
    assert "\n" not in str(info.value) and "pp.toml: world" in str(info.value)
