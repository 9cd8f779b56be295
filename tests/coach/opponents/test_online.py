"""Recognition in a real game: the trainer drill sets up set plays for ``base``, the online
coach (:class:`coach.opponents.online.RecognisingCoach`) watches the opponents defend them.

One seeded game of ``dribblers`` (left; they fall back toward their goal at the other side's
set plays) against ``base`` with five drill set plays, its log kept: what the drill set up is
in the log, the coach observes exactly the set plays the log shows, and recognises
``fall_back``.  The study ``opponent_models`` measures this over 30 seeds per team.
"""

from __future__ import annotations

import numpy as np
import pytest

from coach.opponents.profile import PROFILED_SET_PLAYS
from coach.opponents.setplay import set_plays_from_log
from domains.soccer.rcg_reader import read_rcg
from domains.soccer.set_play_drill import SetPlayDrill, set_play_spot

COUNT, FIRST, PERIOD = 5, 130, 50


@pytest.fixture(scope="module")
def game(tmp_path_factory):
    from domains.soccer.cli import match_config
    from mpades.config import parse_config
    from mpades.runner import run

    out = tmp_path_factory.mktemp("drill")
    cfg = match_config("dribblers", "base", seed=3,
                       world={"half_time": 300, "extra_half_time": 0, "log_dir": str(out)})
    cfg["agents"] += [
        {"name": "r-coach", "type": "coach.opponents.online:RecognisingCoach", "role": "coach",
         "params": {"team": "base", "truth": "fall_back", "max_plays": 4,
                    "report_at": [1, 3]}},
        {"name": "drill", "type": "domains.soccer.set_play_drill:SetPlayDrill",
         "role": "trainer", "params": {"count": COUNT, "first": FIRST, "period": PERIOD}}]
    cfg["end_time"] = (FIRST + COUNT * PERIOD + 10) * 10
    summary = run(parse_config(cfg), None)
    return summary["agent_metrics"], read_rcg(next(out.glob("*.rcg")))


def test_the_drill_sets_up_its_set_plays_where_it_says(game):
    metrics, log = game
    setups = metrics["drill"]["setups"]
    assert [s["step"] for s in setups] == [FIRST + k * PERIOD for k in range(COUNT)]
    a = log.arrays()
    modes, ball = a["play_mode"], a["ball"][:, :2]
    starts = [k for k in range(1, len(modes)) if modes[k] != modes[k - 1]
              and str(modes[k]).endswith("_r") and str(modes[k])[:-2] in PROFILED_SET_PLAYS]
    seen = [(str(modes[k])[:-2], *np.round(ball[k], 2)) for k in starts]
    for s in setups:  # each set-up shows in the log: its mode, the ball on its spot
        assert any(kind == s["kind"] and abs(x - s["x"]) < 0.01 and abs(y - s["y"]) < 0.01
                   for kind, x, y in seen), (s, seen)
    assert metrics["drill"]["takers_placed"] >= COUNT - 1


def test_the_coach_observes_the_set_plays_the_log_shows_and_recognises_fall_back(game):
    metrics, log = game
    coach = metrics["r-coach"]
    logged = set_plays_from_log(log, "l", 10, PROFILED_SET_PLAYS)[:4]
    assert coach["set_play_times"] == [p.meta["time"] for p in logged]
    assert coach["set_plays"] >= 3
    assert coach["recognised"][-1] == "fall_back" and coach["correct_at_3"] == 1
    assert coach["posterior"]["fall_back"] > 0.99
    # the models without momentum and chaser, reported beside, name it too
    assert coach["correct_still_at_3"] == 1 and len(coach["correct_still"]) == 4
    # and so do the models without the defenders' views
    assert coach["correct_blind_at_3"] == 1 and len(coach["correct_blind"]) == 4


def test_set_play_spots_stay_in_their_areas():
    rng = np.random.default_rng(0)
    for _ in range(200):
        x, y = set_play_spot("free_kick", "r", rng)
        assert -35 <= x <= -15 and abs(y) <= 25
        x, y = set_play_spot("kick_in", "l", rng)
        assert 5 <= x <= 45 and abs(y) == 34
        assert set_play_spot("corner_kick", "r", rng) in ((-51.5, 33.0), (-51.5, -33.0))
    with pytest.raises(ValueError, match="unknown set play 'penalty'"):
        set_play_spot("penalty", "r", rng)
    drill = SetPlayDrill(side="l", taker=7)
    assert drill.set_up("kick_in", 10.0, 34.0) == [
        "(move (ball) 10.00 34.00 0 0 0)", "(change_mode kick_in_l)", "(recover)"]
    assert drill.place_taker(10.0, 34.0) == "(move (player l 7) 9.30 34.00 0 0 0)"
