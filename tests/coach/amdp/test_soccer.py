"""The soccer AMDP: owner rule, learning from real .rcg files of known structure, CLang advice
that parses and that the coach channel accepts, the advise command, the online coach."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from coach.amdp.soccer import (
    NOBODY,
    OURS,
    THEIRS,
    SoccerAbstraction,
    SoccerLearner,
    game_states,
    learn_from_logs,
    mode_owner,
)
from coach.amdp.soccer_clang import advice_messages, check_messages, pack_messages, rules, schedule
from coach.soccer_amdp import AmdpCoach
from domains.soccer.clang import ChannelLimits, parse
from domains.soccer.rcg_reader import RcgError, read_rcg, read_rcg_tracks
from mpades.agent import AgentSetup, ThinkContext
from tests.coach.amdp.soccer_logs import episode, random_full_game, write_game

A = SoccerAbstraction()  # 6 x 3: columns of 17.5 m, rows of 22.67 m


def S(owner: int, region: str) -> int:
    return A.state(next(g for g in range(A.n_regions) if A.region_name(g) == region), owner)


# ball waypoints (left-team frame) and the player holding the ball there
CENTRE, MID_AHEAD, NEAR_GOAL = (5.0, 0.0), (25.0, 0.0), (45.0, 0.0)  # G31, G41, G51
SCORING = [(CENTRE, 9), (NEAR_GOAL, 10)]           # ours@G31 -pass-> ours@G51 -> we score
LOSING = [(CENTRE, 9), (MID_AHEAD, 9), (MID_AHEAD, 12)]  # dribble to G41, lose it, they score


@pytest.fixture(scope="module")
def known_logs(tmp_path_factory) -> list[Path]:
    d = tmp_path_factory.mktemp("known")
    legs = [leg for _ in range(3) for leg in episode(SCORING, "goal_l")]
    legs += [leg for _ in range(6) for leg in episode(LOSING, "goal_r")]
    return [write_game(d, legs, name="known")]


def test_mode_owner_follows_the_set_play_and_the_fault():
    assert mode_owner("kick_in_l", "l") == OURS
    assert mode_owner("goal_kick_r", "l") == THEIRS
    assert mode_owner("offside_l", "l") == THEIRS  # our offside: their free kick
    assert mode_owner("foul_charge_r", "l") == OURS
    assert mode_owner("play_on", "l") is None
    assert mode_owner("kick_off_l", "r") == THEIRS


def test_owner_rule_control_keep_and_nobody():
    far = np.full((22, 2), 500.0)
    n = 60
    ball = np.tile([[5.0, 0.0]], (n, 1))
    pos = np.tile(far, (n, 1, 1))
    pos[:3, 4] = (5.5, 0.0)  # our 5 controls the ball for 3 cycles
    pos[40:42, 15] = (5.0, 1.0)  # their 5 within the radius at 40-41
    states = A.abstract_sequence(ball, pos, np.array(["play_on"] * n, dtype=object),
                                 np.arange(n), "l")
    owners = [A.owner_of_state(s) for s in states]
    assert owners[:33] == [OURS] * 33  # control, then kept for 30 cycles
    assert owners[33:40] == [NOBODY] * 7
    assert owners[40:] == [THEIRS] * 20
    both = pos.copy()
    both[:, 4], both[:, 15] = (5.3, 0.0), (5.9, 0.0)  # both within reach: the nearer's team
    assert A.owner_of_state(A.abstract_sequence(ball[:1], both[:1], np.array(["play_on"],
                            dtype=object), np.arange(1), "l")[0]) == OURS


def test_known_games_give_the_expected_transitions_and_policy(known_logs):
    model = learn_from_logs(known_logs, team="ours")
    mdp = model.mdp
    counts = mdp.counts.counts
    # what the log shows: the kick-off at the centre spot, then the scripted moves
    assert counts[S(OURS, "G31"), S(OURS, "G51")] == 3
    assert counts[S(OURS, "G31"), S(OURS, "G41")] == 6
    assert counts[S(OURS, "G41"), S(THEIRS, "G41")] == 6
    assert counts[S(THEIRS, "G41"), A.they_scored] == 6
    assert counts[S(OURS, "G51"), A.we_scored] == 3
    assert mdp.counts.total == 24 and mdp.unexplained.sum() == 0
    a = mdp.action_labels.index
    assert mdp.transitions(S(OURS, "G31"), a("pass G51")) == {"ours@G51": 1.0}
    assert mdp.transitions(S(OURS, "G31"), a("dribble G41")) == {"ours@G41": 1.0}
    assert mdp.transitions(S(OURS, "G51"), a("shoot")) == {"we_scored": 1.0}
    assert not mdp.available[a("pass G41"), S(OURS, "G31")]  # G41 is next door: a dribble
    policy = model.solution.policy
    assert mdp.action_labels[policy[S(OURS, "G31")]] == "pass G51"
    assert mdp.action_labels[policy[S(OURS, "G51")]] == "shoot"
    v = model.solution.values
    assert v[S(OURS, "G51")] == pytest.approx(1.0)
    assert v[S(OURS, "G31")] == pytest.approx(0.95)
    assert v[S(THEIRS, "G41")] == pytest.approx(-1.0)
    # the observed play went 1/3 to the goal, 2/3 to the loss; the pass beats it by the rest
    v_b = model.behaviour_values[S(OURS, "G31")]
    assert v_b == pytest.approx(0.95 * (1 / 3 * 1.0 + 2 / 3 * 0.95 * -1.0))
    assert model.gain[S(OURS, "G31")] == pytest.approx(0.95 - v_b)
    best = model.advised()[0]
    assert (best[0], best[1]) == (S(OURS, "G31"), "pass G51")


def test_the_right_team_sees_the_field_turned(known_logs):
    tracks = read_rcg_tracks(known_logs[0])
    left, right = game_states(A, tracks, "ours"), game_states(A, tracks, "them")
    # the right team's win of the ball at (25, 0), G41 for the left, is at x = -25 for it
    won = int(np.flatnonzero(left == S(THEIRS, "G41"))[0])
    assert A.labels[right[won]] == "ours@G11"
    assert A.labels[right[won - 1]] == "theirs@G11"
    assert (right == A.they_scored).sum() == 3 and (right == A.we_scored).sum() == 6
    with pytest.raises(ValueError, match="did not play"):
        game_states(A, tracks, "nobody")


def test_advice_is_clang_the_channel_takes_best_first(known_logs):
    model = learn_from_logs(known_logs, team="ours")
    messages = advice_messages(model)
    parsed = [parse(m) for m in messages]
    kinds = [type(p).__name__ for p in parsed]
    assert kinds[0] == "DefineMsg" and kinds[1] == "RuleMsg"
    assert "definerule a31 direc" in messages[0] and '(pass "G51")' in messages[0]
    assert "a51" not in messages[0]  # the team shot there anyway: no gain, no advice
    every = advice_messages(model, min_gain=-1.0)[0]
    assert every.index("a31") < every.index("a51") and "(shoot)" in every  # best gain first
    sent = check_messages(messages)
    assert len(sent) == len(messages) and sent[0].heard == sent[0].cycle + 50  # play_on delay


def test_the_channel_is_the_bottleneck_best_advice_goes_in_the_first_window(tmp_path):
    model = learn_from_logs([random_full_game(tmp_path, seed=3, cycles=1500)], team="ours")
    rs = rules(model)
    assert len(rs) >= 4
    small = ChannelLimits(max_length=600)
    messages = pack_messages(model.abstraction, rs, small)
    assert all(len(m) <= 600 for m in messages)
    sent = schedule(messages, small)
    defines = [s for s in sent if s.text.startswith("(define")]
    assert len(defines) >= 2
    # one define per 300-cycle window in play_on: the later ones wait for their window
    assert [s.cycle for s in defines[:2]] == [1, 301]
    assert rs[0].rule_id in defines[0].text
    first_gain = min(r.gain for r in rs if r.rule_id in defines[0].text)
    assert first_gain >= max(r.gain for r in rs if r.rule_id in defines[1].text)
    with pytest.raises(ValueError, match="message_too_long"):
        schedule(["(define " + " ".join([rs[0].definerule] * 100) + ")"])


def test_learning_game_by_game_equals_all_at_once(tmp_path, known_logs):
    other = random_full_game(tmp_path, seed=4, cycles=800)
    learner = SoccerLearner()
    for p in (known_logs[0], other):
        learner.add_tracks(read_rcg_tracks(p), "ours")
    together = learn_from_logs([known_logs[0], other], team="ours")
    assert np.array_equal(learner.model().mdp.counts.counts, together.mdp.counts.counts)
    assert learner.games == 2


def test_tracks_equal_the_strict_reader_and_bad_logs_name_the_line(tmp_path, known_logs):
    path = random_full_game(tmp_path, seed=5, cycles=300)
    tracks, log = read_rcg_tracks(path), read_rcg(path)
    arrays = log.arrays()
    assert np.array_equal(tracks.pos, arrays["pos"]) and np.array_equal(tracks.time, arrays["time"])
    assert np.array_equal(tracks.ball, arrays["ball"][:, :2])
    assert list(tracks.play_mode) == list(arrays["play_mode"])
    assert tracks.teams == ("ours", "them")
    # the header's server parameters: the advise command takes the channel's limits from them
    assert tracks.server_params == log.server_params and "clang_win_size" in log.server_params
    text = path.read_text()
    cut = tmp_path / "cut.rcg"
    cut.write_text(text[: len(text) // 2])
    with pytest.raises(RcgError, match=r"cut.rcg:\d+: "):
        read_rcg_tracks(cut)
    lines = text.split("\n")
    lines[40] = lines[40].replace("((l 3)", "((l 3) x", 1)
    bad = tmp_path / "bad.rcg"
    bad.write_text("\n".join(lines))
    with pytest.raises(RcgError, match=r"bad.rcg:41: malformed show line"):
        read_rcg_tracks(bad)
    with pytest.raises(RcgError, match="cannot read"):
        read_rcg_tracks(tmp_path / "missing.rcg")


def _mpades(*args: str) -> subprocess.CompletedProcess:
    """The installed ``mpades`` command, as a user runs it."""
    return subprocess.run([str(Path(sys.executable).with_name("mpades")), *args],
                          capture_output=True, text=True, timeout=600)


def test_advise_command_prints_checked_messages_and_one_line_errors(tmp_path, known_logs):
    r = _mpades("soccer", "advise", str(known_logs[0]), "--team", "ours")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert lines and all(parse(line) for line in lines)
    check_messages(lines)
    out = tmp_path / "advice.clang"
    png = tmp_path / "advice.png"
    r = _mpades("soccer", "advise", str(known_logs[0]), "--team", "ours", "--out", str(out),
                "--png", str(png))
    assert r.returncode == 0 and out.read_text().splitlines() == lines
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20_000
    r = _mpades("soccer", "advise", str(tmp_path / "none.rcg"))
    assert r.returncode != 0 and "none.rcg: cannot read" in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1
    corrupt = tmp_path / "corrupt.rcg"
    corrupt.write_text("ULG6\n(show 1 ((b) 0 0 0 0) ((l 1) 0 0x1 1 2\n")
    r = _mpades("soccer", "advise", str(corrupt))
    assert r.returncode != 0 and "corrupt.rcg:2: " in r.stderr
    r = _mpades("soccer", "advise", str(known_logs[0]), "--team", "nobody")
    assert r.returncode != 0 and "did not play" in r.stderr


def test_real_game_advice_parses_and_the_channel_accepts_it(real_game):
    model = learn_from_logs([real_game], team="chasers")
    assert model.mdp.counts.total > 10
    messages = advice_messages(model, min_gain=-np.inf)
    assert messages
    sent = check_messages(messages)
    assert len(sent) == len(messages)
    assert all(len(m) <= 8154 for m in messages)


def test_online_coach_in_a_real_match(real_match):
    summary, out = real_match
    coach = summary["agent_metrics"]["l-coach"]
    assert not summary["lost"]
    assert coach["observed"] > 500 and coach["relearned"] >= 2
    assert coach["accepted"] >= 2 and coach["refused"] == 0
    said = [line for p in out.glob("*.rcl") for line in p.read_text().splitlines()
            if "_Coach: (say " in line]
    assert said and all(parse(line.split("_Coach: ", 1)[1]) for line in said)


def test_online_coach_advises_from_stored_logs_before_kick_off(known_logs):
    coach = AmdpCoach(team="ours", logs=[str(known_logs[0])])
    coach.setup(AgentSetup("l-coach", "coach", {}, np.random.default_rng(0), 0.01))

    def think(sensation: list) -> list:
        ctx = ThinkContext("l-coach", np.random.default_rng(0), None)
        coach.think(ctx, sensation)
        return list(ctx.actions)

    first = think(["(init l ok)"])
    assert first[0] == "(eye on)"
    assert first[1].startswith("(say (define ") and '(pass "G51")' in first[1]
    assert think([]) == []  # no second message before the first is answered
    second = think(["(ok say)"])
    assert second == ["(say (rule (on a31)))"]
    assert think(["(ok say)"]) == [] and coach.stats["accepted"] == 2


@pytest.fixture(scope="module")
def real_match(tmp_path_factory, known_logs):
    """A short real game (half_time=20) of chasers, coached by amdp learning as it watches."""
    out = tmp_path_factory.mktemp("match")
    r = _mpades("soccer", "match", "--left", "chasers", "--right", "statues", "--coach",
                "amdp", "--seed", "3", "--out", str(out), "--set", "half_time=20", "--json")
    assert r.returncode == 0, r.stderr
    return json.loads((out / "summary.json").read_text()), out


@pytest.fixture(scope="module")
def real_game(real_match):
    return next(real_match[1].glob("*.rcg"))
