"""Collisions (Stadium::collisions) and goal posts (MPObject::_inc), noise off."""

from __future__ import annotations

import math

import pytest

from domains.soccer.server.field import EPS, GOAL_POSTS
from domains.soccer.server.state import (
    BALL,
    BALL_COLLIDE,
    BALL_TO_PLAYER,
    PLAYER_COLLIDE,
    POST_COLLIDE,
)

from .physics_setup import make

HALF = 0.385 / 2 + EPS  # (ball_size + player_size) / 2 + EPS


def test_ball_player_overlap_in_play_on_separates_both_from_the_midpoint() -> None:
    ph, s, hooks = make()
    s.pos[0], s.pos[BALL] = (0.0, 0.0), (0.2, 0.0)
    s.vel[0], s.vel[BALL] = (0.5, 0.0), (-1.0, 0.2)
    ph.collisions()
    assert s.pos[BALL] == pytest.approx((0.1 + HALF, 0.0))
    assert s.pos[0] == pytest.approx((0.1 - HALF, 0.0))
    assert s.vel[0] == pytest.approx((-0.05, 0.0))
    assert s.vel[BALL] == pytest.approx((0.1, -0.02))
    assert hooks.calls == [("ball_touched", 0)]
    assert s.flags[0] & BALL_COLLIDE and s.flags[0] & BALL_TO_PLAYER


def test_ball_player_overlap_in_a_dead_ball_mode_pushes_only_the_player() -> None:
    ph, s, hooks = make(mode="free_kick_l")
    s.pos[0], s.pos[BALL] = (0.0, 0.0), (0.2, 0.0)
    s.vel[BALL] = (0.3, 0.0)
    ph.collisions()
    assert s.pos[BALL].tolist() == [0.2, 0.0]
    assert s.pos[0] == pytest.approx((0.2 - 0.385 - EPS, 0.0))
    assert s.vel[BALL] == pytest.approx((-0.03, 0.0))  # the ball collided too
    assert hooks.calls == [("ball_touched", 0)]


def test_player_player_overlap_separates_both_and_reverses_velocity() -> None:
    ph, s, hooks = make(players=(0, 12))
    s.pos[0], s.pos[12] = (0.0, 5.0), (0.4, 5.0)
    s.vel[0], s.vel[12] = (0.3, 0.0), (-0.2, 0.1)
    ph.collisions()
    assert s.pos[0] == pytest.approx((0.2 - 0.3 - EPS, 5.0))
    assert s.pos[12] == pytest.approx((0.2 + 0.3 + EPS, 5.0))
    assert s.vel[0] == pytest.approx((-0.03, 0.0))
    assert s.vel[12] == pytest.approx((0.02, -0.01))
    assert s.flags[0] & PLAYER_COLLIDE and s.flags[12] & PLAYER_COLLIDE
    assert hooks.calls == []


def test_collision_after_motion_in_the_step() -> None:
    ph, s, hooks = make()
    s.pos[0], s.pos[BALL] = (0.0, 0.0), (1.0, 0.0)
    s.vel[0] = (0.8, 0.0)  # ends at 0.8, overlapping the ball at 1.0
    ph.inc_movable_objects()
    mid = 0.9
    assert s.pos[0] == pytest.approx((mid - HALF, 0.0))
    assert s.pos[BALL] == pytest.approx((mid + HALF, 0.0))
    assert s.vel[0] == pytest.approx((-0.1 * 0.8 * 0.4, 0.0))  # decayed, then * -0.1
    assert hooks.calls == [("ball_touched", 0)]


def test_three_players_in_a_row_stop_after_ten_rounds() -> None:
    # the middle player's two proposals cancel, so each round halves the outer gaps' shortfall
    # (0.3 -> 0.15 -> ...); the server stops after 10 rounds, 0.3/2^10 short of 0.6
    ph, s, _ = make(players=(0, 1, 2))
    s.pos[0], s.pos[1], s.pos[2] = (0.0, 0.0), (0.3, 0.0), (0.6, 0.0)
    ph.collisions()
    assert s.pos[1, 0] == pytest.approx(0.3)
    assert s.pos[1, 0] - s.pos[0, 0] == pytest.approx(0.6 - 0.3 / 2**10, abs=1e-8)
    assert s.pos[2, 0] - s.pos[1, 0] == pytest.approx(0.6 - 0.3 / 2**10, abs=1e-8)


def test_the_goalie_holding_the_ball_does_not_collide_with_it() -> None:
    ph, s, hooks = make(mode="free_kick_l")
    s.goalie[0] = True
    s.ball_catcher = 0
    s.pos[0], s.pos[BALL] = (-50.0, 0.0), (-49.9, 0.0)
    ph.collisions()
    assert s.pos[BALL].tolist() == [-49.9, 0.0] and hooks.calls == []


# ---- goal posts -------------------------------------------------------------------------------


def test_goal_posts_are_where_the_server_puts_them() -> None:
    assert GOAL_POSTS[0].tolist() == [52.5 - 0.06, -(7.01 + 0.06)]


def test_ball_shot_at_a_post_bounces_back() -> None:
    ph, s, _ = make()
    cx, cy = 52.44, -7.07  # right goal, top post
    s.pos[BALL] = (cx - 2.0, cy)
    s.vel[BALL] = (2.5, 0.0)
    ph.inc_movable_objects()
    r = 0.06 + 0.085
    hit_x = cx - r  # the ball's centre meets the post after 2 - r
    rest = 2.5 - (hit_x - (cx - 2.0))
    assert s.pos[BALL] == pytest.approx((hit_x - rest, cy), abs=1e-8)
    assert s.vel[BALL] == pytest.approx((-2.5 * 0.94, 0.0), abs=1e-9)


def test_oblique_shot_reflects_about_the_contact_normal() -> None:
    ph, s, _ = make()
    cx, cy = 52.44, 7.07  # bottom post of the right goal
    r = 0.145
    # aim so the ball touches the post where the normal is at 180+45 degrees from the centre
    contact = (cx + r * math.cos(math.radians(225)), cy + r * math.sin(math.radians(225)))
    s.pos[BALL] = (contact[0] - 1.0, contact[1])
    s.vel[BALL] = (1.5, 0.0)
    ph.inc_movable_objects()
    # velocity (1.5, 0) mirrored about the normal at 225 degrees becomes (0, -1.5)
    assert s.vel[BALL] == pytest.approx((0.0, -1.5 * 0.94), abs=1e-6)
    assert s.pos[BALL] == pytest.approx((contact[0], contact[1] - 0.5), abs=1e-6)


def test_ball_passing_beside_a_post_is_untouched() -> None:
    ph, s, _ = make()
    s.pos[BALL] = (50.44, -7.07 - 0.2)
    s.vel[BALL] = (2.5, 0.0)
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((52.94, -7.27))
    assert s.vel[BALL] == pytest.approx((2.35, 0.0))


def test_object_inside_a_post_is_pushed_out() -> None:
    ph, s, _ = make()
    s.pos[BALL] = (52.44 - 0.1, -7.07)
    ph.inc_movable_objects()
    assert s.pos[BALL] == pytest.approx((52.44 - 0.145, -7.07))


def test_player_running_into_a_post_gets_post_collide() -> None:
    ph, s, _ = make()
    s.pos[0] = (-52.44 + 0.5, 7.07)
    s.vel[0] = (-0.4, 0.0)
    ph.inc_movable_objects()
    assert s.flags[0] & POST_COLLIDE
    assert s.pos[0, 0] == pytest.approx(-52.44 + 0.36 + (0.36 - 0.1), abs=1e-8)
