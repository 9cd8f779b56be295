"""The movement models: predicted points, reach, truncation, normalisation and the floor."""

import numpy as np
import pytest
from scipy import integrate

from coach.opponents.models import (
    ChaseBall,
    FallBack,
    Hold,
    MarkNearest,
    PositionDistribution,
    ReturnToFormation,
    pursue,
    standard_models,
)
from coach.opponents.reach import ball_path
from coach.opponents.setplay import SetPlay, SetPlayError


def play(delta=10, **kw):
    base = dict(opponents=[[30.0, 0.0], [40.0, 10.0]], attackers=[[25.0, 5.0], [42.0, 14.0]],
                ball=ball_path((20, 0), (2.0, 1.0), delta), goal=(52.5, 0.0))
    base.update(kw)
    return SetPlay(**base)


def test_hold_predicts_the_start():
    p = play()
    assert Hold().predict_mean(p) == pytest.approx(p.opponents)


def test_a_moving_opponent_starts_where_its_momentum_carries_it():
    still = play()
    moving = play(velocity=[[0.4, 0.0], [0.0, 0.0]])
    carry = moving.carry()
    assert carry[0, 0] > 1.0 and carry[0, 1] == 0.0 and carry[1] == pytest.approx([0.0, 0.0])
    assert Hold().predict_mean(moving) == pytest.approx(moving.opponents + carry)
    # the pursuit starts from the carried point; the reachable disk moves with it
    chase = ChaseBall()
    assert chase.predict_mean(moving)[1] == pytest.approx(chase.predict_mean(still)[1])
    there = moving.carried()
    assert (Hold().predict(moving).logpdf(there) > Hold().predict(still).logpdf(there) + 0.5)[0]
    with pytest.raises(SetPlayError, match="velocity has 1 rows, expected 2"):
        play(velocity=[[0.0, 0.0]])


def test_with_a_chaser_an_opponent_may_go_for_the_ball_whatever_the_model():
    p = play()
    chased = p.with_observed(ChaseBall().predict_mean(p))  # both went for the ball
    stood = p.with_observed(p.opponents)
    hold, robust, chase = Hold(), Hold(chaser=0.1), ChaseBall()
    # without the chaser a ball-chaser is an outlier to hold; with it, a tenth of a chaser
    assert robust.log_likelihood(chased) > hold.log_likelihood(chased) + 5.0
    assert robust.log_likelihood(chased) == pytest.approx(
        chase.log_likelihood(chased) + 2 * np.log(0.1), abs=0.05)
    # and standing costs at most log(1 / 0.9) an opponent
    assert robust.log_likelihood(stood) >= hold.log_likelihood(stood) + 2 * np.log(0.9) - 1e-9
    assert [m.chaser for m in standard_models(np.zeros((2, 2)), chaser=0.1)] == [0.1] * 5
    with pytest.raises(ValueError, match="0 <= chaser < 1"):
        Hold(chaser=1.0)


def test_fall_back_runs_toward_the_goal_within_reach_and_stops_short_of_it():
    p = play(delta=60)
    mean = FallBack(stop_distance=16.5).predict_mean(p)
    assert np.linalg.norm(mean[0] - p.goal) == pytest.approx(16.5)
    assert mean[1] == pytest.approx(p.opponents[1])  # 16 m from the goal already: holds
    short = play(delta=3)
    moved = np.linalg.norm(FallBack().predict_mean(short) - short.opponents, axis=1)
    assert moved[0] == pytest.approx(short.reach()[0])  # full speed all the way


def test_chase_ends_near_the_ball_when_it_can_and_never_beyond_reach():
    p = play(delta=30)
    mean = ChaseBall().predict_mean(p)
    assert np.all(np.linalg.norm(mean - p.opponents, axis=1) <= p.reach() + 1e-9)
    # the first opponent, 10 m from a ball passing by, catches up with it
    assert np.linalg.norm(mean[0] - p.ball[-1]) < np.linalg.norm(p.opponents[0] - p.ball[-1])


def test_mark_nearest_takes_the_goal_side_of_the_nearest_attacker():
    p = play(delta=40)
    mean = MarkNearest(distance=1.5).predict_mean(p)
    for i, a in enumerate(p.attackers):
        assert np.linalg.norm(mean[i] - a) == pytest.approx(1.5, abs=1e-6)
        assert np.linalg.norm(mean[i] - p.goal) < np.linalg.norm(a - p.goal)


