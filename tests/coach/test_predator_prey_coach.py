"""The predator-prey coach as an mpades agent: variants, limitation learning, channel use."""

from __future__ import annotations

import numpy as np
import pytest

from coach.predator_prey import CoachAgent
from domains.predator_prey.agents import QLearningPredator
from mpades.config import ConfigError
from tests.domains.predator_prey.helpers import run_world

DIAGONALS = ["NE", "SE", "SW", "NW"]
DIAGONAL_NUMBERS = {2, 4, 6, 8}


class Watching(CoachAgent):
    """The coach, keeping every message it sends."""

    def think(self, ctx, sensation):
        before = len(ctx.actions)
        super().think(ctx, sensation)
        self.sent_messages = getattr(self, "sent_messages", [])
        self.sent_messages.extend(ctx.actions[before:])


def coached(variant="adaptive", seed=0, predator=None, coach_params=None, **world):
    coach = Watching(variant=variant, **(coach_params or {}))
    pred = predator or QLearningPredator()
    params = {"grid": 6, "episodes": 60, **world}
    w, _ = run_world([("predator", "predator", pred), ("coach", "coach", coach)], seed=seed,
                     **params)
    return w, coach, pred


def advised_actions(coach):
    return [a for m in getattr(coach, "sent_messages", []) for _, a in m.get("advice", [])]


def test_none_never_advises():
    world, coach, _ = coached("none")
    assert advised_actions(coach) == [] and world.counts["advice_accepted"] == 0


@pytest.mark.parametrize("variant", ["naive", "adaptive"])
def test_the_coach_keeps_to_the_channel_budget(variant):
    world, coach, _ = coached(variant, advice_bandwidth=2, advice_window=3)
    assert world.counts["advice_accepted"] > 0
    assert world.counts["advice_refused"] == 0


def test_visible_actions_are_learned_at_once_and_avoided():
    world, coach, _ = coached("adaptive", blocked=DIAGONALS)
    m = world.metrics()
    assert coach.learner.blocked == DIAGONAL_NUMBERS
    assert m["coach_belief"] == DIAGONALS and m["limitations_learned"]
    assert m["limitations_learned_episode"] <= 2
    late = [a for msg in coach.sent_messages[len(coach.sent_messages) // 2:]
            for _, a in msg.get("advice", [])]
    assert late and not set(late) & DIAGONAL_NUMBERS


def test_hidden_actions_are_learned_more_slowly():
    seen, hidden = [], []
    for seed in range(3):
        w, _, _ = coached("adaptive", seed, blocked=DIAGONALS)
        seen.append(w.metrics()["limitations_learned_episode"])
        w, coach, _ = coached("adaptive", seed, blocked=DIAGONALS, coach_sees_actions=False,
                              episodes=200)
        hidden.append(w.metrics()["limitations_learned_episode"])
        assert coach.learner.blocked == DIAGONAL_NUMBERS
    assert np.mean(hidden) > np.mean(seen)


def test_naive_keeps_advising_actions_the_predator_cannot_do():
    world, coach, _ = coached("naive", blocked=DIAGONALS)
    assert set(advised_actions(coach)) & DIAGONAL_NUMBERS
    assert world.metrics()["coach_belief_errors"][-1] == 4  # it never claims to know


def test_the_adaptive_coach_estimates_the_predators_memory():
    pred = QLearningPredator(memory=25)
    world, coach, _ = coached("adaptive", predator=pred, grid=10, episodes=80)
    assert coach.held.capacity is not None and abs(coach.held.capacity - 25) <= 3
    assert coach.horizon == pytest.approx(coach.held.capacity)  # 1 piece per step


def test_coaching_beats_no_coaching_and_adaptive_beats_naive_with_limited_actions():
    means = {}
    for variant in ("none", "naive", "adaptive"):
        means[variant] = np.mean([
            coached(variant, seed, grid=8, episodes=80, blocked=DIAGONALS)[0]
            .metrics()["steps_mean"] for seed in range(3)])
    assert means["adaptive"] < means["naive"] < means["none"]


def test_ablations_can_override_one_half_of_a_variant():
    coach = CoachAgent(variant="naive", selection="value")
    assert (coach.policy_mode, coach.selection) == ("full", "value")
    coach = CoachAgent(variant="adaptive", policy="full")
    assert (coach.policy_mode, coach.selection) == ("full", "value")


def test_bad_coach_parameters_are_one_line_config_errors():
    with pytest.raises(ConfigError, match="CoachAgent params: variant"):
        CoachAgent(variant="wise")
    with pytest.raises(ConfigError, match="assumed_memory"):
        CoachAgent(assumed_memory=0)
