"""The naive-Bayes posterior over movement models, and its learning curve on synthetic set plays."""

import numpy as np
import pytest

from coach.opponents.models import ChaseBall, FallBack, Hold, PositionDistribution
from coach.opponents.recognition import ModelPosterior, recognise
from coach.opponents.synthetic import (
    DEFENDING_442,
    HARD_SETTING,
    observe,
    random_set_play,
    recognition_curve,
)


def plays(model, count, seed=0, **kw):
    rng = np.random.default_rng(seed)
    return [observe(model, random_set_play(rng, **kw), rng, "sample") for _ in range(count)]


def test_each_update_moves_the_posterior_toward_the_truth():
    post = ModelPosterior([Hold(), ChaseBall(), FallBack()])
    assert post.posterior == pytest.approx({"hold": 1 / 3, "chase_ball": 1 / 3, "fall_back": 1 / 3})
    before = post.posterior["fall_back"]
    update = post.update(plays(FallBack(), 1)[0])
    assert update.log_likelihood.shape == (3,)
    assert update.posterior.sum() == pytest.approx(1.0)
    assert post.posterior["fall_back"] > before
    assert update.recognised == post.recognised == "fall_back" and post.decided
    assert post.observations == 1
    post.reset()
    assert post.observations == 0 and post.posterior["hold"] == pytest.approx(1 / 3)


def test_hundreds_of_set_plays_stay_finite_in_log_space():
    post = recognise([Hold(), ChaseBall(), FallBack()], plays(ChaseBall(), 300, seed=1))
    lp = post.log_posterior
    assert not np.isnan(lp).any() and lp.max() == pytest.approx(0.0)
    assert post.posterior["chase_ball"] == pytest.approx(1.0)
    assert lp[0] < -1e4  # hold: astronomically unlikely, still a number, not nan


class HoldToo(Hold):
    name = "hold_too"


def test_tied_models_are_reported_and_the_first_listed_wins():
    post = recognise([Hold(), HoldToo(), ChaseBall()], plays(Hold(), 3))
    assert post.tied == ("hold", "hold_too")
    assert post.recognised == "hold" and not post.decided
    assert ModelPosterior([ChaseBall(), Hold()]).recognised == "chase_ball"  # no data: first
    favoured = recognise([Hold(), HoldToo()], plays(Hold(), 3), prior={"hold": 1, "hold_too": 2})
    assert favoured.recognised == "hold_too" and favoured.decided


def test_a_model_without_prior_mass_is_never_recognised():
    post = recognise([Hold(), FallBack()], plays(FallBack(), 20), prior={"hold": 1.0})
    assert post.recognised == "hold" and post.posterior["fall_back"] == 0.0


@pytest.mark.parametrize(("prior", "needle"), [
    ({"nope": 1.0}, "unknown models ['nope']"),
    ({"hold": -1.0}, "must be finite, >= 0"),
    ({"hold": 0.0}, "not all 0"),
])
def test_bad_priors_are_refused(prior, needle):
    with pytest.raises(ValueError, match=needle.replace("[", r"\[").replace("]", r"\]")):
        ModelPosterior([Hold(), FallBack()], prior)


def test_a_set_play_impossible_under_every_model_carries_no_evidence():
    class Strict(Hold):
        name = "strict"

        def __init__(self):
            super().__init__(outlier=0.0)

    class StrictFall(FallBack):
        name = "strict_fall"

        def __init__(self):
            super().__init__(outlier=0.0)

    play = plays(Hold(), 1)[0]
    far = play.with_observed(play.opponents + 40.0)
    post = ModelPosterior([Strict(), StrictFall()])
    update = post.update(far)
    assert (update.log_likelihood == 0).all() and post.posterior["strict"] == pytest.approx(0.5)
    assert isinstance(Strict().predict(far), PositionDistribution)


def test_whole_teams_drawn_from_the_models_are_recognised_after_one_set_play():
    """Eleven opponents, each a draw of the true model: the easy case."""
    curve = recognition_curve(seeds=40, max_plays=2, generator="sample")
    for name in curve.models:
        assert curve.accuracy(name)[1] >= 0.95, name  # 200 seeds: 0.995 for chase_ball, else 1


def test_learning_curve_in_the_hard_setting_reaches_90_percent_after_5_set_plays():
    """Three opponents seen, 5..15 cycles, 30 % deviating, 0.5 m noise, server-style movement.

    Measured over 200 seeds per model (README): overall 0.747 after 1 set
    play, 0.933 after 3, 0.981 after 5, 1.0 after 9; the weakest model
    (fall_back) 0.98 after 5.  With 40 seeds the per-model accuracy after 5
    has a standard error near 0.03, so 0.85 per model and 0.9 overall leave
    three or more standard errors of margin.
    """
    curve = recognition_curve(seeds=40, max_plays=5, **HARD_SETTING)
    acc = curve.accuracy()
    assert acc[0] == pytest.approx(0.2)  # no data: the tie goes to the first model, hold
    assert acc[1] < acc[5] - 0.1  # it learns: one set play is not enough here
    assert acc[5] >= 0.9
    for name in curve.models:
        assert curve.accuracy(name)[5] >= 0.85, name
    low, high = curve.interval()
    assert (low <= acc).all() and (acc <= high).all()
    assert curve.plays_to_reach(0.9) is not None and curve.plays_to_reach(0.9) <= 5


def test_curves_are_reproducible_from_the_root_seed():
    a = recognition_curve(seeds=5, max_plays=3, root_seed=7, **HARD_SETTING)
    b = recognition_curve(seeds=5, max_plays=3, root_seed=7, **HARD_SETTING)
    assert all((a.correct[m] == b.correct[m]).all() for m in a.models)
    assert a.table().splitlines()[0].split()[1:] == list(a.models) + ["all"]


def test_the_synthetic_situations_respect_the_requested_shape():
    rng = np.random.default_rng(0)
    p = random_set_play(rng, n_observed=3, delta=(5, 5))
    assert p.delta == 5 and p.n_opponents == 3
    assert set(p.roles.tolist()) <= set(range(len(DEFENDING_442)))
    full = random_set_play(np.random.default_rng(0), delta=(5, 5))  # same draws, all 11
    dist = np.linalg.norm(full.opponents - full.ball[0], axis=1)
    assert sorted(p.roles.tolist()) == sorted(np.argsort(dist)[:3].tolist())
    assert p.opponents == pytest.approx(full.opponents[p.roles])


def test_fit_pace_picks_the_pace_that_generated_the_data():
    from coach.opponents.recognition import fit_pace

    rng = np.random.default_rng(5)
    truth = FallBack(pace=0.5)
    data = [observe(truth, random_set_play(rng, delta=(15, 25)), rng, "sample") for _ in range(6)]
    assert fit_pace(FallBack(), data).pace == pytest.approx(0.5)
    with pytest.raises(ValueError, match="no set plays"):
        fit_pace(FallBack(), [])
