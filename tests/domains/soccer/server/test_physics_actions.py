"""Turn, neck, kick, tackle, catch, move and pointto effects, against hand-computed values."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.soccer.params import ServerParams
from domains.soccer.server.body import arm_state
from domains.soccer.server.commands_effects import (
    catch_success_probability,
    tackle_fail_probability,
)
from domains.soccer.server.field import PlayMode
from domains.soccer.server.state import (
    BALL,
    C_CATCH,
    C_KICK,
    C_MOVE,
    C_POINTTO,
    C_TACKLE,
    C_TURN,
    C_TURN_NECK,
    CATCH,
    CATCH_FAULT,
    KICK,
    KICK_FAULT,
    T_CATCH_STRETCH,
    TACKLE,
    TACKLE_FAULT,
)

from .physics_setup import make

DEG = math.pi / 180


# ---- turn and neck ---------------------------------------------------------------------------


def test_turn_is_divided_by_inertia_times_speed_and_clamped() -> None:
    ph, s, _ = make()
    ph.turn(0, 60.0)
    assert s.body[0] == pytest.approx(60 * DEG)
    assert s.body_committed[0] == 0.0  # committed at the next step
    ph, s, _ = make()
    s.vel[0] = (0.3, 0.4)  # |v| 0.5, inertia_moment 5: 1 + 2.5
    ph.turn(0, 90.0)
    assert s.body[0] == pytest.approx(90 * DEG / 3.5)
    ph, s, _ = make()
    s.vel[0] = (0.5, 0.0)
    ph.turn(0, -400.0)  # clamped to minmoment -180
    assert s.body[0] == pytest.approx(-180 * DEG / 3.5)
    assert s.counts[0, C_TURN] == 1


def test_turn_normalises_the_body_angle() -> None:
    ph, s, _ = make()
    s.body_committed[0] = 170 * DEG
    ph.turn(0, 30.0)
    assert s.body[0] == pytest.approx(-160 * DEG)


def test_turn_noise_is_player_rand() -> None:
    ph, s, _ = make(noise=True, seed=11)
    got = []
    for _ in range(500):
        ph.turn(0, 60.0)
        got.append(s.body[0] / DEG)
    got = np.array(got)  # 60 * (1 + U(-0.1, 0.1))
    assert got.min() >= 54.0 and got.max() <= 66.0
    assert got.mean() == pytest.approx(60.0, abs=0.25)  # se 3.46/sqrt(500) = 0.15


def test_turn_neck_adds_to_the_committed_neck_within_limits() -> None:
    ph, s, _ = make()
    ph.turn_neck(0, 40.0)
    assert s.neck[0] == pytest.approx(40 * DEG)
    ph.turn_neck(0, 40.0)  # again from the committed neck (0), not from 40
    assert s.neck[0] == pytest.approx(40 * DEG)
    s.neck_committed[0] = 80 * DEG
    ph.turn_neck(0, 20.0)
    assert s.neck[0] == pytest.approx(90 * DEG)  # maxneckang
    ph.turn_neck(0, -500.0)  # moment clamped to -180, angle to -90
    assert s.neck[0] == pytest.approx(-90 * DEG)
    assert s.counts[0, C_TURN_NECK] == 4


# ---- kick -------------------------------------------------------------------------------------


def kick_setup(ball: tuple[float, float], mode: str = "play_on"):
    ph, s, hooks = make(mode=mode)
    s.pos[0] = (0.0, 0.0)
    s.pos[BALL] = ball
    return ph, s, hooks


def test_kick_effective_power_straight_ahead() -> None:
    ph, s, hooks = kick_setup((0.5, 0.0))
    assert ph.kick(0, 100.0, 0.0)
    dist = 0.5 - 0.3 - 0.085  # minus player_size and ball_size
    eff = 100 * 0.027 * (1 - 0.25 * dist / 0.7)
    assert s.acc[BALL] == pytest.approx((eff, 0.0))
    assert hooks.calls == [("kick_taken", 0)] and hooks.accel_r == pytest.approx([eff])
    assert s.flags[0] & KICK and not s.flags[0] & KICK_FAULT
    assert s.kick_cycles[0] == 1 and s.counts[0, C_KICK] == 1
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((0.5 + eff, 0.0))


def test_kick_effective_power_with_direction_difference_and_kick_dir() -> None:
    ph, s, _ = kick_setup((0.0, 0.5))  # ball at 90 degrees from the body
    s.body_committed[0] = 0.0
    ph.kick(0, 80.0, 45.0)
    eff = 80 * 0.027 * (1 - 0.25 * 0.5 - 0.25 * 0.115 / 0.7)
    assert s.acc[BALL] == pytest.approx((eff * math.cos(45 * DEG), eff * math.sin(45 * DEG)))


def test_kick_power_and_dir_are_clamped_and_body_relative() -> None:
    ph, s, _ = kick_setup((0.5, 0.0))
    ph.kick(0, 150.0, 30.0)
    a1 = s.acc[BALL].copy()
    ph, s, _ = kick_setup((0.5, 0.0))
    ph.kick(0, 100.0, 30.0)
    assert a1 == pytest.approx(s.acc[BALL])
    ph, s, _ = kick_setup((0.0, 0.5))
    s.body_committed[0] = 90 * DEG  # ball straight ahead of a body facing 90
    ph.kick(0, 100.0, 270.0)  # dir clamped to 180: the kick goes to -90
    eff = 100 * 0.027 * (1 - 0.25 * 0.115 / 0.7)
    assert s.acc[BALL] == pytest.approx((0.0, -eff), abs=1e-12)


def test_kick_outside_the_kickable_area_fails() -> None:
    ph, s, hooks = kick_setup((1.09, 0.0))  # kickable area 0.3 + 0.085 + 0.7 = 1.085
    assert not ph.kick(0, 100.0, 0.0)
    assert s.flags[0] & KICK_FAULT and s.acc[BALL].tolist() == [0.0, 0.0]
    assert hooks.calls == [("failed_kick", 0)]
    assert s.counts[0, C_KICK] == 0 and s.kick_cycles[0] == 1
    ph, s, hooks = kick_setup((1.08, 0.0))
    assert ph.kick(0, 100.0, 0.0)


def test_kick_in_a_dead_ball_mode_faults_without_telling_the_referee() -> None:
    for mode in ("before_kick_off", "goal_l", "offside_r", "catch_fault_l", "time_over"):
        ph, s, hooks = kick_setup((0.5, 0.0), mode=mode)
        assert not ph.kick(0, 100.0, 0.0)
        assert s.flags[0] & KICK_FAULT and hooks.calls == []
    ph, s, _ = kick_setup((0.5, 0.0), mode="free_kick_l")
    assert ph.kick(0, 100.0, 0.0)


def test_kick_releases_a_held_ball() -> None:
    ph, s, _ = kick_setup((0.5, 0.0), mode="free_kick_l")
    s.ball_catcher = 0
    ph.kick(0, 50.0, 0.0)
    assert s.ball_catcher == -1


def test_kick_noise_is_bounded_by_kick_rand_rates() -> None:
    ph, s, _ = make(noise=True, seed=2, kick_rand=0.1)
    s.ptype[0, 7] = 0.1  # the type's kick_rand
    s.pos[0] = (0.0, 0.0)
    dist = 0.115
    eff = 2.7 * (1 - 0.25 * dist / 0.7)
    max_rand = 0.1 * 1.0 * ((0.5 + 0.25 * dist / 0.7) + 0.5)
    radii = []
    for _ in range(2000):
        s.pos[BALL] = (0.5, 0.0)
        s.acc[BALL] = 0.0
        ph.kick(0, 100.0, 0.0)
        radii.append(math.hypot(s.acc[BALL, 0] - eff, s.acc[BALL, 1]))
    radii = np.array(radii)
    assert radii.max() <= max_rand + 1e-12
    assert radii.mean() == pytest.approx(max_rand / 2, rel=0.05)  # se ~1.3 %


# ---- tackle -------------------------------------------------------------------------------------


def test_tackle_fail_probability_formula() -> None:
    p = ServerParams()
    assert tackle_fail_probability(p, 1.0, 0.5, 6.0) == pytest.approx(0.5**6 + 0.4**6)
    assert tackle_fail_probability(p, 1.8, -0.3, 6.0) == pytest.approx(0.9**6 + 0.24**6)
    assert tackle_fail_probability(p, 1.0, 0.5, 10.0) == pytest.approx(0.5**10 + 0.4**10)
    assert tackle_fail_probability(p, -0.1, 0.0, 6.0) == math.inf  # tackle_back_dist 0
    assert tackle_fail_probability(p, 2.1, 0.0, 6.0) > 1.0


def tackle_setup(ball: tuple[float, float], **kw):
    ph, s, hooks = make(players=(0, 11), **kw)
    s.pos[0] = (0.0, 0.0)
    s.pos[11] = (10.0, 10.0)
    s.pos[BALL] = ball
    return ph, s, hooks


def test_tackle_success_rate_matches_the_formula() -> None:
    ph, s, hooks = tackle_setup((1.8, 0.3), seed=21)
    success = 1 - (0.9**6 + 0.24**6)  # 0.468
    n = 4000
    wins = 0
    for _ in range(n):
        s.acc[BALL] = 0.0
        wins += ph.tackle(0, 0.0)
    # binomial sd sqrt(p(1-p)/n) = 0.0079: 4 sd
    assert wins / n == pytest.approx(success, abs=0.032)
    assert hooks.names().count("tackle_taken") == wins
    assert hooks.names().count("failed_tackle") == n - wins
    assert s.counts[0, C_TACKLE] == n


def test_tackle_effect_straight_and_sideways() -> None:
    ph, s, hooks = tackle_setup((1.0, 0.0))  # fail prob 1/64: seeded, succeeds
    assert ph.tackle(0, 0.0)
    assert s.acc[BALL] == pytest.approx((100 * 0.027, 0.0))
    assert hooks.calls == [("tackle_taken", 0, False)] and hooks.accel_r == pytest.approx([2.7])
    assert s.flags[0] & TACKLE and s.tackle_cycles[0] == 10
    ph, s, _ = tackle_setup((0.7, 0.7))  # ball at 45 degrees: (1 - 0.5 * 0.25)
    assert ph.tackle(0, 90.0)
    eff = 100 * (1 - 0.5) * 0.027 * (1 - 0.5 * 0.25)
    assert s.acc[BALL] == pytest.approx((0.0, eff), abs=1e-12)


def test_tackle_behind_the_player_always_faults_silently() -> None:
    ph, s, hooks = tackle_setup((-0.5, 0.0))
    assert not ph.tackle(0, 0.0)
    assert s.flags[0] & TACKLE_FAULT and not s.flags[0] & TACKLE
    assert hooks.calls == [] and s.tackle_cycles[0] == 10


def test_tackle_out_of_reach_faults() -> None:
    ph, s, hooks = tackle_setup((2.1, 0.0))
    assert not ph.tackle(0, 0.0)
    assert s.flags[0] & TACKLE_FAULT and not s.flags[0] & TACKLE
    assert hooks.calls == [("failed_tackle", 0, False)]


def test_tackle_freezes_the_player_for_tackle_cycles() -> None:
    ph, s, _ = tackle_setup((1.0, 0.0))
    s.command_done[0] = True  # the command layer's mark
    ph.tackle(0, 0.0)
    for _ in range(9):
        ph.reset_command_flags()
        assert s.command_done[0]
    ph.reset_command_flags()
    assert not s.command_done[0]


def test_intentional_foul_only_when_an_opponent_can_kick() -> None:
    ph, s, hooks = tackle_setup((1.0, 0.0))
    assert ph.tackle(0, 0.0, foul=True)  # opponent far away: an ordinary tackle
    assert hooks.calls == [("tackle_taken", 0, False)] and s.tackle_cycles[0] == 10
    ph, s, hooks = tackle_setup((1.0, 0.0))
    s.pos[11] = (1.5, 0.0)  # the ball is in the opponent's kickable area
    assert ph.tackle(0, 0.0, foul=True)
    assert hooks.calls == [("tackle_taken", 0, True)]
    assert s.tackle_cycles[0] == 0  # a successful foul does not freeze


def test_tackle_in_an_idle_mode_succeeds_without_moving_the_ball() -> None:
    ph, s, hooks = tackle_setup((1.0, 0.0), mode="before_kick_off")
    assert ph.tackle(0, 0.0)
    assert s.flags[0] & TACKLE and s.acc[BALL].tolist() == [0.0, 0.0] and hooks.calls == []


# ---- catch -------------------------------------------------------------------------------------


def test_catch_probability_regions() -> None:
    p = ServerParams()
    # stretch 1.3: delta 0.36, l_max 1.56, l_min 0.84, width 1
    assert catch_success_probability(p, 1.3, 0.5, 0.0) == 1.0
    assert catch_success_probability(p, 1.3, 0.8, 0.5) == 1.0
    assert catch_success_probability(p, 1.3, 1.2, 0.0) == pytest.approx(0.5)
    assert catch_success_probability(p, 1.3, 1.47, 0.0) == pytest.approx(0.125)
    assert catch_success_probability(p, 1.3, 1.57, 0.0) is None
    assert catch_success_probability(p, 1.3, 1.0, 0.51) is None
    assert catch_success_probability(p, 1.3, -0.01, 0.0) is None
    assert catch_success_probability(p, 1.0, 1.2, 0.0) == 1.0
    assert catch_success_probability(p.changed(catch_probability=0.8), 1.0, 1.0, 0.0) == 0.8
    assert catch_success_probability(p.changed(catch_probability=0.0), 1.0, 1.0, 0.0) == 0.0


def catch_setup(ball: tuple[float, float], mode: str = "play_on", **kw):
    ph, s, hooks = make(mode=mode, **kw)
    s.goalie[0] = True
    s.pos[0] = (-50.0, 0.0)
    s.pos[BALL] = (-50.0 + ball[0], ball[1])
    return ph, s, hooks


def test_catch_inside_the_area_moves_the_goalie_to_the_ball() -> None:
    ph, s, hooks = catch_setup((1.0, 0.0))

    def referee_awards_free_kick(i: int) -> None:
        s.play_mode = PlayMode.free_kick_l

    hooks.on_caught = referee_awards_free_kick
    assert ph.catch(0, 0.0)
    assert s.pos[0] == pytest.approx((-50.0 + 1.0 - 0.085 - 0.3, 0.0))
    assert s.body[0] == 0.0 and s.vel[0].tolist() == [0.0, 0.0]
    # the server resolves collisions before telling the referees; the goalie now touches the
    # ball at exactly ball_size + player_size, which rounding may count as a touch too
    assert hooks.calls[-2:] == [("ball_touched", 0), ("ball_caught", 0)]
    assert set(hooks.calls[:-2]) <= {("ball_touched", 0)}
    assert s.referee_said == ["goalie_catch_ball_l"]
    assert s.ball_catcher == 0 and s.catch_ban[0] == 5
    assert s.flags[0] & CATCH and not s.flags[0] & CATCH_FAULT
    assert s.counts[0, C_CATCH] == 1
    s.body[0] = 0.3
    ph.inc_movable_objects()  # the held ball sits in front of the goalie
    assert s.pos[BALL] == pytest.approx((s.pos[0, 0] + 0.385 * math.cos(0.3), 0.385 * math.sin(0.3)))


def test_catch_direction_rotates_the_area() -> None:
    ph, s, _ = catch_setup((0.0, 1.0))
    assert not ph.catch(0, 0.0)  # ball at 90 degrees, area ahead
    ph, s, _ = catch_setup((0.0, 1.0))
    assert ph.catch(0, 90.0)
    ph, s, _ = catch_setup((0.0, 1.0))
    s.body_committed[0] = math.pi / 2
    assert ph.catch(0, 120.0) is False  # dir clamped to 90: area points behind


def test_catch_faults_for_field_players_ban_and_mode() -> None:
    ph, s, hooks = catch_setup((1.0, 0.0))
    s.goalie[0] = False
    assert not ph.catch(0, 0.0)
    assert s.flags[0] & CATCH_FAULT and s.catch_ban[0] == 0 and s.counts[0, C_CATCH] == 0
    ph, s, _ = catch_setup((1.0, 0.0))
    s.catch_ban[0] = 2
    assert not ph.catch(0, 0.0)
    ph, s, _ = catch_setup((1.0, 0.0), mode="free_kick_r")
    assert not ph.catch(0, 0.0)
    ph, s, _ = catch_setup((1.0, 0.0), mode="penalty_taken_l")
    assert ph.catch(0, 0.0) and s.referee_said == []  # no catch message in the shoot-out


def test_catch_ban_counts_down_after_each_step() -> None:
    ph, s, _ = catch_setup((1.3, 0.0))
    assert not ph.catch(0, 0.0)  # outside the area: the ban starts anyway
    for k in range(5):
        assert s.catch_ban[0] == 5 - k
        s.pos[BALL] = (-49.0, 0.0)
        assert not ph.catch(0, 0.0)  # banned: a fault, and the ban is not restarted
        ph.update_stamina()
    assert s.catch_ban[0] == 0
    assert ph.catch(0, 0.0)


def test_catch_outside_the_area_starts_the_ban_without_counting() -> None:
    ph, s, hooks = catch_setup((1.3, 0.0))  # l_max 1.2 for the default stretch 1
    assert not ph.catch(0, 0.0)
    assert s.catch_ban[0] == 5 and s.counts[0, C_CATCH] == 0 and hooks.calls == []


def test_failed_catch_draw_punches_the_ball_back() -> None:
    ph, s, hooks = catch_setup((1.0, 0.2), catch_probability=0.0)
    s.vel[BALL] = (-1.0, 0.5)
    assert not ph.catch(0, 0.0)
    assert s.acc[BALL] == pytest.approx((2.0, 0.0))  # x reflected in the catch frame
    assert hooks.calls == [("ball_touched", 0), ("ball_punched", 0)]
    assert s.flags[0] & CATCH_FAULT and s.counts[0, C_CATCH] == 1


def test_catch_success_rate_in_the_stretched_region() -> None:
    ph, s, hooks = catch_setup((1.2, 0.0), seed=4)
    s.ptype[0, T_CATCH_STRETCH] = 1.3
    n, caught = 4000, 0
    for _ in range(n):
        s.catch_ban[0] = 0
        s.pos[0] = (-50.0, 0.0)
        s.pos[BALL] = (-48.8, 0.0)
        caught += ph.catch(0, 0.0)
    assert caught / n == pytest.approx(0.5, abs=0.032)  # 4 sd of a binomial(4000, 0.5)


# ---- move and arm -----------------------------------------------------------------------------


def test_move_places_keeps_velocity_and_resolves_overlaps_before_kick_off() -> None:
    ph, s, _ = make(players=(0, 1), mode="before_kick_off")
    s.pos[1] = (-10.0, 0.0)
    s.vel[0] = (0.2, 0.0)
    ph.move_to(0, -10.2, 0.0)
    assert s.vel[0, 0] == pytest.approx(-0.02)  # kept, then the collision's -0.1
    assert abs(s.pos[0, 0] - s.pos[1, 0]) == pytest.approx(0.6 + 2e-10)
    assert s.counts[0, C_MOVE] == 1
    ph, s, _ = make(players=(0, 1), mode="free_kick_l")
    s.pos[1] = (-10.0, 0.0)
    ph.move_to(0, -10.2, 0.0)  # the goalie's move in a free kick: no collision pass
    assert s.pos[0].tolist() == [-10.2, 0.0]


def test_pointto_bans_and_expires() -> None:
    ph, s, _ = make()
    s.pos[0] = (1.0, 2.0)
    s.body_committed[0], s.neck_committed[0] = 90 * DEG, -90 * DEG
    assert not arm_state(ph.params, s)[0][0]  # not pointing at the start
    assert ph.pointto(0, 10.0, 30.0)
    assert s.arm_target[0] == pytest.approx((1.0 + 10 * math.cos(30 * DEG), 2.0 + 10 * math.sin(30 * DEG)))
    assert not ph.pointto(0, 5.0, 0.0) and not ph.pointto_off(0)  # point_to_ban 5
    pointing, movable, expires = arm_state(ph.params, s)
    assert (pointing[0], movable[0], expires[0]) == (True, 5, 20)
    for _ in range(5):
        ph.reset_command_flags()  # ages the arm
    assert arm_state(ph.params, s)[1][0] == 0
    assert ph.pointto_off(0)
    assert not arm_state(ph.params, s)[0][0] and s.counts[0, C_POINTTO] == 2
