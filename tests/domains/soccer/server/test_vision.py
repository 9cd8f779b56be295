"""Vision: see messages against the formulas of spec §3 "Vision" and the real server's lines."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.soccer.params import ServerParams
from domains.soccer.protocol.parse import parse
from domains.soccer.protocol.render import render
from domains.soccer.server.state import (
    BALL,
    C_CHANGE_FOCUS,
    C_CHANGE_VIEW,
    LEFT,
    RIGHT,
    VIEW_NARROW,
    VIEW_WIDE,
    GameState,
    player_index,
)
from domains.soccer.server.vision import Vision
from tests.domains.soccer.sensor_messages import SEE, SEE_GLOBAL

ME = player_index(LEFT, 11)


def make_state(**players: tuple[float, float]) -> GameState:
    """A state with the named players enabled (``l11=(x, y)``, ``r5=(x, y)``), all facing 0."""
    s = GameState()
    s.team_names = ["HELIOS_L", "HELIOS_R"]
    for key, pos in players.items():
        side = LEFT if key[0] == "l" else RIGHT
        i = player_index(side, int(key[1:]))
        s.enabled[i] = True
        s.pos[i] = pos
    return s


def state_from_see_global(line: str) -> GameState:
    """Every player and the ball where a real ``see_global`` line puts them."""
    s = make_state()
    for o in parse(line)["objects"]:
        if o["name"] == "b":
            s.pos[BALL], s.vel[BALL] = (o["x"], o["y"]), (o["vx"], o["vy"])
        elif o["name"] == "p":
            i = player_index(LEFT if o["team"] == "HELIOS_L" else RIGHT, o["unum"])
            s.enabled[i], s.goalie[i] = True, o["goalie"]
            s.pos[i], s.vel[i] = (o["x"], o["y"]), (o["vx"], o["vy"])
            s.body_committed[i] = math.radians(o["body"])
            s.neck_committed[i] = math.radians(o["neck"])
    return s


def see_of(state: GameState, i: int = ME, seed: int = 0, params: ServerParams | None = None):
    return Vision(params or ServerParams(), state, np.random.default_rng(seed)).observe([i])[0]


def by_name(see: dict) -> dict:
    return {o["name"]: o for o in see["objects"] if o["name"] != "p"}


# ---- the real server's lines ----------------------------------------------------------------


def test_flags_ball_and_line_match_the_servers_see_0_exactly():
    # HELIOS_L 11 at (-20, -20) facing 0 with the ball on the centre spot; nobody else around yet.
    literal = parse(SEE[0])["objects"]
    for seed in range(5):
        ours = see_of(make_state(l11=(-20.0, -20.0)), seed=seed)["objects"]
        assert [(o["name"], o["dist"], o["dir"]) for o in ours] == [
            (o["name"], o["dist"], o["dir"]) for o in literal]
        for a, b in zip(ours, literal, strict=True):  # change info, when both show it, is equal
            if a["dist_chg"] is not None and b["dist_chg"] is not None:
                assert (a["dist_chg"], a["dir_chg"]) == (b["dist_chg"], b["dir_chg"])


def test_players_of_see_23_are_recreated_from_the_coachs_see_global_23():
    # The online coach's see_global of the same cycle gives everybody's position, velocity,
    # body and neck; from them the player's see must come out as the server sent it.
    state = state_from_see_global(SEE_GLOBAL[1])
    literal = parse(SEE[1])["objects"]
    ours = see_of(state)["objects"]
    assert len(ours) == len(literal) == 45
    for a, b in zip(ours, literal, strict=True):
        assert (a["name"], a.get("team"), a["dist"], a["dir"]) == (
            b["name"], b.get("team"), b["dist"], b["dir"])
        if a["dist_chg"] is not None and b["dist_chg"] is not None:
            assert (a["dist_chg"], a["dir_chg"]) == (b["dist_chg"], b["dir_chg"])
        if a.get("body") is not None and b.get("body") is not None:
            assert (a["unum"], a["body"], a["head"]) == (b["unum"], b["body"], b["head"])
        if a["name"] == "p" and a["dist"] < 20:  # P(no unum) = (obs - 20) / 20 < 0: always known
            assert a["unum"] == b["unum"] is not None
        if a["name"] == "p" and a["dist"] >= 40:
            assert a["unum"] is None and b["unum"] is None


# ---- quantisation and directions, by hand ------------------------------------------------------


@pytest.mark.parametrize(
    ("x", "expected"),
    [
        # ball/players: exp(Quantize(log d, 0.1)) then Quantize(., 0.1)
        (14.0, 13.5),  # log 14 = 2.639 -> 2.6 -> exp 13.464 -> 13.5
        (10.0, 10.0),  # log 10 = 2.303 -> 2.3 -> 9.974 -> 10
        (31.0, 30.0),  # log 31 = 3.434 -> 3.4 -> 29.964 -> 30
        (0.5, 0.5),    # log 0.5 = -0.693 -> -0.7 -> 0.4966 -> 0.5
    ],
)
def test_ball_distance_is_quantised_in_log_steps_of_0_1(x, expected):
    s = make_state(l11=(0.0, 0.0))
    s.pos[BALL] = (x, 0.0)
    assert by_name(see_of(s))["b"]["dist"] == expected


def test_flag_distance_uses_the_finer_landmark_step():
    # f c from (-20, -20): d = 28.284; log = 3.3423 -> 3.34 (step 0.01) -> exp 28.219 -> 28.2
    # with the ball's step 0.1 it would be exp(3.3) = 27.1 (the ball at the same spot shows 27.1)
    see = by_name(see_of(make_state(l11=(-20.0, -20.0))))
    assert see["f c"]["dist"] == 28.2
    assert see["b"]["dist"] == 27.1


def test_direction_is_relative_to_body_plus_neck_and_rounded():
    s = make_state(l11=(0.0, 0.0))
    s.body_committed[ME] = math.radians(30.0)
    s.neck_committed[ME] = math.radians(10.0)
    s.pos[BALL] = (10.0, 10.0)  # absolute 45 deg: 45 - 30 - 10 = 5
    assert by_name(see_of(s))["b"]["dir"] == 5
    s.pos[BALL] = (10.0, 10.0 * math.tan(math.radians(44.6)))  # 44.6 - 40 = 4.6 -> 5
    assert by_name(see_of(s))["b"]["dir"] == 5
    s.pos[BALL] = (10.0, 10.0 * math.tan(math.radians(44.4)))  # 4.4 -> 4
    assert by_name(see_of(s))["b"]["dir"] == 4
    s.pos[BALL] = (10.0, -3.0)  # y grows downward: a ball "above" has negative direction
    assert by_name(see_of(s))["b"]["dir"] == round(math.degrees(math.atan2(-3.0, 10.0)) - 40.0)


def test_change_info_of_a_moving_ball():
    s = make_state(l11=(0.0, 0.0))
    s.pos[BALL] = (10.0, 0.0)
    s.vel[BALL] = (0.5, 0.3)
    ball = by_name(see_of(s))["b"]
    # radial 0.5 / d 10 = 0.05 -> Quantize(., 0.02) = rint(2.5) * 0.02 = 0.04 (half to even);
    # dist_chg = obs 10.0 * 0.04 = 0.4.  dir_chg = deg(0.3 / 10) = 1.7189 -> 1.7
    assert (ball["dist_chg"], ball["dir_chg"]) == (0.4, 1.7)
    s.vel[ME] = (0.5, 0.3)  # moving alongside: no relative motion
    ball = by_name(see_of(s))["b"]
    assert (ball["dist_chg"], ball["dir_chg"]) == (0.0, 0.0)


def test_focus_point_moves_the_quantisation():
    s = make_state(l11=(0.0, 0.0))
    s.pos[BALL] = (14.0, 0.0)
    s.focus_dist[ME] = 10.0  # focus point (10, 0): f = 4
    # q(d) = exp(2.6) = 13.4637, q(f) = exp(Quantize(log 4 = 1.386, 0.1) = 1.4) = 4.0552
    # obs = 14 - ((4 - 4.0552) + (14 - 13.4637)) / 2 = 13.7594 -> 13.8 (13.5 without focus)
    assert by_name(see_of(s))["b"]["dist"] == 13.8


# ---- visibility, behind objects, identity loss -------------------------------------------------


def test_objects_behind_within_visible_distance_get_capital_names():
    s = make_state(l11=(-52.5 + 2.0, 0.0), r5=(-52.5 + 3.5, 0.0))  # facing 0, near the left goal
    s.body_committed[ME] = math.pi  # face the goal: the player r5 is 1.5 m behind
    s.pos[BALL] = (-52.5 + 4.5, 0.0)  # 2.5 m behind
    names = [o["name"] for o in see_of(s)["objects"]]
    assert "B" in names and "P" in names and "b" not in names
    s.body_committed[ME] = 0.0  # turn round: goal and flags 2 m behind
    objects = see_of(s)["objects"]
    behind = [o for o in objects if o["name"] in ("F", "G")]
    assert [o["name"] for o in behind] == ["G"]  # g l at 2 m; its flags are 7 m away
    assert behind[0]["dist"] == 2.0 and behind[0]["dir"] == 180
    assert "p" in [o["name"] for o in objects] and "b" in [o["name"] for o in objects]


def test_behind_objects_farther_than_visible_distance_are_not_seen():
    s = make_state(l11=(0.0, 0.0), r5=(-3.2, 0.0))
    s.pos[BALL] = (-3.1, 0.0)
    names = [o["name"] for o in see_of(s)["objects"]]
    assert "P" not in names and "B" not in names and "p" not in names and "b" not in names


def test_identity_is_lost_with_distance():
    s = make_state(l11=(0.0, 0.0), r5=(15.0, 0.0))
    for seed in range(20):  # obs < 20: unum, body and head always known
        p = [o for o in see_of(s, seed=seed)["objects"] if o["name"] == "p"][0]
        assert (p["team"], p["unum"], p["body"], p["head"]) == ("HELIOS_R", 5, 0, 0)
    s.pos[player_index(RIGHT, 5)] = (45.0, 0.0)
    for seed in range(20):  # obs >= 40: only the team
        p = [o for o in see_of(s, seed=seed)["objects"] if o["name"] == "p"][0]
        assert (p["team"], p["unum"], p["body"], p["dist_chg"]) == ("HELIOS_R", None, None, None)
    # at 30 m (obs 30.0) the unum is lost with probability (30 - 20) / (40 - 20) = 0.5
    s.pos[player_index(RIGHT, 5)] = (30.0, 0.0)
    vision = Vision(ServerParams(), s, np.random.default_rng(7))
    known = sum(vision.observe([ME])[0]["objects"][-2]["unum"] is not None for _ in range(2000))
    assert abs(known / 2000 - 0.5) < 0.04  # 3.6 binomial standard deviations


def test_flag_change_info_depends_on_distance():
    s = make_state(l11=(-45.0, -34.0))  # f l t at 7.5 m, f r t at 97.5 m
    for seed in range(10):
        see = by_name(see_of(s, seed=seed))
        assert see["f t l 40"]["dist_chg"] is not None  # 5 m: always
        assert see["f r t"]["dist_chg"] is None  # 97 m: never


def test_opponents_team_name_uses_fixed_teamname():
    s = make_state(l11=(0.0, 0.0), r5=(5.0, 0.0), l7=(6.0, 1.0))
    see = see_of(s, params=ServerParams(fixed_teamname_r="OPP", fixed_teamname_l="US"))
    teams = {o["unum"]: o["team"] for o in see["objects"] if o["name"] == "p"}
    assert teams == {7: "HELIOS_L", 5: "OPP"}


def test_goalie_flag_in_the_name():
    s = make_state(l11=(0.0, 0.0), r1=(5.0, 0.0))
    s.goalie[player_index(RIGHT, 1)] = True
    text = render(see_of(s))
    assert '((p "HELIOS_R" 1 goalie) 5 0 0 0 0 0)' in text


# ---- view modes and the synch schedule ------------------------------------------------------------


def test_view_widths_change_the_visible_angle():
    s = make_state(l11=(0.0, 0.0))
    s.pos[BALL] = (10 * math.cos(math.radians(50)), 10 * math.sin(math.radians(50)))  # at 50 deg
    s.view_width[ME] = VIEW_NARROW  # 60 deg: |50| >= 30
    assert "b" not in by_name(see_of(s))
    s.view_width[ME] = 1  # normal 120 deg
    assert by_name(see_of(s))["b"]["dir"] == 50
    s.pos[BALL] = (10 * math.cos(math.radians(80)), 10 * math.sin(math.radians(80)))
    assert "b" not in by_name(see_of(s))
    s.view_width[ME] = VIEW_WIDE  # 180 deg
    assert by_name(see_of(s))["b"]["dir"] == 80


def test_synch_schedule_narrow_every_cycle_normal_every_2_wide_every_3():
    s = make_state(l1=(0.0, 0.0), l2=(1.0, 0.0), l3=(2.0, 0.0))
    vision = Vision(ServerParams(), s, np.random.default_rng(0))
    s.view_width[0], s.view_width[1], s.view_width[2] = VIEW_NARROW, 1, VIEW_WIDE
    got = [[see is not None for see in vision.see_all()[:3]] for _ in range(6)]
    assert [row[0] for row in got] == [True] * 6
    assert [row[1] for row in got] == [False, True, False, True, False, True]
    assert [row[2] for row in got] == [False, False, True, False, False, True]


def test_see_returns_the_cycles_batch_once_per_step():
    s = make_state(l1=(0.0, 0.0), l2=(1.0, 0.0))
    vision = Vision(ServerParams(), s, np.random.default_rng(0))
    due = []
    for t in range(4):
        s.time = t
        first = vision.see(0)
        assert vision.see(0) is first  # the same cycle: the same message, no second advance
        due.append(first is not None)
    assert due == [False, True, False, True]


def test_change_view_refuses_low_quality_and_bounds_focus():
    s = make_state(l11=(0.0, 0.0))
    vision = Vision(ServerParams(), s, np.random.default_rng(0))
    assert not vision.change_view(ME, "narrow", "low")
    assert s.view_width[ME] == 1 and s.counts[ME, C_CHANGE_VIEW] == 0
    vision.change_focus(ME, 50.0, 55.0)  # bounded to 40 m and +-60 deg (normal view)
    assert s.focus_dist[ME] == 40.0 and math.degrees(s.focus_dir[ME]) == pytest.approx(55.0)
    assert s.counts[ME, C_CHANGE_FOCUS] == 1
    assert vision.change_view(ME, "narrow")  # one-argument form bounds the focus to +-30 deg
    assert s.view_width[ME] == VIEW_NARROW
    assert math.degrees(s.focus_dir[ME]) == pytest.approx(30.0)


# ---- lines ------------------------------------------------------------------------------------------


def test_one_line_inside_the_pitch_two_outside():
    s = make_state(l11=(-20.0, -20.0))
    lines = [o for o in see_of(s)["objects"] if o["name"].startswith("l ")]
    assert lines == [{"name": "l r", "dist": 72.2, "dir": 90, "dist_chg": None, "dir_chg": None}]
    s.pos[ME] = (60.0, 0.0)  # beyond the right goal line, looking back (west)
    s.body_committed[ME] = math.pi
    lines = [(o["name"], o["dist"], o["dir"]) for o in see_of(s)["objects"] if o["name"].startswith("l ")]
    # l l 112.5 m (exp(4.72) = 112.17), l r 7.5 m (exp(2.01) = 7.463), both straight on: dir 90
    assert lines == [("l l", 112.2, 90), ("l r", 7.5, 90)]


# ---- players' body, head, arm and actions --------------------------------------------------------------


def test_body_head_tackle_kick_and_point_direction():
    s = make_state(l11=(0.0, 0.0), r5=(5.0, 0.0), r6=(6.0, 2.0))
    r5, r6 = player_index(RIGHT, 5), player_index(RIGHT, 6)
    s.body_committed[ME] = math.radians(10.0)
    s.body_committed[r5] = math.radians(100.0)
    s.neck_committed[r5] = math.radians(-30.0)
    s.tackle_cycles[r5] = 3
    s.kick_cycles[r6] = 0  # kicked in the last step
    see = see_of(s)
    p5, p6 = [o for o in see["objects"] if o["name"] == "p"]
    assert (p5["body"], p5["head"], p5["action"]) == (90, 60, "t")
    assert p6["action"] == "k" and p6["point"] is None
    # r6 points at a spot straight ahead of it at 5 m... seen from 6.3 m the noise sigma is
    # (6.3 / 125.1)^4 (pi - 1.25 deg) + 1.25 deg, about 1.25 deg
    s.arm_target[r6] = (11.0, 2.0)
    s.arm_timer[r6] = 0
    points = [[o for o in see_of(s, seed=k)["objects"] if o["name"] == "p"][1]["point"] for k in range(50)]
    # the arm points along x (absolute 0 deg); relative to my face (10 deg): -10 deg
    assert all(-16 <= p <= -4 for p in points) and abs(np.mean(points) + 10) < 1.0


def test_gaussian_see_distances_are_normal_around_the_true_distance():
    s = make_state(l11=(0.0, 0.0))
    s.pos[BALL] = (20.0, 0.0)
    vision = Vision(ServerParams(), s, np.random.default_rng(11))
    vision.gaussian_see(ME)
    dists = np.array([by_name(vision.observe([ME])[0])["b"]["dist"] for _ in range(2000)])
    # sd = d * dist_noise_rate + f * focus_dist_noise_rate = 20 * 0.0125 + 20 * 0.0125 = 0.5
    assert abs(dists.mean() - 20.0) < 0.05  # 4.5 standard errors (0.5 / sqrt(2000) = 0.011)
    assert abs(dists.std() - 0.5) < 0.04
    assert len(set(dists.tolist())) > 1000  # not rounded to 0.1
    flag = by_name(vision.observe([ME])[0])["f c"]  # standing on it: 0 m, shown as max(0, N(0, 0))
    assert flag["dist"] == 0.0


# ---- speed ------------------------------------------------------------------------------------------------


def test_all_22_in_one_batch_equal_one_at_a_time():
    rng = np.random.default_rng(3)
    s = make_state(**{f"{side}{u}": (0.0, 0.0) for side in "lr" for u in range(1, 12)})
    s.pos[:23] = rng.uniform(-50, 50, (23, 2))
    s.vel[:23] = rng.normal(0, 0.3, (23, 2))
    s.body_committed[:] = rng.uniform(-math.pi, math.pi, 22)
    batch = Vision(ServerParams(), s, np.random.default_rng(0)).observe(list(range(22)))

    def core(see):  # the deterministic part
        return [(o["name"], o.get("team"), o["dist"], o["dir"]) for o in see["objects"]]

    for i in range(22):
        assert core(batch[i]) == core(see_of(s, i))
        assert parse(render(batch[i])) == batch[i]
