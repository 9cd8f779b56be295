"""Predators: advice memory, Q-learning updates, trust, bandit learners, baselines."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.predator_prey.agents import (
    AdviceMemory,
    OptimalPredator,
    QLearningPredator,
    RandomPredator,
    TrustingPredator,
)
from domains.predator_prey.bandits import Exp3, Hedge
from domains.predator_prey.mdp import mdp_for, solve_cached
from domains.predator_prey.rules import Rules
from mpades.agent import ThinkContext
from mpades.config import ConfigError

from .helpers import Recorder, run_world

RULES = {"grid": 5, "prey": 1, "actions": list(range(9)), "prey_policy": "random",
         "capture_radius": 0, "episode_limit": 50, "step_period": 20, "bandwidth": 1,
         "window": 1, "coach_sees_actions": True}


def ctx(seed=0):
    return ThinkContext("predator", np.random.default_rng(seed), None)


def test_advice_memory_evicts_the_oldest():
    mem = AdviceMemory(2)
    mem.add(1, 3)
    mem.add(2, 4)
    mem.add(1, 5)  # refreshes state 1
    mem.add(3, 6)  # evicts state 2, the oldest
    assert mem.pieces == {1: 5, 3: 6} and mem.evicted == 1 and len(mem) == 2
    unlimited = AdviceMemory(None)
    for s in range(100):
        unlimited.add(s, 0)
    assert len(unlimited) == 100
    with pytest.raises(ValueError):
        AdviceMemory(0)


def test_q_update_uses_the_outcome_of_the_applied_action():
    agent = QLearningPredator(alpha=0.5, gamma=0.9, epsilon=0.0)
    c = ctx()
    agent.think(c, {"t": 0, "state": 7, "applied": None, "rules": RULES})
    a0 = c.actions[0]["action"]
    agent.think(c, {"t": 1, "state": 8, "applied": 0})
    assert agent.q[7][a0] == pytest.approx(0.5 * (-1 + 0.9 * 0.0))
    # A late action (applied is not our tag) is not learned from.
    before = {k: list(v) for k, v in agent.q.items()}
    agent.think(c, {"t": 2, "state": 9, "applied": None})
    assert {k: v for k, v in agent.q.items() if k != 9} == before
    # Capture ends the episode: no bootstrap.
    agent.think(c, {"t": 3, "state": 4, "applied": 2, "ended": {"cause": "capture", "last": 0}})
    a2 = c.actions[2]["action"]
    assert agent.q[9][a2] == pytest.approx(0.5 * -1)


def test_advice_is_followed_with_the_trust_probability():
    for trust, expect in ((1.0, 1.0), (0.0, 0.0), (0.3, 0.3)):
        agent = QLearningPredator(epsilon=0.0, trust=trust)
        c = ctx(1)
        agent.think(c, {"t": 0, "state": 3, "applied": None, "rules": RULES,
                        "advice": [[3, 8]]})
        follows = 0
        for t in range(1, 2001):
            agent.think(c, {"t": t, "state": 3, "applied": None})
            raw = c.actions[-1]
            follows += raw["followed"]
            assert raw["followed"] == (raw["action"] == 8) or not raw["followed"]
        assert abs(follows / 2000 - expect) < 0.04


def test_no_advice_means_followed_is_null_and_greedy_ties_are_random():
    agent = QLearningPredator(epsilon=0.0)
    c = ctx(2)
    agent.think(c, {"t": 0, "state": 3, "applied": None, "rules": RULES})
    chosen = set()
    for t in range(1, 200):
        agent.think(c, {"t": t, "state": 3, "applied": None})
        chosen.add(c.actions[-1]["action"])
        assert c.actions[-1]["followed"] is None
    assert chosen == set(range(9))  # all Q values tie at 0


def test_q_learning_improves_with_experience():
    agent = QLearningPredator(alpha=0.2, gamma=0.95, epsilon=0.05)
    world, _ = run_world([("predator", "predator", agent)], grid=6, prey=1, episodes=400,
                         seed=3)
    steps = world.metrics()["episode_steps"]
    assert np.mean(steps[-100:]) < 0.6 * np.mean(steps[:100])


def test_exp3_learns_the_better_arm_from_bandit_feedback():
    rng = np.random.default_rng(0)
    learner = Exp3(2, gamma=0.1)
    for _ in range(3000):
        arm = learner.draw(rng.random())
        learner.update(arm, 0.9 if arm == 0 else 0.3)
    assert learner.probabilities()[0] > 0.9
    assert math.isclose(sum(learner.probabilities()), 1.0)
    with pytest.raises(ValueError):
        Exp3(2, gamma=0)


def test_hedge_moves_weight_to_the_better_expert():
    learner = Hedge(3, eta=0.5, prior=[0.2, 0.4, 0.4])
    for _ in range(50):
        learner.update([1.0, 0.2, 0.0])
    p = learner.probabilities()
    assert p[0] > 0.99 and p[1] > p[2]
    with pytest.raises(ValueError, match="needs 3 rewards"):
        learner.update([1.0])


class ScriptedCoach(Recorder):
    """Advises, for the state just seen, the best (or the worst) action of the exact MDP."""

    def __init__(self, worst: bool = False) -> None:
        super().__init__(self.policy)
        rules = Rules(grid=5, prey=1)
        self.mdp = mdp_for(rules)
        self.solution = solve_cached(rules, rules.actions)
        self.worst = worst

    def policy(self, s):
        state = s["state"]
        if self.worst:  # the action with the most expected steps to go
            action = int(np.argmax(self.solution.q[int(self.mdp.index_of[state])]))
        else:
            action = int(self.solution.policy[state])
        return {"advice": [[state, action]]}


@pytest.mark.parametrize("rule", ["exp3", "mw"])
def test_a_coach_must_earn_the_trust_of_a_trusting_predator(rule):
    trusts, followed = {}, {}
    for name, coach in (("best", ScriptedCoach()), ("worst", ScriptedCoach(worst=True))):
        agent = TrustingPredator(rule=rule, initial_trust=0.5, epsilon=0.1)
        world, _ = run_world([("predator", "predator", agent), ("coach", "coach", coach)],
                             grid=5, prey=1, episodes=300, episode_limit=50, seed=1)
        trusts[name] = agent.trust_probability()
        followed[name] = world.metrics()["advice_trust"]
    assert trusts["best"] > 0.7 and trusts["worst"] < 0.3
    # The world's trust metric (share of advised steps followed) agrees: seeds 1-5 give
    # 0.66-0.99 for the best coach and 0.01-0.15 for the worst.
    assert followed["best"] > 0.6 and followed["worst"] < 0.2


def test_baselines():
    rnd, _ = run_world([("predator", "predator", RandomPredator())], grid=5, prey=1,
                       episodes=200, seed=0)
    opt, _ = run_world([("predator", "predator", OptimalPredator())], grid=5, prey=1,
                       episodes=200, seed=0)
    limited, _ = run_world([("predator", "predator", OptimalPredator(blocked=["NE", "SW"]))],
                           grid=5, prey=1, episodes=200, seed=0, blocked=["NE", "SW"])
    r, o, lim = (w.metrics()["steps_mean"] for w in (rnd, opt, limited))
    assert o < lim < r and limited.counts["blocked_attempts"] == 0


def test_bad_agent_parameters_are_one_line_config_errors():
    with pytest.raises(ConfigError, match="QLearningPredator params: alpha"):
        QLearningPredator(alpha=2)
    with pytest.raises(ConfigError, match="TrustingPredator params: rule"):
        TrustingPredator(rule="vote")
    with pytest.raises(ConfigError, match="memory"):
        QLearningPredator(memory=0)
    with pytest.raises(ConfigError, match="Extra inputs"):
        QLearningPredator(alhpa=0.1)
