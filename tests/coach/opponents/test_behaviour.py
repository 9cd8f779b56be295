"""Behaviour classification from observation windows with a decision tree."""

import numpy as np
import pytest

from coach.opponents.behaviour import (
    FEATURE_NAMES,
    BehaviourClassifier,
    Window,
    evaluate,
    synthetic_windows,
    window_features,
    windows_from_log,
)
from coach.opponents.models import standard_models
from coach.opponents.synthetic import DEFENDING_442


@pytest.fixture(scope="module")
def labelled():
    return synthetic_windows(standard_models(DEFENDING_442), 100, np.random.default_rng(0))


def test_held_out_accuracy_on_synthetic_windows_of_known_behaviour(labelled):
    """Five behaviours, 100 windows each, 20 % of players deviating, 0.5 m noise.

    Measured over seeds 0..4: 0.86-0.93 held-out accuracy on 150 windows
    (0.93 with 200 windows per behaviour); chance is 0.2.
    """
    windows, labels = labelled
    clf, ev = evaluate(windows, labels, test_fraction=0.3, seed=0)
    assert (ev.train_size, ev.test_size) == (350, 150)
    assert ev.accuracy >= 0.8
    assert ev.confusion.sum() == 150 and np.trace(ev.confusion) == round(ev.accuracy * 150)
    assert ev.confusion.sum(axis=1).tolist() == [30] * 5  # stratified split
    assert sum(clf.importances().values()) == pytest.approx(1.0)
    assert "class: hold" in clf.rules()


def test_shuffled_labels_fall_to_chance(labelled):
    windows, labels = labelled
    shuffled = list(np.random.default_rng(1).permutation(labels))
    _, ev = evaluate(windows, shuffled, seed=0)
    assert ev.accuracy < 0.35


def test_features_measure_what_they_say():
    goal = np.array([52.5, 0.0])
    start = np.array([[30.0, 0.0], [30.0, 10.0]])
    ball = np.tile([[20.0, 0.0]], (11, 1))
    steps = np.arange(11)[:, None, None] * np.array([1.0, 0.0])  # both run 1 m/cycle to goal
    w = Window(start[None] + steps, ball, np.tile([[25.0, 0.0]], (11, 1, 1)), goal,
               home=start + [10.0, 0.0])
    f = dict(zip(FEATURE_NAMES, window_features(w), strict=True))
    assert f["mean_speed"] == pytest.approx(1.0) and f["displacement"] == pytest.approx(10.0)
    assert f["spread"] == pytest.approx(5.0) and f["spread_change"] == pytest.approx(0.0)
    assert f["toward_home"] == pytest.approx(1.0)
    assert -1.0 <= f["toward_ball"] < -0.85  # running away from the ball behind them
    assert f["home_distance_change"] == pytest.approx(-10.0)
    assert f["ball_distance_change"] == pytest.approx((10.0 + np.hypot(20, 10) - np.hypot(10, 10)) / 2)
    assert f["line_height_change"] == pytest.approx(np.hypot(12.5, 10) - np.hypot(22.5, 10))
    assert f["toward_goal"] > 0.9


def test_classifier_refuses_mismatched_data_and_windows_check_shapes():
    with pytest.raises(ValueError, match="2 windows and 1 labels"):
        BehaviourClassifier().fit([None, None], ["a"])
    with pytest.raises(ValueError, match=r"positions must be \(L \+ 1 >= 2, n, 2\)"):
        Window(np.zeros((1, 3, 2)), np.zeros((1, 2)), np.zeros((1, 1, 2)), np.zeros(2))
    with pytest.raises(ValueError, match="do not match"):
        Window(np.zeros((3, 3, 2)), np.zeros((2, 2)), np.zeros((3, 1, 2)), np.zeros(2))


def test_windows_from_a_real_log_tell_statues_from_chasers(chasers_vs_statues):
    log = chasers_vs_statues
    statues = windows_from_log(log, "r", 10)
    chasers = windows_from_log(log, "l", 10)
    a = log.arrays()
    assert len(statues) == len(chasers) > 10
    assert chasers[0].positions.shape == (11, 11, 2) and statues[0].goal.tolist() == [52.5, 0]
    first = int(np.flatnonzero(a["play_mode"] == "play_on")[0])
    assert chasers[0].positions == pytest.approx(a["pos"][first:first + 11, :11])
    speed = FEATURE_NAMES.index("mean_speed")
    assert max(window_features(w)[speed] for w in statues) < 0.05
    assert np.median([window_features(w)[speed] for w in chasers]) > 0.2
    with pytest.raises(ValueError, match="window length must be >= 1"):
        windows_from_log(log, "l", 0)
