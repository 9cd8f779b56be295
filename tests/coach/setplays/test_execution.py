"""A three-agent pass play executed in the real soccer world by plan-executing advised players.

The trainer sets up a free kick (seeded, one set play, only the opponents' goalie on the
pitch); the coach plans it against the hold model, says it in freeform chunks, and the
kicker (9) and receivers (10, 11) each execute their part from their own world model:
the set-play kick learned from the referee's play_on, every other point from its owner's
``say``.  With a receiver held back 30 cycles, its run's window closes: it calls the plan
off and the others stop on hearing it.
"""

from __future__ import annotations

import math

import pytest

from coach.mastn.execute import MESSAGE
from coach.setplays.episode import episode_config
from coach.setplays.plan import POINTS, Timing, pass_play
from mpades.config import parse_config
from mpades.runner import run

LATENCY = 3  # the players' plan_latency (default)


def _episode(**kw) -> dict:
    summary = run(parse_config(episode_config(plays=1, defenders=0, seed=0, **kw)))
    return summary["agent_metrics"]


@pytest.fixture(scope="module")
def clean() -> dict:
    return _episode()


@pytest.fixture(scope="module")
def held() -> dict:
    return _episode(hold_back={11: 30})


def _plans(metrics: dict) -> dict[int, dict]:
    return {u: metrics[f"l{u}"]["plans"][0] for u in (9, 10, 11)}


def test_the_pass_play_runs_to_the_end_inside_its_windows(clean):
    plans = _plans(clean)
    assert {p["status"] for p in plans.values()} == {"done"}
    times = {name: t for p in plans.values() for name, t in p["executed"].items()}
    times["start"] = plans[9]["start"]
    assert sorted(times) == sorted(name for name, _, _ in POINTS)
    # every constraint of the plan the coach sent holds between the times the owners ran them
    info = clean["coach"]["setplays"][0]
    assert info["kind"] == "mastn" and info["chunks"] >= 2
    names = [n for n, _, _ in POINTS]
    order = [names.index(n) for n in sorted(times, key=times.get)]
    assert order[0] == 0 and names[order[-1]] == "shoot"
    # the kicker, the receiver and the shooter are three different players
    owners = {name: u for u, p in plans.items() for name in p["executed"]}
    assert len({owners["kick1"], owners["recvA"], owners["shoot"]}) == 3


def test_teammates_learn_each_point_at_its_time_within_the_latency(clean):
    plans = _plans(clean)
    executed = {name: t for p in plans.values() for name, t in p["executed"].items()}
    for u, p in plans.items():
        for name, (t, learned_at) in p["learned"].items():
            if name == "start":
                continue
            assert t == executed[name], (u, name)
            assert 0 < learned_at - t <= LATENCY, (u, name, t, learned_at)
    # the set-play kick is learned by observation (play_on), the rest by the owners' notices
    assert all("kick1" in plans[u]["learned"] for u in (10, 11))


def test_under_a_tight_channel_notices_still_reach_every_teammate():
    """Players that hear a teammate only every other cycle (hear_max 2, hear_decay 2, as
    study S4's tight channel): each message's repeat follows it at once, so every
    teammate learns every point the others ran, within the 6 cycles the executors then
    allow.  With two notices' repeats interleaved (recvA, kick2, recvA, kick2) the others
    heard recvA twice and never kick2, and called the plan off for want of its news (the
    plans of the first S4 run never ran to the end under this channel)."""
    cfg = episode_config(plays=1, defenders=0, seed=0, world={"hear_max": 2, "hear_decay": 2})
    for agent in cfg["agents"]:  # the executors, and the coach's plans, allow 6 cycles of news
        if agent["name"] in ("l9", "l10", "l11"):
            agent["params"]["plan_latency"] = 6
        elif agent["name"] == "coach":
            agent["params"]["latency"] = 6
    plans = _plans(run(parse_config(cfg))["agent_metrics"])
    assert all("no news" not in p.get("abort", {}).get("reason", "") for p in plans.values())
    executed = {name: t for p in plans.values() for name, t in p["executed"].items()}
    for u, p in plans.items():
        assert set(p["learned"]) | set(p["executed"]) >= set(executed), (u, p)
        for name, (t, learned_at) in p["learned"].items():
            if name != "start":
                assert t == executed[name] and 0 < learned_at - t <= 6, (u, name, t, learned_at)


def test_the_ball_went_kicker_receiver_shooter(clean):
    play = clean["trainer"]["plays"][0]
    ours = [u for _, side, u in play["touches"] if side == "l"]
    plans = _plans(clean)
    owners = {name: u for u, p in plans.items() for name in p["executed"]}
    first = [owners["kick1"], owners["recvA"], owners["recvB"]]
    assert ours[:3] == first
    assert clean["trainer"]["reached"] == [1]


def test_a_receiver_held_back_calls_the_plan_off_for_everyone(held):
    plans = _plans(held)
    assert {p["status"] for p in plans.values()} == {"aborted"}
    caller = [u for u, p in plans.items() if p["abort"]["by"] != "heard"]
    assert caller == [11], {u: p["abort"] for u, p in plans.items()}
    assert plans[11]["abort"]["point"] in ("goA", "goB", "recvA", "recvB")
    called = plans[11]["abort"]["at"]
    for u in (9, 10):
        # the others heard it (one say, heard the next cycle; repeated once) ...
        assert 0 < plans[u]["abort"]["at"] - called <= LATENCY, plans[u]["abort"]
        # ... and nothing of the plan ran after each one knew
        assert all(t < plans[u]["abort"]["at"] for t in plans[u]["executed"].values())
    assert all(t < called for t in plans[11]["executed"].values())


def test_after_the_abort_the_players_play_their_base_behaviour(held):
    # the plan said nothing more, and the held-back receiver ran no point of it
    plans = _plans(held)
    assert not any(n.startswith("go") for n in plans[11]["executed"])
    # the base team takes over: our players touch the ball again after the call-off
    called = plans[11]["abort"]["at"]
    touches = held["trainer"]["plays"][0]["touches"]
    assert any(side == "l" and step > called for step, side, _ in touches), touches


def test_abort_and_notice_messages_fit_a_player_say():
    plan = pass_play(["p9", "p10", "p11"], Timing(pass1=30, pass2=30, run_a=20, run_b=20,
                                                   horizon=99))
    from coach.mastn.execute import abort_message, notice

    for p in range(plan.n):
        for text in (notice(plan, p, 99), abort_message(plan, p)):
            assert len(text) <= 10 and MESSAGE.fullmatch(text)
    assert math.isfinite(plan.distance[0, 7])
