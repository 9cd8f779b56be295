"""Set plays read from a real game log, and the models recognised on them."""

from dataclasses import replace

import numpy as np
import pytest

from coach.opponents.models import ChaseBall, FallBack, Hold, MarkNearest
from coach.opponents.reach import PlayerDynamics
from coach.opponents.recognition import fit_pace, recognise
from coach.opponents.setplay import GOAL_X, set_plays_from_log


def test_set_plays_start_when_play_resumes_and_are_observed_delta_later(chasers_vs_statues):
    log = chasers_vs_statues
    plays = set_plays_from_log(log, "l", 10)
    assert [p.meta["mode"] for p in plays] == ["kick_in_r", "kick_off_r"]
    a = log.arrays()
    for p in plays:
        k = int(np.flatnonzero(a["time"] == p.meta["time"])[-1])
        assert a["play_mode"][k] == p.meta["mode"] and a["play_mode"][k + 1] == "play_on"
        assert p.opponents == pytest.approx(a["pos"][k, :11])
        assert p.observed == pytest.approx(a["pos"][k + 10, :11])
        assert p.attackers == pytest.approx(a["pos"][k, 11:])
        assert p.velocity == pytest.approx(a["vel"][k, :11])  # the momentum at the kick
        assert p.ball.shape == (11, 2) and p.goal.tolist() == [-GOAL_X, 0.0]
        types = {t.id: t for t in log.player_types}
        assert p.dynamics[3] == PlayerDynamics.from_params(None, types[int(a["type_id"][k, 3])])
    right = set_plays_from_log(log, "r", 10)
    assert [p.meta["mode"] for p in right] == ["kick_off_l"]
    assert right[0].goal.tolist() == [GOAL_X, 0.0]
    assert set_plays_from_log(log, "r", 10_000) == []  # never observed: the game ends first
    with pytest.raises(ValueError, match="defending side must be 'l' or 'r'"):
        set_plays_from_log(log, "x", 10)


def test_statues_hold_in_the_chasers_kick_off(chasers_vs_statues):
    plays = set_plays_from_log(chasers_vs_statues, "r", 10)
    models = [Hold(), ChaseBall(), FallBack(), MarkNearest()]
    # the statues face away from the attackers (their logged views): mark_nearest knows of
    # nobody to mark and stands too, tied with hold, the library's first
    assert not plays[0].seen.any()
    post = recognise(models, plays)
    assert post.recognised == "hold" and post.tied == ("hold", "mark_nearest")
    # with every attacker known, marking moves them: hold alone
    post = recognise(models, [replace(p, seen=None) for p in plays])
    assert post.recognised == "hold" and post.decided
    assert post.posterior["hold"] > 0.999


def test_chasers_chase_once_their_pace_is_fitted(chasers_vs_statues):
    """Chasers turn before they run, so at full pace no model fits them; fitted, chasing does."""
    plays = set_plays_from_log(chasers_vs_statues, "l", 10)
    chase = fit_pace(ChaseBall(), plays)
    fall = fit_pace(FallBack(), plays)
    assert chase.pace < 1.0
    assert recognise([Hold(), ChaseBall(), FallBack()], plays).recognised == "hold"
    post = recognise([Hold(), chase, fall], plays)
    assert post.recognised == "chase_ball" and post.posterior["chase_ball"] > 0.99