def test_mark_nearest_within_a_zone_holds_beyond_it():
    p = play(delta=40)  # opponents 7.1 m and 4.5 m from their nearest attackers
    zoned = MarkNearest(within=5.0).predict_mean(p)
    assert zoned[0] == pytest.approx(p.opponents[0])  # nobody within 5 m: holds
    assert zoned[1] == pytest.approx(MarkNearest().predict_mean(p)[1])  # marks as before
    assert standard_models(np.zeros((2, 2)), mark_within=5.0)[3].within == 5.0
    with pytest.raises(ValueError, match="within must be > 0 or None"):
        MarkNearest(within=0.0)


def test_return_to_formation_uses_the_roles_and_ball_attraction():
    home = np.array([[0.0, 0.0], [35.0, 2.0], [45.0, 12.0]])
    p = play(delta=40, roles=[1, 2])
    assert ReturnToFormation(home).predict_mean(p) == pytest.approx(home[1:])
    drawn = ReturnToFormation(home, attraction=(0.5, 0.0)).predict_mean(p)
    assert drawn[:, 0] == pytest.approx(home[1:, 0] + 0.5 * (p.ball[-1, 0] - home[1:, 0]))
    with pytest.raises(ValueError, match="role 2 of the set play is not among"):
        ReturnToFormation(home[:2]).predict_mean(p)


def test_pursuit_stops_on_the_target():
    out = pursue(np.zeros((1, 2)), np.full((5, 1, 2), [1.0, 0.0]), np.full((1, 5), 0.6))
    assert out == pytest.approx(np.array([[1.0, 0.0]]))


def test_spread_grows_with_delta():
    short, long = Hold().predict(play(delta=3)), Hold().predict(play(delta=30))
    assert (long.sigma > short.sigma).all()


def test_truncated_density_integrates_to_one_and_is_zero_beyond_reach():
    dist = PositionDistribution(np.array([[1.0, 0.5]]), np.array([1.2]), np.zeros((1, 2)),
                                np.array([2.0]), outlier=0.0, outlier_area=1.0)
    f = lambda y, x: float(np.exp(dist.logpdf([[x, y]]))[0])  # noqa: E731
    mass, _ = integrate.dblquad(f, -2, 2, lambda x: -np.sqrt(max(4 - x * x, 0)),
                                lambda x: np.sqrt(max(4 - x * x, 0)), epsabs=1e-6)
    assert mass == pytest.approx(1.0, abs=1e-4)
    assert dist.logpdf([[2.1, 0.0]])[0] == -np.inf


def test_the_outlier_floor_is_the_same_for_every_model_and_finite():
    p = play().with_observed([[-40.0, -30.0], [-45.0, 30.0]])  # nobody can get there
    lls = [m.log_likelihood(p) for m in standard_models(np.zeros((2, 2)))]
    assert np.isfinite(lls).all()
    assert max(lls) - min(lls) == pytest.approx(0.0, abs=1e-9)


def test_samples_stay_within_reach_and_centre_on_the_prediction():
    p = play(delta=8)
    model = FallBack()
    rng = np.random.default_rng(3)
    dist = model.predict(p)
    draws = np.array([dist.sample(rng) for _ in range(2000)])
    assert (np.linalg.norm(draws - p.opponents, axis=2) <= dist.radius).all()
    assert draws.mean(axis=0) == pytest.approx(model.predict_mean(p), abs=0.15)


@pytest.mark.parametrize(("kw", "needle"), [
    ({"opponents": [[1.0, 2.0, 3.0]]}, "opponents must be an (n, 2) array"),
    ({"ball": [[0.0, 0.0]]}, "at least 2 positions"),
    ({"observed": [[0.0, 0.0]]}, "observed has 1 rows, expected 2"),
    ({"goal": (1.0, 2.0, 3.0)}, "goal must be one (x, y) point"),
    ({"opponents": [[np.nan, 0.0], [1.0, 1.0]]}, "non-finite"),
    ({"roles": [0.5, 1]}, "roles must be 2 non-negative ints"),
])
def test_bad_set_plays_get_one_line_errors(kw, needle):
    with pytest.raises(SetPlayError) as err:
        play(**kw)
    assert needle in str(err.value) and "\n" not in str(err.value)
